//! The modified Newton method of §5.2 (eqs. 10–12): d_j from J d_j = −E (eq. 10), then the
//! halving line search σ_j = 2^−i, the largest with ‖E(Y + σd)‖² < ‖E(Y)‖² (eq. 11), and
//! Y ← Y + σ_j d_j (eq. 12). Stops when ‖E‖₂ ≤ tolerance.

use crate::linear::{AnySolver, BlockSolver, LinearSolverKind};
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
}

impl NewtonOptions {
    /// Tolerance 1e-9, 50 iterations, 30 halvings, and the faster Jacobian and linear solver
    /// of our measurements (bench profile, 2-core machine, 2026-12): block Jacobian at M = 40,
    /// forward AD 5.1 ms vs central differences 8.8 ms (`benches/jacobian.rs`); Newton step,
    /// banded 0.27 / 0.81 / 1.33 / 3.07 ms vs faer sparse LU (symbolic reused) 0.56 / 1.48 /
    /// 3.03 / 11.0 ms at M = 30 / 60 / 100 / 200 (`benches/linear.rs`).
    pub fn auto() -> Self {
        Self {
            tolerance: 1e-9,
            acceptable_tolerance: 1e-9,
            max_iterations: 50,
            max_halvings: 30,
            jacobian: JacobianMethod::ForwardAd,
            linear: LinearSolverKind::Banded,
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
    /// Jacobian evaluations.
    pub jacobian_evals: usize,
    /// Total halvings of σ.
    pub halvings: usize,
    /// Final ‖E‖₂.
    pub residual_norm: f64,
}

fn norm2(e: &[f64]) -> f64 {
    e.iter().map(|v| v * v).sum()
}

/// Runs the modified Newton method on `sys` from `y` (updated in place).
pub fn solve<TC: TerminalConditions + ?Sized>(
    sys: &FdSystem<'_, TC>,
    y: &mut [f64],
    opts: &NewtonOptions,
) -> NewtonReport {
    let n = sys.n_unknowns();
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
    let mut solver = AnySolver::new(opts.linear);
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
        let jac = sys.jacobian(y, opts.jacobian);
        rep.jacobian_evals += 1;
        rep.iterations += 1;
        let mut d: Vec<f64> = e.iter().map(|v| -v).collect();
        if solver.solve(&jac, &mut d).is_err() {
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
