//! # Mission → linked endo/exo guidance problem (report §10, §12)
//!
//! A mission whose atmospheric phase ends at a stage burnout before orbit
//! (`phases.endo_exo_switch: AtStageBurnout(stage: K)`, an `OnPad` start) is flown from lift-off
//! to orbit by two guidance phases of the one closed loop
//! ([`crate::guidance::linked::LinkedGuidance`]):
//! - **before the junction τ₁** (the burnout of stage K): every cycle solves the §10 linked
//!   problem from the current state, the endo part on [t, τ₁] in the launch plumbline frame
//!   with every stage still to burn up to K as a phase of the endo model ([`LinkedSetup::model`]:
//!   liquid engines at their prescribed throttle, solid motors along their thrust curves from
//!   their time since ignition), the exo part from τ₁ to insertion with the stages after K as
//!   burn arcs ([`LinkedSetup::exo_arcs`]: the burnt-out stage's mass dropped as the first arc's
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
//! The atmospheric part (launch frames, the atmosphere, the told wind, the |qα| limit, the target energy
//! of the cold start, the vertical rise) is built by the same code as an `EndoOnly` mission's
//! ([`super::endo`]) with stage 0 as the vehicle phase.
//!
//! ## What is supported
//! - **Junction** ([`Junction`]): `AtStageBurnout(stage: K)` with at least one stage after K
//!   (the configuration layer allows K = 0 … stages − 2); τ₁ is the instant stage K's burn
//!   ends in the guidance's model: liquid propellant / ṁ at the prescribed throttle, or the end
//!   of the longest thrust curve of a solid stage, re-predicted every cycle from the current
//!   state. `AtTime(time_since_launch_s: T)`: τ₁ = T s of mission time (the simulator's clock,
//!   0 at ignition on the pad), inside the burn of the stage K that the nominal timeline
//!   (stage burn times at the prescribed throttle, staging at burnout) has burning at T; K must
//!   burn liquid engines (the exo arcs are constant-thrust) and at least
//!   [`MIN_EXO_BURN_AFTER_TIME_JUNCTION_S`] of its burn must be left at T. The exo part then
//!   starts with the rest of stage K's burn, and the exo guidance takes over at T without a
//!   staging. `AtAltitude(altitude_m: h)`: τ₁ = the instant the guidance's own solution
//!   reaches h above R₀. The first cycle finds it, and the stage K burning then, on the
//!   endo-only optimum to orbit, then settles τ₁ on its own linked solution; every later cycle
//!   takes τ₁ where the previous solution reaches h (past its end: by its climb rate there).
//!   K must be able to hold a time junction (below) and have at least
//!   [`MIN_EXO_BURN_AFTER_TIME_JUNCTION_S`] of its burn left at τ₁; the exo part is then as for
//!   a time junction.
//! - **Start**: `OnPad(vertical_rise_s)` at a site and inclination with a launch azimuth
//!   (§3.2 eq. (1)).
//! - **Every stage** (one or more phases of the endo model): its core burns liquid engine
//!   groups (several groups with one throttle range and g₀ are summed into one equivalent
//!   engine, exactly) or solid motors only (any number of groups, each along its `ThrustCurve`,
//!   not throttleable); its strap-on booster groups, ground-lit or air-lit (`ignition_delay_s`),
//!   solid or liquid, dropped at burnout or at a time, and its timed jettisons cut the burn into
//!   consecutive endo phases at every ignition, stop, drop and release
//!   ([`super::stage_pieces`]); its aerodynamic table or none (no aerodynamic force, as in the
//!   simulator). `fixtures/missions/delta-iii.ron` flies six ground-lit and three air-lit
//!   boosters.
//! - **Stages after K** (the exo arcs, [`super::exo_vehicle_from`]): liquid engines, staging at
//!   burnout, and a free coast with a zero minimum between two of them (§7.8 eq. (36)).
//! - **Targets**: every target of the mission format whose radius (or semi-major axis), speed
//!   and inclination at insertion the cold start can state as an endo terminal set
//!   ([`endo_proxy_target`]): the §9 modes, `EndoFour` / `EndoFive` (as Mode 46 and general
//!   element targeting in the exo part, [`super::terminal_conditions`]), and `Elements` with an
//!   inclination and either a size or a radius and a speed.
//! - **Path limits**: the |qα| limit of §4.7 in the endo model through τ₁
//!   (`q_alpha_max_n_rad_m2`, or `q_alpha_max_with_winds_n_rad_m2` when a wind pair is flown);
//!   the q ≤ q_max throttle feedback of eqs. (49)–(52) in every stage's throttle law, and the
//!   eq. (42) axial-acceleration limit in stage 0's only. The simulator throttles liquid engines
//!   only: a solid motor follows its curve whatever the law says.
//! - **Winds**: a library pair, the guidance told its `guidance` profile (resampled every
//!   [`super::endo::GUIDANCE_WIND_STEP_M`]), the vehicle flying its `actual` one (§12); the linked
//!   phase does not correct the told profile by the sensed wind.
//! - **Models**: altitude over the sphere through the launch site, the mission's atmosphere
//!   (US-76 or the exponential one, [`super::endo::mission_atmosphere`]), inverse-square gravity
//!   in the guidance and the simulator alike.
//!
//! ## What is not supported (a [`SetupError`] or a run error says so)
//! - An `AtAltitude` junction that the optimum reaches in a stage that cannot hold it (solid
//!   motors, boosters or jettisons, the last stage); an `AtTime` junction in a solid stage or in the last
//!   [`MIN_EXO_BURN_AFTER_TIME_JUNCTION_S`] of a stage's nominal burn; an `AtStageBurnout`
//!   junction at the last stage.
//! - Initial states other than `OnPad`.
//! - In any stage: liquid engines and solid motors in one core (give the solids as a booster
//!   group), liquid core groups with different throttle ranges or g₀, an eq. (42)
//!   acceleration limit while boosters burn (the endo model throttles constant-thrust liquid
//!   engines only); an `AtTime` junction inside a stage with boosters or jettisons.
//! - After K: solid motors, timed staging (`staging: AtTime`), fixed coasts and free coasts
//!   with a minimum duration.
//! - `Elements` targets without an inclination, or without a size or a radius and speed.
//! - J2 gravity on a linked flight (`crate::run::fly` refuses the option: the guidance does not
//!   model it).
//!
//! ## Stated, not checked
//! - A coast after a stage up to K, and timed staging of a stage up to K, are not refused but
//!   not modelled either: the guidance assumes each stage burns to its model burnout and stage
//!   K + 1 ignites at τ₁.
//! - After τ₁ the exo part flies the exo model (vacuum thrust, no drag, linear gravity per burn,
//!   §7.3): where τ₁ still lies in the sensible atmosphere, that model error is what the closed
//!   loop corrects every cycle.

use ascent_endo::{EndoModel, ModelParams, PhaseParams, SolidGroup};
use ascent_exo::ArcSpec;
use ascent_models::aero::{AeroData, Aerodynamics, DragOnly};
use ascent_models::propulsion::{Engine, EngineParams, Propulsion};
use ascent_modes::EciAxes;

use super::endo::endo_setup_with;
use super::stage_pieces::{StageEvents, equivalent_engine};
use super::{ExoVehicle, FlownWind, SetupError, Terminal, exo_vehicle_from, terminal_conditions};
use crate::config::settings::SwitchDto;
use crate::config::{InitialState, MissionConfig, TargetSpec};
use crate::flight::{FlightPhase, GuidanceFailure, QFeedback, ThrottleLaw, VehicleStatus};
use crate::setup::EndoSetup;

/// Burn remainders below this are a burnt-out stage, s.
const MIN_REMAINING_S: f64 = 1e-3;

/// Least burn of the junction stage left after an `AtTime` junction in the nominal timeline, s
/// (the exo part needs a burn to steer; a dispersed flight keeps a margin).
pub const MIN_EXO_BURN_AFTER_TIME_JUNCTION_S: f64 = 5.0;

/// Where the junction τ₁ of a linked mission is (module doc, `phases.endo_exo_switch`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Junction {
    /// τ₁ = the burnout of stage K; the exo part starts with stage K + 1's ignition.
    AtStageBurnout,
    /// τ₁ = a fixed mission time inside the liquid burn of stage K; the exo part starts with
    /// the rest of that burn.
    AtTime {
        /// τ₁, s since ignition on the pad.
        time_s: f64,
    },
    /// τ₁ = the instant the trajectory reaches an altitude, predicted every cycle from the
    /// guidance's own optimum (module doc); inside the liquid burn of stage K, which the first
    /// cycle determines ([`LinkedSetup::resolve_altitude_junction`]).
    AtAltitude {
        /// Junction altitude above R₀, m.
        altitude_m: f64,
    },
}

impl Junction {
    /// "burnout of stage K", "t = T s in stage K's burn", "altitude h km above R₀ in stage K's
    /// burn" (summaries).
    pub fn describe(&self, stage: usize) -> String {
        match *self {
            Junction::AtStageBurnout => format!("burnout of stage {stage}"),
            Junction::AtTime { time_s } => format!("t = {time_s} s in stage {stage}'s burn"),
            Junction::AtAltitude { altitude_m } => {
                format!("altitude {} km above R₀ in stage {stage}'s burn", altitude_m / 1000.0)
            }
        }
    }
}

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
    /// Its strap-on boosters and timed jettisons (the cuts of its burn into endo phases,
    /// [`super::stage_pieces`]).
    pub events: StageEvents,
}

/// The endo model of one guidance cycle ([`LinkedSetup::model`]).
pub struct StageModel {
    /// The model from the current instant.
    pub model: EndoModel,
    /// Mission time at which the model's last stage burns out, s.
    pub burnout_s: f64,
    /// The mission stage each of the model's phases belongs to (a stage with boosters or
    /// jettisons is several phases).
    pub phase_stages: Vec<usize>,
}

/// Everything the linked guidance needs from a mission (module doc).
pub struct LinkedSetup {
    /// The atmospheric part: frames, atmosphere, winds, limits, the §5.4 guess, and the endo
    /// proxy of the target for the cold start.
    pub endo: EndoSetup,
    /// Every stage as an endo phase template.
    pub stages: Vec<StagePhase>,
    /// K: the stage that burns up to τ₁ (its burnout, or inside its burn for
    /// [`Junction::AtTime`]).
    pub junction_stage: usize,
    /// Where τ₁ is.
    pub junction: Junction,
    /// The insertion conditions in the plumbline frame (the linked problem's exo part).
    pub link_terminal: Terminal,
    /// The stages of the exo part (index 0 is stage [`LinkedSetup::exo_stage_offset`]).
    pub exo_vehicle: ExoVehicle,
    /// For an [`Junction::AtAltitude`] junction: the exo part starting inside each stage k
    /// (`None` where stage k cannot hold the junction: solid motors, boosters or jettisons, or
    /// stages after it the exo arcs cannot fly), until the first cycle resolves K.
    altitude_candidates: Vec<Option<ExoVehicle>>,
}

impl std::fmt::Debug for LinkedSetup {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinkedSetup")
            .field("endo", &self.endo)
            .field("junction_stage", &self.junction_stage)
            .field("junction", &self.junction)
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
    ) -> Result<StageModel, GuidanceFailure> {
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
        let mut phase_stages = Vec::with_capacity(last_stage + 1 - k);
        let mut end_s = t_s + remaining_s;
        let first = current.events.pieces(
            &current.params,
            elapsed_s,
            remaining_s,
            mass_kg,
            k == last_stage,
        )?;
        phase_stages.extend(std::iter::repeat_n(k, first.len()));
        phases.extend(first);
        for (j, stage) in self.stages.iter().enumerate().take(last_stage + 1).skip(k + 1) {
            let pieces = stage.events.pieces(
                &stage.params,
                0.0,
                stage.burn_time_s,
                stage.params.initial_mass_kg,
                j == last_stage,
            )?;
            end_s += stage.burn_time_s;
            phase_stages.extend(std::iter::repeat_n(j, pieces.len()));
            phases.extend(pieces);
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
        Ok(StageModel { model, burnout_s: end_s, phase_stages })
    }

    /// The mission stage that is index 0 of [`Self::exo_vehicle`]: K + 1 after a burnout
    /// junction, K after a time or altitude junction.
    pub fn exo_stage_offset(&self) -> usize {
        match self.junction {
            Junction::AtStageBurnout => self.junction_stage + 1,
            Junction::AtTime { .. } | Junction::AtAltitude { .. } => self.junction_stage,
        }
    }

    /// Whether the junction stage K is known: always, except for an altitude junction before
    /// the first cycle.
    pub fn junction_resolved(&self) -> bool {
        !matches!(self.junction, Junction::AtAltitude { .. }) || self.altitude_candidates.is_empty()
    }

    /// Fixes K = `stage` for an altitude junction (the stage the first cycle's optimum burns
    /// when it reaches the altitude).
    ///
    /// # Errors
    /// [`GuidanceFailure::UnsupportedState`] when that stage cannot hold the junction (module
    /// doc).
    pub fn resolve_altitude_junction(&mut self, stage: usize) -> Result<(), GuidanceFailure> {
        let Some(Some(exo)) = self.altitude_candidates.get(stage) else {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "stage reaching the junction altitude (it burns solid motors, has \
                           boosters or jettisons, is the last stage's burn, or its later stages \
                           need arcs the exo guidance lacks)",
                value: stage as f64,
            });
        };
        self.exo_vehicle = exo.clone();
        self.junction_stage = stage;
        self.altitude_candidates.clear();
        Ok(())
    }

    /// τ₁ of a cycle whose endo model predicts stage K's burnout at `burnout_s`, s.
    ///
    /// # Errors
    /// [`GuidanceFailure::UnsupportedState`] when stage K burns out before a time junction.
    /// For an altitude junction, `predicted_s` is this cycle's prediction of the instant the
    /// altitude is reached.
    pub fn junction_time_s(
        &self,
        burnout_s: f64,
        predicted_s: Option<f64>,
    ) -> Result<f64, GuidanceFailure> {
        let time_s = match self.junction {
            Junction::AtStageBurnout => return Ok(burnout_s),
            Junction::AtTime { time_s } => time_s,
            Junction::AtAltitude { altitude_m } => {
                predicted_s.ok_or(GuidanceFailure::UnsupportedState {
                    quantity: "altitude junction without a predicted crossing, m",
                    value: altitude_m,
                })?
            }
        };
        if burnout_s > time_s + MIN_REMAINING_S {
            Ok(time_s)
        } else {
            Err(GuidanceFailure::UnsupportedState {
                quantity: "predicted burnout of the junction stage before the junction, s",
                value: burnout_s,
            })
        }
    }

    /// The exo arcs after τ₁ (`tau1_s`) of a linked problem whose endo model is `model` and
    /// predicts stage K's burnout at `burnout_s`: after a burnout junction the stages after K,
    /// the mass the endo model carries at τ₁ above stage K + 1's ignition mass dropped before
    /// the first arc (stage K's dry mass); after a time junction the rest of stage K's burn,
    /// then the stages after it.
    pub fn exo_arcs(&self, model: &EndoModel, tau1_s: f64, burnout_s: f64) -> Vec<ArcSpec> {
        if let Junction::AtTime { .. } | Junction::AtAltitude { .. } = self.junction {
            return self.exo_vehicle.arcs_from(super::SequencePoint::Burning {
                stage: 0,
                remaining_s: (burnout_s - tau1_s).max(0.0),
            });
        }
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
    let n = mission.model.stages().len();
    let stages = (0..n).map(|k| stage_phase(mission, k)).collect::<Result<Vec<_>, _>>()?;
    let (junction_stage, junction) = match mission.phases.endo_exo_switch {
        SwitchDto::AtStageBurnout { stage } => {
            if stage + 1 >= n {
                return Err(unsupported(format!(
                    "a junction at the burnout of stage {stage} of a {n}-stage vehicle (a \
                     stage must follow it)"
                )));
            }
            (stage, Junction::AtStageBurnout)
        }
        SwitchDto::AtTime { time_since_launch_s } => (
            time_junction_stage(mission, &stages, time_since_launch_s)?,
            Junction::AtTime { time_s: time_since_launch_s },
        ),
        SwitchDto::AtAltitude { altitude_m } => (0, Junction::AtAltitude { altitude_m }),
        other => {
            return Err(unsupported(format!(
                "phases.endo_exo_switch = {other:?} (the linked guidance takes its junction at \
                 a stage burnout, AtStageBurnout(stage: n), at a time inside a liquid stage's \
                 burn, AtTime(time_since_launch_s: t), or at an altitude, \
                 AtAltitude(altitude_m: h))"
            )));
        }
    };
    let altitude_candidates = match junction {
        Junction::AtAltitude { altitude_m } => {
            let c: Vec<Option<ExoVehicle>> = (0..n)
                .map(|k| {
                    let holds = k + 1 < n
                        && stages[k].params.solids.is_empty()
                        && stages[k].events.is_empty();
                    holds.then(|| exo_vehicle_from(mission, k).ok()).flatten()
                })
                .collect();
            if c.iter().all(Option::is_none) {
                return Err(unsupported(format!(
                    "phases.endo_exo_switch = AtAltitude(altitude_m: {altitude_m}): no stage \
                     can hold the junction (a liquid stage without boosters or jettisons, not \
                     the last, whose later stages the exo arcs can fly)"
                )));
            }
            c
        }
        _ => Vec::new(),
    };
    let proxy = endo_proxy_target(&mission.target, &mission.earth.earth).ok_or_else(|| {
        SetupError::UnsupportedTarget {
            file: file.clone(),
            mode: mission.target.mode_name(),
            what: "the cold start needs a radius, a speed and an inclination at insertion".into(),
        }
    })?;
    let first = stages[0]
        .events
        .pieces(
            &stages[0].params,
            0.0,
            stages[0].burn_time_s,
            stages[0].params.initial_mass_kg,
            true,
        )
        .map_err(|e| unsupported(e.to_string()))?
        .swap_remove(0);
    let first = PhaseParams { burn_time_s: None, ..first };
    let endo = endo_setup_with(mission, wind, first, Some(proxy))?;
    let axes = EciAxes::from_dcm(&endo.dcm_p_eci.matrix()).map_err(|source| {
        SetupError::Target { file: file.clone(), mode: mission.target.mode_name(), source }
    })?;
    let link_terminal = terminal_conditions(mission, &axes, &endo.scales)?;
    let exo_vehicle = match junction {
        Junction::AtStageBurnout => exo_vehicle_from(mission, junction_stage + 1)?,
        Junction::AtTime { .. } => exo_vehicle_from(mission, junction_stage)?,
        // Until the first cycle resolves K: the first candidate.
        Junction::AtAltitude { .. } => altitude_candidates
            .iter()
            .flatten()
            .next()
            .cloned()
            .ok_or_else(|| unsupported("no stage can hold the altitude junction".into()))?,
    };
    Ok(LinkedSetup {
        endo,
        stages,
        junction_stage,
        junction,
        link_terminal,
        exo_vehicle,
        altitude_candidates,
    })
}

/// The stage burning at mission time `time_s` in the nominal timeline (stage 0 ignites at 0,
/// each stage burns its `burn_time_s` and the next ignites at its burnout), checked for a
/// time junction (module doc).
fn time_junction_stage(
    mission: &MissionConfig,
    stages: &[StagePhase],
    time_s: f64,
) -> Result<usize, SetupError> {
    let unsupported =
        |what: String| SetupError::EndoUnsupported { file: mission.file.clone(), what };
    let field = format!("phases.endo_exo_switch = AtTime(time_since_launch_s: {time_s})");
    let InitialState::OnPad { vertical_rise_s } = mission.initial_state else {
        return Err(unsupported(format!("{field} needs an OnPad start")));
    };
    if time_s <= vertical_rise_s + 1.0 {
        return Err(unsupported(format!(
            "{field}: the junction must come after the vertical rise of {vertical_rise_s} s \
             and at least one guidance cycle"
        )));
    }
    let mut burnout_s = 0.0;
    for (k, s) in stages.iter().enumerate() {
        burnout_s += s.burn_time_s;
        if time_s < burnout_s {
            if !s.params.solids.is_empty() {
                return Err(unsupported(format!(
                    "{field} falls in the burn of stage {k}, which burns solid motors (the exo \
                     arcs after τ₁ are constant-thrust: take the junction at its burnout)"
                )));
            }
            if !s.events.is_empty() {
                return Err(unsupported(format!(
                    "{field} falls in the burn of stage {k}, which has strap-on boosters or \
                     timed jettisons (the exo arcs after τ₁ carry neither: take the junction at \
                     its burnout)"
                )));
            }
            if burnout_s - time_s < MIN_EXO_BURN_AFTER_TIME_JUNCTION_S {
                return Err(unsupported(format!(
                    "{field} leaves {:.1} s of stage {k}'s nominal burn (ending at {burnout_s:.1} \
                     s) to the exo part; at least {MIN_EXO_BURN_AFTER_TIME_JUNCTION_S} s, or \
                     AtStageBurnout(stage: {k})",
                    burnout_s - time_s
                )));
            }
            return Ok(k);
        }
    }
    Err(unsupported(format!(
        "{field} is after the nominal burnout of the last stage at {burnout_s:.1} s"
    )))
}

/// The insertion conditions of a mission in ECI, non-dimensional: those of the exo guidance
/// after the junction (the simulator's frame,
/// [`crate::guidance::linked::LinkedGuidance::new`]).
///
/// # Errors
/// [`SetupError::Target`] for target conditions the modes crate rejects.
pub fn eci_terminal(mission: &MissionConfig) -> Result<Terminal, SetupError> {
    terminal_conditions(mission, &EciAxes::identity(), &mission.earth.earth.scales())
}

/// The insertion target as an endo terminal set for the cold start (module doc): the target's
/// radius, speed, inclination and (where it has one) node; an orbit given by its elements is
/// entered at perigee, horizontally (μ of `earth`). `None` for an element set without a size
/// or inclination.
pub fn endo_proxy_target(target: &TargetSpec, earth: &ascent_frames::Earth) -> Option<TargetSpec> {
    let mu = earth.mu_m3_s2;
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
    let events = StageEvents::of(stage).map_err(|e| unsupported(e.to_string()))?;
    let mut liquids: Vec<(Engine, u32)> = Vec::new();
    let mut solids = Vec::new();
    for g in stage.engines() {
        match &g.propulsion {
            Propulsion::Liquid(e) => liquids.push((e.clone(), g.count)),
            Propulsion::Solid(curve) => solids.push(SolidGroup {
                curve: curve.clone(),
                count: g.count,
                time_since_ignition_s: 0.0,
            }),
        }
    }
    if !liquids.is_empty() && !solids.is_empty() {
        return Err(unsupported(
            "liquid engines and solid motors in one core (give the solids as a booster group)"
                .into(),
        ));
    }
    let liquid = match liquids.as_slice() {
        [] => None,
        [one] => Some(one.clone()),
        several => Some((
            equivalent_engine(several).map_err(|e| unsupported(e.to_string()))?.ok_or_else(
                || {
                    unsupported(
                        "liquid engine groups with different throttle ranges or g0 in one core"
                            .into(),
                    )
                },
            )?,
            1,
        )),
    };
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
    let stage_phase =
        StagePhase { params, burn_time_s, liquid_mass_flow_kg_s: mdot, throttle_law, events };
    // Every piece of the full burn must be a phase the endo crate accepts (e.g. no eq. (42)
    // acceleration limit while boosters burn).
    let pieces = stage_phase
        .events
        .pieces(&stage_phase.params, 0.0, burn_time_s, initial_mass_kg, false)
        .map_err(|e| unsupported(e.to_string()))?;
    for p in pieces {
        ascent_endo::Phase::new(p).map_err(|e| unsupported(e.to_string()))?;
    }
    Ok(stage_phase)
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
