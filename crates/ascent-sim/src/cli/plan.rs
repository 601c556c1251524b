//! `ascent plan MISSION.ron [--json] [--out DIR] [--wind-pair N [--wind-library FILE]]`: the
//! open-loop optimal trajectory of a mission: exo-atmospheric ([`crate::run::plan`]) or
//! endo-atmospheric ([`crate::run::plan_endo`], report §6.2; `--out` writes the Figs. 7–13 set
//! from the solution's nodes). Prints a human summary (default) or one JSON
//! object ([`crate::output::RunSummary`], `--json`); `--out DIR` writes the trajectory CSV and
//! the altitude/speed/pitch/yaw SVG (report Figs. 16–17).
//!
//! Exit codes: 0 converged; 1 invalid or unsupported mission (the message says why); 2 usage;
//! [`EXIT_RUN_FAILED`] when the solve fails (or, for `fly`, the flight does not insert).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;

use super::{EXIT_INVALID, EXIT_OK};
use crate::config::{MissionConfig, load_mission_file};
use crate::output::{RunSummary, to_json_string};
use crate::run::{
    EndoPlanReport, FlyOptions, Insertion, InsertionErrors, PathLimits, PlanReport, RunError, plan,
    plan_endo, write_atmospheric_outputs, write_outputs,
};

/// Exit code when the mission is valid but the solve (plan) or the flight (fly) failed.
pub const EXIT_RUN_FAILED: u8 = 3;

/// Arguments of `ascent plan`.
#[derive(Debug, Args)]
pub struct PlanArgs {
    /// The mission file.
    pub mission: PathBuf,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write the trajectory CSV and SVG plots into this directory.
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Endo missions: plan with the guidance profile of wind pair N of the wind library.
    #[arg(long, value_name = "N")]
    pub wind_pair: Option<usize>,
    /// The wind library of --wind-pair (default: the one the mission's `winds` names).
    #[arg(long, value_name = "FILE")]
    pub wind_library: Option<PathBuf>,
}

/// What a command prints and its exit code (the commands run in-process, so tests can read
/// their output without the binary).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct CliOutput {
    /// Text for stdout.
    pub stdout: String,
    /// Text for stderr.
    pub stderr: String,
    /// Process exit code.
    pub code: u8,
}

impl CliOutput {
    /// An error message (`error: …`) and its exit code.
    pub fn error(message: impl std::fmt::Display, code: u8) -> Self {
        Self { stdout: String::new(), stderr: format!("error: {message}\n"), code }
    }

    /// Prints the output and returns the exit code.
    pub fn print(self) -> u8 {
        print!("{}", self.stdout);
        eprint!("{}", self.stderr);
        self.code
    }
}

/// Loads the mission (the error output on failure).
pub(crate) fn load(path: &Path) -> Result<MissionConfig, CliOutput> {
    load_mission_file(path).map_err(|e| CliOutput::error(e, EXIT_INVALID))
}

/// The output of a run error.
pub(crate) fn fail(e: &RunError) -> CliOutput {
    let code = match e {
        RunError::Setup(_) | RunError::InvalidOption { .. } | RunError::Wind { .. } => EXIT_INVALID,
        _ => EXIT_RUN_FAILED,
    };
    CliOutput::error(e, code)
}

/// Writes the outputs if asked and records them in the summary.
pub(crate) fn write_files(
    out: Option<&Path>,
    table: Result<crate::output::Table, crate::output::OutputError>,
    label: &str,
    summary: &mut RunSummary,
    atmospheric: Option<&PathLimits>,
) -> Result<(), CliOutput> {
    let Some(dir) = out else { return Ok(()) };
    let files = table
        .map_err(RunError::from)
        .and_then(|t| match atmospheric {
            Some(limits) => write_atmospheric_outputs(dir, &t, label, limits),
            None => write_outputs(dir, &t, label),
        })
        .map_err(|e| fail(&e))?;
    summary.files = files.iter().map(|p| p.display().to_string()).collect();
    Ok(())
}

/// The summary as one line of JSON.
pub(crate) fn json_line(summary: &RunSummary) -> Result<String, CliOutput> {
    to_json_string(summary, false)
        .map(|s| format!("{s}\n"))
        .map_err(|e| CliOutput::error(e, EXIT_RUN_FAILED))
}

/// Insertion lines shared by `plan` and `fly`.
pub(crate) fn insertion_text(out: &mut String, ins: &Insertion, err: &InsertionErrors) {
    let r0 = ascent_models::earth::EQUATORIAL_RADIUS_M;
    if let Some(e) = ins.elements {
        let _ = writeln!(
            out,
            "  orbit:     a = {:.3} km, e = {:.6}, i = {:.4}°, Ω = {:.4}°, ω = {:.4}°, ν = {:.4}°",
            e.semi_major_axis_m / 1e3,
            e.eccentricity,
            e.inclination_rad.to_degrees(),
            e.raan_rad.to_degrees(),
            e.arg_periapsis_rad.to_degrees(),
            e.true_anomaly_rad.to_degrees(),
        );
    }
    let _ = writeln!(
        out,
        "  state:     r = {:.3} km (altitude {:.3} km), V = {:.3} m/s, γ = {:.4}°",
        ins.radius_m / 1e3,
        (ins.radius_m - r0) / 1e3,
        ins.speed_m_s,
        ins.flight_path_angle_rad.to_degrees()
    );
    let mut parts = Vec::new();
    let mut add = |name: &str, v: Option<f64>, unit: &str, scale: f64| {
        if let Some(v) = v {
            parts.push(format!("{name} {:+.3e}{unit}", v * scale));
        }
    };
    add("Δa", err.da_m, " m", 1.0);
    add("Δe", err.de, "", 1.0);
    add("Δi", err.di_rad, "°", 1.0_f64.to_degrees());
    add("ΔΩ", err.draan_rad, "°", 1.0_f64.to_degrees());
    add("Δω", err.dargp_rad, "°", 1.0_f64.to_degrees());
    add("Δr", err.dr_m, " m", 1.0);
    add("ΔV", err.dv_m_s, " m/s", 1.0);
    add("Δγ", err.dfpa_rad, "°", 1.0_f64.to_degrees());
    if !parts.is_empty() {
        let _ = writeln!(out, "  vs target: {}", parts.join(", "));
    }
}

/// Arc kind in words.
pub(crate) fn kind_word(k: ascent_exo::ArcKind) -> &'static str {
    match k {
        ascent_exo::ArcKind::Burn => "burn",
        ascent_exo::ArcKind::Coast => "coast",
    }
}

/// The human summary of a plan.
pub fn plan_text(r: &PlanReport, files: &[String]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "plan {} ({})", r.mission_name, r.mission_file.display());
    let _ = writeln!(out, "  target:    {}", r.target_mode);
    let _ = writeln!(
        out,
        "  solver:    {:?} in {} iterations ({} ω passes, seed {}), |residual| = {:.2e}, κ₀ = {:.4} ({}), {:.0} ms",
        r.termination,
        r.n_iterations,
        r.n_passes,
        r.seed,
        r.residual_norm,
        r.kappa0,
        if r.kappa0 > 0.0 { "extremal, §8 Property 1" } else { "NOT an extremal: κ₀ ≤ 0" },
        r.wall_time_s * 1e3
    );
    let _ = writeln!(out, "  arcs:");
    for a in &r.arcs {
        let stage = a.stage.map_or(String::from("       "), |s| format!("stage {s}"));
        let _ = writeln!(
            out,
            "    {:<5} {stage}  t = {:>9.3} s  duration {:>9.3} s  mass {:>10.2} → {:>10.2} kg",
            kind_word(a.kind),
            a.start_time_s,
            a.duration_s,
            a.start_mass_kg,
            a.end_mass_kg
        );
    }
    let _ = writeln!(
        out,
        "  insertion at t = {:.3} s, final mass {:.2} kg (open loop, the solver's linear-gravity burns)",
        r.insertion_time_s, r.final_mass_kg
    );
    insertion_text(&mut out, &r.insertion, &r.insertion_error);
    if let Some(m) = r.propellant_margin_kg {
        let _ = writeln!(
            out,
            "  last-stage propellant margin: {m:.2} kg{}",
            if m < 0.0 { " — NOT ENOUGH PROPELLANT" } else { "" }
        );
    }
    for f in files {
        let _ = writeln!(out, "  wrote {f}");
    }
    out
}

/// The human summary of an endo plan.
pub fn endo_plan_text(r: &EndoPlanReport, files: &[String]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "plan {} ({})", r.mission_name, r.mission_file.display());
    let _ = writeln!(out, "  target:    {}", r.target_mode);
    let c = &r.counters;
    let _ = writeln!(
        out,
        "  solver:    endo FD, {} intervals: {} ε steps ({} halvings), {} Newton iterations, {} secant steps, |defects| = {:.2e}, {:.0} ms",
        r.n_intervals,
        c.epsilon_steps,
        c.epsilon_halvings,
        c.newton_iterations,
        c.final_time_iterations,
        r.residual_norm,
        r.wall_time_s * 1e3
    );
    let _ = writeln!(
        out,
        "  start:     t = {:.3} s after the vertical rise, mass {:.2} kg",
        r.start_time_s, r.start_mass_kg
    );
    let _ = writeln!(
        out,
        "  insertion at t_f = {:.3} s, final mass {:.2} kg (open loop)",
        r.insertion_time_s, r.final_mass_kg
    );
    let _ = writeln!(
        out,
        "  peaks at the nodes: q {:.1} Pa, |qα| {:.2} Pa·rad ({} nodes on the limit{}), thrust {:.3} g",
        r.max_q_pa,
        r.max_q_alpha_pa_rad,
        r.n_q_alpha_limited,
        r.limits.q_alpha_max_pa_rad.map_or_else(String::new, |l| format!(" {l:.2}")),
        r.max_thrust_accel_m_s2 / 9.80665
    );
    if let Some(i) = r.wind_pair {
        let _ = writeln!(out, "  wind:      guidance profile of pair {i}");
    }
    insertion_text(&mut out, &r.insertion, &r.insertion_error);
    for f in files {
        let _ = writeln!(out, "  wrote {f}");
    }
    out
}

fn execute_endo(args: &PlanArgs, mission: &MissionConfig) -> CliOutput {
    let options = FlyOptions {
        wind_pair: args.wind_pair,
        wind_library: args.wind_library.clone(),
        ..FlyOptions::standard()
    };
    let report = match plan_endo(mission, &options) {
        Ok(r) => r,
        Err(e) => return fail(&e),
    };
    let mut summary = report.summary();
    if let Err(out) = write_files(
        args.out.as_deref(),
        report.table(),
        &report.mission_name,
        &mut summary,
        Some(report.limits()),
    ) {
        return out;
    }
    let stdout = if args.json {
        match json_line(&summary) {
            Ok(s) => s,
            Err(out) => return out,
        }
    } else {
        endo_plan_text(&report, &summary.files)
    };
    CliOutput { stdout, stderr: String::new(), code: EXIT_OK }
}

/// Runs `ascent plan` in-process.
pub fn execute(args: &PlanArgs) -> CliOutput {
    let mission = match load(&args.mission) {
        Ok(m) => m,
        Err(out) => return out,
    };
    if crate::setup::is_endo_mission(&mission) {
        return execute_endo(args, &mission);
    }
    let report = match plan(&mission) {
        Ok(r) => r,
        Err(e) => return fail(&e),
    };
    let mut summary = report.summary();
    if let Err(out) =
        write_files(args.out.as_deref(), report.table(), &report.mission_name, &mut summary, None)
    {
        return out;
    }
    let stdout = if args.json {
        match json_line(&summary) {
            Ok(s) => s,
            Err(out) => return out,
        }
    } else {
        plan_text(&report, &summary.files)
    };
    let code = if summary.converged { EXIT_OK } else { EXIT_RUN_FAILED };
    CliOutput { stdout, stderr: String::new(), code }
}

/// Runs `ascent plan`, printing; returns the exit code.
pub fn run(args: &PlanArgs) -> u8 {
    execute(args).print()
}

#[cfg(test)]
mod tests;
