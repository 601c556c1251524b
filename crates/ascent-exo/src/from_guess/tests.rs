//! Tests of the guess entry point: validation errors naming the field and range, a solution's
//! own guess converging back at once, small perturbations of case 9's optimum converging back
//! (property test), and the safeguard's path record.

use super::*;
use crate::safeguard::{SolvePath, solve_guarded};
use crate::shooting::tests::{exo_problem, x33, x37};
use crate::solver::solve;
use proptest::prelude::*;

/// Report case 9 (Table 6): Mode 43, perigee 300 km, e = 0.1, i = 51.6°, burn–coast–burn.
pub(crate) fn case9() -> (ExoProblem, ascent_modes::Mode43) {
    let rp = (6_378_137.0 + 300_000.0) / 6_378_137.0;
    let mode =
        ascent_modes::Mode43::new(rp / 0.9, 0.1, 51.6_f64.to_radians(), Vector3::z()).unwrap();
    (exo_problem(vec![x33(), ArcSpec::Coast { max_duration_s: 600.0 }, x37()]), mode)
}

fn case9_solution() -> (ExoProblem, ascent_modes::Mode43, ExoSolution) {
    let (p, m) = case9();
    let s = crate::solver::solve(&p, &m, &SolverOptions::standard()).unwrap();
    (p, m, s)
}

/// Rotates `v` by `angle` (rad) about the unit axis ⟂ to v at azimuth `phi` (rad).
fn rotate(v: &Vector3<f64>, angle: f64, phi: f64) -> Vector3<f64> {
    let n = v.normalize();
    let a = n.cross(&Vector3::z()).normalize();
    let b = n.cross(&a);
    let axis = phi.cos() * a + phi.sin() * b;
    nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(axis), angle) * v
}

#[test]
fn invalid_guesses_are_typed_errors_naming_field_and_range() {
    let (p, _m, s) = case9_solution();
    let good = s.to_guess();
    assert_eq!(validate_guess(&p, &good), Ok(()));
    let check = |f: &dyn Fn(&mut ExoGuess)| {
        let mut g = good.clone();
        f(&mut g);
        validate_guess(&p, &g).unwrap_err()
    };
    assert_eq!(
        check(&|g| g.coast_durations_s.clear()),
        ExoError::InvalidGuess(GuessError::CoastCount { expected: 1, got: 0 })
    );
    let range = |e: ExoError| match e {
        ExoError::InvalidGuess(GuessError::OutOfRange { field, index, min, max, .. }) => {
            (field, index, min, max)
        }
        other => panic!("{other:?}"),
    };
    assert_eq!(
        range(check(&|g| g.coast_durations_s[0] = -1.0)),
        ("coast_durations_s", 0, 0.0, 600.0)
    );
    assert_eq!(
        range(check(&|g| g.coast_durations_s[0] = 601.0)),
        ("coast_durations_s", 0, 0.0, 600.0)
    );
    // Burn-out of the X-37 stage: 5,443 kg / 9.044265 kg/s = 601.8 s.
    let (f, i, lo, hi) = range(check(&|g| g.final_burn_s = 0.0));
    assert_eq!((f, i, lo), ("final_burn_s", 0, 0.0));
    assert!((hi - 5_443.0 / 9.044265).abs() < 1e-3, "{hi}");
    assert_eq!(range(check(&|g| g.final_burn_s = 700.0)).0, "final_burn_s");
    assert_eq!(range(check(&|g| g.final_burn_s = f64::NAN)).0, "final_burn_s");
    assert_eq!(range(check(&|g| g.primer_eci = Vector3::zeros())).0, "|primer_eci|");
    assert_eq!(
        range(check(&|g| g.primer_eci.y = f64::INFINITY)),
        ("primer_eci", 1, -f64::INFINITY, f64::INFINITY)
    );
    assert_eq!(range(check(&|g| g.primer_rate_eci_per_s.z = f64::NAN)).0, "primer_rate_eci_per_s");
    let pi = std::f64::consts::PI;
    let none = GuessAccuracy::none();
    for (acc, field, min, max) in [
        (
            GuessAccuracy { final_burn_rel: -0.1, ..none },
            "accuracy.final_burn_rel",
            0.0,
            f64::INFINITY,
        ),
        (
            GuessAccuracy { final_burn_rel: f64::NAN, ..none },
            "accuracy.final_burn_rel",
            0.0,
            f64::INFINITY,
        ),
        (GuessAccuracy { primer_angle_rad: 4.0, ..none }, "accuracy.primer_angle_rad", 0.0, pi),
        (GuessAccuracy { coast_rel: -1.0, ..none }, "accuracy.coast_rel", 0.0, f64::INFINITY),
        (
            GuessAccuracy { coast_floor_s: f64::NAN, ..none },
            "accuracy.coast_floor_s",
            0.0,
            f64::INFINITY,
        ),
        (
            GuessAccuracy { primer_rate_angle_rad: -1.0, ..none },
            "accuracy.primer_rate_angle_rad",
            0.0,
            pi,
        ),
        (
            GuessAccuracy { primer_rate_norm_factor: 0.5, ..none },
            "accuracy.primer_rate_norm_factor",
            1.0,
            f64::INFINITY,
        ),
    ] {
        assert_eq!(range(check(&|g| g.accuracy = Some(acc))), (field, 0, min, max));
    }
    let mut g = good.clone();
    g.accuracy = Some(none);
    assert_eq!(validate_guess(&p, &g), Ok(()));
    g.accuracy = Some(GuessAccuracy {
        final_burn_rel: 0.0,
        primer_angle_rad: 0.0,
        primer_rate_angle_rad: 0.0,
        primer_rate_norm_factor: 1.0,
        coast_rel: 0.0,
        coast_floor_s: 0.0,
    });
    assert_eq!(validate_guess(&p, &g), Ok(()));
    // solve_from_guess and the guarded solve reject the same way, without a fallback.
    let (p, m) = case9();
    let mut bad = good.clone();
    bad.final_burn_s = -5.0;
    let opts = SolverOptions::standard();
    assert!(matches!(solve_from_guess(&p, &m, &bad, &opts), Err(ExoError::InvalidGuess(_))));
    assert!(matches!(solve_guarded(&p, &m, &bad, &opts), Err(ExoError::InvalidGuess(_))));
}

#[test]
fn own_guess_reproduces_the_solution_in_at_most_two_iterations() {
    let (p, m, s) = case9_solution();
    let g = s.to_guess();
    // The guess is scale-free: any positive length of primer_eci gives the same solve.
    let mut g2 = g.clone();
    g2.primer_eci *= 37.0;
    for guess in [g, g2] {
        let r = solve_from_guess(&p, &m, &guess, &SolverOptions::standard()).unwrap();
        assert!(r.stats().n_iterations <= 2, "{:?}", r.stats());
        assert!((r.final_burn_duration_s() - s.final_burn_duration_s()).abs() < 1e-6);
        // The coast is the least determined unknown (≈ 1e-4 s from the ω fixed point).
        assert!((r.coast_durations_s()[0] - s.coast_durations_s()[0]).abs() < 1e-3);
        assert!(
            (r.final_r_m() - s.final_r_m()).norm() < 2.0,
            "{}",
            (r.final_r_m() - s.final_r_m()).norm()
        );
        let (pr_a, pv_a) = r.initial_costate_nd();
        let (pr_b, pv_b) = s.initial_costate_nd();
        assert!(
            (pr_a - pr_b).norm() + (pv_a - pv_b).norm() < 1e-5,
            "{}",
            (pr_a - pr_b).norm() + (pv_a - pv_b).norm()
        );
    }
}

#[test]
fn guarded_solve_takes_the_guess_path_from_a_good_guess_and_falls_back_when_it_fails() {
    let (p, m, s) = case9_solution();
    let opts = SolverOptions::standard();
    let r = solve_guarded(&p, &m, &s.to_guess(), &opts).unwrap();
    assert_eq!(r.path, SolvePath::Guess);
    assert_eq!(r.solution, solve_from_guess(&p, &m, &s.to_guess(), &opts).unwrap());
    // A guess the dog-leg cannot solve in a 5-iteration budget (primer pointing down, 30 s
    // final burn); the cold start, with the same budget per seed, is continued to 200.
    let r_hat = p.r_m().normalize();
    let bad = ExoGuess {
        primer_eci: -r_hat,
        primer_rate_eci_per_s: Vector3::zeros(),
        coast_durations_s: vec![500.0],
        final_burn_s: 30.0,
        accuracy: None,
    };
    let short =
        SolverOptions { dogleg: crate::DoglegOptions { max_iterations: 5, ..opts.dogleg }, ..opts };
    assert!(solve_from_guess(&p, &m, &bad, &short).is_err());
    let cold = solve(&p, &m, &short);
    match (solve_guarded(&p, &m, &bad, &short), cold) {
        (Ok(g), Ok(cold)) => {
            assert!(matches!(
                g.path,
                SolvePath::ColdStart { rejection: crate::GuessRejection::Failed(_) }
            ));
            assert_eq!(g.solution, cold);
        }
        // Same budget for the cold start: if it fails too, the error is returned.
        (Err(_), Err(_)) => {}
        (g, c) => panic!("{g:?} vs {c:?}"),
    }
}

#[test]
fn a_root_the_guess_s_stated_accuracy_excludes_is_compared_with_the_cold_start() {
    // Case 9's optimum as the guess but with the final burn guessed at 0.7 × the optimum's and
    // the initial primer turned by 10°. Its solve returns the optimum (t_opt = t_guess/0.7).
    let (p, m, s) = case9_solution();
    let opts = SolverOptions::standard();
    let mut g = s.to_guess();
    g.final_burn_s *= 0.7;
    g.primer_eci = rotate(&g.primer_eci, 10f64.to_radians(), 0.3);
    let raw = solve_from_guess(&p, &m, &g, &opts).unwrap();
    assert!((raw.final_burn_duration_s() - s.final_burn_duration_s()).abs() < 1e-6);
    let none = GuessAccuracy::none();
    let true_bounds = GuessAccuracy {
        final_burn_rel: 0.35,
        primer_angle_rad: 11f64.to_radians(),
        // The solve from the altered guess returns the optimum's rate to ≈ 1e-6 relative.
        primer_rate_angle_rad: 1e-4,
        primer_rate_norm_factor: 1.0 + 1e-4,
        coast_rel: 0.0,
        coast_floor_s: 1e-3,
    };
    assert!(true_bounds.admits(&g, &raw));
    assert!(none.admits(&g, &raw));
    // Bounds the optimum satisfies: accepted without a cold start.
    g.accuracy = Some(true_bounds);
    assert_eq!(solve_guarded(&p, &m, &g, &opts).unwrap().path, SolvePath::Guess);
    // Each bound, made false on its own, excludes the root: the cold start is run; it finds
    // the same extremal (final masses within MASS_TIE_KG), and the guess's root is kept.
    for wrong in [
        GuessAccuracy { final_burn_rel: 0.1, ..true_bounds },
        GuessAccuracy { primer_angle_rad: 9f64.to_radians(), ..true_bounds },
        GuessAccuracy { final_burn_rel: 2.0, primer_angle_rad: 9f64.to_radians(), ..none },
    ] {
        assert!(!wrong.admits(&g, &raw), "{wrong:?}");
        g.accuracy = Some(wrong);
        let r = solve_guarded(&p, &m, &g, &opts).unwrap();
        match r.path {
            SolvePath::GuessVerified { cold_final_mass_kg: Some(cold) } => {
                assert!((cold - raw.final_mass_kg()).abs() < crate::safeguard::MASS_TIE_KG);
            }
            other => panic!("{other:?}"),
        }
        assert_eq!(r.solution, raw);
    }
    // The rate bounds: the guess's rate is the optimum's; a root with a rate turned or scaled
    // is excluded (checked on a guess built from the root with its rate altered).
    let mut h = raw.to_guess();
    h.primer_rate_eci_per_s = rotate(&h.primer_rate_eci_per_s, 2e-3, 1.0);
    assert!(!true_bounds.admits(&h, &raw));
    assert!(GuessAccuracy { primer_rate_angle_rad: 3e-3, ..true_bounds }.admits(&h, &raw));
    let mut h = raw.to_guess();
    h.primer_rate_eci_per_s *= 1.01;
    assert!(!true_bounds.admits(&h, &raw));
    assert!(GuessAccuracy { primer_rate_norm_factor: 1.02, ..true_bounds }.admits(&h, &raw));
    // The coast bound max(c·t, floor), t the root's coast (43 s): a guess 30 s off.
    let mut h = raw.to_guess();
    h.coast_durations_s[0] += 30.0;
    assert!(!true_bounds.admits(&h, &raw));
    assert!(GuessAccuracy { coast_floor_s: 31.0, ..true_bounds }.admits(&h, &raw));
    assert!(GuessAccuracy { coast_rel: 0.75, ..true_bounds }.admits(&h, &raw));
    assert!(!GuessAccuracy { coast_rel: 0.6, ..true_bounds }.admits(&h, &raw));
    assert!(GuessAccuracy::none().admits(&h, &raw));
}

#[test]
fn a_falsely_collapsed_coast_is_flagged_and_reopened() {
    // Case 9's optimal costate and burn with the coast guessed at zero: the first dog-leg run
    // lands on z_c = −π/2 (t_c = 0) with S̃(ignition) < 0 — a root of eq. (37) that is not a
    // KKT point (a longer coast saves propellant). The check flags it; solve_from_guess
    // reopens the coast and returns the optimum.
    let (p, m, s) = case9_solution();
    let setup = Setup::new(&p);
    let (pr, pv) = s.initial_costate_nd();
    let t_f = s.final_burn_duration_s() / setup.units.time_s;
    let opts = SolverOptions::standard();
    let mut total = Totals::default();
    let collapsed = solve_filled(&setup, &m, (&pr, &pv), &[0.0], t_f, &opts, &mut total).unwrap();
    let o = collapsed.optimality();
    assert_eq!(o.coasts[0].bound, crate::CoastBound::Lower, "{o:?}");
    let v = o.violations();
    assert_eq!(v.len(), 1, "{v:?}");
    assert_eq!(v[0].condition, "switching >= 0 at ignition after a collapsed coast");
    assert!(collapsed.final_mass_kg() < s.final_mass_kg());
    let mut g = s.to_guess();
    g.coast_durations_s = vec![0.0];
    let r = solve_from_guess(&p, &m, &g, &opts).unwrap();
    assert!((r.final_burn_duration_s() - s.final_burn_duration_s()).abs() < 1e-3);
    assert!(r.optimality().is_satisfied());
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, .. ProptestConfig::default() })]
    #[test]
    fn small_perturbations_of_case9_converge_back(
        a_v in 0.0..5.0f64, phi_v in 0.0..std::f64::consts::TAU,
        a_r in 0.0..5.0f64, phi_r in 0.0..std::f64::consts::TAU,
        log_v in -0.2..0.2f64, log_r in -0.2..0.2f64,
        coast in -0.2..0.2f64, burn in -0.05..0.05f64,
    ) {
        let (p, m) = case9();
        let s = crate::solver::solve(&p, &m, &SolverOptions::standard()).unwrap();
        let g0 = s.to_guess();
        let (pr, pv) = s.initial_costate_nd();
        let pv = rotate(&pv, a_v.to_radians(), phi_v) * log_v.exp();
        let pr = rotate(&pr, a_r.to_radians(), phi_r) * log_r.exp();
        let g = ExoGuess {
            primer_eci: pv,
            primer_rate_eci_per_s: -pr / (pv.norm() * s.units.time_s),
            coast_durations_s: vec![g0.coast_durations_s[0] * (1.0 + coast)],
            final_burn_s: g0.final_burn_s * (1.0 + burn),
            accuracy: None,
        };
        let r = solve_from_guess(&p, &m, &g, &SolverOptions::standard()).unwrap();
        prop_assert!((r.final_burn_duration_s() - s.final_burn_duration_s()).abs() < 1e-3);
        prop_assert!(r.optimality().is_satisfied());
    }
}
