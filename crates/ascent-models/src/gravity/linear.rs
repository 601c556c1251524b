//! Linear gravity g = −ω̄² r of the exo-atmospheric method (§7.3 eq. (4)), with the Schuler
//! rate ω̄ = √(μ/r̄³) at a reference radius r̄ (e.g. an average radius along the burn arc).
//!
//! It equals the central field in direction everywhere and in magnitude at r = r̄; it is what
//! makes the vacuum costates analytic (§7.3 eqs. (5)–(6)). A multi-burn trajectory may use a
//! different r̄ for each arc.

use nalgebra::{Matrix3, Vector3};

use super::{Gravity, validate_mu, validate_radius};
use crate::ModelError;

/// Linear ("Schuler") gravity g = −ω̄² r.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearGravity {
    mu_m3_s2: f64,
    reference_radius_m: f64,
    schuler_rate_rad_s: f64,
}

impl LinearGravity {
    /// Linear gravity matching the central field of `mu_m3_s2` (finite, > 0) at the reference
    /// radius `r_bar_m` (finite, > 0): ω̄ = √(μ/r̄³) (§7.3 eq. (4)).
    pub fn from_reference_radius(mu_m3_s2: f64, r_bar_m: f64) -> Result<Self, ModelError> {
        let mu_m3_s2 = validate_mu(mu_m3_s2)?;
        let r_bar_m = validate_radius("linear-gravity reference radius r_bar (m)", r_bar_m)?;
        Ok(Self {
            mu_m3_s2,
            reference_radius_m: r_bar_m,
            schuler_rate_rad_s: (mu_m3_s2 / (r_bar_m * r_bar_m * r_bar_m)).sqrt(),
        })
    }

    /// Schuler rate ω̄ = √(μ/r̄³), rad/s.
    pub fn schuler_rate_rad_s(&self) -> f64 {
        self.schuler_rate_rad_s
    }

    /// Reference radius r̄, m.
    pub fn reference_radius_m(&self) -> f64 {
        self.reference_radius_m
    }

    /// Gravitational parameter μ, m³/s².
    pub fn mu_m3_s2(&self) -> f64 {
        self.mu_m3_s2
    }
}

impl Gravity for LinearGravity {
    /// g = −ω̄² r (§7.3 eq. (4)).
    fn acceleration_m_s2(&self, r_m: &Vector3<f64>) -> Vector3<f64> {
        -(self.schuler_rate_rad_s * self.schuler_rate_rad_s) * r_m
    }

    /// ∂g/∂r = −ω̄² I.
    fn gradient(&self, _r_m: &Vector3<f64>) -> Matrix3<f64> {
        -(self.schuler_rate_rad_s * self.schuler_rate_rad_s) * Matrix3::identity()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::earth::{EQUATORIAL_RADIUS_M, MU_M3_S2};
    use crate::gravity::InverseSquare;
    use crate::gravity::test_support::gradient_fd;

    #[test]
    fn equals_inverse_square_at_reference_radius() {
        const ACC_TOL_M_S2: f64 = 1e-13; // rounding only
        let r_bar = EQUATORIAL_RADIUS_M + 150.0e3;
        let lin = LinearGravity::from_reference_radius(MU_M3_S2, r_bar).unwrap();
        let central = InverseSquare::earth();
        let dir = Vector3::new(0.3, -0.5, 0.81).normalize();
        let r = r_bar * dir;
        let err = (lin.acceleration_m_s2(&r) - central.acceleration_m_s2(&r)).norm();
        assert!(err < ACC_TOL_M_S2, "linear vs central at r_bar: {err:e} m/s²");
        // Away from r̄ the direction still matches but the magnitude scales as r, not 1/r².
        let r2 = 1.1 * r;
        let ratio = lin.acceleration_m_s2(&r2).norm() / central.acceleration_m_s2(&r2).norm();
        assert!((ratio - 1.1_f64.powi(3)).abs() < 1e-12, "ratio {ratio}");
    }

    #[test]
    fn schuler_rate_of_earth_surface() {
        // Schuler period 2π/ω̄ at R₀: 2π √(R₀³/μ) = 5069.3 s (84.5 min) [C].
        let lin = LinearGravity::from_reference_radius(MU_M3_S2, EQUATORIAL_RADIUS_M).unwrap();
        let period_s = 2.0 * std::f64::consts::PI / lin.schuler_rate_rad_s();
        let expected = 2.0 * std::f64::consts::PI * (EQUATORIAL_RADIUS_M.powi(3) / MU_M3_S2).sqrt();
        assert!((period_s - expected).abs() < 1e-9);
        assert!((period_s - 5069.34).abs() < 0.01, "Schuler period {period_s} s");
    }

    #[test]
    fn gradient_is_minus_omega_squared_identity() {
        let lin = LinearGravity::from_reference_radius(MU_M3_S2, 6.5e6).unwrap();
        let r = Vector3::new(1.0e6, 6.0e6, -2.0e6);
        let err = (lin.gradient(&r) - gradient_fd(&lin, &r, 10.0)).abs().max();
        assert!(err < 1e-15, "gradient error {err:e}");
    }

    #[test]
    fn rejects_bad_reference_radius() {
        assert!(matches!(
            LinearGravity::from_reference_radius(MU_M3_S2, 0.0),
            Err(ModelError::OutOfRange { .. })
        ));
        assert!(matches!(
            LinearGravity::from_reference_radius(f64::NAN, 6.5e6),
            Err(ModelError::NotFinite { .. })
        ));
    }
}
