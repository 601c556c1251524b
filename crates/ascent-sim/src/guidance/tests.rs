//! Unit tests of the guidance's command construction (the closed loop itself is tested in
//! `crates/ascent-sim/tests/exo_runs.rs` and `run/tests.rs`).

use super::*;
use crate::config::load_mission_file;
use crate::setup::exo_setup;
use std::path::PathBuf;

fn case9() -> (ExoGuidance, ExoSolution) {
    let p =
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/missions/exo/case-09.ron");
    let m = load_mission_file(&p).unwrap();
    let s = exo_setup(&m).unwrap();
    let sol = solve(&s.problem, &*s.terminal, &SolverOptions::standard()).unwrap();
    (ExoGuidance::new(s.vehicle, s.terminal, s.scales, ExoGuidanceOptions::standard()), sol)
}

/// The harmonic law is the solver's own primer: agreement to round-off over a cycle.
const DIRECTION_TOL: f64 = 1e-9;

#[test]
fn commands_follow_the_solution_law_and_schedule_events() {
    let (g, sol) = case9();
    let t0 = 10.0;
    let a = Anchored { solution: sol.clone(), t0_s: t0 };
    // In burn 1: harmonic law equal to the solution's direction over the cycle; the ignition of
    // burn 2 is scheduled at the end of the coast; no cut-off yet.
    let cmd = g.phase().command(&a, t0 + 5.0).unwrap();
    assert!(cmd.engine_on);
    assert!(matches!(cmd.direction, DirectionLaw::Harmonic { .. }));
    for dt in [0.0, 0.3, 0.7, 1.0] {
        let want = sol.thrust_direction(5.0 + dt).unwrap();
        let got = cmd.direction.direction_at(t0 + 5.0 + dt).unwrap();
        assert!((got - want).norm() < DIRECTION_TOL, "dt {dt}: {got} vs {want}");
    }
    let arcs = sol.arcs();
    let ign = t0 + arcs[2].start_time_s;
    assert_eq!(cmd.ignition_at_s, Some(ign));
    assert_eq!(cmd.cutoff_at_s, None);
    // Final burn: cut-off at the solution's final time.
    let t = arcs[2].start_time_s + 100.0;
    let cmd = g.phase().command(&a, t0 + t).unwrap();
    assert!(cmd.engine_on);
    assert_eq!(cmd.cutoff_at_s, Some(t0 + sol.final_time_s()));
    let got = cmd.direction.direction_at(t0 + t + 0.5).unwrap();
    let want = sol.thrust_direction(t + 0.5).unwrap();
    assert!((got - want).norm() < DIRECTION_TOL, "{got} vs {want}");
    // In the coast (if there is one longer than a cycle): engine off, law of burn 2.
    if arcs[1].duration_s > 2.0 {
        let t = arcs[1].start_time_s + 0.5;
        let cmd = g.phase().command(&a, t0 + t).unwrap();
        assert!(!cmd.engine_on);
        assert_eq!(cmd.ignition_at_s, Some(ign));
        let got = cmd.direction.direction_at(ign).unwrap();
        let want = sol.thrust_direction(arcs[2].start_time_s).unwrap();
        assert!((got - want).norm() < DIRECTION_TOL, "{got} vs {want}");
    }
}

/// The sensed cut-off (module doc, "Terminal phase"): a vehicle on the held plan keeps the
/// planned cut-off; one whose thrust is 1 % above the plan's reaches the missing velocity
/// 1 % sooner; samples that are not a burn in progress leave the cut-off alone.
#[test]
fn the_sensed_cutoff_follows_the_sensed_thrust() {
    use crate::flight::SimTime;
    use nalgebra::Vector3;
    // A straight burn far from gravity (μ = 0): F = 1e5 N, ṁ = 25 kg/s, v_e = 4000 m/s.
    let (f, mdot, m0) = (1.0e5, 25.0, 1.0e4);
    let ve = f / mdot;
    let nav = |t: f64, thrust_factor: f64| {
        let m = m0 - mdot * t;
        let v = thrust_factor * ve * (m0 / m).ln();
        NavState {
            t_s: t,
            time: SimTime::ZERO,
            r_eci_m: Vector3::new(7.0e6, 0.0, 0.0),
            v_eci_m_s: Vector3::new(0.0, v, 0.0),
            mass_kg: m,
        }
    };
    let cut = 20.0;
    let v_at = |t: f64| ve * (m0 / (m0 - mdot * t)).ln();
    // A straight burn: the missing velocity is the thrust Δv (scale 1).
    let plan = HeldPlan {
        v_cutoff_m_s: Vector3::new(0.0, v_at(cut), 0.0),
        delta_v_scale: 1.0,
        gravity_t_go_s: cut - 10.0,
        cutoff_s: cut,
        cutoff_radius_m: f64::NAN,
        cutoff_radial_speed_m_s: f64::NAN,
        steering: None,
    };
    let on_plan = sensed_cutoff_s(&nav(9.0, 1.0), &nav(10.0, 1.0), &plan, 0.0).unwrap();
    assert!((on_plan - cut).abs() < 1e-9, "{on_plan}");
    // 1 % more thrust (the same ṁ: a higher v_e), and 1 % more speed already at t = 10 s.
    let hot = sensed_cutoff_s(&nav(9.0, 1.01), &nav(10.0, 1.01), &plan, 0.0).unwrap();
    assert!(hot < cut && hot > cut - 0.5, "{hot}");
    let m_cut_hot = m0 - mdot * hot;
    let v_cut_hot = nav(10.0, 1.01).v_eci_m_s.y + 1.01 * ve * ((m0 - mdot * 10.0) / m_cut_hot).ln();
    assert!((v_cut_hot - v_at(cut)).abs() < 1e-6, "{v_cut_hot} vs {}", v_at(cut));
    // No mass flow between the samples (a coast), or samples 10 s apart: no correction.
    let mut coast = nav(10.0, 1.0);
    coast.mass_kg = nav(9.0, 1.0).mass_kg;
    assert!(sensed_cutoff_s(&nav(9.0, 1.0), &coast, &plan, 0.0).is_none());
    assert!(sensed_cutoff_s(&nav(0.0, 1.0), &nav(10.0, 1.0), &plan, 0.0).is_none());
}
