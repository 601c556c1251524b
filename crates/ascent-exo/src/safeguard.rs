//! The safeguard policy for guidance use, [`solve_guarded`]: solve from the caller's guess,
//! accept the result only if it passes the maximum-principle check, otherwise fall back to
//! the cold start, and record which path produced the answer.
//!
//! # Policy, and why
//! A guidance cycle has a good guess almost always (the previous cycle, a pre-flight plan), and
//! solving from it is far cheaper than a cold start (a warm 1 Hz cycle: 76 µs against 14 ms,
//! `docs/benchmarks.md`), so it is tried first. What the guess can
//! produce that is *worse than no answer* is a converged root that is not a minimum-propellant
//! extremal (κ₀ ≤ 0, or a switching function of the wrong sign: `optimality.rs`); flying it
//! would steer confidently along a wrong primer. So:
//! 1. solve from the guess ([`crate::solve_from_guess`]); if it converges and
//!    [`crate::Optimality::is_satisfied`], return it ([`SolvePath::Guess`]);
//! 2. otherwise run the cold start ([`crate::solve`]), which needs no guess; if it converges and
//!    passes the check, return it ([`SolvePath::ColdStart`], carrying why the guess was
//!    rejected);
//! 3. otherwise return the error: [`ExoError::NotOptimal`] if the cold root fails the check, the
//!    cold start's error if it does not converge. The caller keeps flying the last good
//!    solution (common brief: "a guidance cycle that fails to converge reports it").
//!
//! What the safeguard cannot do: a root from the guess that passes every first-order condition
//! but is a different (local) extremal than the cold start's is returned as is: telling it apart
//! would need a cold solve every cycle, which defeats the purpose. `docs/vv/exo-robustness.md`
//! reports how often that happens (raw and safeguarded rates separately).

use crate::error::ExoError;
use crate::from_guess::{ExoGuess, solve_from_guess};
use crate::optimality::Violation;
use crate::problem::ExoProblem;
use crate::solution::ExoSolution;
use crate::solver::{SolverOptions, solve};
use ascent_modes::TerminalConditions;

/// Why the guess's result was not used.
#[derive(Debug, Clone, PartialEq)]
pub enum GuessRejection {
    /// [`crate::solve_from_guess`] returned this error (not converged, domain error, …).
    Failed(ExoError),
    /// It converged (in `n_iterations`) to a root failing the optimality check.
    NotOptimal {
        /// The first violated condition.
        violation: Violation,
        /// Dog-leg iterations spent on the guess.
        n_iterations: usize,
    },
}

/// Which path produced a [`GuardedSolution`].
#[derive(Debug, Clone, PartialEq)]
pub enum SolvePath {
    /// The solve from the guess, accepted.
    Guess,
    /// The cold start, after the guess was rejected for `rejection`.
    ColdStart {
        /// Why the guess's result was not used.
        rejection: GuessRejection,
    },
}

/// A solution that passed the optimality check, and how it was obtained.
#[derive(Debug, Clone, PartialEq)]
pub struct GuardedSolution {
    /// The solution ([`ExoSolution::optimality`] is satisfied).
    pub solution: ExoSolution,
    /// Guess accepted, or cold-start fallback and why.
    pub path: SolvePath,
}

/// Solve from `guess` with the cold-start fallback (module doc of `safeguard.rs`). Input errors
/// (invalid options or guess) are returned at once, without a fallback: they are caller bugs.
pub fn solve_guarded(
    problem: &ExoProblem,
    mode: &dyn TerminalConditions,
    guess: &ExoGuess,
    options: &SolverOptions,
) -> Result<GuardedSolution, ExoError> {
    let rejection = match solve_from_guess(problem, mode, guess, options) {
        Ok(sol) => match sol.optimality().violations().first() {
            None => return Ok(GuardedSolution { solution: sol, path: SolvePath::Guess }),
            Some(v) => {
                GuessRejection::NotOptimal { violation: *v, n_iterations: sol.stats().n_iterations }
            }
        },
        Err(e @ (ExoError::InvalidGuess(_) | ExoError::InvalidInput { .. })) => return Err(e),
        Err(e) => GuessRejection::Failed(e),
    };
    let cold = solve(problem, mode, options)?;
    if let Some(v) = cold.optimality().violations().first() {
        return Err(ExoError::NotOptimal {
            condition: v.condition,
            arc: v.arc,
            violation: v.amount,
        });
    }
    Ok(GuardedSolution { solution: cold, path: SolvePath::ColdStart { rejection } })
}
