//! The endo sub-problem's terminal conditions at the junction τ₁ (§10 step 3, App. C eq. 16):
//! the costate there is the one the exo solution starts with, p(τ₁) = p̂.

use ascent_modes::{Terminal, TerminalConditions};
use nalgebra::{SMatrix, Vector3, Vector6};

/// p_r(τ₁) = p̂_r and p_V(τ₁) = p̂_V: six conditions on the final costate of a fixed-final-time
/// endo problem, none on the state (nd, §4.4 units, the frame of both solvers).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct JunctionCostate {
    /// p̂_r, nd.
    pub p_r: Vector3<f64>,
    /// p̂_V (the primer vector), nd.
    pub p_v: Vector3<f64>,
}

impl TerminalConditions for JunctionCostate {
    /// No insertion constraint: the state at τ₁ is free (it is what the iteration finds).
    fn n_constraints(&self) -> usize {
        0
    }

    fn residual(&self, t: &Terminal) -> Vector6<f64> {
        let d_r = t.p_r - self.p_r;
        let d_v = t.p_v - self.p_v;
        Vector6::new(d_r[0], d_r[1], d_r[2], d_v[0], d_v[1], d_v[2])
    }

    fn jacobian(&self, _t: &Terminal) -> SMatrix<f64, 6, 12> {
        let mut j = SMatrix::<f64, 6, 12>::zeros();
        for i in 0..6 {
            j[(i, 6 + i)] = 1.0;
        }
        j
    }
}
