//! The linked branch of [`super::fly`]: the closed-loop flight of a mission from lift-off to
//! orbit through staging (report §10, §12): the vertical rise, the linked guidance to the
//! junction τ₁ ([`crate::guidance::LinkedGuidance`]), staging, the exo guidance to insertion;
//! 100 Hz RK4 through US-76 with the vehicle's aerodynamics and, optionally, the `actual`
//! profile of a wind pair whose `guidance` profile the guidance is told. Altitude over the
//! launch-site sphere and inverse-square gravity, as the guidance models them
//! ([`crate::setup::linked`]). [`linked_cycle_state`] flies the same flight up to one guidance
//! cycle and stops before it.

use std::time::Instant;

use super::RunError;
use super::flown::FlownDispersions;
use super::fly::{FlyOptions, FlyReport, LinkedPhases, PathLimits, sim_options};
use super::fly_endo::{endo_environment, endo_flight_spec, resolve_wind};
use crate::config::MissionConfig;
use crate::flight::{
    Command, FlightEvent, Guidance, GuidanceFailure, NavState, SimTime, VehicleStatus, simulate,
};
use crate::guidance::linked::{LinkedGuidance, LinkedGuidanceOptions};
use crate::setup::{FlownWind, linked, linked_setup};

/// A linked flight as flown by [`run_linked`]: the simulator's result, the guidance after
/// it, and what the report needs of the setup.
pub(super) struct LinkedRun {
    pub result: crate::flight::FlightResult,
    pub guidance: LinkedGuidance,
    pub limits: PathLimits,
    pub n_stages: usize,
    pub junction_stage: usize,
    /// How τ₁ is defined ([`crate::setup::linked::Junction::describe`]).
    pub junction_kind: String,
    pub perfect_wind_knowledge: bool,
    pub wind_pair: Option<usize>,
}

/// Flies a linked mission in closed loop (module doc) to insertion, or only to `stop_s`
/// seconds after lift-off when given (the plan stops after the first linked cycle). The
/// simulator flies the vehicle, aerodynamics and atmosphere of `flown`; the guidance is set up
/// from the mission's nominal models only (§12).
///
/// # Errors
/// As [`super::fly`].
pub(super) fn run_linked(
    mission: &MissionConfig,
    options: &FlyOptions,
    wind: Option<FlownWind>,
    stop_s: Option<f64>,
    flown: &FlownDispersions,
) -> Result<LinkedRun, RunError> {
    run_linked_probe(mission, options, wind, stop_s, flown, None).map(|(run, _)| run)
}

/// The inputs of the guidance call a probe stopped at: (t_s, nav, status).
type Seen = (f64, NavState, VehicleStatus);

/// [`run_linked`], or with `stop_before_cycle_s` the flight up to its first guidance call at
/// or after that instant, which the guidance does not see ([`linked_cycle_state`]).
fn run_linked_probe(
    mission: &MissionConfig,
    options: &FlyOptions,
    wind: Option<FlownWind>,
    stop_s: Option<f64>,
    flown: &FlownDispersions,
    stop_before_cycle_s: Option<f64>,
) -> Result<(LinkedRun, Option<Seen>), RunError> {
    options.validate()?;
    let wind_pair = wind.as_ref().map(|w| w.index);
    let perfect_wind_knowledge = wind.as_ref().is_some_and(|w| w.pair.guidance == w.pair.actual);
    let setup = linked_setup(mission, wind)?;
    let eci_terminal = linked::eci_terminal(mission)?;
    let file = mission.file.clone();
    let mut environment = endo_environment(&setup.endo, mission, options)?;
    flown.apply_to(&mut environment, setup.endo.atmosphere.clone())?;
    let (mut sim, period_s) = sim_options(mission, options, SimTime::ZERO)?;
    sim.hold_down = true;
    if let Some(stop) = stop_s.and_then(SimTime::from_seconds) {
        sim.time_limit = sim.time_limit.min(stop.max(SimTime::from_ticks(1)));
    }
    if let Some(c) = stop_before_cycle_s {
        let stop = SimTime::from_seconds_saturating(c).saturating_add(sim.guidance_period);
        sim.time_limit = sim.time_limit.min(stop);
    }
    let limits = PathLimits {
        q_alpha_max_pa_rad: setup.endo.q_alpha_limit_pa_rad,
        q_max_pa: setup.endo.throttle_law.q_feedback.map(|q| q.q_max_pa),
        accel_max_m_s2: setup.endo.throttle_law.accel_limit_m_s2,
    };
    let spec = endo_flight_spec(flown.vehicle(&mission.model), &environment, &setup.endo, sim);
    let mut guidance_options = LinkedGuidanceOptions::standard();
    guidance_options.attitude = options.endo_attitude;
    guidance_options.exo.period_s = period_s;
    guidance_options.exo.sensed_cutoff = options.exo_sensed_cutoff;
    guidance_options.exo.terminal_steering = options.exo_terminal_steering;
    guidance_options.exo.injected_faults = options.injected_faults;
    guidance_options.injected_faults = options.injected_faults;
    if let Some(hold_s) = options.terminal_hold_s {
        guidance_options.exo.terminal_hold_s = hold_s;
    }
    if let Some(n) = options.endo_nodes {
        guidance_options.endo_intervals = n;
    }
    if let Some(epsilon) = mission.phases.link_relaxation {
        // The report's plain relaxation of §10 eq. (1) with the mission's ε.
        guidance_options.link.relaxation = epsilon;
        guidance_options.link.anderson_depth = 0;
    }
    let n_stages = setup.stages.len();
    let mut guidance = LinkedGuidance::new(setup, eci_terminal, guidance_options);
    let (result, seen) = match stop_before_cycle_s {
        None => {
            let mut progress = super::progress::Progress::new(
                &mut guidance,
                &mission.name,
                options.progress,
                mission.earth.earth.equatorial_radius_m,
            );
            (simulate(&spec, &mut progress), None)
        }
        Some(cycle_s) => {
            let mut probe = StopAt { inner: &mut guidance, cycle_s, seen: None };
            let result = simulate(&spec, &mut probe);
            (result, probe.seen)
        }
    };
    let result = result.map_err(|source| RunError::Flight { file: file.clone(), source })?;
    // After the flight: an altitude junction's K is known once its first cycle has run.
    let junction_stage = guidance.setup().junction_stage;
    let junction_kind = guidance.setup().junction.describe(junction_stage);
    let run = LinkedRun {
        result,
        guidance,
        limits,
        n_stages,
        junction_stage,
        junction_kind,
        perfect_wind_knowledge,
        wind_pair,
    };
    Ok((run, seen))
}

/// The closed loop of a linked mission just before one of its guidance cycles
/// ([`linked_cycle_state`]): the guidance after every cycle before [`LinkedCycleState::t_s`]
/// and the inputs the simulator hands the cycle at that instant, so that the one cycle can be
/// run (and timed) on its own: `guidance.update(t_s, &nav, &status)` is the flight's cycle.
#[derive(Debug)]
pub struct LinkedCycleState {
    /// The guidance as it stands before the cycle (its last linked solution is the previous
    /// cycle's; none before the first cycle).
    pub guidance: LinkedGuidance,
    /// Instant of the cycle, s since lift-off.
    pub t_s: f64,
    /// The navigation state of the cycle.
    pub nav: NavState,
    /// The vehicle's discrete state at the cycle.
    pub status: VehicleStatus,
}

/// Flies a linked mission in closed loop as [`super::fly`] does (the wind pair of `options`
/// resolved as there, no dispersions) up to its first guidance call at or after `cycle_s` (s
/// since lift-off) and stops there, before the guidance sees that call
/// ([`LinkedCycleState`]). The simulator flies at most one guidance period past `cycle_s`;
/// calls from the stop on are answered with a failure, so the guidance is left as it was
/// before the call.
///
/// # Errors
/// As [`super::fly`]; [`RunError::InvalidOption`] when `cycle_s` is not finite and > 0 or the
/// flight ends before a guidance call at or after `cycle_s`.
pub fn linked_cycle_state(
    mission: &MissionConfig,
    options: &FlyOptions,
    cycle_s: f64,
) -> Result<LinkedCycleState, RunError> {
    let invalid = || RunError::InvalidOption {
        quantity: "cycle instant of linked_cycle_state, s",
        value: cycle_s,
        allowed: "finite, > 0, a guidance call before the flight ends",
    };
    if !(cycle_s.is_finite() && cycle_s > 0.0) {
        return Err(invalid());
    }
    let wind = resolve_wind(mission, options)?;
    let (run, seen) =
        run_linked_probe(mission, options, wind, None, &FlownDispersions::NOMINAL, Some(cycle_s))?;
    let (t_s, nav, status) = seen.ok_or_else(invalid)?;
    Ok(LinkedCycleState { guidance: run.guidance, t_s, nav, status })
}

/// The guidance wrapper of [`linked_cycle_state`]: passes every call before `cycle_s` on, keeps
/// the inputs of the first call at or after it and answers that call and every later one with a
/// failure, without passing them on.
struct StopAt<'a> {
    inner: &'a mut LinkedGuidance,
    cycle_s: f64,
    seen: Option<Seen>,
}

impl Guidance for StopAt<'_> {
    fn update(
        &mut self,
        t_s: f64,
        nav: &NavState,
        status: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        if self.seen.is_none() && t_s < self.cycle_s {
            return self.inner.update(t_s, nav, status);
        }
        if self.seen.is_none() {
            self.seen = Some((t_s, *nav, status.clone()));
        }
        Err(GuidanceFailure::UnsupportedState {
            quantity: "a guidance call after the stop of linked_cycle_state at t_s",
            value: t_s,
        })
    }

    fn on_event(&mut self, event: &FlightEvent) {
        if self.seen.is_none() {
            self.inner.on_event(event);
        }
    }
}

/// The closed-loop flight of a linked mission with the wind pair given directly (`None`:
/// calm), the linked branch of [`super::fly_with_wind`] (module doc).
///
/// # Errors
/// As [`super::fly`].
pub(super) fn fly_linked(
    mission: &MissionConfig,
    options: &FlyOptions,
    wind: Option<FlownWind>,
    flown: &FlownDispersions,
) -> Result<FlyReport, RunError> {
    let wall = Instant::now();
    let LinkedRun {
        result,
        guidance,
        limits,
        n_stages,
        junction_stage,
        junction_kind,
        perfect_wind_knowledge,
        wind_pair,
    } = run_linked(mission, options, wind, None, flown)?;
    let atmospheric = guidance.atmospheric_cycles();
    let handover = guidance.handover();
    let linked = LinkedPhases {
        junction_stage,
        junction_kind,
        junction_time_s: guidance.last_linked_solution().map_or(f64::NAN, |s| s.junction_time_s),
        handover_s: handover.map(|h| h.t_s),
        handover_attitude_jump_rad: handover.map_or(f64::NAN, |h| h.attitude_jump_rad),
        handover_plan_continuity_rad: handover.map_or(f64::NAN, |h| h.plan_continuity_rad),
        atmospheric_cycles: atmospheric.len(),
        atmospheric_failures: atmospheric
            .iter()
            .filter(|c| c.kind == ascent_link::CycleKind::Failed)
            .count(),
        first_linked_final_mass_kg: guidance.first_linked_final_mass_kg(),
    };
    let mut report = FlyReport::from_flight(
        mission,
        result,
        guidance.cycles(),
        guidance.stats(),
        &vec![false; n_stages],
        wall,
    );
    report.limits = limits;
    report.wind_pair = wind_pair;
    report.perfect_wind_knowledge = perfect_wind_knowledge;
    report.atmospheric = true;
    report.linked = Some(linked);
    Ok(report.with_verdict(mission))
}
