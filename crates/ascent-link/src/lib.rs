//! # ascent-link — the guidance from lift-off to orbit: phases, junction, cycle policy
//!
//! ## What it owns
//! - **The closed loop** ([`closed_loop`]): the seam a guidance phase's solver implements
//!   ([`PhaseSolver`]: the cycle's problem, solve cold, solve warm from the last solution, the
//!   command of a solution, time to go) and the one state machine that flies any phase
//!   ([`ClosedLoop`]: cold/warm starts, terminal hold, early hold on a late failure, the last
//!   good solution kept, failure counting, [`CycleRecord`]s and [`GuidanceStats`], under a
//!   [`CyclePolicy`]). `ascent-sim`'s exo and endo phases implement the seam; the linked phase
//!   is the next one.
//! - **The commands a vehicle flies** ([`command`], [`throttle`], [`air_relative`]): the
//!   thrust-direction laws ([`DirectionLaw`]), the per-step throttle law ([`ThrottleLaw`]: the
//!   eq. (42) acceleration limit and the q ≤ q_max feedback of eqs. (49)–(52)), the
//!   air-relative attitude law with its q·α limiter ([`AirRelativeAttitude`]), cut-off and
//!   ignition times ([`Command`]) and the typed failure of a cycle ([`GuidanceFailure`]); the
//!   simulator evaluates these laws without naming a solver crate.
//! - **The §10 link.** The report's integration of the two guidance algorithms (§10 eqs. 1–3): a fixed-point
//!   iteration on the state x(τ₁) at the junction τ₁ where the atmospheric part ends. From x(τ₁)
//!   the exo solver ([`ascent_exo`]) finds the optimal vacuum trajectory to orbit and returns the
//!   costate p̂ at τ₁; the endo solver ([`ascent_endo`]) solves the fixed-final-time TPBVP from the
//!   current state with p(τ₁) = p̂ ([`JunctionCostate`], App. C eq. 16) and returns a new x(τ₁);
//!   eq. (1) relaxes the update with ε. At the fixed point state and costate are continuous at τ₁
//!   ([`link`], module [`fixed_point`]). The exo arcs after τ₁ follow from the endo model's
//!   phases ([`exo_arcs_after`]: the rest of the current burn, later stages with their drops).
//!
//! ## Measured (crate tests, X-33 surrogate, |qα| limit, no 4 g limit; [`example`])
//! Mission i = 51.6°, against the endo-only extremal of the same problem (the endo solver alone flies pad to
//! orbit: t_f 321.318 s, m_f 33,854.7 kg at M = 100), linked at τ₁ = 200 / 230 / 260 / 290 s
//! (altitude ≈ 86 km at 200 s, above 110 km from 230 s on) with the exo part a single free burn to the Mode 43
//! circular target: converged in 8 / 9 / 10 / 14 iterations to δ = 1 mm, 1 mm/s; m_f higher
//! by 19.5 / 10.4 / 6.3 / 2.9 kg (0.058 % … 0.009 %), t_f within 0.06 s. The excess shrinks
//! with the vacuum part: it is what the exo model leaves out after τ₁ (drag, which at 200 s is
//! still q ≈ 10 Pa; inverse-square gravity, which its burns replace by linear gravity, §7.3).
//! The report's plain eq. (1) converges too (ε = 0.4: 29 iterations; ε = 1 diverges, ε = 0.5
//! stalls: [`fixed_point::Anderson`]), to the same extremal within 1 ms and 0.01 kg.
//! The three §6.2 missions (the Ω = −104° one with its five constraints as Mode 51) linked at
//! τ₁ = 230 s: 9 / 10 / 10 iterations, m_f +10.4 / +10.4 / +10.6 kg against their endo-only
//! extremals, t_f within 0.04 s.
//! Started from a junction-state guess alone ([`LinkStart::JunctionState`], 5 km and 100 m/s
//! off; the first endo solve is the §5.4 density continuation) it reaches the same extremal in
//! 11 iterations (from the endo-only trajectory: 8), so no endo-only solution is needed.
//! Staged: a two-stage variant (3 t dropped at 240 s) linked at the staging instant (the exo
//! part starts with the drop as its jettison, [`exo_arcs_after`]) and at 260 s converges in
//! 9 / 9 iterations, m_f +7.6 / +5.6 kg against its endo-only extremal (t_f within 0.03 s).
//!
//! Cost (`benches/link.rs`, `docs/benchmarks.md`): 3.4 ms for the τ₁ = 200 s link from the
//! endo-only trajectory, 2.4 ms for the next 1 Hz cycle (6 iterations; the endo LU factors are
//! carried across the iterations, the previous cycle's exo solution warms the first exo solve).
//!
//! The V&V table of these cases is `cargo xtask vv link` (`docs/vv/link.md`, `--check` in CI).
//!
//! ## Not yet
//! A closed loop flying the linked solution (endo guidance to τ₁, then exo), the `ascent` CLI,
//! the report's §12 vehicles (winged RLV, Ares I), and choosing τ₁ by altitude instead of time.
//!
//! ## What it never touches
//! The two solvers' internals, files, threads and the simulator (it defines what the simulator
//! flies, not how it flies). App. C's
//! fixed-point alternative for the endo sub-problem is not implemented (the endo part is the
//! finite-difference Newton solve of `ascent-endo`).

#![forbid(unsafe_code)]

pub mod air_relative;
pub mod arcs;
pub mod closed_loop;
pub mod command;
pub mod error;
pub mod example;
pub mod fixed_point;
pub mod junction;
pub mod throttle;

pub use air_relative::{AirData, AirRelativeAttitude, AlphaBlend};
pub use arcs::exo_arcs_after;
pub use closed_loop::{
    ClosedLoop, CycleKind, CyclePolicy, CycleRecord, GuidanceStats, PhaseSolver, SolveCounters,
};
pub use command::{Command, CommandError, DirectionLaw, GuidanceFailure, MIN_DIRECTION_NORM};
pub use error::LinkError;
pub use fixed_point::{LinkIterate, LinkOptions, LinkStart, LinkTermination, LinkedSolution, link};
pub use junction::JunctionCostate;
pub use throttle::{QFeedback, ThrottleInputs, ThrottleLaw};

#[cfg(test)]
mod tests;
