//! The crate's single error type, [`FrameError`]: every fallible conversion in `ascent-frames`
//! returns it, with the offending numbers attached.

use thiserror::Error;

/// Why a frame, geodesy or orbital-element computation could not be carried out.
///
/// Every variant carries the data needed to diagnose the failure. New variants may be added
/// (`#[non_exhaustive]`), so match with a wildcard arm.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum FrameError {
    /// The target inclination cannot be reached by a direct launch from this latitude:
    /// |cos i / cos Φc| > 1 in §3.2 eq. (1), i.e. i < |Φc| (or i > π − |Φc| for retrograde).
    #[error(
        "inclination {inclination_rad} rad is unreachable from geocentric latitude \
         {geocentric_latitude_rad} rad (|cos i / cos Φc| > 1)"
    )]
    InclinationUnreachable {
        /// Requested orbital inclination, rad.
        inclination_rad: f64,
        /// Geocentric latitude of the launch site, rad.
        geocentric_latitude_rad: f64,
    },
    /// A vector that must define a direction is zero (or too short to normalise), or two
    /// vectors that must span a plane are parallel.
    #[error("degenerate vector: {what}")]
    DegenerateVector {
        /// Which vector (or vector pair) is degenerate, e.g. `"body axis 1_b is zero"`.
        what: &'static str,
    },
    /// An input is NaN or infinite.
    #[error("{quantity} is not finite ({value})")]
    NotFinite {
        /// Name of the input, with its unit, e.g. `"inclination_rad"`.
        quantity: &'static str,
        /// The offending value.
        value: f64,
    },
    /// An input is finite but outside its valid range.
    #[error("{quantity} = {value} is out of range (allowed: {allowed})")]
    OutOfRange {
        /// Name of the input, with its unit, e.g. `"eccentricity"`.
        quantity: &'static str,
        /// The offending value.
        value: f64,
        /// The valid range, as a sentence, e.g. `"0 <= e, e != 1"`.
        allowed: &'static str,
    },
    /// The state is (numerically) on a parabolic trajectory, for which the semi-major axis and
    /// the classical elements used here are undefined.
    #[error("parabolic trajectory (eccentricity {eccentricity}): classical elements undefined")]
    Parabolic {
        /// Computed eccentricity, within [`crate::elements::PARABOLIC_ECCENTRICITY_TOL`] of 1.
        eccentricity: f64,
    },
    /// An iterative conversion did not reach its tolerance.
    #[error("{what} did not converge in {n_iterations} iterations (last step {last_step})")]
    NotConverged {
        /// Which iteration failed.
        what: &'static str,
        /// Iterations performed.
        n_iterations: usize,
        /// Size of the last correction (unit of the iterated quantity).
        last_step: f64,
    },
}

/// Returns `Ok(value)` if `value` is finite, else [`FrameError::NotFinite`].
pub(crate) fn finite(quantity: &'static str, value: f64) -> Result<f64, FrameError> {
    if value.is_finite() { Ok(value) } else { Err(FrameError::NotFinite { quantity, value }) }
}

/// Checks that every component of a vector is finite.
pub(crate) fn finite_vec(
    quantity: &'static str,
    v: &nalgebra::Vector3<f64>,
) -> Result<(), FrameError> {
    for &c in v.iter() {
        finite(quantity, c)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn messages_carry_the_numbers() {
        let e = FrameError::InclinationUnreachable {
            inclination_rad: 0.1,
            geocentric_latitude_rad: 0.5,
        };
        let s = e.to_string();
        assert!(s.contains("0.1") && s.contains("0.5"), "message was {s}");
        assert!(finite("x_m", f64::NAN).is_err());
        assert_eq!(finite("x_m", 2.0), Ok(2.0));
    }
}
