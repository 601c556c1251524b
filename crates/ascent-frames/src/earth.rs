//! [`Earth`]: the constants of the central body one mission flies about — μ, the equatorial
//! radius R₀, the flattening f of the reference ellipsoid, the rotation rate ω_E and the second
//! zonal harmonic J2 — with WGS-84 ([`Earth::WGS84`]) as the default.
//!
//! Every quantity of the report that depends on the Earth reads it from one `Earth` value: the
//! non-dimensional scales of §4.4 ([`Earth::scales`]: R₀ and g₀ = μ/R₀²), the air-relative
//! velocity V_r = V − ω̄_E × r of §4.4 eq. (14) ([`Earth::rotation_in`]), the geodesy of §3.2
//! (geodetic ↔ Earth-fixed on the ellipsoid of R₀ and f, [`crate::geodesy`]), the rotation
//! between the Earth-fixed frame and the ECI frame frozen at launch (§3.1), and the orbital
//! elements of the insertion (μ). A mission that sets another Earth gets all of them changed
//! together; the free functions of [`crate::geodesy`] and [`crate::launch`] are the WGS-84
//! shorthands.
//!
//! J2 is carried as a constant of the body. Whether a gravity model uses it is the choice of
//! that model (`ascent-models`' `J2Gravity`); the report's guidance uses the central field
//! (§4.4, §7.3).
//!
//! ```
//! use ascent_frames::Earth;
//! let sphere = Earth::new(3.986004418e14, 6_378_137.0, 0.0, 0.0, 0.0).unwrap();
//! assert_eq!(sphere.eccentricity_squared(), 0.0);
//! assert!((Earth::WGS84.scales().nd_mu(Earth::WGS84.mu_m3_s2) - 1.0).abs() < 1e-15);
//! ```
//!
//! # References
//! - NIMA TR8350.2, *Department of Defense World Geodetic System 1984*, 3rd ed. (2000),
//!   Tables 3.1 and 3.3.
//! - EGM96: Lemoine et al., NASA/TP-1998-206861 (J2 = −√5 · C̄₂₀).

use crate::dcm::{Dcm, Ecef, Eci, rot_z};
use crate::error::{FrameError, finite};
use crate::scales::Scales;
use crate::wgs84;
use nalgebra::Vector3;

/// Bounds of [`Earth::new`], as `(quantity, lower, upper, allowed text)`. They admit every
/// planet-sized body a launch-guidance study would fly about and refuse typing slips (a μ in
/// km³/s², a radius in km, a rotation rate in deg/s).
const BOUNDS: [(&str, f64, f64, &str); 5] = [
    ("mu_m3_s2", 1.0e11, 1.0e18, "1e11 to 1e18 m^3/s^2"),
    ("equatorial_radius_m", 1.0e5, 1.0e8, "1e5 to 1e8 m"),
    ("flattening", 0.0, 0.1, "0 to 0.1 (0: a sphere)"),
    ("rotation_rate_rad_s", -1.0e-3, 1.0e-3, "-1e-3 to 1e-3 rad/s"),
    ("j2", 0.0, 0.01, "0 to 0.01"),
];

/// The constants of the central body. Build one with [`Earth::new`] (validated) or use
/// [`Earth::WGS84`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Earth {
    /// Gravitational parameter μ = GM, m³/s² (§7.3 eq. (4)).
    pub mu_m3_s2: f64,
    /// Equatorial radius R₀ of the reference ellipsoid, m; also the length scale of §4.4.
    pub equatorial_radius_m: f64,
    /// Flattening f = (a − b)/a of the reference ellipsoid (0 for a sphere).
    pub flattening: f64,
    /// Rotation rate ω_E about the ECI Z axis, rad/s (§4.3, §4.4 eq. (14)).
    pub rotation_rate_rad_s: f64,
    /// Second zonal harmonic J2 (dimensionless), used only by a J2 gravity model.
    pub j2: f64,
}

impl Earth {
    /// WGS-84 (TR8350.2 Table 3.1: a, 1/f, GM, ω) with the EGM96 J2 — the default of every
    /// mission and of the report.
    pub const WGS84: Earth = Earth {
        mu_m3_s2: wgs84::MU_M3_S2,
        equatorial_radius_m: wgs84::EQUATORIAL_RADIUS_M,
        flattening: wgs84::FLATTENING,
        rotation_rate_rad_s: wgs84::EARTH_ROTATION_RATE_RAD_S,
        j2: wgs84::J2_EGM96,
    };

    /// A validated body.
    ///
    /// ```text
    /// 1e11 <= mu_m3_s2 <= 1e18;  1e5 <= equatorial_radius_m <= 1e8;  0 <= flattening <= 0.1;
    /// |rotation_rate_rad_s| <= 1e-3;  0 <= j2 <= 0.01;  all finite
    /// ```
    ///
    /// # Errors
    /// [`FrameError::NotFinite`] or [`FrameError::OutOfRange`] naming the field.
    pub fn new(
        mu_m3_s2: f64,
        equatorial_radius_m: f64,
        flattening: f64,
        rotation_rate_rad_s: f64,
        j2: f64,
    ) -> Result<Self, FrameError> {
        let values = [mu_m3_s2, equatorial_radius_m, flattening, rotation_rate_rad_s, j2];
        for ((quantity, lo, hi, allowed), value) in BOUNDS.into_iter().zip(values) {
            finite(quantity, value)?;
            if !(lo..=hi).contains(&value) {
                return Err(FrameError::OutOfRange { quantity, value, allowed });
            }
        }
        Ok(Self { mu_m3_s2, equatorial_radius_m, flattening, rotation_rate_rad_s, j2 })
    }

    /// The allowed range of each field of [`Earth::new`], as `(field, lower, upper)`, for
    /// callers that validate input files with their own error type.
    pub fn bounds() -> impl Iterator<Item = (&'static str, f64, f64)> {
        BOUNDS.into_iter().map(|(q, lo, hi, _)| (q, lo, hi))
    }

    /// First eccentricity squared e² = f(2 − f) of the reference ellipsoid.
    pub fn eccentricity_squared(&self) -> f64 {
        self.flattening * (2.0 - self.flattening)
    }

    /// Polar radius b = a(1 − f), m.
    pub fn polar_radius_m(&self) -> f64 {
        self.equatorial_radius_m * (1.0 - self.flattening)
    }

    /// The non-dimensional scales of §4.4: length R₀, acceleration g₀ = μ/R₀² (so the
    /// non-dimensional μ is 1).
    pub fn scales(&self) -> Scales {
        // The constructor's bounds keep R₀ and μ positive and finite, so `Scales::new` cannot
        // fail; the fallback is never taken.
        Scales::new(self.equatorial_radius_m, self.mu_m3_s2).unwrap_or_else(|_| Scales::earth())
    }

    /// Earth rotation vector ω_E·Z in ECI (and ECEF) components, rad/s.
    pub fn rotation_eci_rad_s(&self) -> Vector3<f64> {
        Vector3::new(0.0, 0.0, self.rotation_rate_rad_s)
    }

    /// Earth rotation vector ω̄_E = ω_E·(F ← ECI)·(0, 0, 1) in frame `F`, rad/s, as used in
    /// V_r = V − ω̄_E × r (§4.3, §4.4 eq. (14)); with T_EP it is the report's ω̄_E in the
    /// plumbline frame.
    pub fn rotation_in<F>(&self, dcm_f_eci: &Dcm<F, Eci>) -> Vector3<f64> {
        dcm_f_eci.apply(&Vector3::z()) * self.rotation_rate_rad_s
    }

    /// Rotation from the Earth-fixed frame to the ECI frame frozen at launch,
    /// `t_since_launch_s` after launch: `R_z(ω_E t)` (§3.1). At t = 0 it is the identity.
    pub fn dcm_eci_ecef(&self, t_since_launch_s: f64) -> Dcm<Eci, Ecef> {
        Dcm::from_matrix_unchecked(rot_z(self.rotation_rate_rad_s * t_since_launch_s))
    }

    /// Earth-fixed position expressed in the ECI frame `t_since_launch_s` after launch.
    pub fn ecef_to_eci(&self, r_ecef_m: &Vector3<f64>, t_since_launch_s: f64) -> Vector3<f64> {
        self.dcm_eci_ecef(t_since_launch_s).apply(r_ecef_m)
    }

    /// ECI position at `t_since_launch_s` → Earth-fixed position.
    pub fn eci_to_ecef(&self, r_eci_m: &Vector3<f64>, t_since_launch_s: f64) -> Vector3<f64> {
        self.dcm_eci_ecef(t_since_launch_s).transpose().apply(r_eci_m)
    }

    /// Earth-relative velocity V − ω̄_E × r (no wind) of an ECI state, ECI components, m/s.
    pub fn relative_velocity_eci_m_s(
        &self,
        r_eci_m: &Vector3<f64>,
        v_eci_m_s: &Vector3<f64>,
    ) -> Vector3<f64> {
        v_eci_m_s - self.rotation_eci_rad_s().cross(r_eci_m)
    }

    /// Checks a value against the field bounds (for a caller holding a value already in the
    /// struct, e.g. after a serde round trip).
    ///
    /// # Errors
    /// As [`Earth::new`].
    pub fn validate(&self) -> Result<(), FrameError> {
        Self::new(
            self.mu_m3_s2,
            self.equatorial_radius_m,
            self.flattening,
            self.rotation_rate_rad_s,
            self.j2,
        )
        .map(|_| ())
    }
}

impl Default for Earth {
    fn default() -> Self {
        Self::WGS84
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wgs84_matches_the_defining_constants() {
        let e = Earth::WGS84;
        assert!(e.validate().is_ok());
        assert_eq!(e.eccentricity_squared(), wgs84::ECCENTRICITY_SQUARED);
        assert_eq!(e.polar_radius_m(), wgs84::POLAR_RADIUS_M);
        assert_eq!(e.scales(), Scales::earth());
        assert_eq!(Earth::default(), e);
    }

    #[test]
    fn bounds_name_the_field() {
        let bad = |mu, r, f, w, j2| Earth::new(mu, r, f, w, j2).unwrap_err();
        assert!(matches!(
            bad(3.986e5, 6.378e6, 0.0, 0.0, 0.0),
            FrameError::OutOfRange { quantity: "mu_m3_s2", .. }
        ));
        assert!(matches!(
            bad(3.986e14, 6378.0, 0.0, 0.0, 0.0),
            FrameError::OutOfRange { quantity: "equatorial_radius_m", .. }
        ));
        assert!(matches!(
            bad(3.986e14, 6.378e6, -0.1, 0.0, 0.0),
            FrameError::OutOfRange { quantity: "flattening", .. }
        ));
        assert!(matches!(
            bad(3.986e14, 6.378e6, 0.0, 0.0042, 0.0),
            FrameError::OutOfRange { quantity: "rotation_rate_rad_s", .. }
        ));
        assert!(matches!(
            bad(3.986e14, 6.378e6, 0.0, 0.0, f64::NAN),
            FrameError::NotFinite { quantity: "j2", .. }
        ));
    }

    #[test]
    fn rotation_and_frames_follow_the_rate() {
        let slow = Earth { rotation_rate_rad_s: 1e-5, ..Earth::WGS84 };
        let r = Vector3::new(7.0e6, 0.0, 0.0);
        let t = 100.0;
        let back = slow.eci_to_ecef(&slow.ecef_to_eci(&r, t), t);
        assert!((back - r).norm() < 1e-8);
        // After t the Earth-fixed X axis has turned by ω t about Z.
        let turned = slow.ecef_to_eci(&r, t);
        assert!((turned.y.atan2(turned.x) - 1e-3).abs() < 1e-15);
        let v_rel = slow.relative_velocity_eci_m_s(&r, &Vector3::zeros());
        assert!((v_rel.y + 70.0).abs() < 1e-9, "−ω × r = (0, −70, 0) m/s, got {v_rel}");
    }
}
