//! The solve driver: builds the non-dimensional shooting system from an [`ExoProblem`], runs the
//! dog-leg method from a cold or warm guess, updates each arc's Schuler rate ω from the
//! converged trajectory and re-solves until ω is consistent, then assembles the
//! [`ExoSolution`].
//!
//! # ω per arc (§7.3 eq. 4)
//! Each arc k uses ω_k = √(μ/r̄_k³) with r̄_k the mean of the arc's start and end radius. ω is
//! held fixed during a dog-leg pass (so the system solved is one smooth function of z) and
//! updated between passes from the converged trajectory; the passes stop when no ω changes by
//! more than `omega_rel_tol` (relative). Because the unknowns are the physical state and
//! costate at the nodes, the converged z of one pass is a near-solution of the next (cold: 4–7
//! passes, the later ones taking 1–3 iterations; a warm cycle usually needs one, because the
//! warm start re-predicts the ω of the arc in flight). The passes between the first and the
//! last stop at a residual tolerance of 1e-4 × the last relative ω change: their system is
//! about to change by that much. The number of Milne panels of each burn ([`crate::burn`]) is
//! refreshed the same way.

use crate::burn::{BurnModel, n_sub_for};
use crate::coast::CoastModel;
use crate::dogleg::{self, DoglegOptions, Termination};
use crate::error::ExoError;
use crate::guess;
use crate::node::block;
use crate::problem::{ArcSpec, BurnDuration, ExoProblem};
use crate::shooting::{NdArc, Shooting};
use crate::solution::{ArcKind, ArcSolution, ExoSolution, SolveStats};
use crate::units::Units;
use ascent_modes::TerminalConditions;
use nalgebra::{DVector, Vector3};

/// Options of [`solve`] and [`solve_warm`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SolverOptions {
    /// Dog-leg options for every pass.
    pub dogleg: DoglegOptions,
    /// Maximum dog-leg passes (ω updates). `≥ 1`.
    pub max_passes: usize,
    /// Relative change of every arc's ω below which the passes stop. `> 0`.
    pub omega_rel_tol: f64,
    /// Cold start: how many of the ranked seeds are tried before giving up. `≥ 1`.
    pub max_attempts: usize,
}

impl SolverOptions {
    /// Defaults: [`DoglegOptions::standard`], 8 passes, ω tolerance 1e-7 (relative; the
    /// linear-gravity model itself is good to ~1e-3), 6 cold attempts.
    pub fn standard() -> Self {
        Self {
            dogleg: DoglegOptions::standard(),
            max_passes: 8,
            omega_rel_tol: 1e-7,
            max_attempts: 6,
        }
    }
}

/// Everything about the problem in solver units that does not depend on z.
pub(crate) struct Setup<'p> {
    pub units: Units,
    pub r0: Vector3<f64>,
    pub v0: Vector3<f64>,
    pub masses: Vec<f64>,
    pub problem: &'p ExoProblem,
}

impl<'p> Setup<'p> {
    pub(crate) fn new(problem: &'p ExoProblem) -> Self {
        let units = Units::of(problem.scales());
        Self {
            r0: problem.r_m() / units.length_m,
            v0: problem.v_m_s() / units.speed_m_s,
            masses: problem.start_masses_kg(),
            units,
            problem,
        }
    }

    /// Non-dimensional arcs for the given ω per arc and final-burn duration (for n_sub).
    pub(crate) fn arcs(&self, omegas: &[f64], t_final_nd: f64) -> Vec<NdArc> {
        let u = &self.units;
        self.problem
            .arcs()
            .iter()
            .enumerate()
            .map(|(k, spec)| match *spec {
                ArcSpec::Burn { thrust_newton, mass_flow_kg_s, duration, .. } => {
                    let (fixed, dur_s) = match duration {
                        BurnDuration::Fixed { duration_s } => {
                            (Some(duration_s / u.time_s), duration_s)
                        }
                        BurnDuration::Free => (None, t_final_nd * u.time_s),
                    };
                    NdArc::Burn {
                        model: BurnModel {
                            omega: omegas[k],
                            thrust_kg: thrust_newton / u.accel_m_s2,
                            m0_kg: self.masses[k],
                            q_kg: mass_flow_kg_s * u.time_s,
                            n_sub: n_sub_for(dur_s),
                        },
                        fixed,
                    }
                }
                ArcSpec::Coast { max_duration_s } => {
                    NdArc::Coast(CoastModel { omega: omegas[k], t_max: max_duration_s / u.time_s })
                }
            })
            .collect()
    }

    /// Final-burn burn-out (mass depletion) time, non-dimensional.
    pub(crate) fn final_depletion_nd(&self) -> f64 {
        match self.problem.arcs().last() {
            Some(ArcSpec::Burn { mass_flow_kg_s, .. }) => {
                self.masses[self.masses.len() - 1] / (mass_flow_kg_s * self.units.time_s)
            }
            _ => 0.0,
        }
    }
}

/// ω_k from the mean of each arc's start and end radius at z (μ = 1: ω = r̄^(−3/2)).
pub(crate) fn omegas_at(sys: &Shooting<'_>, z: &DVector<f64>) -> Result<Vec<f64>, ExoError> {
    Ok(sys.arc_radii(z)?.iter().map(|(a, b)| (0.5 * (a + b)).powf(-1.5)).collect())
}

pub(crate) fn validate(options: &SolverOptions) -> Result<(), ExoError> {
    if options.max_passes < 1 {
        return Err(ExoError::InvalidInput {
            quantity: "max_passes",
            value: options.max_passes as f64,
        });
    }
    if options.omega_rel_tol.is_nan() || options.omega_rel_tol <= 0.0 {
        return Err(ExoError::InvalidInput {
            quantity: "omega_rel_tol",
            value: options.omega_rel_tol,
        });
    }
    if options.max_attempts < 1 {
        return Err(ExoError::InvalidInput {
            quantity: "max_attempts",
            value: options.max_attempts as f64,
        });
    }
    Ok(())
}

/// Outcome of the ω-update passes: the converged (z, ω) or the error, the counters either way,
/// and the last iterate (z, ω) of an unconverged dog-leg pass (to continue from).
pub(crate) type PassOutcome =
    (Result<(DVector<f64>, Vec<f64>), ExoError>, SolveStats, Option<(DVector<f64>, Vec<f64>)>);

/// An unconverged cold-start attempt: ‖s‖, seed, last iterate (z, ω), error.
type Attempt = (f64, usize, DVector<f64>, Vec<f64>, ExoError);

/// Iteration budget of each cold-start seed in the first round (see [`solve`]).
const EXPLORE_ITERATIONS: usize = 60;

/// Residual tolerance of an intermediate ω pass relative to the last ω change (see [`passes`]).
const LOOSE_PASS_FACTOR: f64 = 1e-4;

/// Runs the ω-update passes from (z, ω) with the given dog-leg options. The first pass and the
/// last (the one after which ω changes by at most `omega_rel_tol`) are solved to the full
/// residual tolerance; the passes between, whose ω is about to change by `change` (relative),
/// stop at max(tolerance, 1e-4·change).
pub(crate) fn passes(
    setup: &Setup<'_>,
    mode: &dyn TerminalConditions,
    mut z: DVector<f64>,
    mut omegas: Vec<f64>,
    options: &SolverOptions,
    dogleg_options: &DoglegOptions,
    seed: usize,
) -> PassOutcome {
    let mut stats = SolveStats {
        termination: Termination::MaxIterations,
        n_iterations: 0,
        n_residual_evals: 0,
        n_jacobian_evals: 0,
        n_passes: 0,
        seed,
        residual_norm: f64::INFINITY,
    };
    let mut used = omegas.clone();
    let mut prev_step: Vec<f64> = Vec::new();
    // Residual tolerance of the current pass (loosened while ω is still moving, see below).
    let mut pass_options = *dogleg_options;
    for pass in 0..options.max_passes {
        let n = z.len();
        used.clone_from(&omegas);
        if pass + 1 == options.max_passes {
            pass_options.residual_tol = dogleg_options.residual_tol;
        }
        let sys = Shooting::new(setup.r0, setup.v0, setup.arcs(&omegas, z[n - 1]), mode);
        let rep = match dogleg::solve(&sys, &z, &pass_options) {
            Ok(rep) => rep,
            Err(e) => return (Err(e), stats, None),
        };
        stats.n_iterations += rep.n_iterations;
        stats.n_residual_evals += rep.n_residual_evals;
        stats.n_jacobian_evals += rep.n_jacobian_evals;
        stats.n_passes += 1;
        stats.termination = rep.termination;
        stats.residual_norm = rep.residual_norm;
        if rep.termination != Termination::Converged {
            let e = ExoError::NotConverged {
                termination: rep.termination,
                n_iterations: stats.n_iterations,
                residual_norm: rep.residual_norm,
            };
            return (Err(e), stats, Some((rep.z, used)));
        }
        // A loose pass may still have met the full tolerance (Newton overshoots it).
        let full_tol = rep.residual.amax() <= dogleg_options.residual_tol;
        z = rep.z;
        let new = match omegas_at(&sys, &z) {
            Ok(w) => w,
            Err(e) => return (Err(e), stats, None),
        };
        let n_sub_old: Vec<_> = sys.arcs.iter().map(n_sub_of).collect();
        let n_sub_new: Vec<_> = setup.arcs(&new, z[n - 1]).iter().map(n_sub_of).collect();
        let change = new.iter().zip(&omegas).map(|(a, b)| ((a - b) / b).abs()).fold(0.0, f64::max);
        let step: Vec<f64> = new.iter().zip(&omegas).map(|(a, b)| a - b).collect();
        // Aitken extrapolation of the linearly converging fixed point ω = r̄(ω)^(−3/2): with
        // ρ = Δₙ/Δₙ₋₁ per arc, jump to ωₙ₊₁ + Δₙρ/(1 − ρ) when 0 < ρ < 0.9.
        omegas = new
            .iter()
            .zip(&step)
            .zip(&prev_step)
            .map(|((w, d), dp)| {
                let rho = if *dp != 0.0 { d / dp } else { 0.0 };
                if rho > 0.0 && rho < 0.9 { w + d * rho / (1.0 - rho) } else { *w }
            })
            .collect();
        if prev_step.is_empty() {
            omegas = new;
        }
        prev_step = step;
        if change <= options.omega_rel_tol && n_sub_old == n_sub_new {
            if full_tol {
                return (Ok((z, used)), stats, None);
            }
            // ω has settled during a loose pass: one more pass at the full tolerance.
            pass_options.residual_tol = dogleg_options.residual_tol;
        } else {
            // While ω still moves by `change`, the next system differs from this one by about
            // that much; solving it below LOOSE_PASS_FACTOR·change is wasted work (the last
            // pass, with ω settled, always runs at the full tolerance).
            pass_options.residual_tol = dogleg_options.residual_tol.max(LOOSE_PASS_FACTOR * change);
        }
    }
    // The last pass converged but ω still moved: return the ω that z solves exactly.
    (Ok((z, used)), stats, None)
}

fn n_sub_of(a: &NdArc) -> usize {
    match a {
        NdArc::Burn { model, .. } => model.n_sub,
        NdArc::Coast(_) => 0,
    }
}

/// Assembles the public solution from a converged z (re-solved ω included in `omegas`).
pub(crate) fn assemble(
    setup: &Setup<'_>,
    mode: &dyn TerminalConditions,
    z: DVector<f64>,
    omegas: &[f64],
    stats: SolveStats,
) -> Result<ExoSolution, ExoError> {
    let n = z.len();
    // `omegas` are the ω of the last converged pass: z solves exactly this system.
    let sys = Shooting::new(setup.r0, setup.v0, setup.arcs(omegas, z[n - 1]), mode);
    let ev = sys.evaluate(&z, false)?;
    let u = setup.units;
    let mut arcs = Vec::with_capacity(ev.len());
    let mut t = 0.0;
    for (k, e) in ev.iter().enumerate() {
        let (kind, end_mass) = match &sys.arcs[k] {
            NdArc::Burn { model, .. } => (ArcKind::Burn, model.mass_at(e.duration)),
            NdArc::Coast(_) => (ArcKind::Coast, setup.masses[k]),
        };
        let dur_s = e.duration * u.time_s;
        arcs.push(ArcSolution {
            kind,
            start_time_s: t,
            duration_s: dur_s,
            start_mass_kg: setup.masses[k],
            end_mass_kg: end_mass,
            reference_radius_m: sys.arcs[k].omega().powf(-2.0 / 3.0) * u.length_m,
        });
        t += dur_s;
    }
    let last =
        ev.last().ok_or(ExoError::InvalidArcSequence(crate::error::ArcSequenceError::Empty))?;
    let y = last.map.y1;
    let kappa0 = match &sys.arcs[ev.len() - 1] {
        NdArc::Burn { model, .. } => {
            let w2 = model.omega * model.omega;
            let h0 = block(&y, 2).dot(&block(&y, 1)) - w2 * block(&y, 3).dot(&block(&y, 0));
            h0 + model.thrust_kg / model.mass_at(last.duration) * block(&y, 3).norm()
        }
        NdArc::Coast(_) => f64::NAN,
    };
    Ok(ExoSolution {
        units: u,
        arcs_nd: sys.arcs.clone(),
        starts: ev.iter().map(|e| e.y0).collect(),
        durations_nd: ev.iter().map(|e| e.duration).collect(),
        final_node: y,
        z,
        arcs,
        stats,
        kappa0,
    })
}

/// Cold-start solve: the ranked deterministic guesses of `guess.rs` are tried in order with a
/// budget of 60 dog-leg iterations each until one converges; if none does, the attempt that
/// got closest (smallest ‖s‖) is continued with the full `max_iterations`.
pub fn solve(
    problem: &ExoProblem,
    mode: &dyn TerminalConditions,
    options: &SolverOptions,
) -> Result<ExoSolution, ExoError> {
    validate(options)?;
    let setup = Setup::new(problem);
    let candidates = guess::cold_candidates(&setup, mode)?;
    let mut totals = (0, 0, 0);
    let mut add = |st: &SolveStats| {
        totals.0 += st.n_iterations;
        totals.1 += st.n_residual_evals;
        totals.2 += st.n_jacobian_evals;
        totals
    };
    let finish = |z, omegas: Vec<f64>, stats: SolveStats, t: (usize, usize, usize)| {
        let stats =
            SolveStats { n_iterations: t.0, n_residual_evals: t.1, n_jacobian_evals: t.2, ..stats };
        assemble(&setup, mode, z, &omegas, stats)
    };
    // Round 1: every seed with a small budget; most cases converge on the first seed.
    let explore = DoglegOptions {
        max_iterations: options.dogleg.max_iterations.min(EXPLORE_ITERATIONS),
        ..options.dogleg
    };
    let mut best: Option<Attempt> = None;
    let mut last_error = None;
    for (seed, cand) in candidates.into_iter().take(options.max_attempts).enumerate() {
        let (z, omegas) = match cand.guess(&setup, mode) {
            Ok(g) => g,
            Err(e) => {
                last_error = Some(e);
                continue;
            }
        };
        let (outcome, stats, last) = passes(&setup, mode, z, omegas, options, &explore, seed);
        let t = add(&stats);
        match outcome {
            Ok((z, omegas)) => return finish(z, omegas, stats, t),
            Err(e) => {
                if let Some((z, w)) = last
                    && best.as_ref().is_none_or(|b| stats.residual_norm < b.0)
                {
                    best = Some((stats.residual_norm, seed, z, w, e.clone()));
                }
                last_error = Some(e);
            }
        }
    }
    // Round 2: continue the most advanced attempt with the full budget.
    let Some((_, seed, z, w, error)) = best else {
        return Err(
            last_error.unwrap_or(ExoError::NonFinite { context: "no cold-start candidate" })
        );
    };
    let (outcome, stats, _) = passes(&setup, mode, z, w, options, &options.dogleg, seed);
    let t = add(&stats);
    match outcome {
        Ok((z, omegas)) => finish(z, omegas, stats, t),
        Err(ExoError::NotConverged { termination, residual_norm, .. }) => {
            Err(ExoError::NotConverged { termination, n_iterations: t.0, residual_norm })
        }
        Err(_) => Err(error),
    }
}

/// Warm-start solve from a previous solution, `elapsed_s` seconds after that solution's initial
/// time (1 Hz closed-loop cycles): the new problem's arcs must be the previous arcs still to fly.
pub fn solve_warm(
    problem: &ExoProblem,
    mode: &dyn TerminalConditions,
    previous: &ExoSolution,
    elapsed_s: f64,
    options: &SolverOptions,
) -> Result<ExoSolution, ExoError> {
    validate(options)?;
    let setup = Setup::new(problem);
    let (z, omegas) = guess::warm_guess(&setup, previous, elapsed_s)?;
    let (outcome, stats, _) = passes(&setup, mode, z, omegas, options, &options.dogleg, 0);
    let (z, omegas) = outcome?;
    assemble(&setup, mode, z, &omegas, stats)
}

#[cfg(test)]
mod tests;
