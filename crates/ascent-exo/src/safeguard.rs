//! The safeguard policy for guidance use, [`solve_guarded`]: solve from the caller's guess,
//! accept the result only if it passes the maximum-principle check (and, when the guess states
//! its accuracy, only if that accuracy admits it), otherwise fall back to or compare with the
//! cold start, and record which path produced the answer.
//!
//! # Policy, and why
//! A guidance cycle has a good guess almost always (the previous cycle, a pre-flight plan), and
//! solving from it is far cheaper than a cold start (a warm 1 Hz cycle ≈ 105 k instructions,
//! 13–19 µs, against ≈ 3.5 M, 0.43–0.73 ms: `docs/benchmarks.md`), so it is tried first. What
//! the guess can produce that is *worse than no answer* is a converged root that is not a
//! minimum-propellant extremal (κ₀ ≤ 0, or a switching function of the wrong sign:
//! `optimality.rs`); flying it would steer confidently along a wrong primer. So:
//! 1. solve from the guess ([`crate::solve_from_guess`]); if it converges and
//!    [`crate::Optimality::is_satisfied`], return it ([`SolvePath::Guess`]) — unless step 2
//!    applies;
//! 2. *verification*, only when the guess states its accuracy ([`ExoGuess::accuracy`],
//!    [`crate::GuessAccuracy`]: bounds on its final burn, initial primer direction, primer-rate
//!    direction and magnitude with respect to the optimum): a root the bounds exclude
//!    ([`crate::GuessAccuracy::admits`]) cannot be the optimum the guess approximates — the
//!    dog-leg left the guess's basin and found another extremal, about whose quality the guess
//!    says nothing. Then the cold start is run too and the extremal with the larger final mass
//!    (the propellant cost J of §7.3 eq. (9); larger by more than [`MASS_TIE_KG`]) is kept: the
//!    cold one ([`SolvePath::ColdStart`], [`GuessRejection::WorseExtremal`]) or the guess's
//!    ([`SolvePath::GuessVerified`], also when the cold start fails or its root fails the
//!    check). A root the bounds admit is returned without a cold start, so this costs nothing
//!    when the guess is as good as its caller says;
//! 3. otherwise (the guess's solve failed or its root fails the check) run the cold start
//!    ([`crate::solve`]), which needs no guess; if it converges and passes the check, return it
//!    ([`SolvePath::ColdStart`], carrying why the guess was rejected);
//! 4. otherwise return the error: [`ExoError::NotOptimal`] if the cold root fails the check, the
//!    cold start's error if it does not converge. The caller keeps flying the last good
//!    solution (common brief: "a guidance cycle that fails to converge reports it").
//!
//! Why the guess's stated accuracy and not a sharper optimality test: the other extremals that
//! the guess's solve finds and that pass every first-order check burn 85–183 s longer than the
//! optimum (`docs/vv/exo-robustness.md`, 1000 perturbed trials), but no local test tells them
//! apart under the report's model: Lawden's interior conditions fail at the optima themselves
//! by up to 0.05 in S̃ on the final burn and 38 % (eq. 15) or 46 % (with the exact
//! Kepler-adjoint coast costate) in coast primer magnitude, as much as most of those extremals
//! do; where measurable they are minima along their coast as the optima are
//! ([`ExoSolution::coast_curvature`]), and their shooting Jacobians are as well conditioned
//! (`optimality.rs`). They are other local extremals; only a comparison can rank them, and the
//! guess's own accuracy is the prior knowledge that says when one is needed.
//!
//! What the safeguard cannot do: a root from the guess that passes every first-order condition,
//! lies inside the guess's stated accuracy (or the guess states none) and is a different
//! local extremal than the cold start's is returned as is: telling it apart would need a cold
//! solve every cycle, which defeats the purpose. `docs/vv/exo-robustness.md` reports how often
//! that happens (raw and safeguarded rates separately) and how often step 2 runs the cold start.

use crate::error::ExoError;
use crate::from_guess::{ExoGuess, solve_from_guess};
use crate::optimality::Violation;
use crate::problem::ExoProblem;
use crate::solution::ExoSolution;
use crate::solver::{SolverOptions, solve};
use ascent_modes::TerminalConditions;

/// Final masses closer than this are the same extremal (step 2 of the module doc keeps the
/// guess's): 1 g, far above the solver's accuracy (the same optimum from two starts agrees
/// to < 1e-6 s of burn, 1e-5 kg) and far below the gap between distinct extremals (≥ 8.9 s of
/// final burn, ≈ 80 kg, in `docs/vv/exo-robustness.md`).
pub const MASS_TIE_KG: f64 = 1e-3;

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
    /// It converged to an extremal passing the check that the guess's stated accuracy
    /// excludes, and the cold start's extremal has a larger final mass (step 2 of the module
    /// doc).
    WorseExtremal {
        /// Final burn of the guess's root, s.
        final_burn_s: f64,
        /// Its final mass, kg (less than the returned solution's).
        final_mass_kg: f64,
        /// Dog-leg iterations spent on the guess.
        n_iterations: usize,
    },
}

/// Which path produced a [`GuardedSolution`].
#[derive(Debug, Clone, PartialEq)]
pub enum SolvePath {
    /// The solve from the guess, accepted (admitted by the guess's stated accuracy, or none
    /// stated).
    Guess,
    /// The solve from the guess, kept after the comparison of step 2 (module doc): the guess's
    /// stated accuracy excluded it, and the cold start did not find an extremal with a larger
    /// final mass.
    GuessVerified {
        /// Final mass of the cold start's extremal, kg; `None` if the cold start failed or
        /// its root failed the check.
        cold_final_mass_kg: Option<f64>,
    },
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

/// Solve from `guess` with the cold-start fallback and, when the guess states its accuracy,
/// the cold-start comparison (module doc of `safeguard.rs`). Input errors (invalid options or
/// guess) are returned at once, without a fallback: they are caller bugs.
pub fn solve_guarded(
    problem: &ExoProblem,
    mode: &dyn TerminalConditions,
    guess: &ExoGuess,
    options: &SolverOptions,
) -> Result<GuardedSolution, ExoError> {
    let rejection = match solve_from_guess(problem, mode, guess, options) {
        Ok(sol) => match sol.optimality().violations().first() {
            None if !outside_accuracy(guess, &sol) => {
                return Ok(GuardedSolution { solution: sol, path: SolvePath::Guess });
            }
            None => return Ok(compare_with_cold(problem, mode, options, sol)),
            Some(v) => {
                GuessRejection::NotOptimal { violation: *v, n_iterations: sol.stats().n_iterations }
            }
        },
        Err(e @ (ExoError::InvalidGuess(_) | ExoError::InvalidInput { .. })) => return Err(e),
        Err(e) => GuessRejection::Failed(e),
    };
    let cold = checked_cold(problem, mode, options)?;
    Ok(GuardedSolution { solution: cold, path: SolvePath::ColdStart { rejection } })
}

/// Whether the guess's stated accuracy excludes the root (false when none is stated).
fn outside_accuracy(guess: &ExoGuess, sol: &ExoSolution) -> bool {
    guess.accuracy.is_some_and(|a| !a.admits(guess, sol))
}

/// The cold start, converged and passing the optimality check, or the error.
fn checked_cold(
    problem: &ExoProblem,
    mode: &dyn TerminalConditions,
    options: &SolverOptions,
) -> Result<ExoSolution, ExoError> {
    let cold = solve(problem, mode, options)?;
    if let Some(v) = cold.optimality().violations().first() {
        return Err(ExoError::NotOptimal {
            condition: v.condition,
            arc: v.arc,
            violation: v.amount,
        });
    }
    Ok(cold)
}

/// Step 2 of the module doc: the guess's extremal `sol` (passing the check, outside the
/// guess's stated accuracy) against the cold start's; the larger final mass is kept.
fn compare_with_cold(
    problem: &ExoProblem,
    mode: &dyn TerminalConditions,
    options: &SolverOptions,
    sol: ExoSolution,
) -> GuardedSolution {
    match checked_cold(problem, mode, options) {
        Ok(cold) if cold.final_mass_kg() > sol.final_mass_kg() + MASS_TIE_KG => GuardedSolution {
            path: SolvePath::ColdStart {
                rejection: GuessRejection::WorseExtremal {
                    final_burn_s: sol.final_burn_duration_s(),
                    final_mass_kg: sol.final_mass_kg(),
                    n_iterations: sol.stats().n_iterations,
                },
            },
            solution: cold,
        },
        cold => GuardedSolution {
            path: SolvePath::GuessVerified {
                cold_final_mass_kg: cold.ok().map(|c| c.final_mass_kg()),
            },
            solution: sol,
        },
    }
}
