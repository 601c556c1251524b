//! The one error type of `ascent-models`: every model validates itself on construction and
//! reports the offending quantity, its value and the allowed range.

/// A model input that cannot describe a physical environment or vehicle.
///
/// `quantity` names the model field in words a user recognises (e.g. `"stage dry mass (kg)"`);
/// the configuration layer of `ascent-sim` adds the file and field path.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum ModelError {
    /// A scalar outside its allowed range.
    #[error("{quantity} = {value} is out of range (allowed: {allowed})")]
    OutOfRange {
        /// What the value is.
        quantity: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range, in words (e.g. `"> 0"`, `"0 ≤ x < 1"`).
        allowed: &'static str,
    },
    /// A NaN or infinite value.
    #[error("{quantity} is not a finite number ({value})")]
    NotFinite {
        /// What the value is.
        quantity: &'static str,
        /// The offending value.
        value: f64,
    },
    /// A table axis that is not strictly increasing.
    #[error("{quantity} must be strictly increasing: entry {index} is {value}, after {previous}")]
    NonMonotoneAxis {
        /// Which axis.
        quantity: &'static str,
        /// Index of the first offending entry.
        index: usize,
        /// The entry before it.
        previous: f64,
        /// The offending entry.
        value: f64,
    },
    /// A table whose dimensions do not match its axes.
    #[error("{quantity}: expected {expected} values, got {got}")]
    ShapeMismatch {
        /// Which table.
        quantity: &'static str,
        /// Number of values required by the axes.
        expected: usize,
        /// Number of values given.
        got: usize,
    },
    /// A table or list with too few entries.
    #[error("{quantity}: needs at least {min} entries, got {got}")]
    TooFewPoints {
        /// Which table or list.
        quantity: &'static str,
        /// Minimum number of entries.
        min: usize,
        /// Number given.
        got: usize,
    },
    /// Inconsistent combination of otherwise valid inputs.
    #[error("{quantity}: {reason}")]
    Inconsistent {
        /// What is inconsistent.
        quantity: &'static str,
        /// Why, with the numbers involved.
        reason: String,
    },
}
