//! Tests of the closed-loop flights from lift-off to orbit through staging (report §10, §12).

use super::*;
use crate::config::load_mission_file;
use std::path::PathBuf;

fn mission(name: &str) -> crate::config::MissionConfig {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/missions").join(name);
    load_mission_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Ares I from the pad: the SRB's trace starts at 0 N, so the stack is held down until thrust
/// exceeds weight and never goes below the pad; the linked guidance flies the SRB with the
/// |α_t q| ≤ 500 psf-deg limit, stages at the SRB burnout and the exo guidance inserts on the
/// Table 18 conditions with no failed cycle, seamlessly across the hand-over.
#[test]
fn ares_i_flies_from_the_pad_to_orbit_through_staging() {
    let m = mission("ares-i-nominal.ron");
    assert_eq!(crate::setup::mission_kind(&m), crate::setup::MissionKind::Linked);
    let r = fly(&m, &FlyOptions::standard()).unwrap();
    assert!(r.inserted && r.verdict.feasible(), "{:?} {:?}", r.outcome, r.verdict);
    assert_eq!(r.guidance.n_failures, 0);
    let e = &r.insertion_error;
    assert!(e.dr_m.unwrap().abs() < 1.0 && e.dv_m_s.unwrap().abs() < 0.1, "{e:?}");
    assert!(e.dfpa_rad.unwrap().abs().to_degrees() < 0.01, "{e:?}");
    assert!(e.di_rad.unwrap().abs().to_degrees() < 1e-3, "{e:?}");
    let limit = r.limits.q_alpha_max_pa_rad.unwrap();
    assert!(r.peaks.max_q_alpha_pa_rad <= limit * 1.001, "{}", r.peaks.max_q_alpha_pa_rad);
    let linked = r.linked.unwrap();
    assert!((linked.junction_time_s - 125.0).abs() < 1e-6, "{}", linked.junction_time_s);
    assert!(linked.handover_plan_continuity_rad.to_degrees() < 0.05, "{linked:?}");
    // Two stages flown: the SRB to its burnout, then the J-2X to cut-off.
    assert_eq!(r.arcs.len(), 2, "{:?}", r.arcs);
    let lowest = r.trajectory.samples.iter().map(|s| s.geodetic_alt_m).fold(f64::MAX, f64::min);
    let pad = r.trajectory.samples[0].geodetic_alt_m;
    assert!(lowest >= pad - 1e-3, "sank below the pad: {lowest} < {pad}");
}

/// The same mission without the constraint flies a higher |α_t q| and delivers more mass: the
/// constraint's penalty is positive and small (report §12.2.2: ≈ 0.9 %).
#[test]
fn ares_i_constraint_costs_a_little_mass() {
    let c = fly(&mission("ares-i-nominal.ron"), &FlyOptions::standard()).unwrap();
    let u = fly(&mission("ares-i-unconstrained.ron"), &FlyOptions::standard()).unwrap();
    assert!(c.inserted && u.inserted);
    let penalty = (u.final_mass_kg - c.final_mass_kg) / u.final_mass_kg;
    assert!(penalty > 0.0 && penalty < 0.02, "penalty {penalty}");
    assert!(u.peaks.max_q_alpha_pa_rad > 5.0 * c.peaks.max_q_alpha_pa_rad);
}

/// The state of `linked_cycle_state` is the flight's own just before its cycle: running that
/// cycle reproduces the one the flight records there (the next state's record), and after
/// `replace_last_linked_solution` restores the warm start, running it again gives the same
/// solution.
#[test]
fn linked_cycle_state_runs_the_flights_own_cycle() {
    use crate::flight::Guidance;
    let m = mission("ares-i-nominal.ron");
    let opts = FlyOptions::standard();
    let mut at = linked_cycle_state(&m, &opts, 20.0).unwrap();
    assert_eq!(at.t_s, 20.0);
    assert_eq!(at.guidance.atmospheric_cycles().last().map(|c| c.t_s), Some(19.0));
    let next = linked_cycle_state(&m, &opts, 21.0).unwrap();
    let flown = *next.guidance.atmospheric_cycles().last().unwrap();
    assert_eq!(flown.t_s, 20.0);
    let prev = at.guidance.last_linked_solution().unwrap().clone();
    let rerun = |g: &mut crate::guidance::linked::LinkedGuidance| {
        g.update(at.t_s, &at.nav, &at.status).unwrap();
        let rec = *g.atmospheric_cycles().last().unwrap();
        let sol = g.replace_last_linked_solution(Some(prev.clone())).unwrap();
        (rec, sol)
    };
    let (first, sol_1) = rerun(&mut at.guidance);
    let (second, sol_2) = rerun(&mut at.guidance);
    let flown_sol = next.guidance.last_linked_solution().unwrap();
    for (rec, sol) in [(first, &sol_1), (second, &sol_2)] {
        assert_eq!(rec.kind, flown.kind);
        assert_eq!(rec.n_iterations, flown.n_iterations);
        assert_eq!(rec.cutoff_s, flown.cutoff_s);
        assert_eq!(sol.final_mass_kg(), flown_sol.final_mass_kg());
        assert_eq!(sol.endo.unknowns_nd(), flown_sol.endo.unknowns_nd());
    }
}
