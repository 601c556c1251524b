//! # ascent-endo — endo-atmospheric optimal ascent guidance
//!
//! ## Executive summary
//! The atmospheric guidance of the report (§4–§6, App. A; Lu et al.): the 3-D optimal ascent
//! through the atmosphere is posed by the maximum principle as a two-point boundary-value
//! problem in the state x = (r, V) and costate p = (p_r, p_V), discretised by the midpoint
//! finite-difference scheme of §5.1 and solved by the modified Newton method of §5.2 with a
//! halving line search. A cold start needs no hand-made guess: a vacuum problem (ε = 0) is
//! solved from a linear interpolation (§5.4) and the density is phased in by continuation
//! ρ̂ = ερ (eq. 19). The final time is found by the secant search of §6.1 on the orbital energy
//! (cold starts), or — warm starts, the default — as an unknown of the Newton system itself, the
//! §6.1 condition J = J* appended as a bordered row ([`bordered`]).
//! A closed-loop caller re-solves from the current state every cycle, warm-started from the
//! previous solution ([`Solution::remesh`], ε = 1 directly), and flies the first node's 1_b and
//! throttle ([`Solution::command`]).
//!
//! ## Formulation (report equation numbers)
//! | piece | equations | module |
//! |---|---|---|
//! | dimensionless dynamics, V_r = V − ω_E×r − V_w, A, N, T with back pressure | §4.4 (10)–(14) | [`dynamics`] |
//! | prescribed throttle and mass m(t), T ≤ T_max by throttle | §4.6, §4.7 (42) | [`dynamics::Phase`] |
//! | Φ = ∠(p_V, V_r), α from ∂H/∂α = 0, 1_b* in the (p_V, V_r) plane | §4.6 (33)–(34), (40) | [`control`] |
//! | \|qα\| ≤ Q_α: α = Q_α/q, λ_qα = −H_α/q, p' = −H_x − λ S₁ₓ | §4.7 (35)–(41) | [`control`], [`costate`] |
//! | max-q throttle feedback (closed-loop, for the simulator) | §4.7 (49)–(52) | [`control::max_q_throttle`] |
//! | costate equations p' = −∂H/∂x by forward-mode AD (App. A's content) | §4.6 (21)–(23), App. A | [`costate`] |
//! | midpoint defects E_k, k = 1..M, boundary rows, non-uniform steps | §5.1 (4)–(8) corrected, §6.1 | [`transcription`] |
//! | graded meshes (denser in the atmosphere, [`MeshGrading`], [`FinalTimeOptions::mesh_grading`]; ours, not the report's) | — | [`transcription`] |
//! | modified Newton, σ = 2^−i line search | §5.2 (10)–(12) | [`newton`] |
//! | sparse LU (faer, symbolic reuse) and banded elimination | §5.3 | [`linear`] |
//! | density continuation, vacuum guess | §5.4 (19) | [`continuation`] |
//! | four/five-constraint terminal sets (from `ascent-modes`), secant on t_f | §6.1 (1)–(15) | [`final_time`] |
//! | t_f as a Newton unknown: J = J* bordered onto the band, block elimination | §6.1 (1), §5.2 | [`bordered`] |
//! | mesh sequencing of fine-mesh cold starts (ours): continuation on 100 intervals, one bordered run on M | §5.4, §6.1 | [`final_time`] |
//! | Richardson extrapolation of m_f, t_f from M / 2M / 4M (second order of §5.1) | §5.1 | [`accuracy`] |
//! | the 5 s vertical rise from the pad before guidance | §6.2 | [`rise`] |
//! | the X-33 surrogate of the §6.2 missions as a ready model (benches, tests, users) | §6.2 | [`example`] |
//!
//! ## Assumptions
//! - Point mass, zero sideslip (§4.3: the symmetry plane contains V_r), thrust along 1_b.
//! - Central inverse-square gravity (μ = 1 in the §4.4 units), spherical altitude over the
//!   launch-site radius R_s, atmosphere and winds as given by the caller.
//! - The throttle is a **prescribed input** and the mass a known function of time (§4.6): η_prb
//!   until the 4 g-type limit, then eq. (42) (without back pressure, so m(t) does not depend on
//!   the trajectory). Staging times are known; only the last burn is adjusted by t_f.
//! - The q ≤ q_max constraint is not part of the TPBVP (§4.7): the simulator applies
//!   [`control::max_q_throttle`] outside it, as the report does.
//!
//! ## Numerics (measured, see the tests and benches)
//! - The AD costate matches central differences of H (property test), and the AD Jacobian of
//!   f matches central differences of f to < 1e-6 relative, on and off the qα arc.
//! - The f64-only models enter AD through second-order local Taylor wrappers ([`dual`]); their
//!   second derivatives are central differences of the analytic first derivatives.
//! - The α root is found by Brent's method in f64 — from the full bracket [0, Φ] the first time
//!   at a midpoint, then bracketed near the previous root there ([`control::AlphaHint`]: ≈ 4 G
//!   evaluations instead of ≈ 12, the same root to 1e-12 rad, property test); the AD derivative
//!   is that of the implicit function via one dual Newton correction ([`control`]).
//! - Defaults ([`NewtonOptions::auto`]): forward-AD Jacobian (5.1 ms vs 8.8 ms for the FD
//!   block Jacobian at M = 40 with 12 seeded directions; now 9, [`transcription`]) and the
//!   banded solver (3.1 ms vs 11.0 ms for faer sparse LU at M = 200), and **chord steps**
//!   ([`newton`]): the LU factors are kept across iterations, across the secant's solves and,
//!   carried in the [`Solution`] (with the t_f border and the α hints), into the next warm
//!   guidance cycle; a chord step is kept if it contracts ‖E‖ by θ_max = 0.5, else J is
//!   re-evaluated. [`FinalTimeOptions::auto`]: bordered t_f for warm starts, the report's secant
//!   after a cold start's continuation (a bordered run from the continuation's t_f guess failed
//!   its line search on the X-33 case, test `cold_bordered_start_falls_back_to_the_same_extremal`);
//!   a failed bordered run falls back to the secant.
//! - Warm closed-loop cycle (30 nodes, X-33 surrogate, `benches/endo_cycle.rs`): one bordered
//!   Newton run of 4–9 chord steps, **no** Jacobian on the uniform mesh and at t = 100 s on
//!   the closed loop's graded mesh, one fresh Jacobian in the graded mesh's first cycle after
//!   the cold solve: 2.4–4.1 M instructions (0.17–0.31 ms median) and 9.5 M (0.71–0.74 ms) on
//!   the 2-core dev machine, against the 1 ms target (before the one-pass hyper-dual
//!   Jacobian and LTO, same host: 1.13 ms for the graded first cycle; the secant's 3 solves:
//!   10.9–21.7 M; first version 72–100 M instructions, 17.5–25 ms; `docs/benchmarks.md`).
//! - Cold solves at scale (`docs/benchmarks.md`, "Cold solve at scale"): the plain cold start
//!   spends ≈ 150–220 Newton iterations (11 ε steps, the secant) on whatever mesh it is given,
//!   so its cost is (iterations × M) and grows faster where fine meshes add ε halvings and
//!   line-search halvings (X-33, plain: 0.11 / 0.22 / 0.51 / 1.4 / 3.0 s at M = 50 / 100 / 200 /
//!   400 / 1000 under load). Mesh sequencing ([`final_time`]) runs that on 100 intervals and
//!   carries the extremal onto M by one bordered run of 4–7 iterations with one Jacobian: the
//!   M = 800 plan costs 1.0–1.7× the M = 100 one, same extremal (|Δm_f| ≤ 1e-3 kg against the
//!   plain solve). [`accuracy`]: M = 100 / 200 / 400 extrapolated is within 0.06 kg (2e-6) of
//!   the 800 / 1600-interval extrapolation on the three X-33 missions.
//! - AD Jacobian blocks ([`transcription`]): one pass of f in `HyperDualSVec64<9, 6>`, 161 k
//!   instructions per 12×12 block (nested duals: 273 k), one Newton iteration 203 k
//!   instructions per interval, linear in M.
//! - X-33-class surrogate ([`example`], the numbers of the committed fixtures: launch mass
//!   139,926 kg, LC-39B, US-76, no wind, |qα| ≤ 626.74 N·rad/m², T ≤ 4 g), §6.2 four-constraint
//!   mission i = 51.6°: cold start, 11 ε steps, 4 secant steps, 141 Newton iterations with 12
//!   Jacobians, t_f = 342.2 s, m_f = 34,188 kg at M = 100 (≈ 0.2 s at the dev profile); the
//!   independent CasADi/IPOPT collocation optimum of the same model is within 0.01 % in m_f. The report's
//!   Table 1 (real X-33 aero and mass): 320.48 s, 38,627.5 kg. All three missions, the
//!   differences and their causes: `docs/vv/endo.md` (`cargo xtask vv endo`).

//! ## Limitations
//! - No q ≤ q_max arc inside the TPBVP (jump conditions of eq. 47 are not modelled).
//! - The wind's second spatial derivatives in the AD Jacobian are central differences of its
//!   analytic gradient over ±10 m (as the atmosphere's second derivatives), not analytic.
//! - α is the total angle of attack in [0, Φ]; the grid fallback ([`AlphaStatus::NoBracket`])
//!   is flagged, not an error. Aero tables are C¹ inside, C⁰ at their edges (clamping).
//! - f contains ∂C/∂M and ∂C/∂α, so its Jacobian contains second derivatives of the aero
//!   tables, which jump at table knots (PCHIP is only C¹). When a midpoint sits near a knot,
//!   Newton converges linearly (rate ≈ 0.2 observed on an X-33 warm start at M = 30, with AD
//!   and FD Jacobians alike; quadratic at M = 40). C² aero fits — the report fits analytic
//!   curves, §4.4 — would restore quadratic convergence.
//! - An aerodynamic force that does not depend on the attitude (pure drag along the
//!   air-relative velocity resolved exactly in body axes, C_A = C_D cos α, C_N = C_D sin α)
//!   makes the density continuation stall (seen on the Delta III benchmark from the pad: at
//!   ε = 0 to 0.24); C_A constant with C_N = C_D sin α, the same force to second order in α,
//!   converges (`fixtures/aero/delta-iii-drag.ron`). Not analysed further.
//! - The App. C fixed-point formulation is not implemented (optional in the brief).
//! - The secant on t_f is sensitive to its first guess on the five-constraint X-33 mission:
//!   from t_f = 336 s it fails (M = 40: the last solve stalls at ‖E‖ = 8.3e-8 with a failed
//!   line search; M = 100: the back-off loop runs out of iterations), from 330 s it converges.
//! - The bordered t_f run is a local Newton method on (Y, t_f): from a cold start's
//!   continuation at a t_f guess 12 s off it stalls (line search, ‖(E, g)‖ = 0.037), hence the
//!   secant there. Bordered and secant warm cycles meet the same tolerances but are not
//!   bit-identical, so closed-loop flights differ at that level: through winds (Table 3, FD
//!   Jacobian, Newton tolerance 1e-10 with stalls accepted at 1e-7) 4 of 30 flights cut off
//!   0.017–0.05 s later with 0.3–1.5 kg less m_f, the other 26 within 0.01 s
//!   (`docs/vv/endo.md`, regenerated); per cycle, with those settings, the two agree to 17 µs in
//!   t_f and 0.15 m in the final position (test
//!   `bordered_and_secant_agree_in_wind_with_closed_loop_settings`).
//!
//! ## Interfaces
//! Inputs: an [`EndoModel`] (scales, atmosphere, wind, Earth rate, phases, Q_α), an
//! [`InitialState`] (SI, plumbline frame), a `TerminalConditions` set from `ascent-modes`
//! ([`ascent_modes::FourConstraint`], [`ascent_modes::FiveConstraint`]), a final time or the
//! target energy. Outputs: a [`Solution`] (SI nodes, nd costates, controls, counters) or a
//! data-carrying [`EndoError`]. Non-dimensional variables stay inside the solver.
//!
//! ## What it never touches
//! File formats, random numbers, threads, wall-clock time and the simulator's integration loop
//! (those belong to `ascent-sim`); the vacuum multiple-shooting solver (that is `ascent-exo`).
//!
//! # References
//! - The report (`000_29aca29a00d40b1f.txt`), Part II §4–§6, App. A, App. C.
//! - R. P. Brent, *Algorithms for Minimization without Derivatives*, Prentice-Hall, 1973 (ch. 4).
//! - E. Anderson et al., *LAPACK Users' Guide*, SIAM, 1999 (`dgbtrf`: banded LU).

extern crate self as ascent_endo;

pub mod accuracy;
pub mod bordered;
pub mod continuation;
pub mod control;
pub mod costate;
pub mod dual;
pub mod dynamics;
pub mod error;
pub mod example;
pub mod final_time;
pub mod linear;
pub mod newton;
pub mod presets;
pub mod rise;
pub mod solution;
pub mod transcription;

pub use accuracy::{Extrapolated, richardson, solve_extrapolated};
pub use continuation::{
    ContinuationOptions, InitialState, SolutionWithoutNodes, VacuumGuess, linear_guess, solve_warm,
    solve_warm_with_state, solve_warm_without_nodes, solve_with_continuation,
};
pub use control::{AlphaStatus, Control, QRate, max_q_throttle, q_rate};
pub use dynamics::{
    Calm, EndoModel, ModelParams, Phase, PhaseParams, ProfileWind, SolidGroup, WindField,
    WindSample,
};
pub use error::EndoError;
pub use final_time::{
    FinalTimeMethod, FinalTimeOptions, Start, refine_mesh, solve_free_final_time, target_energy_nd,
};
pub use linear::{BandedSolver, BlockSolver, LinearError, LinearSolverKind, SparseLuSolver};
pub use newton::{NewtonOptions, NewtonReport, NewtonState, Termination};
pub use rise::vertical_rise;
pub use solution::{GuidanceCommand, NodeSolution, Solution, SolveCounters};
pub use transcription::{BlockJacobian, FdSystem, JacobianMethod, Mesh, MeshGrading};

#[cfg(test)]
mod testkit;
#[cfg(test)]
mod tests;
