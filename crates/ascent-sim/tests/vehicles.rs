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
