//! The named insertion modes of §9 (exo) and §6.1 (endo), each with its analytic Jacobian.
//!
//! Every mode writes its six residuals once, as [`crate::jet::Jet`] expressions in the
//! report's notation; value and exact 6×12 Jacobian come out together.

mod apse;
mod endo;
mod mode31;
mod mode41;
mod mode46;
mod mode51;

pub use apse::{Apsis, Mode43, Mode44};
pub use endo::{FiveConstraint, FourConstraint};
pub use mode31::Mode31;
pub use mode41::Mode41;
pub use mode46::Mode46;
pub use mode51::Mode51;

use nalgebra::Vector3;

use crate::jet::{Jet, Jet3};

/// Implements [`crate::TerminalConditions`] from a `rows(&self, &Terminal) -> [Jet; 6]` method.
macro_rules! impl_terminal_conditions {
    ($t:ty, $k:expr) => {
        impl crate::TerminalConditions for $t {
            fn n_constraints(&self) -> usize {
                $k
            }
            fn residual(&self, t: &crate::Terminal) -> nalgebra::Vector6<f64> {
                crate::jet::stack(self.rows::<0>(t)).0
            }
            fn jacobian(&self, t: &crate::Terminal) -> nalgebra::SMatrix<f64, 6, 12> {
                crate::jet::stack(self.rows::<12>(t)).1
            }
        }
    };
}
pub(crate) use impl_terminal_conditions;

/// The out-of-plane transversality condition shared by §9.1 eq. (11), §9.3 eq. (36),
/// §9.4 eq. (46) and §6.1 eq. (7):
/// (hᵀp_r)[hᵀ(r × 1_N)] + (hᵀp_V)[hᵀ(V × 1_N)] = 0, h = r × V.
///
/// Its ξ = (c₁h, c₂h), c₁ = hᵀ(r × 1_N), c₂ = hᵀ(V × 1_N), is the out-of-plane part of a rotation
/// about 1_N; it vanishes when 1_N ∥ h (equatorial orbits), which the constructors reject.
pub(crate) fn out_of_plane<const N: usize>(
    r: Jet3<N>,
    v: Jet3<N>,
    p_r: Jet3<N>,
    p_v: Jet3<N>,
    north: Vector3<f64>,
) -> Jet<N> {
    let n = Jet3::constant(north);
    let h = r.cross(v);
    let c1 = h.dot(r.cross(n));
    let c2 = h.dot(v.cross(n));
    h.dot(p_r).mul(c1).add(h.dot(p_v).mul(c2))
}

/// Energy constraint ½VᵀV − 1/r + 1/(2a*) (§9.1 eq. 7, §9.2 eq. 18), μ = 1.
pub(crate) fn energy<const N: usize>(r: Jet3<N>, v: Jet3<N>, a: f64) -> Jet<N> {
    v.half_norm_sq().sub(r.norm().powi(-1)).add_const(0.5 / a)
}

/// Apse speed and radius, §9.3 eqs. (23)–(26), non-dimensional (μ = 1).
pub(crate) fn apse_radius_speed(a: f64, e: f64, apsis: Apsis) -> (f64, f64) {
    match apsis {
        Apsis::Perigee => (a * (1.0 - e), ((1.0 + e) / (a * (1.0 - e))).sqrt()),
        Apsis::Apogee => (a * (1.0 + e), ((1.0 - e) / (a * (1.0 + e))).sqrt()),
    }
}
