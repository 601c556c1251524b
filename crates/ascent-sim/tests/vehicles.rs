//! Vehicle fixtures against the report's tables and the reference notes.

use ascent_models::propulsion::Propulsion;
use ascent_sim::config::{Source, VehicleConfig, load_vehicle};

use crate::support::fixture;

fn vehicle(rel: &str) -> VehicleConfig {
    let src = Source::read(&fixture(rel)).unwrap_or_else(|e| panic!("{e}"));
    load_vehicle(&src).unwrap_or_else(|e| panic!("{e}"))
}

/// Masses in the tables are printed to 0.01 kg or better.
const MASS_TOL_KG: f64 = 1e-6;

#[test]
fn val_exo_test_state_burn1_and_mdot() {
    // exo-test-state.md: mdot1 = 330.1129 kg/s, burn 1 = 81.7902 s, mdot2 = 9.044265 kg/s.
    let v = vehicle("vehicles/super-x33-x37.ron");
    let s = v.model.summary();
    assert!((s.stages[0].burn_time_s - 81.7902).abs() < 1e-4, "{}", s.stages[0].burn_time_s);
    let mdot = |k: usize| match &v.model.stages()[k].engines()[0].propulsion {
        Propulsion::Liquid(e) => e.mass_flow_kg_s(1.0),
        Propulsion::Solid(_) => f64::NAN,
    };
    assert!((mdot(0) - 330.1129).abs() < 1e-4);
    assert!((mdot(1) - 9.044265).abs() < 1e-6);
    // Table 5 sums to 5,443.05 kg for the X-37 stack.
    assert!((v.model.ignition_mass_kg(1).expect("stage 1") - 5443.05).abs() < MASS_TOL_KG);
}

#[test]
fn val_table14_rlv_masses() {
    // Table 14: lift-off 574,023 kg, second stage initial 93,725 kg (closure in the fixture).
    let v = vehicle("vehicles/rlv-two-stage.ron");
    assert!((v.model.liftoff_mass_kg() - 574_023.0).abs() < MASS_TOL_KG);
    assert!((v.model.ignition_mass_kg(1).expect("stage 1") - 93_725.0).abs() < MASS_TOL_KG);
}

#[test]
fn val_table17_ares_srb_scaled_trace() {
    // report-notes.md: RSRM trace scaled to 504,516 kg x 268.8 s x g0; Table 17 check point
    // "13,964 kN at 0.7 s". The compact table gives 13,984 kN there: 0.15 % high.
    const CHECK_POINT_TOL: f64 = 0.002; // relative; compact vs full JSBSim table
    let v = vehicle("vehicles/ares-i.ron");
    let Propulsion::Solid(c) = &v.model.stages()[0].engines()[0].propulsion else {
        panic!("first stage is solid");
    };
    let target = 504_516.0 * 268.8 * 9.80665;
    assert!((c.total_impulse_newton_s() / target - 1.0).abs() < 1e-12);
    assert!((c.total_propellant_kg() - 504_516.0).abs() < 1e-6);
    let f = c.vacuum_thrust_newton(0.7);
    assert!((f / 13_964e3 - 1.0).abs() < CHECK_POINT_TOL, "F(0.7 s) = {f} N");
    // Table 20 mean final mass 45,828 kg = J-2X stage empty + payload (by construction).
    let s = v.model.summary();
    assert!((s.stages[1].burnout_mass_kg - 45_828.0).abs() < MASS_TOL_KG);
}

#[test]
fn x33_surrogate_first_estimate() {
    // Brief/report-notes: mdot = 330.11 kg/s; launch mass 139,926 kg first estimate.
    let v = vehicle("vehicles/x33-surrogate.ron");
    assert!((v.model.liftoff_mass_kg() - 139_926.0).abs() < MASS_TOL_KG);
    let s = v.model.summary();
    // Sea-level T/W > 1 so it can lift off: T_SL = 2,303,000 - 101,325 x 5.428 N.
    assert!(s.stages[0].sea_level_thrust_to_weight > 1.0);
    assert!(v.stage_aero[0].is_some(), "X-33 surrogate flies the lifting-body table");
}

/// The `boosters` and `jettisons` fields reach the model: lift-off mass, booster summary, and
/// field-named errors (test vehicle `tests/data/strap-on-core.ron`).
#[test]
fn strap_on_boosters_and_jettisons_are_read() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/strap-on-core.ron");
    let src = Source::read(&path).unwrap_or_else(|e| panic!("{e}"));
    let v = load_vehicle(&src).unwrap_or_else(|e| panic!("{e}"));
    // core 220 t + 2 × (3 t + 24.7564 t) strap-ons + 1.5 t fairing (carried until released)
    // + upper 23 t + payload 5 t.
    let expected_kg = 220_000.0 + 2.0 * (3000.0 + 24_756.4) + 1500.0 + 23_000.0 + 5000.0;
    assert!(
        (v.model.liftoff_mass_kg() - expected_kg).abs() < MASS_TOL_KG,
        "{}",
        v.model.liftoff_mass_kg()
    );
    let stage = &v.model.stages()[0];
    assert_eq!(stage.boosters().len(), 1);
    assert_eq!(stage.boosters()[0].count, 2);
    assert_eq!(stage.jettisons().len(), 1);
    let s = v.model.summary();
    assert_eq!(s.stages[0].boosters.len(), 1, "booster summary missing");
    assert!(
        v.defaults.iter().any(|d| d.contains("boosters[0].drop = AtBurnout")),
        "{:?}",
        v.defaults
    );

    // A negative inert mass is rejected with the field path.
    let text = std::fs::read_to_string(&path).expect("read");
    let bad = text.replace("inert_mass_kg: 3000.0", "inert_mass_kg: -3000.0");
    let dir = std::env::temp_dir().join(format!("ascent-strap-on-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("tmp dir");
    let bad_path = dir.join("bad.ron");
    std::fs::write(&bad_path, bad).expect("write");
    let err = Source::read(&bad_path).and_then(|s| load_vehicle(&s)).expect_err("must fail");
    let msg = err.to_string();
    let _ = std::fs::remove_dir_all(&dir);
    assert!(msg.contains("stages[0].boosters[0].inert_mass_kg"), "{msg}");
    assert!(msg.contains("bad.ron"), "{msg}");
}
