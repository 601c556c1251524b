//! The crate's error type, [`EndoError`]: every failure carries the data needed to diagnose it.

use crate::newton::Termination;
use ascent_models::ModelError;
use ascent_modes::ModeError;

/// Errors of the endo-atmospheric solver.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum EndoError {
    /// A parameter is out of its documented range.
    #[error("invalid {name}: {value} (allowed: {allowed})")]
    InvalidParameter {
        /// Which parameter.
        name: &'static str,
        /// The offending value (a count or index is given as f64).
        value: f64,
        /// The documented range.
        allowed: &'static str,
    },
    /// A vector or mesh has the wrong length.
    #[error("{what}: expected length {expected}, got {got}")]
    DimensionMismatch {
        /// Which input.
        what: &'static str,
        /// Expected length.
        expected: usize,
        /// Actual length.
        got: usize,
    },
    /// A model rejected its input.
    #[error("model error: {0}")]
    Model(#[from] ModelError),
    /// A terminal mode rejected its input.
    #[error("terminal mode error: {0}")]
    Mode(#[from] ModeError),
    /// Newton's method stopped without converging.
    #[error(
        "Newton stopped ({termination:?}) after {iterations} iterations at epsilon = {epsilon}, \
         |E| = {residual_norm:e}"
    )]
    NotConverged {
        /// Why it stopped.
        termination: Termination,
        /// Iterations done.
        iterations: usize,
        /// Final ‖E‖₂.
        residual_norm: f64,
        /// Density continuation parameter of the failing solve.
        epsilon: f64,
    },
    /// The density continuation could not reach ε = 1.
    #[error("density continuation stalled at epsilon = {epsilon_reached} (step {last_step})")]
    ContinuationStalled {
        /// Largest ε with a converged solution.
        epsilon_reached: f64,
        /// The last (smallest) step tried.
        last_step: f64,
    },
    /// The final-time secant search did not converge.
    #[error(
        "final-time search failed after {iterations} iterations: t_f = {t_f_s} s, \
         J - J* = {energy_error:e}"
    )]
    FinalTimeNotConverged {
        /// Secant iterations done.
        iterations: usize,
        /// Last final time tried, s.
        t_f_s: f64,
        /// Last J − J* (nd).
        energy_error: f64,
    },
}
