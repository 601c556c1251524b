//! # Mission → exo-atmospheric guidance problem
//!
//! (The endo-atmospheric missions are set up by [`endo`].)
//!
//! Turns a validated exo-atmospheric mission ([`MissionConfig`]) into what the exo solver
//! (`ascent-exo`, report §7–8) needs: the vehicle's burn/coast sequence in solver form
//! ([`ExoVehicle`]), the initial [`ExoProblem`], the terminal conditions of the target
//! (`ascent-modes`, §9) in the solver frame, and the non-dimensional [`Scales`] (§4.4).
//!
//! ## Arc sequence (§7.3, §11.1)
//! One burn per stage, at the stage's vacuum thrust and mass flow (each engine's own g₀ in
//! ṁ = T/(g₀ I_sp), §4.2 eq. (3)), summed over its engine groups at the nominal throttle:
//! - every stage but the last burns its whole propellant load: a **fixed** duration
//!   m_prop/ṁ ("the burn times of all stages but the last are fixed", §7.3);
//! - a stage with a free coast after it ([`Coast::Free`]) is followed by a **free coast**
//!   arc in [0, `max_duration_s`] (§7.8 eq. (36)); [`DEFAULT_MAX_COAST_S`] bounds an unbounded one;
//! - the last stage burns for a **free** duration (the optimised final burn);
//! - the dry mass of stage k is dropped at the start of burn k + 1 (`jettison_before_kg`).
//!
//! The propellant-limit switch: when the mission enforces the last stage's load
//! (`enforce_last_stage_propellant`, default true), [`ExoVehicle::final_burn_limit_s`] is the
//! burn time that load allows; the exo solver has no bound on the final burn, so `plan` reports
//! the margin and the simulator cuts the engine at depletion. The §11 V&V cases set it false.
//!
//! ## Frame
//! The exo V&V missions give their initial state in ECI (X through Greenwich at lift-off, Z
//! north; exo-test-state.md) and their RAAN in that frame, so the solver works in ECI:
//! 1_N = (0, 0, 1) and the target plane normal is 1_HE of §9 eq. (14)
//! ([`EciAxes::identity`]).
//!
//! ## What is not supported (a [`SetupError`] says so)
//! Missions with an atmospheric phase (`endo_exo_switch` other than `ExoOnly`, or an on-pad
//! start): they need the endo guidance. Solid motors, strap-on boosters, timed jettisons, timed
//! staging, fixed coasts and free coasts with a minimum duration: the exo solver's arcs are
//! constant-thrust burns with free coasts in [0, t_max].

use std::path::PathBuf;

use ascent_exo::{ArcSpec, BurnDuration, ExoError, ExoProblem};
use ascent_frames::Scales;
use ascent_models::propulsion::Propulsion;
use ascent_models::vehicle::{Coast, StagingEvent, Vehicle};
use ascent_modes::{
    Apsis, EciAxes, ElementTarget, General, Mode31, Mode41, Mode43, Mode44, Mode46, Mode51,
    ModeError, Objective, TerminalConditions,
};
use nalgebra::Vector3;

use crate::config::settings::SwitchDto;
use crate::config::{ElementTargets, InitialState, MissionConfig, TargetSpec};

/// Upper bound of a free coast whose vehicle file gives none, s (our choice: the 41 exo V&V
/// cases coast 0–100 s; the bound only enters the coast parameterisation of §7.8 eq. (36)).
pub const DEFAULT_MAX_COAST_S: f64 = 600.0;

/// Burns shorter than this are dropped from a rebuilt problem (the stage is burning out at
/// this very instant), s.
pub const MIN_ARC_S: f64 = 1e-3;

/// Terminal conditions as the solver sees them (non-dimensional, solver frame).
pub type Terminal = Box<dyn TerminalConditions + Send + Sync>;

/// Why a mission cannot be turned into an exo-atmospheric guidance problem.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SetupError {
    /// The mission flies through the atmosphere: it needs the endo guidance.
    #[error(
        "{file}: {what} — this mission has an atmospheric phase: the exo-atmospheric set-up takes only ExoOnly missions with an ECI or spherical initial state (`ascent plan`/`fly` send EndoOnly and linked missions to their own guidance)"
    )]
    NeedsEndoGuidance {
        /// Mission file.
        file: PathBuf,
        /// What makes it atmospheric.
        what: String,
    },
    /// A vehicle feature the exo arcs cannot represent.
    #[error("{file}: stage {stage} ({name}): {what} is not supported by the exo guidance")]
    UnsupportedStage {
        /// Mission file.
        file: PathBuf,
        /// Stage index.
        stage: usize,
        /// Stage name.
        name: String,
        /// The feature.
        what: String,
    },
    /// A target the exo guidance cannot fly.
    #[error("{file}: target {mode}: {what}")]
    UnsupportedTarget {
        /// Mission file.
        file: PathBuf,
        /// Target name.
        mode: &'static str,
        /// Why.
        what: String,
    },
    /// The target's terminal conditions were rejected.
    #[error("{file}: target {mode}: {source}")]
    Target {
        /// Mission file.
        file: PathBuf,
        /// Target name.
        mode: &'static str,
        /// The modes crate's error.
        source: ModeError,
    },
    /// The initial state could not be converted to ECI.
    #[error("{file}: initial state: {message}")]
    InitialState {
        /// Mission file.
        file: PathBuf,
        /// The frames crate's error, displayed.
        message: String,
    },
    /// A mission feature the endo guidance does not fly ([`endo`] module doc).
    #[error("{file}: {what} is not supported by the endo guidance")]
    EndoUnsupported {
        /// Mission file.
        file: PathBuf,
        /// The feature.
        what: String,
    },
    /// The endo guidance model was rejected (masses, limits).
    #[error("{file}: endo model: {message}")]
    Endo {
        /// Mission file.
        file: PathBuf,
        /// The endo crate's error, displayed.
        message: String,
    },
    /// The exo problem was rejected (masses, durations).
    #[error("{file}: exo problem: {source}")]
    Problem {
        /// Mission file.
        file: PathBuf,
        /// The exo crate's error.
        source: ExoError,
    },
}

/// What follows a stage's burn in the exo arc sequence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum CoastAfter {
    /// The next stage ignites at staging.
    None,
    /// A coast of optimised duration in [0, `max_duration_s`].
    Free {
        /// Upper bound, s.
        max_duration_s: f64,
    },
}

/// One stage in solver form (vacuum, nominal throttle).
#[derive(Debug, Clone, PartialEq)]
pub struct ExoStage {
    /// Stage name.
    pub name: String,
    /// Vacuum thrust of all core engines, N.
    pub thrust_newton: f64,
    /// Mass flow of all core engines, kg/s (each engine's g₀).
    pub mass_flow_kg_s: f64,
    /// Burn time of the full propellant load, s.
    pub burn_time_s: f64,
    /// Dry mass dropped at staging, kg.
    pub dry_mass_kg: f64,
    /// Coast after the stage.
    pub coast_after: CoastAfter,
}

/// Where the vehicle is in its staging sequence, for rebuilding the remaining problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SequencePoint {
    /// Stage `stage` burns, with `remaining_s` of its fixed burn left (ignored for the last
    /// stage, whose burn is free).
    Burning {
        /// Stage index.
        stage: usize,
        /// Fixed burn time left, s.
        remaining_s: f64,
    },
    /// Coasting (stage `next_stage − 1` already dropped) before the ignition of `next_stage`;
    /// the coast may last `remaining_max_s` more.
    Coasting {
        /// Stage that ignites at the end of the coast.
        next_stage: usize,
        /// Longest remaining coast, s.
        remaining_max_s: f64,
    },
}

/// The vehicle as a sequence of exo arcs.
#[derive(Debug, Clone, PartialEq)]
pub struct ExoVehicle {
    /// Stages in flight order.
    pub stages: Vec<ExoStage>,
    /// Burn time the last stage's propellant allows when the mission enforces it, s.
    pub final_burn_limit_s: Option<f64>,
}

impl ExoVehicle {
    /// The arcs still to fly from `point` (§7.3: fixed burns, free coasts, free final burn).
    pub fn arcs_from(&self, point: SequencePoint) -> Vec<ArcSpec> {
        let n = self.stages.len();
        let mut arcs = Vec::new();
        let burn = |k: usize, duration, jettison| {
            let s = &self.stages[k];
            ArcSpec::Burn {
                thrust_newton: s.thrust_newton,
                mass_flow_kg_s: s.mass_flow_kg_s,
                duration,
                jettison_before_kg: jettison,
            }
        };
        let (first, mut jettison) = match point {
            SequencePoint::Burning { stage, remaining_s } => {
                if stage + 1 == n {
                    arcs.push(burn(stage, BurnDuration::Free, 0.0));
                    return arcs;
                }
                if remaining_s > MIN_ARC_S {
                    arcs.push(burn(stage, BurnDuration::Fixed { duration_s: remaining_s }, 0.0));
                }
                if let CoastAfter::Free { max_duration_s } = self.stages[stage].coast_after {
                    arcs.push(ArcSpec::Coast { max_duration_s });
                }
                (stage + 1, self.stages[stage].dry_mass_kg)
            }
            SequencePoint::Coasting { next_stage, remaining_max_s } => {
                if remaining_max_s > MIN_ARC_S {
                    arcs.push(ArcSpec::Coast { max_duration_s: remaining_max_s });
                }
                (next_stage, 0.0)
            }
        };
        for k in first..n {
            if k + 1 == n {
                arcs.push(burn(k, BurnDuration::Free, jettison));
            } else {
                let d = BurnDuration::Fixed { duration_s: self.stages[k].burn_time_s };
                arcs.push(burn(k, d, jettison));
                if let CoastAfter::Free { max_duration_s } = self.stages[k].coast_after {
                    arcs.push(ArcSpec::Coast { max_duration_s });
                }
            }
            jettison = self.stages[k].dry_mass_kg;
        }
        arcs
    }

    /// The problem still to solve from an inertial state and mass at `point`, about the body
    /// of `scales` (the mission Earth's).
    pub fn problem_from(
        &self,
        r_eci_m: Vector3<f64>,
        v_eci_m_s: Vector3<f64>,
        mass_kg: f64,
        point: SequencePoint,
        scales: &Scales,
    ) -> Result<ExoProblem, ExoError> {
        Ok(ExoProblem::new(r_eci_m, v_eci_m_s, mass_kg, self.arcs_from(point))?
            .with_scales(*scales))
    }

    /// Stage index of every arc of [`Self::arcs_from`] (`None` for coasts), same order.
    pub fn arc_stages_from(&self, point: SequencePoint) -> Vec<Option<usize>> {
        let n = self.stages.len();
        let mut out = Vec::new();
        let first = match point {
            SequencePoint::Burning { stage, remaining_s } => {
                if stage + 1 == n {
                    return vec![Some(stage)];
                }
                if remaining_s > MIN_ARC_S {
                    out.push(Some(stage));
                }
                if matches!(self.stages[stage].coast_after, CoastAfter::Free { .. }) {
                    out.push(None);
                }
                stage + 1
            }
            SequencePoint::Coasting { next_stage, remaining_max_s } => {
                if remaining_max_s > MIN_ARC_S {
                    out.push(None);
                }
                next_stage
            }
        };
        for k in first..n {
            out.push(Some(k));
            if k + 1 < n && matches!(self.stages[k].coast_after, CoastAfter::Free { .. }) {
                out.push(None);
            }
        }
        out
    }
}

/// Everything the exo guidance needs from a mission.
pub struct ExoSetup {
    /// Mission file (for messages).
    pub file: PathBuf,
    /// The vehicle in solver form.
    pub vehicle: ExoVehicle,
    /// The problem from the mission's initial state.
    pub problem: ExoProblem,
    /// Terminal conditions in the solver frame (ECI), non-dimensional.
    pub terminal: Terminal,
    /// Non-dimensional scales of the solver (§4.4).
    pub scales: Scales,
    /// ECI axes in the solver frame (identity: the solver frame is ECI).
    pub axes: EciAxes,
    /// Initial time, s since lift-off.
    pub start_time_s: f64,
    /// Initial ECI position, m.
    pub r_eci_m: Vector3<f64>,
    /// Initial ECI velocity, m/s.
    pub v_eci_m_s: Vector3<f64>,
    /// Initial mass, kg.
    pub mass_kg: f64,
}

impl std::fmt::Debug for ExoSetup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExoSetup")
            .field("file", &self.file)
            .field("vehicle", &self.vehicle)
            .field("problem", &self.problem)
            .field("terminal", &"dyn TerminalConditions")
            .field("start_time_s", &self.start_time_s)
            .finish()
    }
}

/// Builds the exo guidance problem of an exo-atmospheric mission (module doc).
pub fn exo_setup(mission: &MissionConfig) -> Result<ExoSetup, SetupError> {
    let file = mission.file.clone();
    if !matches!(mission.phases.endo_exo_switch, SwitchDto::ExoOnly) {
        return Err(SetupError::NeedsEndoGuidance {
            file,
            what: format!("phases.endo_exo_switch = {:?}", mission.phases.endo_exo_switch),
        });
    }
    if let InitialState::OnPad { .. } = mission.initial_state {
        return Err(SetupError::NeedsEndoGuidance {
            file,
            what: "initial_state = OnPad (a lift-off from the pad)".into(),
        });
    }
    let vehicle = exo_vehicle(mission)?;
    let (state, start_time_s) = mission
        .initial_eci_state()
        .map_err(|e| SetupError::InitialState { file: file.clone(), message: e.to_string() })?;
    let axes = EciAxes::identity();
    let scales = mission.earth.earth.scales();
    let terminal = terminal_conditions(mission, &axes, &scales)?;
    // The simulator starts the first stage with its full load: the mission's mass is the
    // vehicle's ignition mass of stage 0 (the override is already in `mission.model`).
    let mass_kg = mission.model.ignition_mass_kg(0).unwrap_or(mission.initial_mass_kg);
    let point = SequencePoint::Burning { stage: 0, remaining_s: vehicle.stages[0].burn_time_s };
    let problem = vehicle
        .problem_from(state.r_m, state.v_m_s, mass_kg, point, &scales)
        .map_err(|source| SetupError::Problem { file: file.clone(), source })?;
    Ok(ExoSetup {
        file,
        vehicle,
        problem,
        terminal,
        scales,
        axes,
        start_time_s,
        r_eci_m: state.r_m,
        v_eci_m_s: state.v_m_s,
        mass_kg,
    })
}

/// The vehicle of a mission in solver form (module doc), or why it cannot be.
pub fn exo_vehicle(mission: &MissionConfig) -> Result<ExoVehicle, SetupError> {
    exo_vehicle_from(mission, 0)
}

/// The stages from `first_stage` on of a mission's vehicle in solver form ([`exo_vehicle`];
/// index 0 of the result is stage `first_stage`): the exo guidance after the junction of a
/// linked mission.
pub fn exo_vehicle_from(
    mission: &MissionConfig,
    first_stage: usize,
) -> Result<ExoVehicle, SetupError> {
    let model: &Vehicle = &mission.model;
    let n = model.stages().len();
    let mut stages = Vec::with_capacity(n);
    for (k, stage) in model.stages().iter().enumerate().skip(first_stage) {
        let unsupported = |what: String| SetupError::UnsupportedStage {
            file: mission.file.clone(),
            stage: k,
            name: stage.name().to_owned(),
            what,
        };
        if !stage.boosters().is_empty() {
            return Err(unsupported("strap-on boosters".into()));
        }
        if !stage.jettisons().is_empty() {
            return Err(unsupported("a timed jettison".into()));
        }
        if let StagingEvent::AtTime { .. } = stage.staging() {
            return Err(unsupported("timed staging (the exo arcs stage at burnout)".into()));
        }
        let (mut thrust, mut mdot) = (0.0, 0.0);
        for g in stage.engines() {
            let Propulsion::Liquid(e) = &g.propulsion else {
                return Err(unsupported(format!("the solid motor `{}`", g.name)));
            };
            let eta = e.nominal_throttle();
            thrust += f64::from(g.count) * e.vacuum_thrust_at_throttle_newton(eta);
            mdot += f64::from(g.count) * e.mass_flow_kg_s(eta);
        }
        let coast_after = if k + 1 == n {
            CoastAfter::None
        } else {
            match stage.coast_after() {
                Coast::None => CoastAfter::None,
                Coast::Fixed { duration_s } => {
                    return Err(unsupported(format!(
                        "a fixed coast of {duration_s} s (the exo coasts are optimised)"
                    )));
                }
                Coast::Free { min_duration_s, max_duration_s } => {
                    if min_duration_s > 0.0 {
                        return Err(unsupported(format!(
                            "a free coast with a minimum of {min_duration_s} s (exo coasts \
                             range over [0, max], §7.8 eq. (36))"
                        )));
                    }
                    CoastAfter::Free {
                        max_duration_s: max_duration_s.unwrap_or(DEFAULT_MAX_COAST_S),
                    }
                }
            }
        };
        stages.push(ExoStage {
            name: stage.name().to_owned(),
            thrust_newton: thrust,
            mass_flow_kg_s: mdot,
            burn_time_s: stage.propellant_mass_kg() / mdot,
            dry_mass_kg: stage.dry_mass_kg(),
            coast_after,
        });
    }
    let final_burn_limit_s = match (model.stages().last(), stages.last()) {
        (Some(s), Some(x)) if s.propellant_limit_enforced() => Some(x.burn_time_s),
        _ => None,
    };
    if stages.is_empty() {
        return Err(SetupError::UnsupportedStage {
            file: mission.file.clone(),
            stage: 0,
            name: model.name().to_owned(),
            what: "a vehicle without stages".into(),
        });
    }
    Ok(ExoVehicle { stages, final_burn_limit_s })
}

/// The target's terminal conditions in the solver frame given by `axes` (non-dimensional with
/// `scales`: lengths in R₀, speeds in √(μ/R₀); §4.4, §9).
///
/// Endo targets map to the exo constraint sets with the same constraints: the four-constraint
/// (r, V, i, γ) form to Mode 46, the five-constraint (r, V, i, Ω, γ = 0) form to general
/// element targeting. The exo objective is minimum propellant throughout (§7.3 eq. (9)).
pub fn terminal_conditions(
    mission: &MissionConfig,
    axes: &EciAxes,
    scales: &Scales,
) -> Result<Terminal, SetupError> {
    let target = mission.target;
    let mode = target.mode_name();
    let l = scales.length_m();
    let s = scales.speed_m_s();
    let err = |source| SetupError::Target { file: mission.file.clone(), mode, source };
    let north = axes.north();
    let general = |targets: &[ElementTarget]| -> Result<Terminal, SetupError> {
        Ok(Box::new(General::new(targets, *axes, Objective::MinimumPropellant).map_err(err)?))
    };
    Ok(match target {
        TargetSpec::Mode31 { semi_major_axis_m: a, eccentricity: e, inclination_rad: i } => {
            Box::new(Mode31::new(a / l, e, i, north).map_err(err)?)
        }
        TargetSpec::Mode41 {
            semi_major_axis_m: a,
            eccentricity: e,
            inclination_rad: i,
            raan_rad,
        } => Box::new(Mode41::new(a / l, e, axes.orbit_normal(i, raan_rad)).map_err(err)?),
        TargetSpec::Mode43 { semi_major_axis_m: a, eccentricity: e, inclination_rad: i } => {
            Box::new(Mode43::new(a / l, e, i, north).map_err(err)?)
        }
        TargetSpec::Mode44 { semi_major_axis_m: a, eccentricity: e, inclination_rad: i } => {
            Box::new(Mode44::new(a / l, e, i, north).map_err(err)?)
        }
        TargetSpec::Mode46 { radius_m, speed_m_s, inclination_rad, flight_path_angle_rad }
        | TargetSpec::EndoFour { radius_m, speed_m_s, inclination_rad, flight_path_angle_rad } => {
            Box::new(
                Mode46::new(
                    radius_m / l,
                    speed_m_s / s,
                    inclination_rad,
                    flight_path_angle_rad,
                    north,
                )
                .map_err(err)?,
            )
        }
        TargetSpec::Mode51 {
            semi_major_axis_m: a,
            eccentricity: e,
            inclination_rad: i,
            raan_rad,
        } => Box::new(
            Mode51::new(a / l, e, Apsis::Perigee, axes.orbit_normal(i, raan_rad)).map_err(err)?,
        ),
        TargetSpec::EndoFive { radius_m, speed_m_s, inclination_rad, raan_rad } => general(&[
            ElementTarget::Radius(radius_m / l),
            ElementTarget::Speed(speed_m_s / s),
            ElementTarget::FlightPathAngle(0.0),
            ElementTarget::Inclination(inclination_rad),
            ElementTarget::Raan(raan_rad),
        ])?,
        TargetSpec::Elements(t) => general(&element_targets(&t, l, s))?,
    })
}

/// The general-mode targets of an element set, non-dimensional.
fn element_targets(t: &ElementTargets, l: f64, s: f64) -> Vec<ElementTarget> {
    let mut out = Vec::new();
    out.extend(t.semi_major_axis_m.map(|a| ElementTarget::SemiMajorAxis(a / l)));
    out.extend(t.eccentricity.map(ElementTarget::Eccentricity));
    out.extend(t.inclination_rad.map(ElementTarget::Inclination));
    out.extend(t.raan_rad.map(ElementTarget::Raan));
    out.extend(t.arg_perigee_rad.map(ElementTarget::ArgPerigee));
    out.extend(t.radius_m.map(|r| ElementTarget::Radius(r / l)));
    out.extend(t.speed_m_s.map(|v| ElementTarget::Speed(v / s)));
    out.extend(t.flight_path_angle_rad.map(ElementTarget::FlightPathAngle));
    out
}

pub mod endo;
pub mod linked;
pub mod sensed_wind;
pub mod stage_pieces;

pub use endo::{
    EndoSetup, EndoTerminal, FlownWind, MeshSpec, MissionKind, endo_setup, has_atmosphere,
    is_endo_mission, mission_kind,
};
pub use linked::{LinkedSetup, StageModel, StagePhase, linked_setup};

#[cfg(test)]
mod tests;
