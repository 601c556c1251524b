//! # Mission → linked endo/exo guidance problem (report §10, §12)
//!
//! A mission whose atmospheric phase ends before orbit (`phases.endo_exo_switch:
//! AtStageBurnout(stage: K)`, an on-pad start) is flown from lift-off to orbit by two guidance
//! phases of the one closed loop ([`crate::guidance::linked::LinkedGuidance`]):
//! - **before the junction τ₁** (the burnout of stage K): every cycle solves the §10 linked
//!   problem from the current state, the endo part on [t, τ₁] in the launch plumbline frame
//!   with every stage still to burn up to K as a phase of the endo model ([`LinkedSetup::model`]:
//!   liquid engines at their prescribed throttle, solid motors along their thrust curves), the
//!   exo part from τ₁ to insertion with the stages after K as burn arcs
//!   ([`LinkedSetup::exo_arcs`]: the burnt-out stages' mass dropped as the first arc's
//!   jettison);
//! - **after τ₁**: the exo guidance alone ([`LinkedSetup::exo_vehicle`], the stages after K,
//!   in the simulator's ECI frame, [`eci_terminal`]).
//!
//! The first (cold) cycle needs a trajectory to start the fixed point from: the endo solver's
//! own optimum from the current state to orbit with *every* stage as a phase
//! ([`LinkedSetup::model`] through the last stage) towards the insertion target stated as an
//! endo terminal set ([`endo_proxy_target`]); the linked problem then moves it onto the exo
//! part's terminal conditions, which may be any target of `ascent-modes`.
//!
//! Stated assumptions:
//! - τ₁ is the burnout of stage K; `AtAltitude` and `AtTime` junctions are refused (a
//!   [`SetupError`] says so).
//! - Every stage up to K burns liquid engines of one kind or solid motors only (not both), no
//!   strap-on boosters, jettisons or coasts before τ₁; the stages after K satisfy the exo
//!   guidance's conditions ([`super::exo_vehicle`]).
//! - An upper stage without aerodynamic data flies without aerodynamic force in the endo
//!   model, as in the simulator.
//! - Altitude over the sphere through the launch site, US-76, inverse-square gravity in the
//!   guidance and the simulator (as the endo missions, [`super::endo`]).

use ascent_endo::{EndoModel, ModelParams, PhaseParams, SolidGroup};
use ascent_exo::ArcSpec;
use ascent_models::aero::{AeroData, Aerodynamics, DragOnly};
use ascent_models::propulsion::{Engine, EngineParams, Propulsion};
use ascent_modes::EciAxes;

use super::endo::endo_setup_with;
use super::{ExoVehicle, FlownWind, SetupError, Terminal, exo_vehicle_from, terminal_conditions};
use crate::config::settings::SwitchDto;
use crate::config::{MissionConfig, TargetSpec};
use crate::flight::{FlightPhase, GuidanceFailure, QFeedback, ThrottleLaw, VehicleStatus};
use crate::setup::EndoSetup;

/// Burn remainders below this are a burnt-out stage, s.
const MIN_REMAINING_S: f64 = 1e-3;

/// One stage as an endo phase template (module doc).
#[derive(Debug, Clone)]
pub struct StagePhase {
    /// The phase from the stage's ignition (its `initial_mass_kg` is the stack at ignition,
    /// `burn_time_s` the full burn).
    pub params: PhaseParams,
    /// Burn time of the full load at the prescribed throttle, s.
    pub burn_time_s: f64,
    /// Liquid mass flow at the prescribed throttle, kg/s (0 for solids).
    pub liquid_mass_flow_kg_s: f64,
    /// The throttle law the simulator flies in this stage.
    pub throttle_law: ThrottleLaw,
}

/// Everything the linked guidance needs from a mission (module doc).
pub struct LinkedSetup {
    /// The atmospheric part: frames, atmosphere, winds, limits, the §5.4 guess, and the endo
    /// proxy of the target for the cold start.
    pub endo: EndoSetup,
    /// Every stage as an endo phase template.
    pub stages: Vec<StagePhase>,
    /// K: the junction τ₁ is the burnout of this stage.
    pub junction_stage: usize,
    /// The insertion conditions in the plumbline frame (the linked problem's exo part).
    pub link_terminal: Terminal,
    /// The stages after K as exo arcs (index 0 is stage K + 1).
    pub exo_vehicle: ExoVehicle,
}

impl std::fmt::Debug for LinkedSetup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinkedSetup")
            .field("endo", &self.endo)
            .field("junction_stage", &self.junction_stage)
            .field("exo_vehicle", &self.exo_vehicle)
            .finish_non_exhaustive()
    }
}

impl LinkedSetup {
    /// The endo model from mission time `t_s`, mass `mass_kg` and the vehicle's discrete
    /// state `status`, with the stages from the current one through `last_stage` as phases
    /// (the last without a burn time), and the mission time at which stage `last_stage` burns
    /// out (τ₁ when `last_stage` is the junction stage), s.
    ///
    /// # Errors
    /// [`GuidanceFailure::UnsupportedState`] when the current stage does not burn or has burnt
    /// out, or is past `last_stage`; [`GuidanceFailure::Solver`] for a model the endo crate
    /// rejects.
    pub fn model(
        &self,
        t_s: f64,
        mass_kg: f64,
        status: &VehicleStatus,
        last_stage: usize,
    ) -> Result<(EndoModel, f64), GuidanceFailure> {
        let k = status.stage_index;
        if k > last_stage || last_stage >= self.stages.len() {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "stage index past the endo model's last stage",
                value: k as f64,
            });
        }
        if status.phase != FlightPhase::Burning {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "engine not burning at t_s",
                value: t_s,
            });
        }
        let current = &self.stages[k];
        let elapsed_s = (t_s - status.stage_ignition_s.unwrap_or(t_s)).max(0.0);
        let remaining_s = if current.params.solids.is_empty() {
            status.core_propellant_kg.max(0.0) / current.liquid_mass_flow_kg_s
        } else {
            current.burn_time_s - elapsed_s
        };
        if remaining_s <= MIN_REMAINING_S {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "burn time left in the current stage, s",
                value: remaining_s,
            });
        }
        let mut phases = Vec::with_capacity(last_stage + 1 - k);
        let mut end_s = t_s + remaining_s;
        let mut first = current.params.clone();
        first.initial_mass_kg = mass_kg;
        for g in &mut first.solids {
            g.time_since_ignition_s += elapsed_s;
        }
        first.burn_time_s = (k < last_stage).then_some(remaining_s);
        phases.push(first);
        for (j, stage) in self.stages.iter().enumerate().take(last_stage + 1).skip(k + 1) {
            let mut p = stage.params.clone();
            p.burn_time_s = (j < last_stage).then_some(stage.burn_time_s);
            end_s += stage.burn_time_s;
            phases.push(p);
        }
        let e = &self.endo;
        let model = EndoModel::new(ModelParams {
            scales: e.scales,
            atmosphere: e.atmosphere.clone(),
            wind: e.guidance_wind.clone(),
            earth_rotation_rad_s: e.earth_rotation_p_rad_s,
            surface_radius_m: e.surface_radius_m,
            phases,
            start_time_s: t_s,
            q_alpha_limit_pa_rad: e.q_alpha_limit_pa_rad,
        })
        .map_err(|e| GuidanceFailure::Solver { solver: "ascent-endo", message: e.to_string() })?;
        Ok((model, end_s))
    }

    /// The exo arcs after τ₁ (`tau1_s`) of a linked problem whose endo model is `model`: the
    /// stages after K, the mass the endo model carries at τ₁ above stage K + 1's ignition mass
    /// dropped before the first arc (stage K's dry mass).
    pub fn exo_arcs(&self, model: &EndoModel, tau1_s: f64) -> Vec<ArcSpec> {
        let mut arcs = self.exo_vehicle.arcs_from(super::SequencePoint::Burning {
            stage: 0,
            remaining_s: self.exo_vehicle.stages[0].burn_time_s,
        });
        let m_tau1 = model.mass_throttle(tau1_s).0;
        let m_next = self.stages[self.junction_stage + 1].params.initial_mass_kg;
        if let Some(ArcSpec::Burn { jettison_before_kg, .. }) = arcs.first_mut() {
            *jettison_before_kg = (m_tau1 - m_next).max(0.0);
        }
        arcs
    }

    /// The throttle law of stage `k` (the last stage's for an index past it).
    pub fn throttle_law(&self, k: usize) -> ThrottleLaw {
        let last = self.stages.len() - 1;
        self.stages[k.min(last)].throttle_law
    }
}

/// Builds the linked guidance problem of a mission with an atmospheric phase that ends at a
/// stage burnout (module doc). `wind` is the pair to fly.
///
/// # Errors
/// [`SetupError`] naming the mission file for an unsupported junction, start, vehicle or
/// target.
pub fn linked_setup(
    mission: &MissionConfig,
    wind: Option<FlownWind>,
) -> Result<LinkedSetup, SetupError> {
    let file = mission.file.clone();
    let unsupported = |what: String| SetupError::EndoUnsupported { file: file.clone(), what };
    let junction_stage = match mission.phases.endo_exo_switch {
        SwitchDto::AtStageBurnout { stage } => stage,
        other => {
            return Err(unsupported(format!(
                "phases.endo_exo_switch = {other:?} (the linked guidance takes its junction at \
                 a stage burnout: AtStageBurnout(stage: n))"
            )));
        }
    };
    let n = mission.model.stages().len();
    if junction_stage + 1 >= n {
        return Err(unsupported(format!(
            "a junction at the burnout of stage {junction_stage} of a {n}-stage vehicle (a \
             stage must follow it)"
        )));
    }
    let stages = (0..n).map(|k| stage_phase(mission, k)).collect::<Result<Vec<_>, _>>()?;
    let proxy =
        endo_proxy_target(&mission.target).ok_or_else(|| SetupError::UnsupportedTarget {
            file: file.clone(),
            mode: mission.target.mode_name(),
            what: "the cold start needs a radius, a speed and an inclination at insertion".into(),
        })?;
    let first = PhaseParams { burn_time_s: None, ..stages[0].params.clone() };
    let endo = endo_setup_with(mission, wind, first, Some(proxy))?;
    let axes = EciAxes::from_dcm(&endo.dcm_p_eci.matrix()).map_err(|source| {
        SetupError::Target { file: file.clone(), mode: mission.target.mode_name(), source }
    })?;
    let link_terminal = terminal_conditions(mission, &axes, &endo.scales)?;
    let exo_vehicle = exo_vehicle_from(mission, junction_stage + 1)?;
    Ok(LinkedSetup { endo, stages, junction_stage, link_terminal, exo_vehicle })
}

/// The insertion conditions of a mission in ECI, non-dimensional: those of the exo guidance
/// after the junction (the simulator's frame, [`crate::guidance::linked::LinkedGuidance::new`]).
///
/// # Errors
/// [`SetupError::Target`] for target conditions the modes crate rejects.
pub fn eci_terminal(mission: &MissionConfig) -> Result<Terminal, SetupError> {
    terminal_conditions(mission, &EciAxes::identity(), &ascent_frames::Scales::earth())
}

/// The insertion target as an endo terminal set for the cold start (module doc): the target's
/// radius, speed, inclination and (where it has one) node; an orbit given by its elements is
/// entered at perigee, horizontally. `None` for an element set without a size or inclination.
pub fn endo_proxy_target(target: &TargetSpec) -> Option<TargetSpec> {
    let mu = ascent_frames::wgs84::MU_M3_S2;
    let at_perigee = |a: f64, e: f64| {
        let rp = a * (1.0 - e);
        (rp, (mu * (1.0 + e) / rp).sqrt())
    };
    Some(match *target {
        TargetSpec::EndoFour { .. } | TargetSpec::EndoFive { .. } => *target,
        TargetSpec::Mode46 { radius_m, speed_m_s, inclination_rad, flight_path_angle_rad } => {
            TargetSpec::EndoFour { radius_m, speed_m_s, inclination_rad, flight_path_angle_rad }
        }
        TargetSpec::Mode31 { semi_major_axis_m: a, eccentricity: e, inclination_rad }
        | TargetSpec::Mode43 { semi_major_axis_m: a, eccentricity: e, inclination_rad }
        | TargetSpec::Mode44 { semi_major_axis_m: a, eccentricity: e, inclination_rad } => {
            let (radius_m, speed_m_s) = at_perigee(a, e);
            TargetSpec::EndoFour {
                radius_m,
                speed_m_s,
                inclination_rad,
                flight_path_angle_rad: 0.0,
            }
        }
        TargetSpec::Mode41 { semi_major_axis_m: a, eccentricity: e, inclination_rad, raan_rad }
        | TargetSpec::Mode51 { semi_major_axis_m: a, eccentricity: e, inclination_rad, raan_rad } =>
        {
            let (radius_m, speed_m_s) = at_perigee(a, e);
            TargetSpec::EndoFive { radius_m, speed_m_s, inclination_rad, raan_rad }
        }
        TargetSpec::Elements(t) => {
            let inclination_rad = t.inclination_rad?;
            let (radius_m, speed_m_s) = match (t.radius_m, t.speed_m_s, t.semi_major_axis_m) {
                (Some(r), Some(v), _) => (r, v),
                (_, _, Some(a)) => at_perigee(a, t.eccentricity.unwrap_or(0.0)),
                _ => return None,
            };
            match t.raan_rad {
                Some(raan_rad) => {
                    TargetSpec::EndoFive { radius_m, speed_m_s, inclination_rad, raan_rad }
                }
                None => TargetSpec::EndoFour {
                    radius_m,
                    speed_m_s,
                    inclination_rad,
                    flight_path_angle_rad: t.flight_path_angle_rad.unwrap_or(0.0),
                },
            }
        }
    })
}

/// Stage `k` of the mission's vehicle as an endo phase template (module doc).
fn stage_phase(mission: &MissionConfig, k: usize) -> Result<StagePhase, SetupError> {
    let model = &mission.model;
    let stage = &model.stages()[k];
    let unsupported = |what: String| SetupError::EndoUnsupported {
        file: mission.file.clone(),
        what: format!("stage {k} ({}): {what}", stage.name()),
    };
    if !stage.boosters().is_empty() {
        return Err(unsupported("strap-on boosters in the linked guidance".into()));
    }
    if !stage.jettisons().is_empty() {
        return Err(unsupported("a timed jettison in the linked guidance".into()));
    }
    let mut liquid: Option<(Engine, u32)> = None;
    let mut solids = Vec::new();
    for g in stage.engines() {
        match &g.propulsion {
            Propulsion::Liquid(e) => match &liquid {
                None => liquid = Some((e.clone(), g.count)),
                Some(_) => {
                    return Err(unsupported("several liquid engine groups".into()));
                }
            },
            Propulsion::Solid(curve) => solids.push(SolidGroup {
                curve: curve.clone(),
                count: g.count,
                time_since_ignition_s: 0.0,
            }),
        }
    }
    if liquid.is_some() && !solids.is_empty() {
        return Err(unsupported("liquid engines and solid motors in one core".into()));
    }
    let aero = match stage.aero() {
        Some(a) => a.clone(),
        None => vacuum_aero()?,
    };
    let initial_mass_kg = model.ignition_mass_kg(k).unwrap_or(mission.initial_mass_kg);
    let (engine, engine_count, throttle, mdot, burn_time_s) = match liquid {
        Some((e, count)) => {
            let eta = e.nominal_throttle();
            let mdot = e.mass_flow_kg_s(eta) * f64::from(count);
            (e.clone(), count, eta, mdot, stage.propellant_mass_kg() / mdot)
        }
        None => {
            let burn = solids.iter().map(|g| g.curve.burn_time_s()).fold(0.0, f64::max);
            (no_liquid_engine(solids[0].curve.g0_m_s2())?, 0, 1.0, 0.0, burn)
        }
    };
    let accel = if k == 0 { mission.constraints.axial_accel_max_m_s2 } else { None };
    let c = &mission.constraints;
    let throttle_law = ThrottleLaw {
        prescribed: throttle,
        accel_limit_m_s2: accel,
        q_feedback: c
            .q_max_pa
            .map(|q_max_pa| QFeedback { q_max_pa, delta_s: c.throttle_feedback_delta_s }),
    };
    let params = PhaseParams {
        engine,
        engine_count,
        solids,
        aero,
        initial_mass_kg,
        burn_time_s: Some(burn_time_s),
        throttle,
        acceleration_limit_m_s2: accel,
    };
    Ok(StagePhase { params, burn_time_s, liquid_mass_flow_kg_s: mdot, throttle_law })
}

/// The aerodynamic data of a stage that has none: no force (the simulator's vacuum stage).
fn vacuum_aero() -> Result<AeroData, SetupError> {
    let none = || SetupError::Endo {
        file: std::path::PathBuf::new(),
        message: "vacuum aerodynamics".into(),
    };
    let drag = DragOnly::new(0.0).map_err(|_| none())?;
    AeroData::new(1.0, Aerodynamics::DragOnly(drag)).map_err(|_| none())
}

/// The liquid engine slot of a solids-only phase (burns nothing, `engine_count = 0`).
fn no_liquid_engine(g0_m_s2: f64) -> Result<Engine, SetupError> {
    Engine::new(EngineParams {
        vacuum_thrust_newton: 1.0,
        vacuum_isp_s: 1.0,
        nozzle_exit_area_m2: 0.0,
        throttle_min: 1.0,
        throttle_max: 1.0,
        g0_m_s2,
    })
    .map_err(|e| SetupError::Endo { file: std::path::PathBuf::new(), message: e.to_string() })
}
