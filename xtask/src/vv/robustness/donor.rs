//! The earlier, donor-based robustness trials (kept as the second table of
//! `docs/vv/exo-robustness.md`): each trial solves case j with `solve_warm(problem_j, mode_j,
//! donor, δ)` from a converged *donor* solution shifted by δ inside its first burn:
//! - *self, shifted* (30 % of trials): donor = case j's own solution, δ ~ U(1, 81.79) s;
//! - *cross-case* (70 %): donor = another case drawn uniformly from the 41 (other modes,
//!   targets and, for 11 of the 41, another orbit plane), δ = 0 or U(0, 81.79) s (equal odds).
//!
//! The perturbation is measured, not prescribed (angle of the guess primer to the optimal
//! one, etc.). This was the only possible study before `ascent_exo::solve_from_guess`
//! existed; the prescribed study of `robustness.rs` replaces it as the headline.

use super::super::cases::{BURN1, Case};
use super::SAME_OPTIMUM_TOL_S;
use ascent_exo::{ExoError, ExoSolution, SolverOptions, solve_warm};
use rand::{RngExt, SeedableRng};
use std::fmt::Write;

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
        /// Coast of that solution, s.
        coast_s: f64,
        /// First violated condition of `ExoSolution::optimality` (None: passes).
        violation: Option<&'static str>,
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
                Outcome::OtherExtremal {
                    iterations,
                    burn_diff_s: d,
                    kappa0: s.kappa0(),
                    coast_s: s.coast_durations_s().first().copied().unwrap_or(0.0),
                    violation: s.optimality().violations().first().map(|v| v.condition),
                }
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

/// Runs the donor trials, seeded, round-robin over the solved cases `refs`.
pub fn study(refs: &[(Case, ExoSolution)], trials: usize, seed: u64) -> anyhow::Result<Vec<Trial>> {
    anyhow::ensure!(refs.len() >= 2, "fewer than two reference solutions");
    let mut rng = rand_pcg::Pcg64Mcg::seed_from_u64(seed);
    let mut out = Vec::with_capacity(trials);
    for k in 0..trials {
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
        out.push(trial(c, reference, dc, donor, kind, shift_s)?);
    }
    Ok(out)
}

fn is_success(t: &Trial) -> bool {
    matches!(t.outcome, Outcome::Success { .. })
}

fn rate(ts: &[&Trial]) -> String {
    let n = ts.len();
    let s = ts.iter().filter(|t| is_success(t)).count();
    if n == 0 { "—".into() } else { format!("{s}/{n} ({:.1} %)", 100.0 * s as f64 / n as f64) }
}

/// The page section: one summary table.
pub fn render(w: &mut String, trials: &[Trial]) {
    let all: Vec<&Trial> = trials.iter().collect();
    let by = |k: Kind| trials.iter().filter(move |t| t.kind == k);
    let other = |ts: &[&Trial]| {
        ts.iter().filter(|t| matches!(t.outcome, Outcome::OtherExtremal { .. })).count()
    };
    let _ = writeln!(
        w,
        "| subset | to the optimum | other root | primer angle median (°) |\n|---|---|---|---|"
    );
    let med = |ts: &[&Trial]| {
        let mut v: Vec<f64> = ts.iter().map(|t| t.primer_angle_deg).collect();
        v.sort_by(f64::total_cmp);
        v.get(v.len() / 2).map_or("—".into(), |x| format!("{x:.1}"))
    };
    let sub = |name: &str, ts: Vec<&Trial>, w: &mut String| {
        let _ = writeln!(w, "| {name} | {} | {} | {} |", rate(&ts), other(&ts), med(&ts));
    };
    sub("all", all, w);
    sub("self, shifted", by(Kind::SelfShifted).collect(), w);
    sub("cross-case, same plane", by(Kind::CrossCase).filter(|t| t.same_plane).collect(), w);
    sub("cross-case, other plane", by(Kind::CrossCase).filter(|t| !t.same_plane).collect(), w);
    let others: Vec<(f64, Option<&'static str>, f64)> = trials
        .iter()
        .filter_map(|t| match t.outcome {
            Outcome::OtherExtremal { coast_s, violation, kappa0, .. } => {
                Some((coast_s, violation, kappa0))
            }
            _ => None,
        })
        .collect();
    let collapsed = others.iter().filter(|o| o.0 < 1e-3).count();
    let flagged = others.iter().filter(|o| o.1.is_some()).count();
    let _ = writeln!(
        w,
        "\nThe {} \"other roots\" of this table (κ₀ > 0 in {}): {collapsed} have the coast collapsed to \
         zero length (z_c = −π/2, where eq. (37) holds whatever H₀); {flagged} fail the optimality check \
         (a collapsed coast with S̃(ignition) < 0: a longer coast would save propellant, not a KKT \
         point); the {} others pass it: genuine local extremals of the report's model.",
        others.len(),
        others.iter().filter(|o| o.2 > 0.0).count(),
        others.len() - flagged
    );
}
