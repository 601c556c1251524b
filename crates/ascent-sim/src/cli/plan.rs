//! `ascent plan MISSION.ron [--json] [--out DIR] [--wind-pair N [--wind-library FILE]]`: the
//! open-loop optimal trajectory of a mission ([`crate::run::plan`]): exo-atmospheric,
//! endo-atmospheric (report §6.2; `--out` writes the Figs. 7–13 set from the solution's nodes)
//! or linked from the pad to orbit (§10: the endo nodes to τ₁ and the exo arcs after it), then,
//! unless `--no-fly`, the same mission flown in closed loop through the full dynamics to say
//! what the plan gives there (each labelled). Prints a human summary (default) or one JSON
//! object ([`crate::output::RunSummary`], `--json`); `--out DIR` writes the trajectory CSV and
//! the altitude/speed/pitch/yaw SVG (report Figs. 16–17).
//!
//! Exit codes: 0 converged; 1 invalid or unsupported mission (the message says why); 2 usage;
//! [`EXIT_RUN_FAILED`] when the solve fails (or, for `fly`, the flight does not insert).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use clap::Args;

use super::verdict;
use super::{EXIT_INFEASIBLE, EXIT_INVALID, EXIT_OK};
use crate::config::{MissionConfig, load_mission_file};
use crate::feasibility::{Diagnosis, Verdict, Violation};
use crate::output::{FlownSummary, RunSummary, to_json_string};
use crate::run::{
    EndoPlanReport, FlyOptions, Insertion, InsertionErrors, LinkedPlanReport, MissionPlan,
    PlanReport, RunError, RunFigures, fly, write_outputs,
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
    /// Do not fly the plan through the full dynamics (the nominal closed loop) to verify it:
    /// report the guidance-model optimum alone, labelled "not verified".
    #[arg(long)]
    pub no_fly: bool,
    /// Endo missions: mesh intervals of the plan (default: the mission's `plan_nodes`).
    #[arg(long, value_name = "N")]
    pub nodes: Option<usize>,
    /// Endo missions: solve also on 2N and 4N intervals and print the Richardson-extrapolated
    /// final mass and time with their error estimates.
    #[arg(long)]
    pub accurate: bool,
}

impl PlanArgs {
    /// The arguments of `ascent plan MISSION` with no option given (text output, the defaults).
    pub fn new(mission: PathBuf) -> Self {
        Self {
            mission,
            json: false,
            out: None,
            wind_pair: None,
            wind_library: None,
            no_fly: false,
            nodes: None,
            accurate: false,
        }
    }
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

/// The figures of a run, their title carrying the physics verdict when it failed.
pub(crate) fn figures_with_verdict(mut figures: RunFigures, summary: &RunSummary) -> RunFigures {
    if summary.feasible == Some(false) {
        let reason = summary.reason.as_deref().unwrap_or("a physics check failed");
        figures.options.title = format!("{} — NOT FEASIBLE: {reason}", figures.options.title);
    }
    figures
}

/// The end of every `plan` and `fly`: writes `--out` (the figures titled with the verdict),
/// then prints the summary as one JSON line or the text `text` builds from the written files;
/// the first stderr line of a non-success names its reason.
#[allow(clippy::too_many_arguments)]
pub(crate) fn emit(
    mission: &Path,
    out: Option<&Path>,
    json: bool,
    label: &str,
    table: Result<crate::output::Table, crate::output::OutputError>,
    figures: RunFigures,
    mut summary: RunSummary,
    code: u8,
    text: impl FnOnce(&[String]) -> String,
) -> CliOutput {
    let figures = figures_with_verdict(figures, &summary);
    if let Err(out) = write_files(out, table, label, &mut summary, &figures) {
        return out;
    }
    let stdout = if json {
        match json_line(&summary) {
            Ok(s) => s,
            Err(out) => return out,
        }
    } else {
        text(&summary.files)
    };
    let stderr = verdict::error_line(mission, code, summary.reason.as_deref());
    CliOutput { stdout, stderr, code }
}

/// Writes the outputs if asked and records them in the summary.
pub(crate) fn write_files(
    out: Option<&Path>,
    table: Result<crate::output::Table, crate::output::OutputError>,
    label: &str,
    summary: &mut RunSummary,
    figures: &RunFigures,
) -> Result<(), CliOutput> {
    let Some(dir) = out else { return Ok(()) };
    let files = table
        .map_err(RunError::from)
        .and_then(|t| write_outputs(dir, &t, label, figures))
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
    if let Some(e) = ins.elements {
        let _ = writeln!(
            out,
            "  orbit:     a = {:.3} km, e = {:.6}, i = {}, Ω = {}, ω = {}, ν = {}",
            e.semi_major_axis_m / 1e3,
            e.eccentricity,
            angle_deg(e.inclination_rad, 4),
            angle_deg(e.raan_rad, 4),
            angle_deg(e.arg_periapsis_rad, 4),
            angle_deg(e.true_anomaly_rad, 4),
        );
    }
    state_line(out, "state:    ", ins);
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

/// The final state of a flight that did not insert (no "vs target" line: it is not an
/// insertion).
pub(crate) fn final_state_text(out: &mut String, ins: &Insertion) {
    state_line(out, "final state (not an insertion):", ins);
}

/// r (with the altitude above R₀), V and γ of a state, after `label`.
fn state_line(out: &mut String, label: &str, ins: &Insertion) {
    let r0 = ins.reference_radius_m;
    let _ = writeln!(
        out,
        "  {label} r = {:.3} km (altitude {:.3} km above R₀), V = {:.3} m/s, γ = {}",
        ins.radius_m / 1e3,
        (ins.radius_m - r0) / 1e3,
        ins.speed_m_s,
        angle_deg(ins.flight_path_angle_rad, 4)
    );
}

/// An angle in degrees for display: `-0.0000` and a wrap-around `360.0000` print as `0.0000`.
pub(crate) fn angle_deg(x_rad: f64, decimals: usize) -> String {
    let d = x_rad.to_degrees();
    let s = format!("{d:.decimals$}");
    let is_zero = |t: &str| t.trim_start_matches('-').chars().all(|c| c == '0' || c == '.');
    if is_zero(&s) || s == format!("{:.decimals$}", 360.0) {
        format!("{:.decimals$}°", 0.0)
    } else {
        format!("{s}°")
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
    if r.extrapolated.is_some() {
        let _ = writeln!(out, "  accurate:  {}", crate::run::final_mass_text(r));
    }
    let peaks = NodePeaks {
        max_q_pa: r.max_q_pa,
        max_q_alpha_pa_rad: r.max_q_alpha_pa_rad,
        n_q_alpha_limited: r.n_q_alpha_limited,
        q_alpha_limit_pa_rad: r.limits.q_alpha_max_pa_rad,
        max_thrust_accel_m_s2: r.max_thrust_accel_m_s2,
    };
    plan_tail_text(&mut out, "nodes", &peaks, r.wind_pair, &r.insertion, &r.insertion_error, files);
    out
}

/// The path peaks at the nodes of an endo or linked plan.
struct NodePeaks {
    max_q_pa: f64,
    max_q_alpha_pa_rad: f64,
    n_q_alpha_limited: usize,
    q_alpha_limit_pa_rad: Option<f64>,
    max_thrust_accel_m_s2: f64,
}

/// The end of an endo or linked plan's text: the peaks at `nodes`, the told wind, the
/// insertion and the files written.
fn plan_tail_text(
    out: &mut String,
    nodes: &str,
    p: &NodePeaks,
    wind_pair: Option<usize>,
    insertion: &Insertion,
    errors: &InsertionErrors,
    files: &[String],
) {
    let _ = writeln!(
        out,
        "  peaks at the {nodes}: q {:.1} Pa, |qα| {:.2} Pa·rad ({} nodes on the limit{}), thrust {:.3} g",
        p.max_q_pa,
        p.max_q_alpha_pa_rad,
        p.n_q_alpha_limited,
        p.q_alpha_limit_pa_rad.map_or_else(String::new, |l| format!(" {l:.2}")),
        p.max_thrust_accel_m_s2 / 9.80665
    );
    if let Some(i) = wind_pair {
        let _ = writeln!(out, "  wind:      guidance profile of pair {i}");
    }
    insertion_text(out, insertion, errors);
    files_text(out, files);
}

/// The "wrote FILE" lines, last in the output.
fn files_text(out: &mut String, files: &[String]) {
    for f in files {
        let _ = writeln!(out, "  wrote {f}");
    }
}

/// The human summary of a linked plan (§10: endo to τ₁, exo to insertion).
pub fn linked_plan_text(r: &LinkedPlanReport, files: &[String]) -> String {
    let mut out = String::new();
    let _ = writeln!(out, "plan {} ({})", r.mission_name, r.mission_file.display());
    let _ = writeln!(out, "  target:    {}", r.target_mode);
    let _ = writeln!(
        out,
        "  solver:    linked (§10), {} fixed-point iterations, endo FD on {} intervals to τ₁ (|defects| = {:.2e}), exo κ₀ = {:.4} ({}), {:.0} ms (the cold first cycle of the closed loop)",
        r.link_iterations,
        r.n_intervals,
        r.endo_residual_norm,
        r.kappa0,
        if r.kappa0 > 0.0 { "extremal, §8 Property 1" } else { "NOT an extremal: κ₀ ≤ 0" },
        r.wall_time_s * 1e3
    );
    let _ = writeln!(
        out,
        "  start:     t = {:.3} s after the vertical rise, mass {:.2} kg",
        r.start_time_s, r.start_mass_kg
    );
    let _ = writeln!(out, "  arcs:");
    for a in &r.arcs {
        let stage = a.stage.map_or(String::from("       "), |s| format!("stage {s}"));
        let part = if a.start_time_s < r.junction_time_s - 1e-6 { "endo" } else { "exo " };
        let _ = writeln!(
            out,
            "    {part} {:<5} {stage}  t = {:>9.3} s  duration {:>9.3} s  mass {:>10.2} → {:>10.2} kg",
            kind_word(a.kind),
            a.start_time_s,
            a.duration_s,
            a.start_mass_kg,
            a.end_mass_kg
        );
    }
    let _ = writeln!(
        out,
        "  junction:  τ₁ = {:.3} s ({}), mass {:.2} kg",
        r.junction_time_s, r.junction_kind, r.junction_mass_kg
    );
    state_line(&mut out, "state at τ₁:", &r.junction);
    let _ = writeln!(
        out,
        "  insertion at t = {:.3} s, final mass {:.2} kg (open loop, the guidance model: endo nodes, then linear-gravity exo arcs)",
        r.insertion_time_s, r.final_mass_kg
    );
    let peaks = NodePeaks {
        max_q_pa: r.max_q_pa,
        max_q_alpha_pa_rad: r.max_q_alpha_pa_rad,
        n_q_alpha_limited: r.n_q_alpha_limited,
        q_alpha_limit_pa_rad: r.limits.q_alpha_max_pa_rad,
        max_thrust_accel_m_s2: r.max_thrust_accel_m_s2,
    };
    plan_tail_text(
        &mut out,
        "endo nodes",
        &peaks,
        r.wind_pair,
        &r.insertion,
        &r.insertion_error,
        files,
    );
    out
}

/// The [`PlanOutput`] of a plan report `r` of any kind (each has the same fields and methods)
/// with its text from `text(&r, &[])`.
macro_rules! plan_output {
    ($r:expr, $text:ident) => {
        PlanOutput {
            label: $r.mission_name.clone(),
            table: $r.table(),
            figures: $r.figures(),
            summary: $r.summary(),
            model: $r.verdict.clone(),
            wall_time_s: $r.wall_time_s,
            text: $text(&$r, &[]),
        }
    };
}

/// The verification flight of a plan: the mission flown in closed loop through the full
/// dynamics with the plan's environment (calm, or the wind pair's told profile flown as told).
/// It gets what is left of the CLI's wall-clock limit after the solve (at least 2 s). A
/// linked plan's `--nodes` (the intervals of its endo part) is flown too: the flight's first
/// cycle is the plan.
fn verification_flight(
    args: &PlanArgs,
    mission: &MissionConfig,
    solve_wall_s: f64,
) -> (Option<crate::run::FlyReport>, Verdict) {
    let linked = crate::setup::mission_kind(mission) == crate::setup::MissionKind::Linked;
    let options = FlyOptions {
        endo_nodes: if linked { args.nodes } else { None },
        wind_pair: args.wind_pair,
        wind_library: args.wind_library.clone(),
        perfect_wind_knowledge: true,
        progress: true,
        max_wall_s: Some((crate::run::DEFAULT_CLI_MAX_WALL_S - solve_wall_s).max(2.0)),
        ..FlyOptions::standard()
    };
    match fly(mission, &options) {
        Ok(r) => {
            let v = r.verdict.clone();
            (Some(r), v)
        }
        Err(e) => {
            let v = Verdict {
                violations: vec![Violation::NotInserted {
                    why: format!("the flight could not be flown ({e})"),
                    t_s: 0.0,
                }],
                propellant_margin_kg: f64::NAN,
                empty_mass_kg: f64::NAN,
            };
            (None, v)
        }
    }
}

/// The summary of the verification flight.
fn flown_summary(r: &crate::run::FlyReport, v: &Verdict) -> FlownSummary {
    FlownSummary {
        inserted: r.inserted,
        feasible: v.feasible(),
        outcome: r.outcome.to_string(),
        final_mass_kg: r.final_mass_kg,
        final_state: r.insertion.summary(),
        insertion_error: r.inserted.then(|| r.insertion_error.summary()),
        failed_cycles: r.guidance.n_failures,
    }
}

/// The text lines of the verification flight.
fn flown_text(out: &mut String, flown: Option<&crate::run::FlyReport>, v: &Verdict) {
    match flown {
        Some(r) => {
            let _ = writeln!(
                out,
                "  flown through the full dynamics (nominal closed loop): {} at t = {:.3} s, final mass {:.2} kg, {} failed guidance cycles",
                r.outcome, r.final_state.t_s, r.final_mass_kg, r.guidance.n_failures
            );
            if r.inserted {
                insertion_text(out, &r.insertion, &r.insertion_error);
            }
        }
        None => {
            let _ = writeln!(out, "  flown through the full dynamics: could not be flown");
        }
    }
    verdict::verdict_text(out, "flown verdict", v);
}

/// Everything `plan` reports beyond the solver's own summary: the physics verdict of the
/// guidance-model optimum, the verification flight and its verdict, the exit code.
struct Checked {
    model: Verdict,
    flown: Option<(Option<crate::run::FlyReport>, Verdict)>,
}

impl Checked {
    fn new(args: &PlanArgs, mission: &MissionConfig, model: Verdict, solve_wall_s: f64) -> Self {
        let flown = (!args.no_fly && model.feasible())
            .then(|| verification_flight(args, mission, solve_wall_s));
        Self { model, flown }
    }

    fn apply(&self, summary: &mut RunSummary, diag: &Diagnosis) {
        summary.delta_v = verdict::delta_v_summary(diag);
        summary.solver_converged = Some(summary.converged);
        verdict::apply(summary, &self.model);
        if let Some((r, v)) = &self.flown {
            summary.flown = r.as_ref().map(|r| flown_summary(r, v));
            if !v.feasible() {
                summary.feasible = Some(false);
                summary.converged = false;
                summary.reason = v.reason().map(|x| format!("flown: {x}"));
                summary.violations.extend(v.violations.iter().map(|x| format!("flown: {x}")));
            }
        }
    }

    fn text(&self, out: &mut String) {
        verdict::verdict_text(out, "model verdict", &self.model);
        match &self.flown {
            Some((r, v)) => flown_text(out, r.as_ref(), v),
            None if self.model.feasible() => {
                let _ = writeln!(
                    out,
                    "  NOT verified in the full dynamics (--no-fly): the numbers above hold in the guidance model only"
                );
            }
            None => {}
        }
    }

    fn code(&self) -> u8 {
        if !self.model.feasible() {
            return EXIT_INFEASIBLE;
        }
        match &self.flown {
            Some((r, v)) if !v.feasible() => {
                if r.as_ref().is_none_or(verdict::run_failed) {
                    EXIT_RUN_FAILED
                } else {
                    EXIT_INFEASIBLE
                }
            }
            _ => EXIT_OK,
        }
    }
}

/// What `plan` needs of a report of any mission kind to check, summarise and print it.
struct PlanOutput {
    label: String,
    table: Result<crate::output::Table, crate::output::OutputError>,
    figures: RunFigures,
    summary: RunSummary,
    model: Verdict,
    wall_time_s: f64,
    text: String,
}

/// The end of every plan: the verification flight, the verdicts, the outputs.
fn finish(args: &PlanArgs, mission: &MissionConfig, diag: &Diagnosis, p: PlanOutput) -> CliOutput {
    let checked = Checked::new(args, mission, p.model, p.wall_time_s);
    let mut summary = p.summary;
    summary.mission = Some(mission.name.clone());
    summary.target = Some(mission.target.mode_name().into());
    checked.apply(&mut summary, diag);
    let code = checked.code();
    let text = p.text;
    emit(
        &args.mission,
        args.out.as_deref(),
        args.json,
        &p.label,
        p.table,
        p.figures,
        summary,
        code,
        |files| {
            let mut t = text;
            verdict::delta_v_text(&mut t, diag);
            checked.text(&mut t);
            files_text(&mut t, files);
            t
        },
    )
}

/// Refuses options that would do nothing for this mission (`endo`: the mission has an
/// atmospheric phase; `linked`: it ends before orbit, §10).
fn refuse_unused_options(args: &PlanArgs, endo: bool, linked: bool) -> Result<(), CliOutput> {
    if !endo && (args.wind_pair.is_some() || args.wind_library.is_some()) {
        return Err(CliOutput::error(
            format!(
                "{}: --wind-pair and --wind-library apply to missions with an atmospheric phase; \
                 this is an exo-atmospheric mission (no atmosphere, no wind)",
                args.mission.display()
            ),
            super::EXIT_USAGE,
        ));
    }
    if !endo && (args.nodes.is_some() || args.accurate) {
        return Err(CliOutput::error(
            "--nodes and --accurate apply to missions with an atmospheric phase (the endo FD mesh)",
            super::EXIT_USAGE,
        ));
    }
    if linked && args.accurate {
        return Err(CliOutput::error(
            "--accurate applies to endo-only missions (the Richardson extrapolation of one endo \
             mesh); a linked mission's plan takes --nodes N for the intervals of its endo part",
            super::EXIT_USAGE,
        ));
    }
    if args.wind_library.is_some() && args.wind_pair.is_none() {
        return Err(CliOutput::error("--wind-library needs --wind-pair N", super::EXIT_USAGE));
    }
    Ok(())
}

/// Runs `ascent plan` in-process.
pub fn execute(args: &PlanArgs) -> CliOutput {
    let mission = match load(&args.mission) {
        Ok(m) => m,
        Err(out) => return out,
    };
    let endo = crate::setup::has_atmosphere(&mission);
    let linked = endo && !crate::setup::is_endo_mission(&mission);
    if let Err(out) = refuse_unused_options(args, endo, linked) {
        return out;
    }
    let diag = match verdict::before_run(&mission, args.out.as_deref(), "plan", args.json) {
        Ok(d) => d,
        Err(out) => return out,
    };
    // Only a mission with an atmosphere uses the options (an exo one refused them above).
    let options = FlyOptions {
        wind_pair: args.wind_pair,
        wind_library: args.wind_library.clone(),
        endo_nodes: if linked { args.nodes } else { None },
        ..FlyOptions::standard()
    };
    let mesh = crate::run::EndoPlanOptions { nodes: args.nodes, accurate: args.accurate };
    // Every plan kind gives the same fields; `finish` does the rest.
    let p = match crate::run::plan_with(&mission, &options, &mesh) {
        Ok(MissionPlan::Exo(r)) => plan_output!(r, plan_text),
        Ok(MissionPlan::Endo(r)) => plan_output!(r, endo_plan_text),
        Ok(MissionPlan::Linked(r)) => plan_output!(r, linked_plan_text),
        Err(e) => return verdict::run_failure(&mission, &e, &diag),
    };
    finish(args, &mission, &diag, p)
}

/// Checks before any solve that `--out DIR` can be written: creates it and writes (then
/// removes) a probe file.
pub(crate) fn check_out_dir(out: Option<&Path>) -> Result<(), CliOutput> {
    let Some(dir) = out else { return Ok(()) };
    let probe = dir.join(".ascent-write-probe");
    std::fs::create_dir_all(dir)
        .and_then(|()| std::fs::write(&probe, b""))
        .and_then(|()| std::fs::remove_file(&probe))
        .map_err(|e| {
            CliOutput::error(
                format!("--out {}: cannot write into this directory: {e}", dir.display()),
                super::EXIT_USAGE,
            )
        })
}

/// Runs `ascent plan`, printing; returns the exit code.
pub fn run(args: &PlanArgs) -> u8 {
    execute(args).print()
}

#[cfg(test)]
mod tests;
