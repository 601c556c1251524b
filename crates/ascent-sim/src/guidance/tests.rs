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
    (ExoGuidance::new(s.vehicle, s.terminal, ExoGuidanceOptions::standard()), sol)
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
