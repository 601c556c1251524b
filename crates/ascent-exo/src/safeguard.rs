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
//!    [`crate::Optimality::is_satisfied`], return it ([`SolvePath::Guess`]) — unless step 2
//!    applies;
//! 2. *verification*, only when the guess states its accuracy
//!    ([`ExoGuess::final_burn_rel_uncertainty`] = u: |t_guess − t_opt| ≤ u·t_opt): a root whose
//!    final burn t lies outside [t_guess/(1 + u), t_guess/(1 − u)] cannot be the optimum the
//!    guess approximates — the dog-leg left the guess's basin and found another extremal, about
//!    whose quality the guess says nothing. Then the cold start is run too and the extremal with
//!    the larger final mass (the propellant cost J of §7.3 eq. (9); larger by more than
//!    [`MASS_TIE_KG`]) is kept: the cold one ([`SolvePath::ColdStart`],
//!    [`GuessRejection::WorseExtremal`]) or the guess's ([`SolvePath::GuessVerified`], also when
//!    the cold start fails or its root fails the check);
//! 3. otherwise (the guess's solve failed or its root fails the check) run the cold start
//!    ([`crate::solve`]), which needs no guess; if it converges and passes the check, return it
//!    ([`SolvePath::ColdStart`], carrying why the guess was rejected);
//! 4. otherwise return the error: [`ExoError::NotOptimal`] if the cold root fails the check, the
//!    cold start's error if it does not converge. The caller keeps flying the last good
//!    solution (common brief: "a guidance cycle that fails to converge reports it").
//!
//! Why a burn-length test and not a sharper optimality test: the other extremals that the
//! guess's solve finds and that pass every first-order check are 86–183 s longer in the final
//! burn than the optimum (`docs/vv/exo-robustness.md`, 1000 perturbed trials), but Lawden's
//! interior conditions cannot tell them apart under the report's linear-gravity model: the
//! optima themselves violate them by up to 0.05 in S̃ on the final burn and 38 % (eq. 15) or
//! 46 % (with the exact Kepler-adjoint coast costate) in coast primer magnitude, as much as most
//! of those extremals do (`optimality.rs`). The guess's own burn is the one piece of prior
//! knowledge that separates them, and it costs nothing when the root is where the guess said.
//!
//! What the safeguard cannot do: a root from the guess that passes every first-order condition,
//! lies inside the guess's stated uncertainty (or the guess states none) and is a different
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
    /// It converged to an extremal passing the check whose final burn lies outside the guess's
    /// stated uncertainty, and the cold start's extremal has a larger final mass (step 2 of
    /// the module doc).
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
    /// The solve from the guess, accepted (its final burn within the guess's stated
    /// uncertainty, or none stated).
    Guess,
    /// The solve from the guess, kept after the comparison of step 2 (module doc): its final
    /// burn was outside the guess's stated uncertainty, and the cold start did not find an
    /// extremal with a larger final mass.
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
            None if !outside_uncertainty(guess, &sol) => {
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

/// Whether the root's final burn lies outside [t_guess/(1 + u), t_guess/(1 − u)], the range
/// of optima consistent with the guess's stated uncertainty u (false when none is stated).
fn outside_uncertainty(guess: &ExoGuess, sol: &ExoSolution) -> bool {
    guess.final_burn_rel_uncertainty.is_some_and(|u| {
        let t = sol.final_burn_duration_s();
        t < guess.final_burn_s / (1.0 + u) || t > guess.final_burn_s / (1.0 - u)
    })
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
/// guess's uncertainty) against the cold start's; the larger final mass is kept.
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
