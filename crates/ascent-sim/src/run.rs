//! # `plan` and `fly` as library functions (used by the CLI and the V&V xtask)
//!
//! - [`plan`]: the open-loop optimal trajectory of an exo-atmospheric mission from its initial
//!   state (one cold `ascent-exo` solve, §7–8): arcs and durations, final mass, insertion orbit,
//!   solver termination and counters, κ₀ (§8 Property 1) and the trajectory sampled for output.
//! - [`fly`]: the closed loop of §11 — the 3-DOF simulator ([`crate::flight`]) at the mission's
//!   integration rate (100 Hz) with inverse-square gravity (J2 optional, [`FlyOptions::j2`]),
//!   guided at the mission's guidance rate (1 Hz) by [`crate::guidance::ExoGuidance`]; insertion
//!   accuracy against the target, final mass, coast and burn durations actually flown, guidance
//!   cycles and failures, the recorded trajectory.
//!
//! Both return typed reports ([`PlanReport`], [`FlyReport`]) that convert into the output
//! module's JSON summary ([`PlanReport::summary`], [`FlyReport::summary`]) and trajectory table
//! ([`PlanReport::table`], [`FlyReport::table`]); [`write_outputs`] writes the CSV and the SVG
//! figure (report Figs. 16–17) into a directory.
//!
//! Errors are [`RunError`]s naming the mission file; nothing here panics on any mission.

mod fly;
mod fly_endo;
mod insertion;
mod output;
mod plan;
mod plan_endo;
mod progress;

#[cfg(test)]
mod endo_tests;
#[cfg(test)]
mod tests;

use std::path::PathBuf;

pub use fly::{
    DEFAULT_CLI_MAX_WALL_S, DEFAULT_MAX_CONSECUTIVE_FAILURES, FlownArc, FlyOptions, FlyReport,
    PathLimits, fly,
};
pub use fly_endo::{fly_endo, fly_endo_with_wind, resolve_wind};
pub use insertion::{Insertion, InsertionErrors, insertion_errors};
pub use output::{
    FIGURE_FILE, FigureSet, GEODETIC_ALT_M, RunFigures, TRAJECTORY_FILE, write_outputs,
};
pub(crate) use plan::launch_frames;
pub use plan::{PLAN_SAMPLE_PERIOD_S, PlanArc, PlanReport, PlanSample, plan};
pub use plan_endo::{
    EndoPlanOptions, EndoPlanReport, MAX_PLAN_NODES, final_mass_text, plan_endo, plan_endo_with,
};

use crate::flight::FlightError;

/// Lowest point (geodetic altitude, time) of a trajectory table with ECI positions
/// ([`crate::feasibility::lowest_altitude`]).
pub fn lowest_altitude_of_table(table: &crate::output::Table) -> Option<(f64, f64)> {
    use crate::output::names;
    let t = table.values(names::T_S).ok()?;
    let x = table.values(names::R_ECI_X_M).ok()?;
    let y = table.values(names::R_ECI_Y_M).ok()?;
    let z = table.values(names::R_ECI_Z_M).ok()?;
    crate::feasibility::lowest_altitude(
        (0..t.len()).map(|k| (t[k], nalgebra::Vector3::new(x[k], y[k], z[k]))),
    )
}
use crate::output::OutputError;
use crate::setup::SetupError;

/// Why `plan` or `fly` failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The mission cannot be set up for the exo guidance.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// The open-loop solve failed.
    #[error("{}: the exo solver failed from the initial state: {source}", file.display())]
    Solve {
        /// Mission file.
        file: PathBuf,
        /// The exo crate's error.
        source: ascent_exo::ExoError,
    },
    /// The simulation could not be set up or continued.
    #[error("{}: simulation: {source}", file.display())]
    Flight {
        /// Mission file.
        file: PathBuf,
        /// The simulator's error.
        source: FlightError,
    },
    /// A run option is out of range.
    #[error("run option {quantity} = {value} is out of range (allowed: {allowed})")]
    InvalidOption {
        /// Which option.
        quantity: &'static str,
        /// The value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// The wind pair of an endo flight cannot be resolved.
    #[error("{}: winds: {message}", file.display())]
    Wind {
        /// Mission file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The endo open-loop solve failed.
    #[error("{}: the endo solver failed from the initial state: {source}", file.display())]
    EndoSolve {
        /// Mission file.
        file: PathBuf,
        /// The endo crate's error.
        source: ascent_endo::EndoError,
    },
    /// Writing the outputs failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}
