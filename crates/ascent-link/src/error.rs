//! The crate's error type: which sub-solver failed, at which iteration, and why.

use ascent_endo::EndoError;
use ascent_exo::ExoError;

/// Why [`crate::link`] could not produce a linked extremal.
#[derive(Debug, thiserror::Error)]
pub enum LinkError {
    /// An option out of its range.
    #[error("link option `{name}` = {value} is outside {allowed}")]
    InvalidOption {
        /// Option name.
        name: &'static str,
        /// Given value.
        value: f64,
        /// Allowed range.
        allowed: &'static str,
    },
    /// The junction time is not after the initial time and within the guess trajectory.
    #[error("junction time {junction_time_s} s is outside ({start_s} s, {end_s} s)")]
    JunctionOutside {
        /// τ₁, s.
        junction_time_s: f64,
        /// Start of the endo problem, s.
        start_s: f64,
        /// End of the endo guess, s.
        end_s: f64,
    },
    /// A phase after τ₁ that the exo model cannot fly.
    #[error("phase {phase} after the junction has {what}")]
    Unsupported {
        /// Phase index in the endo model.
        phase: usize,
        /// What it has.
        what: &'static str,
    },
    /// A terminal-condition set could not be built.
    #[error("terminal conditions: {0}")]
    Mode(#[source] ascent_modes::ModeError),
    /// The guess trajectory has fewer than two nodes.
    #[error("the guess trajectory has {nodes} node(s); at least 2 are needed")]
    ShortGuess {
        /// Its number of nodes.
        nodes: usize,
    },
    /// The exo solve from the iterate's junction state failed.
    #[error("exo solve failed at link iteration {iteration}: {source}")]
    Exo {
        /// Fixed-point iteration k.
        iteration: usize,
        /// The exo solver's error.
        #[source]
        source: ExoError,
    },
    /// The endo fixed-τ₁ solve with the exo costate failed.
    #[error("endo solve failed at link iteration {iteration}: {source}")]
    Endo {
        /// Fixed-point iteration k.
        iteration: usize,
        /// The endo solver's error.
        #[source]
        source: EndoError,
    },
}
