//! The vehicle: ordered stages and the payload, validated as a whole (masses stay positive
//! along every nominal burn).

use super::stage::Stage;
use crate::ModelError;
use crate::propulsion::check;

/// The inputs of a [`Vehicle`], as plain data; [`Vehicle::new`] validates them.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleParams {
    /// Vehicle name shown in summaries.
    pub name: String,
    /// Stages in firing order (first = lift-off stage).
    /// ```text
    /// >= 1 stage
    /// ```
    pub stages: Vec<Stage>,
    /// Payload mass carried to insertion (never jettisoned), kg.
    /// ```text
    /// finite, >= 0
    /// ```
    pub payload_mass_kg: f64,
}

/// A validated multi-stage vehicle.
///
/// Mass bookkeeping: the ignition mass of stage k is the loaded mass of stages k, k+1, … plus
/// the payload. During stage k, the core and booster propellant burns, boosters are dropped
/// (inert + remaining propellant) at their drop times and timed jettisons are released; at
/// staging the stage's dry mass and its residual core propellant leave.
#[derive(Debug, Clone, PartialEq)]
pub struct Vehicle {
    params: VehicleParams,
}

impl Vehicle {
    /// Validates `params`.
    ///
    /// # Errors
    /// [`ModelError::TooFewPoints`] (no stage), [`ModelError::OutOfRange`] /
    /// [`ModelError::NotFinite`] (payload), [`ModelError::Inconsistent`] when a stage's mass
    /// at staging would not be positive (only possible with an unenforced propellant limit
    /// and a timed staging).
    pub fn new(params: VehicleParams) -> Result<Self, ModelError> {
        if params.stages.is_empty() {
            return Err(ModelError::TooFewPoints { quantity: "vehicle stages", min: 1, got: 0 });
        }
        check::non_negative("vehicle payload mass (kg)", params.payload_mass_kg)?;
        let vehicle = Self { params };
        for k in 0..vehicle.params.stages.len() {
            let stage = &vehicle.params.stages[k];
            let above = vehicle.mass_above_stage_kg(k);
            let t_end = stage.staging_time_s();
            let m_end =
                stage.timeline().stage_mass_kg(stage.params(), stage.loaded_mass_kg(), t_end)
                    + above;
            if m_end <= 0.0 {
                return Err(ModelError::Inconsistent {
                    quantity: "stage mass at staging (kg)",
                    reason: format!(
                        "stage '{}' would reach {m_end} kg at staging ({t_end} s)",
                        stage.name()
                    ),
                });
            }
        }
        Ok(vehicle)
    }

    /// The validated inputs.
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// Vehicle name.
    pub fn name(&self) -> &str {
        &self.params.name
    }

    /// Stages in firing order.
    pub fn stages(&self) -> &[Stage] {
        &self.params.stages
    }

    /// Payload mass, kg.
    pub fn payload_mass_kg(&self) -> f64 {
        self.params.payload_mass_kg
    }

    /// Mass carried on top of stage `index` (loaded upper stages + payload), kg; the payload
    /// mass for an index past the last stage.
    pub fn mass_above_stage_kg(&self, index: usize) -> f64 {
        self.params.stages.iter().skip(index + 1).map(Stage::loaded_mass_kg).sum::<f64>()
            + self.params.payload_mass_kg
    }

    /// Ignition mass of stage `index`, kg (`None` past the last stage).
    pub fn ignition_mass_kg(&self, index: usize) -> Option<f64> {
        self.params.stages.get(index).map(|s| s.loaded_mass_kg() + self.mass_above_stage_kg(index))
    }

    /// Lift-off mass (ignition mass of the first stage), kg.
    pub fn liftoff_mass_kg(&self) -> f64 {
        self.params.stages.iter().map(Stage::loaded_mass_kg).sum::<f64>()
            + self.params.payload_mass_kg
    }
}
