//! The flown vehicle of one run: the mission's nominal vehicle with the drawn stage
//! dispersions of report Tables 16 and 19 applied ([`dispersed_vehicle`]). The guidance never
//! sees it.
//!
//! ## The dispersion model (every assumption)
//! Per stage s the draws resolve into a vacuum-thrust factor k_T, a mass-flow factor k_m and
//! mass deltas ([`StageFactors`], [`stage_factors`]):
//! - `ThrustVac(s)`: k_T = 1 + δ (relative) or 1 + δ / T_s (absolute, T_s the stage's nominal
//!   vacuum thrust, all engines together, as Table 16 gives it);
//! - `MassFlow(s)`: k_m = 1 + δ or 1 + δ / ṁ_s (Table 16 prints the mass-flow "means" negative,
//!   the sigma applies to the flow magnitude); I_sp follows, I_sp' = I_sp k_T / k_m;
//! - `IspVac(s)`: I_sp' = I_sp + δ (absolute, s) or I_sp (1 + δ); the mass flow follows at the
//!   dispersed thrust, k_m = k_T I_sp / I_sp' (Table 19: J-2X "mass flow, see above");
//! - no `MassFlow` or `IspVac` draw: k_m = k_T (I_sp nominal; Table 19 disperses the J-2X
//!   thrust at nominal I_sp);
//! - `LiftoffMass`: δ (kg, or δ × nominal lift-off mass) added to the first stage's propellant
//!   load (the lift-off mass difference is loaded propellant);
//! - `BurnoutMass(s)`: δ added to stage s's dry mass and taken from its propellant, so that
//!   its ignition mass is unchanged and the stack at its burnout is δ heavier (Table 16 row 2
//!   with row 1: lift-off mass and burnout mass dispersed independently).
//!
//! Liquid engines take (k_T, ṁ' = k_m ṁ) directly (`Engine::dispersed`). A **solid motor**'s
//! grain is cast: its propellant load is fixed, so a mass-flow factor is a burn-rate factor
//! that compresses the thrust curve in time, T'(t) = k_T T(k_m t), ṁ'(t) = k_m ṁ(k_m t): the
//! motor burns its nominal load in t_b / k_m with I_sp' = I_sp k_T / k_m, the liquid rule
//! (Table 19 SRB mass-flow and thrust scale factors). For absolute draws on a solid stage the
//! nominal T_s and ṁ_s are the curve's averages (total impulse and propellant over burn time).
//! Strap-on boosters are not dispersed (no §12 vehicle has them).

use ascent_models::ModelError;
use ascent_models::propulsion::{MassFlowDispersion, Propulsion, PropulsionDispersion};
use ascent_models::vehicle::{EngineGroup, Stage, StageParams, Vehicle, VehicleParams};

use super::draw::DrawnDispersion;
use crate::config::monte_carlo::{DispersionParameter, DispersionScale};

/// The resolved dispersion of one stage (module doc).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageFactors {
    /// Vacuum-thrust factor k_T.
    pub thrust_factor: f64,
    /// Mass-flow factor k_m.
    pub mass_flow_factor: f64,
    /// Added to the dry mass, kg.
    pub dry_mass_delta_kg: f64,
    /// Added to the propellant load, kg.
    pub propellant_delta_kg: f64,
}

impl StageFactors {
    /// No dispersion.
    pub const NONE: Self = Self {
        thrust_factor: 1.0,
        mass_flow_factor: 1.0,
        dry_mass_delta_kg: 0.0,
        propellant_delta_kg: 0.0,
    };
}

/// Nominal vacuum thrust (N), mass flow (kg/s) and vacuum I_sp (s) of a stage, all engine
/// groups together: at the nominal throttle for liquid engines, the curve averages for solids.
fn stage_nominal(stage: &Stage) -> (f64, f64, f64) {
    let mut thrust = 0.0;
    let mut mdot = 0.0;
    let mut g0 = 0.0;
    for g in stage.engines() {
        let n = f64::from(g.count);
        g0 = g.propulsion.g0_m_s2();
        match &g.propulsion {
            Propulsion::Liquid(e) => {
                let eta = e.nominal_throttle();
                thrust += n * e.vacuum_thrust_at_throttle_newton(eta);
                mdot += n * e.mass_flow_kg_s(eta);
            }
            Propulsion::Solid(c) => {
                let t_b = c.burn_time_s().max(f64::MIN_POSITIVE);
                thrust += n * c.total_impulse_newton_s() / t_b;
                mdot += n * c.total_propellant_kg() / t_b;
            }
        }
    }
    (thrust, mdot, thrust / (g0 * mdot))
}

/// Mass of the stack at the ignition of stage `s`, kg.
fn ignition_mass_kg(vehicle: &Vehicle, s: usize) -> f64 {
    vehicle.stages()[s..].iter().map(|st| st.dry_mass_kg() + st.propellant_mass_kg()).sum::<f64>()
        + vehicle.payload_mass_kg()
}

/// The per-stage factors of a draw (module doc). Draws for stages the vehicle does not have
/// are ignored (the mission file's validation refuses them).
pub fn stage_factors(vehicle: &Vehicle, draws: &[DrawnDispersion]) -> Vec<StageFactors> {
    let stages = vehicle.stages();
    let mut out = vec![StageFactors::NONE; stages.len()];
    let rel = |d: &DrawnDispersion, nominal: f64| match d.scale {
        DispersionScale::Relative => d.delta,
        DispersionScale::Absolute => d.delta / nominal,
    };
    // Thrust first: the I_sp rule needs k_T.
    for d in draws {
        if let DispersionParameter::ThrustVac(s) = d.parameter
            && s < stages.len()
        {
            out[s].thrust_factor = 1.0 + rel(d, stage_nominal(&stages[s]).0);
        }
    }
    for f in &mut out {
        f.mass_flow_factor = f.thrust_factor;
    }
    for d in draws {
        match d.parameter {
            DispersionParameter::MassFlow(s) if s < stages.len() => {
                out[s].mass_flow_factor = 1.0 + rel(d, stage_nominal(&stages[s]).1);
            }
            DispersionParameter::IspVac(s) if s < stages.len() => {
                let isp = stage_nominal(&stages[s]).2;
                let isp_new = isp * (1.0 + rel(d, isp));
                out[s].mass_flow_factor = out[s].thrust_factor * isp / isp_new;
            }
            DispersionParameter::LiftoffMass if !stages.is_empty() => {
                let delta = match d.scale {
                    DispersionScale::Relative => d.delta * ignition_mass_kg(vehicle, 0),
                    DispersionScale::Absolute => d.delta,
                };
                out[0].propellant_delta_kg += delta;
            }
            DispersionParameter::BurnoutMass(s) if s < stages.len() => {
                let delta = match d.scale {
                    DispersionScale::Relative => {
                        d.delta * (ignition_mass_kg(vehicle, s) - stages[s].propellant_mass_kg())
                    }
                    DispersionScale::Absolute => d.delta,
                };
                out[s].dry_mass_delta_kg += delta;
                out[s].propellant_delta_kg -= delta;
            }
            _ => {}
        }
    }
    out
}

/// One engine or motor with the stage's factors (module doc: solids compress in time).
fn dispersed_propulsion(p: &Propulsion, f: &StageFactors) -> Result<Propulsion, ModelError> {
    match p {
        Propulsion::Liquid(_) => p.dispersed(&PropulsionDispersion {
            thrust_factor: f.thrust_factor,
            mass_flow: MassFlowDispersion::Factor(f.mass_flow_factor),
        }),
        Propulsion::Solid(c) => {
            // T'(t) = k_T T(k_m t), ṁ = k_T ṁ(k_m t) ...
            let compressed = c.scaled(f.thrust_factor, 1.0 / f.mass_flow_factor, None)?;
            // ... then ṁ'(t) = k_m ṁ(k_m t): the nominal load in t_b / k_m.
            Ok(Propulsion::Solid(compressed.dispersed(&PropulsionDispersion {
                thrust_factor: 1.0,
                mass_flow: MassFlowDispersion::Factor(f.mass_flow_factor / f.thrust_factor),
            })?))
        }
    }
}

/// The nominal vehicle with the draws applied (module doc), validated again.
///
/// # Errors
/// A [`ModelError`] when a draw makes the vehicle invalid (e.g. a non-positive mass or factor).
pub fn dispersed_vehicle(
    nominal: &Vehicle,
    draws: &[DrawnDispersion],
) -> Result<Vehicle, ModelError> {
    let factors = stage_factors(nominal, draws);
    let stages = nominal
        .stages()
        .iter()
        .zip(&factors)
        .map(|(stage, f)| {
            if *f == StageFactors::NONE {
                return Ok(stage.clone());
            }
            let p = stage.params();
            let engines = p
                .engines
                .iter()
                .map(|g| {
                    Ok(EngineGroup {
                        propulsion: dispersed_propulsion(&g.propulsion, f)?,
                        ..g.clone()
                    })
                })
                .collect::<Result<Vec<_>, ModelError>>()?;
            Stage::new(StageParams {
                dry_mass_kg: p.dry_mass_kg + f.dry_mass_delta_kg,
                propellant_mass_kg: p.propellant_mass_kg + f.propellant_delta_kg,
                engines,
                ..p.clone()
            })
        })
        .collect::<Result<Vec<_>, ModelError>>()?;
    Vehicle::new(VehicleParams { stages, ..nominal.params().clone() })
}
