//! The simplest aero model: a constant axial coefficient and no normal force.
//!
//! C_A = c_d at every Mach and α, C_N = 0, all derivatives 0. Since C_D = C_A cos α + C_N sin α,
//! the drag along the relative wind is c_d cos α: exactly c_d only at α = 0. Meant for
//! benchmark vehicles quoted with a constant drag coefficient (e.g. the Delta III example of
//! Betts, C_D = 0.5; note `environment-and-vehicles.md` §4.1(c)).

use super::AeroCoefficients;
use crate::ModelError;

/// Constant axial force coefficient, no normal force.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragOnly {
    c_d: f64,
}

impl DragOnly {
    /// A drag-only model with axial coefficient `c_d` (finite, ≥ 0; 0 is a vacuum vehicle).
    pub fn new(c_d: f64) -> Result<Self, ModelError> {
        if !c_d.is_finite() {
            return Err(ModelError::NotFinite {
                quantity: "drag-only axial coefficient c_d",
                value: c_d,
            });
        }
        if c_d < 0.0 {
            return Err(ModelError::OutOfRange {
                quantity: "drag-only axial coefficient c_d",
                value: c_d,
                allowed: ">= 0",
            });
        }
        Ok(Self { c_d })
    }

    /// The axial coefficient.
    pub fn c_d(&self) -> f64 {
        self.c_d
    }

    /// C_A = c_d, C_N = 0, derivatives 0 (independent of Mach and α).
    pub fn coefficients(&self) -> AeroCoefficients {
        AeroCoefficients {
            c_a: self.c_d,
            c_n: 0.0,
            dc_a_dalpha: 0.0,
            dc_n_dalpha: 0.0,
            dc_a_dmach: 0.0,
            dc_n_dmach: 0.0,
        }
    }
}
