//! `ascent fly MISSION.ron [--json] [--out DIR] [--j2] [--hold S]`: the closed-loop
//! exo-atmospheric flight of a mission ([`crate::run::fly`]: 100 Hz simulation, 1 Hz exo
//! guidance, report §11). Output and exit codes as `ascent plan` ([`super::plan`]); exit
//! [`super::plan::EXIT_RUN_FAILED`] when the vehicle does not reach insertion.

use std::fmt::Write as _;
use std::path::PathBuf;

use clap::Args;

use super::EXIT_OK;
use super::plan::{
    CliOutput, EXIT_RUN_FAILED, fail, insertion_text, json_line, kind_word, load, write_files,
};
use crate::run::{FlyOptions, FlyReport, fly};

/// Arguments of `ascent fly`.
#[derive(Debug, Args)]
pub struct FlyArgs {
    /// The mission file.
    pub mission: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write the trajectory CSV and SVG plots into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Fly with J2 gravity (the guidance does not model it).
    #[arg(long)]
    pub j2: bool,
    /// Terminal hold: stop re-solving when less final burn than this remains, s.
    #[arg(long, value_name = "S", default_value_t = crate::guidance::DEFAULT_TERMINAL_HOLD_S)]
    pub hold: f64,
}

/// The human summary of a flight.
pub fn fly_text(r: &FlyReport, files: &[String]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "fly {} ({})", r.mission_name, r.mission_file.display());
    let _ = writeln!(out, "  target:    {}", r.target_mode);
    let g = &r.guidance;
    let _ = writeln!(
        out,
        "  outcome:   {:?} at t = {:.3} s{}",
        r.outcome,
        r.final_state.t_s,
        if r.converged { "" } else { " — guidance NOT converged at the end" }
    );
    let _ = writeln!(
        out,
        "  guidance:  {} cycles ({} warm, {} cold, {} terminal hold ({} entered on a failed solve), {} failed), {} iterations (max {} per cycle), {:.0} ms total, {:.1} ms max per cycle",
        g.n_cycles,
        g.n_warm,
        g.n_cold,
        g.n_hold,
        g.n_early_hold,
        g.n_failures,
        g.n_iterations,
        g.max_iterations,
        g.wall_total_s * 1e3,
        g.wall_max_s * 1e3
    );
    let _ = writeln!(
        out,
        "  simulator: {} steps, {} events, {:.2} s wall",
        r.counters.n_steps, r.counters.n_events, r.wall_time_s
    );
    let _ = writeln!(out, "  arcs flown:");
    for a in &r.arcs {
        let stage = a.stage.map_or(String::from("       "), |s| format!("stage {s}"));
        let _ = writeln!(
            out,
            "    {:<5} {stage}  t = {:>9.3} s  duration {:>9.3} s",
            kind_word(a.kind),
            a.start_time_s,
            a.duration_s
        );
    }
    let _ = writeln!(out, "  final mass {:.2} kg", r.final_mass_kg);
    insertion_text(&mut out, &r.insertion, &r.insertion_error);
    for f in files {
        let _ = writeln!(out, "  wrote {f}");
    }
    out
}

/// Runs `ascent fly` in-process.
pub fn execute(args: &FlyArgs) -> CliOutput {
    let mission = match load(&args.mission) {
        Ok(m) => m,
        Err(out) => return out,
    };
    let options = FlyOptions { j2: args.j2, terminal_hold_s: args.hold, ..FlyOptions::standard() };
    let report = match fly(&mission, &options) {
        Ok(r) => r,
        Err(e) => return fail(&e),
    };
    let mut summary = report.summary();
    if let Err(out) =
        write_files(args.out.as_deref(), report.table(), &report.mission_name, &mut summary)
    {
        return out;
    }
    let stdout = if args.json {
        match json_line(&summary) {
            Ok(s) => s,
            Err(out) => return out,
        }
    } else {
        fly_text(&report, &summary.files)
    };
    let code = if report.inserted { EXIT_OK } else { EXIT_RUN_FAILED };
    CliOutput { stdout, stderr: String::new(), code }
}

/// Runs `ascent fly`, printing; returns the exit code.
pub fn run(args: &FlyArgs) -> u8 {
    execute(args).print()
}
