//! `cargo xtask vv exo-robustness [--trials 1000] [--seed S]`: convergence of the exo solver
//! from prescribed perturbations of each case's optimum, written to
//! `docs/vv/exo-robustness.md` (issue #3: "convergence from perturbed guesses … success rate
//! over ≥ 1000 seeded trials, target ≥ 99 %").
//!
//! # What each trial does
//! The 41 cases are cold-solved once ([`ascent_exo::solve`]): these are the references. Trial k
//! takes case k mod 41 (round-robin), its optimal guess ([`ExoSolution::to_guess`]) and
//! perturbs it with a seeded `Pcg64Mcg`:
//! - the initial primer p_V rotated by θ_V ~ U(0°, 60°) about a uniformly random axis ⟂ to it;
//! - the initial p_r rotated by θ_r ~ U(0°, 60°) likewise (independent axis);
//! - ‖p_V‖ and ‖p_r‖ each × a log-uniform factor in [0.5, 2] (the guess is scale-free, so this
//!   moves the ratio ‖p_r‖/‖p_V‖, i.e. the primer's turn rate, by a factor in [0.25, 4]);
//! - the coast t_c → t_c + U(−1, 1)·a, a = max(t_c, 60 s) (± 100 % of the optimal coast; for
//!   optimal coasts under 60 s = 10 % of the 600 s bound, ± 60 s), clamped to [0, 600 s];
//! - the final burn × U(0.8, 1.2) (± 20 %), capped at 99 % of burn-out.
//!
//! The guess states its accuracy ([`stated_accuracy`]: the perturbation's own bounds on the
//! final burn, the primer and primer-rate directions, the rate's magnitude and the coast), true by
//! construction (the 99 % burn-out cap never binds, the longest optimal burn being 434 s of a
//! 602 s burn-out).
//!
//! It then solves with [`solve_from_guess`] (*raw*: the guess only, with its internal repairs)
//! and with [`solve_guarded`] (*safeguarded*: cold-start fallback when the raw result does not
//! converge or fails the maximum-principle check, `optimality.rs`; and, when the stated
//! accuracy excludes the raw root, a cold start run to compare, keeping the extremal with the
//! larger final mass: `safeguard.rs`). A trial
//! *succeeds* when the returned solution is the case's cold-start optimum: final burn within
//! [`SAME_OPTIMUM_TOL_S`] and coast within [`SAME_OPTIMUM_TOL_S`] × 10.
//!
//! The earlier donor-based study (warm starts from other cases' solutions) is kept as a second
//! table (`robustness/donor.rs`).
//!
//! # Measured (how much the committed seed's numbers depend on the seed)
//! `cargo xtask vv exo-robustness --trials 1000 --seed S` for S = 20261213 (committed), 1, 2, 3,
//! 4, 5: raw 898, 895, 889, 893, 887, 889; safeguarded 994, 990, 994, 994, 993, 996 of 1000.
//! Pooled over the 6000 trials: raw 89.2 %, safeguarded 99.35 % (binomial standard error 0.10
//! points), every seed ≥ 99.0 %. The cold start ran to verify in 1.1–2.7 % of the trials, never
//! one whose raw root was the optimum (the stated bounds hold for it by construction). The
//! same six seeds without the verification step (`accuracy: None`: fallback on failure or a
//! failed check only) give 983, 973, 967, 972, 967, 979 (97.3 %); with the final-burn bound
//! alone 993, 985, 986, 990, 989, 988 (98.85 %); adding the primer and rate bounds 993, 989,
//! 990, 990, 991, 994 (99.1 %); the coast bound makes the numbers above. Every one of the 39
//! remaining misses is a root that passes the checks, is admitted by all the stated bounds and
//! is another local extremal: 37 with an interior coast, 2 collapsed, final burns 85–151 s
//! longer than the optimum's, mostly cases 14, 6, 3 and 11 (long optimal coasts).
//!
//! Tried for the raw rate and dropped (same seeds 20261213 / 1, raw successes): the dog-leg's
//! initial radius factor 1 or 0.1 instead of 100 (901 / 899, 894 / 893, with about as many
//! other roots); the homotopy before the plain dog-leg (881 / 885); geodesic acceleration
//! (Transtrum & Sethna 2012) on the dog-leg step, a finite-difference second directional
//! derivative (898 / 895, fewer iterations but one more residual each).

mod donor;

use super::cases::{self, Case, MAX_COAST_S};
use ascent_exo::{
    ExoError, ExoGuess, ExoSolution, GuessAccuracy, GuessRejection, SolvePath, SolverOptions,
    solve, solve_from_guess, solve_guarded,
};
use nalgebra::{Rotation3, Unit, Vector3};
use rand::{RngExt, SeedableRng};
use std::fmt::Write;

/// Final-burn tolerance for "converged to the same optimum", s (coast: 10× this).
pub const SAME_OPTIMUM_TOL_S: f64 = 1e-3;
/// Success-rate target of the issue.
pub const TARGET_SUCCESS: f64 = 0.99;
/// Largest rotation of p_V and p_r, degrees.
pub const MAX_ANGLE_DEG: f64 = 60.0;
/// Magnitude factors are log-uniform in [1/MAG, MAG].
pub const MAG: f64 = 2.0;
/// Coast perturbation amplitude floor, s (10 % of the bound).
pub const COAST_AMPLITUDE_FLOOR_S: f64 = 0.1 * MAX_COAST_S;
/// Relative final-burn perturbation.
pub const BURN_REL: f64 = 0.2;

/// Options of the command.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Number of trials (prescribed study; the donor study runs as many).
    pub trials: usize,
    /// Seed of the Pcg64Mcg generator.
    pub seed: u64,
    /// `--check`: rerun, write nothing, fail when the trial outcomes differ from the committed
    /// page or the safeguarded rate is below [`TARGET_RATE`].
    pub check: bool,
}

/// The target success rate (#3: ≥ 99 % over ≥ 1000 seeded trials).
pub const TARGET_RATE: f64 = 0.99;

/// Parses `--trials N --seed S [--check]`.
pub fn parse(args: &[String]) -> anyhow::Result<Options> {
    let mut o = Options { trials: 1000, seed: 20261213, check: false };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut val = || it.next().ok_or_else(|| anyhow::anyhow!("{a} needs a value"));
        match a.as_str() {
            "--trials" => o.trials = val()?.parse()?,
            "--seed" => o.seed = val()?.parse()?,
            "--check" => o.check = true,
            other => anyhow::bail!("vv exo-robustness: unknown argument `{other}`"),
        }
    }
    anyhow::ensure!(o.trials > 0, "--trials must be positive");
    Ok(o)
}

/// The prescribed perturbation of one trial.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Perturbation {
    /// Rotation of p_V, deg.
    pub angle_v_deg: f64,
    /// Rotation of p_r, deg.
    pub angle_r_deg: f64,
    /// ‖p_V‖ factor.
    pub factor_v: f64,
    /// ‖p_r‖ factor.
    pub factor_r: f64,
    /// Optimal coast, s.
    pub coast_opt_s: f64,
    /// Guess coast, s.
    pub coast_guess_s: f64,
    /// Coast perturbation / its amplitude, in [−1, 1] before clamping.
    pub coast_rel: f64,
    /// Guess final burn / optimal.
    pub burn_factor: f64,
}

/// How a solve ended, compared with the reference.
#[derive(Debug, Clone, PartialEq)]
pub enum Outcome {
    /// The case's optimum, in `iterations`.
    Success {
        /// Dog-leg iterations.
        iterations: usize,
    },
    /// Converged to another root.
    OtherRoot {
        /// Iterations.
        iterations: usize,
        /// Final burn − reference, s.
        burn_diff_s: f64,
        /// κ₀ of §8 Property 1.
        kappa0: f64,
        /// First violated condition of the optimality check (None: passes).
        violation: Option<&'static str>,
        /// Largest wrong-sign excursion of the switching function (see [`lawden_defect`]).
        lawden: f64,
        /// Coast of that root, s.
        coast_s: f64,
        /// S̃ at the final burn's ignition.
        switching_at_ignition: f64,
        /// Final burn of that root, s.
        final_burn_s: f64,
        /// Minimum of S̃ over the final burn (Lawden: ≥ 0).
        burn_switching_min: f64,
        /// Max ‖p_V‖ over the coast / at ignition, eq. (15) costate (Lawden: ≤ 1; NaN: no coast).
        coast_primer_ratio: f64,
        /// The same with the Kepler-adjoint coast costate.
        coast_primer_ratio_kepler: f64,
        /// The reduced cost along the coast ([`curvature`]; filled by [`study`]).
        coast_curvature: Curvature,
    },
    /// No solution.
    Failed {
        /// Termination or error.
        reason: String,
    },
}

/// One trial.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Case solved.
    pub case: u32,
    /// Its mode.
    pub mode: u32,
    /// The perturbation.
    pub pert: Perturbation,
    /// Guess only.
    pub raw: Outcome,
    /// With the cold-start fallback.
    pub guarded: Outcome,
    /// Whether the safeguarded solve returned the cold start's solution.
    pub fell_back: bool,
    /// Whether the guess's root passed the check but lay outside the guess's stated
    /// uncertainty, so that `solve_guarded` ran the cold start to compare (its step 2).
    pub verified: bool,
}

/// The coast primer ratio with the Kepler-adjoint costate of the first coast before a burn
/// ([`ExoSolution::coast_primer_ratio_kepler`]); NaN without one.
fn kepler_ratio(s: &ExoSolution) -> f64 {
    s.coast_primer_ratio_kepler().first().map_or(f64::NAN, |c| c.1)
}

/// Coast step of the frozen-coast neighbours ([`ExoSolution::coast_curvature`]), s.
pub const CURVATURE_STEP_S: f64 = 10.0;

/// The reduced cost along a solution's coast.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Curvature {
    /// No coast interior by more than the step.
    NoCoast,
    /// A frozen-coast neighbour did not converge.
    Failed,
    /// The neighbours.
    Along(ascent_exo::CoastCurvature),
}

impl Curvature {
    fn cell(&self) -> String {
        match self {
            Curvature::NoCoast => "—".into(),
            Curvature::Failed => "neighbour not converged".into(),
            Curvature::Along(c) => {
                format!("{:+.1e} / {:+.1e}", c.slope(), c.second_difference_s())
            }
        }
    }
}

/// The first interior coast's frozen-coast neighbours at ± [`CURVATURE_STEP_S`].
pub fn curvature(s: &ExoSolution, mode: &dyn ascent_modes::TerminalConditions) -> Curvature {
    match s.coast_curvature(mode, CURVATURE_STEP_S, &SolverOptions::standard()) {
        Ok(v) => v.first().map_or(Curvature::NoCoast, |c| Curvature::Along(*c)),
        Err(_) => Curvature::Failed,
    }
}

/// Lawden's interior excursion of a solution ([`ascent_exo::Optimality::lawden_excursion`]).
pub fn lawden_defect(s: &ExoSolution) -> f64 {
    s.optimality().lawden_excursion()
}

fn reason(e: &ExoError) -> String {
    match e {
        ExoError::NotConverged { termination, .. } => format!("{termination:?}"),
        ExoError::MassDepleted { .. } => "MassDepleted".into(),
        ExoError::KeplerNoConvergence { .. } => "KeplerNoConvergence".into(),
        ExoError::NonFinite { context } => format!("NonFinite({context})"),
        ExoError::NotOptimal { condition, .. } => format!("NotOptimal({condition})"),
        other => format!("{other}"),
    }
}

fn coast(s: &ExoSolution) -> f64 {
    s.coast_durations_s().first().copied().unwrap_or(0.0)
}

/// Classifies a solve against the reference.
pub fn classify(r: &Result<ExoSolution, ExoError>, reference: &ExoSolution) -> Outcome {
    match r {
        Ok(s) => {
            let d = s.final_burn_duration_s() - reference.final_burn_duration_s();
            let iterations = s.stats().n_iterations;
            if d.abs() <= SAME_OPTIMUM_TOL_S
                && (coast(s) - coast(reference)).abs() <= 10.0 * SAME_OPTIMUM_TOL_S
            {
                Outcome::Success { iterations }
            } else {
                let o = s.optimality();
                let coast_arc =
                    o.arcs.iter().find(|a| a.lawden == ascent_exo::LawdenSign::NonPositive);
                Outcome::OtherRoot {
                    iterations,
                    burn_diff_s: d,
                    kappa0: s.kappa0(),
                    violation: s.optimality().violations().first().map(|v| v.condition),
                    lawden: lawden_defect(s),
                    coast_s: coast(s),
                    switching_at_ignition: o.arcs.last().map_or(f64::NAN, |a| a.switching_start),
                    final_burn_s: s.final_burn_duration_s(),
                    burn_switching_min: o.arcs.last().map_or(f64::NAN, |a| a.switching_min),
                    coast_primer_ratio: coast_arc.map_or(f64::NAN, |a| a.primer_ratio_max),
                    coast_primer_ratio_kepler: kepler_ratio(s),
                    coast_curvature: Curvature::NoCoast,
                }
            }
        }
        Err(e) => Outcome::Failed { reason: reason(e) },
    }
}

/// A unit vector ⟂ to `v` at a uniformly random azimuth.
fn random_perp(v: &Vector3<f64>, rng: &mut rand_pcg::Pcg64Mcg) -> Vector3<f64> {
    let n = v.normalize();
    let helper = if n.x.abs() < 0.9 { Vector3::x() } else { Vector3::y() };
    let a = n.cross(&helper).normalize();
    let b = n.cross(&a);
    let phi = rng.random_range(0.0..std::f64::consts::TAU);
    phi.cos() * a + phi.sin() * b
}

fn rotate(v: &Vector3<f64>, angle_deg: f64, rng: &mut rand_pcg::Pcg64Mcg) -> Vector3<f64> {
    let axis = Unit::new_normalize(random_perp(v, rng));
    Rotation3::from_axis_angle(&axis, angle_deg.to_radians()) * v
}

/// Draws the perturbed guess of `reference` (module doc).
pub fn perturb(
    reference: &ExoSolution,
    burn_out_s: f64,
    rng: &mut rand_pcg::Pcg64Mcg,
) -> (ExoGuess, Perturbation) {
    let g = reference.to_guess();
    // Work on (p_V, −p_r) in the guess's scale-free form: p_V with ‖p_V‖ = 1, p_r ∝ −rate.
    let pv = g.primer_eci.normalize();
    let pr = -g.primer_rate_eci_per_s;
    let angle_v_deg = rng.random_range(0.0..=MAX_ANGLE_DEG);
    let angle_r_deg = rng.random_range(0.0..=MAX_ANGLE_DEG);
    let factor_v = rng.random_range(-MAG.ln()..=MAG.ln()).exp();
    let factor_r = rng.random_range(-MAG.ln()..=MAG.ln()).exp();
    let pv_new = rotate(&pv, angle_v_deg, rng) * factor_v;
    let pr_new = if pr.norm() > 0.0 { rotate(&pr, angle_r_deg, rng) * factor_r } else { pr };
    let coast_opt_s = g.coast_durations_s.first().copied().unwrap_or(0.0);
    let amplitude = coast_opt_s.max(COAST_AMPLITUDE_FLOOR_S);
    let coast_rel = rng.random_range(-1.0..=1.0);
    let coast_guess_s = (coast_opt_s + coast_rel * amplitude).clamp(0.0, MAX_COAST_S);
    let burn_factor = rng.random_range(1.0 - BURN_REL..=1.0 + BURN_REL);
    let final_burn_s = (g.final_burn_s * burn_factor).min(0.99 * burn_out_s);
    let guess = ExoGuess {
        primer_eci: pv_new,
        primer_rate_eci_per_s: -pr_new / pv_new.norm(),
        coast_durations_s: if g.coast_durations_s.is_empty() {
            vec![]
        } else {
            vec![coast_guess_s]
        },
        final_burn_s,
        // The caller knows how it perturbed the optimum, and says so (used by
        // `solve_guarded`'s verification step): true bounds by construction.
        accuracy: Some(stated_accuracy()),
    };
    let pert = Perturbation {
        angle_v_deg,
        angle_r_deg,
        factor_v,
        factor_r,
        coast_opt_s,
        coast_guess_s,
        coast_rel,
        burn_factor: final_burn_s / g.final_burn_s,
    };
    (guess, pert)
}

/// What each perturbed guess states about its error: exactly the perturbation's bounds (final
/// burn ± [`BURN_REL`]; p_V and the primer rate −p_r/‖p_V‖ turned by ≤ [`MAX_ANGLE_DEG`]; the
/// rate's magnitude × [1/MAG², MAG²]; the coast within max(t_c, [`COAST_AMPLITUDE_FLOOR_S`]) of
/// the optimum's t_c, the clamp to [0, 600 s] only bringing it closer).
pub fn stated_accuracy() -> GuessAccuracy {
    GuessAccuracy {
        final_burn_rel: BURN_REL,
        primer_angle_rad: MAX_ANGLE_DEG.to_radians(),
        primer_rate_angle_rad: MAX_ANGLE_DEG.to_radians(),
        primer_rate_norm_factor: MAG * MAG,
        coast_rel: 1.0,
        coast_floor_s: COAST_AMPLITUDE_FLOOR_S,
    }
}

/// Burn-out time of the final burn of case `c`, s.
fn burn_out_s(reference: &ExoSolution) -> f64 {
    let last = reference.arcs().last();
    last.map_or(0.0, |a| {
        let flow = (a.start_mass_kg - a.end_mass_kg) / a.duration_s;
        a.start_mass_kg / flow
    })
}

/// Everything the page shows.
pub struct Study {
    /// The references (case, cold solution).
    pub refs: Vec<(Case, ExoSolution)>,
    /// Cases whose cold solve failed.
    pub unsolved: Vec<u32>,
    /// The reduced cost along each reference's coast (same order as `refs`).
    pub ref_curvature: Vec<Curvature>,
    /// Prescribed trials.
    pub trials: Vec<Trial>,
    /// Donor trials.
    pub donor: Vec<donor::Trial>,
}

/// Runs the study.
pub fn study(o: &Options) -> anyhow::Result<Study> {
    let mut refs: Vec<(Case, ExoSolution)> = Vec::new();
    let mut unsolved = Vec::new();
    for c in cases::all_cases() {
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
    let opts = SolverOptions::standard();
    for k in 0..o.trials {
        let (c, reference) = &refs[k % refs.len()];
        let (guess, pert) = perturb(reference, burn_out_s(reference), &mut rng);
        let p = c.problem()?;
        let m = c.target.mode()?;
        let raw_r = solve_from_guess(&p, m.as_ref(), &guess, &opts);
        let mut raw = classify(&raw_r, reference);
        if let (Outcome::OtherRoot { coast_curvature, .. }, Ok(s)) = (&mut raw, &raw_r) {
            *coast_curvature = curvature(s, m.as_ref());
        }
        let g = solve_guarded(&p, m.as_ref(), &guess, &opts);
        let fell_back = matches!(&g, Ok(s) if matches!(s.path, SolvePath::ColdStart { .. }));
        let verified = matches!(
            &g,
            Ok(s) if matches!(
                s.path,
                SolvePath::GuessVerified { .. }
                    | SolvePath::ColdStart { rejection: GuessRejection::WorseExtremal { .. } }
            )
        );
        let guarded = classify(&g.map(|s| s.solution), reference);
        trials.push(Trial {
            case: c.id,
            mode: c.target.mode_number(),
            pert,
            raw,
            guarded,
            fell_back,
            verified,
        });
    }
    let donor = donor::study(&refs, o.trials, o.seed)?;
    let mut ref_curvature = Vec::with_capacity(refs.len());
    for (c, r) in &refs {
        ref_curvature.push(curvature(r, c.target.mode()?.as_ref()));
    }
    Ok(Study { refs, unsolved, ref_curvature, trials, donor })
}

fn quantiles(mut xs: Vec<f64>) -> String {
    if xs.is_empty() {
        return "—".into();
    }
    xs.sort_by(f64::total_cmp);
    let q = |p: f64| xs[((xs.len() - 1) as f64 * p).round() as usize];
    format!("{:.0} / {:.0} / {:.0} / {:.0} / {:.0}", q(0.0), q(0.1), q(0.5), q(0.9), q(1.0))
}

fn ok(o: &Outcome) -> bool {
    matches!(o, Outcome::Success { .. })
}

fn pct(ts: &[&Trial], f: fn(&Trial) -> bool) -> String {
    let n = ts.len();
    let s = ts.iter().filter(|t| f(t)).count();
    if n == 0 { "—".into() } else { format!("{s}/{n} ({:.1} %)", 100.0 * s as f64 / n as f64) }
}

fn row(w: &mut String, name: &str, ts: &[&Trial]) {
    let _ = writeln!(
        w,
        "| {name} | {} | {} | {} | {} |",
        pct(ts, |t| ok(&t.raw)),
        pct(ts, |t| ok(&t.guarded)),
        pct(ts, |t| t.fell_back),
        pct(ts, |t| t.verified)
    );
}

/// Renders the page.
pub fn render(o: &Options, st: &Study, runtime_s: f64) -> String {
    let mut s = String::new();
    let w = &mut s;
    let trials = &st.trials;
    let all: Vec<&Trial> = trials.iter().collect();
    let n = trials.len();
    let n_raw = trials.iter().filter(|t| ok(&t.raw)).count();
    let n_guarded = trials.iter().filter(|t| ok(&t.guarded)).count();
    let verdict = |x: usize| {
        if x as f64 >= TARGET_SUCCESS * n as f64 { "**pass**" } else { "**FAIL**" }
    };
    let _ = writeln!(w, "# Exo solver robustness: convergence from perturbed guesses\n");
    let _ = writeln!(
        w,
        "Generated by `cargo xtask vv exo-robustness --trials {} --seed {}` in {runtime_s:.0} s (do not \
         edit; rerun). Method and rationale: `xtask/src/vv/robustness.rs`.\n",
        o.trials, o.seed
    );
    let _ = writeln!(
        w,
        "**Raw (guess only, `solve_from_guess`): {n_raw}/{n} trials converged to the case's optimum \
         ({:.2} %; target ≥ {:.0} %: {}). Safeguarded (`solve_guarded`, cold-start fallback when the \
         guess fails or its root fails the optimality check, cold-start comparison when the guess's \
         stated accuracy excludes its root): {n_guarded}/{n} ({:.2} %: {}).** \
         Reference cold solves that failed (excluded): {}. How much these rates depend on the seed \
         (six seeds, 6000 trials) and on each part of the safeguard: the *Measured* section of \
         `xtask/src/vv/robustness.rs`.\n",
        100.0 * n_raw as f64 / n as f64,
        100.0 * TARGET_SUCCESS,
        verdict(n_raw),
        100.0 * n_guarded as f64 / n as f64,
        verdict(n_guarded),
        if st.unsolved.is_empty() { "none".to_string() } else { format!("{:?}", st.unsolved) }
    );
    let _ = writeln!(
        w,
        "## What each trial does\n\n\
         Case k mod {} (round-robin, seeded `Pcg64Mcg`), its cold-start optimum as an `ExoGuess` \
         (`ExoSolution::to_guess`), perturbed: initial primer p_V rotated by θ_V ~ U(0°, {MAX_ANGLE_DEG:.0}°) \
         about a random axis ⟂ to it; p_r rotated by θ_r ~ U(0°, {MAX_ANGLE_DEG:.0}°) likewise; ‖p_V‖ and ‖p_r‖ each × \
         log-uniform [1/{MAG}, {MAG}] (the guess is scale-free: this changes ‖p_r‖/‖p_V‖ by 1/4 … 4); \
         coast t_c + U(−1, 1)·max(t_c, {COAST_AMPLITUDE_FLOOR_S:.0} s) clamped to [0, {MAX_COAST_S:.0} s]; \
         final burn × U({:.1}, {:.1}) (capped at 99 % of burn-out). *Success*: the returned \
         solution has the reference's final burn within {SAME_OPTIMUM_TOL_S} s and coast within {} s.\n\n\
         *Raw* is `solve_from_guess` alone: the guess, normalised by §8 eq. (13), nodes \
         forward-filled, dog-leg with ω passes, plus its three local repairs (restart from the last \
         iterate; reopening a coast that collapsed onto z_c = −π/2 with S̃(ignition) < 0; a homotopy \
         s(z) − (1 − λ)s(z₀)), all from the guess alone. *Safeguarded* is `solve_guarded`: the raw \
         result is accepted only if it converged and passes `ExoSolution::optimality` (κ₀ > 0 and \
         the sign of the switching function at a coast on its bound); otherwise the cold start \
         (`solve`) is returned. The guess states its accuracy (`GuessAccuracy`: final burn ± \
         {BURN_REL}, p_V and primer rate within {MAX_ANGLE_DEG:.0}°, rate magnitude × [1/{}, {}], coast within \
         max(t_c, {COAST_AMPLITUDE_FLOOR_S:.0} s) of the optimum's; true by construction); a raw root that passes the check but that \
         these bounds exclude (e.g. a final burn outside [t_guess/(1 + {BURN_REL}), t_guess/(1 − {BURN_REL})]) \
         cannot be the optimum the guess approximates, so the cold start is run as well and the \
         extremal with the larger final mass is returned (*cold start run to verify*). A raw root \
         that passes the check, is admitted by those bounds and is another extremal than the cold \
         start's is *not* caught: it counts as a safeguarded failure.\n",
        st.refs.len(),
        1.0 - BURN_REL,
        1.0 + BURN_REL,
        10.0 * SAME_OPTIMUM_TOL_S,
        MAG * MAG,
        MAG * MAG,
    );
    let _ = writeln!(
        w,
        "## Success rate by perturbation size\n\n| subset | raw | safeguarded | returned the cold start | cold start run to verify |\n|---|---|---|---|---|"
    );
    row(w, "all", &all);
    let bins = [(0.0, 15.0), (15.0, 30.0), (30.0, 45.0), (45.0, 60.01)];
    for (lo, hi) in bins {
        let sub: Vec<&Trial> = all
            .iter()
            .copied()
            .filter(|t| t.pert.angle_v_deg >= lo && t.pert.angle_v_deg < hi)
            .collect();
        row(w, &format!("θ_V {lo:.0}–{:.0}°", hi.min(60.0)), &sub);
    }
    for (lo, hi) in bins {
        let sub: Vec<&Trial> = all
            .iter()
            .copied()
            .filter(|t| t.pert.angle_r_deg >= lo && t.pert.angle_r_deg < hi)
            .collect();
        row(w, &format!("θ_r {lo:.0}–{:.0}°", hi.min(60.0)), &sub);
    }
    for (lo, hi) in bins {
        let sub: Vec<&Trial> = all
            .iter()
            .copied()
            .filter(|t| {
                let a = t.pert.angle_v_deg.max(t.pert.angle_r_deg);
                a >= lo && a < hi
            })
            .collect();
        row(w, &format!("max(θ_V, θ_r) {lo:.0}–{:.0}°", hi.min(60.0)), &sub);
    }
    let ratio = |t: &Trial| t.pert.factor_r / t.pert.factor_v;
    for (name, lo, hi) in [
        ("‖p_r‖/‖p_V‖ × 0.25–0.5", 0.0, 0.5),
        ("‖p_r‖/‖p_V‖ × 0.5–2", 0.5, 2.0),
        ("‖p_r‖/‖p_V‖ × 2–4", 2.0, 4.1),
    ] {
        let sub: Vec<&Trial> =
            all.iter().copied().filter(|t| ratio(t) >= lo && ratio(t) < hi).collect();
        row(w, name, &sub);
    }
    for (name, lo, hi) in
        [("|coast perturbation| < 50 %", 0.0, 0.5), ("|coast perturbation| 50–100 %", 0.5, 1.01)]
    {
        let sub: Vec<&Trial> = all
            .iter()
            .copied()
            .filter(|t| t.pert.coast_rel.abs() >= lo && t.pert.coast_rel.abs() < hi)
            .collect();
        row(w, name, &sub);
    }
    for (name, lo, hi) in
        [("|burn perturbation| < 10 %", 0.0, 0.1), ("|burn perturbation| 10–20 %", 0.1, 0.21)]
    {
        let sub: Vec<&Trial> = all
            .iter()
            .copied()
            .filter(|t| {
                (t.pert.burn_factor - 1.0).abs() >= lo && (t.pert.burn_factor - 1.0).abs() < hi
            })
            .collect();
        row(w, name, &sub);
    }
    let verified: Vec<&Trial> = trials.iter().filter(|t| t.verified).collect();
    let _ = writeln!(
        w,
        "\n*Cold start run to verify* (step 2 of `safeguard.rs`): {} trials; in {} of them the raw root was \
         the optimum (the comparison only cost a cold solve), in {} another extremal that the comparison \
         replaced by the optimum, in {} another extremal kept (the cold start not better).",
        verified.len(),
        verified.iter().filter(|t| ok(&t.raw)).count(),
        verified.iter().filter(|t| !ok(&t.raw) && ok(&t.guarded)).count(),
        verified.iter().filter(|t| !ok(&t.raw) && !ok(&t.guarded)).count(),
    );
    let _ = writeln!(
        w,
        "\n## By mode\n\n| mode | raw | safeguarded | returned the cold start | cold start run to verify |\n|---|---|---|---|---|"
    );
    for mode in [31, 43, 41, 51, 46] {
        let sub: Vec<&Trial> = all.iter().copied().filter(|t| t.mode == mode).collect();
        row(w, &mode.to_string(), &sub);
    }
    let its = |f: fn(&Trial) -> Option<usize>| -> Vec<f64> {
        trials.iter().filter_map(f).map(|x| x as f64).collect()
    };
    let _ = writeln!(
        w,
        "\n## Iterations\n\nDog-leg iterations summed over the ω passes (min / 10 % / median / 90 % / max): \
         raw successes {}; safeguarded trials that returned the cold start, the cold solve's own \
         iterations (the guess's attempt comes on top) {}. A cold solve \
         alone takes 14–27 (79–194 for cases 4, 20, 40, 41), a 1 Hz warm cycle ≈ 5.\n",
        quantiles(its(|t| match t.raw {
            Outcome::Success { iterations } => Some(iterations),
            _ => None,
        })),
        quantiles(its(|t| match (&t.guarded, t.fell_back) {
            (Outcome::Success { iterations }, true) => Some(*iterations),
            _ => None,
        })),
    );
    let _ = writeln!(
        w,
        "## Where the raw solve ends when it misses the optimum\n\n| outcome | trials |\n|---|---|"
    );
    let mut reasons: std::collections::BTreeMap<String, usize> = Default::default();
    for t in trials {
        let r = match &t.raw {
            Outcome::Success { .. } => continue,
            Outcome::Failed { reason } => format!("no convergence: {reason}"),
            Outcome::OtherRoot { violation: Some(v), .. } => format!("other root, flagged: {v}"),
            Outcome::OtherRoot { kappa0, .. } if *kappa0 > 0.0 => {
                "other root, passes the check (a genuine local extremal)".into()
            }
            Outcome::OtherRoot { .. } => "other root, κ₀ ≤ 0".into(),
        };
        *reasons.entry(r).or_default() += 1;
    }
    for (r, k) in &reasons {
        let _ = writeln!(w, "| {r} | {k} |");
    }
    let _ = writeln!(
        w,
        "\n| case | θ_V (°) | θ_r (°) | ‖p_r‖/‖p_V‖ factor | coast guess / opt (s) | burn factor | raw outcome | safeguarded |\n|---|---|---|---|---|---|---|---|"
    );
    let misses: Vec<&Trial> = trials.iter().filter(|t| !ok(&t.raw)).collect();
    for t in misses.iter().take(40) {
        let out = |o: &Outcome| match o {
            Outcome::Success { iterations } => format!("optimum ({iterations} it)"),
            Outcome::Failed { reason } => reason.clone(),
            Outcome::OtherRoot { iterations, burn_diff_s, kappa0, violation, lawden, .. } => {
                format!(
                    "other root Δt_f {burn_diff_s:+.4} s, κ₀ {kappa0:.3}, S̃ defect {lawden:.1e}{} ({iterations} it)",
                    violation.map_or(String::new(), |v| format!(", flagged: {v}"))
                )
            }
        };
        let _ = writeln!(
            w,
            "| {} | {:.1} | {:.1} | {:.2} | {:.0} / {:.0} | {:.3} | {} | {} |",
            t.case,
            t.pert.angle_v_deg,
            t.pert.angle_r_deg,
            ratio(t),
            t.pert.coast_guess_s,
            t.pert.coast_opt_s,
            t.pert.burn_factor,
            out(&t.raw),
            out(&t.guarded)
        );
    }
    if misses.len() > 40 {
        let _ = writeln!(w, "\n({} more not listed.)", misses.len() - 40);
    }
    let ref_opt: Vec<ascent_exo::Optimality> =
        st.refs.iter().map(|(_, r)| r.optimality()).collect();
    let ref_coast = |f: fn(&ascent_exo::ArcOptimality) -> f64| {
        ref_opt
            .iter()
            .flat_map(|o| o.arcs.iter().filter(|a| a.lawden == ascent_exo::LawdenSign::NonPositive))
            .map(f)
            .fold(f64::NEG_INFINITY, f64::max)
    };
    let ref_c15 = ref_coast(|a| a.primer_ratio_max);
    let ref_ck = st
        .refs
        .iter()
        .map(|(_, r)| kepler_ratio(r))
        .filter(|x| !x.is_nan())
        .fold(f64::NEG_INFINITY, f64::max);
    let ref_burn_min = ref_opt
        .iter()
        .filter_map(|o| o.arcs.last().map(|a| a.switching_min))
        .fold(f64::INFINITY, f64::min);
    let _ = writeln!(
        w,
        "\n### Every other root of the raw solve\n\nLawden columns (reported, not required: `optimality.rs`): the final burn's min S̃ \
         (≥ 0 for Lawden; the {} optima reach {ref_burn_min:+.3}) and the coast's max ‖p_V‖/‖p_V(ignition)‖ (≤ 1 for \
         Lawden; the optima reach {ref_c15:.3} with the eq. (15) costate, {ref_ck:.3} with the Kepler-adjoint one). \
         *Burn / guess* is the root's final burn over the guess's; outside [1/(1 + {BURN_REL}), \
         1/(1 − {BURN_REL})] = [{:.3}, {:.3}] `solve_guarded` compares it with the cold start.\n\n\
         | case | mode | Δ final burn (s) | burn / guess | coast: root / optimum (s) | κ₀ | S̃ at ignition | final burn min S̃ | coast primer ratio eq. (15) / Kepler | coast slope / 2nd diff. (s) | check | safeguarded |\n|---|---|---|---|---|---|---|---|---|---|---|---|",
        st.refs.len(),
        1.0 / (1.0 + BURN_REL),
        1.0 / (1.0 - BURN_REL)
    );
    for t in trials {
        if let Outcome::OtherRoot {
            burn_diff_s,
            kappa0,
            violation,
            coast_s,
            switching_at_ignition,
            final_burn_s,
            burn_switching_min,
            coast_primer_ratio,
            coast_primer_ratio_kepler,
            coast_curvature,
            ..
        } = &t.raw
        {
            let guess_burn = (final_burn_s - burn_diff_s) * t.pert.burn_factor;
            let ratio = |x: f64| if x.is_nan() { "—".to_string() } else { format!("{x:.3}") };
            let _ = writeln!(
                w,
                "| {} | {} | {burn_diff_s:+.3} | {:.3} | {coast_s:.1} / {:.1} | {kappa0:.3} | {switching_at_ignition:+.2e} | {burn_switching_min:+.2e} | {} / {} | {} | {} | {} |",
                t.case,
                t.mode,
                final_burn_s / guess_burn,
                t.pert.coast_opt_s,
                ratio(*coast_primer_ratio),
                ratio(*coast_primer_ratio_kepler),
                coast_curvature.cell(),
                violation.unwrap_or("passes"),
                match (&t.guarded, t.fell_back) {
                    (Outcome::Success { .. }, true) => "optimum (cold start)",
                    (Outcome::Success { .. }, false) => "optimum",
                    _ => "**other root**",
                }
            );
        }
    }
    let _ = writeln!(
        w,
        "\n## By case\n\n| case | mode | raw | safeguarded | fell back | median raw iterations |\n|---|---|---|---|---|---|"
    );
    for (c, _) in &st.refs {
        let sub: Vec<&Trial> = all.iter().copied().filter(|t| t.case == c.id).collect();
        let mut it: Vec<usize> = sub
            .iter()
            .filter_map(|t| match t.raw {
                Outcome::Success { iterations } => Some(iterations),
                _ => None,
            })
            .collect();
        it.sort_unstable();
        let med = it.get(it.len() / 2).map_or("—".into(), |x| x.to_string());
        let _ = writeln!(
            w,
            "| {} | {} | {} | {} | {} | {med} |",
            c.id,
            c.target.mode_number(),
            pct(&sub, |t| ok(&t.raw)),
            pct(&sub, |t| ok(&t.guarded)),
            pct(&sub, |t| t.fell_back)
        );
    }
    let _ = writeln!(
        w,
        "\n## The optimality check on the 41 references\n\nκ₀ (§8 Property 1), the model defect \
         S̃(τ_f) = −H₀(τ_f)/κ₀ (Property 2 under linear gravity), and the largest wrong-sign excursion of \
         the switching function beyond it (final burn: −min S̃; coast: max S̃; `optimality.rs`). \
         *Along the coast*: the final burns of the extremals with the coast frozen at t_c ± {CURVATURE_STEP_S} s \
         (`ExoSolution::coast_curvature`): their second difference (> 0: a minimum along the coast), \
         slope d t_f/d t_c (0 if eq. (37) were exact stationarity of the hybrid Kepler-state / eq. (15)-costate \
         coast) and the implied offset of the coast to the reduced-cost minimum, with its saving \
         ≈ slope²/(2 × curvature) in final burn.\n\n\
         | case | κ₀ | S̃(τ_f) | final burn min S̃ | coast max S̃ | coast max ‖p_V‖/‖p_V(ignition)‖, eq. (15) / Kepler adjoint | coast (s) | along the coast: 2nd diff. (s), slope, offset (s), saving (ms) | passes |\n|---|---|---|---|---|---|---|---|---|"
    );
    for ((c, r), curv) in st.refs.iter().zip(&st.ref_curvature) {
        let o = r.optimality();
        let along = match curv {
            Curvature::Along(k) => {
                let d2 = k.second_difference_s();
                let saving_ms = 1e3 * k.slope().powi(2)
                    / (2.0 * d2 / (k.step_s * k.step_s)).max(f64::MIN_POSITIVE);
                format!(
                    "{d2:+.3e}, {:+.1e}, {:+.1}, {saving_ms:.1}",
                    k.slope(),
                    k.offset_to_minimum_s()
                )
            }
            other => other.cell(),
        };
        let coast_ratio = o
            .arcs
            .iter()
            .find(|a| a.lawden == ascent_exo::LawdenSign::NonPositive)
            .map_or("—".into(), |a| {
                format!("{:.5} / {:.5}", a.primer_ratio_max, kepler_ratio(r))
            });
        let coast_max = o
            .arcs
            .iter()
            .find(|a| a.lawden == ascent_exo::LawdenSign::NonPositive)
            .map_or("—".into(), |a| format!("{:+.2e}", a.switching_max));
        let burn_min = o.arcs.last().map_or(f64::NAN, |a| a.switching_min);
        let _ = writeln!(
            w,
            "| {} | {:.4} | {:+.2e} | {burn_min:+.2e} | {coast_max} | {coast_ratio} | {:.1} | {along} | {} |",
            c.id,
            o.kappa0,
            o.final_switching,
            coast(r),
            if o.is_satisfied() { "yes" } else { "**no**" }
        );
    }
    let _ = writeln!(
        w,
        "\n## Second table: the earlier donor-based trials\n\nEach of {} trials solves case j with \
         `solve_warm` from a *donor*: case j's own solution shifted by δ ~ U(1, 81.79 s) (30 %), or \
         another case's solution (70 %; other mode, target and for 11 cases another plane). Method: \
         `xtask/src/vv/robustness/donor.rs`.\n",
        st.donor.len()
    );
    donor::render(w, &st.donor);
    s
}

/// The command.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let o = parse(args)?;
    let clock = std::time::Instant::now();
    let st = study(&o)?;
    let runtime = clock.elapsed().as_secs_f64();
    let root = super::workspace_root();
    let path = root.join("docs/vv/exo-robustness.md");
    let page = render(&o, &st, runtime);
    let n = st.trials.len();
    let raw = st.trials.iter().filter(|t| ok(&t.raw)).count();
    let guarded = st.trials.iter().filter(|t| ok(&t.guarded)).count();
    if o.check {
        let committed = std::fs::read_to_string(&path)
            .map_err(|e| anyhow::anyhow!("{}: {e}", path.display()))?;
        let (new, old) = (outcome_lines(&page), outcome_lines(&committed));
        anyhow::ensure!(
            new == old,
            "vv exo-robustness --check: the trial outcomes differ from the committed {} \
             (first differing line: {:?} vs committed {:?}); rerun `cargo xtask vv exo-robustness \
             --trials {} --seed {}` and review",
            path.display(),
            new.iter().zip(&old).find(|(a, b)| a != b).map(|(a, _)| a),
            new.iter().zip(&old).find(|(a, b)| a != b).map(|(_, b)| b),
            o.trials,
            o.seed
        );
        let rate = guarded as f64 / n as f64;
        anyhow::ensure!(
            rate >= TARGET_RATE,
            "vv exo-robustness --check: safeguarded {guarded}/{n} = {:.2} % below the target {:.0} %",
            100.0 * rate,
            100.0 * TARGET_RATE
        );
        println!(
            "vv exo-robustness --check: raw {raw}/{n}, safeguarded {guarded}/{n} (target ≥ {:.0} %), \
             same outcomes as {} ({runtime:.1} s)",
            100.0 * TARGET_RATE,
            path.display()
        );
        return Ok(());
    }
    std::fs::create_dir_all(root.join("docs/vv"))?;
    std::fs::write(&path, page)?;
    println!(
        "vv exo-robustness: raw {raw}/{n}, safeguarded {guarded}/{n} trials converged to the optimum in {runtime:.1} s; wrote docs/vv/exo-robustness.md"
    );
    Ok(())
}

/// The lines of a rendered page without its one wall-clock figure (the "Generated … in N s"
/// line): everything else depends on the seeded trials only.
fn outcome_lines(page: &str) -> Vec<&str> {
    page.lines().filter(|l| !l.starts_with("Generated by")).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unperturbed_guess_converges_at_once_and_perturbations_stay_in_their_ranges() {
        let c = cases::select(&[9]).unwrap()[0];
        let p = c.problem().unwrap();
        let m = c.target.mode().unwrap();
        let s = solve(&p, m.as_ref(), &SolverOptions::standard()).unwrap();
        let r = solve_from_guess(&p, m.as_ref(), &s.to_guess(), &SolverOptions::standard());
        assert!(matches!(classify(&r, &s), Outcome::Success { iterations } if iterations <= 2));
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(1);
        let (pr0, pv0) = s.initial_costate_nd();
        for _ in 0..200 {
            let (g, pert) = perturb(&s, burn_out_s(&s), &mut rng);
            let angle = |a: &Vector3<f64>, b: &Vector3<f64>| {
                (a.dot(b) / (a.norm() * b.norm())).clamp(-1.0, 1.0).acos().to_degrees()
            };
            assert!((angle(&g.primer_eci, &pv0) - pert.angle_v_deg).abs() < 1e-6);
            assert!((angle(&-g.primer_rate_eci_per_s, &pr0) - pert.angle_r_deg).abs() < 1e-6);
            assert!(pert.angle_v_deg <= MAX_ANGLE_DEG && pert.angle_r_deg <= MAX_ANGLE_DEG);
            assert!((0.5..=2.0).contains(&pert.factor_v) && (0.5..=2.0).contains(&pert.factor_r));
            assert!((0.8 - 1e-12..=1.2 + 1e-12).contains(&pert.burn_factor));
            assert!((0.0..=MAX_COAST_S).contains(&g.coast_durations_s[0]));
            assert_eq!(ascent_exo::validate_guess(&p, &g), Ok(()));
            // The stated accuracy is true: it admits the optimum the guess was made from.
            assert!(stated_accuracy().admits(&g, &s), "{pert:?}");
        }
        // Same seed, same draws.
        let a = perturb(&s, 600.0, &mut rand_pcg::Pcg64Mcg::seed_from_u64(5));
        let b = perturb(&s, 600.0, &mut rand_pcg::Pcg64Mcg::seed_from_u64(5));
        assert_eq!(a, b);
    }

    #[test]
    fn every_cold_optimum_passes_the_optimality_check() {
        // The safeguard falls back to the cold start: its roots must pass the check, or the
        // guarded solve would reject the optimum itself.
        for c in cases::all_cases() {
            let p = c.problem().unwrap();
            let m = c.target.mode().unwrap();
            let s = solve(&p, m.as_ref(), &SolverOptions::standard()).unwrap();
            let o = s.optimality();
            assert!(o.is_satisfied(), "case {}: {:?}", c.id, o.violations());
        }
    }

    #[test]
    fn a_genuine_other_extremal_outside_the_guess_s_accuracy_is_replaced_by_the_cold_optimum() {
        // Trial 2 of the committed study (seed 20261213; trials 0, 1, 2 are cases 1, 2, 3):
        // case 3's guess leads the dog-leg to an extremal that passes every first-order check
        // but burns 183 s longer than the optimum (`docs/vv/exo-robustness.md`).
        let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(20261213);
        let mut last = None;
        for c in cases::select(&[1, 2, 3]).unwrap() {
            let p = c.problem().unwrap();
            let m = c.target.mode().unwrap();
            let s = solve(&p, m.as_ref(), &SolverOptions::standard()).unwrap();
            let (g, _) = perturb(&s, burn_out_s(&s), &mut rng);
            last = Some((p, m, s, g));
        }
        let (p, m, reference, guess) = last.unwrap();
        let opts = SolverOptions::standard();
        let raw = solve_from_guess(&p, m.as_ref(), &guess, &opts).unwrap();
        assert!(raw.optimality().is_satisfied(), "{:?}", raw.optimality().violations());
        let longer = raw.final_burn_duration_s() - reference.final_burn_duration_s();
        assert!(longer > 100.0, "{longer}");
        assert!(raw.final_burn_duration_s() > guess.final_burn_s / (1.0 - BURN_REL));
        assert!(!stated_accuracy().admits(&guess, &raw));
        assert!(stated_accuracy().admits(&guess, &reference));
        // Lawden's final-burn condition, reported only, is grossly violated on this one.
        assert!(raw.optimality().arcs.last().unwrap().switching_min < -0.3);
        let g = solve_guarded(&p, m.as_ref(), &guess, &opts).unwrap();
        match &g.path {
            SolvePath::ColdStart {
                rejection: GuessRejection::WorseExtremal { final_burn_s, .. },
            } => {
                assert_eq!(*final_burn_s, raw.final_burn_duration_s());
            }
            other => panic!("{other:?}"),
        }
        assert!(matches!(classify(&Ok(g.solution), &reference), Outcome::Success { .. }));
        // Without the stated accuracy the safeguard cannot tell: it returns the other extremal.
        let blind = ExoGuess { accuracy: None, ..guess };
        let g = solve_guarded(&p, m.as_ref(), &blind, &opts).unwrap();
        assert_eq!(g.path, SolvePath::Guess);
        assert_eq!(g.solution.final_burn_duration_s(), raw.final_burn_duration_s());
    }

    #[test]
    fn parses_options() {
        let o = parse(&["--trials".into(), "50".into(), "--seed".into(), "7".into()]).unwrap();
        assert_eq!(o, Options { trials: 50, seed: 7, check: false });
        let c = parse(&["--check".into()]).unwrap();
        assert_eq!(c, Options { trials: 1000, seed: 20261213, check: true });
        assert!(parse(&["--trials".into(), "0".into()]).is_err());
        assert!(parse(&["--trials".into()]).is_err());
    }
}
