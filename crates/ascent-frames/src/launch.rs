//! The launch site and the frames attached to it: launch azimuth (§3.2 eq. (1)), the ECI →
//! plumbline matrix T_EP (§3.5 eq. (3)), the launch-site NED frame (§3.3), the Earth-rotation
//! vector and the north-pole unit vector in the plumbline frame (§4.3; §9 eq. (4)), and the
//! target orbit-plane normal 1_HE (§9 eq. (14)).
//!
//! # The plumbline X axis is the *geocentric* radial
//! §3.2 says X_P is "parallel to the gravity direction at the launch site", but eq. (3) builds
//! T_EP from the geocentric latitude Φ: its first row is (cos Θ cos Φ, sin Θ cos Φ, sin Φ), the
//! geocentric radial unit vector of the site. We follow eq. (3), so X_P is along the site's
//! geocentric radius at launch (it differs from the ellipsoid normal by Φ_d − Φ_c ≈ 0.16° at
//! KSC, and from true gravity by a similar amount). The rows of T_EP are (in ECI components):
//!
//! ```text
//! X_P = up    = ( cosΘ cosΦ,  sinΘ cosΦ, sinΦ)
//! Y_P = cosAz·east − sinAz·north
//! Z_P = sinAz·east + cosAz·north            (downrange along the azimuth)
//! east  = (−sinΘ, cosΘ, 0),  north = (−sinΦ cosΘ, −sinΦ sinΘ, cosΦ)
//! ```
//!
//! Θ is the site longitude **in the ECI frame**. With the ECI X axis through Greenwich at
//! launch (§3.1) it equals the Earth-fixed longitude; callers that shift the inertial
//! longitude (e.g. exo-test-state.md) pass their own Θ to [`t_ep`].
//!
//! # Launch azimuth
//! Azimuths are measured from north, clockwise (towards east), and returned in [0, 2π).
//! The ascending branch (orbit crossed northbound) is A_z = asin(cos i / cos Φc); the descending
//! branch is A_z = π − asin(cos i / cos Φc).
//! **REPORT TYPO:** eq. (1) prints the descending branch as π/2 + asin(cos i / cos Φc); the
//! velocity heading of a descending pass is the mirror image of the ascending one about east,
//! π − asin(·). Check (exo-test-state.md): i = 28.5°, Φc = 28.29° gives 93.606° (the printed
//! formula would give 176.39°), the "93.6°" of the 28.5° family that "leaves KSC
//! east-south-east".
//! Eq. (1) is Clairaut's relation cos φ sin A = cos i, so it also gives the velocity heading
//! at any later point of the launch great circle (tested against the exo-test-state states).
//! These are inertial (non-rotating Earth) azimuths, as in the report.

use crate::dcm::{Dcm, Eci, Ned, Plumbline};
use crate::earth::Earth;
use crate::error::{FrameError, finite};
use crate::geodesy::{Geodetic, geocentric_latitude_rad};
use core::f64::consts::{FRAC_PI_2, PI, TAU};
use nalgebra::{Matrix3, Vector3};

/// Slack allowed on |cos i / cos Φc| ≤ 1 before [`FrameError::InclinationUnreachable`] (rounding
/// at i = |Φc| exactly); within it the ratio is clamped to ±1 (azimuth due east or west).
pub const AZIMUTH_RATIO_SLACK: f64 = 1e-12;

/// Iteration cap for [`LaunchSite::from_geocentric`] (the fixed point contracts by ~h/a per step).
const GEOCENTRIC_SITE_MAX_ITERATIONS: usize = 50;

/// Which crossing of the target plane the launch uses (§3.2 eq. (1)).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OrbitBranch {
    /// The vehicle crosses the site latitude going north (A_z = asin(cos i / cos Φc)).
    Ascending,
    /// The vehicle crosses the site latitude going south (A_z = π − asin(cos i / cos Φc)).
    Descending,
}

/// A launch site on the reference ellipsoid of an [`Earth`] (WGS-84 for the constructors
/// without `_on`). The site keeps its Earth: its position, velocity and heights use that body.
///
/// Invariant (checked by the constructors): finite coordinates, |latitudes| < π/2 (the
/// plumbline frame is undefined at the poles), and the geocentric and geodetic latitudes
/// describe the same point at `altitude_m`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchSite {
    longitude_rad: f64,
    geocentric_latitude_rad: f64,
    geodetic_latitude_rad: f64,
    altitude_m: f64,
    earth: Earth,
}

impl LaunchSite {
    /// Site on WGS-84 from geodetic coordinates ([`LaunchSite::from_geodetic_on`]).
    pub fn from_geodetic(
        geodetic_latitude_rad: f64,
        longitude_rad: f64,
        altitude_m: f64,
    ) -> Result<Self, FrameError> {
        Self::from_geodetic_on(&Earth::WGS84, geodetic_latitude_rad, longitude_rad, altitude_m)
    }

    /// Site from geodetic coordinates (the usual map coordinates) on `earth`'s ellipsoid. The
    /// geocentric latitude is that of the actual point at `altitude_m` (for altitude 0 it is
    /// §3.2 eq. (2)).
    ///
    /// ```text
    /// |geodetic_latitude_rad| < pi/2; longitude_rad and altitude_m finite
    /// ```
    pub fn from_geodetic_on(
        earth: &Earth,
        geodetic_latitude_rad: f64,
        longitude_rad: f64,
        altitude_m: f64,
    ) -> Result<Self, FrameError> {
        check_latitude("geodetic_latitude_rad", geodetic_latitude_rad)?;
        finite("longitude_rad", longitude_rad)?;
        finite("altitude_m", altitude_m)?;
        let r = earth.geodetic_to_ecef(&Geodetic {
            latitude_rad: geodetic_latitude_rad,
            longitude_rad,
            altitude_m,
        })?;
        Ok(Self {
            longitude_rad,
            geocentric_latitude_rad: geocentric_latitude_rad(&r),
            geodetic_latitude_rad,
            altitude_m,
            earth: *earth,
        })
    }

    /// Site on WGS-84 from its geocentric latitude ([`LaunchSite::from_geocentric_on`]).
    pub fn from_geocentric(
        geocentric_latitude_rad: f64,
        longitude_rad: f64,
        altitude_m: f64,
    ) -> Result<Self, FrameError> {
        Self::from_geocentric_on(&Earth::WGS84, geocentric_latitude_rad, longitude_rad, altitude_m)
    }

    /// Site from its geocentric latitude and its height above the ellipsoid: the geodetic
    /// latitude is found by fixed-point iteration so that the point at (Φ_d, `altitude_m`) has
    /// geocentric latitude `geocentric_latitude_rad` (for altitude 0, the inverse of eq. (2)).
    ///
    /// ```text
    /// |geocentric_latitude_rad| < pi/2; longitude_rad finite; altitude_m finite, > -1000 km
    /// ```
    pub fn from_geocentric_on(
        earth: &Earth,
        geocentric_latitude_rad: f64,
        longitude_rad: f64,
        altitude_m: f64,
    ) -> Result<Self, FrameError> {
        check_latitude("geocentric_latitude_rad", geocentric_latitude_rad)?;
        finite("longitude_rad", longitude_rad)?;
        finite("altitude_m", altitude_m)?;
        if altitude_m <= -1.0e6 {
            return Err(FrameError::OutOfRange {
                quantity: "altitude_m",
                value: altitude_m,
                allowed: "> -1e6 m",
            });
        }
        let mut phi_d = earth.geodetic_from_geocentric_latitude(geocentric_latitude_rad);
        let mut step = f64::INFINITY;
        for _ in 0..GEOCENTRIC_SITE_MAX_ITERATIONS {
            let r = earth.geodetic_to_ecef(&Geodetic {
                latitude_rad: phi_d,
                longitude_rad,
                altitude_m,
            })?;
            let miss = geocentric_latitude_rad - crate::geodesy::geocentric_latitude_rad(&r);
            step = miss.abs();
            phi_d = (phi_d + miss).clamp(-FRAC_PI_2, FRAC_PI_2);
            if step <= 1e-15 {
                return Self::from_geodetic_on(earth, phi_d, longitude_rad, altitude_m)
                    .map(|s| Self { geocentric_latitude_rad, ..s });
            }
        }
        Err(FrameError::NotConverged {
            what: "geodetic latitude of a geocentric launch site",
            n_iterations: GEOCENTRIC_SITE_MAX_ITERATIONS,
            last_step: step,
        })
    }

    /// Site on WGS-84 from an Earth-fixed position (m).
    pub fn from_ecef(r_ecef_m: &Vector3<f64>) -> Result<Self, FrameError> {
        Self::from_ecef_on(&Earth::WGS84, r_ecef_m)
    }

    /// Site on `earth` from an Earth-fixed position (m).
    pub fn from_ecef_on(earth: &Earth, r_ecef_m: &Vector3<f64>) -> Result<Self, FrameError> {
        let g = earth.ecef_to_geodetic(r_ecef_m)?;
        Self::from_geodetic_on(earth, g.latitude_rad, g.longitude_rad, g.altitude_m)
    }

    /// The body the site is on.
    pub fn earth(&self) -> &Earth {
        &self.earth
    }

    /// Earth-fixed longitude, east positive, rad (= the ECI longitude Θ at launch, §3.1).
    pub fn longitude_rad(&self) -> f64 {
        self.longitude_rad
    }
    /// Geocentric latitude Φ_c of the site point, rad.
    pub fn geocentric_latitude_rad(&self) -> f64 {
        self.geocentric_latitude_rad
    }
    /// Geodetic latitude Φ_d, rad.
    pub fn geodetic_latitude_rad(&self) -> f64 {
        self.geodetic_latitude_rad
    }
    /// Height above the reference ellipsoid, m.
    pub fn altitude_m(&self) -> f64 {
        self.altitude_m
    }

    /// Earth-fixed position of the site, m.
    pub fn position_ecef_m(&self) -> Vector3<f64> {
        // The constructor validated the coordinates, so the conversion cannot fail; fall back
        // to the analytic formula on the (impossible) error path rather than panic.
        self.earth.geodetic_to_ecef(&self.geodetic()).unwrap_or_else(|_| Vector3::zeros())
    }

    /// Geocentric radius of the site, m.
    pub fn radius_m(&self) -> f64 {
        self.position_ecef_m().norm()
    }

    /// Site position in the ECI frame frozen at launch, `t_since_launch_s` after launch (§3.1).
    pub fn position_eci_m(&self, t_since_launch_s: f64) -> Vector3<f64> {
        self.earth.ecef_to_eci(&self.position_ecef_m(), t_since_launch_s)
    }

    /// Inertial velocity of the site (fixed on the rotating Earth) in ECI at
    /// `t_since_launch_s`: ω_E × r_eci, m/s (408.6 m/s eastward at LC-39B).
    pub fn velocity_eci_m_s(&self, t_since_launch_s: f64) -> Vector3<f64> {
        self.earth.rotation_eci_rad_s().cross(&self.position_eci_m(t_since_launch_s))
    }

    /// Geodetic coordinates of the site.
    pub fn geodetic(&self) -> Geodetic {
        Geodetic {
            latitude_rad: self.geodetic_latitude_rad,
            longitude_rad: self.longitude_rad,
            altitude_m: self.altitude_m,
        }
    }

    /// Launch azimuth for `inclination_rad` from this site's geocentric latitude
    /// (see [`launch_azimuth_rad`]).
    pub fn launch_azimuth_rad(
        &self,
        inclination_rad: f64,
        branch: OrbitBranch,
    ) -> Result<f64, FrameError> {
        launch_azimuth_rad(inclination_rad, self.geocentric_latitude_rad, branch)
    }

    /// T_EP for a launch from this site at `azimuth_rad`, with Θ = the site longitude (ECI X
    /// through Greenwich at launch), §3.5 eq. (3).
    pub fn t_ep(&self, azimuth_rad: f64) -> Dcm<Plumbline, Eci> {
        t_ep(self.longitude_rad, self.geocentric_latitude_rad, azimuth_rad)
    }

    /// The launch-site NED frame at launch (§3.3), "down" along the ellipsoid normal (geodetic
    /// latitude).
    pub fn dcm_ned_eci(&self) -> Dcm<Ned, Eci> {
        dcm_ned_eci(self.longitude_rad, self.geodetic_latitude_rad)
    }

    /// NED ← plumbline for a launch at `azimuth_rad`: `dcm_ned_eci · T_EPᵀ`. It is a rotation by
    /// the azimuth about the vertical, combined with the small tilt Φ_d − Φ_c between the
    /// ellipsoid normal and the geocentric radial.
    pub fn dcm_ned_plumbline(&self, azimuth_rad: f64) -> Dcm<Ned, Plumbline> {
        self.dcm_ned_eci() * self.t_ep(azimuth_rad).transpose()
    }
}

fn check_latitude(quantity: &'static str, lat: f64) -> Result<f64, FrameError> {
    finite(quantity, lat)?;
    if lat.abs() >= FRAC_PI_2 {
        return Err(FrameError::OutOfRange {
            quantity,
            value: lat,
            allowed: "(-pi/2, pi/2) (the plumbline frame is undefined at the poles)",
        });
    }
    Ok(lat)
}

/// Launch azimuth A_z (rad, from north towards east, in [0, 2π)) that puts the launch plane at
/// inclination `inclination_rad` from geocentric latitude `geocentric_latitude_rad`,
/// §3.2 eq. (1) with the descending branch corrected (see the module doc, REPORT TYPO).
///
/// ```text
/// 0 <= inclination_rad <= pi; |geocentric_latitude_rad| < pi/2
/// ```
/// Errors: [`FrameError::InclinationUnreachable`] when |cos i / cos Φc| > 1 + 1e-12 (the
/// inclination is below the site latitude, or above π − |Φc| for retrograde orbits).
pub fn launch_azimuth_rad(
    inclination_rad: f64,
    geocentric_latitude_rad: f64,
    branch: OrbitBranch,
) -> Result<f64, FrameError> {
    finite("inclination_rad", inclination_rad)?;
    check_latitude("geocentric_latitude_rad", geocentric_latitude_rad)?;
    if !(0.0..=PI).contains(&inclination_rad) {
        return Err(FrameError::OutOfRange {
            quantity: "inclination_rad",
            value: inclination_rad,
            allowed: "[0, pi]",
        });
    }
    let ratio = inclination_rad.cos() / geocentric_latitude_rad.cos();
    if ratio.abs() > 1.0 + AZIMUTH_RATIO_SLACK {
        return Err(FrameError::InclinationUnreachable {
            inclination_rad,
            geocentric_latitude_rad,
        });
    }
    let beta = ratio.clamp(-1.0, 1.0).asin();
    let az = match branch {
        OrbitBranch::Ascending => beta,
        // REPORT TYPO: §3.2 eq. (1) prints π/2 + asin(cos i / cos Φc).
        OrbitBranch::Descending => PI - beta,
    };
    Ok(az.rem_euclid(TAU))
}

/// T_EP, ECI → plumbline, §3.5 eq. (3), from the launch-site ECI longitude Θ
/// (`inertial_longitude_rad`), geocentric latitude Φ and launch azimuth A_z.
pub fn t_ep(
    inertial_longitude_rad: f64,
    geocentric_latitude_rad: f64,
    azimuth_rad: f64,
) -> Dcm<Plumbline, Eci> {
    let (st, ct) = inertial_longitude_rad.sin_cos();
    let (sp, cp) = geocentric_latitude_rad.sin_cos();
    let (sa, ca) = azimuth_rad.sin_cos();
    Dcm::from_matrix_unchecked(Matrix3::new(
        ct * cp,
        st * cp,
        sp,
        -st * ca + ct * sp * sa,
        ct * ca + st * sp * sa,
        -cp * sa,
        -st * sa - ct * sp * ca,
        ct * sa - st * sp * ca,
        cp * ca,
    ))
}

/// North-east-down frame (§3.3) at ECI longitude `inertial_longitude_rad` and latitude
/// `latitude_rad` (pass the geodetic latitude for the ellipsoid-normal NED, the geocentric one
/// for the radial NED). Rows: north = (−sinφ cosλ, −sinφ sinλ, cosφ), east = (−sinλ, cosλ, 0),
/// down = −(cosφ cosλ, cosφ sinλ, sinφ).
pub fn dcm_ned_eci(inertial_longitude_rad: f64, latitude_rad: f64) -> Dcm<Ned, Eci> {
    let (sl, cl) = inertial_longitude_rad.sin_cos();
    let (sp, cp) = latitude_rad.sin_cos();
    Dcm::from_matrix_unchecked(Matrix3::new(
        -sp * cl,
        -sp * sl,
        cp,
        -sl,
        cl,
        0.0,
        -cp * cl,
        -cp * sl,
        -sp,
    ))
}

/// The unit vector of the Earth's north pole (ECI Z) in frame `F`: 1_NG = T_EP·(0, 0, 1) of
/// §9 eq. (4) when `dcm_f_eci` is T_EP (§6.1's 1_N). It is the third column of `dcm_f_eci`.
pub fn north_pole_in<F>(dcm_f_eci: &Dcm<F, Eci>) -> Vector3<f64> {
    dcm_f_eci.apply(&Vector3::z())
}

/// Earth rotation vector ω̄_E = ω_E·T_EP·(0, 0, 1) in frame `F` (rad/s), as used in
/// V_r = V − ω̄_E × r (§4.3, §4.4 eq. (14)), for WGS-84's ω_E ([`Earth::rotation_in`]).
pub fn earth_rotation_in<F>(dcm_f_eci: &Dcm<F, Eci>) -> Vector3<f64> {
    Earth::WGS84.rotation_in(dcm_f_eci)
}

/// Unit normal (angular-momentum direction) of the orbit plane with inclination `inclination_rad`
/// and right ascension of the ascending node `raan_rad`, in ECI: §9 eq. (14),
/// 1_HE = (sin Ω sin i, −cos Ω sin i, cos i). Rotate with T_EP for 1_HG (§9 eq. (15)).
pub fn orbit_normal_eci(inclination_rad: f64, raan_rad: f64) -> Vector3<f64> {
    let (si, ci) = inclination_rad.sin_cos();
    let (so, co) = raan_rad.sin_cos();
    Vector3::new(so * si, -co * si, ci)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dcm::rot_x;
    use crate::elements::OrbitalElements;
    use crate::geodesy::ecef_to_geodetic;
    use crate::wgs84::{EARTH_ROTATION_RATE_RAD_S, MU_M3_S2};
    use proptest::prelude::*;

    #[test]
    fn a_site_keeps_its_earth() {
        // A non-rotating sphere: the site does not move, its radius is R₀ + h, and Φc = Φd.
        let still = Earth::new(3.986e14, 6.4e6, 0.0, 0.0, 0.0).unwrap();
        let s = LaunchSite::from_geodetic_on(&still, 0.5, 0.2, 100.0).unwrap();
        assert_eq!(s.earth(), &still);
        assert!((s.radius_m() - 6_400_100.0).abs() < 1e-6);
        assert!((s.geocentric_latitude_rad() - 0.5).abs() < 1e-15);
        assert_eq!(s.velocity_eci_m_s(10.0), Vector3::zeros());
        assert_eq!(s.position_eci_m(1000.0), s.position_ecef_m());
        let g = LaunchSite::from_geocentric_on(&still, 0.5, 0.2, 100.0).unwrap();
        assert!((g.geodetic_latitude_rad() - 0.5).abs() < 1e-15);
        // WGS-84 stays the default of the short constructors.
        assert_eq!(LaunchSite::from_geodetic(0.5, 0.2, 0.0).unwrap().earth(), &Earth::WGS84);
    }

    const ROT_TOL: f64 = 1e-13;

    #[test]
    fn val_exo_test_state_azimuths() {
        // exo-test-state.md: KSC at geocentric 28.29° (taken as geocentric). The 28.5° family
        // leaves on the descending branch at "93.6°" (printed to 0.1°):
        // π − asin(cos 28.5°/cos 28.29°) = 93.6056°. (The printed eq. (1), π/2 + asin, would
        // give 176.39°.)
        const PRINTED_0_1_DEG_TOL: f64 = 0.05;
        let phi = 28.29_f64.to_radians();
        let az = launch_azimuth_rad(28.5_f64.to_radians(), phi, OrbitBranch::Descending).unwrap();
        assert!((az.to_degrees() - 93.6).abs() < PRINTED_0_1_DEG_TOL, "got {}", az.to_degrees());
        // 51.6° ascending from the pad: asin(cos 51.6°/cos 28.29°) = 44.862° (not the 45.4471°
        // of the state 1.5° downrange: the heading grows along the great circle).
        let az = launch_azimuth_rad(51.6_f64.to_radians(), phi, OrbitBranch::Ascending).unwrap();
        let expected = (51.6_f64.to_radians().cos() / phi.cos()).asin();
        assert!((az - expected).abs() < 1e-15);
        assert!((az.to_degrees() - 44.862).abs() < 1e-3, "got {}", az.to_degrees());
    }

    #[test]
    fn val_exo_test_state_velocity_azimuths_downrange() {
        // Eq. (1) is Clairaut's relation cos φ sin A = cos i, valid at every point of the launch
        // great circle. exo-test-state.md prints, for the states 1.5° downrange, (geocentric
        // latitude, velocity azimuth) in degrees to 4 decimals: dA/dφ = tan φ tan A, so a
        // 5e-5° latitude rounding moves A by up to ~1e-3° (28.5° family, A ≈ 94°).
        const AZ_TOL_DEG: f64 = 2e-3;
        for (i_deg, lat_deg, az_deg, branch) in [
            (51.6, 29.3478, 45.4471, OrbitBranch::Ascending),
            (28.5, 28.1852, 94.4092, OrbitBranch::Descending),
            (40.0, 29.0216, 61.1687, OrbitBranch::Ascending),
        ] {
            let az = launch_azimuth_rad(f64::to_radians(i_deg), f64::to_radians(lat_deg), branch)
                .unwrap()
                .to_degrees();
            assert!((az - az_deg).abs() < AZ_TOL_DEG, "i {i_deg}: got {az}, expected {az_deg}");
        }
    }

    #[test]
    fn azimuth_edge_cases() {
        let phi = 28.5_f64.to_radians();
        // i = Φc: due east on both branches.
        for b in [OrbitBranch::Ascending, OrbitBranch::Descending] {
            let az = launch_azimuth_rad(phi, phi, b).unwrap();
            assert!((az - FRAC_PI_2).abs() < 1e-6);
        }
        let err = launch_azimuth_rad(0.3, phi, OrbitBranch::Ascending).unwrap_err();
        assert!(matches!(err, FrameError::InclinationUnreachable { .. }));
        // Retrograde 100°: ascending heads north-north-west.
        let az = launch_azimuth_rad(100_f64.to_radians(), phi, OrbitBranch::Ascending).unwrap();
        assert!(az > 1.5 * PI && az < TAU);
        assert!(launch_azimuth_rad(-0.1, phi, OrbitBranch::Ascending).is_err());
        assert!(launch_azimuth_rad(0.5, FRAC_PI_2, OrbitBranch::Ascending).is_err());
    }

    #[test]
    fn launch_plane_has_requested_inclination() {
        // A velocity along Z_P at the site (both in the plumbline launch plane) has angular
        // momentum along −Y_P; its inclination must be i on both branches, and the branch
        // decides the sign of the velocity's north component.
        let phi = 28.29_f64.to_radians();
        for (i_deg, branch) in [
            (51.6, OrbitBranch::Ascending),
            (28.5, OrbitBranch::Descending),
            (40.0, OrbitBranch::Ascending),
            (40.0, OrbitBranch::Descending),
            (120.0, OrbitBranch::Ascending),
        ] {
            let i = f64::to_radians(i_deg);
            let az = launch_azimuth_rad(i, phi, branch).unwrap();
            let tep = t_ep(-1.37, phi, az);
            let r = tep.row(0).unwrap() * 7.0e6;
            let v = tep.row(2).unwrap() * 7.8e3;
            let el = OrbitalElements::from_state(&r, &v, MU_M3_S2).unwrap();
            assert!((el.inclination_rad - i).abs() < 1e-12, "i {i_deg}: {el:?}");
            let north = v.z;
            match branch {
                OrbitBranch::Ascending => assert!(north > 0.0),
                OrbitBranch::Descending => assert!(north < 0.0),
            }
            // The orbit normal from eq. (14) matches h/|h|.
            let h = r.cross(&v).normalize();
            let n = orbit_normal_eci(el.inclination_rad, el.raan_rad);
            assert!((h - n).norm() < 1e-12);
            // In the plumbline frame h is along −Y_P.
            assert!((tep.apply(&h) + Vector3::y()).norm() < 1e-12);
        }
    }

    #[test]
    fn t_ep_rows_are_up_and_downrange() {
        let (theta, phi, az) = (0.4_f64, 0.5_f64, 1.2_f64);
        let tep = t_ep(theta, phi, az);
        let up = Vector3::new(theta.cos() * phi.cos(), theta.sin() * phi.cos(), phi.sin());
        let east = Vector3::new(-theta.sin(), theta.cos(), 0.0);
        let north = up.cross(&east);
        assert!((tep.row(0).unwrap() - up).norm() < ROT_TOL);
        assert!((tep.row(2).unwrap() - (az.sin() * east + az.cos() * north)).norm() < ROT_TOL);
        // With geocentric NED: NED ← P is a pure azimuth rotation about the vertical.
        let ned = dcm_ned_eci(theta, phi);
        let ned_p = ned * tep.transpose();
        let z_p_in_ned = ned_p.apply(&Vector3::z());
        assert!((z_p_in_ned - Vector3::new(az.cos(), az.sin(), 0.0)).norm() < ROT_TOL);
        assert!((ned_p.apply(&Vector3::x()) - Vector3::new(0.0, 0.0, -1.0)).norm() < ROT_TOL);
        // Pole and Earth rate.
        let np = north_pole_in(&tep);
        assert!((np - tep.matrix() * Vector3::z()).norm() == 0.0);
        assert!((np.dot(&Vector3::x()) - phi.sin()).abs() < ROT_TOL);
        assert!((earth_rotation_in(&tep).norm() - EARTH_ROTATION_RATE_RAD_S).abs() < 1e-18);
    }

    #[test]
    fn site_constructors_agree() {
        // LC-39B, environment-and-vehicles.md §6.2: geodetic 28.627222° N, 80.620833° W →
        // geocentric 28.46567°.
        let s = LaunchSite::from_geodetic(
            28.627222_f64.to_radians(),
            (-80.620833_f64).to_radians(),
            0.0,
        )
        .unwrap();
        assert!((s.geocentric_latitude_rad().to_degrees() - 28.46567).abs() < 1e-5);
        let t = LaunchSite::from_geocentric(s.geocentric_latitude_rad(), s.longitude_rad(), 0.0)
            .unwrap();
        assert!((t.geodetic_latitude_rad() - s.geodetic_latitude_rad()).abs() < 1e-14);
        let u = LaunchSite::from_geocentric(0.49, 1.0, 3000.0).unwrap();
        assert!((geocentric_latitude_rad(&u.position_ecef_m()) - 0.49).abs() < 1e-14);
        let w = LaunchSite::from_ecef(&u.position_ecef_m()).unwrap();
        assert!((w.geodetic_latitude_rad() - u.geodetic_latitude_rad()).abs() < 1e-14);
        assert!((w.altitude_m() - 3000.0).abs() < 1e-6);
        assert!(LaunchSite::from_geodetic(FRAC_PI_2, 0.0, 0.0).is_err());
        assert!(LaunchSite::from_geodetic(0.3, f64::NAN, 0.0).is_err());
        // The surface rotation speed at LC-39B is 408.56 m/s (environment-and-vehicles.md §6.2).
        let v = earth_rotation_in(&s.t_ep(0.0)).cross(&s.t_ep(0.0).apply(&s.position_eci_m(0.0)));
        assert!((v.norm() - 408.56).abs() < 0.01, "got {}", v.norm());
        let v_eci = s.velocity_eci_m_s(0.0);
        assert!((s.t_ep(0.0).apply(&v_eci) - v).norm() < 1e-9);
        let east = s.dcm_ned_eci().apply(&v_eci);
        assert!((east.y - 408.56).abs() < 0.01 && east.x.abs() < 1e-9 && east.z.abs() < 1e-9);
        let ned_p = s.dcm_ned_plumbline(0.7);
        assert!(ned_p.orthonormality_error() < ROT_TOL);
        let tilt = (-ned_p.apply(&Vector3::x()).z).acos();
        let expect = s.geodetic_latitude_rad() - s.geocentric_latitude_rad();
        assert!((tilt - expect).abs() < 1e-9);
    }

    proptest! {
        #[test]
        fn prop_geocentric_site_round_trip(lat in -1.5..1.5f64, lon in -3.2..3.2f64, h in -500.0..10_000.0f64) {
            let s = LaunchSite::from_geocentric(lat, lon, h).unwrap();
            prop_assert!((geocentric_latitude_rad(&s.position_ecef_m()) - lat).abs() < 1e-13);
            let g = ecef_to_geodetic(&s.position_ecef_m()).unwrap();
            prop_assert!((g.altitude_m - h).abs() < 1e-6);
            prop_assert!((g.latitude_rad - s.geodetic_latitude_rad()).abs() < 1e-13);
            prop_assert!(s.geodetic_latitude_rad().abs() >= lat.abs() - 1e-15);
        }

        #[test]
        fn prop_t_ep_is_a_rotation(theta in -7.0..7.0f64, phi in -1.5..1.5f64, az in -7.0..7.0f64) {
            let tep = t_ep(theta, phi, az);
            prop_assert!(tep.orthonormality_error() < ROT_TOL);
            prop_assert!((tep.matrix().determinant() - 1.0).abs() < ROT_TOL);
            let v = Vector3::new(theta, phi, az);
            prop_assert!((tep.transpose().apply(&tep.apply(&v)) - v).norm() < 1e-12);
            // The azimuth rotates the (up, east, north) triad of A_z = 0 about X_P.
            let t0 = t_ep(theta, phi, 0.0);
            let rotated = rot_x(az) * t0.matrix();
            prop_assert!((rotated - tep.matrix()).amax() < 1e-12);
        }
    }
}
