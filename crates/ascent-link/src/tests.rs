//! The §10 link on the X-33 surrogate (mission i = 51.6°, no 4 g limit so that the exo part's
//! constant-thrust burn is the same vehicle): the linked extremal against the endo-only
//! extremal of the same problem, which is the free oracle here — the endo solver alone already
//! flies from the pad to orbit, so linking must reproduce it up to what the exo model leaves out
//! after τ₁ (drag, the inverse-square gravity of its linear-gravity burns).

use crate::example::{X33Link, circular_target, x33_link, x33_link_on, x33_two_stage_model};
use crate::*;
use ascent_endo::example::{ISP_VAC_S, X33Mission};
use ascent_exo::{ArcSpec, BurnDuration};

/// Standard gravity of the engine's I_sp, m/s².
const G0_M_S2: f64 = 9.80665;

fn setup() -> X33Link {
    x33_link(X33Mission::I51_6, 200.0).unwrap()
}

/// A single-stage model after τ₁ is one free full-thrust burn at the vacuum thrust and mass
/// flow T/(g₀ I_sp).
#[test]
fn single_stage_continues_as_one_free_burn() {
    let s = setup();
    let thrust = s.model.phases()[0].vacuum_thrust_newton();
    let expected = ArcSpec::Burn {
        thrust_newton: thrust,
        mass_flow_kg_s: thrust / (G0_M_S2 * ISP_VAC_S),
        duration: BurnDuration::Free,
        jettison_before_kg: 0.0,
    };
    assert_eq!(s.arcs.len(), 1);
    match (s.arcs[0], expected) {
        (
            ArcSpec::Burn {
                thrust_newton: t,
                mass_flow_kg_s: m,
                duration: d,
                jettison_before_kg: j,
            },
            ArcSpec::Burn { thrust_newton: te, mass_flow_kg_s: me, .. },
        ) => {
            assert_eq!((t, d, j), (te, BurnDuration::Free, 0.0));
            assert!((m - me).abs() < 1e-9 * me, "mass flow {m} vs {me}");
        }
        _ => panic!("not a burn"),
    }
}

/// A two-stage variant (the same engine and aero, 3 t dropped at 240 s, above 120 km): linked at
/// the staging instant and inside the second stage, the exo part starts with the drop as a
/// jettison; both linked extremals converge and are within 0.1 % of the endo-only two-stage
/// extremal in final mass.
#[test]
fn two_stage_link_at_and_after_staging() {
    const STAGING_S: f64 = 240.0;
    const DROPPED_KG: f64 = 3000.0;
    let mission = X33Mission::I51_6;
    let s = x33_link_on(x33_two_stage_model(STAGING_S, DROPPED_KG).unwrap(), mission, STAGING_S)
        .unwrap();
    let (model, init, reference) = (&s.model, &s.initial, &s.reference);
    let target = circular_target(mission).unwrap();
    for tau1 in [STAGING_S, 260.0] {
        let arcs = exo_arcs_after(model, tau1).unwrap();
        assert_eq!(arcs.len(), 1);
        let ArcSpec::Burn { jettison_before_kg, duration, .. } = arcs[0] else {
            panic!("not a burn")
        };
        assert_eq!(duration, BurnDuration::Free);
        let want = if tau1 == STAGING_S { DROPPED_KG } else { 0.0 };
        assert!((jettison_before_kg - want).abs() < 1e-6, "jettison {jettison_before_kg}");
        let start = LinkStart::Trajectory(reference);
        let l = link(model, init, start, &arcs, target.as_ref(), &LinkOptions::auto(tau1)).unwrap();
        assert_eq!(l.termination, LinkTermination::Converged, "τ₁ = {tau1} s");
        let excess = l.final_mass_kg() - reference.final_mass_kg();
        println!(
            "two-stage τ₁ {tau1} s: {} iterations, t_f {:.4} s (endo-only {:.4}), m_f {:.3} kg ({excess:+.2})",
            l.history.len(),
            l.final_time_s(),
            reference.final_time_s(),
            l.final_mass_kg()
        );
        assert!(excess.abs() < 1e-3 * reference.final_mass_kg(), "τ₁ = {tau1} s: Δm_f {excess}");
    }
    // A first stage still burning at τ₁ continues as a fixed burn before the free one.
    let arcs = exo_arcs_after(model, 220.0).unwrap();
    assert_eq!(arcs.len(), 2);
    let ArcSpec::Burn { duration, .. } = arcs[0] else { panic!("not a burn") };
    assert_eq!(duration, BurnDuration::Fixed { duration_s: 20.0 });
}

/// The link of `s` from `start`.
fn try_run_from(
    s: &X33Link,
    start: LinkStart<'_>,
    opts: &LinkOptions,
) -> Result<LinkedSolution, LinkError> {
    link(&s.model, &s.initial, start, &s.arcs, s.target.as_ref(), opts)
}

/// The link of `s` from its endo-only trajectory.
fn try_run(s: &X33Link, opts: &LinkOptions) -> Result<LinkedSolution, LinkError> {
    try_run_from(s, LinkStart::Trajectory(&s.reference), opts)
}

fn run(s: &X33Link, opts: &LinkOptions) -> LinkedSolution {
    try_run(s, opts).unwrap()
}

/// At the fixed point the state and the costate are continuous at τ₁, and the report's plain
/// relaxation (eq. 1, ε = 0.4) and its Anderson-accelerated form reach the same extremal; the
/// accelerated one in fewer iterations (measured: 8 against 29).
#[test]
fn anderson_and_plain_relaxation_reach_the_same_fixed_point() {
    let s = setup();
    let fast = run(&s, &LinkOptions::auto(200.0));
    let mut plain_opts = LinkOptions::auto(200.0);
    plain_opts.anderson_depth = 0;
    plain_opts.max_iterations = 60;
    let plain = run(&s, &plain_opts);
    for l in [&fast, &plain] {
        assert_eq!(l.termination, LinkTermination::Converged);
        let last = l.history.last().unwrap();
        assert!(last.position_change_m <= 1e-3 && last.velocity_change_m_s <= 1e-3);
        // Costate continuity: the endo part ends on the exo part's initial costate.
        let end = l.endo.nodes.last().unwrap();
        let (p_r, p_v) = l.exo.initial_costate_nd();
        let gap = (end.p_r - p_r).norm().max((end.p_v - p_v).norm());
        assert!(gap <= 1e-8 * p_v.norm(), "costate gap {gap:e}");
        assert!((end.time_s - 200.0).abs() < 1e-9);
    }
    assert!(fast.history.len() < plain.history.len(), "Anderson did not help");
    assert!((fast.final_time_s() - plain.final_time_s()).abs() < 1e-3);
    assert!((fast.final_mass_kg() - plain.final_mass_kg()).abs() < 0.01);
}

/// The linked extremal tends to the endo-only one as the vacuum part shrinks: the final-mass
/// excess (the exo model's missing drag and linear gravity over a shorter burn) decreases
/// monotonically with τ₁ and is below 0.1 % from τ₁ = 200 s (≈ 86 km, q ≈ 10 Pa) on. Measured
/// (kg, endo-only m_f 33,854.7): +19.5 (τ₁ = 200 s), +10.4 (230), +6.3 (260), +2.9 (290).
#[test]
fn linked_extremal_tends_to_the_endo_only_extremal() {
    let s = setup();
    let m_ref = s.reference.final_mass_kg();
    let mut last_excess = f64::INFINITY;
    for tau1 in [200.0, 230.0, 260.0, 290.0] {
        let l = run(&s, &LinkOptions::auto(tau1));
        assert_eq!(l.termination, LinkTermination::Converged, "τ₁ = {tau1} s");
        let excess = l.final_mass_kg() - m_ref;
        println!(
            "τ₁ {tau1} s: {} iterations, t_f {:.4} s (endo-only {:.4}), m_f {:.3} kg ({excess:+.2})",
            l.history.len(),
            l.final_time_s(),
            s.reference.final_time_s(),
            l.final_mass_kg()
        );
        assert!(excess.abs() < 1e-3 * m_ref, "τ₁ = {tau1} s: Δm_f {excess} kg");
        assert!(excess.abs() < last_excess, "τ₁ = {tau1} s: Δm_f {excess} kg did not shrink");
        assert!((l.final_time_s() - s.reference.final_time_s()).abs() < 0.2);
        last_excess = excess.abs();
    }
}

/// Options out of range are errors naming the option, never a panic.
#[test]
fn bad_options_are_reported() {
    let s = setup();
    let mut o = LinkOptions::auto(200.0);
    o.relaxation = 1.5;
    let e = try_run(&s, &o).unwrap_err();
    assert!(matches!(e, LinkError::InvalidOption { name: "relaxation", .. }), "{e}");
    let o = LinkOptions::auto(400.0);
    let e = try_run(&s, &o).unwrap_err();
    assert!(matches!(e, LinkError::JunctionOutside { .. }), "{e}");
}

/// From a junction-state guess only (no endo solution beforehand: the first endo solve is the
/// density continuation from the linear guess), off the extremal's state at τ₁ by 5 km and
/// 100 m/s, the iteration reaches the same linked extremal as from the endo-only trajectory.
#[test]
fn junction_state_guess_reaches_the_same_extremal() {
    let s = setup();
    let tau1 = 200.0;
    let from_trajectory = run(&s, &LinkOptions::auto(tau1));
    let x = s.reference.interpolated_state(tau1);
    let (r, v) = (x.position_m, x.velocity_m_s);
    let start = LinkStart::JunctionState {
        position_m: r + r.normalize() * 5_000.0,
        velocity_m_s: v - v.normalize() * 100.0,
    };
    let cold = try_run_from(&s, start, &LinkOptions::auto(tau1)).unwrap();
    println!(
        "junction-state start: {} iterations (trajectory start: {}), t_f {:.4} / {:.4} s, m_f {:.3} / {:.3} kg",
        cold.history.len(),
        from_trajectory.history.len(),
        cold.final_time_s(),
        from_trajectory.final_time_s(),
        cold.final_mass_kg(),
        from_trajectory.final_mass_kg()
    );
    assert_eq!(cold.termination, LinkTermination::Converged);
    assert!((cold.final_time_s() - from_trajectory.final_time_s()).abs() < 1e-3);
    assert!((cold.final_mass_kg() - from_trajectory.final_mass_kg()).abs() < 0.01);
    let (e0, e1) = (cold.endo.nodes.last().unwrap(), from_trajectory.endo.nodes.last().unwrap());
    assert!((e0.position_m - e1.position_m).norm() < 0.01);
}

/// Started from a converged linked solution at the same initial state, the iteration stops at
/// once: the first exo and endo solves (both warm) reproduce the junction state within δ.
#[test]
fn a_linked_solution_is_a_fixed_point() {
    let s = setup();
    let opts = LinkOptions::auto(200.0);
    let first = run(&s, &opts);
    let again = try_run_from(&s, LinkStart::Previous(&first), &opts).unwrap();
    assert_eq!(again.termination, LinkTermination::Converged);
    assert_eq!(again.history.len(), 1, "{:?}", again.history);
    assert!((again.final_mass_kg() - first.final_mass_kg()).abs() < 0.01);
}

/// The three §6.2 missions (the Ω = −104° one with its five constraints as Mode 51) link at
/// τ₁ = 230 s and land within 0.1 % of their endo-only final masses.
#[test]
fn the_three_missions_link() {
    for mission in [X33Mission::I51_6, X33Mission::I28_5, X33Mission::I51_6Raan104] {
        let s = x33_link(mission, 230.0).unwrap();
        let l = run(&s, &LinkOptions::auto(230.0));
        let excess = l.final_mass_kg() - s.reference.final_mass_kg();
        println!(
            "{mission:?}: {} iterations, t_f {:.4} s (endo-only {:.4}), m_f {:.3} kg ({excess:+.2})",
            l.history.len(),
            l.final_time_s(),
            s.reference.final_time_s(),
            l.final_mass_kg()
        );
        assert_eq!(l.termination, LinkTermination::Converged, "{mission:?}");
        assert!(excess.abs() < 1e-3 * s.reference.final_mass_kg(), "{mission:?}: {excess} kg");
    }
}
