//! Our open-loop AMS solve of a case: `ascent_sim::run::plan` of its mission file (one cold
//! `ascent_exo::solve`), with the insertion quantities the report tabulates, and the
//! same-gravity-model re-solve used by the cost orderings.

use super::cases::Case;
use super::insertion::true_anomaly_deg;
use super::record::OpenLoopRecord;
use ascent_exo::{ExoSolution, SolverOptions, solve_warm};
use ascent_sim::config::load_mission_file;
use std::path::Path;

/// Plans a case from its mission file; the solution is kept for the ordering checks.
pub fn plan(root: &Path, case: &Case) -> (OpenLoopRecord, Option<ExoSolution>) {
    let clock = std::time::Instant::now();
    let result = load_mission_file(&root.join(case.mission_path()))
        .map_err(anyhow::Error::from)
        .and_then(|m| {
            let options = ascent_sim::run::FlyOptions::standard();
            let plan = ascent_sim::run::plan(&m, &options)?;
            plan.exo()
                .map(|r| r.solution)
                .ok_or_else(|| anyhow::anyhow!("{}: not an exo-atmospheric mission", case.id))
        });
    let solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    match result {
        Ok(sol) => {
            let st = sol.stats();
            let rec = OpenLoopRecord {
                converged: true,
                error: None,
                coast_s: sol.coast_durations_s().first().copied().unwrap_or(0.0),
                burn_s: sol.final_burn_duration_s(),
                final_mass_kg: sol.final_mass_kg(),
                true_anomaly_deg: true_anomaly_deg(
                    &case.target,
                    &sol.final_r_m(),
                    &sol.final_v_m_s(),
                ),
                iterations: st.n_iterations,
                seed: st.seed,
                passes: st.n_passes,
                kappa0: sol.kappa0(),
                solve_ms,
            };
            (rec, Some(sol))
        }
        Err(e) => (
            OpenLoopRecord {
                converged: false,
                error: Some(format!("{e:#}")),
                coast_s: f64::NAN,
                burn_s: f64::NAN,
                final_mass_kg: f64::NAN,
                true_anomaly_deg: None,
                iterations: 0,
                seed: 0,
                passes: 0,
                kappa0: f64::NAN,
                solve_ms,
            },
            None,
        ),
    }
}

/// Second burn of the less constrained case `easy` in the linear-gravity model of the solution
/// `hard` of the more constrained one: warm start from `hard` with a single pass (its ω per arc
/// frozen). Two independent solves use slightly different per-arc ω (they depend on the
/// trajectory), so only within one model is a solution of `hard` feasible for `easy`, hence
/// t(easy) ≤ t(hard) exactly.
pub fn burn_in_model_of(easy: &Case, hard: &ExoSolution) -> Option<f64> {
    let mut o = SolverOptions::standard();
    o.max_passes = 1;
    let p = easy.problem().ok()?;
    let m = easy.target.mode().ok()?;
    solve_warm(&p, m.as_ref(), hard, 0.0, &o).ok().map(|s| s.final_burn_duration_s())
}
