//! # ascent-link — one liftoff-to-orbit extremal
//!
//! **Status: not yet implemented** (tracked by a later issue). This crate holds only its charter
//! until then; nothing here is callable.
//!
//! ## What it will own
//! The fixed-point iteration of report §10 (eqs. 1–3) on the state at the endo/exo junction τ₁:
//! the exo solver (`ascent-exo`) returns the costate at τ₁ for a guessed state, the endo solver
//! (`ascent-endo`) solves the TPBVP from lift-off with that final costate, and the relaxation
//! parameter ε damps the update until state and costate are continuous at τ₁. App. C's
//! fixed-point alternative for the endo sub-problem is an option here.
//!
//! ## What it never touches
//! The physics models, the two solvers' internals, files and the simulator.
