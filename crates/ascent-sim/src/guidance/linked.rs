//! # Closed-loop guidance from lift-off to orbit: [`LinkedGuidance`] (report §10, §12)
//!
//! Two phases of the library's one closed-loop state machine ([`ascent_link::ClosedLoop`]),
//! switched on the vehicle's stage:
//! - **atmospheric** ([`LinkedPhase`], through the burnout of the junction stage K): the vertical
//!   rise, then every 1 Hz cycle solves the §10 linked problem from the current state
//!   ([`ascent_link::link`]: endo on [t, τ₁] with p(τ₁) = p̂, exo from τ₁ to insertion, eqs.
//!   1–3, App. C eq. 16), warm-started from the previous cycle's linked solution
//!   ([`ascent_link::LinkStart::Previous`]: its endo part re-meshed, its exo part warming the
//!   first exo solve). The first cycle (and a cold retry) starts the fixed point from the endo
//!   solver's own optimum to orbit with every stage as a phase ([`crate::setup::linked`]); a
//!   cold retry mid-flight first tries the last good linked solution's endo part. The vehicle
//!   flies the endo part's 1_b at its nodes (with the |qα| load-relief limiter,
//!   [`AttitudeLaw::NodesLimited`]), with the current stage's throttle law. In the last
//!   [`LinkedGuidanceOptions::junction_hold_s`] before τ₁ the last solution is held (the
//!   policy's terminal hold, with τ₁ as the end: a fixed-final-time endo problem on a
//!   vanishing interval says nothing new).
//! - **exo** (after staging at τ₁): the exo guidance of [`crate::guidance::ExoGuidance`] with
//!   the stages after K ([`ExoPhase::with_stage_offset`]), in ECI, cold-started at its first
//!   cycle from the junction state (the same extremal as the linked exo part: the attitude
//!   jump at the hand-over is measured, [`LinkedGuidance::handover`]).
//!
//! With an altitude junction (`AtAltitude`) τ₁ is re-predicted every cycle as the instant the
//! last solution reaches the altitude ([`LinkedPhase::altitude_junction_time_s`]); the first
//! cycle also finds the junction stage, so the exo phase is built after it.
//!
//! Both phases' cycles are recorded in order ([`LinkedGuidance::cycles`]) and counted together
//! ([`LinkedGuidance::stats`]).

use ascent_endo::{InitialState as EndoInitial, Solution, Start, solve_free_final_time};
use ascent_exo::ArcSpec;
use ascent_link::{
    ClosedLoop, CyclePolicy, LinkError, LinkOptions, LinkStart, LinkTermination, LinkedSolution,
    PhaseSolver, SolveCounters, link,
};
use nalgebra::Vector3;

use super::endo::{AttitudeLaw, endo_command, vertical_command};
use super::{CycleInput, CycleRecord, ExoGuidanceOptions, ExoPhase, GuidanceStats};
use crate::flight::{Command, Guidance, GuidanceFailure, NavState, VehicleStatus};
use crate::setup::endo::COLD_FINAL_TIME_OFFSETS_S;
use crate::setup::linked::Junction;
use crate::setup::{LinkedSetup, StageModel, Terminal};

/// Default hold before the junction: the last linked solution is flown for the last this many
/// seconds before τ₁, s (module doc).
pub const DEFAULT_JUNCTION_HOLD_S: f64 = 2.0;

/// Default window before the junction in which a failed linked solve starts the hold, s.
pub const DEFAULT_JUNCTION_WINDOW_S: f64 = 10.0;

/// A cold cycle's τ₁ for an altitude junction is settled to this, s.
const ALTITUDE_TAU1_SETTLE_S: f64 = 1e-2;

/// At most this many re-solves settle a cold cycle's τ₁.
const ALTITUDE_TAU1_SETTLE_ITERATIONS: usize = 5;

/// Shortest endo part of a cycle with an altitude junction, s (module doc).
const MIN_ALTITUDE_ENDO_S: f64 = 0.5;

/// Default intervals of the endo part of the linked problem: the report's closed-loop mesh
/// (§6.3: 30 nodes every cycle). On the `vv ascent` flights 30 intervals instead of 40 change
/// the delivered mass by at most 4 kg, keep every flight free of failed cycles and cut the warm
/// cycle by about a fifth (`docs/benchmarks.md`).
pub const DEFAULT_LINKED_ENDO_INTERVALS: usize = 30;

/// Options of [`LinkedGuidance`].
#[derive(Debug, Clone)]
pub struct LinkedGuidanceOptions {
    /// Hold before τ₁, s. `finite, >= 0`.
    pub junction_hold_s: f64,
    /// Window before τ₁ in which a failed solve starts the hold, s. `>= junction_hold_s`.
    pub junction_window_s: f64,
    /// Attitude law of the atmospheric part.
    pub attitude: AttitudeLaw,
    /// Intervals of the endo part on [t, τ₁].
    pub endo_intervals: usize,
    /// Intervals of the endo-only cold start (pad to orbit, every stage).
    pub cold_intervals: usize,
    /// Retries of a failed fixed point on meshes with one more interval each.
    pub mesh_retries: usize,
    /// Fixed-point options (τ₁ and the intervals are set every cycle).
    pub link: LinkOptions,
    /// The exo guidance after τ₁ (its `injected_faults` apply to the exo phase).
    pub exo: ExoGuidanceOptions,
    /// Guidance faults injected into the atmospheric phase's solve cycles (tests; `None`:
    /// none).
    pub injected_faults: Option<ascent_link::InjectedFaults>,
}

impl LinkedGuidanceOptions {
    /// [`DEFAULT_JUNCTION_HOLD_S`], [`DEFAULT_JUNCTION_WINDOW_S`], the endo guidance's default
    /// attitude law, [`DEFAULT_LINKED_ENDO_INTERVALS`], the link crate's options
    /// ([`LinkOptions::auto`]) and the exo closed-loop presets.
    pub fn standard() -> Self {
        Self {
            junction_hold_s: DEFAULT_JUNCTION_HOLD_S,
            junction_window_s: DEFAULT_JUNCTION_WINDOW_S,
            attitude: super::endo::DEFAULT_ENDO_ATTITUDE,
            endo_intervals: DEFAULT_LINKED_ENDO_INTERVALS,
            cold_intervals: 60,
            mesh_retries: ascent_endo::presets::CLOSED_LOOP_MESH_RETRIES,
            link: LinkOptions::auto(0.0),
            exo: ExoGuidanceOptions::standard(),
            injected_faults: None,
        }
    }
}

/// One cycle's linked problem.
#[derive(Debug)]
pub struct LinkedProblem {
    model: ascent_endo::EndoModel,
    init: EndoInitial,
    tau1_s: f64,
    arcs: Vec<ArcSpec>,
    /// The model's burnout of the junction stage, s.
    burnout_s: f64,
    /// The stage of each model phase.
    phase_stages: Vec<usize>,
}

/// The atmospheric phase of a linked mission: the [`PhaseSolver`] of `ascent-link` (module
/// doc).
pub struct LinkedPhase {
    setup: LinkedSetup,
    options: LinkedGuidanceOptions,
    /// τ₁ of the last cycle (kept when a new one differs by round-off).
    last_tau1_s: Option<f64>,
    /// The vehicle's stage at the last call (its throttle law is flown).
    stage_index: usize,
    /// The stage burns of the last cycle's endo part.
    stage_spans: Vec<StageSpan>,
    /// An altitude junction's predicted τ₁ (from the last solution's trajectory), s.
    altitude_tau1_s: Option<f64>,
    /// The endo-only optimum the first cycle of an altitude junction computed to find K and
    /// τ₁, kept as its cold start.
    cold_endo: Option<Solution>,
}

/// One stage's burn inside the endo part of a linked problem, [t₀, τ₁] cut at the stagings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StageSpan {
    /// The stage (index of the mission's stages).
    pub stage: usize,
    /// Start, s since lift-off.
    pub start_s: f64,
    /// End (a staging instant or τ₁), s since lift-off.
    pub end_s: f64,
    /// Mass at the start (after any jettison), kg.
    pub start_mass_kg: f64,
    /// Mass at the end (before staging), kg.
    pub end_mass_kg: f64,
}

impl std::fmt::Debug for LinkedPhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinkedPhase")
            .field("setup", &self.setup)
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

fn link_failure(e: LinkError) -> GuidanceFailure {
    GuidanceFailure::Solver { solver: "ascent-link", message: e.to_string() }
}

impl LinkedPhase {
    /// The phase for the mission set up in `setup`.
    pub fn new(setup: LinkedSetup, options: LinkedGuidanceOptions) -> Self {
        Self {
            setup,
            options,
            last_tau1_s: None,
            stage_index: 0,
            stage_spans: Vec::new(),
            altitude_tau1_s: None,
            cold_endo: None,
        }
    }

    /// An altitude junction's τ₁ as last predicted (`None` for the other junctions, and before
    /// the first cycle).
    pub fn altitude_junction_time_s(&self) -> Option<f64> {
        self.altitude_tau1_s
    }

    /// The altitude of a junction at an altitude, m (`None` for the other junctions).
    fn junction_altitude_m(&self) -> Option<f64> {
        match self.setup.junction {
            Junction::AtAltitude { altitude_m } => Some(altitude_m),
            _ => None,
        }
    }

    /// First cycle of an altitude junction: the endo-only optimum to orbit, the instant it
    /// reaches the altitude, and the stage burning then (K).
    fn resolve_altitude(
        &mut self,
        t_s: f64,
        input: &CycleInput<'_>,
        altitude_m: f64,
    ) -> Result<(), GuidanceFailure> {
        let nav = input.nav;
        let init = self.setup.endo.initial_state(t_s, &nav.r_eci_m, &nav.v_eci_m_s);
        let endo = self.endo_only(t_s, nav, input.status, &init)?;
        let r0_m = self.setup.endo.scales.length_m();
        let tau1 =
            crossing_time_s(&endo, altitude_m, r0_m).ok_or(GuidanceFailure::UnsupportedState {
                quantity: "junction altitude the optimum to orbit does not reach, m",
                value: altitude_m,
            })?;
        let last = self.setup.stages.len() - 1;
        let StageModel { model, phase_stages, .. } =
            self.setup.model(t_s, nav.mass_kg, input.status, last)?;
        let k = phase_stages.get(model.phase_index(tau1)).copied().unwrap_or(last);
        self.setup.resolve_altitude_junction(k)?;
        let StageModel { burnout_s, .. } = self.setup.model(t_s, nav.mass_kg, input.status, k)?;
        if burnout_s - tau1 < crate::setup::linked::MIN_EXO_BURN_AFTER_TIME_JUNCTION_S {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "burn of the junction stage left after the junction altitude, s",
                value: burnout_s - tau1,
            });
        }
        self.altitude_tau1_s = Some(tau1);
        self.cold_endo = Some(endo);
        Ok(())
    }

    /// A cold solve with an altitude junction: re-solved warm with τ₁ at the instant its own
    /// trajectory reaches the altitude until that instant moves by less than
    /// [`ALTITUDE_TAU1_SETTLE_S`] (at most [`ALTITUDE_TAU1_SETTLE_ITERATIONS`] times), so that the
    /// first cycle's solution (`ascent plan`) reaches the altitude at its τ₁. A re-solve that
    /// fails keeps the solution in hand.
    fn settle_altitude_tau1(
        &mut self,
        t_s: f64,
        problem: &LinkedProblem,
        mut sol: LinkedSolution,
    ) -> LinkedSolution {
        if self.junction_altitude_m().is_none() {
            return sol;
        }
        for _ in 0..ALTITUDE_TAU1_SETTLE_ITERATIONS {
            let Some(tau1) = self.altitude_tau1_s.map(|t| t.max(t_s + MIN_ALTITUDE_ENDO_S)) else {
                break;
            };
            if (tau1 - sol.junction_time_s).abs() < ALTITUDE_TAU1_SETTLE_S
                || tau1 >= problem.burnout_s - MIN_ALTITUDE_ENDO_S
            {
                break;
            }
            let p = LinkedProblem {
                model: problem.model.clone(),
                init: problem.init,
                tau1_s: tau1,
                arcs: self.setup.exo_arcs(&problem.model, tau1, problem.burnout_s),
                burnout_s: problem.burnout_s,
                phase_stages: problem.phase_stages.clone(),
            };
            let Ok(next) = self.run(&p, LinkStart::Previous(&sol)) else { break };
            sol = next;
            self.last_tau1_s = Some(tau1);
            let m0 = p.model.phases().first().map_or(f64::NAN, |x| x.params().initial_mass_kg);
            self.stage_spans = stage_spans(&p.model, &p.phase_stages, t_s, m0, tau1);
            self.update_altitude_tau1(&sol);
        }
        sol
    }

    /// After a good solve with an altitude junction: τ₁ moves to the instant the new
    /// solution's trajectory reaches the altitude (its endo part, or beyond its end by the
    /// climb rate there).
    fn update_altitude_tau1(&mut self, sol: &LinkedSolution) {
        let Some(altitude_m) = self.junction_altitude_m() else { return };
        let r0_m = self.setup.endo.scales.length_m();
        let predicted = crossing_time_s(&sol.endo, altitude_m, r0_m).or_else(|| {
            let end = sol.endo.nodes.last()?;
            let r = end.position_m.norm();
            let climb = end.position_m.dot(&end.velocity_m_s) / r;
            let h = r - r0_m;
            (climb > 0.0 && h < altitude_m).then(|| end.time_s + (altitude_m - h) / climb)
        });
        if let Some(t) = predicted {
            self.altitude_tau1_s = Some(t);
        }
    }

    /// The setup.
    pub fn setup(&self) -> &LinkedSetup {
        &self.setup
    }

    /// The stage burns of the last cycle's endo part, in flight order.
    pub fn stage_spans(&self) -> &[StageSpan] {
        &self.stage_spans
    }

    /// The fixed-point options of a cycle: τ₁, `endo_intervals`, and the endo Newton settings
    /// of the endo closed loop ([`ascent_endo::presets::closed_loop_final_time_options`]:
    /// its tolerances, the forward-AD Jacobian).
    fn link_options(&self, tau1_s: f64, endo_intervals: usize) -> LinkOptions {
        let preset = ascent_endo::presets::closed_loop_final_time_options(endo_intervals);
        LinkOptions {
            junction_time_s: tau1_s,
            endo_intervals,
            endo_newton: preset.continuation.newton,
            ..self.options.link.clone()
        }
    }

    /// The fixed point from `start`, retried on meshes with one more interval each
    /// ([`LinkedGuidanceOptions::mesh_retries`]: a shifted mesh moves the nodes off the
    /// thrust curve's corners and the costate peaks that stall a Newton run).
    fn run(
        &self,
        p: &LinkedProblem,
        start: LinkStart<'_>,
    ) -> Result<LinkedSolution, GuidanceFailure> {
        let mut last = None;
        for k in 0..=self.options.mesh_retries {
            match self.run_once(p, start, self.options.endo_intervals + k) {
                Ok(s) => return Ok(s),
                Err(e) => last = Some(e),
            }
        }
        Err(last
            .unwrap_or(GuidanceFailure::UnsupportedState { quantity: "mesh retries", value: 0.0 }))
    }

    fn run_once(
        &self,
        p: &LinkedProblem,
        start: LinkStart<'_>,
        endo_intervals: usize,
    ) -> Result<LinkedSolution, GuidanceFailure> {
        let sol = link(
            &p.model,
            &p.init,
            start,
            &p.arcs,
            &*self.setup.link_terminal,
            &self.link_options(p.tau1_s, endo_intervals),
        )
        .map_err(link_failure)?;
        if sol.termination != LinkTermination::Converged {
            let last = sol.history.last();
            return Err(GuidanceFailure::NotConverged {
                n_iterations: sol.history.len(),
                residual_norm: last.map_or(f64::NAN, |h| h.position_change_m),
            });
        }
        Ok(sol)
    }

    /// The endo solver's optimum from the current state to orbit with every stage as a phase
    /// (the cold start's trajectory, module doc).
    fn endo_only(
        &self,
        t_s: f64,
        nav: &NavState,
        status: &VehicleStatus,
        init: &EndoInitial,
    ) -> Result<Solution, GuidanceFailure> {
        let last = self.setup.stages.len() - 1;
        let StageModel { model, burnout_s, .. } =
            self.setup.model(t_s, nav.mass_kg, status, last)?;
        let e = &self.setup.endo;
        let guess = e.vacuum_guess();
        let opts = e.final_time_options(self.options.cold_intervals);
        let mut last_error = None;
        for dt in COLD_FINAL_TIME_OFFSETS_S {
            let tf = burnout_s + dt;
            if tf <= t_s {
                continue;
            }
            match solve_free_final_time(
                &model,
                init,
                &*e.terminal,
                e.target_energy_nd,
                tf,
                Start::Cold(&guess),
                &opts,
            ) {
                Ok(s) => return Ok(s),
                Err(err) => last_error = Some(err),
            }
        }
        Err(GuidanceFailure::Solver {
            solver: "ascent-endo",
            message: last_error.map_or("no final-time guess after t".into(), |e| e.to_string()),
        })
    }
}

impl PhaseSolver for LinkedPhase {
    type Input<'a> = CycleInput<'a>;
    type Problem = LinkedProblem;
    type Solution = LinkedSolution;

    fn before_cycle(
        &mut self,
        t_s: f64,
        input: &CycleInput<'_>,
    ) -> Option<Result<Command, GuidanceFailure>> {
        self.stage_index = input.status.stage_index;
        if t_s < self.setup.endo.vertical_rise_s - 1e-9 {
            let law = self.setup.throttle_law(input.status.stage_index);
            return Some(Ok(vertical_command(input.nav, law)));
        }
        None
    }

    fn problem(
        &mut self,
        t_s: f64,
        input: &CycleInput<'_>,
    ) -> Result<LinkedProblem, GuidanceFailure> {
        if let Some(altitude_m) = self.junction_altitude_m()
            && !self.setup.junction_resolved()
        {
            self.resolve_altitude(t_s, input, altitude_m)?;
        }
        let nav = input.nav;
        let k = self.setup.junction_stage;
        let StageModel { model, burnout_s, phase_stages } =
            self.setup.model(t_s, nav.mass_kg, input.status, k)?;
        // A prediction at or before now (a solution that reached the altitude already): the
        // shortest endo part the fixed point takes; the hold and the switch follow.
        let predicted = self.altitude_tau1_s.map(|t| t.max(t_s + MIN_ALTITUDE_ENDO_S));
        let mut tau1_s = self.setup.junction_time_s(burnout_s, predicted)?;
        if let Some(prev) = self.last_tau1_s
            && (prev - tau1_s).abs() < 1e-6
        {
            tau1_s = prev;
        }
        self.last_tau1_s = Some(tau1_s);
        self.stage_spans = stage_spans(&model, &phase_stages, t_s, nav.mass_kg, tau1_s);
        let init = self.setup.endo.initial_state(t_s, &nav.r_eci_m, &nav.v_eci_m_s);
        let arcs = self.setup.exo_arcs(&model, tau1_s, burnout_s);
        Ok(LinkedProblem { model, init, tau1_s, arcs, burnout_s, phase_stages })
    }

    fn solve_warm(
        &mut self,
        _t_s: f64,
        _input: &CycleInput<'_>,
        problem: &LinkedProblem,
        last: &LinkedSolution,
    ) -> Result<LinkedSolution, GuidanceFailure> {
        let s = self.run(problem, LinkStart::Previous(last))?;
        self.update_altitude_tau1(&s);
        Ok(s)
    }

    fn solve_cold(
        &mut self,
        t_s: f64,
        input: &CycleInput<'_>,
        problem: &LinkedProblem,
        last: Option<&LinkedSolution>,
    ) -> Result<LinkedSolution, GuidanceFailure> {
        if let Some(prev) = last
            && let Ok(s) = self.run(problem, LinkStart::Trajectory(&prev.endo))
        {
            self.update_altitude_tau1(&s);
            return Ok(s);
        }
        let endo = match self.cold_endo.take() {
            Some(e) => e,
            None => self.endo_only(t_s, input.nav, input.status, &problem.init)?,
        };
        let s = self.run(problem, LinkStart::Trajectory(&endo))?;
        self.update_altitude_tau1(&s);
        Ok(self.settle_altitude_tau1(t_s, problem, s))
    }

    fn command(
        &self,
        sol: &LinkedSolution,
        t_s: f64,
        hold: bool,
    ) -> Result<Command, GuidanceFailure> {
        let attitude = if hold { AttitudeLaw::Nodes } else { self.options.attitude };
        let law = self.setup.throttle_law(self.stage_index);
        endo_command(&self.setup.endo, &sol.endo, t_s, attitude, law, None)
    }

    fn cutoff_s(&self, sol: &LinkedSolution) -> f64 {
        sol.final_time_s()
    }

    fn time_to_go_s(&self, sol: &LinkedSolution, t_s: f64, _input: &CycleInput<'_>) -> Option<f64> {
        Some(sol.junction_time_s - t_s)
    }

    fn counters(&self, sol: &LinkedSolution) -> SolveCounters {
        SolveCounters {
            n_iterations: sol.history.len(),
            residual_norm: sol.endo.newton.residual_norm,
        }
    }
}

/// The hand-over from the atmospheric to the exo phase.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Handover {
    /// Instant of the exo phase's first cycle, s since lift-off.
    pub t_s: f64,
    /// Angle between the last atmospheric command and the first exo command at that instant,
    /// rad. With a solid motor that tails off to 0 N at τ₁ this is the optimal control's own
    /// jump at staging (the endo 1_b balances aerodynamics once the thrust is gone, the exo
    /// thrust follows the primer), not a guidance discontinuity.
    pub attitude_jump_rad: f64,
    /// Angle between the first exo command and the direction the last linked solution's exo
    /// part planned for that instant, rad: the continuity of the guidance across the
    /// hand-over.
    pub plan_continuity_rad: f64,
}

/// The closed-loop guidance of a linked mission (module doc).
pub struct LinkedGuidance {
    atmospheric: ClosedLoop<LinkedPhase>,
    /// The exo phase (`None` until an altitude junction's first cycle resolves K).
    exo: Option<ClosedLoop<ExoPhase>>,
    junction_stage: usize,
    /// τ₁ of a time junction, or an altitude junction's latest prediction (the exo phase
    /// starts there without a staging).
    junction_time_s: Option<f64>,
    /// An altitude junction's exo insertion conditions and options, until the first cycle
    /// resolves K and the exo phase is built for the stages from K.
    pending_exo: Option<(Terminal, ExoGuidanceOptions)>,
    last_command: Option<Command>,
    handover: Option<Handover>,
    first: Option<FirstLinkedSolution>,
}

/// The first linked solution of a flight: the open-loop optimum from the state at the end of
/// the vertical rise (what `ascent plan` reports for a linked mission).
#[derive(Debug, Clone)]
pub struct FirstLinkedSolution {
    /// Instant of its cycle, s since lift-off.
    pub t_s: f64,
    /// The solution (plumbline frame of the launch).
    pub solution: LinkedSolution,
    /// The stage burns of its endo part.
    pub stage_spans: Vec<StageSpan>,
    /// Wall-clock time of its cycle (a cold start), s.
    pub wall_s: f64,
}

impl std::fmt::Debug for LinkedGuidance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("LinkedGuidance")
            .field("atmospheric", self.atmospheric.stats())
            .field("exo", &self.exo.as_ref().map(ClosedLoop::stats))
            .field("handover", &self.handover)
            .finish_non_exhaustive()
    }
}

impl LinkedGuidance {
    /// The guidance of the linked mission set up in `setup` ([`crate::setup::linked_setup`]),
    /// with `eci_terminal` the insertion conditions in ECI of its exo phase
    /// ([`crate::setup::linked::eci_terminal`]).
    pub fn new(setup: LinkedSetup, eci_terminal: Terminal, options: LinkedGuidanceOptions) -> Self {
        let resolved = setup.junction_resolved();
        // Before an altitude junction is resolved no stage is the junction stage.
        let k = if resolved { setup.junction_stage } else { usize::MAX };
        let junction_time_s = match setup.junction {
            Junction::AtTime { time_s } => Some(time_s),
            Junction::AtStageBurnout | Junction::AtAltitude { .. } => None,
        };
        let (exo, pending_exo) = if resolved {
            let exo_phase = ExoPhase::new(
                setup.exo_vehicle.clone(),
                eci_terminal,
                setup.endo.scales,
                options.exo,
            )
            .with_stage_offset(setup.exo_stage_offset());
            (Some(exo_loop(exo_phase, &options.exo)), None)
        } else {
            (None, Some((eci_terminal, options.exo)))
        };
        let policy = CyclePolicy {
            terminal_hold_s: options.junction_hold_s,
            terminal_window_s: options.junction_window_s.max(options.junction_hold_s),
            warm_after_failure: true,
        };
        let faults = options.injected_faults;
        let mut atmospheric = ClosedLoop::new(LinkedPhase::new(setup, options), policy);
        if let Some(f) = faults {
            atmospheric = atmospheric.with_injected_faults(f);
        }
        Self {
            atmospheric,
            exo,
            junction_stage: k,
            junction_time_s,
            pending_exo,
            last_command: None,
            handover: None,
            first: None,
        }
    }

    /// Counters of both phases together.
    pub fn stats(&self) -> GuidanceStats {
        let mut s = GuidanceStats::default();
        for rec in self.cycles() {
            s.count(&rec);
        }
        s
    }

    /// Every guidance cycle of both phases, in time order.
    pub fn cycles(&self) -> Vec<CycleRecord> {
        let mut c = self.atmospheric.cycles().to_vec();
        if let Some(exo) = &self.exo {
            c.extend_from_slice(exo.cycles());
        }
        c
    }

    /// Cycles of the atmospheric (linked) phase.
    pub fn atmospheric_cycles(&self) -> &[CycleRecord] {
        self.atmospheric.cycles()
    }

    /// The last good linked solution.
    pub fn last_linked_solution(&self) -> Option<&LinkedSolution> {
        self.atmospheric.last_solution()
    }

    /// Replaces the last good linked solution, the next atmospheric cycle's warm start
    /// (`None`: the next cycle starts cold), and returns the one it held
    /// ([`ClosedLoop::replace_last_solution`]): e.g. to time the same cycle repeatedly from the
    /// state of [`crate::run::linked_cycle_state`] (`benches/linked_cycle.rs`).
    pub fn replace_last_linked_solution(
        &mut self,
        solution: Option<LinkedSolution>,
    ) -> Option<LinkedSolution> {
        self.atmospheric.replace_last_solution(solution)
    }

    /// Final mass of the first linked solution (the open-loop optimum from the state after
    /// the vertical rise), kg.
    pub fn first_linked_final_mass_kg(&self) -> Option<f64> {
        self.first.as_ref().map(|f| f.solution.final_mass_kg())
    }

    /// The first linked solution of the flight.
    pub fn first_linked_solution(&self) -> Option<&FirstLinkedSolution> {
        self.first.as_ref()
    }

    /// The hand-over to the exo phase (`None` before it).
    pub fn handover(&self) -> Option<Handover> {
        self.handover
    }

    /// The setup.
    pub fn setup(&self) -> &LinkedSetup {
        self.atmospheric.phase().setup()
    }

    /// After an atmospheric cycle with an altitude junction: the exo phase for the stages from
    /// K once the first cycle has resolved K, and τ₁ as last predicted (held through the
    /// junction hold, when no cycle solves).
    fn follow_altitude_junction(&mut self) {
        let phase = self.atmospheric.phase();
        if !phase.setup().junction_resolved() {
            return;
        }
        if let Some((terminal, options)) = self.pending_exo.take() {
            let setup = phase.setup();
            let exo_phase =
                ExoPhase::new(setup.exo_vehicle.clone(), terminal, setup.endo.scales, options)
                    .with_stage_offset(setup.exo_stage_offset());
            self.exo = Some(exo_loop(exo_phase, &options));
            self.junction_stage = setup.junction_stage;
        }
        if let Some(t) = phase.altitude_junction_time_s() {
            self.junction_time_s = Some(t);
        }
    }
}

impl Guidance for LinkedGuidance {
    fn update(
        &mut self,
        t_s: f64,
        nav: &NavState,
        status: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        let input = CycleInput { nav, status };
        let exo_phase = status.stage_index > self.junction_stage
            || self.junction_time_s.is_some_and(|tau1| t_s >= tau1 - 1e-9);
        let cmd = if exo_phase {
            let Some(exo) = self.exo.as_mut() else {
                return Err(GuidanceFailure::UnsupportedState {
                    quantity: "exo phase before the altitude junction was resolved, s",
                    value: t_s,
                });
            };
            let cmd = exo.update(t_s, &input)?;
            if self.handover.is_none() {
                let before = self.last_command.as_ref().and_then(|c| c.direction.direction_at(t_s));
                let after = cmd.direction.direction_at(t_s);
                let jump = match (before, after) {
                    (Some(a), Some(b)) => angle(&a, &b),
                    _ => f64::NAN,
                };
                let back = self.atmospheric.phase().setup().endo.dcm_p_eci.transpose();
                let planned = self
                    .atmospheric
                    .last_solution()
                    .and_then(|s| s.exo.thrust_direction(t_s - s.junction_time_s))
                    .map(|u| back.apply(&u));
                let continuity = match (planned, after) {
                    (Some(a), Some(b)) => angle(&a, &b),
                    _ => f64::NAN,
                };
                self.handover = Some(Handover {
                    t_s,
                    attitude_jump_rad: jump,
                    plan_continuity_rad: continuity,
                });
            }
            cmd
        } else {
            let cmd = self.atmospheric.update(t_s, &input);
            self.follow_altitude_junction();
            let cmd = cmd?;
            if self.first.is_none()
                && let Some(solution) = self.atmospheric.last_solution()
            {
                self.first = Some(FirstLinkedSolution {
                    t_s,
                    solution: solution.clone(),
                    stage_spans: self.atmospheric.phase().stage_spans().to_vec(),
                    wall_s: self.atmospheric.cycles().last().map_or(f64::NAN, |c| c.wall_s),
                });
            }
            cmd
        };
        self.last_command = Some(cmd.clone());
        Ok(cmd)
    }
}

/// The stage burns of an endo model from `t0_s` (mass `mass_kg`) to τ₁, its phases belonging
/// to the stages `phase_stages`: the phases of one stage (cut at its booster and jettison
/// events) make one span; a staging instant belongs to the stage that ends there, the next
/// stage starts at its own initial mass.
fn stage_spans(
    model: &ascent_endo::EndoModel,
    phase_stages: &[usize],
    t0_s: f64,
    mass_kg: f64,
    tau1_s: f64,
) -> Vec<StageSpan> {
    let mut bounds = vec![t0_s];
    bounds.extend(model.staging_times_s().into_iter().filter(|t| *t > t0_s && *t < tau1_s - 1e-9));
    bounds.push(tau1_s);
    let mut spans: Vec<StageSpan> = Vec::new();
    for (j, w) in bounds.windows(2).enumerate() {
        let stage = phase_stages.get(j).copied().unwrap_or(usize::MAX);
        let end_mass_kg = model.mass_throttle(w[1]).0;
        match spans.last_mut() {
            Some(last) if last.stage == stage => {
                last.end_s = w[1];
                last.end_mass_kg = end_mass_kg;
            }
            _ => spans.push(StageSpan {
                stage,
                start_s: w[0],
                end_s: w[1],
                start_mass_kg: if j == 0 {
                    mass_kg
                } else {
                    model.phases().get(j).map_or(f64::NAN, |p| p.params().initial_mass_kg)
                },
                end_mass_kg,
            }),
        }
    }
    spans
}

/// The exo phase's closed loop with `options`' policy and injected faults.
fn exo_loop(phase: ExoPhase, options: &ExoGuidanceOptions) -> ClosedLoop<ExoPhase> {
    let l = ClosedLoop::new(phase, options.policy());
    match options.injected_faults {
        Some(f) => l.with_injected_faults(f),
        None => l,
    }
}

/// The first instant an endo trajectory's altitude above R₀ (`r0_m`, the mission Earth's
/// equatorial radius) reaches `altitude_m` (cubic Hermite in time between the nodes, with
/// ḣ = r̂ · v), s; `None` when it stays below.
fn crossing_time_s(sol: &Solution, altitude_m: f64, r0_m: f64) -> Option<f64> {
    let r0 = r0_m;
    let hd = |n: &ascent_endo::NodeSolution| {
        let r = n.position_m.norm();
        (r - r0, n.position_m.dot(&n.velocity_m_s) / r)
    };
    for w in sol.nodes.windows(2) {
        let ((h0, d0), (h1, d1)) = (hd(&w[0]), hd(&w[1]));
        if h0 >= altitude_m {
            return Some(w[0].time_s);
        }
        if h1 < altitude_m {
            continue;
        }
        let (t0, dt) = (w[0].time_s, w[1].time_s - w[0].time_s);
        let h = |s: f64| {
            let (s2, s3) = (s * s, s * s * s);
            (2.0 * s3 - 3.0 * s2 + 1.0) * h0
                + (s3 - 2.0 * s2 + s) * dt * d0
                + (-2.0 * s3 + 3.0 * s2) * h1
                + (s3 - s2) * dt * d1
        };
        let (mut lo, mut hi) = (0.0, 1.0);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if h(mid) < altitude_m {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        return Some(t0 + hi * dt);
    }
    None
}

fn angle(a: &Vector3<f64>, b: &Vector3<f64>) -> f64 {
    let c = a.dot(b) / (a.norm() * b.norm());
    c.clamp(-1.0, 1.0).acos()
}
