//! Input validation shared by the mode constructors (targets and frame vectors).

use std::f64::consts::PI;

use nalgebra::Vector3;

use crate::error::{FrameVector, ModeError, ModeName, Quantity};

/// Tolerance on |‖v‖ − 1| for caller-supplied unit vectors (non-dimensional).
pub(crate) const UNIT_TOL: f64 = 1e-9;

/// The unit vector, or an error if it is not finite / not of unit length.
pub(crate) fn unit(
    mode: ModeName,
    vector: FrameVector,
    v: Vector3<f64>,
) -> Result<Vector3<f64>, ModeError> {
    let norm = v.norm();
    if !norm.is_finite() || (norm - 1.0).abs() > UNIT_TOL {
        return Err(ModeError::NotUnitVector { mode, vector, norm });
    }
    Ok(v)
}

/// `value` if `ok`, else an [`ModeError::OutOfRange`].
pub(crate) fn range(
    mode: ModeName,
    quantity: Quantity,
    value: f64,
    ok: bool,
    range: &'static str,
) -> Result<f64, ModeError> {
    if ok && value.is_finite() {
        Ok(value)
    } else {
        Err(ModeError::OutOfRange { mode, quantity, value, range })
    }
}

/// a* > 0 (R₀).
pub(crate) fn semi_major_axis(mode: ModeName, a: f64) -> Result<f64, ModeError> {
    range(mode, Quantity::SemiMajorAxis, a, a > 0.0, "0 < a")
}

/// 0 ≤ e* < 1 (closed orbits only).
pub(crate) fn eccentricity(mode: ModeName, e: f64) -> Result<f64, ModeError> {
    range(mode, Quantity::Eccentricity, e, (0.0..1.0).contains(&e), "0 ≤ e < 1")
}

/// 0 < e* < 1 for modes whose constraints are singular on circular orbits.
pub(crate) fn eccentricity_noncircular(mode: ModeName, e: f64) -> Result<f64, ModeError> {
    let e = eccentricity(mode, e)?;
    if e == 0.0 { Err(ModeError::CircularDegenerate { mode, e }) } else { Ok(e) }
}

/// 0 < i* < π (inclination constraints through 1_N are singular for equatorial orbits).
pub(crate) fn inclination_nonequatorial(mode: ModeName, i_rad: f64) -> Result<f64, ModeError> {
    let i_rad =
        range(mode, Quantity::Inclination, i_rad, (0.0..=PI).contains(&i_rad), "0 ≤ i ≤ π")?;
    if i_rad.sin() < 1e-9 {
        Err(ModeError::EquatorialDegenerate { mode, i_rad })
    } else {
        Ok(i_rad)
    }
}

/// r* > 0 (R₀).
pub(crate) fn radius(mode: ModeName, r: f64) -> Result<f64, ModeError> {
    range(mode, Quantity::Radius, r, r > 0.0, "0 < r")
}

/// V* > 0 (√(R₀g₀)).
pub(crate) fn speed(mode: ModeName, v: f64) -> Result<f64, ModeError> {
    range(mode, Quantity::Speed, v, v > 0.0, "0 < V")
}

/// |γ*| < π/2 (rad).
pub(crate) fn flight_path_angle(mode: ModeName, gamma_rad: f64) -> Result<f64, ModeError> {
    range(mode, Quantity::FlightPathAngle, gamma_rad, gamma_rad.abs() < 0.5 * PI, "|γ| < π/2")
}

/// Any finite angle (rad).
pub(crate) fn angle(mode: ModeName, quantity: Quantity, value: f64) -> Result<f64, ModeError> {
    range(mode, quantity, value, true, "finite")
}

/// Non-dimensional semi-major axis from a perigee altitude and eccentricity:
/// a = (R₀ + h_p) / ((1 − e) R₀), with h_p and R₀ in the same length unit.
pub(crate) fn a_from_perigee_altitude(
    mode: ModeName,
    perigee_alt_m: f64,
    e: f64,
    r0_m: f64,
) -> Result<f64, ModeError> {
    let r0 = range(mode, Quantity::ReferenceRadius, r0_m, r0_m > 0.0, "0 < R₀")?;
    let hp =
        range(mode, Quantity::PerigeeAltitude, perigee_alt_m, perigee_alt_m > -r0_m, "−R₀ < h_p")?;
    let e = eccentricity(mode, e)?;
    Ok((r0 + hp) / ((1.0 - e) * r0))
}
