//! `cargo xtask vv exo-robustness [--trials 1000] [--seed S]`: convergence of the exo solver
//! from far-off guesses, written to `docs/vv/exo-robustness.md`.
//!
//! # What is perturbed, and why this way
//! `ascent-exo` has no public "solve from this guess" entry point: an [`ExoSolution`]'s fields
//! are crate-private and [`solve_warm`] builds its guess only from a previous *solution*. The
//! closest public entry point is therefore used: every trial solves case j with
//! `solve_warm(problem_j, mode_j, donor, δ)`, where the donor is a converged solution and
//! δ ∈ [0, 81.79 s] a time shift inside the donor's first burn. The warm guess is then the
//! donor's costate propagated δ forward (eq. 15: the primer rotated by its pitch rate × δ and
//! rescaled), the donor's coast and final burn (first burn shortened by δ — it is fixed in the
//! problem, so only the costate moves), the donor's MECO/OMS nodes and ω per arc. Two kinds:
//! - *self, shifted* (30 % of trials): donor = case j's own solution, δ ~ U(1, 81.79) s;
//! - *cross-case* (70 %): donor = another case i ≠ j drawn uniformly from the 41 (other modes,
//!   targets and, for 11 of the 41, another orbit plane), δ = 0 or U(0, 81.79) s with equal
//!   probability.
//!
//! The perturbation is *measured* for every trial rather than prescribed: the angle between the
//! guess's initial primer p_V and the converged one, the ratio of their magnitudes after the
//! §8 eq. (13) normalisation, the angle between the p_r, the coast difference (s and fraction of
//! the 600 s bound) and the final-burn ratio. A trial succeeds when the solve converges
//! (‖s‖∞ ≤ 1e-11) to the case's cold-start optimum (second burn within
//! [`SAME_OPTIMUM_TOL_S`]); converging elsewhere is counted separately.
//!
//! The API that would allow the study the issue describes (costate direction rotated by a
//! prescribed angle, magnitudes × [0.5, 2], coast ± 100 %, burn ± 20 %) is listed in the page.

use super::cases::{self, BURN1, Case, MAX_COAST_S};
use ascent_exo::{ExoError, ExoSolution, SolverOptions, solve, solve_warm};
use rand::{RngExt, SeedableRng};
use std::fmt::Write;

/// Second-burn tolerance for "converged to the same optimum", s.
pub const SAME_OPTIMUM_TOL_S: f64 = 1e-3;
/// Success-rate target of the issue.
pub const TARGET_SUCCESS: f64 = 0.99;

/// Options of the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Number of trials.
    pub trials: usize,
    /// Seed of the Pcg64Mcg generator.
    pub seed: u64,
}

/// Parses `--trials N --seed S`.
pub fn parse(args: &[String]) -> anyhow::Result<Options> {
    let mut o = Options { trials: 1000, seed: 20261213 };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = || it.next().ok_or_else(|| anyhow::anyhow!("{a} needs a value"));
        match a.as_str() {
            "--trials" => o.trials = val()?.parse()?,
            "--seed" => o.seed = val()?.parse()?,
            other => anyhow::bail!("vv exo-robustness: unknown argument `{other}`"),
        }
    }
    anyhow::ensure!(o.trials > 0, "--trials must be positive");
    Ok(o)
}

/// How the guess of a trial was made.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// The case's own solution shifted by δ.
    SelfShifted,
    /// Another case's solution (shifted by δ ≥ 0).
    CrossCase,
}

/// One trial and its outcome.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Case solved.
    pub case: u32,
    /// Mode of the case.
    pub mode: u32,
    /// Donor case.
    pub donor: u32,
    /// Kind of guess.
    pub kind: Kind,
    /// Whether the donor starts in the same orbit plane (same initial-state family).
    pub same_plane: bool,
    /// Time shift δ, s.
    pub shift_s: f64,
    /// Angle between guess and converged initial primer, deg.
    pub primer_angle_deg: f64,
    /// ‖p_V guess‖ / ‖p_V converged‖.
    pub primer_ratio: f64,
    /// Angle between guess and converged p_r, deg.
    pub p_r_angle_deg: f64,
    /// Guess coast − converged coast, s.
    pub coast_diff_s: f64,
    /// Guess final burn / converged final burn.
    pub burn_ratio: f64,
    /// Outcome.
    pub outcome: Outcome,
}

/// Outcome of a trial.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// Converged to the cold-start optimum in `iterations`.
    Success {
        /// Dog-leg iterations.
        iterations: usize,
    },
    /// Converged, but to another extremal (second burn differs by `burn_diff_s`).
    OtherExtremal {
        /// Iterations.
        iterations: usize,
        /// Burn − reference burn, s.
        burn_diff_s: f64,
        /// κ₀ of §8 Property 1 of that solution (≤ 0: not a true extremal with H(τ_f) = 0).
        kappa0: f64,
    },
    /// Did not converge.
    Failed {
        /// Termination reason or error.
        reason: String,
    },
}

fn angle_deg(a: &nalgebra::Vector3<f64>, b: &nalgebra::Vector3<f64>) -> f64 {
    (a.dot(b) / (a.norm() * b.norm())).clamp(-1.0, 1.0).acos().to_degrees()
}

fn reason(e: &ExoError) -> String {
    match e {
        ExoError::NotConverged { termination, .. } => format!("{termination:?}"),
        ExoError::MassDepleted { .. } => "MassDepleted".into(),
        ExoError::KeplerNoConvergence { .. } => "KeplerNoConvergence".into(),
        ExoError::NonFinite { context } => format!("NonFinite({context})"),
        ExoError::WarmStartMismatch { .. } => "WarmStartMismatch".into(),
        other => format!("{other}"),
    }
}

/// Runs one trial: case `c` (reference solution `reference`) from donor `donor` shifted by δ.
pub fn trial(
    c: &Case,
    reference: &ExoSolution,
    donor_case: &Case,
    donor: &ExoSolution,
    kind: Kind,
    shift_s: f64,
) -> anyhow::Result<Trial> {
    let guess = donor.state_at(shift_s);
    let (pr_ref, pv_ref) = reference.initial_costate_nd();
    let coast = |s: &ExoSolution| s.coast_durations_s().first().copied().unwrap_or(0.0);
    let p = c.problem()?;
    let m = c.target.mode()?;
    let outcome = match solve_warm(&p, m.as_ref(), donor, shift_s, &SolverOptions::standard()) {
        Ok(s) => {
            let d = s.final_burn_duration_s() - reference.final_burn_duration_s();
            let iterations = s.stats().n_iterations;
            if d.abs() <= SAME_OPTIMUM_TOL_S {
                Outcome::Success { iterations }
            } else {
                Outcome::OtherExtremal { iterations, burn_diff_s: d, kappa0: s.kappa0() }
            }
        }
        Err(e) => Outcome::Failed { reason: reason(&e) },
    };
    Ok(Trial {
        case: c.id,
        mode: c.target.mode_number(),
        donor: donor_case.id,
        kind,
        same_plane: donor_case.family == c.family,
        shift_s,
        primer_angle_deg: angle_deg(&guess.primer_nd, &pv_ref),
        primer_ratio: guess.primer_nd.norm() / pv_ref.norm(),
        p_r_angle_deg: angle_deg(&guess.p_r_nd, &pr_ref),
        coast_diff_s: coast(donor) - coast(reference),
        burn_ratio: donor.final_burn_duration_s() / reference.final_burn_duration_s(),
        outcome,
    })
}

/// Runs the study: reference cold solves of all cases, then the seeded trials spread
/// round-robin over the cases.
pub fn study(o: &Options) -> anyhow::Result<(Vec<Trial>, Vec<u32>)> {
    let all = cases::all_cases();
    let mut refs: Vec<(Case, ExoSolution)> = Vec::new();
    let mut unsolved = Vec::new();
    for c in all {
        let p = c.problem()?;
        let m = c.target.mode()?;
        match solve(&p, m.as_ref(), &SolverOptions::standard()) {
            Ok(s) => refs.push((c, s)),
            Err(_) => unsolved.push(c.id),
        }
    }
    anyhow::ensure!(refs.len() >= 2, "fewer than two reference solutions");
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(o.seed);
    let mut trials = Vec::with_capacity(o.trials);
    for k in 0..o.trials {
        let j = k % refs.len();
        let (c, reference) = &refs[j];
        let self_shift = rng.random::<f64>() < 0.3;
        let (donor_idx, kind, shift_s) = if self_shift {
            (j, Kind::SelfShifted, rng.random_range(1.0..BURN1.2))
        } else {
            let mut i = rng.random_range(0..refs.len() - 1);
            if i >= j {
                i += 1;
            }
            let shift =
                if rng.random::<f64>() < 0.5 { 0.0 } else { rng.random_range(0.0..BURN1.2) };
            (i, Kind::CrossCase, shift)
        };
        let (dc, donor) = &refs[donor_idx];
        trials.push(trial(c, reference, dc, donor, kind, shift_s)?);
    }
    Ok((trials, unsolved))
}

fn quantiles(mut xs: Vec<f64>) -> String {
    if xs.is_empty() {
        return "—".into();
    }
    xs.sort_by(f64::total_cmp);
    let q = |p: f64| xs[((xs.len() - 1) as f64 * p).round() as usize];
    format!("{:.2} / {:.2} / {:.2} / {:.2} / {:.2}", q(0.0), q(0.1), q(0.5), q(0.9), q(1.0))
}

fn is_success(t: &Trial) -> bool {
    matches!(t.outcome, Outcome::Success { .. })
}

fn rate(ts: &[&Trial]) -> String {
    let n = ts.len();
    let s = ts.iter().filter(|t| is_success(t)).count();
    if n == 0 { "—".into() } else { format!("{s}/{n} ({:.1} %)", 100.0 * s as f64 / n as f64) }
}

/// Renders the page.
pub fn render(o: &Options, trials: &[Trial], unsolved: &[u32], runtime_s: f64) -> String {
    let mut s = String::new();
    let w = &mut s;
    let all: Vec<&Trial> = trials.iter().collect();
    let n = trials.len();
    let n_ok = trials.iter().filter(|t| is_success(t)).count();
    let n_other =
        trials.iter().filter(|t| matches!(t.outcome, Outcome::OtherExtremal { .. })).count();
    let success = n_ok as f64 / n as f64;
    let _ = writeln!(w, "# Exo solver robustness: convergence from far-off guesses\n");
    let _ = writeln!(
        w,
        "Generated by `cargo xtask vv exo-robustness --trials {} --seed {}` in {runtime_s:.0} s (do not \
         edit; rerun). Method and rationale: `xtask/src/vv/robustness.rs`.\n",
        o.trials, o.seed
    );
    let _ = writeln!(
        w,
        "**Result: {n_ok}/{n} trials converged to the case's optimum ({:.2} %; target ≥ {:.0} %: {}).** \
         {n_other} converged to another extremal, {} did not converge. Reference cold solves that \
         failed (excluded): {}.\n",
        100.0 * success,
        100.0 * TARGET_SUCCESS,
        if success >= TARGET_SUCCESS { "**pass**" } else { "**FAIL**" },
        n - n_ok - n_other,
        if unsolved.is_empty() { "none".to_string() } else { format!("{unsolved:?}") }
    );
    let _ = writeln!(
        w,
        "## What each trial does\n\n\
         `ascent-exo` has no public entry point that solves from an arbitrary guess (the fields of \
         `ExoSolution` are crate-private; `solve_warm` takes a previous solution). Each trial therefore \
         solves case j with `solve_warm(problem_j, mode_j, donor, δ)` from a *donor* solution:\n\n\
         - *self, shifted* (30 %): the donor is case j's own solution and δ ~ U(1 s, 81.79 s) — the guess \
         costate is the optimal one propagated δ along the first burn (eq. 15), the coast, burn and \
         nodes are the optimal ones;\n\
         - *cross-case* (70 %): the donor is another of the 41 cases, uniformly (other mode, target, \
         and for 11 cases another orbit plane), with δ = 0 or U(0, 81.79 s) (equal odds) — costate, coast, \
         final burn and MECO/OMS nodes all come from a different problem.\n\n\
         Trials are spread round-robin over the cases ({} per case), seeded Pcg64Mcg. A trial \
         *succeeds* when the solve converges (‖s‖∞ ≤ 1e-11) to the case's cold-start optimum (second burn \
         within {SAME_OPTIMUM_TOL_S} s).\n",
        n / trials.iter().map(|t| t.case).collect::<std::collections::BTreeSet<_>>().len().max(1)
    );
    let _ = writeln!(
        w,
        "## Measured size of the perturbations\n\nQuantiles min / 10 % / median / 90 % / max over all trials.\n\n\
         | quantity | self, shifted | cross-case |\n|---|---|---|"
    );
    let by = |k: Kind| trials.iter().filter(move |t| t.kind == k);
    type Quantity = (&'static str, fn(&Trial) -> f64);
    let rows: [Quantity; 5] = [
        ("angle between guess and optimal initial primer p_V (°)", |t| t.primer_angle_deg),
        ("‖p_V guess‖ / ‖p_V optimal‖ (eq. 13 normalisation)", |t| t.primer_ratio),
        ("angle between guess and optimal p_r (°)", |t| t.p_r_angle_deg),
        ("coast guess − optimal (s; bound 600 s)", |t| t.coast_diff_s),
        ("final burn guess / optimal", |t| t.burn_ratio),
    ];
    for (name, f) in rows {
        let _ = writeln!(
            w,
            "| {name} | {} | {} |",
            quantiles(by(Kind::SelfShifted).map(f).collect()),
            quantiles(by(Kind::CrossCase).map(f).collect())
        );
    }
    let _ = writeln!(
        w,
        "\n## Success rate by guess kind and by primer error\n\n| subset | success |\n|---|---|"
    );
    let _ = writeln!(w, "| all | {} |", rate(&all));
    for (name, k) in [("self, shifted", Kind::SelfShifted), ("cross-case", Kind::CrossCase)] {
        let _ = writeln!(w, "| {name} | {} |", rate(&by(k).collect::<Vec<_>>()));
    }
    for (name, same) in [
        ("cross-case, donor in the same plane", true),
        ("cross-case, donor in another plane", false),
    ] {
        let sub: Vec<&Trial> = by(Kind::CrossCase).filter(|t| t.same_plane == same).collect();
        let _ = writeln!(w, "| {name} | {} |", rate(&sub));
    }
    for (lo, hi) in [(0.0, 10.0), (10.0, 30.0), (30.0, 60.0), (60.0, 90.0), (90.0, 180.1)] {
        let sub: Vec<&Trial> =
            trials.iter().filter(|t| t.primer_angle_deg >= lo && t.primer_angle_deg < hi).collect();
        let _ = writeln!(w, "| primer angle {lo:.0}–{:.0}° | {} |", hi.min(180.0), rate(&sub));
    }
    let big_coast: Vec<&Trial> =
        trials.iter().filter(|t| t.coast_diff_s.abs() > 0.25 * MAX_COAST_S).collect();
    let _ = writeln!(w, "| coast error > 150 s | {} |", rate(&big_coast));
    let _ = writeln!(w, "\n## By mode\n\n| mode | success |\n|---|---|");
    for mode in [31, 43, 41, 51, 46] {
        let sub: Vec<&Trial> = trials.iter().filter(|t| t.mode == mode).collect();
        let _ = writeln!(w, "| {mode} | {} |", rate(&sub));
    }
    let _ = writeln!(
        w,
        "\n## By case\n\n| case | mode | success | median iterations |\n|---|---|---|---|"
    );
    let mut ids: Vec<u32> = trials.iter().map(|t| t.case).collect();
    ids.dedup();
    ids.sort_unstable();
    ids.dedup();
    for id in ids {
        let sub: Vec<&Trial> = trials.iter().filter(|t| t.case == id).collect();
        let mut it: Vec<usize> = sub
            .iter()
            .filter_map(|t| match t.outcome {
                Outcome::Success { iterations } => Some(iterations),
                _ => None,
            })
            .collect();
        it.sort_unstable();
        let med = it.get(it.len() / 2).map_or("—".into(), |x| x.to_string());
        let _ = writeln!(w, "| {id} | {} | {} | {med} |", sub[0].mode, rate(&sub));
    }
    let its: Vec<f64> = trials
        .iter()
        .filter_map(|t| match t.outcome {
            Outcome::Success { iterations } => Some(iterations as f64),
            _ => None,
        })
        .collect();
    let _ = writeln!(
        w,
        "\n## Iterations of the successful trials\n\nmin / 10 % / median / 90 % / max: {} (dog-leg \
         iterations summed over the ω passes; a cold solve takes 14–28, a 1 Hz warm cycle ≈ 5).\n",
        quantiles(its)
    );
    for kind in [Kind::SelfShifted, Kind::CrossCase] {
        let v: Vec<f64> = trials
            .iter()
            .filter(|t| t.kind == kind)
            .filter_map(|t| match t.outcome {
                Outcome::Success { iterations } => Some(iterations as f64),
                _ => None,
            })
            .collect();
        let _ = writeln!(w, "- {kind:?}: {}", quantiles(v));
    }
    let _ = writeln!(w, "\n## Failures\n");
    let fails: Vec<&Trial> = trials.iter().filter(|t| !is_success(t)).collect();
    if fails.is_empty() {
        let _ = writeln!(w, "None.");
    } else {
        let mut reasons: std::collections::BTreeMap<String, usize> = Default::default();
        for t in &fails {
            let r = match &t.outcome {
                Outcome::Failed { reason } => reason.clone(),
                Outcome::OtherExtremal { kappa0, .. } if *kappa0 > 0.0 => {
                    "converged to another extremal (κ₀ > 0)".into()
                }
                Outcome::OtherExtremal { .. } => "converged to a non-extremal root (κ₀ ≤ 0)".into(),
                Outcome::Success { .. } => continue,
            };
            *reasons.entry(r).or_default() += 1;
        }
        let _ = writeln!(w, "| termination | trials |\n|---|---|");
        for (r, k) in &reasons {
            let _ = writeln!(w, "| {r} | {k} |");
        }
        let _ = writeln!(
            w,
            "\n| case | donor | kind | same plane | δ (s) | primer angle (°) | coast diff (s) | burn ratio | outcome |\n|---|---|---|---|---|---|---|---|---|"
        );
        for t in fails.iter().take(60) {
            let out = match &t.outcome {
                Outcome::Failed { reason } => reason.clone(),
                Outcome::OtherExtremal { iterations, burn_diff_s, kappa0 } => {
                    format!("other root, Δt {burn_diff_s:+.2} s, κ₀ {kappa0:.3} ({iterations} it)")
                }
                Outcome::Success { .. } => String::new(),
            };
            let _ = writeln!(
                w,
                "| {} | {} | {:?} | {} | {:.1} | {:.1} | {:.1} | {:.3} | {out} |",
                t.case,
                t.donor,
                t.kind,
                t.same_plane,
                t.shift_s,
                t.primer_angle_deg,
                t.coast_diff_s,
                t.burn_ratio
            );
        }
        if fails.len() > 60 {
            let _ = writeln!(w, "\n({} more not listed.)", fails.len() - 60);
        }
    }
    let _ = writeln!(
        w,
        "\n## The API the prescribed-perturbation study needs\n\n\
         The issue's study (initial primer rotated by a prescribed 30–60°, costate magnitudes × U(0.5, 2), \
         coast ± 100 % of its bound, final burn ± 20 %) needs, in `ascent-exo`, a public guess type and \
         entry point, e.g.\n\n\
         ```rust\n\
         pub struct ExoGuess {{ pub p_r0_nd: Vector3<f64>, pub p_v0_nd: Vector3<f64>,\n\
         \x20                     pub coast_durations_s: Vec<f64>, pub final_burn_s: f64 }}\n\
         pub fn solve_from_guess(problem: &ExoProblem, mode: &dyn TerminalConditions,\n\
         \x20                       guess: &ExoGuess, options: &SolverOptions) -> Result<ExoSolution, ExoError>;\n\
         ```\n\n\
         filling the nodes by forward propagation (as `guess::forward_fill` does for cold seeds) and ω \
         from the initial radius, so that a perturbed guess is exactly the perturbed costate and \
         durations. With it this command would draw those perturbations instead of donors.\n"
    );
    s
}

/// The command.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let o = parse(args)?;
    let clock = std::time::Instant::now();
    let (trials, unsolved) = study(&o)?;
    let runtime = clock.elapsed().as_secs_f64();
    let root = super::workspace_root();
    std::fs::create_dir_all(root.join("docs/vv"))?;
    std::fs::write(
        root.join("docs/vv/exo-robustness.md"),
        render(&o, &trials, &unsolved, runtime),
    )?;
    let ok = trials.iter().filter(|t| is_success(t)).count();
    println!(
        "vv exo-robustness: {ok}/{} trials converged to the optimum ({:.2} %) in {runtime:.1} s; wrote docs/vv/exo-robustness.md",
        trials.len(),
        100.0 * ok as f64 / trials.len() as f64
    );
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn self_donor_without_shift_converges_at_once_and_measures_zero_perturbation() {
        let c = cases::select(&[9]).unwrap()[0];
        let p = c.problem().unwrap();
        let m = c.target.mode().unwrap();
        let s = solve(&p, m.as_ref(), &SolverOptions::standard()).unwrap();
        let t = trial(&c, &s, &c, &s, Kind::SelfShifted, 0.0).unwrap();
        // Identical vectors: acos of a cosine one or two ulp below 1 is already ≈ 1e-6°.
        assert!(t.primer_angle_deg < 1e-5 && (t.primer_ratio - 1.0).abs() < 1e-12, "{t:?}");
        assert_eq!(t.coast_diff_s, 0.0);
        assert!(matches!(t.outcome, Outcome::Success { iterations } if iterations <= 3), "{t:?}");
        // Shifted by 40 s, the guess primer is rotated by a measurable angle.
        let t = trial(&c, &s, &c, &s, Kind::SelfShifted, 40.0).unwrap();
        assert!(t.primer_angle_deg > 1.0, "{t:?}");
    }

    #[test]
    fn parses_options() {
        let o = parse(&["--trials".into(), "50".into(), "--seed".into(), "7".into()]).unwrap();
        assert_eq!(o, Options { trials: 50, seed: 7 });
        assert!(parse(&["--trials".into(), "0".into()]).is_err());
        assert!(parse(&["--trials".into()]).is_err());
    }
}
