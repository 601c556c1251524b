//! Thrust and mass-flow dispersion of one engine or motor (report Tables 16 and 19), as a
//! validated set of factors applied by [`super::Engine::dispersed`] and
//! [`super::ThrustCurve::dispersed`].

use super::check;
use crate::ModelError;

/// How a dispersion changes the mass flow, given that the thrust is scaled by
/// [`PropulsionDispersion::thrust_factor`] k_T.
///
/// The report's tables hold different pairs fixed: Table 16 (RLV) and Table 19 (SRB) draw thrust
/// and mass flow independently (I_sp follows); Table 19 (J-2X) draws thrust and I_sp, the mass
/// flow follows ("see above").
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum MassFlowDispersion {
    /// ṁ' = k_m ṁ, independent of the thrust factor; I_sp' = k_T I_sp / k_m.
    /// ```text
    /// finite, > 0
    /// ```
    Factor(f64),
    /// I_sp' = I_sp + δ, ṁ' = T' / (g₀ I_sp') = k_T ṁ I_sp / (I_sp + δ).
    /// For a thrust curve I_sp is the instantaneous T(t)/(g₀ ṁ(t)).
    /// ```text
    /// finite; I_sp + δ > 0 (checked where applied)
    /// ```
    IspDelta {
        /// δ, s.
        isp_delta_s: f64,
    },
}

/// Multiplicative thrust dispersion plus a mass-flow rule, for one engine or motor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PropulsionDispersion {
    /// k_T: vacuum thrust T' = k_T T (at every time for a thrust curve).
    /// ```text
    /// finite, > 0
    /// ```
    pub thrust_factor: f64,
    /// How the mass flow changes.
    pub mass_flow: MassFlowDispersion,
}

impl PropulsionDispersion {
    /// No dispersion: k_T = 1, ṁ' = ṁ.
    pub const NONE: Self = Self { thrust_factor: 1.0, mass_flow: MassFlowDispersion::Factor(1.0) };

    /// Checks the ranges documented on the fields.
    ///
    /// # Errors
    /// [`ModelError::NotFinite`] / [`ModelError::OutOfRange`] naming the factor.
    pub fn validate(&self) -> Result<(), ModelError> {
        check::positive("dispersion thrust factor", self.thrust_factor)?;
        match self.mass_flow {
            MassFlowDispersion::Factor(k) => {
                check::positive("dispersion mass-flow factor", k)?;
            }
            MassFlowDispersion::IspDelta { isp_delta_s } => {
                check::finite("dispersion specific-impulse delta (s)", isp_delta_s)?;
            }
        }
        Ok(())
    }

    /// The factor ṁ'/ṁ for a nominal instantaneous vacuum I_sp `isp_s`.
    ///
    /// # Errors
    /// [`ModelError::OutOfRange`] when I_sp + δ ≤ 0.
    pub(crate) fn mass_flow_ratio(&self, isp_s: f64) -> Result<f64, ModelError> {
        match self.mass_flow {
            MassFlowDispersion::Factor(k) => Ok(k),
            MassFlowDispersion::IspDelta { isp_delta_s } => {
                let dispersed =
                    check::positive("dispersed specific impulse (s)", isp_s + isp_delta_s)?;
                Ok(self.thrust_factor * isp_s / dispersed)
            }
        }
    }
}
