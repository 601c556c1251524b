//! The crate's error type, [`ExoError`]: every failure carries the data that explains it.

use crate::dogleg::Termination;

/// Why an [`crate::ExoProblem`]'s arc sequence is not one the solver handles.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[non_exhaustive]
pub enum ArcSequenceError {
    /// The problem has no arcs.
    Empty,
    /// The last arc must be a burn of free duration (the optimised final burn).
    LastNotFreeBurn,
    /// Only the last burn may have a free duration; arc `index` is another free burn.
    FreeBurnNotLast {
        /// Index of the offending arc.
        index: usize,
    },
    /// Two coasts in a row (arc `index` follows a coast): merge them into one.
    ConsecutiveCoasts {
        /// Index of the second coast.
        index: usize,
    },
}

impl core::fmt::Display for ArcSequenceError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::Empty => write!(f, "no arcs"),
            Self::LastNotFreeBurn => write!(f, "the last arc is not a free-duration burn"),
            Self::FreeBurnNotLast { index } => {
                write!(f, "arc {index} is a free burn but not the last arc")
            }
            Self::ConsecutiveCoasts { index } => {
                write!(f, "arc {index} is a coast following a coast")
            }
        }
    }
}

/// Why an [`crate::ExoGuess`] does not fit its problem (see [`crate::solve_from_guess`]).
#[derive(Debug, Clone, Copy, PartialEq)]
#[non_exhaustive]
pub enum GuessError {
    /// `coast_durations_s` must have one entry per coast arc of the problem.
    CoastCount {
        /// Coast arcs of the problem.
        expected: usize,
        /// Entries in the guess.
        got: usize,
    },
    /// A field (component `index` of a vector field) is non-finite or outside its allowed
    /// range `min ..= max` (the bound is exclusive where the field's doc says so).
    OutOfRange {
        /// Field name with its unit suffix, e.g. `"coast_durations_s"`.
        field: &'static str,
        /// Component or entry index (0 for a scalar).
        index: usize,
        /// The rejected value.
        value: f64,
        /// Lower end of the allowed range.
        min: f64,
        /// Upper end of the allowed range.
        max: f64,
    },
}

impl core::fmt::Display for GuessError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::CoastCount { expected, got } => {
                write!(f, "coast_durations_s has {got} entries, the problem has {expected} coasts")
            }
            Self::OutOfRange { field, index, value, min, max } => {
                write!(f, "{field}[{index}] = {value} is outside the allowed range [{min}, {max}]")
            }
        }
    }
}

/// Errors of the exo-atmospheric solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ExoError {
    /// An input quantity is non-finite or out of its documented range.
    #[error("invalid input {quantity} = {value}")]
    InvalidInput {
        /// Name of the quantity (with its unit suffix).
        quantity: &'static str,
        /// The rejected value.
        value: f64,
    },
    /// The arc sequence is not supported.
    #[error("invalid arc sequence: {0}")]
    InvalidArcSequence(ArcSequenceError),
    /// The mass would reach zero or below during or after arc `arc`.
    #[error("mass depleted in arc {arc}: {mass_kg} kg")]
    MassDepleted {
        /// Arc index.
        arc: usize,
        /// The non-positive mass reached, kg.
        mass_kg: f64,
    },
    /// The universal Kepler equation could not be bracketed or solved.
    #[error("Kepler equation not solved for dt = {dt_nd} (non-dimensional), alpha = {alpha}")]
    KeplerNoConvergence {
        /// Non-dimensional propagation time.
        dt_nd: f64,
        /// Reciprocal semi-major axis 2/r₀ − v₀², non-dimensional.
        alpha: f64,
    },
    /// A non-finite number appeared.
    #[error("non-finite value in {context}")]
    NonFinite {
        /// Where it appeared.
        context: &'static str,
    },
    /// The shooting equations were not solved.
    #[error(
        "multiple shooting did not converge: {termination:?} after {n_iterations} iterations (|residual| = {residual_norm:e})"
    )]
    NotConverged {
        /// Why the dog-leg solver stopped (best of all tried guesses).
        termination: Termination,
        /// Iterations of the best attempt.
        n_iterations: usize,
        /// Final residual 2-norm of the best attempt.
        residual_norm: f64,
    },
    /// A guess passed to [`crate::solve_from_guess`] does not fit the problem.
    #[error("invalid guess: {0}")]
    InvalidGuess(GuessError),
    /// The solution converged but fails a necessary condition of the maximum principle
    /// ([`crate::Optimality`]), and no fallback produced one that passes.
    #[error(
        "solution fails the optimality check: {condition} on arc {arc} (violation {violation:e})"
    )]
    NotOptimal {
        /// The condition violated (see [`crate::Optimality::violations`]).
        condition: &'static str,
        /// Arc where it is violated.
        arc: usize,
        /// Size of the violation (normalised switching function, or −κ₀).
        violation: f64,
    },
    /// A warm start does not fit the problem (arc counts differ).
    #[error("warm start has {warm_arcs} arcs remaining, the problem has {problem_arcs}")]
    WarmStartMismatch {
        /// Arcs remaining in the previous solution after the time shift.
        warm_arcs: usize,
        /// Arcs of the new problem.
        problem_arcs: usize,
    },
}
