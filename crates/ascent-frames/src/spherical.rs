//! Spherical flight-state coordinates ↔ Cartesian ECI state: radius (or altitude), speed,
//! flight-path angle, velocity azimuth, geocentric latitude and longitude — the way mission
//! files give an initial state ("altitude, speed, flight path angle, azimuth, latitude,
//! longitude and time since launch").
//!
//! # Conventions
//! ```text
//! r   = radius · (cosφ cosλ, cosφ sinλ, sinφ)            φ geocentric latitude, λ longitude
//! v   = speed · (sinγ·up + cosγ·(cosA·north + sinA·east))
//! up  = r/|r|, east = (−sinλ, cosλ, 0), north = (−sinφ cosλ, −sinφ sinλ, cosφ)
//! γ   ∈ [−π/2, π/2] above the local horizontal; A ∈ [0, 2π) from north towards east
//! ```
//! Two flavours:
//! - **inertial**: λ is the ECI longitude and (speed, γ, A) describe the inertial velocity;
//! - **Earth-relative**: λ is the Earth-fixed longitude and (speed, γ, A) describe the velocity
//!   relative to the rotating Earth, `t_since_launch_s` after launch; then
//!   r_eci = R_z(ω_E t) r_ecef and v_eci = R_z(ω_E t)(v_rel + ω_E × r_ecef) (ECI frozen at
//!   launch, §3.1).
//!
//! If the ECI X axis is not through Greenwich at launch (Earth rotation angle θ₀ at liftoff),
//! pass `t_since_launch_s + θ₀/ω_E` to the Earth-relative functions (the rotation angle is all
//! that matters), or use [`crate::geodesy::dcm_eci_ecef_from_angle`].
//!
//! "Altitude" in the report's exo test state is measured on the sphere of radius R₀
//! (exo-test-state.md): radius = R₀ + altitude. Use [`SphericalState::radius_from_altitude_m`]
//! for that, or geodesy for a geodetic altitude.
//!
//! Inverse degeneracies: on the polar axis the longitude is 0 (so east = +Y); for zero speed
//! γ = A = 0; for vertical velocity A = 0.

use crate::dcm::rot_z;
use crate::elements::CartesianState;
use crate::error::{FrameError, finite, finite_vec};
use crate::geodesy::earth_rotation_eci_rad_s;
use crate::wgs84::{EARTH_ROTATION_RATE_RAD_S, EQUATORIAL_RADIUS_M};
use core::f64::consts::{FRAC_PI_2, TAU};
use nalgebra::Vector3;

/// A point-mass state in spherical flight coordinates (conventions in the module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SphericalState {
    /// Geocentric radius, m (> 0).
    pub radius_m: f64,
    /// Speed (inertial or Earth-relative, per the function used), m/s (≥ 0).
    pub speed_m_s: f64,
    /// Flight-path angle γ above the local horizontal, rad, in [−π/2, π/2].
    pub flight_path_angle_rad: f64,
    /// Velocity azimuth A from north towards east, rad.
    pub azimuth_rad: f64,
    /// Geocentric latitude φ, rad, in [−π/2, π/2].
    pub geocentric_latitude_rad: f64,
    /// Longitude λ (inertial or Earth-fixed, per the function used), east positive, rad.
    pub longitude_rad: f64,
}

impl SphericalState {
    /// Radius R₀ + `altitude_m` on the sphere of radius R₀ = 6,378,137 m (the altitude
    /// convention of the report's exo test state).
    pub fn radius_from_altitude_m(altitude_m: f64) -> f64 {
        EQUATORIAL_RADIUS_M + altitude_m
    }

    /// Altitude above the sphere of radius R₀ = 6,378,137 m, m.
    pub fn altitude_m(&self) -> f64 {
        self.radius_m - EQUATORIAL_RADIUS_M
    }

    /// Checks the ranges listed on the fields (all finite).
    pub fn validate(&self) -> Result<(), FrameError> {
        finite("radius_m", self.radius_m)?;
        finite("speed_m_s", self.speed_m_s)?;
        finite("flight_path_angle_rad", self.flight_path_angle_rad)?;
        finite("azimuth_rad", self.azimuth_rad)?;
        finite("geocentric_latitude_rad", self.geocentric_latitude_rad)?;
        finite("longitude_rad", self.longitude_rad)?;
        let checks: [(&'static str, f64, bool, &'static str); 4] = [
            ("radius_m", self.radius_m, self.radius_m > 0.0, "> 0"),
            ("speed_m_s", self.speed_m_s, self.speed_m_s >= 0.0, ">= 0"),
            (
                "flight_path_angle_rad",
                self.flight_path_angle_rad,
                self.flight_path_angle_rad.abs() <= FRAC_PI_2,
                "[-pi/2, pi/2]",
            ),
            (
                "geocentric_latitude_rad",
                self.geocentric_latitude_rad,
                self.geocentric_latitude_rad.abs() <= FRAC_PI_2,
                "[-pi/2, pi/2]",
            ),
        ];
        for (quantity, value, ok, allowed) in checks {
            if !ok {
                return Err(FrameError::OutOfRange { quantity, value, allowed });
            }
        }
        Ok(())
    }

    /// Cartesian position and velocity in the frame of the longitude (no Earth rotation
    /// applied): the common kernel of both flavours.
    fn to_cartesian_local(self) -> Result<CartesianState, FrameError> {
        self.validate()?;
        let (up, east, north) = local_basis(self.geocentric_latitude_rad, self.longitude_rad);
        let (sg, cg) = self.flight_path_angle_rad.sin_cos();
        let (sa, ca) = self.azimuth_rad.sin_cos();
        Ok(CartesianState {
            r_m: up * self.radius_m,
            v_m_s: (up * sg + (north * ca + east * sa) * cg) * self.speed_m_s,
        })
    }
}

/// ECI state from inertial spherical coordinates (λ = ECI longitude, inertial velocity).
pub fn inertial_spherical_to_eci(s: &SphericalState) -> Result<CartesianState, FrameError> {
    s.to_cartesian_local()
}

/// ECI state from Earth-relative spherical coordinates (λ = Earth-fixed longitude, velocity
/// relative to the rotating Earth) at `t_since_launch_s` after launch.
pub fn earth_relative_spherical_to_eci(
    s: &SphericalState,
    t_since_launch_s: f64,
) -> Result<CartesianState, FrameError> {
    finite("t_since_launch_s", t_since_launch_s)?;
    let earth = crate::earth::Earth::WGS84;
    earth.earth_relative_spherical_to_eci(s, earth.rotation_rate_rad_s * t_since_launch_s)
}

impl crate::earth::Earth {
    /// ECI state from Earth-relative spherical coordinates (λ Earth-fixed, velocity relative
    /// to this body's rotating surface) when the Earth-fixed X axis is at
    /// `earth_rotation_angle_rad` from the ECI X axis (θ₀ + ω_E t). The radius is geocentric;
    /// [`SphericalState::radius_from_altitude_m`] is the WGS-84 shorthand for R₀ + h.
    pub fn earth_relative_spherical_to_eci(
        &self,
        s: &SphericalState,
        earth_rotation_angle_rad: f64,
    ) -> Result<CartesianState, FrameError> {
        finite("earth_rotation_angle_rad", earth_rotation_angle_rad)?;
        let ecef = s.to_cartesian_local()?;
        let rot = rot_z(earth_rotation_angle_rad);
        let v_inertial_ecef = ecef.v_m_s + self.rotation_eci_rad_s().cross(&ecef.r_m);
        Ok(CartesianState { r_m: rot * ecef.r_m, v_m_s: rot * v_inertial_ecef })
    }
}

/// Inertial spherical coordinates of an ECI state (inverse of [`inertial_spherical_to_eci`]).
/// Error for non-finite input or r = 0.
pub fn eci_to_inertial_spherical(state: &CartesianState) -> Result<SphericalState, FrameError> {
    cartesian_to_spherical(&state.r_m, &state.v_m_s)
}

/// Earth-relative spherical coordinates of an ECI state at `t_since_launch_s` after launch
/// (inverse of [`earth_relative_spherical_to_eci`]).
pub fn eci_to_earth_relative_spherical(
    state: &CartesianState,
    t_since_launch_s: f64,
) -> Result<SphericalState, FrameError> {
    finite("t_since_launch_s", t_since_launch_s)?;
    let rot_t = rot_z(EARTH_ROTATION_RATE_RAD_S * t_since_launch_s).transpose();
    let r_ecef = rot_t * state.r_m;
    let v_rel_ecef = rot_t * state.v_m_s - earth_rotation_eci_rad_s().cross(&r_ecef);
    cartesian_to_spherical(&r_ecef, &v_rel_ecef)
}

/// Earth-relative velocity V_r = V − ω̄_E × r (no wind) of an ECI state, in ECI components, m/s
/// (§4.3; add −V_w for §4.4 eq. (14)).
pub fn earth_relative_velocity_eci_m_s(
    r_eci_m: &Vector3<f64>,
    v_eci_m_s: &Vector3<f64>,
) -> Vector3<f64> {
    v_eci_m_s - earth_rotation_eci_rad_s().cross(r_eci_m)
}

fn cartesian_to_spherical(
    r: &Vector3<f64>,
    v: &Vector3<f64>,
) -> Result<SphericalState, FrameError> {
    finite_vec("r_m", r)?;
    finite_vec("v_m_s", v)?;
    let radius_m = r.norm();
    if radius_m == 0.0 {
        return Err(FrameError::DegenerateVector {
            what: "position is zero: no latitude or longitude",
        });
    }
    let geocentric_latitude_rad = r.z.atan2(r.x.hypot(r.y));
    let longitude_rad = r.y.atan2(r.x);
    let (up, east, north) = local_basis(geocentric_latitude_rad, longitude_rad);
    let (vu, ve, vn) = (v.dot(&up), v.dot(&east), v.dot(&north));
    let flight_path_angle_rad = vu.atan2(ve.hypot(vn));
    let azimuth_rad = ve.atan2(vn).rem_euclid(TAU);
    Ok(SphericalState {
        radius_m,
        speed_m_s: v.norm(),
        flight_path_angle_rad,
        azimuth_rad: if azimuth_rad >= TAU { 0.0 } else { azimuth_rad },
        geocentric_latitude_rad,
        longitude_rad,
    })
}

/// Local (up, east, north) unit vectors at geocentric latitude φ and longitude λ.
fn local_basis(lat_rad: f64, lon_rad: f64) -> (Vector3<f64>, Vector3<f64>, Vector3<f64>) {
    let (sp, cp) = lat_rad.sin_cos();
    let (sl, cl) = lon_rad.sin_cos();
    (
        Vector3::new(cp * cl, cp * sl, sp),
        Vector3::new(-sl, cl, 0.0),
        Vector3::new(-sp * cl, -sp * sl, cp),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use core::f64::consts::PI;
    use proptest::prelude::*;

    #[test]
    fn val_exo_test_state_spherical() {
        // exo-test-state.md, 51.6° / 28.5° / 40° families: ECI state and the printed
        // (velocity azimuth, geocentric latitude, inertial longitude) in degrees (4 decimals),
        // altitude 90 km on the R₀ sphere, speed 2556.789 m/s, γ 28.1588°.
        const DEG_TOL: f64 = 1e-4; // printed to 4 decimals
        const ALT_TOL_M: f64 = 0.01;
        const SPEED_TOL_M_S: f64 = 1e-3;
        let cases = [
            (
                [1120667.7645, -5525518.7160, 3170101.4071],
                [1629.2691, 48.1590, 1969.8560],
                45.4471,
                29.3478,
                -78.5350,
            ),
            (
                [1180442.4562, -5577637.5239, 3055046.8917],
                [2435.9521, -655.2048, 417.1502],
                94.4092,
                28.1852,
                -78.0503,
            ),
            (
                [1151164.0051, -5537590.6641, 3137946.3541],
                [2040.8279, -114.7567, 1535.9110],
                61.1687,
                29.0216,
                -78.2565,
            ),
        ];
        for (r, v, az, lat, lon) in cases {
            let st = CartesianState { r_m: Vector3::from(r), v_m_s: Vector3::from(v) };
            let s = eci_to_inertial_spherical(&st).unwrap();
            assert!((s.altitude_m() - 90_000.0).abs() < ALT_TOL_M, "alt {}", s.altitude_m());
            assert!((s.speed_m_s - 2556.789).abs() < SPEED_TOL_M_S);
            assert!((s.flight_path_angle_rad.to_degrees() - 28.1588).abs() < DEG_TOL);
            assert!(
                (s.azimuth_rad.to_degrees() - az).abs() < DEG_TOL,
                "az {}",
                s.azimuth_rad.to_degrees()
            );
            assert!((s.geocentric_latitude_rad.to_degrees() - lat).abs() < DEG_TOL);
            assert!((s.longitude_rad.to_degrees() - lon).abs() < DEG_TOL);
            // And forward: rebuilding from the printed numbers lands within their rounding
            // (1e-4° ≈ 11 m in position, ≈ 0.005 m/s in velocity direction).
            let fwd = inertial_spherical_to_eci(&SphericalState {
                radius_m: SphericalState::radius_from_altitude_m(90_000.0),
                speed_m_s: 2556.789,
                flight_path_angle_rad: 28.1588_f64.to_radians(),
                azimuth_rad: az.to_radians(),
                geocentric_latitude_rad: lat.to_radians(),
                longitude_rad: lon.to_radians(),
            })
            .unwrap();
            assert!(
                (fwd.r_m - st.r_m).norm() < 20.0,
                "position miss {}",
                (fwd.r_m - st.r_m).norm()
            );
            assert!(
                (fwd.v_m_s - st.v_m_s).norm() < 0.02,
                "velocity miss {}",
                (fwd.v_m_s - st.v_m_s).norm()
            );
        }
    }

    #[test]
    fn earth_relative_at_the_pad() {
        // A vehicle at rest on the equator at launch moves east at ω_E R₀ = 465.10 m/s inertially.
        let s = SphericalState {
            radius_m: EQUATORIAL_RADIUS_M,
            speed_m_s: 0.0,
            flight_path_angle_rad: 0.0,
            azimuth_rad: 0.0,
            geocentric_latitude_rad: 0.0,
            longitude_rad: 0.0,
        };
        let st = earth_relative_spherical_to_eci(&s, 0.0).unwrap();
        assert!((st.v_m_s - Vector3::new(0.0, 465.101, 0.0)).norm() < 1e-3);
        let inertial = eci_to_inertial_spherical(&st).unwrap();
        assert!((inertial.azimuth_rad - PI / 2.0).abs() < 1e-12);
        let back = eci_to_earth_relative_spherical(&st, 0.0).unwrap();
        assert!(back.speed_m_s < 1e-9);
        assert!(earth_relative_velocity_eci_m_s(&st.r_m, &st.v_m_s).norm() < 1e-9);
        assert!(inertial_spherical_to_eci(&SphericalState { radius_m: -1.0, ..s }).is_err());
        assert!(
            inertial_spherical_to_eci(&SphericalState { flight_path_angle_rad: 2.0, ..s }).is_err()
        );
        assert!(
            eci_to_inertial_spherical(&CartesianState {
                r_m: Vector3::zeros(),
                v_m_s: Vector3::x()
            })
            .is_err()
        );
    }

    proptest! {
        #[test]
        fn prop_spherical_cartesian_round_trip(
            radius in 6.3e6..4.0e7f64, speed in 1.0..11_000.0f64, gamma in -1.5..1.5f64,
            az in 0.0..TAU, lat in -1.5..1.5f64, lon in -PI + 1e-9..PI, t in 0.0..2000.0f64,
        ) {
            let s = SphericalState { radius_m: radius, speed_m_s: speed, flight_path_angle_rad: gamma,
                azimuth_rad: az, geocentric_latitude_rad: lat, longitude_rad: lon };
            let st = inertial_spherical_to_eci(&s).unwrap();
            let b = eci_to_inertial_spherical(&st).unwrap();
            prop_assert!((b.radius_m - radius).abs() < 1e-8 * radius);
            prop_assert!((b.speed_m_s - speed).abs() < 1e-9 * speed.max(1.0));
            prop_assert!((b.flight_path_angle_rad - gamma).abs() < 1e-9);
            prop_assert!((b.geocentric_latitude_rad - lat).abs() < 1e-12);
            prop_assert!((b.longitude_rad - lon).abs() < 1e-12);
            let daz = (b.azimuth_rad - az + PI).rem_euclid(TAU) - PI;
            prop_assert!(daz.abs() < 1e-8);
            // Earth-relative flavour.
            let st2 = earth_relative_spherical_to_eci(&s, t).unwrap();
            let b2 = eci_to_earth_relative_spherical(&st2, t).unwrap();
            prop_assert!((b2.speed_m_s - speed).abs() < 1e-8 * speed.max(1.0));
            prop_assert!((b2.flight_path_angle_rad - gamma).abs() < 1e-8);
            prop_assert!((b2.longitude_rad - lon).abs() < 1e-12);
            let daz2 = (b2.azimuth_rad - az + PI).rem_euclid(TAU) - PI;
            prop_assert!(daz2.abs() < 1e-7);
            prop_assert!(st2.r_m.norm() - radius < 1e-6 * radius);
        }
    }
}
