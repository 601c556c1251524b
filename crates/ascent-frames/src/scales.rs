//! Non-dimensional scales of the report (§4.4; the same scaling in §7.3): lengths in R₀, time in
//! √(R₀/g₀), speeds in √(R₀g₀).
//!
//! # Which g₀?
//! [`Scales::earth`] uses **g₀ = μ/R₀²** (= 9.798 m/s² for WGS-84 μ and R₀ = a), not the standard
//! gravity 9.80665 m/s². With this choice the dimensionless gravitational parameter is exactly
//! 1, so the dimensionless central gravity is −r/r³ as written in §4.4 eq. (10), and the speed
//! unit √(R₀g₀) = √(μ/R₀) is the circular speed at R₀ (7905.37 m/s), as §4.4 says.
//!
//! The g₀ that converts thrust to mass flow (ṁ = T/(g₀·Isp), §4.2 eq. (3)) is a *vehicle*
//! parameter (9.80665 m/s² by default, see report-notes.md) and has nothing to do with this
//! scale. Dimensionless thrust and aerodynamic accelerations (§4.4 eqs. (11)–(13)) are in units
//! of this scale's g₀.
//!
//! Non-dimensional quantities are used only inside the solvers; they never cross a public API
//! of the workspace except through these conversions.

use crate::error::{FrameError, finite};
use crate::wgs84::{EQUATORIAL_RADIUS_M, MU_M3_S2};
use nalgebra::Vector3;

/// Length and acceleration units of the non-dimensionalisation (§4.4).
///
/// Invariant (checked by the constructors): both scales are finite and strictly positive.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scales {
    r0_m: f64,
    g0_m_s2: f64,
}

impl Scales {
    /// The report's scales: R₀ = 6,378,137 m (WGS-84 equatorial radius) and g₀ = μ/R₀² with
    /// μ = 3.986004418e14 m³/s², so that the dimensionless μ is 1.
    pub fn earth() -> Self {
        Self {
            r0_m: EQUATORIAL_RADIUS_M,
            g0_m_s2: MU_M3_S2 / (EQUATORIAL_RADIUS_M * EQUATORIAL_RADIUS_M),
        }
    }

    /// Scales from a reference radius R₀ and a gravitational parameter μ: g₀ = μ/R₀².
    ///
    /// ```text
    /// r0_m > 0 and finite; mu_m3_s2 > 0 and finite
    /// ```
    pub fn new(r0_m: f64, mu_m3_s2: f64) -> Result<Self, FrameError> {
        positive("r0_m", r0_m)?;
        positive("mu_m3_s2", mu_m3_s2)?;
        Ok(Self { r0_m, g0_m_s2: mu_m3_s2 / (r0_m * r0_m) })
    }

    /// Scales from R₀ and an explicit acceleration unit g₀ (then the dimensionless μ is
    /// μ/(g₀R₀²), not 1). Same ranges as [`Scales::new`] with g₀ in place of μ.
    pub fn from_radius_and_accel(r0_m: f64, g0_m_s2: f64) -> Result<Self, FrameError> {
        positive("r0_m", r0_m)?;
        positive("g0_m_s2", g0_m_s2)?;
        Ok(Self { r0_m, g0_m_s2 })
    }

    /// Length unit R₀, m.
    pub fn length_m(&self) -> f64 {
        self.r0_m
    }
    /// Time unit √(R₀/g₀), s (806.8 s for [`Scales::earth`]).
    pub fn time_s(&self) -> f64 {
        (self.r0_m / self.g0_m_s2).sqrt()
    }
    /// Speed unit √(R₀g₀), m/s (7905.37 m/s for [`Scales::earth`]).
    pub fn speed_m_s(&self) -> f64 {
        (self.r0_m * self.g0_m_s2).sqrt()
    }
    /// Acceleration unit g₀, m/s².
    pub fn accel_m_s2(&self) -> f64 {
        self.g0_m_s2
    }
    /// Angular-rate unit 1/time = √(g₀/R₀), rad/s.
    pub fn angular_rate_rad_s(&self) -> f64 {
        (self.g0_m_s2 / self.r0_m).sqrt()
    }
    /// Gravitational parameter g₀R₀², m³/s² (the dimensional value of a dimensionless μ = 1).
    pub fn mu_m3_s2(&self) -> f64 {
        self.g0_m_s2 * self.r0_m * self.r0_m
    }
    /// Dimensionless gravitational parameter μ/(g₀R₀²) of a body with parameter `mu_m3_s2`
    /// (exactly 1 for [`Scales::earth`] and WGS-84 μ, up to rounding).
    pub fn nd_mu(&self, mu_m3_s2: f64) -> f64 {
        mu_m3_s2 / self.mu_m3_s2()
    }

    /// Length m → dimensionless.
    pub fn nd_length(&self, length_m: f64) -> f64 {
        length_m / self.r0_m
    }
    /// Dimensionless length → m.
    pub fn dim_length(&self, nd: f64) -> f64 {
        nd * self.r0_m
    }
    /// Time s → dimensionless.
    pub fn nd_time(&self, time_s: f64) -> f64 {
        time_s / self.time_s()
    }
    /// Dimensionless time → s.
    pub fn dim_time(&self, nd: f64) -> f64 {
        nd * self.time_s()
    }
    /// Speed m/s → dimensionless.
    pub fn nd_speed(&self, speed_m_s: f64) -> f64 {
        speed_m_s / self.speed_m_s()
    }
    /// Dimensionless speed → m/s.
    pub fn dim_speed(&self, nd: f64) -> f64 {
        nd * self.speed_m_s()
    }
    /// Acceleration m/s² → dimensionless (in units of g₀).
    pub fn nd_accel(&self, accel_m_s2: f64) -> f64 {
        accel_m_s2 / self.g0_m_s2
    }
    /// Dimensionless acceleration → m/s².
    pub fn dim_accel(&self, nd: f64) -> f64 {
        nd * self.g0_m_s2
    }
    /// Angular rate rad/s → dimensionless (e.g. ω_E = 7.292115e-5 rad/s → 0.0588).
    pub fn nd_angular_rate(&self, rate_rad_s: f64) -> f64 {
        rate_rad_s / self.angular_rate_rad_s()
    }
    /// Dimensionless angular rate → rad/s.
    pub fn dim_angular_rate(&self, nd: f64) -> f64 {
        nd * self.angular_rate_rad_s()
    }

    /// Position vector m → dimensionless.
    pub fn nd_length_vec(&self, r_m: &Vector3<f64>) -> Vector3<f64> {
        r_m / self.r0_m
    }
    /// Dimensionless position vector → m.
    pub fn dim_length_vec(&self, r_nd: &Vector3<f64>) -> Vector3<f64> {
        r_nd * self.r0_m
    }
    /// Velocity vector m/s → dimensionless.
    pub fn nd_speed_vec(&self, v_m_s: &Vector3<f64>) -> Vector3<f64> {
        v_m_s / self.speed_m_s()
    }
    /// Dimensionless velocity vector → m/s.
    pub fn dim_speed_vec(&self, v_nd: &Vector3<f64>) -> Vector3<f64> {
        v_nd * self.speed_m_s()
    }
    /// Acceleration vector m/s² → dimensionless.
    pub fn nd_accel_vec(&self, a_m_s2: &Vector3<f64>) -> Vector3<f64> {
        a_m_s2 / self.g0_m_s2
    }
    /// Dimensionless acceleration vector → m/s².
    pub fn dim_accel_vec(&self, a_nd: &Vector3<f64>) -> Vector3<f64> {
        a_nd * self.g0_m_s2
    }
}

fn positive(quantity: &'static str, value: f64) -> Result<f64, FrameError> {
    finite(quantity, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(FrameError::OutOfRange { quantity, value, allowed: "> 0" })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn earth_scales_make_mu_one() {
        let s = Scales::earth();
        assert!((s.nd_mu(MU_M3_S2) - 1.0).abs() < 1e-15);
        // √(μ/R₀) = 7905.366 m/s, √(R₀³/μ) = 806.81 s (computed from the WGS-84 constants).
        assert!((s.speed_m_s() - (MU_M3_S2 / EQUATORIAL_RADIUS_M).sqrt()).abs() < 1e-9);
        assert!((s.speed_m_s() - 7905.366).abs() < 1e-3);
        assert!((s.time_s() - 806.81).abs() < 1e-2);
        assert!((s.accel_m_s2() - 9.798).abs() < 1e-3);
        assert!((s.speed_m_s() - s.length_m() / s.time_s()).abs() < 1e-9);
        assert_eq!(Scales::new(EQUATORIAL_RADIUS_M, MU_M3_S2), Ok(s));
    }

    #[test]
    fn conversions_round_trip() {
        let s = Scales::earth();
        for x in [0.0, 1.0, -3.5, 1e7] {
            assert!((s.dim_length(s.nd_length(x)) - x).abs() <= 1e-9 * x.abs().max(1.0));
            assert!((s.dim_time(s.nd_time(x)) - x).abs() <= 1e-9 * x.abs().max(1.0));
            assert!((s.dim_speed(s.nd_speed(x)) - x).abs() <= 1e-9 * x.abs().max(1.0));
            assert!((s.dim_accel(s.nd_accel(x)) - x).abs() <= 1e-9 * x.abs().max(1.0));
            assert!(
                (s.dim_angular_rate(s.nd_angular_rate(x)) - x).abs() <= 1e-9 * x.abs().max(1.0)
            );
        }
        let v = Vector3::new(1.0, -2.0, 3.0);
        assert!((s.dim_speed_vec(&s.nd_speed_vec(&v)) - v).norm() < 1e-12);
        assert!((s.dim_length_vec(&s.nd_length_vec(&v)) - v).norm() < 1e-12);
        assert!((s.dim_accel_vec(&s.nd_accel_vec(&v)) - v).norm() < 1e-12);
    }

    #[test]
    fn invalid_scales_are_rejected() {
        assert!(Scales::new(0.0, 1.0).is_err());
        assert!(Scales::new(1.0, -1.0).is_err());
        assert!(Scales::new(f64::NAN, 1.0).is_err());
        assert!(Scales::from_radius_and_accel(1.0, f64::INFINITY).is_err());
    }
}
