//! Vehicle dispersions for the Monte Carlo (report Tables 16 and 19): per-stage propulsion
//! factors and mass deltas, applied by [`Vehicle::dispersed`] to produce a new validated
//! vehicle.

use super::stack::{Vehicle, VehicleParams};
use super::stage::{BoosterGroup, EngineGroup, Stage, StageParams};
use crate::ModelError;
use crate::propulsion::{PropulsionDispersion, check};

/// Dispersion of one stage.
///
/// Mapping of the report's tables (the sampling is the Monte Carlo's job):
/// - Table 16 (RLV): "vacuum thrust" and "mass flow rate" of each stage are independent
///   Gaussians → `engines.thrust_factor = T/T_nom`,
///   `engines.mass_flow = MassFlowDispersion::Factor(ṁ/ṁ_nom)`. "Lift-off mass" δ_lo and "mass
///   at first-stage burnout" δ_bo → stage 1 `dry_mass_delta_kg = δ_bo` and
///   `propellant_mass_delta_kg = δ_lo − δ_bo` (upper stages undispersed).
/// - Table 19 (Ares I): SRB thrust and mass-flow scale factors → stage 1 `engines` with
///   `MassFlowDispersion::Factor`; J-2X thrust factor and I_sp → stage 2 `engines` with
///   `MassFlowDispersion::IspDelta` (its mass flow "see above" follows).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageDispersion {
    /// Applied to every core engine group.
    pub engines: PropulsionDispersion,
    /// Applied to every strap-on booster group.
    pub boosters: PropulsionDispersion,
    /// Added to the dry mass, kg (the result must stay > 0).
    /// ```text
    /// finite
    /// ```
    pub dry_mass_delta_kg: f64,
    /// Added to the core propellant load, kg (the result must stay > 0).
    /// ```text
    /// finite
    /// ```
    pub propellant_mass_delta_kg: f64,
}

impl StageDispersion {
    /// No dispersion.
    pub const NONE: Self = Self {
        engines: PropulsionDispersion::NONE,
        boosters: PropulsionDispersion::NONE,
        dry_mass_delta_kg: 0.0,
        propellant_mass_delta_kg: 0.0,
    };

    /// Checks the ranges documented on the fields.
    ///
    /// # Errors
    /// Named [`ModelError`]s.
    pub fn validate(&self) -> Result<(), ModelError> {
        self.engines.validate()?;
        self.boosters.validate()?;
        check::finite("stage dry mass delta (kg)", self.dry_mass_delta_kg)?;
        check::finite("stage propellant mass delta (kg)", self.propellant_mass_delta_kg)?;
        Ok(())
    }
}

/// Dispersion of a whole vehicle: one [`StageDispersion`] per stage and a payload delta.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleDispersion {
    /// One entry per stage, in firing order.
    /// ```text
    /// same length as the vehicle's stages
    /// ```
    pub stages: Vec<StageDispersion>,
    /// Added to the payload mass, kg (the result must stay ≥ 0).
    /// ```text
    /// finite
    /// ```
    pub payload_mass_delta_kg: f64,
}

impl VehicleDispersion {
    /// No dispersion for a vehicle of `stage_count` stages.
    pub fn none(stage_count: usize) -> Self {
        Self { stages: vec![StageDispersion::NONE; stage_count], payload_mass_delta_kg: 0.0 }
    }

    /// Checks the ranges documented on the fields for a vehicle of `stage_count` stages.
    ///
    /// # Errors
    /// [`ModelError::ShapeMismatch`] on the stage count; named range errors.
    pub fn validate(&self, stage_count: usize) -> Result<(), ModelError> {
        if self.stages.len() != stage_count {
            return Err(ModelError::ShapeMismatch {
                quantity: "vehicle dispersion stages",
                expected: stage_count,
                got: self.stages.len(),
            });
        }
        for s in &self.stages {
            s.validate()?;
        }
        check::finite("payload mass delta (kg)", self.payload_mass_delta_kg)?;
        Ok(())
    }
}

fn dispersed_stage(stage: &Stage, d: &StageDispersion) -> Result<Stage, ModelError> {
    let p = stage.params();
    let engines = p
        .engines
        .iter()
        .map(|g| Ok(EngineGroup { propulsion: g.propulsion.dispersed(&d.engines)?, ..g.clone() }))
        .collect::<Result<Vec<_>, ModelError>>()?;
    let boosters = p
        .boosters
        .iter()
        .map(|b| Ok(BoosterGroup { propulsion: b.propulsion.dispersed(&d.boosters)?, ..b.clone() }))
        .collect::<Result<Vec<_>, ModelError>>()?;
    Stage::new(StageParams {
        dry_mass_kg: p.dry_mass_kg + d.dry_mass_delta_kg,
        propellant_mass_kg: p.propellant_mass_kg + d.propellant_mass_delta_kg,
        engines,
        boosters,
        ..p.clone()
    })
}

impl Vehicle {
    /// A new vehicle with `dispersion` applied: each stage's engine and booster models via
    /// [`crate::propulsion::Propulsion::dispersed`], mass deltas added, everything validated
    /// again. Stage events keep their definitions (a timed staging stays at its time; burnout
    /// times follow the dispersed mass flow).
    ///
    /// # Errors
    /// The dispersion's validation errors, or any validation error of the dispersed stages
    /// and vehicle (e.g. a mass delta that makes a mass non-positive).
    pub fn dispersed(&self, dispersion: &VehicleDispersion) -> Result<Self, ModelError> {
        dispersion.validate(self.stages().len())?;
        let stages = self
            .stages()
            .iter()
            .zip(&dispersion.stages)
            .map(|(s, d)| dispersed_stage(s, d))
            .collect::<Result<Vec<_>, ModelError>>()?;
        Self::new(VehicleParams {
            stages,
            payload_mass_kg: self.payload_mass_kg() + dispersion.payload_mass_delta_kg,
            ..self.params().clone()
        })
    }
}
