//! Our closed loop of a V&V case through the project's simulator: `ascent_sim::run::fly` of the
//! mission file (3-DOF, 100 Hz, inverse-square gravity, 1 Hz `ExoGuidance` cycles, terminal
//! hold), converted into the table's record with the insertion quantities computed here from
//! the flown final state (so both closed loops are measured the same way).

use super::cases::Case;
use super::insertion::{errors, true_anomaly_deg};
use super::record::ClosedLoopRecord;
use ascent_exo::ArcKind;
use ascent_sim::config::load_mission_file;
use ascent_sim::run::{FlyOptions, fly as sim_fly};
use std::path::Path;

/// Where the closed loop of this table comes from (recorded in the JSON).
pub const SOURCE: &str = "`ascent_sim::run::fly` of `fixtures/missions/exo/case-NN.ron` \
    (3-DOF simulator at 100 Hz, inverse-square gravity, 1 Hz warm-started exo guidance, \
    `FlyOptions::standard()` terminal hold)";

/// Flies case `c` from its mission file; never panics (a failure is recorded).
pub fn fly(root: &Path, c: &Case) -> ClosedLoopRecord {
    let result = load_mission_file(&root.join(c.mission_path()))
        .map_err(anyhow::Error::from)
        .and_then(|m| Ok(sim_fly(&m, &FlyOptions::standard())?));
    match result {
        Ok(rep) => {
            let coast_s =
                rep.arcs.iter().filter(|a| a.kind == ArcKind::Coast).map(|a| a.duration_s).sum();
            let burn_s = rep
                .arcs
                .iter()
                .rev()
                .find(|a| a.kind == ArcKind::Burn)
                .map_or(f64::NAN, |a| a.duration_s);
            let (r, v) = (rep.insertion.r_eci_m, rep.insertion.v_eci_m_s);
            ClosedLoopRecord {
                completed: rep.inserted,
                error: (!rep.inserted).then(|| format!("flight ended: {:?}", rep.outcome)),
                coast_s,
                burn_s,
                final_mass_kg: rep.final_mass_kg,
                true_anomaly_deg: true_anomaly_deg(&c.target, &r, &v),
                cycles: rep.guidance.n_cycles,
                failures: rep.guidance.n_failures,
                errors: errors(&c.target, &r, &v),
            }
        }
        Err(e) => ClosedLoopRecord {
            completed: false,
            error: Some(format!("{e:#}")),
            coast_s: f64::NAN,
            burn_s: f64::NAN,
            final_mass_kg: f64::NAN,
            true_anomaly_deg: None,
            cycles: 0,
            failures: 0,
            errors: Default::default(),
        },
    }
}
