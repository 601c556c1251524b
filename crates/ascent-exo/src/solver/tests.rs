//! Solver tests: recovery of a known control (single burn and burn–burn to a full-state
//! target), warm starts shifted in time, and the open-loop trajectory of the solution.

use super::*;
use crate::guess::forward_fill;
use crate::shooting::Layout;
use crate::shooting::tests::{FullState, exo_problem, x33, x37};

/// Recovery tolerance on the final-burn duration, s (1 ms: the end state matches to 1e-10 R₀,
/// the flat costate direction leaves the duration free at the 1e-4 s level).
const RECOVERY_DURATION_TOL_S: f64 = 1e-3;
/// Recovery tolerance on the thrust direction over the last burn, degrees.
const RECOVERY_STEERING_TOL_DEG: f64 = 0.5;

/// Propagates a known initial costate and final-burn duration with self-consistent ω and
/// returns the final state (the target) and the true unknown vector.
fn known_control(
    problem: &ExoProblem,
    t_final_s: f64,
) -> (Vector3<f64>, Vector3<f64>, DVector<f64>) {
    let setup = Setup::new(problem);
    let m = problem.arcs().len();
    let w = setup.r0.norm().powf(-1.5);
    let r_hat = setup.r0.normalize();
    let h_hat = (setup.v0 - setup.v0.dot(&r_hat) * r_hat).normalize();
    let pv = (h_hat + 0.2 * r_hat) * 0.8;
    let pr = 0.4 * w * r_hat + 0.03 * h_hat.cross(&r_hat);
    let scale = (pr.norm_squared() + w * w * pv.norm_squared()).sqrt();
    let dummy = FullState(Vector3::zeros(), Vector3::zeros());
    let mut omegas = vec![w; m];
    let t_f = t_final_s / setup.units.time_s;
    let mut z = DVector::zeros(Layout::new(&setup.arcs(&omegas, t_f)).n);
    for _ in 0..40 {
        let sys = Shooting::new(setup.r0, setup.v0, setup.arcs(&omegas, t_f), &dummy);
        z.rows_mut(0, 3).copy_from(&(pr / scale));
        z.rows_mut(3, 3).copy_from(&(pv / scale));
        let n = z.len();
        z[n - 1] = t_f;
        forward_fill(&sys, &mut z).unwrap();
        omegas = omegas_at(&sys, &z).unwrap();
    }
    let sys = Shooting::new(setup.r0, setup.v0, setup.arcs(&omegas, t_f), &dummy);
    let ev = sys.evaluate(&z, false).unwrap();
    let y = ev[m - 1].map.y1;
    (block(&y, 0), block(&y, 1), z)
}

fn x37_alone() -> ArcSpec {
    match x37() {
        ArcSpec::Burn { thrust_newton, mass_flow_kg_s, duration, .. } => ArcSpec::Burn {
            thrust_newton,
            mass_flow_kg_s,
            duration,
            jettison_before_kg: 70_000.0 - 5_443.0,
        },
        other => other,
    }
}

#[test]
fn recovers_a_known_control_single_burn_and_burn_burn() {
    // Full-state targeting with a primer-law control is ill-conditioned: over a short burn
    // (ωt ≈ 0.3 rad) the steering u ∝ cos(ωt)p_V₀ − sin(ωt)/ω p_r₀ is almost a bilinear
    // tangent law and one combination of (p_r₀, p_V₀) moves the end state by < 1e-5 per unit
    // (Jacobian condition ≈ 6e5 at the root). The costate is therefore recovered only to
    // ~1e-2 while the trajectory (burn time, steering) is recovered precisely: that is what
    // the test checks. The flat direction needs more iterations than an optimal-ascent problem.
    let mut options = SolverOptions::standard();
    options.dogleg.max_iterations = 2000;
    options.dogleg.residual_tol = 1e-10;
    for (name, problem, t_s) in [
        // X-37 alone (jettison of 64,557 kg leaves its 5,443 kg stack, exo-test-state.md)
        ("single burn", exo_problem(vec![x37_alone()]), 400.0),
        ("burn-burn", exo_problem(vec![x33(), x37()]), 320.0),
    ] {
        let (rf, vf, z_true) = known_control(&problem, t_s);
        let target = FullState(rf, vf);
        let sol = solve(&problem, &target, &options).unwrap();
        let st = sol.stats();
        // Steering of the known control, from its initial costate (eq. 15) on the last arc.
        let setup = Setup::new(&problem);
        let m = problem.arcs().len();
        let w = sol.arcs_nd[m - 1].omega();
        let y_last = if m == 1 {
            crate::node::pack(
                &setup.r0,
                &setup.v0,
                &Vector3::new(z_true[0], z_true[1], z_true[2]),
                &Vector3::new(z_true[3], z_true[4], z_true[5]),
            )
        } else {
            crate::node::Y::from_iterator(z_true.rows(6 + 12 * (m - 2), 12).iter().copied())
        };
        let mut worst_deg: f64 = 0.0;
        for i in 0..=20 {
            let dt_s = t_s * i as f64 / 20.0;
            let (_, pv) = crate::node::costate_at(
                w,
                &block(&y_last, 2),
                &block(&y_last, 3),
                dt_s / setup.units.time_s,
            );
            let u = sol.thrust_direction(sol.arcs()[m - 1].start_time_s + dt_s).unwrap();
            worst_deg = worst_deg.max(u.dot(&pv.normalize()).clamp(-1.0, 1.0).acos().to_degrees());
        }
        println!(
            "{name}: burn {:.6} s (true {t_s}), steering error {worst_deg:.2e} deg, {} iterations, {} passes, seed {}, |s| {:.1e}",
            sol.final_burn_duration_s(),
            st.n_iterations,
            st.n_passes,
            st.seed,
            st.residual_norm
        );
        assert!((sol.final_burn_duration_s() - t_s).abs() < RECOVERY_DURATION_TOL_S, "{name}");
        assert!(
            worst_deg < RECOVERY_STEERING_TOL_DEG,
            "{name}: steering differs by {worst_deg} deg"
        );
    }
}

fn case9() -> (ExoProblem, ascent_modes::Mode43) {
    let rp = (6_378_137.0 + 300_000.0) / 6_378_137.0;
    let mode =
        ascent_modes::Mode43::new(rp / 0.9, 0.1, 51.6_f64.to_radians(), Vector3::z()).unwrap();
    (exo_problem(vec![x33(), ArcSpec::Coast { max_duration_s: 600.0 }, x37()]), mode)
}

#[test]
fn warm_start_after_shift_in_every_arc_converges_fast_to_the_same_insertion() {
    let (problem, mode) = case9();
    let cold = solve(&problem, &mode, &SolverOptions::standard()).unwrap();
    let t_coast0 = cold.arcs()[1].start_time_s;
    let t_burn0 = cold.arcs()[2].start_time_s;
    // 1 s cycles are the closed-loop use; also test larger shifts inside each arc.
    for elapsed in [1.0, 40.0, t_coast0 + 0.5 * cold.arcs()[1].duration_s, t_burn0 + 100.0] {
        let p = cold.state_at(elapsed);
        let mut arcs: Vec<ArcSpec> = problem.arcs()[p.arc..].to_vec();
        let mut jettison_done = false;
        if let ArcSpec::Burn { duration: BurnDuration::Fixed { duration_s }, .. } = &mut arcs[0] {
            *duration_s -= elapsed;
        }
        if p.arc == 2
            && let ArcSpec::Burn { jettison_before_kg, .. } = &mut arcs[0]
        {
            *jettison_before_kg = 0.0;
            jettison_done = true;
        }
        if let ArcSpec::Coast { max_duration_s } = &mut arcs[0] {
            *max_duration_s -= elapsed - t_coast0;
        }
        let newp = ExoProblem::new(p.r_m, p.v_m_s, p.mass_kg, arcs).unwrap();
        let warm = solve_warm(&newp, &mode, &cold, elapsed, &SolverOptions::standard()).unwrap();
        let t_end_cold = cold.final_time_s();
        let t_end_warm = elapsed + warm.final_time_s();
        let miss = (warm.final_r_m() - cold.final_r_m()).norm();
        println!(
            "warm start at {elapsed:.2} s (arc {}, jettison done {jettison_done}): {} iterations, {} passes, insertion time {:+.4} s, mass {:+.4} kg, position {:.1} m",
            p.arc,
            warm.stats().n_iterations,
            warm.stats().n_passes,
            t_end_warm - t_end_cold,
            warm.final_mass_kg() - cold.final_mass_kg(),
            miss
        );
        // The shifted problem differs only through the per-arc linear-gravity ω (a shorter arc
        // has a different mean radius): the insertion time moves by well under a second.
        assert!((t_end_warm - t_end_cold).abs() < 0.5);
        assert!(warm.stats().n_iterations <= 12);
    }
}

#[test]
fn open_loop_trajectory_is_continuous_and_steers_along_a_unit_primer() {
    let (problem, mode) = case9();
    let sol = solve(&problem, &mode, &SolverOptions::standard()).unwrap();
    let mut last_mass = f64::INFINITY;
    let mut last = sol.state_at(0.0);
    assert!((last.r_m - problem.r_m()).norm() < 1e-6);
    let n = 2000;
    for i in 1..=n {
        let t = sol.final_time_s() * i as f64 / n as f64;
        let p = sol.state_at(t);
        // ≤ 0.3 s steps at ≤ 8 km/s: positions move less than 3 km per step, no jumps at nodes.
        assert!((p.r_m - last.r_m).norm() < 3_000.0, "jump at {t} s");
        assert!((p.v_m_s - last.v_m_s).norm() < 30.0, "velocity jump at {t} s");
        if let Some(u) = p.thrust_direction {
            assert!((u.norm() - 1.0).abs() < 1e-12);
        } else {
            assert_eq!(p.arc, 1);
        }
        assert!(p.mass_kg <= last_mass + 1e-9 || p.arc != last.arc, "mass increased");
        last_mass = p.mass_kg;
        last = p;
    }
    assert!((last.r_m - sol.final_r_m()).norm() < 1e-6);
    assert!((last.mass_kg - sol.final_mass_kg()).abs() < 1e-9);
}

#[test]
fn single_milne_panel_error_on_the_case9_solution() {
    // §7.4: "the above quadratures are sufficiently accurate for powered flight up to several
    // hundred seconds". Measured on the converged case-9 final burn (334 s): end state with one
    // panel vs the default ⌈t/30 s⌉ = 12 panels.
    let (problem, mode) = case9();
    let sol = solve(&problem, &mode, &SolverOptions::standard()).unwrap();
    let k = sol.arcs_nd.len() - 1;
    let NdArc::Burn { model, .. } = sol.arcs_nd[k] else { panic!("last arc is a burn") };
    let y0 = sol.starts[k];
    let t = sol.durations_nd[k];
    assert_eq!(model.n_sub, 12);
    let fine = BurnModel { n_sub: 48, ..model }.propagate(&y0, t, false).unwrap().y1;
    let u = Units::earth();
    let mut errors = Vec::new();
    for n in [1usize, 2, 4, 12] {
        let coarse = BurnModel { n_sub: n, ..model }.propagate(&y0, t, false).unwrap().y1;
        let dr = (block(&coarse, 0) - block(&fine, 0)).norm() * u.length_m;
        let dv = (block(&coarse, 1) - block(&fine, 1)).norm() * u.speed_m_s;
        println!(
            "case 9 final burn with {n} Milne panel(s): end-state error {dr:.4} m, {dv:.5} m/s"
        );
        errors.push((dr, dv));
    }
    // Measured: one panel (the report's eq. 21) is 69 m / 0.25 m/s off on this 334 s burn —
    // small against the km-level linear-gravity error, but not negligible for a guidance
    // target; the default 12 panels are at the millimetre level.
    assert!(
        errors[0].0 > 10.0 && errors[0].0 < 200.0,
        "regression: one-panel error {:?}",
        errors[0]
    );
    assert!(errors[3].0 < 0.01 && errors[3].1 < 1e-4, "default rule error {:?}", errors[3]);
}

#[test]
fn warm_start_with_the_wrong_arcs_is_a_typed_error() {
    let (problem, mode) = case9();
    let cold = solve(&problem, &mode, &SolverOptions::standard()).unwrap();
    // 150 s is in the final burn: a three-arc problem does not fit.
    let err = solve_warm(&problem, &mode, &cold, 150.0, &SolverOptions::standard()).unwrap_err();
    assert_eq!(err, ExoError::WarmStartMismatch { warm_arcs: 1, problem_arcs: 3 });
    assert!(matches!(
        solve_warm(&problem, &mode, &cold, f64::NAN, &SolverOptions::standard()),
        Err(ExoError::InvalidInput { quantity: "elapsed_s", .. })
    ));
}

#[test]
fn initial_costate_is_normalised_and_matches_the_trajectory() {
    let (problem, mode) = case9();
    let sol = solve(&problem, &mode, &SolverOptions::standard()).unwrap();
    let (pr, pv) = sol.initial_costate_nd();
    let w0 = sol.arcs_nd[0].omega();
    assert!((pr.norm_squared() + w0 * w0 * pv.norm_squared() - 1.0).abs() < 1e-11);
    let p0 = sol.state_at(0.0);
    assert!((p0.primer_nd - pv).norm() < 1e-15 && (p0.p_r_nd - pr).norm() < 1e-15);
    assert!((p0.thrust_direction.unwrap() - pv.normalize()).norm() < 1e-15);
}
