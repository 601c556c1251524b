//! Propulsion models: liquid engines ([`Engine`]) and solid-motor thrust curves
//! ([`ThrustCurve`]), unified by [`Propulsion`], with their Monte-Carlo dispersion
//! ([`PropulsionDispersion`]).
//!
//! # Conventions
//! - **Vacuum thrust.** Every model is specified by its *vacuum* thrust T_vac (rated, η = 1,
//!   for an engine; T_vac(t) for a motor). The delivered thrust subtracts the back-pressure
//!   loss ΔT = −p_a A_e (§4.4 eq. (13); `environment-and-vehicles.md` §4.3), exact for a
//!   fixed-geometry, full-flowing nozzle, and is never negative:
//!   `T = max(0, η T_vac − p_a A_e)`. Mass flow is unaffected by back pressure.
//! - **g₀ is a parameter.** ṁ = η T_vac / (g₀ I_sp) (§4.2 eq. (3), §7.3 eq. (3)) uses the g₀
//!   stored in each model: the report's tables use two conventions (9.80665 and ≈ 9.80,
//!   report-notes.md "Two mass-flow conventions"); [`crate::earth::G0_STANDARD_M_S2`] is the
//!   standard one.
//! - **Throttle.** η is the fraction of the rated vacuum thrust; the mass flow scales with it
//!   (§4.4 last sentence). An engine has a range [η_min, η_max] (η_max may exceed 1, e.g.
//!   XRS-2200 to 1.19); methods use η as given and [`Engine::clamp_throttle`] brings a command
//!   into range. The nominal throttle is η = 1 clamped into the range. The thrust-acceleration
//!   limit of §4.7 eq. (42) is [`Engine::throttle_for_acceleration_limit`]. Solid motors ignore
//!   the throttle.
//! - **Time.** Thrust curves are functions of the time since ignition, zero outside
//!   [0, burn time].
//! - Mass flows are returned positive (kg/s); the mass *rate* is −ṁ.
//!
//! # References
//! - The report, §4.2 eqs. (1)–(3), §4.4 eq. (13), §4.7 eq. (42), §12.2 (Ares I SRB).
//! - JSBSim-Team/jsbsim `engine/SRB.xml` (RSRM vacuum trace) and `engine/SRB_nozzle.xml`
//!   (exit area 11.343 m²), as transcribed in `environment-and-vehicles.md` §2.3.

pub(crate) mod check;
mod dispersion;
mod engine;
mod table;
mod thrust_curve;

#[cfg(test)]
mod tests;

pub use dispersion::{MassFlowDispersion, PropulsionDispersion};
pub use engine::{Engine, EngineParams};
pub use table::CurveInterpolation;
pub use thrust_curve::{CurveMassFlow, ThrustCurve, ThrustCurveParams};

use crate::ModelError;

/// One engine or motor: a throttleable liquid engine or a solid motor's thrust curve.
#[derive(Debug, Clone, PartialEq)]
pub enum Propulsion {
    /// Constant-I_sp liquid engine, throttleable within its range.
    Liquid(Engine),
    /// Solid motor: thrust and mass flow as functions of the time since ignition.
    Solid(ThrustCurve),
}

impl Propulsion {
    /// Vacuum thrust, N, at `time_since_ignition_s` (solid) or `throttle` (liquid; the time is
    /// ignored).
    pub fn vacuum_thrust_newton(&self, time_since_ignition_s: f64, throttle: f64) -> f64 {
        match self {
            Self::Liquid(e) => e.vacuum_thrust_at_throttle_newton(throttle),
            Self::Solid(c) => c.vacuum_thrust_newton(time_since_ignition_s),
        }
    }

    /// Delivered thrust with the back-pressure loss, N (never negative).
    pub fn thrust_newton(
        &self,
        time_since_ignition_s: f64,
        throttle: f64,
        ambient_pressure_pa: f64,
    ) -> f64 {
        match self {
            Self::Liquid(e) => e.thrust_newton(throttle, ambient_pressure_pa),
            Self::Solid(c) => c.thrust_newton(time_since_ignition_s, ambient_pressure_pa),
        }
    }

    /// Mass flow, kg/s (positive).
    pub fn mass_flow_kg_s(&self, time_since_ignition_s: f64, throttle: f64) -> f64 {
        match self {
            Self::Liquid(e) => e.mass_flow_kg_s(throttle),
            Self::Solid(c) => c.mass_flow_kg_s(time_since_ignition_s),
        }
    }

    /// Effective nozzle exit area A_e, m².
    pub fn nozzle_exit_area_m2(&self) -> f64 {
        match self {
            Self::Liquid(e) => e.nozzle_exit_area_m2(),
            Self::Solid(c) => c.nozzle_exit_area_m2(),
        }
    }

    /// g₀ of the mass-flow equation, m/s².
    pub fn g0_m_s2(&self) -> f64 {
        match self {
            Self::Liquid(e) => e.g0_m_s2(),
            Self::Solid(c) => c.g0_m_s2(),
        }
    }

    /// Nominal throttle: [`Engine::nominal_throttle`] for a liquid engine, 1 for a motor.
    pub fn nominal_throttle(&self) -> f64 {
        match self {
            Self::Liquid(e) => e.nominal_throttle(),
            Self::Solid(_) => 1.0,
        }
    }

    /// End of thrust set by the model itself: the burn time of a thrust curve; `None` for a
    /// liquid engine (it burns until its propellant is gone or it is shut down).
    pub fn thrust_end_s(&self) -> Option<f64> {
        match self {
            Self::Liquid(_) => None,
            Self::Solid(c) => Some(c.burn_time_s()),
        }
    }

    /// Time since ignition used for "thrust at ignition" in summaries: 0 for a liquid engine,
    /// [`ThrustCurve::ignition_time_s`] for a motor.
    pub fn ignition_time_s(&self) -> f64 {
        match self {
            Self::Liquid(_) => 0.0,
            Self::Solid(c) => c.ignition_time_s(),
        }
    }

    /// Propellant burned from ignition to `time_since_ignition_s` at constant `throttle`, kg.
    pub fn propellant_burned_until_kg(&self, time_since_ignition_s: f64, throttle: f64) -> f64 {
        match self {
            Self::Liquid(e) => e.mass_flow_kg_s(throttle) * time_since_ignition_s.max(0.0),
            Self::Solid(c) => c.propellant_burned_until_kg(time_since_ignition_s),
        }
    }

    /// `true` for a throttleable liquid engine.
    pub fn is_liquid(&self) -> bool {
        matches!(self, Self::Liquid(_))
    }

    /// This model with `dispersion` applied ([`Engine::dispersed`], [`ThrustCurve::dispersed`]).
    ///
    /// # Errors
    /// As the underlying `dispersed`.
    pub fn dispersed(&self, dispersion: &PropulsionDispersion) -> Result<Self, ModelError> {
        Ok(match self {
            Self::Liquid(e) => Self::Liquid(e.dispersed(dispersion)?),
            Self::Solid(c) => Self::Solid(c.dispersed(dispersion)?),
        })
    }
}
