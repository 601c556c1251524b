//! Integration tests of `ascent-frames`: cross-module checks against the exo-atmospheric V&V
//! initial states of `exo-test-state.md` (launch azimuth → T_EP → great-circle state →
//! spherical coordinates and osculating elements).

use ascent_frames::{
    CartesianState, Dcm, Eci, LaunchSite, OrbitBranch, OrbitalElements, Plumbline, north_pole_in,
    orbit_normal_eci, spherical::eci_to_inertial_spherical, t_ep, wgs84::MU_M3_S2,
};
use nalgebra::Vector3;

/// One exo V&V family (exo-test-state.md table).
struct Case {
    inclination_deg: f64,
    branch: OrbitBranch,
    r_eci_m: [f64; 3],
    v_eci_m_s: [f64; 3],
    raan_deg: f64,
}

/// exo-test-state.md "Common to all cases": KSC at 28.29° N, −80.85° (taken as geocentric),
/// inertial longitude shifted by +1.1012°, state 1.5° downrange on the launch great circle,
/// radius R₀ + 90 km, inertial speed 2556.789 m/s, flight-path angle 28.1588°.
const SITE_LAT_DEG: f64 = 28.29;
const SITE_LON_DEG: f64 = -80.85;
const INERTIAL_LON_SHIFT_DEG: f64 = 1.1012;
const DOWNRANGE_DEG: f64 = 1.5;
const RADIUS_M: f64 = 6_468_137.0;
const SPEED_M_S: f64 = 2556.789;
const FPA_DEG: f64 = 28.1588;

/// Position tolerance: the longitude shift is printed to 1e-4° (up to 5.6 m at 6468 km); the
/// observed misses are 1.5 m for all three families.
const POSITION_TOL_M: f64 = 5.0;
/// Velocity tolerance: 5e-5° of direction at 2557 m/s ≈ 0.002 m/s plus 5e-4 m/s speed rounding;
/// observed 0.0017–0.0019 m/s.
const VELOCITY_TOL_M_S: f64 = 0.005;

#[track_caller]
fn check(case: &Case) {
    let i = case.inclination_deg.to_radians();
    let phi = SITE_LAT_DEG.to_radians();
    let theta = (SITE_LON_DEG + INERTIAL_LON_SHIFT_DEG).to_radians();
    let az = ascent_frames::launch_azimuth_rad(i, phi, case.branch).unwrap();
    let tep: Dcm<Plumbline, Eci> = t_ep(theta, phi, az);
    let p_eci = tep.transpose();
    let d = DOWNRANGE_DEG.to_radians();
    let g = FPA_DEG.to_radians();
    // Along the launch great circle in the plumbline frame: up = (cos d, 0, sin d),
    // downrange = (−sin d, 0, cos d).
    let up_p = Vector3::new(d.cos(), 0.0, d.sin());
    let fwd_p = Vector3::new(-d.sin(), 0.0, d.cos());
    let state_p = CartesianState {
        r_m: up_p * RADIUS_M,
        v_m_s: (up_p * g.sin() + fwd_p * g.cos()) * SPEED_M_S,
    };
    let state_eci = state_p.rotated(&p_eci);
    let (r, v) = (state_eci.r_m, state_eci.v_m_s);
    let r_ref = Vector3::from(case.r_eci_m);
    let v_ref = Vector3::from(case.v_eci_m_s);
    let dr = (r - r_ref).norm();
    let dv = (v - v_ref).norm();
    eprintln!("i {}: position miss {dr:.3} m, velocity miss {dv:.5} m/s", case.inclination_deg);
    assert!(dr < POSITION_TOL_M, "i {}: position miss {dr} m", case.inclination_deg);
    assert!(dv < VELOCITY_TOL_M_S, "i {}: velocity miss {dv} m/s", case.inclination_deg);

    let el = OrbitalElements::from_state(&r, &v, MU_M3_S2).unwrap();
    assert!((el.inclination_rad - i).abs() < 1e-12, "launch plane inclination");
    let raan = el.raan_rad.to_degrees();
    eprintln!("i {}: RAAN {raan:.5} deg", case.inclination_deg);
    assert!((raan - case.raan_deg).abs() < 2e-3, "RAAN got {raan}, expected {}", case.raan_deg);
    // The plane normal of §9 eq. (14) is −Y_P; the pole 1_NG of §9 eq. (4) has
    // 1_NG·1_HG = cos i.
    let n_p = tep.apply(&orbit_normal_eci(el.inclination_rad, el.raan_rad));
    assert!((n_p + Vector3::y()).norm() < 1e-9);
    assert!((north_pole_in(&tep).dot(&n_p) - i.cos()).abs() < 1e-12);
    let sph = eci_to_inertial_spherical(&CartesianState { r_m: r, v_m_s: v }).unwrap();
    assert!((sph.altitude_m() - 90_000.0).abs() < 1e-6);
}

#[test]
fn val_exo_test_state_family_51_6() {
    check(&Case {
        inclination_deg: 51.6,
        branch: OrbitBranch::Ascending,
        r_eci_m: [1120667.7645, -5525518.7160, 3170101.4071],
        v_eci_m_s: [1629.2691, 48.1590, 1969.8560],
        raan_deg: 255.000,
    });
}

#[test]
fn val_exo_test_state_family_28_5_descending() {
    check(&Case {
        inclination_deg: 28.5,
        branch: OrbitBranch::Descending,
        r_eci_m: [1180442.4562, -5577637.5239, 3055046.8917],
        v_eci_m_s: [2435.9521, -655.2048, 417.1502],
        raan_deg: 182.678,
    });
}

#[test]
fn val_exo_test_state_family_40() {
    check(&Case {
        inclination_deg: 40.0,
        branch: OrbitBranch::Ascending,
        r_eci_m: [1151164.0051, -5537590.6641, 3137946.3541],
        v_eci_m_s: [2040.8279, -114.7567, 1535.9110],
        raan_deg: 240.353,
    });
}

#[test]
fn launch_site_t_ep_uses_greenwich_longitude() {
    let site =
        LaunchSite::from_geocentric(SITE_LAT_DEG.to_radians(), SITE_LON_DEG.to_radians(), 0.0)
            .unwrap();
    let az = site.launch_azimuth_rad(51.6_f64.to_radians(), OrbitBranch::Ascending).unwrap();
    let tep = site.t_ep(az);
    let up_eci = site.position_eci_m(0.0).normalize();
    assert!((tep.row(0).unwrap() - up_eci).norm() < 1e-14);
}
