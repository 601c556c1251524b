//! # ascent-modes — orbital insertion conditions and transversality
//!
//! Terminal-constraint sets Ψ(r_f, V_f) = 0 (report §4.5 eq. 15) together with the 6 − k
//! multiplier-free transversality conditions (§4.6 eq. 28) that complete the six terminal
//! boundary conditions of the optimal ascent problem.
//!
//! Everything here is **non-dimensional** (§4.4: lengths in R₀, speeds in √(R₀g₀), with
//! g₀ = μ/R₀² so that μ = 1) and expressed in whatever inertial frame the caller solves in
//! (usually the launch plumbline frame); the caller supplies the north pole and target plane
//! normal in that frame.
//!
//! ## What it never touches
//! Dynamics, vehicles, atmosphere, files and solvers: a mode only evaluates residuals and their
//! Jacobians at a given final state and costate.

use nalgebra::{SMatrix, Vector3, Vector6};

/// Final state and costate of a trajectory, non-dimensional, in the solver's inertial frame.
///
/// `p_r` and `p_v` are the costates of position and velocity (§4.6 eq. 21); `p_v` is the
/// primer vector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Terminal {
    /// Final position r_f (units of R₀).
    pub r: Vector3<f64>,
    /// Final inertial velocity V_f (units of √(R₀g₀)).
    pub v: Vector3<f64>,
    /// Final position costate p_r(t_f).
    pub p_r: Vector3<f64>,
    /// Final velocity costate (primer vector) p_V(t_f).
    pub p_v: Vector3<f64>,
}

impl Terminal {
    /// Packing used by [`TerminalConditions::jacobian`]: (r, v, p_r, p_v).
    pub fn to_vector(&self) -> SMatrix<f64, 12, 1> {
        let mut x = SMatrix::<f64, 12, 1>::zeros();
        x.fixed_rows_mut::<3>(0).copy_from(&self.r);
        x.fixed_rows_mut::<3>(3).copy_from(&self.v);
        x.fixed_rows_mut::<3>(6).copy_from(&self.p_r);
        x.fixed_rows_mut::<3>(9).copy_from(&self.p_v);
        x
    }

    /// Inverse of [`Terminal::to_vector`].
    pub fn from_vector(x: &SMatrix<f64, 12, 1>) -> Self {
        Self {
            r: x.fixed_rows::<3>(0).into_owned(),
            v: x.fixed_rows::<3>(3).into_owned(),
            p_r: x.fixed_rows::<3>(6).into_owned(),
            p_v: x.fixed_rows::<3>(9).into_owned(),
        }
    }
}

/// Six terminal boundary conditions: the k insertion constraints Ψ followed by the 6 − k
/// transversality conditions free of Lagrange multipliers.
///
/// This is the `s₆` block of the exo multiple-shooting system (§7.7 eq. 32) and the `B_f` block
/// of the endo finite-difference system (§5.1 eq. 3).
pub trait TerminalConditions {
    /// k, the number of insertion constraints (the first `k` entries of [`Self::residual`]).
    fn n_constraints(&self) -> usize;

    /// The six residuals at the final state and costate.
    fn residual(&self, t: &Terminal) -> Vector6<f64>;

    /// ∂residual/∂(r, v, p_r, p_v), a 6×12 matrix in the packing of [`Terminal::to_vector`].
    fn jacobian(&self, t: &Terminal) -> SMatrix<f64, 6, 12>;
}
