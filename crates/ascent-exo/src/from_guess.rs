//! Solving from a caller-supplied guess: the public, SI guess type [`ExoGuess`], its extraction
//! from a solution ([`ExoSolution::to_guess`]), its validation, and [`solve_from_guess`].
//!
//! # What a guess is
//! The free parameters of the shooting problem once the nodes are filled by forward
//! propagation: the initial costate up to its positive scale (§8: any positive multiple is
//! equally optimal, eq. 13 fixes it) and the durations of the optimised arcs. In SI:
//! - `primer_eci`: the initial primer p_V(t₀) (its direction is the initial thrust direction,
//!   §7.3); any positive length;
//! - `primer_rate_eci_per_s`: the primer's relative rate (dp_V/dt)/‖p_V‖ at t₀, 1/s. By the
//!   costate equation (§7.3 eq. 11) p_V' = −p_r, so this is −p_r/‖p_V‖ per second, independent of
//!   the costate's scale: its component across the primer is the thrust direction's turn rate
//!   (rad/s), its component along it the primer magnitude's logarithmic rate;
//! - `coast_durations_s`: one per coast of the problem, in [0, its `max_duration_s`];
//! - `final_burn_s`: the final (free) burn, in (0, burn-out), burn-out = its start mass / ṁ;
//! - `accuracy`: optionally, the caller's bounds on the guess's error ([`GuessAccuracy`]:
//!   final burn, initial primer direction, primer-rate direction and magnitude).
//!   [`solve_from_guess`] ignores it; [`crate::solve_guarded`] compares a root the bounds
//!   exclude with the cold start's extremal.
//!
//! # What [`solve_from_guess`] does
//! 1. validates the guess against the problem ([`crate::GuessError`], field and range named);
//! 2. builds the non-dimensional costate p_V = p̂, p_r = −(rate)·T (T the time unit of §7.3)
//!    and normalises it by §8 eq. (13), ‖p_r‖² + ω₀²‖p_V‖² = 1;
//! 3. fills every node by forward propagation (as the cold seeds of `guess.rs`), so that every
//!    continuity residual is zero and the guess is exactly the costate and durations given; ω
//!    per arc is made consistent with the filled trajectory by repeated fill/update rounds (to
//!    `omega_rel_tol`);
//! 4. runs the dog-leg with the ω passes of `solver.rs`.
//!
//! Two honest repairs follow, both local to the guess (no scan, no other seeds):
//! - *restart*: if the dog-leg pass fails, its last iterate's initial costate is re-normalised
//!   and its nodes forward-filled again (continuity defects discarded, costate and durations
//!   kept: a different, often better conditioned start for the same unknowns);
//! - *reopen a falsely collapsed coast*: the switching equation (1 + sin z_c)H₀ = 0 (eq. 37) is
//!   also solved by z_c = −π/2 whatever H₀, and from a far guess the dog-leg often lands
//!   there (t_c = 0) although the switching function at ignition is negative, i.e. a longer
//!   coast saves propellant (`optimality.rs`, coast KKT condition). Such a root is not a KKT
//!   point of the problem, so the coast is reopened — at the guess's coast (at least 5 % of
//!   the bound), then 25 % and 50 % of the bound, from the root's costate and from the guess's
//!   — and the first root that is not falsely collapsed is returned (else the collapsed one);
//! - *homotopy*, when the restart fails too: h(z, λ) = s(z) − (1 − λ)s(z₀), z₀ the filled
//!   guess (a root at λ = 0), followed in 4 stages λ = ¼ … 1 (≤ 100 dog-leg iterations each, ω
//!   fixed), then the ω passes from the λ = 1 root.
//!
//! Falling back to the cold start is a policy, not done here: [`crate::solve_guarded`].
//!
//! # Measured effect (`cargo xtask vv exo-robustness`, prescribed perturbations ≤ 60°)
//! Without the coast reopening a 205-trial pilot (`--trials 205 --seed 1`) converged to the
//! optimum in 54 % of the trials, most misses being falsely collapsed coasts; with it the 1000
//! trials of `docs/vv/exo-robustness.md` reach 89.2 %, and the homotopy adds 0.4 points (89.6 %;
//! 89.8 % in the current page, where `solve_guarded` reaches 99.4 %).
//! Tried on `--trials 205 --seed 3` (182/205 with the above) and dropped for no gain: an initial
//! trust radius of 1 or 0.1 instead of 100 (184, 181), a 5× iteration budget on the restart
//! (182: the iterations that ran out stall instead), re-seeding the coast at ¼ and ½ of its bound
//! after a failure (183), solving with the coast frozen before freeing it (183). The remaining
//! misses are dog-leg runs that crawl to a stall at ‖s‖ ≈ 1e-3–1e-2 with a well-conditioned
//! Jacobian (condition 1e4–1e5), i.e. strongly curved valleys of ‖s‖², and roots that are other
//! extremals.

use crate::dogleg::{self, DoglegOptions, NonlinearSystem, Termination};
use crate::error::{ExoError, GuessError};
use crate::guess::forward_fill;
use crate::node::block;
use crate::problem::{ArcSpec, ExoProblem};
use crate::shooting::{NdArc, Shooting};
use crate::solution::{ExoSolution, SolveStats};
use crate::solver::{Setup, SolverOptions, assemble, omegas_at, passes, validate};
use ascent_modes::TerminalConditions;
use nalgebra::{DMatrix, DVector, Vector3};

/// Smallest coast parameter offset above −π/2 (t_c = (t_max/2)(1 + sin z) is stationary at
/// −π/2, so a coast guessed at exactly zero could never open): 1e-3 rad, t_c ≈ 2.5e-7 t_max.
const MIN_COAST_PARAM_OFFSET: f64 = 1e-3;
/// Most rounds of forward fill and ω update used to build z from a guess (the fixed point
/// ω = r̄(ω)^(−3/2) converges linearly, typically in 5–10 rounds to 1e-7).
const MAX_FILL_ROUNDS: usize = 40;

/// A guess of the exo-atmospheric solution, SI (see the module doc of `from_guess.rs`).
#[derive(Debug, Clone, PartialEq)]
pub struct ExoGuess {
    /// Initial primer vector p_V(t₀), ECI (the frame of the [`ExoProblem`]); its direction is
    /// the initial thrust direction, its length is irrelevant. Finite, non-zero.
    pub primer_eci: Vector3<f64>,
    /// Relative primer rate (dp_V/dt)/‖p_V‖ = −p_r/‖p_V‖ at t₀, 1/s, ECI. Finite.
    pub primer_rate_eci_per_s: Vector3<f64>,
    /// Duration of each coast in flight order, s, each in [0, the coast's `max_duration_s`].
    pub coast_durations_s: Vec<f64>,
    /// Duration of the final (free) burn, s, in (0, burn-out) (exclusive).
    pub final_burn_s: f64,
    /// The caller's bounds on this guess's error with respect to the optimum; `None`:
    /// unknown. Only [`crate::solve_guarded`] uses it (its module doc): a root the bounds
    /// exclude ([`GuessAccuracy::admits`]) is not the optimum the guess approximates, and is
    /// compared with the cold start's.
    pub accuracy: Option<GuessAccuracy>,
}

impl ExoSolution {
    /// The solution as a guess: its initial primer, primer rate and durations.
    /// [`solve_from_guess`] from it converges back in at most a couple of iterations.
    pub fn to_guess(&self) -> ExoGuess {
        let (p_r, p_v) = self.initial_costate_nd();
        ExoGuess {
            primer_eci: p_v,
            primer_rate_eci_per_s: -p_r / (p_v.norm() * self.units.time_s),
            coast_durations_s: self.coast_durations_s(),
            final_burn_s: self.final_burn_duration_s(),
            accuracy: None,
        }
    }
}

fn out_of_range(field: &'static str, index: usize, value: f64, min: f64, max: f64) -> ExoError {
    ExoError::InvalidGuess(GuessError::OutOfRange { field, index, value, min, max })
}

/// Checks `guess` against `problem` (see the field docs of [`ExoGuess`]).
pub fn validate_guess(problem: &ExoProblem, guess: &ExoGuess) -> Result<(), ExoError> {
    let inf = f64::INFINITY;
    for (i, c) in guess.primer_eci.iter().enumerate() {
        if !c.is_finite() {
            return Err(out_of_range("primer_eci", i, *c, -inf, inf));
        }
    }
    let n = guess.primer_eci.norm();
    if !(n > 0.0 && n.is_finite()) {
        // The norm must be positive (exclusive bound 0).
        return Err(out_of_range("|primer_eci|", 0, n, 0.0, inf));
    }
    for (i, c) in guess.primer_rate_eci_per_s.iter().enumerate() {
        if !c.is_finite() {
            return Err(out_of_range("primer_rate_eci_per_s", i, *c, -inf, inf));
        }
    }
    let bounds: Vec<f64> = problem
        .arcs()
        .iter()
        .filter_map(|a| match a {
            ArcSpec::Coast { max_duration_s } => Some(*max_duration_s),
            ArcSpec::Burn { .. } => None,
        })
        .collect();
    if bounds.len() != guess.coast_durations_s.len() {
        return Err(ExoError::InvalidGuess(GuessError::CoastCount {
            expected: bounds.len(),
            got: guess.coast_durations_s.len(),
        }));
    }
    for (i, (t, max)) in guess.coast_durations_s.iter().zip(&bounds).enumerate() {
        if !(t.is_finite() && *t >= 0.0 && t <= max) {
            return Err(out_of_range("coast_durations_s", i, *t, 0.0, *max));
        }
    }
    let burn_out_s = match problem.arcs().last() {
        Some(ArcSpec::Burn { mass_flow_kg_s, .. }) => {
            problem.start_masses_kg().last().copied().unwrap_or(0.0) / mass_flow_kg_s
        }
        _ => 0.0,
    };
    let t = guess.final_burn_s;
    if !(t.is_finite() && t > 0.0 && t < burn_out_s) {
        return Err(out_of_range("final_burn_s", 0, t, 0.0, burn_out_s));
    }
    match &guess.accuracy {
        Some(a) => a.validate(),
        None => Ok(()),
    }
}

/// The unknowns z (nodes forward-filled) and ω per arc for a costate (p_r, p_V) up to scale and
/// the durations (coast durations and final burn, non-dimensional).
pub(crate) fn filled_z(
    setup: &Setup<'_>,
    mode: &dyn TerminalConditions,
    p_r: &Vector3<f64>,
    p_v: &Vector3<f64>,
    coasts_nd: &[f64],
    t_final_nd: f64,
    omega_rel_tol: f64,
) -> Result<(DVector<f64>, Vec<f64>), ExoError> {
    let m = setup.problem.arcs().len();
    let mut omegas = vec![setup.r0.norm().powf(-1.5); m];
    let mut z = DVector::zeros(0);
    for _ in 0..MAX_FILL_ROUNDS {
        let sys = Shooting::new(setup.r0, setup.v0, setup.arcs(&omegas, t_final_nd), mode);
        let w0 = sys.arcs[0].omega();
        let scale = (p_r.norm_squared() + w0 * w0 * p_v.norm_squared()).sqrt();
        z = DVector::zeros(sys.layout.n);
        z.rows_mut(0, 3).copy_from(&(p_r / scale));
        z.rows_mut(3, 3).copy_from(&(p_v / scale));
        let mut i_coast = 0;
        for (k, arc) in sys.arcs.iter().enumerate() {
            if let (Some(col), NdArc::Coast(c)) = (sys.layout.coast_param[k], arc) {
                let lo = -std::f64::consts::FRAC_PI_2 + MIN_COAST_PARAM_OFFSET;
                z[col] = c.parameter(coasts_nd[i_coast]).max(lo);
                i_coast += 1;
            }
        }
        z[sys.layout.t_final()] = t_final_nd;
        forward_fill(&sys, &mut z)?;
        let new = omegas_at(&sys, &z)?;
        let change = new.iter().zip(&omegas).map(|(a, b)| ((a - b) / b).abs()).fold(0.0, f64::max);
        if change <= omega_rel_tol {
            break;
        }
        omegas = new;
    }
    Ok((z, omegas))
}

/// Solves `problem` for `mode` from `guess` (see the module doc): validation, eq. (13)
/// normalisation, forward-filled nodes, dog-leg with ω passes, one restart from the last
/// iterate, and the reopening of a falsely collapsed coast. No fallback to the cold start: see
/// [`crate::solve_guarded`] for that policy.
pub fn solve_from_guess(
    problem: &ExoProblem,
    mode: &dyn TerminalConditions,
    guess: &ExoGuess,
    options: &SolverOptions,
) -> Result<ExoSolution, ExoError> {
    validate(options)?;
    validate_guess(problem, guess)?;
    let setup = Setup::new(problem);
    let u = setup.units;
    let p_v = guess.primer_eci / guess.primer_eci.norm();
    let p_r = -guess.primer_rate_eci_per_s * u.time_s;
    let coasts: Vec<f64> = guess.coast_durations_s.iter().map(|t| t / u.time_s).collect();
    let t_f = guess.final_burn_s / u.time_s;
    let mut total = Totals::default();
    let first = solve_filled(&setup, mode, (&p_r, &p_v), &coasts, t_f, options, &mut total);
    let sol = first?;
    // A coast collapsed onto its lower bound with S̃(ignition) < 0 is a spurious root of
    // eq. (37) (module doc): reopen it, from the root's costate and then the guess's, at the
    // guess's coast and at 1/4 and 1/2 of the bound.
    if !collapsed_wrongly(&sol) {
        return Ok(sol);
    }
    let (pr_root, pv_root) = sol.initial_costate_nd();
    let t_f_root = sol.final_burn_duration_s() / u.time_s;
    let bounds: Vec<f64> = setup
        .problem
        .arcs()
        .iter()
        .filter_map(|a| match a {
            ArcSpec::Coast { max_duration_s } => Some(max_duration_s / u.time_s),
            ArcSpec::Burn { .. } => None,
        })
        .collect();
    for frac in [None, Some(0.25), Some(0.5)] {
        let reopened: Vec<f64> = coasts
            .iter()
            .zip(&bounds)
            .map(|(c, max)| match frac {
                None => c.max(0.05 * max),
                Some(f) => f * max,
            })
            .collect();
        for (costate, t) in [((&pr_root, &pv_root), t_f_root), ((&p_r, &p_v), t_f)] {
            if let Ok(s) = solve_filled(&setup, mode, costate, &reopened, t, options, &mut total)
                && !collapsed_wrongly(&s)
            {
                return Ok(s);
            }
        }
    }
    Ok(sol.with_totals(&total))
}

/// Iteration counters summed over every dog-leg run of one [`solve_from_guess`].
#[derive(Debug, Clone, Copy, Default)]
struct Totals {
    iterations: usize,
    residual_evals: usize,
    jacobian_evals: usize,
    passes: usize,
}

impl Totals {
    fn add(&mut self, s: &SolveStats) {
        self.iterations += s.n_iterations;
        self.residual_evals += s.n_residual_evals;
        self.jacobian_evals += s.n_jacobian_evals;
        self.passes += s.n_passes;
    }
    fn stats(&self, last: &SolveStats) -> SolveStats {
        SolveStats {
            n_iterations: self.iterations,
            n_residual_evals: self.residual_evals,
            n_jacobian_evals: self.jacobian_evals,
            n_passes: self.passes,
            ..*last
        }
    }
}

impl ExoSolution {
    fn with_totals(mut self, t: &Totals) -> Self {
        self.stats = t.stats(&self.stats);
        self
    }
}

/// A coast on its lower bound whose ignition switching function says "coast longer".
fn collapsed_wrongly(s: &ExoSolution) -> bool {
    s.optimality().coasts.iter().any(|c| {
        c.bound == crate::optimality::CoastBound::Lower
            && (c.switching_at_ignition.is_nan()
                || c.switching_at_ignition < -crate::optimality::SWITCHING_ABS_TOL)
    })
}

/// One solve from a costate (up to scale) and durations: fill, passes, and one restart from
/// the last iterate when the passes fail. Counters go to `total` (and the returned stats).
fn solve_filled(
    setup: &Setup<'_>,
    mode: &dyn TerminalConditions,
    (p_r, p_v): (&Vector3<f64>, &Vector3<f64>),
    coasts_nd: &[f64],
    t_final_nd: f64,
    options: &SolverOptions,
    total: &mut Totals,
) -> Result<ExoSolution, ExoError> {
    let tol = options.omega_rel_tol;
    let (z0, omegas0) = filled_z(setup, mode, p_r, p_v, coasts_nd, t_final_nd, tol)?;
    let (outcome, stats, last) =
        passes(setup, mode, z0.clone(), omegas0.clone(), options, &options.dogleg, 0);
    total.add(&stats);
    let error = match outcome {
        Ok((z, omegas)) => return assemble(setup, mode, z, &omegas, total.stats(&stats)),
        Err(e) => e,
    };
    // One restart from the last iterate's costate and durations, nodes forward-filled.
    let Some((z_last, w_last)) = last else { return Err(error) };
    let Ok((z, omegas)) = refill(setup, mode, &z_last, &w_last, tol) else { return Err(error) };
    let (outcome, stats, _) = passes(setup, mode, z, omegas, options, &options.dogleg, 1);
    total.add(&stats);
    let error = match outcome {
        Ok((z, omegas)) => return assemble(setup, mode, z, &omegas, total.stats(&stats)),
        Err(ExoError::NotConverged { termination, residual_norm, .. }) => {
            ExoError::NotConverged { termination, n_iterations: total.iterations, residual_norm }
        }
        Err(e) => e,
    };
    // Last: a homotopy from the filled guess, then the ω passes from its end point.
    let Some(z) = homotopy(setup, mode, &z0, &omegas0, options, total) else { return Err(error) };
    let (outcome, stats, _) = passes(setup, mode, z, omegas0, options, &options.dogleg, 2);
    total.add(&stats);
    match outcome {
        Ok((z, omegas)) => assemble(setup, mode, z, &omegas, total.stats(&stats)),
        Err(_) => Err(error),
    }
}

/// Stages of the homotopy λ = 1/N, 2/N, … 1.
const HOMOTOPY_STAGES: usize = 4;
/// Dog-leg iteration budget of each homotopy stage.
const HOMOTOPY_STAGE_ITERATIONS: usize = 100;

/// h(z, λ) = s(z) − (1 − λ) s(z₀): the guess's own residual removed in stages, z₀ solving
/// λ = 0 exactly.
struct Homotopy<'a> {
    sys: &'a Shooting<'a>,
    offset: DVector<f64>,
}

impl NonlinearSystem for Homotopy<'_> {
    fn dim(&self) -> usize {
        self.sys.layout.n
    }
    fn residual(&self, z: &DVector<f64>) -> Option<DVector<f64>> {
        self.sys.residual_checked(z).ok().map(|s| s - &self.offset)
    }
    fn jacobian(&self, z: &DVector<f64>) -> Option<DMatrix<f64>> {
        self.sys.jacobian_checked(z).ok()
    }
}

/// Follows h(z, λ) = 0 from z₀ (λ = 0) to λ = 1 with ω fixed, each stage started from the
/// previous root; `None` if a stage fails.
fn homotopy(
    setup: &Setup<'_>,
    mode: &dyn TerminalConditions,
    z0: &DVector<f64>,
    omegas: &[f64],
    options: &SolverOptions,
    total: &mut Totals,
) -> Option<DVector<f64>> {
    let n = z0.len();
    let sys = Shooting::new(setup.r0, setup.v0, setup.arcs(omegas, z0[n - 1]), mode);
    let s0 = sys.residual_checked(z0).ok()?;
    let stage = DoglegOptions { max_iterations: HOMOTOPY_STAGE_ITERATIONS, ..options.dogleg };
    let mut z = z0.clone();
    for k in 1..=HOMOTOPY_STAGES {
        let lambda = k as f64 / HOMOTOPY_STAGES as f64;
        let h = Homotopy { sys: &sys, offset: &s0 * (1.0 - lambda) };
        let rep = dogleg::solve(&h, &z, &stage).ok()?;
        total.iterations += rep.n_iterations;
        total.residual_evals += rep.n_residual_evals;
        total.jacobian_evals += rep.n_jacobian_evals;
        if rep.termination != Termination::Converged {
            return None;
        }
        z = rep.z;
    }
    Some(z)
}

/// The costate and durations of iterate `z` (ω `omegas`), nodes forward-filled again.
fn refill(
    setup: &Setup<'_>,
    mode: &dyn TerminalConditions,
    z: &DVector<f64>,
    omegas: &[f64],
    omega_rel_tol: f64,
) -> Result<(DVector<f64>, Vec<f64>), ExoError> {
    let n = z.len();
    let sys = Shooting::new(setup.r0, setup.v0, setup.arcs(omegas, z[n - 1]), mode);
    let y0 = sys.start_node(z, 0);
    let coasts: Vec<f64> = (0..sys.layout.n_arcs)
        .filter(|k| matches!(sys.arcs[*k], NdArc::Coast(_)))
        .map(|k| sys.duration(z, k).0)
        .collect();
    let t_f = z[n - 1];
    let depletion = setup.final_depletion_nd();
    if !(t_f > 0.0 && t_f < depletion) {
        return Err(ExoError::NonFinite { context: "restart final burn outside (0, burn-out)" });
    }
    filled_z(setup, mode, &block(&y0, 2), &block(&y0, 3), &coasts, t_f, omega_rel_tol)
}

mod accuracy;
pub use accuracy::GuessAccuracy;

#[cfg(test)]
pub(crate) mod tests;
