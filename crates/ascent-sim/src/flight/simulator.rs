//! The closed-loop flight: [`simulate`] integrates the point-mass dynamics with fixed-step RK4,
//! splits steps at every scheduled event, locates propellant depletion and ground impact inside a
//! step, applies the discrete events (jettison, booster burnout/drop, cut-off, staging, coast,
//! ignition), calls the guidance once per cycle and records the trajectory.
//!
//! # Order of things at one instant
//! 1. the integration step ends exactly at the earliest scheduled instant (grid point, guidance
//!    cycle, sample, commanded cut-off, staging, booster burnout/drop, jettison, end of a thrust
//!    curve, ignition, time limit) or at the located depletion/impact tick;
//! 2. all discrete events due at that instant are applied, cascading (cut-off → staging →
//!    ignition of the next stage when there is no coast), and reported to the guidance;
//! 3. if a guidance cycle is due, the guidance sees the post-event state (so "staging during a
//!    guidance update" is well defined) and its command takes effect at once (an immediate
//!    cut-off or ignition is applied in the same instant);
//! 4. the sample is recorded (after the events).
//!
//! A command's throttle law ([`super::ThrottleLaw`]) is evaluated at the start of every
//! integration step, from the state at that instant, and held over the step.

use super::dynamics::{Kinematics, PointEval, Segment, altitude_m, geodetic_altitude_m, rk4_step};
use super::events::{CutoffCause, EventKind, FlightEvent};
use super::guidance::{
    ActuatorModel, BoosterStatus, FlightPhase, Guidance, IdealActuator, NavState, VehicleStatus,
};
use super::options::{AltitudeModel, FlightSpec};
use super::outcome::{
    FailureRecord, FinalState, FlightCounters, FlightError, FlightOutcome, FlightPeaks,
    FlightResult, MAX_FAILURE_RECORDS,
};
use super::recorder::{Trajectory, TrajectorySample, sample};
use super::stage_run::StageRun;
use super::time::SimTime;
use ascent_frames::OrbitalElements;
use ascent_link::command::Command;
use ascent_link::command::DirectionLaw;
use ascent_link::throttle::ThrottleInputs;
use ascent_models::propulsion::Propulsion;
use ascent_models::vehicle::{BoosterDrop, Coast};
use nalgebra::Vector3;

/// Flies one flight with the ideal actuator (body axis = commanded direction).
///
/// # Errors
/// [`FlightError`] for invalid options or initial state, a failed first guidance cycle without
/// an initial command, or a state that becomes non-finite.
pub fn simulate(
    spec: &FlightSpec<'_>,
    guidance: &mut dyn Guidance,
) -> Result<FlightResult, FlightError> {
    simulate_with_actuator(spec, guidance, &mut IdealActuator)
}

/// Flies one flight with an actuator/TVC hook between the commanded and the flown body axis.
///
/// # Errors
/// As [`simulate`].
pub fn simulate_with_actuator(
    spec: &FlightSpec<'_>,
    guidance: &mut dyn Guidance,
    actuator: &mut dyn ActuatorModel,
) -> Result<FlightResult, FlightError> {
    let mut sim = Sim::new(spec)?;
    sim.run(guidance, actuator)?;
    Ok(sim.finish())
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Phase {
    Burning,
    BurnedOut { staging_at: SimTime },
    Coasting { earliest: SimTime, latest: Option<SimTime>, free: bool, scheduled: Option<SimTime> },
    Finished,
}

fn tick(origin: SimTime, seconds: f64) -> SimTime {
    origin.saturating_add(SimTime::from_seconds_saturating(seconds))
}

struct Sim<'a> {
    spec: &'a FlightSpec<'a>,
    t0: SimTime,
    t: SimTime,
    x: Kinematics,
    stage: StageRun,
    phase: Phase,
    command: Option<Command>,
    cutoff_at: Option<SimTime>,
    ignition_request: Option<SimTime>,
    last_u: Vector3<f64>,
    next_guidance: SimTime,
    next_sample: SimTime,
    counters: FlightCounters,
    peaks: FlightPeaks,
    events: Vec<FlightEvent>,
    notified: usize,
    failures: Vec<FailureRecord>,
    trajectory: Trajectory,
    consecutive_failures: u32,
    outcome: Option<FlightOutcome>,
    wall_start: std::time::Instant,
    /// Held down on the pad ([`SimOptions::hold_down`]) until thrust exceeds weight.
    held: bool,
}

impl<'a> Sim<'a> {
    fn new(spec: &'a FlightSpec<'a>) -> Result<Self, FlightError> {
        spec.options.validate()?;
        let init = &spec.initial;
        let n = spec.vehicle.stages().len();
        if init.stage_index >= n {
            return Err(FlightError::StageIndex { index: init.stage_index, stage_count: n });
        }
        for (q, v) in [("r_eci_m", &init.r_eci_m), ("v_eci_m_s", &init.v_eci_m_s)] {
            if let Some(&bad) = v.iter().find(|x| !x.is_finite()) {
                return Err(FlightError::InvalidInitialState { quantity: q, value: bad });
            }
        }
        if init.r_eci_m.norm() == 0.0 {
            return Err(FlightError::InvalidInitialState { quantity: "|r_eci_m|", value: 0.0 });
        }
        if spec.options.time_limit <= init.time {
            return Err(FlightError::InvalidOption {
                quantity: "time limit (s)",
                value: spec.options.time_limit.seconds(),
                allowed: "> initial time",
            });
        }
        let v = init.v_eci_m_s;
        let last_u = if v.norm() > 0.0 { v.normalize() } else { init.r_eci_m.normalize() };
        Ok(Self {
            spec,
            t0: init.time,
            t: init.time,
            x: Kinematics { r: init.r_eci_m, v },
            stage: StageRun::new(spec.vehicle, init.stage_index, 1.0),
            phase: Phase::Burning,
            command: None,
            cutoff_at: None,
            ignition_request: None,
            last_u,
            held: spec.options.hold_down,
            next_guidance: init.time,
            next_sample: init.time,
            counters: FlightCounters::default(),
            peaks: FlightPeaks::default(),
            events: Vec::new(),
            notified: 0,
            failures: Vec::new(),
            trajectory: Trajectory::default(),
            consecutive_failures: 0,
            outcome: None,
            wall_start: std::time::Instant::now(),
        })
    }

    fn mass_kg(&self) -> f64 {
        self.stage.mass_kg(self.spec.vehicle)
    }

    fn push_event(&mut self, kind: EventKind, mass_before_kg: f64) {
        self.counters.n_events += 1;
        self.events.push(FlightEvent {
            time: self.t,
            t_s: self.t.seconds(),
            kind,
            mass_before_kg,
            mass_after_kg: self.mass_kg(),
        });
    }

    fn notify(&mut self, guidance: &mut dyn Guidance) {
        for e in &self.events[self.notified..] {
            guidance.on_event(e);
        }
        self.notified = self.events.len();
    }

    fn is_last_stage(&self) -> bool {
        self.stage.index + 1 == self.spec.vehicle.stages().len()
    }

    fn ignite(&mut self) {
        let m = self.mass_kg();
        self.stage.ignite(self.spec.vehicle, self.t);
        self.phase = Phase::Burning;
        // A cut-off instant that passed during the coast cannot end the burn just started.
        if self.cutoff_at.is_some_and(|c| c <= self.t) {
            self.cutoff_at = None;
        }
        self.push_event(EventKind::Ignition { stage: self.stage.index }, m);
    }

    fn cutoff(&mut self, cause: CutoffCause) {
        let m = self.mass_kg();
        self.stage.core_on = false;
        if cause == CutoffCause::PropellantDepleted {
            self.stage.core_level_kg = self.stage.core_level_kg.max(self.stage.core_floor_kg);
        }
        self.push_event(EventKind::Cutoff { stage: self.stage.index, cause }, m);
        if self.is_last_stage() {
            self.outcome = Some(match cause {
                CutoffCause::Commanded => FlightOutcome::Inserted,
                other => FlightOutcome::LastStageBurnout { cause: other },
            });
            self.phase = Phase::Finished;
            return;
        }
        match self.stage.timed_staging_at(self.spec.vehicle) {
            Some(at) if at > self.t => self.phase = Phase::BurnedOut { staging_at: at },
            _ => self.staging(),
        }
    }

    fn staging(&mut self) {
        let vehicle = self.spec.vehicle;
        let m = self.mass_kg();
        let k = self.stage.index;
        let coast = vehicle.stages()[k].coast_after();
        self.stage = StageRun::new(vehicle, k + 1, self.stage.throttle);
        self.push_event(EventKind::Staging { stage: k }, m);
        match coast {
            Coast::None => self.ignite(),
            Coast::Fixed { duration_s } => {
                let at = tick(self.t, duration_s);
                self.phase = Phase::Coasting {
                    earliest: at,
                    latest: Some(at),
                    free: false,
                    scheduled: Some(at),
                };
            }
            Coast::Free { min_duration_s, max_duration_s } => {
                let earliest = tick(self.t, min_duration_s);
                let latest = max_duration_s.map(|d| tick(self.t, d));
                // A command issued before the coast began schedules the ignition only through an
                // explicit `ignition_at_s`; its `engine_on` referred to the burn that just ended and
                // is re-read at the next guidance cycle.
                let scheduled = self
                    .ignition_request
                    .map(|at| at.max(earliest))
                    .map(|w| latest.map_or(w, |l| w.min(l)));
                self.phase = Phase::Coasting { earliest, latest, free: true, scheduled };
            }
        }
    }

    /// Ignition instant of a free coast from the current command.
    fn free_coast_schedule(&self, earliest: SimTime, latest: Option<SimTime>) -> Option<SimTime> {
        let want = match (self.ignition_request, self.command.as_ref().map(|c| c.engine_on)) {
            (Some(at), _) => Some(at.max(earliest)),
            (None, Some(true)) => Some(self.t.max(earliest)),
            _ => None,
        };
        want.map(|w| latest.map_or(w, |l| w.min(l)))
    }

    /// Applies every discrete event due at the current instant (cascading).
    fn process_events(&mut self) {
        let vehicle = self.spec.vehicle;
        loop {
            if self.outcome.is_some() || self.phase == Phase::Finished {
                return;
            }
            let mut changed = false;
            if matches!(self.phase, Phase::Burning | Phase::BurnedOut { .. }) {
                let stage = self.stage.stage(vehicle);
                if let Some(ign) = self.stage.ignition {
                    for (i, j) in stage.jettisons().iter().enumerate() {
                        if !self.stage.jettisoned[i]
                            && tick(ign, j.time_since_stage_ignition_s) <= self.t
                        {
                            let m = self.mass_kg();
                            self.stage.jettisoned[i] = true;
                            self.push_event(
                                EventKind::Jettison { stage: self.stage.index, index: i },
                                m,
                            );
                            changed = true;
                        }
                    }
                }
                for (g, b) in stage.boosters().iter().enumerate() {
                    let run = &self.stage.boosters[g];
                    if run.attached && run.ignition_at.is_some_and(|i| i <= self.t) {
                        let m = self.mass_kg();
                        let run = &mut self.stage.boosters[g];
                        run.ignition_at = None;
                        run.burning = true;
                        self.push_event(
                            EventKind::BoosterIgnition { stage: self.stage.index, group: g },
                            m,
                        );
                        changed = true;
                    }
                    let run = &self.stage.boosters[g];
                    if run.attached && run.burning && run.burnout_at <= self.t {
                        let m = self.mass_kg();
                        let run = &mut self.stage.boosters[g];
                        run.burning = false;
                        run.level_kg =
                            if run.burnout_by_depletion { 0.0 } else { run.level_kg.max(0.0) };
                        self.push_event(
                            EventKind::BoosterBurnout { stage: self.stage.index, group: g },
                            m,
                        );
                        if b.drop == BoosterDrop::AtBurnout {
                            let m = self.mass_kg();
                            self.stage.boosters[g].attached = false;
                            self.push_event(
                                EventKind::BoosterDrop { stage: self.stage.index, group: g },
                                m,
                            );
                        }
                        changed = true;
                    }
                    let run = &self.stage.boosters[g];
                    if run.attached && run.drop_at.is_some_and(|d| d <= self.t) {
                        let m = self.mass_kg();
                        let run = &mut self.stage.boosters[g];
                        run.burning = false;
                        run.attached = false;
                        self.push_event(
                            EventKind::BoosterDrop { stage: self.stage.index, group: g },
                            m,
                        );
                        changed = true;
                    }
                }
            }
            match self.phase {
                Phase::Burning => {
                    let cause = if self.cutoff_at.is_some_and(|c| c <= self.t) {
                        self.cutoff_at = None;
                        Some(CutoffCause::Commanded)
                    } else if self.stage.core_level_kg <= self.stage.core_floor_kg {
                        Some(CutoffCause::PropellantDepleted)
                    } else if self.stage.solid_core_end_at(vehicle).is_some_and(|e| e <= self.t) {
                        Some(CutoffCause::ThrustCurveEnded)
                    } else if self.stage.timed_staging_at(vehicle).is_some_and(|s| s <= self.t) {
                        Some(CutoffCause::StagingTime)
                    } else {
                        None
                    };
                    if let Some(c) = cause {
                        self.cutoff(c);
                        changed = true;
                    }
                }
                Phase::BurnedOut { staging_at } if staging_at <= self.t => {
                    self.staging();
                    changed = true;
                }
                Phase::Coasting { latest, scheduled, .. }
                    if scheduled.is_some_and(|s| s <= self.t)
                        || latest.is_some_and(|l| l <= self.t) =>
                {
                    self.ignite();
                    changed = true;
                }
                _ => {}
            }
            if !changed {
                return;
            }
        }
    }

    fn nav(&self) -> NavState {
        NavState {
            t_s: self.t.seconds(),
            time: self.t,
            r_eci_m: self.x.r,
            v_eci_m_s: self.x.v,
            mass_kg: self.mass_kg(),
        }
    }

    fn status(&self) -> VehicleStatus {
        let vehicle = self.spec.vehicle;
        let phase = match self.phase {
            Phase::Burning => FlightPhase::Burning,
            Phase::BurnedOut { staging_at } => {
                FlightPhase::BurnedOut { staging_at_s: staging_at.seconds() }
            }
            Phase::Coasting { earliest, latest, free, .. } => FlightPhase::Coasting {
                next_stage: self.stage.index,
                earliest_ignition_s: earliest.seconds(),
                latest_ignition_s: latest.map(SimTime::seconds),
                guidance_chooses: free,
            },
            Phase::Finished => FlightPhase::Finished,
        };
        VehicleStatus {
            stage_index: self.stage.index,
            stage_count: vehicle.stages().len(),
            phase,
            stage_ignition_s: self.stage.ignition.map(SimTime::seconds),
            core_propellant_kg: self.stage.core_level_kg,
            engine_on: self.stage.core_on,
            throttle: self.stage.effective_throttle(vehicle),
            boosters: self
                .stage
                .boosters
                .iter()
                .map(|b| BoosterStatus {
                    attached: b.attached,
                    burning: b.burning,
                    propellant_per_booster_kg: b.level_kg,
                })
                .collect(),
            mass_above_stage_kg: vehicle.mass_above_stage_kg(self.stage.index),
            is_last_stage: self.is_last_stage(),
        }
    }

    fn apply(&mut self, cmd: Command) {
        let t_s = self.t.seconds();
        self.cutoff_at = cmd.cutoff_at_s.and_then(SimTime::from_seconds).filter(|&c| c > self.t);
        self.ignition_request = cmd.ignition_at_s.map(SimTime::from_seconds_saturating);
        // A throttle law sets the throttle at every step (`step`); until the first step the
        // last value stays in effect.
        if cmd.throttle_law.is_none() {
            self.stage.throttle = cmd.throttle;
        }
        if let Some(u) = cmd.direction.direction_at(t_s) {
            self.last_u = u;
        }
        let engine_on = cmd.engine_on;
        self.command = Some(cmd);
        match self.phase {
            Phase::Burning if !engine_on => self.cutoff(CutoffCause::Commanded),
            Phase::Coasting { earliest, latest, free: true, .. } => {
                let scheduled = self.free_coast_schedule(earliest, latest);
                self.phase = Phase::Coasting { earliest, latest, free: true, scheduled };
            }
            _ => {}
        }
    }

    fn guidance_cycle(&mut self, guidance: &mut dyn Guidance) -> Result<(), FlightError> {
        self.counters.n_guidance_cycles += 1;
        let t_s = self.t.seconds();
        let nav = self.nav();
        let status = self.status();
        let result = guidance
            .update(t_s, &nav, &status)
            .and_then(|c| c.validate().map(|()| c).map_err(Into::into));
        match result {
            Ok(cmd) => {
                self.consecutive_failures = 0;
                self.apply(cmd);
            }
            Err(failure) => {
                self.counters.n_guidance_failures += 1;
                self.consecutive_failures += 1;
                self.counters.max_consecutive_failures =
                    self.counters.max_consecutive_failures.max(self.consecutive_failures);
                if self.command.is_none() {
                    let Some(init) = self.spec.initial_command else {
                        return Err(FlightError::InitialGuidanceFailed(failure));
                    };
                    init.validate().map_err(FlightError::InvalidInitialCommand)?;
                    self.apply(init.clone());
                }
                if self.failures.len() < MAX_FAILURE_RECORDS {
                    self.failures.push(FailureRecord { t_s, failure });
                }
                if let Some(max) = self.spec.options.max_consecutive_failures
                    && self.consecutive_failures > max
                    && self.outcome.is_none()
                {
                    self.outcome = Some(FlightOutcome::GuidanceLost {
                        consecutive_failures: self.consecutive_failures,
                    });
                    self.phase = Phase::Finished;
                }
            }
        }
        Ok(())
    }

    /// The earliest scheduled instant after `t` (the end of the next step before root finding).
    fn planned_step_end(&self) -> SimTime {
        let vehicle = self.spec.vehicle;
        let opts = &self.spec.options;
        let t = self.t;
        let mut candidates = vec![
            t.next_multiple_after(self.t0, opts.step),
            self.next_guidance,
            self.next_sample,
            opts.time_limit,
        ];
        match self.phase {
            Phase::Burning => {
                candidates.extend(self.cutoff_at);
                candidates.extend(self.stage.timed_staging_at(vehicle));
                candidates.extend(self.stage.solid_core_end_at(vehicle));
            }
            Phase::BurnedOut { staging_at } => candidates.push(staging_at),
            Phase::Coasting { latest, scheduled, .. } => {
                candidates.extend(latest);
                candidates.extend(scheduled);
            }
            Phase::Finished => {}
        }
        if let Some(ign) = self.stage.ignition {
            let stage = self.stage.stage(vehicle);
            for (done, j) in self.stage.jettisoned.iter().zip(stage.jettisons()) {
                if !done {
                    candidates.push(tick(ign, j.time_since_stage_ignition_s));
                }
            }
            for b in self.stage.boosters.iter().filter(|b| b.attached) {
                candidates.extend(b.ignition_at);
                if b.burning {
                    candidates.push(b.burnout_at);
                }
                candidates.extend(b.drop_at);
            }
            candidates.push(self.stage.next_curve_end_after(vehicle, t));
        }
        candidates.into_iter().filter(|&c| c > t).min().unwrap_or(SimTime::MAX)
    }

    fn record(&mut self, at_event: bool, actuator: &dyn ActuatorModel) {
        let vehicle = self.spec.vehicle;
        let burners = self.stage.burners(vehicle, self.t);
        let t_s = self.t.seconds();
        let fallback = self.last_u;
        let dir = self.command.as_ref().map(|c| c.direction.clone());
        let dir = dir.unwrap_or(DirectionLaw::Fixed { u_eci: fallback });
        let seg = Segment {
            env: self.spec.environment,
            burners: &burners,
            aero: self.stage.stage(vehicle).aero(),
            direction: &dir,
            air: self.command.as_ref().and_then(|c| c.air_relative.as_ref()),
            actuator,
            fallback_u: fallback,
            mass_start_kg: self.mass_kg(),
            min_airspeed_m_s: self.spec.options.min_airspeed_m_s,
        };
        let e = seg.evaluate(t_s, &self.x.r, &self.x.v, true);
        let alt = match self.spec.environment.altitude {
            AltitudeModel::Geodetic => e.alt_m,
            AltitudeModel::Spherical { .. } => {
                geodetic_altitude_m(&self.spec.environment.earth, &self.x.r, t_s)
            }
        };
        let s = sample(
            t_s,
            &self.x.r,
            &self.x.v,
            &e,
            alt,
            self.stage.index,
            self.stage.core_on,
            self.stage.effective_throttle(vehicle),
            at_event,
            self.spec.frames.as_ref(),
        );
        // One sample per instant: an event sample replaces a periodic one at the same time.
        if let Some(last) = self.trajectory.samples.last_mut()
            && last.t_s == s.t_s
        {
            *last = merge_samples(*last, s);
            return;
        }
        self.trajectory.samples.push(s);
    }

    fn update_peaks(&mut self, e: &PointEval) {
        let p = &mut self.peaks;
        if e.q_pa > p.max_q_pa {
            p.max_q_pa = e.q_pa;
            p.max_q_t_s = self.t.seconds();
        }
        p.max_q_alpha_pa_rad = p.max_q_alpha_pa_rad.max((e.q_pa * e.alpha_rad).abs());
        p.max_axial_accel_m_s2 =
            p.max_axial_accel_m_s2.max((e.thrust_newton - e.axial_newton) / e.mass_kg);
    }

    /// Evaluates the command's [`super::ThrottleLaw`] (if any) at the current instant and sets
    /// the throttle held over the coming step (`throttle` module doc).
    fn apply_throttle_law(&mut self, actuator: &dyn ActuatorModel) {
        let Some(law) = self.command.as_ref().and_then(|c| c.throttle_law) else { return };
        if !self.stage.core_on {
            return;
        }
        let vehicle = self.spec.vehicle;
        let env = self.spec.environment;
        let stage = self.stage.stage(vehicle);
        let (mut t_vac, mut exit_area, mut eta_min) = (0.0, 0.0, f64::INFINITY);
        for g in stage.engines() {
            if let Propulsion::Liquid(e) = &g.propulsion {
                let n = f64::from(g.count);
                t_vac += n * e.vacuum_thrust_newton();
                exit_area += n * e.nozzle_exit_area_m2();
                eta_min = eta_min.min(e.throttle_range().0);
            }
        }
        if t_vac <= 0.0 {
            return;
        }
        let t_s = self.t.seconds();
        let burners = self.stage.burners(vehicle, self.t);
        let fallback = self.last_u;
        let default_dir = DirectionLaw::Fixed { u_eci: fallback };
        let direction = self.command.as_ref().map_or(&default_dir, |c| &c.direction);
        let seg = Segment {
            env,
            burners: &burners,
            aero: stage.aero(),
            direction,
            air: self.command.as_ref().and_then(|c| c.air_relative.as_ref()),
            actuator,
            fallback_u: fallback,
            mass_start_kg: self.mass_kg(),
            min_airspeed_m_s: self.spec.options.min_airspeed_m_s,
        };
        let (r, v) = (self.x.r, self.x.v);
        let e = seg.evaluate(t_s, &r, &v, false);
        let q_rate = match &env.atmosphere {
            Some(atm) if e.q_pa > 0.0 => {
                let s = atm.sample(e.alt_m);
                // V_r' = V' − ω_E × V − V_w' (eq. (44) of §4.7, ω_E constant, V_w' = ∂V_w/∂r · V).
                let omega = env.earth.rotation_eci_rad_s();
                let mut a0 = e.accel_m_s2 - e.u_b * (e.thrust_newton / e.mass_kg) - omega.cross(&v);
                if let Some(w) = &env.wind
                    && let Ok(iw) = w.inertial(&r, e.alt_m, &Vector3::z())
                {
                    a0 -= iw.d_v_w_d_r_1_s * v;
                }
                let h_dot = r.normalize().dot(&v);
                Some(ascent_link::throttle::q_rate(
                    s.density_kg_m3,
                    s.d_density_d_alt_kg_m4,
                    &e.v_rel_m_s,
                    h_dot,
                    &a0,
                    &e.u_b,
                    t_vac,
                    s.pressure_pa.max(0.0) * exit_area,
                    e.mass_kg,
                ))
            }
            _ => None,
        };
        let inputs = ThrottleInputs {
            mass_kg: e.mass_kg,
            vacuum_thrust_newton: t_vac,
            throttle_min: eta_min,
            q_pa: e.q_pa,
            q_rate,
        };
        self.stage.throttle = law.throttle(&inputs);
    }

    /// One integration step to the next scheduled instant (or the located depletion / impact).
    fn step(&mut self, actuator: &mut dyn ActuatorModel) -> Result<(), FlightError> {
        self.apply_throttle_law(&*actuator);
        let vehicle = self.spec.vehicle;
        let env = self.spec.environment;
        let t_a = self.t;
        let t_a_s = t_a.seconds();
        let planned = self.planned_step_end();
        let burners = self.stage.burners(vehicle, t_a);
        let mut t_b = planned;
        // Depletion: the core level is an exact monotone function of time over the step.
        let level0 = self.stage.core_level_kg;
        let floor = self.stage.core_floor_kg;
        let depleted = |t: SimTime| level0 - burners.core_burned_kg(t.seconds()) <= floor;
        if self.stage.core_on && depleted(t_b) {
            let (mut lo, mut hi) = (t_a, t_b);
            while hi.ticks() - lo.ticks() > 1 {
                let mid = SimTime::from_ticks(lo.ticks() + (hi.ticks() - lo.ticks()) / 2);
                if depleted(mid) { hi = mid } else { lo = mid }
            }
            t_b = hi;
        }
        let fallback = self.last_u;
        let default_dir = DirectionLaw::Fixed { u_eci: fallback };
        let direction = self.command.as_ref().map_or(&default_dir, |c| &c.direction);
        let seg = Segment {
            env,
            burners: &burners,
            aero: self.stage.stage(vehicle).aero(),
            direction,
            air: self.command.as_ref().and_then(|c| c.air_relative.as_ref()),
            actuator: &*actuator,
            fallback_u: fallback,
            mass_start_kg: self.mass_kg(),
            min_airspeed_m_s: self.spec.options.min_airspeed_m_s,
        };
        let x0 = self.x;
        if self.held {
            // Released at the first step whose start has thrust above weight (central gravity).
            let e = seg.evaluate(t_a_s, &x0.r, &x0.v, false);
            let weight_n = self.mass_kg() * env.mu_m3_s2() / x0.r.norm_squared();
            self.held = e.thrust_newton <= weight_n;
        }
        let mut x1 = if self.held {
            // On the pad: carried by the Earth's rotation.
            let omega = env.earth.rotation_eci_rad_s();
            let rot = nalgebra::Rotation3::from_scaled_axis(omega * t_b.seconds_since(t_a));
            let r = rot * x0.r;
            Kinematics { r, v: omega.cross(&r) }
        } else {
            rk4_step(&seg, t_a_s, &x0, t_b.seconds_since(t_a))
        };
        let mut n_evals = 4_u64;
        // Ground impact: the first tick below the impact altitude, by bisection on the step.
        let impact_alt = self.spec.options.impact_altitude_m;
        let alt = |x: &Kinematics, t: SimTime| altitude_m(env, &x.r, t.seconds());
        let mut impact = false;
        if alt(&x1, t_b) < impact_alt && alt(&x0, t_a) >= impact_alt {
            impact = true;
            let (mut lo, mut hi) = (t_a, t_b);
            let mut x_hi = x1;
            while hi.ticks() - lo.ticks() > 1 {
                let mid = SimTime::from_ticks(lo.ticks() + (hi.ticks() - lo.ticks()) / 2);
                let xm = rk4_step(&seg, t_a_s, &x0, mid.seconds_since(t_a));
                n_evals += 4;
                if alt(&xm, mid) < impact_alt {
                    hi = mid;
                    x_hi = xm;
                } else {
                    lo = mid;
                }
            }
            t_b = hi;
            x1 = x_hi;
        }
        let t_b_s = t_b.seconds();
        let end_eval = seg.evaluate(t_b_s, &x1.r, &x1.v, false);
        let u_end = seg.commanded_axis_at(t_b_s, &x1.r, &x1.v);
        n_evals += 1;
        if !(x1.r.iter().chain(x1.v.iter()).all(|c| c.is_finite())) {
            return Err(FlightError::NonFiniteState { t_s: t_a_s });
        }
        self.counters.n_steps += 1;
        self.counters.n_derivative_evals += n_evals;
        if t_b < t_a.next_multiple_after(self.t0, self.spec.options.step) {
            self.counters.n_split_steps += 1;
        }
        self.stage.consume(&burners, t_b_s);
        self.x = x1;
        self.t = t_b;
        if let Some(u) = u_end {
            self.last_u = u;
        }
        self.update_peaks(&end_eval);
        let nav = self.nav();
        actuator.advance(t_b_s, &self.last_u, &nav);
        if impact {
            let m = self.mass_kg();
            self.push_event(EventKind::End, m);
            self.outcome = Some(FlightOutcome::GroundImpact);
            self.phase = Phase::Finished;
        }
        Ok(())
    }

    fn run(
        &mut self,
        guidance: &mut dyn Guidance,
        actuator: &mut dyn ActuatorModel,
    ) -> Result<(), FlightError> {
        let opts = self.spec.options;
        let m = self.mass_kg();
        self.push_event(EventKind::Start, m);
        self.ignite();
        self.notify(guidance);
        self.guidance_cycle(guidance)?;
        self.next_guidance = self.t.next_multiple_after(self.t0, opts.guidance_period);
        self.process_events();
        self.notify(guidance);
        self.record(true, &*actuator);
        self.next_sample = match opts.sample_period {
            Some(p) => self.t.next_multiple_after(self.t0, p),
            None => SimTime::MAX,
        };
        while self.outcome.is_none() {
            let n_events_before = self.events.len();
            self.step(actuator)?;
            self.process_events();
            self.notify(guidance);
            if self.outcome.is_none() && self.t >= self.next_guidance {
                self.guidance_cycle(guidance)?;
                self.next_guidance = self.t.next_multiple_after(self.t0, opts.guidance_period);
                self.process_events();
                self.notify(guidance);
                if let Some(limit_s) = opts.wall_limit_s
                    && self.outcome.is_none()
                    && self.wall_start.elapsed().as_secs_f64() > limit_s
                {
                    self.outcome = Some(FlightOutcome::WallClockLimit { limit_s });
                    self.phase = Phase::Finished;
                }
            }
            if self.outcome.is_none() && self.t >= opts.time_limit {
                self.outcome = Some(FlightOutcome::TimeLimit);
                self.phase = Phase::Finished;
            }
            let at_event = self.events.len() > n_events_before;
            if at_event || self.t >= self.next_sample || self.outcome.is_some() {
                self.record(at_event, &*actuator);
            }
            if self.t >= self.next_sample {
                self.next_sample = match opts.sample_period {
                    Some(p) => self.t.next_multiple_after(self.t0, p),
                    None => SimTime::MAX,
                };
            }
        }
        if self.events.last().is_none_or(|e| e.kind != EventKind::End) {
            let m = self.mass_kg();
            self.push_event(EventKind::End, m);
        }
        self.notify(guidance);
        Ok(())
    }

    fn finish(self) -> FlightResult {
        let mu = self.spec.environment.mu_m3_s2();
        let final_state = FinalState {
            time: self.t,
            t_s: self.t.seconds(),
            r_eci_m: self.x.r,
            v_eci_m_s: self.x.v,
            mass_kg: self.mass_kg(),
            stage_index: self.stage.index,
        };
        FlightResult {
            outcome: self.outcome.unwrap_or(FlightOutcome::TimeLimit),
            elements: OrbitalElements::from_state(&self.x.r, &self.x.v, mu).ok(),
            final_state,
            counters: self.counters,
            peaks: self.peaks,
            events: self.events,
            failures: self.failures,
            trajectory: self.trajectory,
        }
    }
}

/// Two samples taken at the same instant: keep the later (post-event) values and the event flag
/// of either.
fn merge_samples(earlier: TrajectorySample, later: TrajectorySample) -> TrajectorySample {
    TrajectorySample { at_event: earlier.at_event || later.at_event, ..later }
}
