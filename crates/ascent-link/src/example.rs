//! The X-33 link problems of the crate tests and benches: the `ascent_endo::example` surrogate
//! on the three §6.2 missions with its |qα| limit but **no 4 g limit** (the exo burns are full
//! thrust, so the vehicle after τ₁ must be too), its endo-only extremal to orbit (the oracle
//! and the start trajectory) and the exo target of the same circular orbit (Mode 43 for the
//! two four-constraint missions, Mode 51 at perigee for the Ω = −104° plane).

use crate::arcs::exo_arcs_after;
use crate::error::LinkError;
use ascent_endo::example::{
    LAUNCH_MASS_KG, Q_ALPHA_LIMIT_PA_RAD, X33Mission, launch_geometry, r_star,
    raan104_plane_normal, x33_cold_solution, x33_initial_state, x33_model, x33_terminal,
};
use ascent_endo::{Calm, EndoModel, FinalTimeOptions, InitialState, Solution};
use ascent_exo::ArcSpec;
use ascent_modes::{Apsis, Mode43, Mode51, TerminalConditions};
use std::sync::Arc;

/// Intervals of the endo-only reference solve (the §6.2 open-loop 100).
pub const REFERENCE_INTERVALS: usize = 100;

/// One ready link problem.
pub struct X33Link {
    /// The endo model (no acceleration limit).
    pub model: EndoModel,
    /// The state after the 5 s vertical rise.
    pub initial: InitialState,
    /// The endo-only extremal from `initial` to orbit (§6.1 four constraints, J = J*).
    pub reference: Solution,
    /// The exo arcs after the junction ([`exo_arcs_after`]).
    pub arcs: Vec<ArcSpec>,
    /// The same circular orbit as a §9 target ([`circular_target`]).
    pub target: Box<dyn TerminalConditions + Send + Sync>,
}

/// The circular 185.2 km target of `mission` in exo form: Mode 43 (a = r*, e = 0, i*) for the
/// endo §6.1 four constraints with J = J*, Mode 51 (a = r*, e = 0 at perigee, the target plane)
/// for the five.
///
/// # Errors
/// From the geometry or the mode's validation (not for the example's missions).
pub fn circular_target(
    mission: X33Mission,
) -> Result<Box<dyn TerminalConditions + Send + Sync>, LinkError> {
    let endo = |source| LinkError::Endo { iteration: 0, source };
    let i = mission.inclination_rad();
    Ok(match mission {
        X33Mission::I51_6 | X33Mission::I28_5 => {
            let (_, north) = launch_geometry(i).map_err(endo)?;
            Box::new(Mode43::new(r_star(), 0.0, i, north).map_err(LinkError::Mode)?)
        }
        X33Mission::I51_6Raan104 => {
            let h = raan104_plane_normal().map_err(endo)?;
            Box::new(Mode51::new(r_star(), 0.0, Apsis::Perigee, h).map_err(LinkError::Mode)?)
        }
    })
}

/// The problem of `mission` with the junction at `junction_time_s` (for the arcs).
///
/// # Errors
/// A failed reference solve or model construction.
pub fn x33_link(mission: X33Mission, junction_time_s: f64) -> Result<X33Link, LinkError> {
    let endo = |source| LinkError::Endo { iteration: 0, source };
    let model =
        x33_model(mission, LAUNCH_MASS_KG, Some(Q_ALPHA_LIMIT_PA_RAD), None, Arc::new(Calm))
            .map_err(endo)?;
    let tc = x33_terminal(mission).map_err(endo)?;
    let initial = x33_initial_state(&model).map_err(endo)?;
    let reference = x33_cold_solution(
        &model,
        &initial,
        tc.as_ref(),
        &FinalTimeOptions::auto(REFERENCE_INTERVALS),
    )
    .map_err(endo)?;
    let arcs = exo_arcs_after(&model, junction_time_s)?;
    Ok(X33Link { model, initial, reference, arcs, target: circular_target(mission)? })
}
