//! The closed-loop flight of an exo-atmospheric mission ([`FlyReport`], report §11), the exo
//! branch of [`super::fly`]; the report, options and flown arcs every mission kind shares.

use std::path::PathBuf;
use std::time::Instant;

use ascent_exo::ArcKind;

use super::RunError;
use super::insertion::{Insertion, InsertionErrors, insertion_errors};
use super::plan::launch_frames;
use crate::config::MissionConfig;
use crate::flight::{
    Environment, EventKind, FinalState, FlightCounters, FlightEvent, FlightOutcome, FlightPeaks,
    FlightSpec, InitialState, SimOptions, SimTime, Trajectory, simulate,
};
use crate::guidance::{CycleKind, CycleRecord, ExoGuidance, ExoGuidanceOptions, GuidanceStats};
use crate::setup::{CoastAfter, exo_setup};

/// Consecutive failed guidance cycles after which a flight ends as guidance lost (10 s at the
/// 1 Hz rate): long enough to ride out a transient (the V&V flights have none), short enough
/// that a guidance which cannot converge at all is reported in seconds, not after a minute of
/// flying the last good command.
pub const DEFAULT_MAX_CONSECUTIVE_FAILURES: u32 = 10;

/// Wall-clock limit of one flight in the `ascent` CLI, s: about ten times the slowest shipped
/// mission's flight (0.1–2 s), so that no input keeps the tool busy for minutes.
pub const DEFAULT_CLI_MAX_WALL_S: f64 = 25.0;

/// Options of [`super::fly`] beyond the mission file.
#[derive(Debug, Clone, PartialEq)]
pub struct FlyOptions {
    /// Fly (not guide) with the J2 zonal term of the mission Earth (EGM96 J2 on WGS-84,
    /// pole = ECI Z) on top of the inverse-square field, as the mission's `earth.j2_gravity`
    /// does. The report's closed loop uses inverse-square gravity (§11); the guidance always
    /// models the central field, so J2 is a perturbation it is not told of.
    pub j2: bool,
    /// Terminal hold of the guidance, s ([`crate::guidance`] module doc; `None`: the
    /// guidance's default, exo [`crate::guidance::DEFAULT_TERMINAL_HOLD_S`] or endo
    /// [`crate::guidance::DEFAULT_ENDO_TERMINAL_HOLD_S`]).
    /// ```text
    /// finite, >= 0 if given
    /// ```
    pub terminal_hold_s: Option<f64>,
    /// Endo missions: fly wind pair N of the wind library (the guidance is told the pair's
    /// smoothed `guidance` profile, the vehicle flies its `actual` profile, §6.3), overriding
    /// the mission's `winds` (`None`: the mission's `winds`).
    pub wind_pair: Option<usize>,
    /// The wind library of `wind_pair` (`None`: the library the mission's `winds` names).
    pub wind_library: Option<PathBuf>,
    /// Endo missions with a wind pair: the vehicle flies the pair's smoothed `guidance` profile,
    /// the one the guidance is told ("perfect wind information", the setting of the report's
    /// Table 3, §6.3), instead of its raw `actual` profile.
    pub perfect_wind_knowledge: bool,
    /// Endo missions: the attitude command law ([`crate::guidance::AttitudeLaw`]).
    pub endo_attitude: crate::guidance::AttitudeLaw,
    /// Endo missions with winds: correct the told wind with the sensed one every cycle
    /// ([`crate::guidance::EndoGuidanceOptions::wind_estimate`]; default on).
    pub endo_wind_estimate: bool,
    /// Exo guidance (exo missions, and the exo phase of linked ones): re-predict the cut-off
    /// in the terminal hold from the sensed thrust acceleration
    /// ([`crate::guidance::ExoGuidanceOptions::sensed_cutoff`]; default on).
    pub exo_sensed_cutoff: bool,
    /// Exo guidance: correct the held steering in the terminal hold for the sensed thrust
    /// ([`crate::guidance::ExoGuidanceOptions::terminal_steering`]; default on).
    pub exo_terminal_steering: bool,
    /// Guidance faults injected into every phase's solve cycles (tests of the failure
    /// handling, [`ascent_link::InjectedFaults`]; `None`: none).
    pub injected_faults: Option<ascent_link::InjectedFaults>,
    /// Endo missions: mesh intervals of the closed-loop solves (`None`: the mission's
    /// `guidance.nodes`).
    /// ```text
    /// >= 2 if given
    /// ```
    pub endo_nodes: Option<usize>,
    /// End the flight ([`crate::flight::FlightOutcome::GuidanceLost`]) after more than this many
    /// consecutive failed guidance cycles (`None`: fly on the last good command to the end). One
    /// rule for every mission kind; default [`DEFAULT_MAX_CONSECUTIVE_FAILURES`].
    pub max_consecutive_failures: Option<u32>,
    /// Print a progress line on stderr for a flight that runs longer than
    /// 2 s of wall time, then every 2 s (the CLI; off for library callers).
    pub progress: bool,
    /// Stop a flight that takes more than this wall-clock time, s (`None`: never; the CLI's
    /// default is [`DEFAULT_CLI_MAX_WALL_S`]). The stopped flight has no result.
    /// ```text
    /// finite, > 0 if given
    /// ```
    pub max_wall_s: Option<f64>,
    /// Trajectory sample period, s (events are sampled too).
    /// ```text
    /// finite, > 0
    /// ```
    pub sample_period_s: f64,
    /// Longest simulated flight after the initial state, s.
    /// ```text
    /// finite, > 0
    /// ```
    pub max_flight_s: f64,
}

impl FlyOptions {
    /// Inverse-square gravity, the guidance's default terminal hold, the mission's winds, the
    /// endo guidance's default attitude law ([`crate::guidance::DEFAULT_ENDO_ATTITUDE`]),
    /// [`DEFAULT_MAX_CONSECUTIVE_FAILURES`], no progress lines, 1 s samples, 3600 s limit.
    pub fn standard() -> Self {
        Self {
            j2: false,
            terminal_hold_s: None,
            wind_pair: None,
            wind_library: None,
            perfect_wind_knowledge: false,
            endo_attitude: crate::guidance::DEFAULT_ENDO_ATTITUDE,
            endo_wind_estimate: true,
            exo_sensed_cutoff: true,
            exo_terminal_steering: true,
            injected_faults: None,
            max_consecutive_failures: Some(DEFAULT_MAX_CONSECUTIVE_FAILURES),
            progress: false,
            max_wall_s: None,
            endo_nodes: None,
            sample_period_s: 1.0,
            max_flight_s: 3600.0,
        }
    }

    pub(super) fn validate(&self) -> Result<(), RunError> {
        let bad =
            |quantity, value, allowed| Err(RunError::InvalidOption { quantity, value, allowed });
        if let Some(h) = self.terminal_hold_s
            && !(h.is_finite() && h >= 0.0)
        {
            return bad("terminal_hold_s", h, "finite, >= 0");
        }
        if let Some(n) = self.endo_nodes
            && n < 2
        {
            return bad("endo_nodes", n as f64, ">= 2");
        }
        if !(self.sample_period_s.is_finite() && self.sample_period_s > 0.0) {
            return bad("sample_period_s", self.sample_period_s, "finite, > 0");
        }
        if let Some(w) = self.max_wall_s
            && !(w.is_finite() && w > 0.0)
        {
            return bad("max_wall_s", w, "finite, > 0");
        }
        if !(self.max_flight_s.is_finite() && self.max_flight_s > 0.0) {
            return bad("max_flight_s", self.max_flight_s, "finite, > 0");
        }
        Ok(())
    }
}

/// One arc actually flown (from the simulator's events).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FlownArc {
    /// Burn or coast.
    pub kind: ArcKind,
    /// Burning stage (`None` for coasts).
    pub stage: Option<usize>,
    /// Start, s since lift-off.
    pub start_time_s: f64,
    /// Duration, s.
    pub duration_s: f64,
}

/// The path limits of an endo flight (SI), for comparing with [`FlyReport::peaks`].
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PathLimits {
    /// |qα| limit the guidance used, Pa·rad (without or with wind, §6.2 eq. (16), §6.3 eq. (19)).
    pub q_alpha_max_pa_rad: Option<f64>,
    /// q limit of the throttle feedback, Pa (§6.3 eq. (18)).
    pub q_max_pa: Option<f64>,
    /// Thrust-acceleration limit, m/s² (§6.2 eq. (17)).
    pub accel_max_m_s2: Option<f64>,
}

/// The closed-loop flight of a mission.
#[derive(Debug, Clone)]
pub struct FlyReport {
    /// Mission name.
    pub mission_name: String,
    /// Mission file.
    pub mission_file: PathBuf,
    /// The mission Earth (altitudes above R₀, geodetic heights and elements use it).
    pub earth: ascent_frames::Earth,
    /// Target description.
    pub target_mode: &'static str,
    /// Why the flight ended.
    pub outcome: FlightOutcome,
    /// The guidance cut the last stage off (orbit insertion).
    pub inserted: bool,
    /// Inserted, the last guidance cycle that solved (before the terminal hold) converged, and
    /// the flight passed the physics checks ([`Self::verdict`]).
    pub converged: bool,
    /// Final state (insertion state if inserted).
    pub final_state: FinalState,
    /// Insertion state and orbit (of the final state).
    pub insertion: Insertion,
    /// Insertion errors against the target.
    pub insertion_error: InsertionErrors,
    /// Mass at insertion, kg.
    pub final_mass_kg: f64,
    /// Arcs flown, in order.
    pub arcs: Vec<FlownArc>,
    /// Guidance counters.
    pub guidance: GuidanceStats,
    /// Every guidance cycle.
    pub cycles: Vec<CycleRecord>,
    /// Simulator counters.
    pub counters: FlightCounters,
    /// Simulator events.
    pub events: Vec<FlightEvent>,
    /// Peak loads along the flight (q, |qα|, axial acceleration; evaluated at every step).
    pub peaks: FlightPeaks,
    /// The path limits the flight was guided to (endo missions; `None` fields: not enforced).
    pub limits: PathLimits,
    /// The wind pair flown (endo missions; `None`: calm).
    pub wind_pair: Option<usize>,
    /// With a wind pair: the vehicle flew the profile the guidance was told (perfect wind
    /// knowledge, §6.3), not the pair's raw one.
    pub perfect_wind_knowledge: bool,
    /// With a wind pair: the guidance corrected the told wind with the sensed one
    /// ([`FlyOptions::endo_wind_estimate`]).
    pub wind_estimate: bool,
    /// An atmospheric (endo) flight: the table has the α, q, qα, axial-acceleration columns and
    /// `--out` writes the Figs. 7–13 set.
    pub atmospheric: bool,
    /// Recorded trajectory.
    pub trajectory: Trajectory,
    /// Wall-clock time of the whole flight, s.
    pub wall_time_s: f64,
    /// The physics checks of the flight: inserted, final mass at least the empty stack, above the
    /// surface, the target reached within [`crate::feasibility::InsertionTolerance::standard`]
    /// ([`crate::feasibility`]).
    pub verdict: crate::feasibility::Verdict,
    /// The phases of a linked mission (`None` for an exo-only or endo-only one).
    pub linked: Option<LinkedPhases>,
    /// Every failed guidance cycle with its reason, in time order (the vehicle flew the last
    /// good command through each).
    pub failures: Vec<crate::flight::FailureRecord>,
}

/// The two guidance phases of a linked flight (report §10, §12).
#[derive(Debug, Clone, PartialEq)]
pub struct LinkedPhases {
    /// K: τ₁ is the burnout of stage K, or inside its burn (time and altitude junctions).
    pub junction_stage: usize,
    /// How τ₁ is defined ([`crate::setup::linked::Junction::describe`]).
    pub junction_kind: String,
    /// The junction τ₁ of the last linked solution, s since lift-off.
    pub junction_time_s: f64,
    /// First cycle of the exo phase, s since lift-off (`None`: never reached).
    pub handover_s: Option<f64>,
    /// Angle between the last atmospheric command and the first exo command at the hand-over,
    /// rad (NaN when either has no direction then).
    pub handover_attitude_jump_rad: f64,
    /// Angle between the first exo command and the direction the last linked solution planned
    /// for that instant, rad ([`crate::guidance::linked::Handover::plan_continuity_rad`]).
    pub handover_plan_continuity_rad: f64,
    /// Guidance cycles of the atmospheric (linked) phase.
    pub atmospheric_cycles: usize,
    /// Failed cycles of the atmospheric phase.
    pub atmospheric_failures: usize,
    /// Final mass of the first linked solution (the open-loop optimum from the state after
    /// the vertical rise), kg.
    pub first_linked_final_mass_kg: Option<f64>,
}

impl LinkedPhases {
    /// The `--json` form, with the exo phase's cycles taken from the flight's totals `all`.
    pub fn summary(&self, all: &GuidanceStats) -> crate::output::PhasesSummary {
        let finite = |x: f64| x.is_finite().then_some(x);
        crate::output::PhasesSummary {
            junction_stage: self.junction_stage,
            junction_kind: self.junction_kind.clone(),
            junction_time_s: self.junction_time_s,
            junction_state: None,
            junction_mass_kg: None,
            link_iterations: None,
            endo_intervals: None,
            atmospheric_cycles: Some(self.atmospheric_cycles),
            atmospheric_failed_cycles: Some(self.atmospheric_failures),
            exo_cycles: Some(all.n_cycles.saturating_sub(self.atmospheric_cycles)),
            exo_failed_cycles: Some(all.n_failures.saturating_sub(self.atmospheric_failures)),
            handover_t_s: self.handover_s,
            handover_plan_continuity_deg: finite(self.handover_plan_continuity_rad.to_degrees()),
            handover_attitude_jump_deg: finite(self.handover_attitude_jump_rad.to_degrees()),
            first_linked_final_mass_kg: self.first_linked_final_mass_kg,
        }
    }
}

impl FlyReport {
    /// The report of a finished flight: outcome, insertion state and errors, final mass, the
    /// arcs flown (`has_coast`: per stage, whether a free coast follows it), the guidance's
    /// cycles and counters, the simulator's records; the exo defaults for the rest (no path
    /// limits, calm, vacuum, no linked phases), which the atmospheric callers set. The verdict
    /// is left unchecked ([`Self::with_verdict`]).
    pub(super) fn from_flight(
        mission: &MissionConfig,
        result: crate::flight::FlightResult,
        cycles: Vec<CycleRecord>,
        guidance: GuidanceStats,
        has_coast: &[bool],
        wall: Instant,
    ) -> Self {
        let inserted = result.outcome == FlightOutcome::Inserted;
        let last_solve_ok = last_solve_converged(&cycles);
        let fs = result.final_state;
        let insertion = Insertion::from_state(fs.r_eci_m, fs.v_eci_m_s, &mission.earth.earth);
        Self {
            mission_name: mission.name.clone(),
            mission_file: mission.file.clone(),
            earth: mission.earth.earth,
            target_mode: mission.target.mode_name(),
            outcome: result.outcome,
            inserted,
            converged: inserted && last_solve_ok,
            final_state: fs,
            insertion_error: insertion_errors(&mission.target, &insertion, &mission.earth.earth),
            insertion,
            final_mass_kg: fs.mass_kg,
            arcs: flown_arcs(&result.events, has_coast),
            guidance,
            cycles,
            counters: result.counters,
            events: result.events,
            peaks: result.peaks,
            limits: PathLimits::default(),
            wind_pair: None,
            perfect_wind_knowledge: false,
            wind_estimate: false,
            atmospheric: false,
            trajectory: result.trajectory,
            wall_time_s: wall.elapsed().as_secs_f64(),
            verdict: crate::feasibility::Verdict::unchecked(),
            linked: None,
            failures: result.failures,
        }
    }

    /// Computes [`Self::verdict`] (the constructors call it once the report is complete).
    pub(super) fn with_verdict(mut self, mission: &MissionConfig) -> Self {
        use crate::feasibility::{
            InsertionTolerance, ResultFacts, Violation, check_result, lowest_altitude,
        };
        let lowest = lowest_altitude(
            self.trajectory.samples.iter().map(|s| (s.t_s, s.r_eci_m)),
            &mission.earth.earth,
        );
        let facts = ResultFacts {
            stage_index: self.final_state.stage_index,
            final_mass_kg: self.final_mass_kg,
            lowest_altitude: lowest,
            insertion_error: self.inserted.then_some(&self.insertion_error),
        };
        let mut v = check_result(mission, &facts, &InsertionTolerance::standard());
        if !self.inserted {
            let mut why = self.outcome.to_string();
            if let Some(dv) = self.insertion_error.dv_m_s.filter(|dv| *dv < 0.0) {
                why = format!(
                    "{why}, {:.0} m/s short of the target speed (V = {:.0} m/s)",
                    -dv, self.insertion.speed_m_s
                );
            }
            v.violations.insert(0, Violation::NotInserted { why, t_s: self.final_state.t_s });
        }
        self.converged &= v.feasible();
        self.verdict = v;
        self
    }
}

/// The simulated vacuum environment of a mission: the mission Earth (rotation, ellipsoid) and
/// its central field, or its J2 field when the mission's `earth.j2_gravity` or
/// [`FlyOptions::j2`] asks for it.
///
/// # Errors
/// [`RunError::InvalidOption`] when the Earth's constants make no gravity field (a validated
/// mission never does).
pub(super) fn mission_environment(
    mission: &MissionConfig,
    options: &FlyOptions,
) -> Result<Environment, RunError> {
    let earth = &mission.earth.earth;
    let j2 = options.j2 || mission.earth.j2_gravity;
    Environment::on(earth, j2).map_err(|_| RunError::InvalidOption {
        quantity: "the mission Earth's gravity (mu_m3_s2, j2, equatorial_radius_m)",
        value: earth.j2,
        allowed: "the ranges of docs/mission-format.md",
    })
}

/// The closed-loop flight of an exo-atmospheric mission (module doc of [`crate::run`]).
///
/// # Errors
/// [`RunError::Setup`] for a mission the exo guidance cannot fly, [`RunError::Flight`] when the
/// simulation cannot start (including a failed first guidance cycle) or diverges,
/// [`RunError::InvalidOption`] for bad options.
pub(super) fn fly_exo(
    mission: &MissionConfig,
    options: &FlyOptions,
) -> Result<FlyReport, RunError> {
    options.validate()?;
    let wall = Instant::now();
    let setup = exo_setup(mission)?;
    let file = mission.file.clone();
    let flight_err = |source| RunError::Flight { file: file.clone(), source };
    let environment = mission_environment(mission, options)?;
    let start = SimTime::from_seconds(setup.start_time_s).unwrap_or(SimTime::ZERO);
    let (sim, period_s) = sim_options(mission, options, start)?;
    let spec = FlightSpec {
        vehicle: &mission.model,
        environment: &environment,
        initial: InitialState {
            time: start,
            r_eci_m: setup.r_eci_m,
            v_eci_m_s: setup.v_eci_m_s,
            stage_index: 0,
        },
        options: sim,
        frames: launch_frames(mission),
        initial_command: None,
    };
    let guidance_options = ExoGuidanceOptions {
        terminal_hold_s: options
            .terminal_hold_s
            .unwrap_or(crate::guidance::DEFAULT_TERMINAL_HOLD_S),
        period_s,
        sensed_cutoff: options.exo_sensed_cutoff,
        terminal_steering: options.exo_terminal_steering,
        injected_faults: options.injected_faults,
        ..ExoGuidanceOptions::standard()
    };
    let vehicle = setup.vehicle.clone();
    let mut guidance =
        ExoGuidance::new(setup.vehicle, setup.terminal, setup.scales, guidance_options);
    let result = simulate(
        &spec,
        &mut super::progress::Progress::new(
            &mut guidance,
            &mission.name,
            options.progress,
            mission.earth.earth.equatorial_radius_m,
        ),
    )
    .map_err(flight_err)?;
    let has_coast: Vec<bool> =
        vehicle.stages.iter().map(|s| matches!(s.coast_after, CoastAfter::Free { .. })).collect();
    let cycles = guidance.cycles().to_vec();
    Ok(FlyReport::from_flight(mission, result, cycles, *guidance.stats(), &has_coast, wall)
        .with_verdict(mission))
}

/// The simulator options of a mission: its integration and guidance rates, the run's sample
/// period and flight-time limit from `start`; also the guidance period, s.
pub(super) fn sim_options(
    mission: &MissionConfig,
    options: &FlyOptions,
    start: SimTime,
) -> Result<(SimOptions, f64), RunError> {
    let seconds = |quantity, s: f64| {
        SimTime::from_seconds(s).filter(|t| *t > SimTime::ZERO).ok_or(RunError::InvalidOption {
            quantity,
            value: s,
            allowed: "> 0 and representable in ns ticks",
        })
    };
    let step = seconds("integration step (s)", 1.0 / mission.guidance.integration_rate_hz)?;
    let period_s = 1.0 / mission.guidance.guidance_rate_hz;
    let guidance_period = seconds("guidance period (s)", period_s)?;
    let sim = SimOptions {
        step,
        guidance_period,
        sample_period: Some(seconds("sample period (s)", options.sample_period_s)?),
        time_limit: start.saturating_add(seconds("max flight (s)", options.max_flight_s)?),
        impact_altitude_m: 0.0,
        max_consecutive_failures: options.max_consecutive_failures,
        min_airspeed_m_s: 0.1,
        wall_limit_s: options.max_wall_s,
        hold_down: false,
    };
    Ok((sim, period_s))
}

/// Burns (ignition → cut-off) and coasts (cut-off → next ignition, for stages followed by a
/// free coast, including zero-length ones) from the event list.
pub(super) fn flown_arcs(events: &[FlightEvent], has_coast: &[bool]) -> Vec<FlownArc> {
    let mut arcs = Vec::new();
    let mut ignition: Option<(usize, f64)> = None;
    let mut cutoff: Option<(usize, f64)> = None;
    for e in events {
        match e.kind {
            EventKind::Ignition { stage } => {
                if let Some((k, t)) = cutoff.take()
                    && has_coast.get(k).copied().unwrap_or(false)
                {
                    arcs.push(FlownArc {
                        kind: ArcKind::Coast,
                        stage: None,
                        start_time_s: t,
                        duration_s: e.t_s - t,
                    });
                }
                ignition = Some((stage, e.t_s));
            }
            EventKind::Cutoff { stage, .. } => {
                if let Some((k, t)) = ignition.take() {
                    arcs.push(FlownArc {
                        kind: ArcKind::Burn,
                        stage: Some(k),
                        start_time_s: t,
                        duration_s: e.t_s - t,
                    });
                }
                cutoff = Some((stage, e.t_s));
            }
            _ => {}
        }
    }
    // A burn still going at the end (time limit, impact).
    if let (Some((k, t)), Some(end)) = (ignition, events.last()) {
        arcs.push(FlownArc {
            kind: ArcKind::Burn,
            stage: Some(k),
            start_time_s: t,
            duration_s: end.t_s - t,
        });
    }
    arcs
}

/// Whether the last guidance cycle that tried to solve (not a terminal-hold cycle) converged.
pub fn last_solve_converged(cycles: &[CycleRecord]) -> bool {
    cycles
        .iter()
        .rev()
        .find(|c| c.kind != CycleKind::Hold)
        .is_some_and(|c| c.kind != CycleKind::Failed)
}
