//! Body-axis aerodynamic coefficients with their first derivatives (what the guidance
//! needs: eqs. (11)–(12) use C_A, C_N; eqs. (32)–(33), (40) and App. A use ∂/∂α and ∂/∂Mach),
//! and the multiplicative coefficient dispersion of the Monte-Carlo runs (Table 16).

use crate::ModelError;

/// Axial and normal force coefficients at one (Mach, α), with first partial derivatives.
///
/// C_A acts along −1_b and C_N along 1_n (§4.3 eq. (6), §4.4 eqs. (11)–(12)); both are
/// referred to the data set's reference area. Derivatives are per radian of (total) angle of
/// attack and per unit Mach number.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroCoefficients {
    /// Axial force coefficient C_A (positive: drag-like, along −1_b).
    pub c_a: f64,
    /// Normal force coefficient C_N (positive for α > 0, along 1_n).
    pub c_n: f64,
    /// ∂C_A/∂α, per radian (App. A, C_Aα).
    pub dc_a_dalpha: f64,
    /// ∂C_N/∂α, per radian (App. A, C_Nα).
    pub dc_n_dalpha: f64,
    /// ∂C_A/∂Mach (App. A, C_A,Mach).
    pub dc_a_dmach: f64,
    /// ∂C_N/∂Mach (App. A, C_N,Mach).
    pub dc_n_dmach: f64,
}

impl AeroCoefficients {
    /// All fields NaN: the answer to a NaN query.
    pub(super) const NAN: Self = Self {
        c_a: f64::NAN,
        c_n: f64::NAN,
        dc_a_dalpha: f64::NAN,
        dc_n_dalpha: f64::NAN,
        dc_a_dmach: f64::NAN,
        dc_n_dmach: f64::NAN,
    };

    /// The coefficients (and their derivatives) scaled by a dispersion: C_A and its derivatives
    /// by `c_a_factor`, C_N and its derivatives by `c_n_factor`.
    pub fn dispersed(&self, dispersion: &AeroDispersion) -> Self {
        let (ka, kn) = (dispersion.c_a_factor, dispersion.c_n_factor);
        Self {
            c_a: ka * self.c_a,
            c_n: kn * self.c_n,
            dc_a_dalpha: ka * self.dc_a_dalpha,
            dc_n_dalpha: kn * self.dc_n_dalpha,
            dc_a_dmach: ka * self.dc_a_dmach,
            dc_n_dmach: kn * self.dc_n_dmach,
        }
    }
}

/// Multiplicative dispersion of the aero coefficients: C_A → k_A C_A, C_N → k_N C_N.
///
/// Table 16 disperses C_A and C_N by a "scaling factor" with mean 0 and one-sigma 1/30: the
/// factor here is 1 + that draw (drawn by the dispersion module).
///
/// ```text
/// c_a_factor  finite, > 0
/// c_n_factor  finite, > 0
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroDispersion {
    c_a_factor: f64,
    c_n_factor: f64,
}

impl AeroDispersion {
    /// No dispersion (both factors 1).
    pub const NOMINAL: Self = Self { c_a_factor: 1.0, c_n_factor: 1.0 };

    /// A dispersion with the given factors (each finite and > 0).
    pub fn new(c_a_factor: f64, c_n_factor: f64) -> Result<Self, ModelError> {
        Ok(Self {
            c_a_factor: validate_factor("aero dispersion C_A factor", c_a_factor)?,
            c_n_factor: validate_factor("aero dispersion C_N factor", c_n_factor)?,
        })
    }

    /// Factor applied to C_A and its derivatives.
    pub fn c_a_factor(&self) -> f64 {
        self.c_a_factor
    }

    /// Factor applied to C_N and its derivatives.
    pub fn c_n_factor(&self) -> f64 {
        self.c_n_factor
    }
}

fn validate_factor(quantity: &'static str, value: f64) -> Result<f64, ModelError> {
    if !value.is_finite() {
        return Err(ModelError::NotFinite { quantity, value });
    }
    if value <= 0.0 {
        return Err(ModelError::OutOfRange { quantity, value, allowed: "> 0" });
    }
    Ok(value)
}
