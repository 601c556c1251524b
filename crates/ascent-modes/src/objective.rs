//! The Mayer objective φ(x_f) of §4.6 eq. (20) and the sign convention of eqs. (25)–(28).
//!
//! The transversality conditions are p_f = −∂φ/∂x_f + (∂Ψ/∂x_f)ᵀν (eqs. 25–26, maximum
//! principle, φ minimised). Eliminating ν with a basis ξ_i of the null space of ∂Ψ/∂x_f gives
//! eq. (28): Γ_i = (p_f + ∂φ/∂x_f)ᵀ ξ_i = 0. [`Objective::gradient`] is ∂φ/∂x_f in the packing
//! (r, V); modes add it to the costate before projecting.

use nalgebra::{Matrix6, Vector3, Vector6};
use num_dual::DualNum;

/// Terminal cost φ(r_f, V_f) to be minimised (non-dimensional, μ = 1).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum Objective {
    /// Minimum propellant (exo, §7.3 eq. 9): the cost is an integral of the prescribed mass
    /// flow and does not depend on x_f, so ∂φ/∂x_f = 0 and eq. (28) is homogeneous in p.
    MinimumPropellant,
    /// Maximum orbital energy at fixed t_f (endo, §6.1 eq. 1) with r_f replaced by r_f*
    /// ("for simplicity, we replace r_f in (1) with r_f*"): φ = 1/r* − V²/2, ∂φ/∂r = 0,
    /// ∂φ/∂V = −V. With a radius constraint every admissible ξ has ξ_r ⊥ r, so this and
    /// [`Objective::MaximumEnergy`] give the same Γ on the constraint manifold.
    MaximumEnergyAtTargetRadius {
        /// r_f* (R₀), only enters the value of φ.
        r_target: f64,
    },
    /// Maximum orbital energy at fixed t_f, §4.6 after eq. (20) / §6.1 eq. (1) as printed:
    /// φ = 1/|r| − V²/2, ∂φ/∂r = −r/|r|³, ∂φ/∂V = −V.
    MaximumEnergy,
}

impl Objective {
    /// φ(r, V).
    pub fn value(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> f64 {
        match self {
            Self::MinimumPropellant => 0.0,
            Self::MaximumEnergyAtTargetRadius { r_target } => {
                1.0 / r_target - 0.5 * v.norm_squared()
            }
            Self::MaximumEnergy => 1.0 / r.norm() - 0.5 * v.norm_squared(),
        }
    }

    /// ∂φ/∂(r, V).
    pub fn gradient(&self, r: &Vector3<f64>, v: &Vector3<f64>) -> Vector6<f64> {
        let x = [r.x, r.y, r.z, v.x, v.y, v.z];
        Vector6::from(self.gradient_generic(&x))
    }

    /// ∂²φ/∂(r, V)², symmetric 6×6.
    pub fn hessian(&self, r: &Vector3<f64>, _v: &Vector3<f64>) -> Matrix6<f64> {
        let mut h = Matrix6::zeros();
        match self {
            Self::MinimumPropellant => {}
            Self::MaximumEnergyAtTargetRadius { .. } => {
                h.fixed_view_mut::<3, 3>(3, 3).fill_diagonal(-1.0);
            }
            Self::MaximumEnergy => {
                // ∂(−r/|r|³)/∂r = −I/|r|³ + 3 r rᵀ/|r|⁵.
                let rn = r.norm();
                let b = -nalgebra::Matrix3::identity() / rn.powi(3)
                    + 3.0 * r * r.transpose() / rn.powi(5);
                h.fixed_view_mut::<3, 3>(0, 0).copy_from(&b);
                h.fixed_view_mut::<3, 3>(3, 3).fill_diagonal(-1.0);
            }
        }
        h
    }

    /// ∂φ/∂(r, V) over any dual number (used by the general mode's forward-mode Jacobian).
    pub(crate) fn gradient_generic<D: DualNum<Primitive = f64> + Copy>(
        &self,
        x: &[D; 6],
    ) -> [D; 6] {
        let zero = D::from(0.0);
        match self {
            Self::MinimumPropellant => [zero; 6],
            Self::MaximumEnergyAtTargetRadius { .. } => [zero, zero, zero, -x[3], -x[4], -x[5]],
            Self::MaximumEnergy => {
                let r2 = x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
                let inv_r3 = (r2 * r2.sqrt()).recip();
                [-x[0] * inv_r3, -x[1] * inv_r3, -x[2] * inv_r3, -x[3], -x[4], -x[5]]
            }
        }
    }
}
