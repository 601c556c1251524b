//! Validation helpers shared by the propulsion and vehicle models: each returns the
//! [`ModelError`] variant that names the offending quantity.

use crate::ModelError;

/// `value` must be finite.
pub(crate) fn finite(quantity: &'static str, value: f64) -> Result<f64, ModelError> {
    if value.is_finite() { Ok(value) } else { Err(ModelError::NotFinite { quantity, value }) }
}

/// `value` must be finite and > 0.
pub(crate) fn positive(quantity: &'static str, value: f64) -> Result<f64, ModelError> {
    finite(quantity, value)?;
    if value > 0.0 {
        Ok(value)
    } else {
        Err(ModelError::OutOfRange { quantity, value, allowed: "> 0" })
    }
}

/// `value` must be finite and ≥ 0.
pub(crate) fn non_negative(quantity: &'static str, value: f64) -> Result<f64, ModelError> {
    finite(quantity, value)?;
    if value >= 0.0 {
        Ok(value)
    } else {
        Err(ModelError::OutOfRange { quantity, value, allowed: ">= 0" })
    }
}

/// A count of identical items must be ≥ 1.
pub(crate) fn count(quantity: &'static str, value: u32) -> Result<u32, ModelError> {
    if value >= 1 {
        Ok(value)
    } else {
        Err(ModelError::OutOfRange { quantity, value: f64::from(value), allowed: ">= 1" })
    }
}
