//! # Closed-loop exo-atmospheric guidance: [`ExoGuidance`]
//!
//! (The endo-atmospheric guidance is [`endo::EndoGuidance`]; it shares the cycle records and
//! counters defined here, [`CycleRecord`] and [`GuidanceStats`].)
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
//! Where the degeneration starts depends on the target: case 40 (Mode 46, γ* = −2°) lost
//! convergence at t_go ≈ 11 s before the exo-speed changes of `ascent-exo` (LU steps, the ω of
//! the arc in flight re-predicted by the warm start), and now loses it between t_go = 10 s and
//! 5 s (test `fly_case40_enters_the_terminal_phase_when_convergence_is_lost`, 5 s hold). So the
//! terminal phase also starts early when a final-burn solve fails with less than
//! [`ExoGuidanceOptions::terminal_window_s`] (default [`DEFAULT_TERMINAL_WINDOW_S`] = 30 s) to
//! go: that cycle is recorded as [`CycleKind::EarlyHold`] (counted in
//! [`GuidanceStats::n_early_hold`], not as a failure — it returns a valid command, the held
//! law) and the last good solution is flown to its cut-off. A failure earlier in the flight is
//! a failure (counted, retried cold next cycle).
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

use std::time::Instant;

use ascent_exo::{ArcKind, ExoError, ExoSolution, SolverOptions, solve, solve_warm};
use ascent_frames::Scales;
use nalgebra::Vector3;

use crate::flight::{
    Command, DirectionLaw, FlightPhase, Guidance, GuidanceFailure, NavState, VehicleStatus,
};
use crate::setup::{CoastAfter, ExoVehicle, SequencePoint, Terminal};

/// Default terminal hold: stop re-solving when less final burn than this remains, s (module
/// doc).
pub const DEFAULT_TERMINAL_HOLD_S: f64 = 10.0;

/// Default terminal window: a failed final-burn solve with less than this to go starts the
/// terminal phase, s (module doc).
pub const DEFAULT_TERMINAL_WINDOW_S: f64 = 30.0;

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
}

impl ExoGuidanceOptions {
    /// [`SolverOptions::standard`], [`DEFAULT_TERMINAL_HOLD_S`], 1 s cycles (§11).
    pub fn standard() -> Self {
        Self {
            solver: SolverOptions::standard(),
            terminal_hold_s: DEFAULT_TERMINAL_HOLD_S,
            terminal_window_s: DEFAULT_TERMINAL_WINDOW_S,
            period_s: 1.0,
        }
    }
}

/// What a guidance cycle did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CycleKind {
    /// Solved warm from the previous solution.
    Warm,
    /// Solved cold.
    Cold,
    /// Terminal phase: the last solution was held.
    Hold,
    /// The solve failed less than [`ExoGuidanceOptions::terminal_window_s`] before cut-off:
    /// the terminal phase starts early and the last solution is held.
    EarlyHold,
    /// The solve failed; the previous command is flown.
    Failed,
}

/// One guidance cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleRecord {
    /// Cycle instant, s since lift-off.
    pub t_s: f64,
    /// What happened.
    pub kind: CycleKind,
    /// Solver iterations (0 for a hold).
    pub n_iterations: usize,
    /// Final residual norm of the solve (non-dimensional), NaN for a hold or a failure.
    pub residual_norm: f64,
    /// Predicted insertion (cut-off) time after the cycle, s since lift-off.
    pub cutoff_s: f64,
    /// Wall-clock time of the cycle, s.
    pub wall_s: f64,
}

/// Counters of an [`ExoGuidance`] or an [`EndoGuidance`] (deterministic except the wall-clock
/// fields).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct GuidanceStats {
    /// Cycles called.
    pub n_cycles: usize,
    /// Cycles solved warm.
    pub n_warm: usize,
    /// Cycles solved cold (including warm starts that fell back to cold).
    pub n_cold: usize,
    /// Terminal-phase cycles (no solve, or a failed solve that started the phase).
    pub n_hold: usize,
    /// Of those, the cycles whose failed solve started the terminal phase early (0 or 1).
    pub n_early_hold: usize,
    /// Failed cycles.
    pub n_failures: usize,
    /// Solver iterations over all cycles.
    pub n_iterations: usize,
    /// Largest iteration count of one cycle.
    pub max_iterations: usize,
    /// Total wall-clock time spent in the guidance, s.
    pub wall_total_s: f64,
    /// Longest cycle, wall-clock s.
    pub wall_max_s: f64,
}

impl GuidanceStats {
    /// Adds one cycle's record to the counters (exo and endo guidances alike).
    pub fn count(&mut self, rec: &CycleRecord) {
        self.n_cycles += 1;
        match rec.kind {
            CycleKind::Warm => self.n_warm += 1,
            CycleKind::Cold => self.n_cold += 1,
            CycleKind::Hold => self.n_hold += 1,
            CycleKind::EarlyHold => {
                self.n_hold += 1;
                self.n_early_hold += 1;
            }
            CycleKind::Failed => self.n_failures += 1,
        }
        self.n_iterations += rec.n_iterations;
        self.max_iterations = self.max_iterations.max(rec.n_iterations);
        self.wall_total_s += rec.wall_s;
        self.wall_max_s = self.wall_max_s.max(rec.wall_s);
    }
}

/// A solution and the instant its time 0 refers to.
#[derive(Debug, Clone)]
struct Anchored {
    solution: ExoSolution,
    /// Absolute time of the solution's t = 0, s since lift-off.
    t0_s: f64,
}

impl Anchored {
    fn cutoff_s(&self) -> f64 {
        self.t0_s + self.solution.final_time_s()
    }

    /// Whether `t_s` falls in the solution's last (final-burn) arc.
    fn in_final_arc(&self, t_s: f64) -> bool {
        let arcs = self.solution.arcs();
        arcs.len() == 1 || t_s - self.t0_s >= arcs.last().map_or(0.0, |x| x.start_time_s)
    }
}

/// The closed-loop exo guidance (module doc).
pub struct ExoGuidance {
    vehicle: ExoVehicle,
    terminal: Terminal,
    options: ExoGuidanceOptions,
    scales: Scales,
    last: Option<Anchored>,
    last_failed: bool,
    in_terminal_phase: bool,
    stats: GuidanceStats,
    cycles: Vec<CycleRecord>,
}

impl std::fmt::Debug for ExoGuidance {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ExoGuidance")
            .field("vehicle", &self.vehicle)
            .field("options", &self.options)
            .field("stats", &self.stats)
            .finish()
    }
}

impl ExoGuidance {
    /// A guidance for `vehicle` and `terminal` (from [`crate::setup::exo_setup`]).
    pub fn new(vehicle: ExoVehicle, terminal: Terminal, options: ExoGuidanceOptions) -> Self {
        Self {
            vehicle,
            terminal,
            options,
            scales: Scales::earth(),
            last: None,
            last_failed: false,
            in_terminal_phase: false,
            stats: GuidanceStats::default(),
            cycles: Vec::new(),
        }
    }

    /// Seeds the warm start with a solution whose time 0 is `t0_s` (s since lift-off), e.g. the
    /// open-loop plan from the same initial state.
    pub fn with_initial_solution(mut self, solution: ExoSolution, t0_s: f64) -> Self {
        self.last = Some(Anchored { solution, t0_s });
        self
    }

    /// Counters so far.
    pub fn stats(&self) -> &GuidanceStats {
        &self.stats
    }

    /// Every cycle so far.
    pub fn cycles(&self) -> &[CycleRecord] {
        &self.cycles
    }

    /// The last good solution and the absolute time (s since lift-off) of its t = 0.
    pub fn last_solution(&self) -> Option<(&ExoSolution, f64)> {
        self.last.as_ref().map(|a| (&a.solution, a.t0_s))
    }

    /// Where the vehicle is in its sequence, from the simulator's discrete state.
    fn point(&self, t_s: f64, status: &VehicleStatus) -> Result<SequencePoint, GuidanceFailure> {
        let n = self.vehicle.stages.len();
        let k = status.stage_index;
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
                next_stage,
                earliest_ignition_s,
                latest_ignition_s,
                guidance_chooses,
            } => {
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

    /// Solves the remaining problem at `t_s` (warm, then cold), or fails.
    fn solve_at(
        &mut self,
        t_s: f64,
        nav: &NavState,
        status: &VehicleStatus,
    ) -> Result<(Anchored, CycleKind), GuidanceFailure> {
        let point = self.point(t_s, status)?;
        let problem = self
            .vehicle
            .problem_from(nav.r_eci_m, nav.v_eci_m_s, nav.mass_kg, point)
            .map_err(exo_failure)?;
        let opts = &self.options.solver;
        let warm = match (&self.last, self.last_failed) {
            (Some(prev), false) => {
                solve_warm(&problem, &*self.terminal, &prev.solution, t_s - prev.t0_s, opts).ok()
            }
            _ => None,
        };
        let (solution, kind) = match warm {
            Some(s) => (s, CycleKind::Warm),
            None => (solve(&problem, &*self.terminal, opts).map_err(exo_failure)?, CycleKind::Cold),
        };
        let d = solution.final_burn_duration_s();
        if !(d.is_finite() && d > 0.0) {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "final burn duration (s)",
                value: d,
            });
        }
        Ok((Anchored { solution, t0_s: t_s }, kind))
    }

    /// The command that flies `a` from `t_s` for one cycle (module doc).
    fn command(&self, a: &Anchored, t_s: f64) -> Result<Command, GuidanceFailure> {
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

    /// A terminal-phase cycle: the last solution's law to its cut-off, no solve.
    fn hold(
        &mut self,
        t_s: f64,
        kind: CycleKind,
        n_iterations: usize,
        start: Instant,
    ) -> Result<Command, GuidanceFailure> {
        let Some(prev) = self.last.clone() else {
            return Err(GuidanceFailure::UnsupportedState {
                quantity: "terminal hold without a solution at t_s",
                value: t_s,
            });
        };
        let cmd = self.command(&prev, t_s);
        self.record(CycleRecord {
            t_s,
            kind,
            n_iterations,
            residual_norm: f64::NAN,
            cutoff_s: prev.cutoff_s(),
            wall_s: start.elapsed().as_secs_f64(),
        });
        cmd
    }

    fn record(&mut self, rec: CycleRecord) {
        self.stats.count(&rec);
        self.cycles.push(rec);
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

impl Guidance for ExoGuidance {
    fn update(
        &mut self,
        t_s: f64,
        nav: &NavState,
        status: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        let start = Instant::now();
        // Terminal phase: the final burn is under way and close to its cut-off.
        let final_stage = status.is_last_stage && status.phase == FlightPhase::Burning;
        let t_go = self
            .last
            .as_ref()
            .filter(|p| final_stage && p.in_final_arc(t_s))
            .map(|p| p.cutoff_s() - t_s);
        if let Some(t_go) = t_go
            && (self.in_terminal_phase || t_go < self.options.terminal_hold_s)
        {
            self.in_terminal_phase = true;
            return self.hold(t_s, CycleKind::Hold, 0, start);
        }
        match self
            .solve_at(t_s, nav, status)
            .and_then(|(a, kind)| self.command(&a, t_s).map(|c| (a, kind, c)))
        {
            Ok((a, kind, cmd)) => {
                let stats = *a.solution.stats();
                self.record(CycleRecord {
                    t_s,
                    kind,
                    n_iterations: stats.n_iterations,
                    residual_norm: stats.residual_norm,
                    cutoff_s: a.cutoff_s(),
                    wall_s: start.elapsed().as_secs_f64(),
                });
                self.last = Some(a);
                self.last_failed = false;
                Ok(cmd)
            }
            Err(failure) => {
                let n_iterations = failure.n_iterations();
                if let Some(t_go) = t_go
                    && t_go < self.options.terminal_window_s
                {
                    // Lost convergence late in the final burn: the terminal phase starts now.
                    self.in_terminal_phase = true;
                    return self.hold(t_s, CycleKind::EarlyHold, n_iterations, start);
                }
                self.record(CycleRecord {
                    t_s,
                    kind: CycleKind::Failed,
                    n_iterations,
                    residual_norm: f64::NAN,
                    cutoff_s: self.last.as_ref().map_or(f64::NAN, Anchored::cutoff_s),
                    wall_s: start.elapsed().as_secs_f64(),
                });
                self.last_failed = true;
                Err(failure)
            }
        }
    }
}

pub mod endo;

pub use endo::{
    AttitudeLaw, DEFAULT_ENDO_ATTITUDE, DEFAULT_ENDO_TERMINAL_HOLD_S,
    DEFAULT_ENDO_TERMINAL_WINDOW_S, EndoGuidance, EndoGuidanceOptions, VerticalRise,
    vertical_command,
};

#[cfg(test)]
mod tests;
