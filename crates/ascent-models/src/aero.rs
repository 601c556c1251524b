//! Aerodynamics: body-axis coefficients C_A(M, α), C_N(M, α) with first derivatives, the models
//! that produce them (C¹ tables, constant drag), the reference area that goes with them, and the
//! multiplicative coefficient dispersion.
//!
//! The report writes the aerodynamic accelerations as A = R₀ ρ V_r² S_ref C_A/(2m) and
//! N = R₀ ρ V_r² S_ref C_N/(2m) in g₀ units (§4.4 eqs. (11)–(12)): dimensionally, the axial
//! force is q S_ref C_A along −1_b and the normal force q S_ref C_N along 1_n (§4.3 eq. (6)),
//! q = ρV_r²/2. The optimality condition (eq. (33)), ∂H/∂α (eq. (40)) and the costates (App. A
//! eqs. (3)–(4)) use C_A, C_N, ∂/∂α and ∂/∂Mach: [`AeroCoefficients`] carries all six.
//!
//! # Design
//! - [`AeroData`] = reference area + [`Aerodynamics`] model: the area belongs to the data set
//!   because the coefficients are meaningless without it (an aero file states both).
//! - [`Aerodynamics::Table`] ([`AeroTable`]): tensor-product cubic Hermite with PCHIP slopes,
//!   C¹ in M and α, clamped outside the table, α symmetry by mirroring (see [`AeroTable`]).
//! - [`Aerodynamics::DragOnly`] ([`DragOnly`]): constant C_A, no normal force.
//! - [`AeroDispersion`]: C_A → k_A C_A, C_N → k_N C_N (and their derivatives), Table 16.
//! - The total angle of attack α (§4.3 eq. (7)) is computed by
//!   `ascent_frames::body::total_angle_of_attack_rad`; the tables take it in radians.
//!
//! The report gives no aero data; the surrogate tables in `fixtures/aero/` (with
//! `PROVENANCE.md`) are documented engineering estimates.

mod coefficients;
mod drag_only;
mod pchip;
mod surface;
mod table;
#[cfg(test)]
mod tests;

pub use coefficients::{AeroCoefficients, AeroDispersion};
pub use drag_only::DragOnly;
pub use table::{AeroTable, AlphaSymmetry};

use crate::ModelError;

/// A model of the body-axis coefficients.
#[derive(Debug, Clone, PartialEq)]
pub enum Aerodynamics {
    /// Tabulated C_A(M, α), C_N(M, α), C¹ interpolation.
    Table(AeroTable),
    /// Constant axial coefficient, no normal force.
    DragOnly(DragOnly),
}

impl Aerodynamics {
    /// Nominal coefficients at (`mach`, `alpha_rad`), α = total angle of attack in rad.
    pub fn coefficients(&self, mach: f64, alpha_rad: f64) -> AeroCoefficients {
        match self {
            Self::Table(t) => t.coefficients(mach, alpha_rad),
            Self::DragOnly(d) => d.coefficients(),
        }
    }

    /// Coefficients with a multiplicative dispersion applied on top of the nominal ones.
    pub fn coefficients_dispersed(
        &self,
        mach: f64,
        alpha_rad: f64,
        dispersion: &AeroDispersion,
    ) -> AeroCoefficients {
        self.coefficients(mach, alpha_rad).dispersed(dispersion)
    }
}

/// Axial and normal aerodynamic forces, N (§4.4 eqs. (11)–(12) times m g₀).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AeroForces {
    /// Axial force q S_ref C_A, along −1_b, N.
    pub axial_newton: f64,
    /// Normal force q S_ref C_N, along 1_n, N.
    pub normal_newton: f64,
}

/// An aerodynamic data set: the coefficient model and the reference area it is referred to.
#[derive(Debug, Clone, PartialEq)]
pub struct AeroData {
    reference_area_m2: f64,
    model: Aerodynamics,
}

impl AeroData {
    /// A data set with reference area `reference_area_m2` (finite, > 0), m².
    pub fn new(reference_area_m2: f64, model: Aerodynamics) -> Result<Self, ModelError> {
        if !reference_area_m2.is_finite() {
            return Err(ModelError::NotFinite {
                quantity: "aero reference area (m^2)",
                value: reference_area_m2,
            });
        }
        if reference_area_m2 <= 0.0 {
            return Err(ModelError::OutOfRange {
                quantity: "aero reference area (m^2)",
                value: reference_area_m2,
                allowed: "> 0",
            });
        }
        Ok(Self { reference_area_m2, model })
    }

    /// Reference area S_ref, m².
    pub fn reference_area_m2(&self) -> f64 {
        self.reference_area_m2
    }

    /// The coefficient model.
    pub fn model(&self) -> &Aerodynamics {
        &self.model
    }

    /// Nominal coefficients at (`mach`, `alpha_rad`).
    pub fn coefficients(&self, mach: f64, alpha_rad: f64) -> AeroCoefficients {
        self.model.coefficients(mach, alpha_rad)
    }

    /// Dispersed coefficients at (`mach`, `alpha_rad`).
    pub fn coefficients_dispersed(
        &self,
        mach: f64,
        alpha_rad: f64,
        dispersion: &AeroDispersion,
    ) -> AeroCoefficients {
        self.model.coefficients_dispersed(mach, alpha_rad, dispersion)
    }

    /// Forces q S_ref C_A and q S_ref C_N for dynamic pressure `q_pa` (eqs. (11)–(12)).
    pub fn forces_newton(&self, q_pa: f64, coefficients: &AeroCoefficients) -> AeroForces {
        AeroForces {
            axial_newton: q_pa * self.reference_area_m2 * coefficients.c_a,
            normal_newton: q_pa * self.reference_area_m2 * coefficients.c_n,
        }
    }
}
