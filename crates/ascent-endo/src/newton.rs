//! The modified Newton method of §5.2 (eqs. 10–12): d_j from J d_j = −E (eq. 10), then the
//! halving line search σ_j = 2^−i, the largest with ‖E(Y + σd)‖² < ‖E(Y)‖² (eq. 11), and
//! Y ← Y + σ_j d_j (eq. 12). Stops when ‖E‖₂ ≤ tolerance.
//!
//! # Chord (simplified Newton) steps
//! §5.2's method is a *modified* Newton method; we also reuse the LU factors of J across
//! iterations (and, through [`NewtonState`], across the fixed-t_f solves of the §6.1 secant and
//! from one warm guidance cycle to the next, the factors travelling in the `Solution`):
//! a step d = −J_old⁻¹E with σ = 1 is a **chord step**. It is accepted only if it contracts the
//! residual, ‖E(Y + d)‖₂ ≤ θ_max ‖E(Y)‖₂ with θ_max = [`NewtonOptions::chord_contraction`];
//! otherwise it is discarded and J is re-evaluated and re-factorised at the current Y, and a
//! full Newton step with the halving line search follows (so every Y the run accepts has a
//! smaller ‖E‖ than the previous one, as with eq. 11). θ_max = 0.5: a chord step costs a
//! residual and a back-substitution, ≈ 1/10 of a Jacobian and factorisation at M = 30
//! (`docs/benchmarks.md`), so a contraction rate 0.5 still reaches the tolerance sooner than
//! fresh Jacobians. θ_max = 0 disables chord steps (every iteration is a full Newton step).
//! The rule does not look at the age of the factors: factors from earlier cycles are used as
//! long as they contract by θ_max (20 chained X-33 cycles, 10 s apart, need 10 Jacobians with
//! carried factors and 21 with fresh ones per cycle, bordered t_f; 12 and 22 with the secant; test
//! `warm_cycles_with_carried_factors_match_fresh_jacobians`). The converged Y meets the same
//! ‖E‖₂ ≤ tolerance as a full Newton run, so the solution is the same to that tolerance.
//!
//! # Systems
//! The loop (`run`) solves any `NewtonSystem`: the fixed-t_f transcription
//! ([`FdSystem`], E(Y) = 0) and the free-t_f system of [`crate::bordered`] ((Y, t_f) with the
//! J = J* row), whose step is the block elimination with the t_f column kept with the factors
//! (`Border`), and whose `max_step` shortens a step that would move t_f by more than the
//! secant's limit.

use crate::linear::{AnySolver, BandedSolver, LinearSolverKind};
use crate::transcription::{FdSystem, JacobianMethod};
use ascent_modes::TerminalConditions;

/// Why Newton stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Termination {
    /// ‖E‖₂ ≤ tolerance (or a stall at ‖E‖₂ ≤ `acceptable_tolerance`, [`NewtonOptions`]).
    Converged,
    /// No σ = 2^−i, i ≤ max_halvings, decreased ‖E‖².
    LineSearchFailed,
    /// Iteration limit reached.
    MaxIterations,
    /// The linear solve failed (zero pivot).
    Singular,
    /// E or the step contained NaN/∞ (also: Y of the wrong length).
    NonFinite,
}

/// Newton options.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonOptions {
    /// Convergence tolerance on ‖E‖₂ (nd). `> 0`.
    pub tolerance: f64,
    /// A run that stalls (line search failed or iteration limit) with ‖E‖₂ at or below this is
    /// reported [`Termination::Converged`] (its `residual_norm` tells how far it got): the noise
    /// floor of a Newton iteration whose Jacobian is inexact (the wind's second derivatives
    /// are not in the AD Jacobian, crate doc). `>= tolerance`; [`Self::auto`] sets it equal to
    /// `tolerance` (no relaxation).
    pub acceptable_tolerance: f64,
    /// Iteration limit.
    pub max_iterations: usize,
    /// Largest i in σ = 2^−i (eq. 11).
    pub max_halvings: usize,
    /// Jacobian of f: finite differences (report) or forward AD.
    pub jacobian: JacobianMethod,
    /// Linear solver.
    pub linear: LinearSolverKind,
    /// θ_max of the chord steps (module doc): a step with the kept factors is accepted if it
    /// reduces ‖E‖₂ by at least this factor; `0` = a fresh Jacobian every iteration. `[0, 1)`.
    pub chord_contraction: f64,
}

impl NewtonOptions {
    /// Tolerance 1e-9, 50 iterations, 30 halvings, and the faster Jacobian and linear solver
    /// of our measurements (bench profile, 2-core machine, 2026-12): block Jacobian at M = 40,
    /// forward AD 5.1 ms vs central differences 8.8 ms (`benches/jacobian.rs`); Newton step,
    /// banded 0.27 / 0.81 / 1.33 / 3.07 ms vs faer sparse LU (symbolic reused) 0.56 / 1.48 /
    /// 3.03 / 11.0 ms at M = 30 / 60 / 100 / 200 (`benches/linear.rs`); chord steps with
    /// θ_max = 0.5 (module doc; the warm X-33 cycle's counters are the same for θ_max = 0.25 …
    /// 0.9, `docs/benchmarks.md`).
    pub fn auto() -> Self {
        Self {
            tolerance: 1e-9,
            acceptable_tolerance: 1e-9,
            max_iterations: 50,
            max_halvings: 30,
            jacobian: JacobianMethod::ForwardAd,
            linear: LinearSolverKind::Banded,
            chord_contraction: 0.5,
        }
    }
}

/// Counters and the final residual of one Newton run (deterministic; no timings).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NewtonReport {
    /// Why it stopped.
    pub termination: Termination,
    /// Newton iterations (Jacobian solves).
    pub iterations: usize,
    /// Residual evaluations E(Y).
    pub residual_evals: usize,
    /// Jacobian evaluations (and factorisations).
    pub jacobian_evals: usize,
    /// Total halvings of σ.
    pub halvings: usize,
    /// Final ‖E‖₂.
    pub residual_norm: f64,
}

fn norm2(e: &[f64]) -> f64 {
    e.iter().map(|v| v * v).sum()
}

/// The LU factors kept between Newton iterations and between solves of systems of the same
/// size (chord steps, module doc). A fresh state has no factors.
#[derive(Debug)]
pub struct NewtonState {
    pub(crate) solver: AnySolver,
    pub(crate) factored: bool,
    /// The t_f column of the bordered system ([`crate::bordered`]) solved with the kept
    /// factors; `None` until a bordered step needs it, cleared at every factorisation.
    pub(crate) border: Option<Border>,
}

/// The border of the free-final-time Newton system ([`crate::bordered`]): z = A⁻¹ b for the
/// kept factors of A = ∂E/∂Y and the column b = ∂E/∂t_f, and the row c = ∂g/∂Y (non-zero on
/// the final node's (r, V) only).
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Border {
    /// z = A⁻¹ b.
    pub z: Vec<f64>,
    /// ∂g/∂(r_M, V_M).
    pub c: [f64; 6],
    /// c·z restricted to the final node (the Schur complement, with ∂g/∂t_f = 0).
    pub cz: f64,
}

impl NewtonState {
    /// A state without factors for the given linear solver.
    pub fn new(kind: LinearSolverKind) -> Self {
        Self { solver: AnySolver::new(kind), factored: false, border: None }
    }

    /// The kept banded LU factors (and the border), if any (for the next cycle).
    pub(crate) fn into_banded_factors(self) -> Option<(BandedSolver, Option<Border>)> {
        match (self.solver, self.factored) {
            (AnySolver::Banded(b), true) => Some((b, self.border)),
            _ => None,
        }
    }

    /// A state whose first step is a chord step with the given banded factors (and border).
    pub(crate) fn from_banded(factors: BandedSolver, border: Option<Border>) -> Self {
        Self { solver: AnySolver::Banded(factors), factored: true, border }
    }
}

/// A square system F(Y) = 0 that [`run`] solves: the fixed-t_f transcription
/// ([`FdSystem`]) or the bordered free-t_f system ([`crate::bordered`]).
pub(crate) trait NewtonSystem {
    /// Number of unknowns (= equations).
    fn n_unknowns(&self) -> usize;
    /// F(Y) into `out` (NaN on invalid input, never a panic).
    fn residual(&self, y: &[f64], out: &mut [f64]);
    /// Evaluates the Jacobian at `y` and factorises it into `state`.
    fn factorize(&self, y: &[f64], method: JacobianMethod, state: &mut NewtonState) -> bool;
    /// d ← J⁻¹ d with the factors kept in `state` (which may be completed at `y`).
    fn solve_factored(&self, y: &[f64], state: &mut NewtonState, d: &mut [f64]) -> bool;
    /// The largest σ ≤ 1 of a step `d` from `y` (a trust limit on t_f; 1 = unlimited).
    fn max_step(&self, _y: &[f64], _d: &[f64]) -> f64 {
        1.0
    }
}

impl<TC: TerminalConditions + ?Sized> NewtonSystem for FdSystem<'_, TC> {
    fn n_unknowns(&self) -> usize {
        FdSystem::n_unknowns(self)
    }
    fn residual(&self, y: &[f64], out: &mut [f64]) {
        FdSystem::residual(self, y, out)
    }
    fn factorize(&self, y: &[f64], method: JacobianMethod, state: &mut NewtonState) -> bool {
        let jac = self.jacobian(y, method);
        state.solver.factorize(&jac).is_ok()
    }
    fn solve_factored(&self, _y: &[f64], state: &mut NewtonState, d: &mut [f64]) -> bool {
        state.solver.solve_factored(d).is_ok()
    }
}

/// Runs the modified Newton method on `sys` from `y` (updated in place).
pub fn solve<TC: TerminalConditions + ?Sized>(
    sys: &FdSystem<'_, TC>,
    y: &mut [f64],
    opts: &NewtonOptions,
) -> NewtonReport {
    solve_with_state(sys, y, opts, &mut NewtonState::new(opts.linear))
}

/// [`solve`] starting from (and leaving in `state`) the LU factors of an earlier Jacobian,
/// e.g. of the previous t_f of the secant search: the first step is then a chord step.
pub fn solve_with_state<TC: TerminalConditions + ?Sized>(
    sys: &FdSystem<'_, TC>,
    y: &mut [f64],
    opts: &NewtonOptions,
    state: &mut NewtonState,
) -> NewtonReport {
    run(sys, y, opts, state)
}

/// The Newton loop of [`solve_with_state`] for any [`NewtonSystem`] (module doc).
pub(crate) fn run<S: NewtonSystem + ?Sized>(
    sys: &S,
    y: &mut [f64],
    opts: &NewtonOptions,
    state: &mut NewtonState,
) -> NewtonReport {
    let n = sys.n_unknowns();
    if state.solver.kind() != opts.linear {
        *state = NewtonState::new(opts.linear);
    }
    if y.len() != n {
        return NewtonReport {
            termination: Termination::NonFinite,
            iterations: 0,
            residual_evals: 0,
            jacobian_evals: 0,
            halvings: 0,
            residual_norm: f64::NAN,
        };
    }
    let mut e = vec![0.0; n];
    sys.residual(y, &mut e);
    let mut rep = NewtonReport {
        termination: Termination::MaxIterations,
        iterations: 0,
        residual_evals: 1,
        jacobian_evals: 0,
        halvings: 0,
        residual_norm: norm2(&e).sqrt(),
    };
    let mut f0 = norm2(&e);
    let mut trial = vec![0.0; n];
    let mut e_trial = vec![0.0; n];
    let mut d = vec![0.0; n];
    loop {
        if !f0.is_finite() {
            rep.termination = Termination::NonFinite;
            break;
        }
        if f0.sqrt() <= opts.tolerance {
            rep.termination = Termination::Converged;
            break;
        }
        if rep.iterations >= opts.max_iterations {
            rep.termination = Termination::MaxIterations;
            break;
        }
        let chord = state.factored && opts.chord_contraction > 0.0;
        if !chord {
            state.factored = false;
            state.border = None;
            rep.jacobian_evals += 1;
            if !sys.factorize(y, opts.jacobian, state) {
                rep.iterations += 1;
                rep.termination = Termination::Singular;
                break;
            }
            state.factored = true;
        }
        rep.iterations += 1;
        for k in 0..n {
            d[k] = -e[k];
        }
        let solved = sys.solve_factored(y, state, &mut d);
        if solved {
            let s = sys.max_step(y, &d);
            if s < 1.0 {
                d.iter_mut().for_each(|v| *v *= s);
            }
        }
        if chord {
            // Chord step (module doc): σ = 1, kept only if ‖E‖ contracts by θ_max.
            let ok = solved && d.iter().all(|v| v.is_finite()) && {
                for k in 0..n {
                    trial[k] = y[k] + d[k];
                }
                sys.residual(&trial, &mut e_trial);
                rep.residual_evals += 1;
                let f1 = norm2(&e_trial);
                let theta2 = opts.chord_contraction * opts.chord_contraction;
                f1.is_finite() && f1 <= theta2 * f0
            };
            if ok {
                y.copy_from_slice(&trial);
                e.copy_from_slice(&e_trial);
                f0 = norm2(&e);
                rep.residual_norm = f0.sqrt();
            } else {
                state.factored = false;
            }
            continue;
        }
        if !solved {
            rep.termination = Termination::Singular;
            break;
        }
        if d.iter().any(|v| !v.is_finite()) {
            rep.termination = Termination::NonFinite;
            break;
        }
        let mut sigma = 1.0;
        let mut accepted = false;
        for i in 0..=opts.max_halvings {
            for k in 0..n {
                trial[k] = y[k] + sigma * d[k];
            }
            sys.residual(&trial, &mut e_trial);
            rep.residual_evals += 1;
            let f1 = norm2(&e_trial);
            if f1.is_finite() && f1 < f0 {
                accepted = true;
                rep.halvings += i;
                break;
            }
            sigma *= 0.5;
        }
        if !accepted {
            rep.termination = Termination::LineSearchFailed;
            rep.halvings += opts.max_halvings;
            break;
        }
        y.copy_from_slice(&trial);
        e.copy_from_slice(&e_trial);
        f0 = norm2(&e);
        rep.residual_norm = f0.sqrt();
    }
    rep.residual_norm = f0.sqrt();
    if matches!(rep.termination, Termination::LineSearchFailed | Termination::MaxIterations)
        && rep.residual_norm <= opts.acceptable_tolerance
    {
        rep.termination = Termination::Converged;
    }
    rep
}
