//! The physics verdict of `ascent plan` and `ascent fly`: the pre-flight diagnosis
//! ([`crate::feasibility::diagnose`]) before any solve, the physics checks of a plan and of a
//! flight ([`crate::feasibility::check_result`]), how they enter the text and the `--json`
//! summary (`feasible`, `reason`, `violations`, `propellant_margin_kg`, `delta_v`), and the exit
//! code: [`EXIT_OK`] only for a result that passed every check, [`EXIT_INFEASIBLE`] for a
//! mission that cannot be flown as given, [`EXIT_RUN_FAILED`] for a run that could not finish
//! (a solver that did not converge, a lost guidance).

use std::fmt::Write as _;

use super::plan::{CliOutput, EXIT_RUN_FAILED};
use super::{EXIT_INFEASIBLE, EXIT_OK};
use crate::config::MissionConfig;
use crate::feasibility::{Diagnosis, Verdict, diagnose};
use crate::flight::FlightOutcome;
use crate::output::{DeltaVSummary, RunSummary};
use crate::run::{FlyReport, RunError};

/// The pre-flight diagnosis; an unreachable target is the error output (exit
/// [`EXIT_INFEASIBLE`]): one line with the reasons, in `--json` one object.
pub(crate) fn preflight(
    mission: &MissionConfig,
    command: &str,
    json: bool,
) -> Result<Diagnosis, CliOutput> {
    let d = diagnose(mission);
    if d.possibly_reachable() {
        return Ok(d);
    }
    let reason = format!("cannot reach the target: {}", d.reasons());
    if json {
        let doc = serde_json::json!({
            "command": command,
            "mission": mission.name,
            "target": mission.target.mode_name(),
            "converged": false,
            "feasible": false,
            "reason": reason,
            "violations": d.unreachable.iter().map(ToString::to_string).collect::<Vec<_>>(),
            "delta_v": delta_v_summary(&d),
        });
        return Err(CliOutput {
            stdout: format!("{doc}\n"),
            stderr: format!("error: {}: {reason}\n", mission.file.display()),
            code: EXIT_INFEASIBLE,
        });
    }
    Err(CliOutput::error(format!("{}: {reason}", mission.file.display()), EXIT_INFEASIBLE))
}

/// What `plan` and `fly` do before any solve, once the options are known to apply: `--out` is
/// checked writable, then the mission is diagnosed ([`preflight`]).
pub(crate) fn before_run(
    mission: &MissionConfig,
    out: Option<&std::path::Path>,
    command: &str,
    json: bool,
) -> Result<Diagnosis, CliOutput> {
    super::plan::check_out_dir(out)?;
    preflight(mission, command, json)
}

/// The Δv bounds for the summary.
pub(crate) fn delta_v_summary(d: &Diagnosis) -> Option<DeltaVSummary> {
    d.budget.map(|b| DeltaVSummary {
        needed_lower_bound_m_s: b.needed_lower_bound_m_s,
        available_m_s: b.available_m_s,
    })
}

/// A run error in physical terms first, the solver's internals on a second line.
pub(crate) fn run_failure(mission: &MissionConfig, e: &RunError, d: &Diagnosis) -> CliOutput {
    let mut out = super::plan::fail(e);
    let budget = d.budget.map_or_else(String::new, |b| {
        format!(
            " (the Δv bounds do not exclude the target: at least {:.0} m/s needed without losses, at \
             most {:.0} m/s carried)",
            b.needed_lower_bound_m_s, b.available_m_s
        )
    });
    let physical = match e {
        RunError::Solve { .. } | RunError::EndoSolve { .. } => {
            Some(format!("no trajectory to the target was found from the initial state{budget}"))
        }
        RunError::Flight {
            source: crate::flight::FlightError::InitialGuidanceFailed(_), ..
        } => Some(format!(
            "the guidance found no trajectory to the target at its first cycle{budget}"
        )),
        _ => None,
    };
    if let Some(p) = physical {
        out.stderr = format!("error: {}: {p}\n  cause: {e}\n", mission.file.display());
    }
    out
}

/// Whether a flight that did not insert failed for lack of a solution (the run failed) rather
/// than for physics (the mission cannot be flown).
pub(crate) fn run_failed(r: &FlyReport) -> bool {
    matches!(
        r.outcome,
        FlightOutcome::GuidanceLost { .. }
            | FlightOutcome::TimeLimit
            | FlightOutcome::WallClockLimit { .. }
    )
}

/// Records a verdict in the summary; `converged` becomes false when it fails.
pub(crate) fn apply(summary: &mut RunSummary, v: &Verdict) {
    summary.feasible = Some(v.feasible());
    summary.reason = v.reason();
    summary.violations = v.violations.iter().map(ToString::to_string).collect();
    summary.propellant_margin_kg = Some(v.propellant_margin_kg);
    summary.converged &= v.feasible();
}

/// The exit code of a verdict.
pub(crate) fn exit_code(v: &Verdict, run_failed: bool) -> u8 {
    if v.feasible() {
        EXIT_OK
    } else if run_failed {
        EXIT_RUN_FAILED
    } else {
        EXIT_INFEASIBLE
    }
}

/// The first error line of a result that is not a success (empty for exit 0): the reason in
/// physical terms, on stderr, whatever the stdout format.
pub(crate) fn error_line(file: &std::path::Path, code: u8, reason: Option<&str>) -> String {
    if code == EXIT_OK {
        return String::new();
    }
    format!("error: {}: {}\n", file.display(), reason.unwrap_or("the run failed"))
}

/// The verdict lines of the text summary.
pub(crate) fn verdict_text(out: &mut String, label: &str, v: &Verdict) {
    if v.feasible() {
        let _ = writeln!(
            out,
            "  {label}: feasible (propellant margin {:.2} kg above the {:.2} kg empty stack, above the \
             surface, target reached)",
            v.propellant_margin_kg, v.empty_mass_kg
        );
    } else {
        let _ = writeln!(out, "  {label}: NOT FEASIBLE");
        for x in &v.violations {
            let _ = writeln!(out, "    - {x}");
        }
        let _ = writeln!(out, "    propellant margin {:.2} kg", v.propellant_margin_kg);
    }
}

/// The Δv line of the text summary.
pub(crate) fn delta_v_text(out: &mut String, d: &Diagnosis) {
    if let Some(b) = d.budget {
        let _ = writeln!(
            out,
            "  Δv:        at least {:.0} m/s needed (lower bound without losses), at most {:.0} m/s carried",
            b.needed_lower_bound_m_s, b.available_m_s
        );
    }
}

#[cfg(test)]
mod tests;
