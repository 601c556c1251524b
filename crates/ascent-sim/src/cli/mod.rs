//! # The `ascent` command line (clap derive)
//!
//! One subcommand per file: `check` ([`check`]) today; `plan` (open-loop solution), `fly`
//! (closed-loop simulation) and `mc` (Monte Carlo) slot in as `cli/plan.rs`, `cli/fly.rs`,
//! `cli/mc.rs`, each adding one variant to [`Command`] and one arm to [`run`]. All of them take
//! mission files loaded by [`crate::config`].
//!
//! Exit codes: 0 success, 1 invalid input (every error printed), 2 usage error (bad arguments,
//! missing paths; clap's own parse errors also exit 2).

pub mod check;
pub mod fly;
pub mod plan;
pub mod report;
mod verdict;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

/// Exit code for success.
pub const EXIT_OK: u8 = 0;
/// Exit code when any input file is invalid.
pub const EXIT_INVALID: u8 = 1;
/// Exit code for usage errors.
pub const EXIT_USAGE: u8 = 2;
/// Exit code when the mission cannot be flown as given: the pre-flight diagnosis proves the
/// target out of reach, or the result fails a physics check (final mass below the empty stack,
/// below the surface, target missed, propellant out before insertion) — [`crate::feasibility`].
/// (3, [`plan::EXIT_RUN_FAILED`], is a run that could not finish: no converged solve, a lost
/// guidance.)
pub const EXIT_INFEASIBLE: u8 = 4;

/// `ascent`: closed-loop optimal ascent guidance — mission files, planning, simulation.
#[derive(Debug, Parser)]
#[command(name = "ascent", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Validate mission, vehicle, launch-site, aero-table or wind-library files and print a
    /// summary of each (a directory checks every `.ron` file below it).
    Check(check::CheckArgs),
    /// Solve the open-loop optimal trajectory of a mission (exo- or endo-atmospheric).
    Plan(plan::PlanArgs),
    /// Fly a mission in closed loop (100 Hz simulation, 1 Hz guidance; endo missions through
    /// the atmosphere and winds).
    Fly(fly::FlyArgs),
}

/// Runs a parsed command line, printing to stdout/stderr; returns the process exit code.
pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Check(args) => ExitCode::from(check::run(&args)),
        Command::Plan(args) => ExitCode::from(plan::run(&args)),
        Command::Fly(args) => ExitCode::from(fly::run(&args)),
    }
}

/// Parses `std::env::args` and runs (the whole of `main`).
pub fn main() -> ExitCode {
    run(Cli::parse())
}
