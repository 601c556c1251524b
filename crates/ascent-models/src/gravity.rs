//! Gravity models: the [`Gravity`] trait (acceleration and its gradient ∂g/∂r, which the costate
//! equations need), the report's central inverse-square field (§4.4), the linear gravity of the
//! exo-atmospheric method (§7.3 eq. (4)), and an optional J2 field (beyond the report, off by
//! default).
//!
//! All positions are measured from the Earth's centre, in any inertial frame the caller
//! integrates in (ECI or the plumbline launch frame), in metres; accelerations are m/s².
//! The models are undefined at r = 0: there they return non-finite values (they never panic).

mod inverse_square;
mod j2;
mod linear;

pub use inverse_square::InverseSquare;
pub use j2::J2Gravity;
pub use linear::LinearGravity;

use nalgebra::{Matrix3, Vector3};

/// A gravitational field g(r) with its gradient.
pub trait Gravity: Send + Sync {
    /// Gravitational acceleration g at position `r_m` (from the Earth's centre), m/s².
    fn acceleration_m_s2(&self, r_m: &Vector3<f64>) -> Vector3<f64>;

    /// Gradient ∂g/∂r at `r_m`, 1/s² (row i, column j: ∂g_i/∂r_j). Symmetric for every
    /// conservative field here. Used by the costate equations (§4.6 eq. (22), App. A eq. (3)).
    fn gradient(&self, r_m: &Vector3<f64>) -> Matrix3<f64>;
}

/// The gravity models of this module as one closed set (what a configuration selects).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum GravityModel {
    /// Central inverse-square field (§4.4, the report's model).
    InverseSquare(InverseSquare),
    /// Inverse-square plus the J2 zonal term (beyond the report).
    J2(J2Gravity),
    /// Linear gravity g = −ω̄² r (§7.3 eq. (4)).
    Linear(LinearGravity),
}

impl Gravity for GravityModel {
    fn acceleration_m_s2(&self, r_m: &Vector3<f64>) -> Vector3<f64> {
        match self {
            Self::InverseSquare(g) => g.acceleration_m_s2(r_m),
            Self::J2(g) => g.acceleration_m_s2(r_m),
            Self::Linear(g) => g.acceleration_m_s2(r_m),
        }
    }

    fn gradient(&self, r_m: &Vector3<f64>) -> Matrix3<f64> {
        match self {
            Self::InverseSquare(g) => g.gradient(r_m),
            Self::J2(g) => g.gradient(r_m),
            Self::Linear(g) => g.gradient(r_m),
        }
    }
}

/// Validates a gravitational parameter μ (finite, > 0).
fn validate_mu(mu_m3_s2: f64) -> Result<f64, crate::ModelError> {
    if !mu_m3_s2.is_finite() {
        return Err(crate::ModelError::NotFinite {
            quantity: "gravitational parameter mu (m^3/s^2)",
            value: mu_m3_s2,
        });
    }
    if mu_m3_s2 <= 0.0 {
        return Err(crate::ModelError::OutOfRange {
            quantity: "gravitational parameter mu (m^3/s^2)",
            value: mu_m3_s2,
            allowed: "> 0",
        });
    }
    Ok(mu_m3_s2)
}

/// Validates a radius (finite, > 0).
fn validate_radius(quantity: &'static str, radius_m: f64) -> Result<f64, crate::ModelError> {
    if !radius_m.is_finite() {
        return Err(crate::ModelError::NotFinite { quantity, value: radius_m });
    }
    if radius_m <= 0.0 {
        return Err(crate::ModelError::OutOfRange { quantity, value: radius_m, allowed: "> 0" });
    }
    Ok(radius_m)
}

#[cfg(test)]
pub(crate) mod test_support {
    //! Central-difference gradient shared by the gravity tests.
    use super::Gravity;
    use nalgebra::{Matrix3, Vector3};

    /// ∂g/∂r by central differences with step `h_m`.
    pub fn gradient_fd(g: &dyn Gravity, r_m: &Vector3<f64>, h_m: f64) -> Matrix3<f64> {
        let mut out = Matrix3::zeros();
        for j in 0..3 {
            let mut rp = *r_m;
            let mut rm = *r_m;
            rp[j] += h_m;
            rm[j] -= h_m;
            let col = (g.acceleration_m_s2(&rp) - g.acceleration_m_s2(&rm)) / (2.0 * h_m);
            out.set_column(j, &col);
        }
        out
    }
}
