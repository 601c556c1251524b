//! # ascent-exo — exo-atmospheric optimal ascent by analytical multiple shooting
//!
//! ## Executive summary
//! The report's vacuum guidance (§7, §8, App. B) as a library: given the current inertial
//! state and mass, a sequence of burns (thrust, mass flow, fixed durations except the last)
//! and optimised coasts, and a set of terminal conditions (`ascent-modes`), it finds the
//! minimum-propellant primer-vector steering to orbit insertion. Burn arcs use the linear
//! gravity model with closed-form costate and Milne thrust quadratures (§7.3–7.4); coasts use
//! an exact universal-variable Kepler solution (§7.5); the nodes between arcs are unknowns of a
//! multiple-shooting system (§7.6–7.7) with an analytic Jacobian (App. B), solved by Powell's
//! dog-leg trust-region method (§7.8) with the sin-parameterised coast (eq. 36–37) so that a
//! zero-length optimal coast needs no special code, and with H(τ_f) = 0 replaced by a costate
//! normalisation (§8 Property 1–3, eq. 13).
//!
//! Measured against the report's V&V (Table 8, burn–coast–burn from `exo-test-state.md`):
//! case 9 second burn 334.417 s (AMS 334.398, OTIS 334.721), case 17 301.369 s (AMS 301.366,
//! OTIS 302.146), case 39 coast 0 s, burn 269.21 s (AMS 0 s / 267.91 s, OTIS 0.99 s /
//! 272.53 s). A cold solve takes 12–24 dog-leg iterations over 5–7 ω passes in 36 of the 41
//! cases (58 in case 39), 75–193 when the first seed fails (cases 4, 20, 40, 41); a warm 1 Hz
//! cycle takes 2 (one ω pass). Speed (`docs/benchmarks.md`, bench profile, shared 2-core Zen 1):
//! a cold solve of case 9 or 33 ≈ 3.5 M instructions, 0.43–0.73 ms median (issue target 1 ms);
//! a warm cycle ≈ 105 k instructions, 13–19 µs median (target 50 µs).
//! In a 1 Hz closed loop under inverse-square gravity (test
//! `closed_loop_case9_reaches_the_target_orbit`) case 9 is inserted within 0.3 m, 0.001 m/s
//! and 0.0004°.
//!
//! From a caller's guess ([`solve_from_guess`], [`ExoGuess`]): over 1000 seeded trials on the
//! 41 cases with the initial primer and p_r each rotated by up to 60°, their magnitudes × [½, 2],
//! the coast ± 100 % and the final burn ± 20 %, 89.8 % converge to the cold-start optimum from
//! the guess alone and 99.4 % with the safeguard [`solve_guarded`] (target 99 %;
//! `cargo xtask vv exo-robustness`, `docs/vv/exo-robustness.md`; over six seeds, 6000 trials:
//! 89.2 % and 99.35 %, every seed ≥ 99.0 %, 97.3 % without the accuracy test). The safeguard
//! runs the cold start when the guess's solve fails or its root fails the optimality check
//! (9.6 % of the trials), or when the guess's stated accuracy ([`GuessAccuracy`]) excludes its
//! root (1.1 %, never on a trial whose root was the optimum). The raw misses: 7.0 % do not
//! converge (the dog-leg stalls), 1.7 % land on another extremal that passes every checked
//! first-order condition, 1.5 % on a falsely collapsed coast that the check flags; the 0.6 %
//! the safeguard still misses are other local extremals (final burns 85–151 s longer) that the
//! stated accuracy admits.

//! ## Formulation (burn–coast–burn, M = 3 arcs, 32 unknowns)
//! | block | unknowns z | size | residual s | equation |
//! |---|---|---|---|---|
//! | initial costate | p_r(τ₀), p_V(τ₀) | 6 | normalisation ‖p_r‖² + ω₀²‖p_V‖² − 1 | §8 eq. (13), replaces eq. (33) |
//! | MECO node | y_MECO⁺ = (r, V, p_r, p_V) | 12 | y_MECO⁻ − y_MECO⁺ (burn 1: eq. 15, 19 with Milne eq. 21) | eqs. (22), (25)–(26) |
//! | OMS node | y_OMS⁺ | 12 | y_OMS⁻ − y_OMS⁺ (Kepler state, eq. 15 costate) | eqs. (23), (27)–(28) |
//! | coast | z_c: t_c = (t_max/2)(1 + sin z_c) | 1 | (1 + sin z_c)·H₀(y_OMS⁺) | eqs. (36)–(37), (29) ⇔ (14) |
//! | final burn | t_f (duration) | 1 | 6 terminal conditions at y_f | eq. (32) via [`ascent_modes::TerminalConditions`] |
//!
//! Any sequence of fixed burns and free coasts ending in a free burn is accepted (single burn:
//! 7 unknowns; burn–burn: 19; coast–burn for a solve started during a coast: 20). The unknowns
//! are the *physical* non-dimensional (r, V, p_r, p_V), not the report's ω-scaled x = (r, V/ω),
//! λ = (p_V, −p_r/ω): each arc has its own ω, and continuity holds for the physical vector
//! (`node.rs`). Times inside an arc are relative to its start (`burn.rs`), which is equivalent
//! to eq. (19)–(20) and better conditioned.
//!
//! ## Assumptions
//! - Vacuum, non-rotating spherical Earth: WGS-84's μ = 3.986004418e14 m³/s² and
//!   R₀ = 6,378,137 m unless the problem carries other scales ([`ExoProblem::with_scales`]).
//! - Linear gravity g = −ω²r in burns, ω = √(μ/r̄³) per arc with r̄ the mean of the arc's end
//!   radii on the converged trajectory (fixed-point passes in `solver.rs`); inverse-square
//!   gravity (Kepler) for the state in coasts, linear-gravity costate (eq. 15) in coasts, as the
//!   report.
//! - Constant thrust and mass flow per burn; all burns but the last have fixed durations; mass is
//!   dropped only at burn starts (`jettison_before_kg`). No throttling, no singular arcs.
//! - Terminal conditions are supplied by the caller in the same inertial frame (non-dimensional).
//!
//! ## Limitations
//! - The linear-gravity burns give open-loop insertion errors of 1–3.5 km in radius and
//!   1.6–2.9 m/s in speed under true inverse-square gravity (test
//!   `regress_open_loop_steering_under_inverse_square_gravity`); closed-loop re-solving removes
//!   them, as in the report.
//! - Cold starts seed in-plane primers only (`guess.rs`); full-state targets are ill-conditioned
//!   in the costate (one near-flat direction) and need hundreds of iterations.
//! - The coast costate is the linear-gravity one (report's choice), not Lawden's.
//! - H(τ_f) = 0 is never enforced: [`ExoSolution::kappa0`] reports κ₀ of §8 Property 1, which
//!   must be positive for the solution to be a true extremal; [`ExoSolution::optimality`]
//!   checks it together with the sign of the switching function at a coast on its bound (a
//!   coast collapsed to zero by eq. 37's sin parameterisation although a longer coast would save
//!   propellant is a root of s(z) = 0 but not a KKT point).
//! - Lawden's interior conditions (primer magnitude below its ignition value in a coast,
//!   switching function ≥ 0 through the final burn) fail even at the cold optima, by up to 38 %
//!   of the primer over a 330 s coast: the report's linear-gravity coast costate (eq. 15 with an
//!   isotropic gravity gradient) is not Lawden's. They are reported, not required
//!   (`optimality.rs`).
//!
//! ## Interfaces
//! - Input: [`ExoProblem`] (SI) and `&dyn TerminalConditions`; options [`SolverOptions`].
//! - Entry points: [`solve`] (cold start), [`solve_warm`] (previous solution shifted in
//!   time), [`solve_from_guess`] (an SI [`ExoGuess`]: initial primer, primer rate, coasts, final
//!   burn; validated, [`GuessError`]), [`solve_guarded`] (guess first, cold start when the guess
//!   fails or its root fails the optimality check, cold-start comparison when the guess's
//!   stated accuracy [`GuessAccuracy`] excludes its root; [`SolvePath`] records which).
//! - Output: [`ExoSolution`] — arcs and durations, [`ExoSolution::thrust_direction`] at any
//!   time, [`ExoSolution::state_at`], insertion state and mass, the costate at the initial time
//!   for the endo/exo link ([`ExoSolution::initial_costate_nd`]), [`SolveStats`],
//!   [`ExoSolution::to_guess`], and the maximum-principle check [`ExoSolution::optimality`].
//! - Errors: [`ExoError`] (data-carrying, `#[non_exhaustive]`); no panics on bad input.
//! - Building blocks, public for reuse and testing: [`kepler`] (universal-variable Kepler with
//!   STM) and [`dogleg`] (Powell's hybrid method on any [`NonlinearSystem`]).
//!
//! ## User guide
//! ```
//! use ascent_exo::{ArcSpec, BurnDuration, ExoProblem, SolverOptions, solve};
//! use ascent_modes::Mode43;
//! use nalgebra::Vector3;
//! // Report case 9 (Table 6): perigee 300 km, e = 0.1, i = 51.6°, insertion at perigee.
//! let rp = (6_378_137.0 + 300e3) / 6_378_137.0;
//! let mode = Mode43::new(rp / 0.9, 0.1, 51.6_f64.to_radians(), Vector3::z()).unwrap();
//! let problem = ExoProblem::new(
//!     Vector3::new(1120667.7645, -5525518.7160, 3170101.4071), // m, exo-test-state.md
//!     Vector3::new(1629.2691, 48.1590, 1969.8560),             // m/s
//!     70_000.0,
//!     vec![
//!         ArcSpec::Burn { thrust_newton: 2.303e6, mass_flow_kg_s: 330.1129,
//!             duration: BurnDuration::Fixed { duration_s: 81.7902 }, jettison_before_kg: 0.0 },
//!         ArcSpec::Coast { max_duration_s: 600.0 },
//!         ArcSpec::Burn { thrust_newton: 29_269.0, mass_flow_kg_s: 9.044265,
//!             duration: BurnDuration::Free, jettison_before_kg: 37_557.0 },
//!     ],
//! ).unwrap();
//! let sol = solve(&problem, &mode, &SolverOptions::standard()).unwrap();
//! assert!((sol.final_burn_duration_s() - 334.4).abs() < 1.0);
//! let u = sol.thrust_direction(0.0).unwrap(); // unit thrust direction to command now
//! assert!((u.norm() - 1.0).abs() < 1e-12);
//! ```
//! For 1 Hz closed-loop cycles, call [`solve_warm`] with the previous solution and the time
//! elapsed since its initial state.
//!
//! ## What it never touches
//! Files, vehicle configuration, the atmosphere, the simulation clock or any global state: it
//! evaluates closed-form arcs and solves one small dense system per call.
//!
//! ## References
//! - P. Lu et al., the report's §7–8 and App. B (analytical multiple shooting, Properties 1–3).
//! - M. J. D. Powell, "A hybrid method for nonlinear equations", 1970; MINPACK `hybrj` (1980).
//! - W. H. Goodyear, *Astron. J.* 70 (1965) 189, doi:10.1086/109713 (Kepler partials).

mod burn;
mod coast;
pub mod dogleg;
mod error;
mod from_guess;
mod guess;
pub mod kepler;
mod node;
mod optimality;
pub mod presets;
mod problem;
mod safeguard;
mod shooting;
mod solution;
mod solver;
mod units;

pub use dogleg::{DoglegOptions, DoglegReport, NonlinearSystem, Termination};
pub use error::{ArcSequenceError, ExoError, GuessError};
pub use from_guess::{ExoGuess, GuessAccuracy, solve_from_guess, validate_guess};
pub use optimality::{
    ArcOptimality, CoastBound, CoastCurvature, CoastSwitch, LawdenSign, Optimality,
    SWITCHING_ABS_TOL, Violation,
};
pub use problem::{ArcSpec, BurnDuration, ExoProblem};
pub use safeguard::{GuardedSolution, GuessRejection, MASS_TIE_KG, SolvePath, solve_guarded};
pub use solution::{ArcKind, ArcSolution, ExoSolution, SolveStats, TrajectoryPoint};
pub use solver::{SolverOptions, solve, solve_warm};
