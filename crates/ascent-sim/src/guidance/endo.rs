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
//! ## Measured (calm, X-33 surrogate, 30 nodes, 1 Hz, 100 Hz RK4; `cargo test -p ascent-sim
//! --lib endo_tests -- --nocapture`, dev profile opt-level 2, 2-core machine under load)
//! | mission | t_f (s) | m_f (kg) | Δr (m) | ΔV (m/s) | Δi (°) | cycles warm/cold/hold/failed | Newton iterations per warm cycle mean / max | wall per warm cycle mean / max |
//! |---|---|---|---|---|---|---|---|---|
//! | x33-i51.6 | 345.642 | 34,114.4 | +3.3e-4 | +0.0109 | 2.0e-6 | 330 / 1 / 10 / 0 | 4.11 / 19 | 9.5 / 219 ms |
//! | x33-i28.5 | 342.761 | 34,672.0 | +4.0e-4 | +0.0109 | 2.3e-8 | 327 / 1 / 10 / 0 | 4.10 / 23 | 9.8 / 234 ms |
//! | x33-i51.6-raan-104 (ΔΩ 1.5e-5°) | 347.532 | 33,792.5 | −5.5e-4 | +0.0105 | 1.2e-5 | 332 / 1 / 10 / 0 | 4.39 / 39 | 10.9 / 278 ms |
//!
//! (Load average 2.7–4.3 during the measurement; the wall times are indicative only, the
//! criterion benches are the reference for speed. Measured before the bordered t_f and the
//! limited attitude laws; the current calm flights are in `docs/vv/endo.md`, Table 2:
//! t_f 345.806 / 342.998 / 347.632 s, m_f 34,110.8 / 34,666.5 / 33,791.0 kg, 0 failed.) The whole flight takes 3.4–4.4 s of wall
//! time in the dev profile.
//!
//! The cold first cycle takes 58–65 Newton iterations (0.1–1.1 s); the q feedback holds q at
//! 18,194 Pa from ≈ 56 to 80 s (η down to 0.84), the |qα| arc holds 626.7 Pa·rad, the 4 g limit
//! holds 4.000 g (peak 4.0002 g: the throttle is held over each 10 ms step). The iteration
//! counts are those of the successful solve of each cycle (a failed warm attempt before a
//! mesh-shift retry, 3 cycles per flight, is in the wall time only). The systematic ΔV of
//! +0.011 m/s comes from the terminal hold (open loop over the last 10 s on the 30-node
//! solution): it is below the 0.5 m/s target, so the hold was not tuned further.
//!
//! ## Winds
//! The default attitude law is [`AttitudeLaw::NodesLimited`] ([`DEFAULT_ENDO_ATTITUDE`]): the
//! planned body axis 1_b (the node polyline), turned towards the *sensed* air-relative
//! velocity by a load-relief limiter only where the sensed |qα| would exceed Q_α, at every
//! derivative evaluation ([`crate::flight::AirRelativeAttitude`], [`crate::flight::AlphaBlend::Planned`]). The told wind is the
//! pair's smoothed profile resampled to 1 km ([`crate::setup::endo::GUIDANCE_WIND_STEP_M`],
//! FD Jacobian, [`crate::setup::endo::EndoSetup::final_time_options`]), **corrected every
//! cycle by the wind the vehicle senses** ([`EndoGuidanceOptions::wind_estimate`], default on):
//! from lift-off the guidance observes the sensed − told difference at the vehicle, a Kalman
//! filter over altitude estimates its short and persistent parts (two Matérn-3/2 processes
//! fitted to the library's pairs, below and above 6 km), and the plan flies the told profile
//! plus the filter's prediction above the vehicle ([`crate::setup::sensed_wind`]; the filter
//! equals the batch Gaussian-process posterior, test). Perfect air data are assumed, as the
//! navigation is perfect.
//!
//! The closed-loop solves run on a graded mesh, twice the nodes per second before 150 s
//! ([`crate::setup::endo::CLOSED_LOOP_MESH_GRADING`], why below). Measured by
//! `cargo xtask vv endo` (`docs/vv/endo.md`, pairs 0–9 of `fixtures/winds/ksc-february-114.ron`
//! on each of the three missions, Q_α = 1671.32 Pa·rad, eq. 19):
//! - **perfect knowledge** (the report's Table 3 setting, §6.3: the vehicle flies the smoothed
//!   profile the guidance is told): **30 of 30** flights insert, each with 0 failed cycles,
//!   |Δr| ≤ 1.7 mm, ΔV ≤ 0.011 m/s, peak |qα| = 1671.3 Pa·rad (the limit; the report: up to
//!   +1.1 %), m_f 33,835.7–34,871.1 kg;
//! - **told ≠ flown** (the guidance told the smoothed profile, the vehicle flying the raw one
//!   about 2 h later, the report's untabulated "correlated but not exactly the same" case):
//!   **30 of 30** insert, each with 0 failed cycles, |Δr| ≤ 1.7 mm, ΔV ≤ 0.011 m/s, peak |qα|
//!   at the limit, final mass within 90 kg of the same pair with perfect knowledge (mean
//!   −20 kg; x33-i51.6 pair 2: 34,109.8 against 34,199.6 kg).
//!
//! **Attitude law and wind estimate** (told ≠ flown, the 30 flights; `ASCENT_DIAG_ATTITUDE`
//! and `ASCENT_DIAG_NO_ESTIMATE` of the `diag_wind_flight` test, flights stopped after 10
//! failed cycles):
//!
//! | law | without the estimate | with it |
//! |---|---|---|
//! | `nodes-limited` (default) | 21/30 (pairs 0 and 3 of each mission, x33-i51.6 pairs 6 and 8, x33-i51.6-raan-104 pair 5 lost) | 30/30, peak \|qα\| at the limit |
//! | `normal-force` (the previous default) | 28/30 (x33-i51.6 pairs 2, 3 lost) | 29/30 (x33-i51.6 pair 2 lost at 70 s) |
//! | `nodes` (the report's, no limiter) | 22/30, peak \|qα\| up to 35 % over the limit | 30/30, peak \|qα\| 6.5–20.6 % over the limit |
//!
//! With perfect knowledge all three laws insert 30/30 with the estimate (`nodes`: peaks
//! 1.9–12.2 % over the limit). Why the planned axis with the limiter needs the estimate, and
//! then flies every pair: without it the flown α differs from the planned one by ≈ ΔV_w/V_r
//! (2–6° at the low speeds of the |qα| arc), the limiter cuts the excess every cycle, the
//! vehicle turns less than planned and each re-solve accepts the lower path (the drift
//! below); the normal-force law follows the sensed flow by N_α/(T − A + N_α) and so trades
//! thrust direction for normal force, which removes most of that drift. With the estimate the
//! plan's air-relative velocity at the vehicle is the sensed one, so the planned axis already
//! gives the planned α; what remains is the error of the wind predicted ahead, and following
//! the sensed flow then only moves the thrust (3–5 times the normal force on the |qα| arc:
//! T ≈ 1.8–2.3 MN against q S C_N ≈ 0.45–0.5 MN) off the plan.
//!
//! On the uniform 30-node mesh (the same V&V before the grading): perfect knowledge 29/30
//! (x33-i51.6-raan-104 pair 7 lost), told ≠ flown 28/30 (x33-i51.6 pair 2 and
//! x33-i51.6-raan-104 pair 7 lost; x33-i51.6 pair 3 and x33-i28.5 pair 2 inserted 1.6 t and
//! 3.1 t light on a long |qα|-limited arc). With the default law and the wind estimate the
//! uniform mesh flies told ≠ flown 29/30 (x33-i51.6 pair 2 lost at 29 s, one failed cycle in
//! two other flights) and perfect knowledge 30/30 with one failed cycle in one flight, so the
//! closed loop keeps the graded mesh.
//!
//! With the report's pure-1_b law ([`AttitudeLaw::Nodes`]) the perfect-knowledge flights all
//! inserted but their |qα| peaks exceeded the limit by 2.4–17 % (the plan holds the limit at
//! the 30 nodes only, and the 1 km told profile differs from the flown one by 1–2 m/s at the
//! shear peaks), and told ≠ flown pair 0 failed from 48 s: with the first nodes on the |qα|
//! limit the vehicle turned less than planned every cycle (the flown α differs from the
//! planned one by ≈ ΔV_w/V_r, 2–3°), each re-solve accepted the lower path, the plan's
//! qα-limited arc grew from 4 to 19 nodes, t_f climbed 342.0 → 370.4 s and the solves failed.
//! (Those results are without the wind estimate.)
//!
//! **The wind estimate** ([`crate::setup::sensed_wind`] has the model and its fit). Simpler
//! corrections were tried first and are not kept (normal-force law, told ≠ flown, x33-i51.6
//! pairs 2 and 3): the point difference at the vehicle faded with one Matérn length (L = 320 m, fitted at the
//! 0.5 km lag of the library) lost pair 2 from 19 s; faded with the two-part correlation
//! fitted over 0.5–12 km (0.68 ρ₁ + 0.32 ρ₂, L₁ = 180 m, L₂ = 1.7 km) it lost pair 2 at 56 s;
//! the Kalman filter with that one-band fit flew 29/30, pair 2 lost at 127 s. Below 6 km the
//! persistent part carries 60 % of the difference's variance, above it 22 % (the raw profiles'
//! small scales grow above 8 km), hence the two bands. Pair 3 inserts with every variant.
//!
//! **Why the uniform mesh lost x33-i51.6-raan-104 pair 7** (perfect knowledge; measured before
//! the grading with the per-cycle traces of `ASCENT_ENDO_TRACE=1 ASCENT_DIAG_PAIR=7 ASCENT_DIAG_PERFECT=smoothed
//! ASCENT_DIAG_MISSION=endo/x33-i51.6-raan-104.ron ASCENT_DIAG_MAX_FAILURES=1 cargo test -p
//! ascent-sim --lib diag_wind_flight -- --ignored --nocapture`): the t = 20 s cycle converges
//! (‖E‖ 7.5e-11; the flown state is 0.7 m and 1.3 m/s from its prediction), but re-meshed
//! onto [21 s, t_f] the warm start begins with ‖E‖ = 1.14, 0.99 of it in one p_r row of
//! interval 6 (75–86 s, just after the |qα|-limited arc), where a one-second shift of a
//! smooth solution gives O(1e-3). There p_r' peaks: −928 (nd) at the interval's midpoint
//! against −481 and −522 at the neighbouring ones (α 0.3°, Φ 0.5°), so the 30-interval mesh
//! under-resolves p_r and a shift of the nodes moves that peak between intervals. Meshes of 31
//! and 32 intervals start at 1.77 and 3.50. A re-mesh that kept the previous node times (tried,
//! not kept) leaves only the first interval new (|qα|-limited, p_r' ≈ −730) and starts at
//! 0.41, a correction that p_r(0) alone could absorb, yet its Newton run stops too (line search
//! failed at 0.39), so the residual is not smooth enough there for the modified Newton
//! iteration. Newton crawls (σ = 2⁻⁷), the cold continuation stalls at ε ≈ 0.95–0.98, the
//! vehicle flies the stale plan for 8 s and the next successful (cold) solve is on the
//! long-arc branch (t_f 404.5 s), where the cycles fail again from 69 s. The α-root hints are
//! not the cause (the same defects without them), nor the bordered t_f (the same failure with
//! the secant warm start, before the bordered method existed), nor the Jacobian (a retry of
//! the failed cycle with the forward-AD Jacobian, tried and not kept, fails alike: ‖E‖ 0.79).
//! The resolution is: the same flight with 40 or 60 uniform intervals (`ASCENT_DIAG_NODES=40`)
//! inserts with 0 failed cycles (m_f 33,888.5 / 33,882.2 kg), and so does its told ≠ flown
//! flight at 40; hence the graded 30-node mesh, with about the 40-node step in the atmosphere
//! (pair 7 now inserts in both settings).
//!
//! **Why the normal-force law loses x33-i51.6 pair 2 with the estimate** (`ASCENT_ENDO_TRACE=1
//! ASCENT_DIAG_ATTITUDE=force ASCENT_DIAG_PAIR=2 ASCENT_DIAG_MAX_FAILURES=10 cargo test -p ascent-sim --lib
//! diag_wind_flight -- --ignored --nocapture`): its raw profile has a northerly difference of
//! 3–8 m/s that persists from the ground to 3.6 km (a ≈ 2σ event of the persistent part, whose
//! prediction decays over L₂ = 1.3 km). Two mechanisms, both seen in this flight:
//! - **one failed cycle at 19 s**, when the plan's |qα|-limited arc reaches the first node
//!   (q α at the first node 1326 of 1671 Pa·rad at 18 s): the warm runs stall (‖E‖ 0.36 /
//!   0.77 / 1.5 on 30 / 31 / 32 intervals after 50 iterations) and the cold continuation
//!   stalls at ε = 0.992; the 20 s cold solve lands on a plan with a long arc (18 limited nodes
//!   to 152 s at 24 s; t_f 344.5–362.9 s over 20–25 s). The same event stops the flights of
//!   the report's pure-1_b law (pair 3, from 19 s) and of the point-bias variant above: at
//!   that state the extremal is very sensitive (+1 m/s of upward velocity moves the first
//!   node's α by 3.5° and flips the sign of ∂t_f/∂V, `ASCENT_ENDO_JSCAN=18`), close to a fold;
//! - **the max-q trap** afterwards: the flatter path (γ 54.5° at 24 s, 46.7° at 54 s, against
//!   ≈ 62° with perfect knowledge) reaches q_max earlier and stays there, because the
//!   q ≤ q_max feedback acts outside the TPBVP (as in the report, §4.7) and the plan believes
//!   the flat path can be flown at full thrust; the solves fail from 60 s, guidance lost at
//!   70 s. With the one-band filter the flight has no early failure but the same trap (60 s at
//!   q_max, lost at 127 s). The same flight with q_max raised to 30 kPa (no throttling)
//!   inserts, with the estimate (33,525.7 kg) and without it (32,266.5 kg).
//!
//! The default law does not fall into it: x33-i51.6 pair 2 inserts with 0 failed cycles. Not
//! removing it (normal-force law, without the estimate): finer meshes (40 uniform intervals: pair 2 fails
//! from ≈ 50 s), a plan margin below the |qα| limit (0.95 Q_α and 0.90 Q_α move the failures
//! between pairs 2 and 3, uniform mesh), a logarithmic barrier for the |qα| limit in the plan
//! (tried, not kept: μ = 1e-4 and 1e-3 lose pair 2 at 31 and 119 s; its α is smooth in (x, p)
//! but the Newton runs still stall at the arc's entry). The trap itself stays possible with any
//! law: the plan does not model the max-q throttle (a predicted throttle schedule, or the
//! feedback law in the dynamics with the mass as a state, would remove it).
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

mod diag;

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
        Self { inner: ClosedLoop::new(EndoPhase::new(setup, options), policy) }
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
                Err(e) => {
                    if std::env::var_os("ASCENT_ENDO_TRACE").is_some() {
                        eprintln!("TRACE t {t_s:.0} warm (n = {}) failed: {e}", n + k);
                    }
                    last_error = Some(e);
                }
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
        t_s: f64,
        input: &CycleInput<'_>,
        sol: &Solution,
        kind: CycleKind,
        last: Option<&Solution>,
    ) {
        if std::env::var_os("ASCENT_ENDO_TRACE").is_some() {
            self.trace(t_s, input.nav, input.status, sol, kind, last);
        }
        self.secant_iterations.push(sol.counters.final_time_iterations);
    }

    fn on_failed(&mut self, t_s: f64, failure: &GuidanceFailure) {
        if std::env::var_os("ASCENT_ENDO_TRACE").is_some() {
            eprintln!("TRACE t {t_s:.0} FAILED {failure:?}");
        }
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
