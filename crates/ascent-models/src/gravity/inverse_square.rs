//! Central inverse-square gravity g = −μ r/r³, the report's model (§4.4; dimensionless form
//! −r/r³ in eq. (10)).

use nalgebra::{Matrix3, Vector3};

use super::{Gravity, validate_mu};
use crate::ModelError;
use crate::earth::{Earth, MU_M3_S2};

/// Newtonian central field of a point mass μ.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InverseSquare {
    mu_m3_s2: f64,
}

impl InverseSquare {
    /// A central field with gravitational parameter `mu_m3_s2` (finite, > 0).
    pub fn new(mu_m3_s2: f64) -> Result<Self, ModelError> {
        Ok(Self { mu_m3_s2: validate_mu(mu_m3_s2)? })
    }

    /// The Earth's central field with the WGS-84 μ ([`MU_M3_S2`]).
    pub fn earth() -> Self {
        Self { mu_m3_s2: MU_M3_S2 }
    }

    /// The central field of `earth` (its μ; a validated [`Earth`] always gives a valid field).
    pub fn of(earth: &Earth) -> Self {
        Self { mu_m3_s2: earth.mu_m3_s2 }
    }

    /// Gravitational parameter μ, m³/s².
    pub fn mu_m3_s2(&self) -> f64 {
        self.mu_m3_s2
    }
}

impl Gravity for InverseSquare {
    /// g = −μ r / r³ (§4.4).
    fn acceleration_m_s2(&self, r_m: &Vector3<f64>) -> Vector3<f64> {
        let r = r_m.norm();
        -self.mu_m3_s2 / (r * r * r) * r_m
    }

    /// ∂g/∂r = −(μ/r³)(I − 3 r̂ r̂ᵀ).
    fn gradient(&self, r_m: &Vector3<f64>) -> Matrix3<f64> {
        let r2 = r_m.norm_squared();
        let r = r2.sqrt();
        let mu_r3 = self.mu_m3_s2 / (r2 * r);
        -mu_r3 * (Matrix3::identity() - 3.0 / r2 * r_m * r_m.transpose())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gravity::test_support::gradient_fd;
    use proptest::prelude::*;

    #[test]
    fn rejects_non_positive_and_non_finite_mu() {
        assert!(matches!(InverseSquare::new(0.0), Err(ModelError::OutOfRange { .. })));
        assert!(matches!(InverseSquare::new(-1.0), Err(ModelError::OutOfRange { .. })));
        assert!(matches!(InverseSquare::new(f64::NAN), Err(ModelError::NotFinite { .. })));
    }

    #[test]
    fn magnitude_is_mu_over_r_squared_and_points_inward() {
        const ACC_TOL_M_S2: f64 = 1e-12; // pure arithmetic
        let g = InverseSquare::earth();
        let r = Vector3::new(3.0e6, -4.0e6, 5.0e6);
        let a = g.acceleration_m_s2(&r);
        let expected = MU_M3_S2 / r.norm_squared();
        assert!(
            (a.norm() - expected).abs() < ACC_TOL_M_S2,
            "|g| = {}, μ/r² = {expected}",
            a.norm()
        );
        assert!((a.normalize() + r.normalize()).norm() < 1e-15);
    }

    proptest! {
        #[test]
        fn gradient_matches_central_differences(
            x in -8.0e6..8.0e6_f64, y in -8.0e6..8.0e6_f64, z in -8.0e6..8.0e6_f64,
        ) {
            let r = Vector3::new(x, y, z);
            prop_assume!(r.norm() > 6.0e6);
            // FD step 1 m: truncation ~ |∂³g| h² ~ 1e-18 /s², round-off ~ 1e-16·10/1 → 1e-15.
            const GRAD_TOL_1_S2: f64 = 1e-12;
            let g = InverseSquare::earth();
            let err = (g.gradient(&r) - gradient_fd(&g, &r, 1.0)).abs().max();
            prop_assert!(err < GRAD_TOL_1_S2, "gradient error {err:e} at r = {r:?}");
        }
    }
}
