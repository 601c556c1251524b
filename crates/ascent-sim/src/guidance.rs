//! # Closed-loop exo-atmospheric guidance: [`ExoGuidance`]
//!
//! (The endo-atmospheric guidance is [`endo::EndoGuidance`].) Both are phases flown by the one
//! closed-loop state machine of the library, [`ascent_link::ClosedLoop`]: this module owns the
//! exo phase ([`ExoPhase`], the [`ascent_link::PhaseSolver`] seam: problem from the vehicle's
//! discrete state, warm and cold solves, the command of a solution, time to go); the cycle
//! policy (terminal hold, early hold, last good solution, failure counting, cycle records and
//! [`GuidanceStats`]) is the library's.
//!
//! The report's exo guidance in the loop (§7–8, §11): at every guidance cycle (1 Hz) the whole
//! remaining burn/coast sequence is re-solved by `ascent-exo` from the navigation state, warm
//! started from the previous cycle's solution ([`ascent_exo::solve_warm`]; a cold
//! [`ascent_exo::solve`] the first time and whenever the warm start fails), and the new
//! solution is flown until the next cycle:
//! - **thrust direction**: the primer-vector law of the solution, as a continuous function of
//!   time over the coming cycle — inside one burn the exact linear-gravity primer
//!   p_V(τ) = p_V₀ cos ωτ − p_r₀ sin(ωτ)/ω (§7.4 eq. (15)) as a [`DirectionLaw::Harmonic`]; a
//!   cycle that spans a staging (two burns) gets a [`DirectionLaw::Polyline`] sampled from the
//!   solution every [`POLYLINE_STEP_S`];
//! - **coast vs burn**: engine on in a burn arc, off in a coast, with the next ignition
//!   scheduled exactly at the end of the optimal coast (`ignition_at_s`);
//! - **cut-off**: the final burn's end `cutoff_at_s`, which the simulator applies at that exact
//!   tick.
//!
//! ## Terminal phase
//! When less than [`ExoGuidanceOptions::terminal_hold_s`] of the final burn remains, the
//! guidance stops re-solving and flies the last solution's law to its cut-off (like PEG's
//! terminal phase). As t_go → 0 the final-burn problem degenerates: the remaining burn can no
//! longer move the insertion state in every constrained direction, so the Jacobian of the
//! terminal conditions with respect to the costate and t_go tends to a singular matrix and the
//! costate (primer) becomes ill-determined; a re-solve then amplifies tiny state differences
//! into large steering and t_go changes, or fails. Measured (1 Hz, 100 Hz RK4, no hold): the
//! Mode 46 cases 39 and 41 (insertion off the apse, coast 0) solve warm down to t_go ≈ 10 s
//! with 60–170 iterations per cycle and fail every cycle from t_go ≈ 9 s on; Modes 31/41/43/51
//! (cases 9, 17, 25) solve to t_go < 1 s. Holding for the last 10 s costs nothing measurable:
//! it is open loop only over a span where the linear-gravity model error is tiny (the
//! open-loop error of a whole 330 s burn is 1–3.5 km, ascent-exo
//! `regress_open_loop_steering_under_inverse_square_gravity`, growing like t_go²): case 9
//! inserts within 0.1 mm either way, case 39 within 6 cm. Default [`DEFAULT_TERMINAL_HOLD_S`]
//! = 10 s, the value the exo crate's own closed-loop harness uses.
//!
//! In the hold neither the **cut-off instant** nor the steering is open loop. Every hold cycle
//! re-predicts the cut-off from the sensed state ([`ExoGuidanceOptions::sensed_cutoff`],
//! [`sensed_cutoff_s`]): the thrust Δv sensed over the last cycle (the velocity change minus
//! gravity) and the mass burnt give the effective exhaust speed v_e the vehicle actually has
//! (rocket equation), and the time to go is the burn that delivers the velocity still
//! missing to the planned cut-off velocity (rocket equation, t_go = (m/ṁ)(1 − e^(−Δv/v_e))).
//! Without it the cut-off comes from the thrust and mass flow the guidance models, and a
//! thrust dispersion it is not told of becomes a speed error at insertion (a 0.27 % J-2X
//! thrust error over a 10 s hold at ≈ 40 m/s² is ≈ 1 m/s; the Ares I Monte Carlo,
//! docs/monte-carlo.md). This is the velocity-to-go cut-off of explicit guidance (PEG's t_go
//! from v_go and the sensed acceleration).
//! The held steering is corrected for the same sensed thrust ([`terminal_steering`],
//! [`ExoGuidanceOptions::terminal_steering`]): a pitch correction linear in time brings the
//! predicted radius and radial speed at the sensed cut-off back to the plan's (the J-2X thrust
//! draw otherwise sets the Ares I r_f spread, ≈ 2.8 m std).
//!
//! Where the degeneration starts depends on the target: case 40 (Mode 46, γ* = −2°) lost
//! convergence at t_go ≈ 11 s before the exo-speed changes of `ascent-exo` (LU steps, the ω of
//! the arc in flight re-predicted by the warm start), and now loses it between t_go = 10 s and
//! 5 s (test `fly_case40_enters_the_terminal_phase_when_convergence_is_lost`, 5 s hold). So the
//! terminal phase also starts early when a final-burn solve fails with less than
//! [`ExoGuidanceOptions::terminal_window_s`] (default [`DEFAULT_TERMINAL_WINDOW_S`] = 30 s) to
//! go: that cycle is recorded as [`CycleKind::EarlyHold`] (counted in
//! [`GuidanceStats::n_early_hold`], not as a failure — it returns a valid command, the held
//! law) and the last good solution is flown to its cut-off. A failure earlier in the flight is
//! a failure (counted; the next cycle re-solves warm from the last good solution).
//!
//! ## Staging
//! Each cycle rebuilds the problem from the simulator's discrete state ([`VehicleStatus`]):
//! the current stage's remaining fixed burn (propellant left / ṁ), the coast still allowed,
//! the stages above with their dry masses dropped at their ignition ([`crate::setup`]). The
//! previous solution, shifted by the elapsed time, is the warm start when its remaining arcs are
//! the new problem's arcs (the exo crate checks this); otherwise the cycle starts cold.
//!
//! ## Failures
//! A cycle whose solve fails returns a [`GuidanceFailure`]: the simulator keeps flying the
//! previous command (the last good solution's law, cut-off and ignition times) and counts it;
//! the guidance counts it too ([`GuidanceStats`]) and the next cycle tries again.

use ascent_exo::{ArcKind, ExoError, ExoProblem, ExoSolution, SolverOptions, solve, solve_warm};
use ascent_frames::Scales;
use ascent_link::{ClosedLoop, CyclePolicy, PhaseSolver, SolveCounters};
use nalgebra::Vector3;
use terminal_steering::{SensedThrust, gravity_m_s2};

pub use ascent_link::{CycleKind, CycleRecord, GuidanceStats};

use crate::flight::{
    Command, DirectionLaw, FlightPhase, Guidance, GuidanceFailure, NavState, VehicleStatus,
};
use crate::setup::{CoastAfter, ExoVehicle, SequencePoint, Terminal};

/// Default terminal hold: stop re-solving when less final burn than this remains, s (module
/// doc; the `ascent-exo` preset [`ascent_exo::presets::CLOSED_LOOP_TERMINAL_HOLD_S`]).
pub const DEFAULT_TERMINAL_HOLD_S: f64 = ascent_exo::presets::CLOSED_LOOP_TERMINAL_HOLD_S;

/// Default terminal window: a failed final-burn solve with less than this to go starts the
/// terminal phase, s (module doc; the `ascent-exo` preset).
pub const DEFAULT_TERMINAL_WINDOW_S: f64 = ascent_exo::presets::CLOSED_LOOP_TERMINAL_WINDOW_S;

/// Largest change of the time to go a sensed cut-off may make, relative (0.2 = 20 %) or at
/// least [`MAX_SENSED_CUTOFF_SHIFT_S`]; a larger one means the sensed data are not a burn in
/// progress (a staging, an engine transient) and the held cut-off is kept.
pub const MAX_SENSED_CUTOFF_SHIFT_REL: f64 = 0.2;

/// See [`MAX_SENSED_CUTOFF_SHIFT_REL`], s.
pub const MAX_SENSED_CUTOFF_SHIFT_S: f64 = 2.0;

/// The held solution's final burn as the sensed cut-off needs it ([`sensed_cutoff_s`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldPlan {
    /// Planned velocity at the planned cut-off, m/s (ECI).
    pub v_cutoff_m_s: Vector3<f64>,
    /// The plan's ratio of its remaining burn's thrust Δv to the velocity it misses by its own
    /// prediction at this cycle (≥ 1 by the turning of the thrust; it also absorbs the
    /// constant-gravity approximation).
    pub delta_v_scale: f64,
    /// The time over which gravity acts in that prediction, s (the plan's time to go while
    /// the planned cut-off is ahead, the current prediction's after it).
    pub gravity_t_go_s: f64,
    /// The current cut-off prediction, s since lift-off (the planned one until re-predicted).
    pub cutoff_s: f64,
    /// Radius of the plan's cut-off state, m (the target of the terminal steering).
    pub cutoff_radius_m: f64,
    /// Radial speed of the plan's cut-off state, m/s.
    pub cutoff_radial_speed_m_s: f64,
    /// The terminal steering correction in force (`None`: the held law as planned;
    /// [`terminal_steering`]).
    pub steering: Option<terminal_steering::SteeringCorrection>,
}

impl HeldPlan {
    /// Replaces `cmd`'s direction law by the terminal steering correction of this cycle
    /// ([`terminal_steering`]): re-solved from `nav` and the `sensed` thrust where it can be,
    /// else the last one kept; the law as planned while there is none.
    fn steer(
        &mut self,
        cmd: &mut Command,
        t_s: f64,
        nav: &NavState,
        sensed: Option<&SensedThrust>,
        mu_m3_s2: f64,
    ) {
        if let Some(thrust) = sensed
            && let Some(c) = terminal_steering::solve_correction(
                nav,
                &cmd.direction,
                thrust,
                self.cutoff_s,
                self.cutoff_radius_m,
                self.cutoff_radial_speed_m_s,
                mu_m3_s2,
            )
        {
            self.steering = Some(c);
        }
        let law =
            self.steering.and_then(|c| c.corrected_law(&cmd.direction, t_s, self.cutoff_s + 1.0));
        if let Some(law) = law {
            cmd.direction = law;
        }
    }

    /// The final burn of `solution` (anchored at `t0_s`) held from `t_s` with its cut-off at
    /// `cutoff_s`, `ve_model_m_s` the exhaust speed the guidance models for the stage (`None`
    /// when the plan gives no usable ratio).
    pub fn new(
        solution: &ExoSolution,
        t0_s: f64,
        t_s: f64,
        cutoff_s: f64,
        ve_model_m_s: f64,
        mu_m3_s2: f64,
    ) -> Option<Self> {
        let at_cut = solution.state_at(cutoff_s - t0_s);
        let at_now = solution.state_at(t_s - t0_s);
        let t_go = cutoff_s - t_s;
        let w = (at_cut.v_m_s - at_now.v_m_s - gravity_m_s2(&at_now.r_m, mu_m3_s2) * t_go).norm();
        let delta_v = ve_model_m_s * (at_now.mass_kg / at_cut.mass_kg).ln();
        let delta_v_scale = delta_v / w;
        let cutoff_radius_m = at_cut.r_m.norm();
        (t_go > 0.0 && delta_v_scale.is_finite() && delta_v_scale > 0.0).then_some(Self {
            v_cutoff_m_s: at_cut.v_m_s,
            delta_v_scale,
            gravity_t_go_s: t_go,
            cutoff_s,
            cutoff_radius_m,
            cutoff_radial_speed_m_s: at_cut.r_m.dot(&at_cut.v_m_s) / cutoff_radius_m,
            steering: None,
        })
    }
}

/// The cut-off instant re-predicted from the sensed state (module doc, "Terminal phase"), s
/// since lift-off, or `None` when the two navigation samples `prev`, `now` (0.1 to 5 s apart,
/// burning in between) do not give a usable thrust Δv and mass flow, or the result moves the
/// current prediction `plan.cutoff_s` by more than the bounds above.
///
/// The thrust Δv sensed over the interval, |v₁ − v₀ − g(r̄)Δt| (inverse-square gravity of
/// `mu` at the mean position), and the mass flow ṁ = (m₀ − m₁)/Δt give the effective exhaust
/// speed v_e = Δv / ln(m₀/m₁) (the rocket equation, exact for a constant thrust). The velocity
/// still missing, w = v*(t_c) − v₁ − g(r₁) [`HeldPlan::gravity_t_go_s`], times the plan's
/// [`HeldPlan::delta_v_scale`] is the thrust Δv still to deliver; the burn that delivers
/// it lasts (m₁/ṁ)(1 − e^(−Δv/v_e)).
pub fn sensed_cutoff_s(
    prev: &NavState,
    now: &NavState,
    plan: &HeldPlan,
    mu_m3_s2: f64,
) -> Option<f64> {
    cutoff_from_sensed(now, plan, &SensedThrust::from_samples(prev, now, mu_m3_s2)?, mu_m3_s2)
}

/// [`sensed_cutoff_s`] from the thrust already sensed between the two samples.
fn cutoff_from_sensed(
    now: &NavState,
    plan: &HeldPlan,
    sensed: &SensedThrust,
    mu_m3_s2: f64,
) -> Option<f64> {
    let (ve, mdot) = (sensed.exhaust_speed_m_s, sensed.mass_flow_kg_s);
    let t_go_now = plan.cutoff_s - now.t_s;
    let g_t_go = gravity_m_s2(&now.r_eci_m, mu_m3_s2) * plan.gravity_t_go_s;
    let w = (plan.v_cutoff_m_s - now.v_eci_m_s - g_t_go).norm();
    let t_go = now.mass_kg / mdot * (1.0 - (-plan.delta_v_scale * w / ve).exp());
    let bound = (MAX_SENSED_CUTOFF_SHIFT_REL * t_go_now.abs()).max(MAX_SENSED_CUTOFF_SHIFT_S);
    (t_go.is_finite() && (t_go - t_go_now).abs() <= bound).then_some(now.t_s + t_go)
}

/// Sample spacing of a polyline direction law over a cycle that spans a staging, s.
pub const POLYLINE_STEP_S: f64 = 0.05;

/// Tolerance when locating an instant inside the solution's arcs, s.
const ARC_EPS_S: f64 = 1e-9;

/// Options of [`ExoGuidance`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExoGuidanceOptions {
    /// Solver options for every cycle.
    pub solver: SolverOptions,
    /// Final-burn time-to-go below which the last solution is held to cut-off, s.
    /// ```text
    /// finite, >= 0 (0: re-solve every cycle)
    /// ```
    pub terminal_hold_s: f64,
    /// Final-burn time-to-go below which a failed solve starts the terminal phase (instead of
    /// counting a failure and retrying), s.
    /// ```text
    /// finite, >= terminal_hold_s
    /// ```
    pub terminal_window_s: f64,
    /// Guidance period, s (the window a command's direction law must cover).
    /// ```text
    /// finite, > 0
    /// ```
    pub period_s: f64,
    /// Re-predict the cut-off instant in every terminal-hold cycle from the sensed thrust
    /// acceleration and mass flow (module doc, "Terminal phase"); off: the held solution's
    /// cut-off.
    pub sensed_cutoff: bool,
    /// Correct the held steering in every terminal-hold cycle so that the sensed thrust still
    /// reaches the plan's cut-off radius and radial speed ([`terminal_steering`]); needs
    /// `sensed_cutoff`. Off: the held law as planned.
    pub terminal_steering: bool,
    /// Guidance faults injected into the solve cycles (tests of the failure handling; `None`:
    /// none).
    pub injected_faults: Option<ascent_link::InjectedFaults>,
}

impl ExoGuidanceOptions {
    /// The `ascent-exo` closed-loop presets ([`ascent_exo::presets::closed_loop_solver`],
    /// [`DEFAULT_TERMINAL_HOLD_S`], [`DEFAULT_TERMINAL_WINDOW_S`]), 1 s cycles (§11).
    pub fn standard() -> Self {
        Self {
            solver: ascent_exo::presets::closed_loop_solver(),
            terminal_hold_s: DEFAULT_TERMINAL_HOLD_S,
            terminal_window_s: DEFAULT_TERMINAL_WINDOW_S,
            period_s: 1.0,
            sensed_cutoff: true,
            terminal_steering: true,
            injected_faults: None,
        }
    }

    /// The cycle policy: the terminal hold and window; after a failed cycle the next one starts
    /// warm from the last good solution (a cold start after every failure lands some
    /// burn–coast–burn cases on another extremal: exo case 22 lost 400 kg with every 5th cycle
    /// failing, docs/vv/adaptive.md), cold only when that warm start fails.
    pub fn policy(&self) -> CyclePolicy {
        CyclePolicy {
            terminal_hold_s: self.terminal_hold_s,
            terminal_window_s: self.terminal_window_s,
            warm_after_failure: true,
        }
    }
}

/// What one guidance cycle hands a phase in the simulator: the navigation state and the
/// vehicle's discrete state.
#[derive(Debug, Clone, Copy)]
pub struct CycleInput<'a> {
    /// Navigation state (perfect navigation).
    pub nav: &'a NavState,
    /// Discrete flight state.
    pub status: &'a VehicleStatus,
}

/// A solution and the instant its time 0 refers to.
#[derive(Debug, Clone)]
pub struct Anchored {
    /// The solution.
    pub solution: ExoSolution,
    /// Absolute time of the solution's t = 0, s since lift-off.
    pub t0_s: f64,
}

impl Anchored {
    /// The solution's cut-off, s since lift-off.
    pub fn cutoff_s(&self) -> f64 {
        self.t0_s + self.solution.final_time_s()
    }

    /// Whether `t_s` falls in the solution's last (final-burn) arc.
    fn in_final_arc(&self, t_s: f64) -> bool {
        let arcs = self.solution.arcs();
        arcs.len() == 1 || t_s - self.t0_s >= arcs.last().map_or(0.0, |x| x.start_time_s)
    }
}

/// The exo phase: the [`PhaseSolver`] of `ascent-exo` for the closed loop (module doc).
pub struct ExoPhase {
    vehicle: ExoVehicle,
    terminal: Terminal,
    options: ExoGuidanceOptions,
    scales: Scales,
    /// Simulator stage index of `vehicle.stages[0]` (0, or the first stage after the junction
    /// of a linked mission).
    stage_offset: usize,
    /// The navigation state of the last cycle (the sensed acceleration of the terminal hold).
    last_nav: Option<NavState>,
    /// The held final burn with its re-predicted cut-off (set at the first hold cycle, cleared
    /// by every solve).
    held: Option<HeldPlan>,
}

impl std::fmt::Debug for ExoPhase {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExoPhase")
            .field("vehicle", &self.vehicle)
            .field("options", &self.options)
            .finish_non_exhaustive()
    }
}

/// The closed-loop exo guidance: [`ExoPhase`] flown by [`ClosedLoop`] (module doc).
pub struct ExoGuidance {
    inner: ClosedLoop<ExoPhase>,
}

impl std::fmt::Debug for ExoGuidance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExoGuidance")
            .field("phase", self.inner.phase())
            .field("stats", self.inner.stats())
            .finish()
    }
}

impl ExoGuidance {
    /// A guidance for `vehicle` and `terminal`, non-dimensional with `scales` (all three from
    /// [`crate::setup::exo_setup`]; the scales are the mission Earth's).
    pub fn new(
        vehicle: ExoVehicle,
        terminal: Terminal,
        scales: Scales,
        options: ExoGuidanceOptions,
    ) -> Self {
        let policy = options.policy();
        let mut inner = ClosedLoop::new(ExoPhase::new(vehicle, terminal, scales, options), policy);
        if let Some(f) = options.injected_faults {
            inner = inner.with_injected_faults(f);
        }
        Self { inner }
    }

    /// Seeds the warm start with a solution whose time 0 is `t0_s` (s since lift-off), e.g. the
    /// open-loop plan from the same initial state.
    pub fn with_initial_solution(self, solution: ExoSolution, t0_s: f64) -> Self {
        Self { inner: self.inner.with_last_solution(Anchored { solution, t0_s }) }
    }

    /// Counters so far.
    pub fn stats(&self) -> &GuidanceStats {
        self.inner.stats()
    }

    /// Every cycle so far.
    pub fn cycles(&self) -> &[CycleRecord] {
        self.inner.cycles()
    }

    /// The last good solution and the absolute time (s since lift-off) of its t = 0.
    pub fn last_solution(&self) -> Option<(&ExoSolution, f64)> {
        self.inner.last_solution().map(|a| (&a.solution, a.t0_s))
    }

    /// The phase the closed loop flies.
    pub fn phase(&self) -> &ExoPhase {
        self.inner.phase()
    }
}

impl ExoPhase {
    /// The exo phase for `vehicle` and `terminal`, non-dimensional with `scales` (the mission
    /// Earth's, [`ascent_frames::Earth::scales`]).
    pub fn new(
        vehicle: ExoVehicle,
        terminal: Terminal,
        scales: Scales,
        options: ExoGuidanceOptions,
    ) -> Self {
        Self { vehicle, terminal, options, scales, stage_offset: 0, last_nav: None, held: None }
    }

    /// The same phase for a vehicle whose `stages[0]` is the simulator's stage `stage_offset`
    /// (the exo part of a linked mission, [`crate::setup::exo_vehicle_from`]).
    pub fn with_stage_offset(mut self, stage_offset: usize) -> Self {
        self.stage_offset = stage_offset;
        self
    }

    /// Where the vehicle is in its sequence, from the simulator's discrete state.
    fn point(&self, t_s: f64, status: &VehicleStatus) -> Result<SequencePoint, GuidanceFailure> {
        let n = self.vehicle.stages.len();
        let Some(k) = status.stage_index.checked_sub(self.stage_offset) else {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "stage index before the exo phase",
                value: status.stage_index as f64,
            });
        };
        if k >= n {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "stage index",
                value: k as f64,
            });
        }
        match status.phase {
            FlightPhase::Burning => {
                let mdot = self.vehicle.stages[k].mass_flow_kg_s;
                Ok(SequencePoint::Burning {
                    stage: k,
                    remaining_s: (status.core_propellant_kg / mdot).max(0.0),
                })
            }
            FlightPhase::BurnedOut { .. } => {
                Ok(SequencePoint::Burning { stage: k, remaining_s: 0.0 })
            }
            FlightPhase::Coasting {
                next_stage: next_sim_stage,
                earliest_ignition_s,
                latest_ignition_s,
                guidance_chooses,
            } => {
                let next_stage = next_sim_stage.saturating_sub(self.stage_offset);
                if !guidance_chooses {
                    return Err(GuidanceFailure::UnsupportedState {
                        quantity: "coast not chosen by the guidance, before stage",
                        value: next_stage as f64,
                    });
                }
                let remaining_max_s = match latest_ignition_s {
                    Some(l) => l - t_s,
                    None => {
                        // Free coasts start at staging with min_duration 0 (setup.rs), so
                        // the earliest ignition is the coast start.
                        let max = match next_stage
                            .checked_sub(1)
                            .map(|p| self.vehicle.stages[p].coast_after)
                        {
                            Some(CoastAfter::Free { max_duration_s }) => max_duration_s,
                            _ => 0.0,
                        };
                        max - (t_s - earliest_ignition_s)
                    }
                };
                Ok(SequencePoint::Coasting {
                    next_stage,
                    remaining_max_s: remaining_max_s.max(0.0),
                })
            }
            FlightPhase::Finished => Err(GuidanceFailure::UnsupportedState {
                quantity: "finished flight at t_s",
                value: t_s,
            }),
        }
    }

    /// The command that flies `a` from `t_s` for one cycle (module doc).
    pub fn command(&self, a: &Anchored, t_s: f64) -> Result<Command, GuidanceFailure> {
        let sol = &a.solution;
        let arcs = sol.arcs();
        let tau = (t_s - a.t0_s).max(0.0);
        let k = arcs
            .iter()
            .rposition(|x| {
                x.start_time_s <= tau + ARC_EPS_S
                    && (x.duration_s > 0.0 || x.start_time_s + ARC_EPS_S >= tau)
            })
            .unwrap_or(0);
        let last = arcs.len() - 1;
        let window_end = tau + self.options.period_s;
        // Burns overlapping [tau, window_end].
        let burns: Vec<usize> = (k..arcs.len())
            .filter(|&j| {
                let x = &arcs[j];
                x.kind == ArcKind::Burn
                    && x.start_time_s < window_end
                    && (x.start_time_s + x.duration_s > tau || j == last)
            })
            .collect();
        let direction = match burns.as_slice() {
            [] => {
                // A coast longer than the cycle: hold the attitude of the next burn's start.
                let next = (k..arcs.len()).find(|&j| arcs[j].kind == ArcKind::Burn).unwrap_or(last);
                self.harmonic(a, next, arcs[next].start_time_s)?
            }
            [j] => self.harmonic(a, *j, tau.max(arcs[*j].start_time_s))?,
            _ => self.polyline(a, tau, window_end)?,
        };
        let engine_on = arcs[k].kind == ArcKind::Burn;
        let mut cmd =
            if engine_on { Command::burn(direction, 1.0) } else { Command::coast(direction) };
        if k == last {
            cmd = cmd.with_cutoff_at(a.cutoff_s());
        }
        // Ignition after the coast that follows (or is) the current arc.
        let coast = (k..arcs.len()).find(|&j| arcs[j].kind == ArcKind::Coast);
        if let Some(c) = coast
            && c + 1 < arcs.len()
            && (c == k || c == k + 1)
        {
            cmd = cmd.with_ignition_at(a.t0_s + arcs[c + 1].start_time_s);
        }
        Ok(cmd)
    }

    /// The exact primer law of burn arc `j` referenced at solution time `tau` (§7.4 eq. (15)).
    fn harmonic(&self, a: &Anchored, j: usize, tau: f64) -> Result<DirectionLaw, GuidanceFailure> {
        let sol = &a.solution;
        let arc = &sol.arcs()[j];
        let tau = tau.clamp(arc.start_time_s, arc.start_time_s + arc.duration_s);
        let p = sol.state_at(tau);
        let time_s = self.scales.time_s();
        let omega_nd = (arc.reference_radius_m / self.scales.length_m()).powf(-1.5);
        let law = DirectionLaw::Harmonic {
            t0_s: a.t0_s + tau,
            a: p.primer_nd,
            b: -p.p_r_nd / time_s,
            omega_rad_s: omega_nd / time_s,
        };
        law.validate().map_err(GuidanceFailure::from)?;
        Ok(law)
    }

    /// The solution's thrust direction sampled over [tau, tau_end] (burn instants only).
    fn polyline(
        &self,
        a: &Anchored,
        tau: f64,
        tau_end: f64,
    ) -> Result<DirectionLaw, GuidanceFailure> {
        let n = ((tau_end - tau) / POLYLINE_STEP_S).ceil() as usize + 1;
        let mut times_s = Vec::with_capacity(n);
        let mut directions_eci: Vec<Vector3<f64>> = Vec::with_capacity(n);
        for i in 0..=n {
            let t = tau + i as f64 * POLYLINE_STEP_S;
            if let Some(u) = a.solution.thrust_direction(t) {
                times_s.push(a.t0_s + t);
                directions_eci.push(u);
            }
        }
        let law = DirectionLaw::Polyline { times_s, directions_eci };
        law.validate().map_err(GuidanceFailure::from)?;
        Ok(law)
    }
}

/// The exo solver's error as a guidance failure.
fn exo_failure(e: ExoError) -> GuidanceFailure {
    match e {
        ExoError::NotConverged { n_iterations, residual_norm, .. } => {
            GuidanceFailure::NotConverged { n_iterations, residual_norm }
        }
        other => GuidanceFailure::Solver { solver: "ascent-exo", message: other.to_string() },
    }
}

impl PhaseSolver for ExoPhase {
    type Input<'a> = CycleInput<'a>;
    type Problem = ExoProblem;
    type Solution = Anchored;

    fn problem(&mut self, t_s: f64, input: &CycleInput<'_>) -> Result<ExoProblem, GuidanceFailure> {
        let point = self.point(t_s, input.status)?;
        let nav = input.nav;
        self.last_nav = Some(*nav);
        self.held = None;
        self.vehicle
            .problem_from(nav.r_eci_m, nav.v_eci_m_s, nav.mass_kg, point, &self.scales)
            .map_err(exo_failure)
    }

    fn solve_warm(
        &mut self,
        t_s: f64,
        _input: &CycleInput<'_>,
        problem: &ExoProblem,
        last: &Anchored,
    ) -> Result<Anchored, GuidanceFailure> {
        let opts = &self.options.solver;
        solve_warm(problem, &*self.terminal, &last.solution, t_s - last.t0_s, opts)
            .map(|solution| Anchored { solution, t0_s: t_s })
            .map_err(exo_failure)
    }

    fn solve_cold(
        &mut self,
        t_s: f64,
        _input: &CycleInput<'_>,
        problem: &ExoProblem,
        _last: Option<&Anchored>,
    ) -> Result<Anchored, GuidanceFailure> {
        solve(problem, &*self.terminal, &self.options.solver)
            .map(|solution| Anchored { solution, t0_s: t_s })
            .map_err(exo_failure)
    }

    fn accept(&self, a: &Anchored) -> Result<(), GuidanceFailure> {
        let d = a.solution.final_burn_duration_s();
        if !(d.is_finite() && d > 0.0) {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "final burn duration (s)",
                value: d,
            });
        }
        Ok(())
    }

    fn command(&self, a: &Anchored, t_s: f64, _hold: bool) -> Result<Command, GuidanceFailure> {
        ExoPhase::command(self, a, t_s)
    }

    /// The held solution's command, its cut-off re-predicted from the sensed state
    /// ([`ExoGuidanceOptions::sensed_cutoff`]).
    fn hold_command(
        &mut self,
        a: &Anchored,
        t_s: f64,
        input: &CycleInput<'_>,
    ) -> Result<Command, GuidanceFailure> {
        let mut cmd = ExoPhase::command(self, a, t_s)?;
        let burning = input.status.phase == FlightPhase::Burning && input.status.engine_on;
        if self.options.sensed_cutoff
            && burning
            && let Some(planned_cut) = cmd.cutoff_at_s
        {
            let mu = self.scales.accel_m_s2() * self.scales.length_m().powi(2);
            // The plan's own ratio at this instant while its cut-off is ahead; after it the
            // last ratio (→ 1 as the burn ends) and the current prediction's time to go.
            let stage = self.vehicle.stages.last();
            let ve_model = stage.map_or(f64::NAN, |s| s.thrust_newton / s.mass_flow_kg_s);
            match HeldPlan::new(&a.solution, a.t0_s, t_s, planned_cut, ve_model, mu) {
                Some(fresh) => {
                    let (cutoff_s, steering) =
                        self.held.map_or((fresh.cutoff_s, None), |h| (h.cutoff_s, h.steering));
                    self.held = Some(HeldPlan { cutoff_s, steering, ..fresh });
                }
                None => {
                    if let Some(h) = self.held.as_mut() {
                        h.gravity_t_go_s = (h.cutoff_s - t_s).max(0.0);
                    }
                }
            }
            if let Some(held) = self.held.as_mut() {
                let sensed =
                    self.last_nav.and_then(|prev| SensedThrust::from_samples(&prev, input.nav, mu));
                if let Some(s) = &sensed
                    && let Some(t) = cutoff_from_sensed(input.nav, held, s, mu)
                {
                    held.cutoff_s = t;
                }
                if held.cutoff_s > t_s {
                    if self.options.terminal_steering {
                        held.steer(&mut cmd, t_s, input.nav, sensed.as_ref(), mu);
                    }
                    cmd = cmd.with_cutoff_at(held.cutoff_s);
                } else {
                    // The burn is due to end already: cut off now.
                    cmd.engine_on = false;
                    cmd.cutoff_at_s = None;
                }
            }
        }
        self.last_nav = Some(*input.nav);
        Ok(cmd)
    }

    fn cutoff_s(&self, a: &Anchored) -> f64 {
        a.cutoff_s()
    }

    /// The terminal phase applies in the final burn of the last stage.
    fn time_to_go_s(&self, a: &Anchored, t_s: f64, input: &CycleInput<'_>) -> Option<f64> {
        let final_stage = input.status.is_last_stage && input.status.phase == FlightPhase::Burning;
        (final_stage && a.in_final_arc(t_s)).then(|| a.cutoff_s() - t_s)
    }

    fn counters(&self, a: &Anchored) -> SolveCounters {
        let stats = a.solution.stats();
        SolveCounters { n_iterations: stats.n_iterations, residual_norm: stats.residual_norm }
    }
}

impl Guidance for ExoGuidance {
    fn update(
        &mut self,
        t_s: f64,
        nav: &NavState,
        status: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        self.inner.update(t_s, &CycleInput { nav, status })
    }
}

pub mod endo;
pub mod linked;
pub mod terminal_steering;

pub use endo::{
    AttitudeLaw, DEFAULT_ENDO_ATTITUDE, DEFAULT_ENDO_TERMINAL_HOLD_S,
    DEFAULT_ENDO_TERMINAL_WINDOW_S, EndoGuidance, EndoGuidanceOptions, EndoPhase, VerticalRise,
    vertical_command,
};

#[cfg(test)]
mod tests;
