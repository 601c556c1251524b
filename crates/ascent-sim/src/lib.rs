//! # ascent-sim — closed-loop simulation, mission files and the `ascent` tool
//!
//! The top of the numerical stack: it turns RON mission files into validated models, flies the
//! vehicle in a 3-DOF closed loop with the optimal guidance of the lower crates in the loop, and
//! writes what a user looks at (summaries, CSV, SVG, JSON).
//!
//! | module | owns |
//! |---|---|
//! | [`config`] | the RON file formats (sites, vehicles, aero tables, missions) as serde DTOs with `deny_unknown_fields` and a schema version, converted once into the validated domain types of `ascent-frames` / `ascent-models`; errors name the file, line, field and allowed range |
//! | [`wind_library`] | the committed library of guidance/actual wind-profile pairs (`fixtures/winds/`) |
//! | [`flight`] | the 100 Hz point-mass simulator (report §6.3, §11, §12): integer time, RK4 with exact event stepping (cut-off, staging, depletion, guidance cycles), gravity, thrust with back pressure, aerodynamics in the zero-sideslip frame, winds; the [`flight::Guidance`] seam; the trajectory recorder |
//! | [`setup`] | mission → solver problem: arcs, masses and terminal conditions for `ascent-exo`; [`setup::endo`]: the endo model (vehicle phase, US-76, told wind, Q_α, 4 g), terminal set, J* and throttle law for `ascent-endo` |
//! | [`guidance`] | the exo, endo and linked phases of the closed loop, each an [`ascent_link::PhaseSolver`] flown by the library's one cycle policy [`ascent_link::ClosedLoop`] (terminal hold, early hold, last good solution, failure counting): exo ([`guidance::ExoPhase`]: the remaining burn/coast sequence from the vehicle's discrete state, primer-vector steering between cycles, exact ignition and cut-off scheduling) and endo ([`guidance::EndoPhase`]: vertical rise, cold then warm 1 Hz FD solves with mesh-shift retries, the sensed-wind estimate, node-attitude polyline, per-step throttle law, exact cut-off), linked ([`guidance::linked::LinkedGuidance`]: the §10 linked problem every cycle to the junction τ₁, staging, then the exo phase, the hand-over measured) |
//! | [`run`] | `plan` (open loop) and `fly` (closed loop) as library calls shared by the CLI and `xtask`: one pipeline over every mission kind (exo only, endo only, linked from the pad to orbit) |
//! | [`output`] | CSV tables, self-contained SVG figures (no font dependency), JSON summaries |
//! | [`monte_carlo`] | Monte Carlo campaigns (§12): per-run draws from (seed, k), the dispersed vehicle, aerodynamics and atmosphere the guidance is not told, rayon runs, `runs.csv` and the Table 20 summary, shard merging |
//! | [`cli`] | the `ascent` command line: `check`, `plan`, `fly`, `mc` |
//!
//! ## Assumptions
//! Point-mass vehicle, perfect navigation, no actuator dynamics unless an
//! [`flight::ActuatorModel`] is given, ECI frozen at lift-off with X through Greenwich (report
//! §3.1), Earth rotation through the Earth-relative velocity. Everything is deterministic: one
//! flight runs on one thread, and Monte-Carlo sample k seeds its draws from (master seed, k).
//!
//! ## What it never touches
//! Solver internals: it calls `ascent-exo` / `ascent-endo` through their public problem,
//! solution and preset types only, and its simulator ([`flight`]) names no solver crate.

pub mod cli;
pub mod config;
pub mod feasibility;
pub mod flight;
pub mod guidance;
pub mod monte_carlo;
pub mod output;
pub mod run;
pub mod setup;
pub mod wind_library;
