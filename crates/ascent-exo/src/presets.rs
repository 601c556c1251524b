//! # Named presets: the settings that make the exo solver fly in a closed loop
//!
//! The report's 1 Hz exo closed loop (§11) flies with the solver's standard options and the
//! cycle policy's terminal phase below; `ascent-sim`'s exo phase uses these, and a library
//! user flying this solver gets the same settings:
//! - [`closed_loop_solver`]: the options of every cycle's solve (warm and cold);
//! - [`CLOSED_LOOP_TERMINAL_HOLD_S`]: no re-solve in the last 10 s of the final burn. As
//!   t_go → 0 the Jacobian of the terminal conditions with respect to the costate and t_go
//!   tends to a singular matrix; measured (1 Hz, 100 Hz RK4, no hold): the Mode 46 cases 39 and
//!   41 solve warm down to t_go ≈ 10 s and fail every cycle from t_go ≈ 9 s on, Modes
//!   31/41/43/51 solve to t_go < 1 s; holding for 10 s costs nothing measurable (case 9 inserts
//!   within 0.1 mm either way, case 39 within 6 cm);
//! - [`CLOSED_LOOP_TERMINAL_WINDOW_S`]: a final-burn solve that fails with less than 30 s to go
//!   starts the terminal phase early (case 40, Mode 46 with γ* = −2°, loses convergence between
//!   t_go = 10 s and 5 s).

use crate::solver::SolverOptions;

/// Terminal hold of the closed loop, s (module doc).
pub const CLOSED_LOOP_TERMINAL_HOLD_S: f64 = 10.0;

/// Terminal window of the closed loop, s (module doc).
pub const CLOSED_LOOP_TERMINAL_WINDOW_S: f64 = 30.0;

/// The solver options of every closed-loop cycle: [`SolverOptions::standard`].
pub fn closed_loop_solver() -> SolverOptions {
    SolverOptions::standard()
}
