//! # The `ascent` command line (clap derive)
//!
//! One subcommand per file: `check` ([`check`]), `plan` (open-loop solution, [`plan`]),
//! `fly` (closed-loop simulation, [`fly`]) and `mc` (Monte Carlo campaigns and the merge of
//! their shards, [`mc`]). A further command adds one variant to [`Command`]
//! and one arm to [`run`]. `plan` and `fly` take mission files loaded by [`crate::config`].
//!
//! Exit codes ([`EXIT_CODES_HELP`], printed by `ascent --help`): 0 success, 1 invalid input
//! (every error printed), 2 usage error (bad arguments, missing paths; clap's own parse errors
//! also exit 2), 3 the run could not finish (`plan::EXIT_RUN_FAILED`), 4 the mission cannot be
//! flown as given ([`EXIT_INFEASIBLE`]).

pub mod check;
pub mod fly;
pub mod mc;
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

/// The exit codes, as `ascent --help` prints them.
pub const EXIT_CODES_HELP: &str = "\
Exit codes:
  0  success
  1  invalid input (a file is malformed or physically invalid; every error is printed)
  2  usage error (bad arguments, a path that does not exist, an option that does nothing for
     this mission, an --out directory that cannot be written)
  3  the run could not finish (no converged solve, or the guidance lost the solution: more than
     --max-failures consecutive failed cycles)
  4  the mission cannot be flown as given (the target is proven out of reach before any solve,
     or the result fails a physics check: final mass below the empty stack, negative
     propellant margin, below the surface, target not reached, propellant out or ground impact
     before insertion)";

/// `ascent`: closed-loop optimal ascent guidance — mission files, planning, simulation.
#[derive(Debug, Parser)]
#[command(
    name = "ascent",
    version,
    about = "Closed-loop optimal ascent guidance of launch vehicles: check configuration \
             files, plan open-loop optimal ascents, fly them in closed loop, fly Monte Carlo \
             campaigns",
    long_about = None,
    after_help = EXIT_CODES_HELP
)]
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
    #[command(after_help = EXIT_CODES_HELP)]
    Check(check::CheckArgs),
    /// Solve the open-loop optimal trajectory of a mission (exo-atmospheric, endo-atmospheric,
    /// or linked from the pad to orbit) and fly it through the full dynamics to verify it.
    #[command(after_help = EXIT_CODES_HELP)]
    Plan(plan::PlanArgs),
    /// Fly a mission in closed loop (100 Hz simulation, 1 Hz guidance; endo and linked
    /// missions through the atmosphere and winds, linked ones through staging).
    #[command(after_help = EXIT_CODES_HELP)]
    Fly(fly::FlyArgs),
    /// Fly a Monte Carlo campaign of a mission with a `monte_carlo` block (dispersions and
    /// random wind pairs unknown to the guidance, §12), or merge the shards of one.
    #[command(after_help = EXIT_CODES_HELP)]
    Mc(mc::McArgs),
}

/// Runs a parsed command line, printing to stdout/stderr; returns the process exit code.
pub fn run(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Check(args) => ExitCode::from(check::run(&args)),
        Command::Plan(args) => ExitCode::from(plan::run(&args)),
        Command::Fly(args) => ExitCode::from(fly::run(&args)),
        Command::Mc(args) => ExitCode::from(mc::run(&args)),
    }
}

/// Parses `std::env::args` and runs (the whole of `main`).
pub fn main() -> ExitCode {
    run(Cli::parse())
}

#[cfg(test)]
mod tests {
    use clap::CommandFactory;

    use super::*;

    #[test]
    fn help_lists_only_existing_commands_and_the_exit_codes() {
        let mut cmd = Cli::command();
        let help = cmd.render_long_help().to_string();
        let names: Vec<&str> =
            cmd.get_subcommands().map(|c| c.get_name()).filter(|n| *n != "help").collect();
        assert_eq!(names, ["check", "plan", "fly", "mc"]);
        assert!(help.contains("Monte Carlo"), "{help}");
        let mc = cmd.find_subcommand_mut("mc").expect("mc");
        let sub: Vec<&str> =
            mc.get_subcommands().map(|c| c.get_name()).filter(|n| *n != "help").collect();
        assert_eq!(sub, ["merge"]);
        for line in [
            "Exit codes:",
            "0  success",
            "1  invalid input",
            "2  usage error",
            "3  the run could not finish",
            "4  the mission cannot be flown as given",
        ] {
            assert!(help.contains(line), "help lacks {line:?}:\n{help}");
        }
        assert_eq!(EXIT_INFEASIBLE, 4);
    }
}
