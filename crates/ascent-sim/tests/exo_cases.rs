//! The 41 exo V&V case files agree with report Tables 6, 9 and 12 (with the report-notes.md
//! correction of cases 17-19 and 36-38) and start from the exo-test-state.md states.

use ascent_frames::OrbitalElements;
use ascent_frames::wgs84::{EQUATORIAL_RADIUS_M as R0_M, MU_M3_S2};
use ascent_sim::config::{MissionConfig, TargetSpec, load_mission_file};

use crate::support::fixture;

/// Table altitudes are printed in whole km: compare to 1 mm.
const ALT_TOL_M: f64 = 1e-3;
/// Angles and eccentricities are printed to 1-3 decimals: compare to 1e-9.
const ANGLE_TOL_RAD: f64 = 1e-9;
/// exo-test-state.md prints the osculating i to 0.1 deg and RAAN to 0.001 deg.
const OSC_I_TOL_DEG: f64 = 0.05;
const OSC_RAAN_TOL_DEG: f64 = 0.0015;

fn case(n: u32) -> MissionConfig {
    load_mission_file(&fixture(&format!("missions/exo/case-{n:02}.ron")))
        .unwrap_or_else(|e| panic!("{e}"))
}

/// Perigee altitude of an (a, e) target.
fn hp(a: f64, e: f64) -> f64 {
    a * (1.0 - e) - R0_M
}

#[test]
fn val_table6_case11_mode43_1000km_e01() {
    // Table 6: case 11, Mode 43, perigee 1000 km, e = 0.1, i = 51.6 deg, gamma_f = 0.
    match case(11).target {
        TargetSpec::Mode43 { semi_major_axis_m, eccentricity, inclination_rad } => {
            assert!((hp(semi_major_axis_m, eccentricity) - 1.0e6).abs() < ALT_TOL_M);
            assert!((eccentricity - 0.1).abs() < ANGLE_TOL_RAD);
            assert!((inclination_rad - 51.6_f64.to_radians()).abs() < ANGLE_TOL_RAD);
        }
        t => panic!("case 11 is {t:?}"),
    }
}

#[test]
fn val_table9_case33_mode51_raan250() {
    // Table 9: case 33, Mode 51, perigee 1000 km, e = 0.3, i = 51.6 deg, RAAN 250 deg.
    match case(33).target {
        TargetSpec::Mode51 { semi_major_axis_m, eccentricity, inclination_rad, raan_rad } => {
            assert!((hp(semi_major_axis_m, eccentricity) - 1.0e6).abs() < ALT_TOL_M);
            assert!((eccentricity - 0.3).abs() < ANGLE_TOL_RAD);
            assert!((inclination_rad - 51.6_f64.to_radians()).abs() < ANGLE_TOL_RAD);
            assert!((raan_rad - 250.0_f64.to_radians()).abs() < ANGLE_TOL_RAD);
        }
        t => panic!("case 33 is {t:?}"),
    }
}

#[test]
fn val_table12_case41_mode46() {
    // Table 12: case 41, Mode 46, altitude 100 km, 7000 m/s, i = 40 deg, gamma = -1 deg.
    match case(41).target {
        TargetSpec::Mode46 { radius_m, speed_m_s, inclination_rad, flight_path_angle_rad } => {
            assert!((radius_m - R0_M - 100_000.0).abs() < ALT_TOL_M);
            assert!((speed_m_s - 7000.0).abs() < 1e-9);
            assert!((inclination_rad - 40.0_f64.to_radians()).abs() < ANGLE_TOL_RAD);
            assert!((flight_path_angle_rad + 1.0_f64.to_radians()).abs() < ANGLE_TOL_RAD);
        }
        t => panic!("case 41 is {t:?}"),
    }
}

#[test]
fn val_notes_cases_17_19_and_36_38_are_circular_300_500_1000km() {
    // report-notes.md: printed 1000, 500, 500 km; burn times show 300, 500, 1000 km circular.
    for (n, alt_km) in
        [(17, 300.0), (18, 500.0), (19, 1000.0), (36, 300.0), (37, 500.0), (38, 1000.0)]
    {
        let m = case(n);
        let s = m.target.summary(&m.earth.earth);
        let (a, e) = (s.semi_major_axis_m.expect("a"), s.eccentricity.expect("e"));
        assert_eq!(e, 0.0, "case {n} circular");
        assert!((a - R0_M - alt_km * 1e3).abs() < ALT_TOL_M, "case {n}: a = {a}");
    }
}

#[test]
fn val_modes_per_table() {
    for n in 1..=41 {
        let m = case(n);
        let want = match n {
            1..=8 => "Mode 31",
            9..=19 => "Mode 43",
            20..=27 => "Mode 41",
            28..=38 => "Mode 51",
            _ => "Mode 46",
        };
        assert!(m.target.mode_name().starts_with(want), "case {n}: {}", m.target.mode_name());
        assert!(!m.enforce_last_stage_propellant, "case {n}: X-37 load not enforced");
        assert!((m.initial_mass_kg - 70_000.0).abs() < 1e-9, "case {n}: 70,000 kg");
    }
}

#[test]
fn val_exo_test_state_osculating_planes() {
    // exo-test-state.md: osculating (i, RAAN) = (51.6, 255.000), (28.5, 182.678), (40.0, 240.353);
    // 90 km, 2556.789 m/s, gamma 28.1588 deg for every family.
    for (n, i_deg, raan_deg) in [(1, 51.6, 255.000), (7, 28.5, 182.678), (41, 40.0, 240.353)] {
        let (s, _) = case(n).initial_eci_state().expect("ECI state");
        let el = OrbitalElements::from_state(&s.r_m, &s.v_m_s, MU_M3_S2).expect("elements");
        assert!((el.inclination_rad.to_degrees() - i_deg).abs() < OSC_I_TOL_DEG, "case {n}");
        assert!(
            (el.raan_rad.to_degrees() - raan_deg).abs() < OSC_RAAN_TOL_DEG,
            "case {n}: {}",
            el.raan_rad.to_degrees()
        );
        assert!((s.r_m.norm() - R0_M - 90_000.0).abs() < 0.01, "case {n}: altitude");
        assert!((s.v_m_s.norm() - 2556.789).abs() < 1e-3, "case {n}: speed");
        let gamma = (s.r_m.dot(&s.v_m_s) / (s.r_m.norm() * s.v_m_s.norm())).asin();
        assert!((gamma.to_degrees() - 28.1588).abs() < 1e-3, "case {n}: gamma");
    }
}
