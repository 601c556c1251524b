//! # Closed-loop endo-atmospheric guidance: [`EndoGuidance`]
//!
//! The report's atmospheric optimal guidance in the loop (§4–6, §6.3): the vehicle rises
//! vertically from the pad for the mission's `vertical_rise_s` (thrust along the local
//! vertical), then at every guidance cycle (1 Hz) the whole remaining ascent to insertion is
//! re-solved by `ascent-endo` from the navigation state, with the mission's 30 nodes:
//! - **first cycle, cold**: the §5.4 vacuum guess, density continuation ε = 0 → 1 and the
//!   final-time secant of §6.1 ([`ascent_endo::solve_free_final_time`] with `Start::Cold`,
//!   t_f guesses from [`crate::setup::endo::COLD_FINAL_TIME_OFFSETS_S`]);
//! - **later cycles, warm**: the previous solution re-meshed onto [t, t_f] (ε = 1 directly,
//!   §5.4 last sentence) and t_f solved with Y in one bordered Newton run from the previous
//!   t_f (`Start::Warm`, [`ascent_endo::FinalTimeMethod::Bordered`]; the secant if that run
//!   fails); if the warm solve fails it is retried on a mesh with one more interval
//!   ([`EndoGuidanceOptions::mesh_retries`], default 2), then a cold solve is tried in the
//!   same cycle;
//! - **model**: rebuilt every cycle from the current mass ([`EndoSetup::model`]): the q ≤ q_max
//!   feedback throttles below the prescribed schedule, so the flown mass drifts from the one the
//!   previous solution assumed;
//! - **attitude**: the solution's body axis 1_b at its nodes (plumbline → ECI with T_EPᵀ), as a
//!   [`DirectionLaw::Polyline`] ([`AttitudeLaw::Nodes`]), or the first node's 1_b held over the
//!   cycle ([`AttitudeLaw::FirstNode`], the report's literal "first data … as the guidance
//!   commands", §6.3), or the node polyline with a |qα| load-relief limiter
//!   ([`AttitudeLaw::NodesLimited`], the default), or either of the air-relative laws that fly
//!   the planned α about the sensed air-relative velocity with the same limiter
//!   ([`AttitudeLaw::AirRelative`], [`AttitudeLaw::NormalForce`]; "Winds" below);
//! - **throttle**: not a per-cycle value but the setup's [`crate::flight::ThrottleLaw`] (η_prb,
//!   the T ≤ 4 g limit of eq. (42) and the q ≤ q_max feedback of eqs. (49)–(52)), evaluated by
//!   the simulator at every integration step;
//! - **cut-off**: the solution's t_f, applied by the simulator at that exact tick (insertion).
//!
//! ## Terminal phase
//! As t_go → 0 the fixed-t_f problems of the secant degenerate like the exo ones (the
//! remaining flight can no longer move the final state in every constrained direction and the
//! costates become ill-determined), so the guidance stops re-solving when less than
//! [`EndoGuidanceOptions::terminal_hold_s`] remains and flies the last solution's attitude
//! polyline to its cut-off. A solve that fails with less than
//! [`EndoGuidanceOptions::terminal_window_s`] to go starts the terminal phase early
//! ([`CycleKind::EarlyHold`], not a failure). See the crate docs for the measured values.
//!
//! ## Failures
//! A failed cycle returns a [`GuidanceFailure`]: the simulator keeps flying the previous
//! command (the last good solution's attitude polyline, cut-off and throttle law) and counts
//! it; the next cycle warm-starts from the last good solution again.
//!
//! ## Measured
//! The calm and wind flights of the three X-33 missions are generated in `docs/vv/endo.md`
//! (`cargo xtask vv endo`, in CI with `--check`). The first measurements and the
//! investigations behind the choices below are recorded in `docs/endo-closed-loop.md`.
//!
//! ## Winds
//! The default attitude law is [`AttitudeLaw::NodesLimited`] ([`DEFAULT_ENDO_ATTITUDE`]): the
//! planned body axis 1_b (the node polyline), turned towards the *sensed* air-relative
//! velocity by a load-relief limiter only where the sensed |qα| would exceed Q_α, at every
//! derivative evaluation ([`crate::flight::AirRelativeAttitude`],
//! [`crate::flight::AlphaBlend::Planned`]). The told wind is the pair's smoothed profile
//! resampled to 1 km ([`crate::setup::endo::GUIDANCE_WIND_STEP_M`], the AD Jacobian with the
//! wind's second derivatives,
//! [`crate::setup::endo::EndoSetup::final_time_options`]), **corrected every cycle by the wind
//! the vehicle senses** ([`EndoGuidanceOptions::wind_estimate`], default on): a Kalman filter
//! over altitude estimates the short and persistent parts of the sensed − told difference
//! (two Matérn-3/2 processes fitted to the library's pairs, below and above 6 km), and the plan
//! flies the told profile plus the filter's prediction above the vehicle
//! ([`crate::setup::sensed_wind`]). Perfect air data are assumed, as the navigation is
//! perfect. The closed-loop solves run on a graded mesh, twice the nodes per second before
//! 150 s ([`crate::setup::endo::CLOSED_LOOP_MESH_GRADING`]). Why this law, the estimate and the
//! grading (each alternative was flown over the 30 wind flights): `docs/endo-closed-loop.md`.
use ascent_endo::{EndoError, Solution, WindField};
use ascent_link::{ClosedLoop, CyclePolicy, PhaseSolver, SolveCounters};
use nalgebra::Vector3;

use super::{CycleInput, CycleKind, CycleRecord, GuidanceStats};
use crate::flight::{
    AirRelativeAttitude, AlphaBlend, Command, DirectionLaw, FlightPhase, Guidance, GuidanceFailure,
    NavState, ThrottleLaw, VehicleStatus,
};
use crate::setup::EndoSetup;
use crate::setup::sensed_wind::{BandedDifferenceModel, WindEstimator};

/// Default terminal hold of the endo guidance, s (module doc; the `ascent-endo` preset
/// [`ascent_endo::presets::CLOSED_LOOP_TERMINAL_HOLD_S`]).
pub const DEFAULT_ENDO_TERMINAL_HOLD_S: f64 = ascent_endo::presets::CLOSED_LOOP_TERMINAL_HOLD_S;

/// Default terminal window of the endo guidance, s (the `ascent-endo` preset).
pub const DEFAULT_ENDO_TERMINAL_WINDOW_S: f64 = ascent_endo::presets::CLOSED_LOOP_TERMINAL_WINDOW_S;

/// Default warm retries on a shifted mesh ([`EndoGuidanceOptions::mesh_retries`], the
/// `ascent-endo` preset).
pub const DEFAULT_MESH_RETRIES: usize = ascent_endo::presets::CLOSED_LOOP_MESH_RETRIES;

/// The default attitude law of the endo guidance (module doc "Winds": with the wind estimate,
/// the one that flies all the told ≠ flown wind pairs).
pub const DEFAULT_ENDO_ATTITUDE: AttitudeLaw = AttitudeLaw::NodesLimited;

/// How the attitude command is built from a solution.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum AttitudeLaw {
    /// The solution's 1_b at all its nodes, linearly interpolated (the report's law, §6.3,
    /// flown as a polyline).
    Nodes,
    /// The first node's 1_b, held until the next cycle (§6.3 literally).
    FirstNode,
    /// The nodes' angle of attack flown about the vehicle's sensed air-relative velocity, with
    /// the |qα| ≤ Q_α load-relief limiter ([`crate::flight::AirRelativeAttitude`], module doc
    /// "Winds"): the planned 1_b and V̂_r at the nodes, linearly interpolated. The terminal
    /// hold flies the node polyline of 1_b.
    AirRelative,
    /// Between [`AttitudeLaw::Nodes`] and [`AttitudeLaw::AirRelative`]: the body axis turns
    /// from the planned 1_b towards the planned α about the sensed air-relative velocity by the
    /// weight N_α/(T − A + N_α) that keeps the planned normal specific force to first order,
    /// with the same limiter ([`crate::flight::AlphaBlend::NormalForce`]).
    NormalForce,
    /// The planned 1_b at the nodes ([`AttitudeLaw::Nodes`]) with the |qα| ≤ Q_α load-relief
    /// limiter of the air-relative laws ([`crate::flight::AlphaBlend::Planned`]): the body axis
    /// is turned towards the sensed air-relative velocity only where the sensed |qα| would
    /// exceed Q_α. The default ([`DEFAULT_ENDO_ATTITUDE`]).
    NodesLimited,
}

/// Options of [`EndoGuidance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EndoGuidanceOptions {
    /// Time to go below which the last solution is held to cut-off, s.
    /// ```text
    /// finite, >= 0
    /// ```
    pub terminal_hold_s: f64,
    /// Time to go below which a failed solve starts the terminal phase, s.
    /// ```text
    /// finite, >= terminal_hold_s
    /// ```
    pub terminal_window_s: f64,
    /// Attitude command.
    pub attitude: AttitudeLaw,
    /// Mesh intervals of the closed-loop solves (`None`: the mission's `guidance.nodes`).
    pub nodes: Option<usize>,
    /// Warm retries with one more mesh interval each before a cold start (module doc).
    pub mesh_retries: usize,
    /// Correct the told wind with the sensed one every cycle: the Kalman estimate of the
    /// sensed − told difference ([`crate::setup::sensed_wind::WindEstimator`], module doc
    /// "Winds"). Without a wind (calm missions) there is nothing to sense and it has no effect.
    pub wind_estimate: bool,
    /// Guidance faults injected into the solve cycles (tests of the failure handling; `None`:
    /// none).
    pub injected_faults: Option<ascent_link::InjectedFaults>,
}

impl EndoGuidanceOptions {
    /// [`DEFAULT_ENDO_TERMINAL_HOLD_S`], [`DEFAULT_ENDO_TERMINAL_WINDOW_S`],
    /// [`DEFAULT_ENDO_ATTITUDE`], the mission's nodes, [`DEFAULT_MESH_RETRIES`], the wind
    /// estimate on.
    pub fn standard() -> Self {
        Self {
            terminal_hold_s: DEFAULT_ENDO_TERMINAL_HOLD_S,
            terminal_window_s: DEFAULT_ENDO_TERMINAL_WINDOW_S,
            attitude: DEFAULT_ENDO_ATTITUDE,
            nodes: None,
            mesh_retries: DEFAULT_MESH_RETRIES,
            wind_estimate: true,
            injected_faults: None,
        }
    }

    /// The cycle policy: the terminal hold and window; a cycle after a failed one starts warm
    /// from the last good solution.
    pub fn policy(&self) -> CyclePolicy {
        CyclePolicy {
            terminal_hold_s: self.terminal_hold_s,
            terminal_window_s: self.terminal_window_s,
            warm_after_failure: true,
        }
    }
}

/// The vertical-rise command: thrust along the local (geocentric) vertical of the current
/// position, with the throttle law `law`.
pub fn vertical_command(nav: &NavState, law: ThrottleLaw) -> Command {
    Command::burn(DirectionLaw::fixed(nav.r_eci_m), law.prescribed).with_throttle_law(law)
}

/// A guidance that only flies the vertical rise (used by the open-loop plan to reach the state
/// where the optimal guidance starts).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VerticalRise {
    /// The throttle law.
    pub law: ThrottleLaw,
}

impl Guidance for VerticalRise {
    fn update(
        &mut self,
        _t_s: f64,
        nav: &NavState,
        _status: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        Ok(vertical_command(nav, self.law))
    }
}

/// The endo phase: the [`PhaseSolver`] of `ascent-endo` for the closed loop (module doc).
pub struct EndoPhase {
    setup: EndoSetup,
    /// The wind the guidance is told before any sensed update.
    told_wind: std::sync::Arc<dyn ascent_endo::WindField>,
    /// The wind the vehicle flies, as its air data sense it, and the estimate of the sensed −
    /// told difference (`None`: calm or no estimate).
    sensing: Option<(ascent_endo::ProfileWind, WindEstimator)>,
    options: EndoGuidanceOptions,
    /// Secant iterations of the solved cycles (parallel to their records).
    secant_iterations: Vec<usize>,
}

impl std::fmt::Debug for EndoPhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EndoPhase")
            .field("setup", &self.setup)
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

/// The closed-loop endo guidance: [`EndoPhase`] flown by [`ClosedLoop`] (module doc).
pub struct EndoGuidance {
    inner: ClosedLoop<EndoPhase>,
}

impl std::fmt::Debug for EndoGuidance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("EndoGuidance")
            .field("phase", self.inner.phase())
            .field("stats", self.inner.stats())
            .finish_non_exhaustive()
    }
}

fn endo_failure(e: EndoError) -> GuidanceFailure {
    match e {
        EndoError::NotConverged { iterations, residual_norm, .. } => {
            GuidanceFailure::NotConverged { n_iterations: iterations, residual_norm }
        }
        other => GuidanceFailure::Solver { solver: "ascent-endo", message: other.to_string() },
    }
}

impl EndoGuidance {
    /// A guidance for the mission set up in `setup` ([`crate::setup::endo_setup`]).
    pub fn new(setup: EndoSetup, options: EndoGuidanceOptions) -> Self {
        let policy = options.policy();
        let mut inner = ClosedLoop::new(EndoPhase::new(setup, options), policy);
        if let Some(f) = options.injected_faults {
            inner = inner.with_injected_faults(f);
        }
        Self { inner }
    }

    /// Counters so far (vertical-rise cycles are not guidance cycles and are not counted).
    pub fn stats(&self) -> &GuidanceStats {
        self.inner.stats()
    }

    /// Every guidance cycle after the vertical rise.
    pub fn cycles(&self) -> &[CycleRecord] {
        self.inner.cycles()
    }

    /// Final-time secant iterations of each solved (warm or cold) cycle, in order.
    pub fn secant_iterations(&self) -> &[usize] {
        &self.inner.phase().secant_iterations
    }

    /// The last good solution.
    pub fn last_solution(&self) -> Option<&Solution> {
        self.inner.last_solution()
    }

    /// The setup.
    pub fn setup(&self) -> &EndoSetup {
        &self.inner.phase().setup
    }

    /// The phase the closed loop flies.
    pub fn phase(&self) -> &EndoPhase {
        self.inner.phase()
    }
}

impl EndoPhase {
    /// The endo phase for the mission set up in `setup`.
    pub fn new(setup: EndoSetup, options: EndoGuidanceOptions) -> Self {
        let told_wind = setup.guidance_wind.clone();
        let sensing = setup.wind.as_ref().filter(|_| options.wind_estimate).map(|w| {
            let sensed = ascent_endo::ProfileWind {
                profile: w.pair.actual.clone(),
                pole_unit: setup.north_p,
                surface_radius_m: setup.surface_radius_m,
            };
            (sensed, WindEstimator::new(BandedDifferenceModel::ksc_february()))
        });
        Self { told_wind, sensing, setup, options, secant_iterations: Vec::new() }
    }

    /// The setup.
    pub fn setup(&self) -> &EndoSetup {
        &self.setup
    }

    pub(super) fn n_intervals(&self) -> usize {
        self.options.nodes.unwrap_or(self.setup.nodes)
    }

    /// The vertical-rise command.
    fn vertical(&self, nav: &NavState) -> Command {
        vertical_command(nav, self.setup.throttle_law)
    }

    /// Observes the sensed − told wind difference at the vehicle and plans with the told wind
    /// corrected by the estimate (module doc "Winds"; perfect air data: the sensed wind is the
    /// flown profile at the vehicle).
    fn update_told_wind(&mut self, nav: &NavState) {
        let Some((sensed, est)) = self.sensing.as_mut() else { return };
        let r_p = self.setup.dcm_p_eci.apply(&nav.r_eci_m);
        let d = sensed.wind(&r_p).velocity_m_s - self.told_wind.wind(&r_p).velocity_m_s;
        est.observe(r_p.norm() - self.setup.surface_radius_m, &d);
        self.setup.guidance_wind =
            est.corrected(self.told_wind.clone(), self.setup.surface_radius_m);
    }

    /// The command that flies `sol` from `t_s` (module doc).
    fn command(&self, sol: &Solution, t_s: f64, hold: bool) -> Result<Command, GuidanceFailure> {
        let attitude = if hold { AttitudeLaw::Nodes } else { self.options.attitude };
        let law = self.setup.throttle_law;
        endo_command(&self.setup, sol, t_s, attitude, law, Some(sol.final_time_s()))
    }
}

/// The command that flies the endo solution `sol` from `t_s` with the attitude law
/// `attitude` and the throttle law `law`, cut off at `cutoff_s` (module doc; the endo phase
/// and the atmospheric part of the linked phase).
pub(crate) fn endo_command(
    setup: &EndoSetup,
    sol: &Solution,
    t_s: f64,
    attitude: AttitudeLaw,
    law: ThrottleLaw,
    cutoff_s: Option<f64>,
) -> Result<Command, GuidanceFailure> {
    let back = setup.dcm_p_eci.transpose();
    let to_eci = |u: &Vector3<f64>| back.apply(u);
    let polyline = |f: &dyn Fn(&ascent_endo::NodeSolution) -> Vector3<f64>| {
        let mut times_s = Vec::with_capacity(sol.nodes.len());
        let mut directions_eci = Vec::with_capacity(sol.nodes.len());
        for n in &sol.nodes {
            if times_s.last().is_some_and(|&t| n.time_s <= t) {
                continue;
            }
            times_s.push(n.time_s);
            directions_eci.push(to_eci(&f(n)));
        }
        DirectionLaw::Polyline { times_s, directions_eci }
    };
    let direction = match attitude {
        AttitudeLaw::Nodes
        | AttitudeLaw::AirRelative
        | AttitudeLaw::NormalForce
        | AttitudeLaw::NodesLimited => polyline(&|n| n.one_b),
        AttitudeLaw::FirstNode => {
            let first = sol.nodes.iter().rev().find(|n| n.time_s <= t_s + 1e-9);
            let n = first.unwrap_or(&sol.nodes[0]);
            DirectionLaw::fixed(to_eci(&n.one_b))
        }
    };
    direction.validate().map_err(GuidanceFailure::from)?;
    let mut cmd = Command::burn(direction, law.prescribed).with_throttle_law(law);
    if let Some(c) = cutoff_s {
        cmd = cmd.with_cutoff_at(c);
    }
    let blend = match attitude {
        AttitudeLaw::AirRelative => AlphaBlend::Alpha,
        AttitudeLaw::NormalForce => AlphaBlend::NormalForce,
        AttitudeLaw::NodesLimited => AlphaBlend::Planned,
        AttitudeLaw::Nodes | AttitudeLaw::FirstNode => return Ok(cmd),
    };
    let air = AirRelativeAttitude {
        planned_v_rel: polyline(&|n| planned_v_rel_p(setup, n)),
        q_alpha_limit_pa_rad: setup.q_alpha_limit_pa_rad,
        blend,
    };
    air.validate().map_err(GuidanceFailure::from)?;
    Ok(cmd.with_air_relative(air))
}

/// The air-relative velocity an endo solution plans at node `n` with the told wind,
/// V − ω_E × r − V_w (§4.4 eq. (14)), plumbline frame, m/s.
pub(crate) fn planned_v_rel_p(setup: &EndoSetup, n: &ascent_endo::NodeSolution) -> Vector3<f64> {
    let w = setup.guidance_wind.wind(&n.position_m).velocity_m_s;
    n.velocity_m_s - setup.earth_rotation_p_rad_s.cross(&n.position_m) - w
}

impl PhaseSolver for EndoPhase {
    type Input<'a> = CycleInput<'a>;
    type Problem = ();
    type Solution = Solution;

    /// The sensed wind is observed at every call; the vertical rise and a core that does not
    /// burn are answered without the cycle policy.
    fn before_cycle(
        &mut self,
        t_s: f64,
        input: &CycleInput<'_>,
    ) -> Option<Result<Command, GuidanceFailure>> {
        // The air data are sensed from lift-off, the vertical rise included.
        self.update_told_wind(input.nav);
        if t_s < self.setup.vertical_rise_s - 1e-9 {
            return Some(Ok(self.vertical(input.nav)));
        }
        if input.status.phase != FlightPhase::Burning {
            return Some(Err(GuidanceFailure::UnsupportedState {
                quantity: "engine not burning at t_s",
                value: t_s,
            }));
        }
        None
    }

    fn problem(&mut self, _t_s: f64, _input: &CycleInput<'_>) -> Result<(), GuidanceFailure> {
        Ok(())
    }

    /// The previous solution re-meshed onto [t, t_f], retried on meshes with more intervals
    /// ([`EndoGuidanceOptions::mesh_retries`]).
    fn solve_warm(
        &mut self,
        t_s: f64,
        input: &CycleInput<'_>,
        _problem: &(),
        prev: &Solution,
    ) -> Result<Solution, GuidanceFailure> {
        let n = self.n_intervals();
        let nav = input.nav;
        let (r, v, m) = (&nav.r_eci_m, &nav.v_eci_m_s, nav.mass_kg);
        if prev.final_time_s() <= t_s {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "last solution's final time before t_s",
                value: prev.final_time_s(),
            });
        }
        let mut last_error = None;
        for k in 0..=self.options.mesh_retries {
            match self.setup.solve_warm(prev, t_s, r, v, m, self.setup.closed_loop_mesh(n + k)) {
                Ok(s) => return Ok(s),
                Err(e) => last_error = Some(e),
            }
        }
        Err(last_error.map_or(
            GuidanceFailure::UnsupportedState { quantity: "mesh retries", value: 0.0 },
            endo_failure,
        ))
    }

    /// A cold retry mid-flight starts the t_f search at the last good solution's t_f.
    fn solve_cold(
        &mut self,
        t_s: f64,
        input: &CycleInput<'_>,
        _problem: &(),
        last: Option<&Solution>,
    ) -> Result<Solution, GuidanceFailure> {
        let n = self.n_intervals();
        let nav = input.nav;
        let hint = last.map(Solution::final_time_s).filter(|&tf| tf > t_s);
        self.setup
            .solve_cold(
                t_s,
                &nav.r_eci_m,
                &nav.v_eci_m_s,
                nav.mass_kg,
                input.status.core_propellant_kg,
                self.setup.closed_loop_mesh(n),
                hint,
            )
            .map_err(endo_failure)
    }

    fn command(&self, sol: &Solution, t_s: f64, hold: bool) -> Result<Command, GuidanceFailure> {
        EndoPhase::command(self, sol, t_s, hold)
    }

    fn cutoff_s(&self, sol: &Solution) -> f64 {
        sol.final_time_s()
    }

    fn time_to_go_s(&self, sol: &Solution, t_s: f64, _input: &CycleInput<'_>) -> Option<f64> {
        Some(sol.final_time_s() - t_s)
    }

    fn counters(&self, sol: &Solution) -> SolveCounters {
        SolveCounters {
            n_iterations: sol.counters.newton_iterations,
            residual_norm: sol.newton.residual_norm,
        }
    }

    fn on_solved(
        &mut self,
        _t_s: f64,
        _input: &CycleInput<'_>,
        sol: &Solution,
        _kind: CycleKind,
        _last: Option<&Solution>,
    ) {
        self.secant_iterations.push(sol.counters.final_time_iterations);
    }
}

impl Guidance for EndoGuidance {
    fn update(
        &mut self,
        t_s: f64,
        nav: &NavState,
        status: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        self.inner.update(t_s, &CycleInput { nav, status })
    }
}
