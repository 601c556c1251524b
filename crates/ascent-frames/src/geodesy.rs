//! Geodesy on the reference ellipsoid of an [`Earth`] (WGS-84 by default): geodetic ↔
//! geocentric latitude (§3.2 eq. (2)), geodetic (latitude, longitude, height) ↔ Earth-fixed
//! position, geodetic altitude, and the rotation between the Earth-fixed frame and the ECI frame
//! frozen at launch (§3.1).
//!
//! The `Earth` methods take the ellipsoid and rotation rate of that body; the free functions are
//! the WGS-84 shorthands ([`Earth::WGS84`]).
//!
//! # Conventions
//! - Longitudes are east-positive, rad. Latitudes are north-positive, rad, in [−π/2, π/2].
//! - The ECI frame of §3.1 coincides with ECEF at launch (t = 0, X through Greenwich) and the
//!   Earth then rotates at ω_E about Z: `r_eci = R_z(ω_E t) r_ecef` (active rotation by +ω_E t).
//! - ECEF → geodetic uses a fixed-point iteration on the latitude (the "Bowring-type" update
//!   φ ← atan2(z + e²N sin φ, p)), contracting by ≈ e² per step; it stops when the latitude
//!   step is below [`GEODETIC_LATITUDE_TOL_RAD`], at most [`GEODETIC_MAX_ITERATIONS`] steps.
//!   Because the map contracts by ≈ e², the remaining error after that step is ≈ 1e-17 rad:
//!   the result is at the f64 floor (≈ 1e-9 m at Earth radius); round trips close to < 1e-6 m
//!   (tested, −10 km to 2000 km height). The height uses h = p cos φ + z sin φ − a√(1 − e² sin²φ),
//!   which is regular at the poles.
//!
//! # References
//! - NIMA TR8350.2 (2000), §4 (geodetic ↔ Cartesian coordinates).
//! - B. R. Bowring, "Transformation from spatial to geographical coordinates", Survey Review
//!   23(181), 1976, doi:10.1179/sre.1976.23.181.323.

use crate::dcm::{Dcm, Ecef, Eci, rot_z};
use crate::earth::Earth;
use crate::error::{FrameError, finite, finite_vec};
use core::f64::consts::FRAC_PI_2;
use nalgebra::Vector3;

/// Convergence tolerance on the last latitude step of the ECEF → geodetic iteration, rad
/// (1e-15 rad ≈ 6 nm at the Earth's surface; the remaining error is ≈ e² times smaller).
pub const GEODETIC_LATITUDE_TOL_RAD: f64 = 1e-15;

/// Iteration cap of the ECEF → geodetic conversion (the contraction factor ≈ e² = 0.0067 needs
/// about 6 steps from the first guess; 20 covers points far from the surface).
pub const GEODETIC_MAX_ITERATIONS: usize = 20;

/// Geodetic coordinates on WGS-84.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude Φ_d (angle between the ellipsoid normal and the equator), rad.
    pub latitude_rad: f64,
    /// Longitude, east positive, rad.
    pub longitude_rad: f64,
    /// Height above the ellipsoid along the normal, m.
    pub altitude_m: f64,
}

impl Earth {
    /// Geocentric latitude Φ_c of a point **on the ellipsoid surface** from its geodetic
    /// latitude Φ_d, §3.2 eq. (2): tan Φ_c = (1 − e²) tan Φ_d (evaluated with atan2, so ±π/2
    /// map to ±π/2).
    pub fn geocentric_from_geodetic_latitude(&self, geodetic_latitude_rad: f64) -> f64 {
        let (s, c) = geodetic_latitude_rad.sin_cos();
        ((1.0 - self.eccentricity_squared()) * s).atan2(c)
    }

    /// Inverse of [`Earth::geocentric_from_geodetic_latitude`] (surface point):
    /// tan Φ_d = tan Φ_c/(1 − e²).
    pub fn geodetic_from_geocentric_latitude(&self, geocentric_latitude_rad: f64) -> f64 {
        let (s, c) = geocentric_latitude_rad.sin_cos();
        s.atan2((1.0 - self.eccentricity_squared()) * c)
    }

    /// Earth-fixed position (m) of geodetic coordinates (TR8350.2 eq. (4-14)):
    /// `(N + h) cos φ cos λ, (N + h) cos φ sin λ, (N(1 − e²) + h) sin φ`, N = a/√(1 − e² sin²φ).
    pub fn geodetic_to_ecef(&self, g: &Geodetic) -> Result<Vector3<f64>, FrameError> {
        finite("latitude_rad", g.latitude_rad)?;
        finite("longitude_rad", g.longitude_rad)?;
        finite("altitude_m", g.altitude_m)?;
        if g.latitude_rad.abs() > FRAC_PI_2 {
            return Err(FrameError::OutOfRange {
                quantity: "latitude_rad",
                value: g.latitude_rad,
                allowed: "[-pi/2, pi/2]",
            });
        }
        let e2 = self.eccentricity_squared();
        let (sp, cp) = g.latitude_rad.sin_cos();
        let (sl, cl) = g.longitude_rad.sin_cos();
        let n = self.prime_vertical_radius_m(sp);
        Ok(Vector3::new(
            (n + g.altitude_m) * cp * cl,
            (n + g.altitude_m) * cp * sl,
            (n * (1.0 - e2) + g.altitude_m) * sp,
        ))
    }

    /// Geodetic coordinates of an Earth-fixed position (iterated, see the module doc).
    /// Longitude in (−π, π]; at the poles (x = y = 0) the longitude is 0.
    ///
    /// Errors: non-finite input; the Earth's centre (‖r‖ < 1 m, where the latitude is
    /// undefined); no convergence (not observed for ‖r‖ ≥ 1 m).
    pub fn ecef_to_geodetic(&self, r_ecef_m: &Vector3<f64>) -> Result<Geodetic, FrameError> {
        finite_vec("r_ecef_m", r_ecef_m)?;
        if r_ecef_m.norm() < 1.0 {
            return Err(FrameError::DegenerateVector {
                what: "position within 1 m of the Earth's centre has no geodetic latitude",
            });
        }
        let e2 = self.eccentricity_squared();
        let (x, y, z) = (r_ecef_m.x, r_ecef_m.y, r_ecef_m.z);
        let p = x.hypot(y);
        let longitude_rad = y.atan2(x);
        // First guess: the geodetic latitude of the surface point with the same geocentric
        // latitude.
        let mut lat = z.atan2(p * (1.0 - e2));
        let mut last_step = f64::INFINITY;
        for _ in 0..GEODETIC_MAX_ITERATIONS {
            let s = lat.sin();
            let n = self.prime_vertical_radius_m(s);
            let next = (z + e2 * n * s).atan2(p);
            last_step = (next - lat).abs();
            lat = next;
            if last_step <= GEODETIC_LATITUDE_TOL_RAD {
                let (s, c) = lat.sin_cos();
                let altitude_m =
                    p * c + z * s - self.equatorial_radius_m * (1.0 - e2 * s * s).sqrt();
                return Ok(Geodetic { latitude_rad: lat, longitude_rad, altitude_m });
            }
        }
        Err(FrameError::NotConverged {
            what: "ECEF to geodetic latitude",
            n_iterations: GEODETIC_MAX_ITERATIONS,
            last_step,
        })
    }

    /// Height above the reference ellipsoid (m) of an Earth-fixed position. The ellipsoid is
    /// symmetric about Z, so the geodetic height (and latitude) are invariant under the
    /// ECEF ↔ ECI rotation: an ECI position at any time since launch can be passed directly
    /// (only the longitude would differ).
    pub fn geodetic_altitude_m(&self, r_ecef_m: &Vector3<f64>) -> Result<f64, FrameError> {
        Ok(self.ecef_to_geodetic(r_ecef_m)?.altitude_m)
    }

    /// Radius of curvature in the prime vertical N = a/√(1 − e² sin²φ), m.
    fn prime_vertical_radius_m(&self, sin_lat: f64) -> f64 {
        self.equatorial_radius_m / (1.0 - self.eccentricity_squared() * sin_lat * sin_lat).sqrt()
    }
}

/// [`Earth::geocentric_from_geodetic_latitude`] on WGS-84 (§3.2 eq. (2)).
pub fn geocentric_from_geodetic_latitude(geodetic_latitude_rad: f64) -> f64 {
    Earth::WGS84.geocentric_from_geodetic_latitude(geodetic_latitude_rad)
}

/// [`Earth::geodetic_from_geocentric_latitude`] on WGS-84.
pub fn geodetic_from_geocentric_latitude(geocentric_latitude_rad: f64) -> f64 {
    Earth::WGS84.geodetic_from_geocentric_latitude(geocentric_latitude_rad)
}

/// [`Earth::geodetic_to_ecef`] on WGS-84.
pub fn geodetic_to_ecef(g: &Geodetic) -> Result<Vector3<f64>, FrameError> {
    Earth::WGS84.geodetic_to_ecef(g)
}

/// [`Earth::ecef_to_geodetic`] on WGS-84.
pub fn ecef_to_geodetic(r_ecef_m: &Vector3<f64>) -> Result<Geodetic, FrameError> {
    Earth::WGS84.ecef_to_geodetic(r_ecef_m)
}

/// [`Earth::geodetic_altitude_m`] on WGS-84.
pub fn geodetic_altitude_m(r_ecef_m: &Vector3<f64>) -> Result<f64, FrameError> {
    Earth::WGS84.geodetic_altitude_m(r_ecef_m)
}

/// Geocentric latitude atan2(z, √(x² + y²)) of any position, rad (the latitude of the ECI
/// spherical coordinates, §3.1).
pub fn geocentric_latitude_rad(r_m: &Vector3<f64>) -> f64 {
    r_m.z.atan2(r_m.x.hypot(r_m.y))
}

/// [`Earth::dcm_eci_ecef`] on WGS-84: `R_z(ω_E t)` (§3.1).
pub fn dcm_eci_ecef(t_since_launch_s: f64) -> Dcm<Eci, Ecef> {
    Earth::WGS84.dcm_eci_ecef(t_since_launch_s)
}

/// Rotation Earth-fixed → ECI for an arbitrary Earth rotation angle (rad) between the ECI X
/// axis and Greenwich: `R_z(angle)`. Use it when the ECI X axis does not pass through Greenwich
/// at launch (a mission with an Earth rotation angle θ₀ at liftoff): angle = θ₀ + ω_E t. Every
/// inertial longitude is then the Earth-fixed one plus the angle (e.g. Θ of T_EP).
pub fn dcm_eci_ecef_from_angle(earth_rotation_angle_rad: f64) -> Dcm<Eci, Ecef> {
    Dcm::from_matrix_unchecked(rot_z(earth_rotation_angle_rad))
}

/// [`Earth::ecef_to_eci`] on WGS-84.
pub fn ecef_to_eci(r_ecef_m: &Vector3<f64>, t_since_launch_s: f64) -> Vector3<f64> {
    Earth::WGS84.ecef_to_eci(r_ecef_m, t_since_launch_s)
}

/// [`Earth::eci_to_ecef`] on WGS-84.
pub fn eci_to_ecef(r_eci_m: &Vector3<f64>, t_since_launch_s: f64) -> Vector3<f64> {
    Earth::WGS84.eci_to_ecef(r_eci_m, t_since_launch_s)
}

/// [`Earth::rotation_eci_rad_s`] on WGS-84: ω_E·Z, rad/s.
pub fn earth_rotation_eci_rad_s() -> Vector3<f64> {
    Earth::WGS84.rotation_eci_rad_s()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::wgs84::{EARTH_ROTATION_RATE_RAD_S, EQUATORIAL_RADIUS_M, POLAR_RADIUS_M};
    use proptest::prelude::*;

    /// Round-trip tolerance on positions, m (brief: < 1e-6 m; f64 floor at 7e6 m is ~1e-9 m).
    const ROUND_TRIP_TOL_M: f64 = 1e-6;

    #[test]
    fn another_ellipsoid_changes_every_conversion() {
        // A sphere: geodetic = geocentric, height = |r| − R₀.
        let sphere = Earth { flattening: 0.0, equatorial_radius_m: 6.4e6, ..Earth::WGS84 };
        let r = Vector3::new(3.0e6, 4.0e6, 5.0e6);
        let g = sphere.ecef_to_geodetic(&r).unwrap();
        assert!((g.altitude_m - (r.norm() - 6.4e6)).abs() < 1e-6);
        assert!((g.latitude_rad - geocentric_latitude_rad(&r)).abs() < 1e-14);
        assert_eq!(sphere.geocentric_from_geodetic_latitude(0.5), 0.5);
        // A flatter ellipsoid round-trips and differs from WGS-84.
        let flat = Earth { flattening: 1.0 / 150.0, ..Earth::WGS84 };
        let p = Geodetic { latitude_rad: 0.7, longitude_rad: -1.2, altitude_m: 12_345.0 };
        let back = flat.ecef_to_geodetic(&flat.geodetic_to_ecef(&p).unwrap()).unwrap();
        assert!((back.latitude_rad - p.latitude_rad).abs() < 1e-13);
        assert!((back.altitude_m - p.altitude_m).abs() < ROUND_TRIP_TOL_M);
        let wgs = geodetic_to_ecef(&p).unwrap();
        assert!((flat.geodetic_to_ecef(&p).unwrap() - wgs).norm() > 1.0e3);
    }

    #[test]
    fn val_lc39b_geocentric_latitude() {
        // environment-and-vehicles.md §6.2 [C]: LC-39B geodetic 28.627222° N → geocentric
        // 28.46567°, surface geocentric radius 6 373 259.9 m.
        const LAT_TOL_DEG: f64 = 1e-5; // printed to 5 decimals
        const RADIUS_TOL_M: f64 = 0.1; // printed to 0.1 m
        let phi_d = 28.627222_f64.to_radians();
        let phi_c = geocentric_from_geodetic_latitude(phi_d).to_degrees();
        assert!((phi_c - 28.46567).abs() < LAT_TOL_DEG, "got {phi_c}");
        let r = geodetic_to_ecef(&Geodetic {
            latitude_rad: phi_d,
            longitude_rad: (-80.620833_f64).to_radians(),
            altitude_m: 0.0,
        })
        .unwrap();
        assert!((r.norm() - 6_373_259.9).abs() < RADIUS_TOL_M, "got {}", r.norm());
        assert!((geocentric_latitude_rad(&r).to_degrees() - 28.46567).abs() < LAT_TOL_DEG);
        let back = geodetic_from_geocentric_latitude(phi_c.to_radians());
        assert!((back - phi_d).abs() < 1e-14);
    }

    #[test]
    fn poles_and_equator() {
        let np = ecef_to_geodetic(&Vector3::new(0.0, 0.0, POLAR_RADIUS_M + 100.0)).unwrap();
        assert!((np.latitude_rad - FRAC_PI_2).abs() < 1e-15);
        assert!((np.altitude_m - 100.0).abs() < ROUND_TRIP_TOL_M);
        let sp = ecef_to_geodetic(&Vector3::new(0.0, 0.0, -POLAR_RADIUS_M)).unwrap();
        assert!((sp.latitude_rad + FRAC_PI_2).abs() < 1e-15 && sp.altitude_m.abs() < 1e-6);
        let eq = ecef_to_geodetic(&Vector3::new(0.0, -EQUATORIAL_RADIUS_M - 5.0, 0.0)).unwrap();
        assert!(eq.latitude_rad.abs() < 1e-15 && (eq.altitude_m - 5.0).abs() < 1e-6);
        assert!((eq.longitude_rad + FRAC_PI_2).abs() < 1e-15);
        assert!(ecef_to_geodetic(&Vector3::zeros()).is_err());
        assert!(ecef_to_geodetic(&Vector3::new(f64::NAN, 0.0, 0.0)).is_err());
        assert_eq!(geocentric_from_geodetic_latitude(FRAC_PI_2), FRAC_PI_2);
    }

    #[test]
    fn earth_rotation_moves_site_eastward() {
        let r = Vector3::new(EQUATORIAL_RADIUS_M, 0.0, 0.0);
        let quarter_day_s = FRAC_PI_2 / EARTH_ROTATION_RATE_RAD_S;
        let r_eci = ecef_to_eci(&r, quarter_day_s);
        assert!((r_eci - Vector3::new(0.0, EQUATORIAL_RADIUS_M, 0.0)).norm() < 1e-6);
        assert!((eci_to_ecef(&r_eci, quarter_day_s) - r).norm() < 1e-6);
        // Velocity of the ECEF point in ECI at t = 0 is ω × r, eastward (+Y) at 465.1 m/s.
        let v = earth_rotation_eci_rad_s().cross(&r);
        assert!((v.y - 465.1).abs() < 0.1 && v.x == 0.0);
    }

    proptest! {
        #[test]
        fn prop_geodetic_ecef_round_trip(
            lat in -FRAC_PI_2..FRAC_PI_2,
            lon in -core::f64::consts::PI..core::f64::consts::PI,
            h in -10_000.0..2_000_000.0f64,
        ) {
            let g = Geodetic { latitude_rad: lat, longitude_rad: lon, altitude_m: h };
            let r = geodetic_to_ecef(&g).unwrap();
            let back = ecef_to_geodetic(&r).unwrap();
            let r2 = geodetic_to_ecef(&back).unwrap();
            prop_assert!((r2 - r).norm() < ROUND_TRIP_TOL_M, "position error {}", (r2 - r).norm());
            prop_assert!((back.altitude_m - h).abs() < ROUND_TRIP_TOL_M);
        }

        #[test]
        fn prop_latitude_conversions_invert(lat in -FRAC_PI_2..FRAC_PI_2) {
            let back = geodetic_from_geocentric_latitude(geocentric_from_geodetic_latitude(lat));
            prop_assert!((back - lat).abs() < 1e-15);
            // Geodetic latitude is never smaller in magnitude than geocentric (§3.2).
            prop_assert!(geocentric_from_geodetic_latitude(lat).abs() <= lat.abs() + 1e-16);
        }
    }
}
