//! The X-33 link problem of the crate tests and benches: the `ascent_endo::example` surrogate
//! on mission i = 51.6° with its |qα| limit but **no 4 g limit** (the exo burns are full
//! thrust, so the vehicle after τ₁ must be too), its endo-only extremal to orbit (the oracle
//! and the start trajectory) and the exo target of the same circular orbit.

use crate::arcs::exo_arcs_after;
use crate::error::LinkError;
use ascent_endo::example::{
    LAUNCH_MASS_KG, Q_ALPHA_LIMIT_PA_RAD, X33Mission, launch_geometry, r_star, x33_cold_solution,
    x33_initial_state, x33_model, x33_terminal,
};
use ascent_endo::{Calm, EndoModel, FinalTimeOptions, InitialState, Solution};
use ascent_exo::ArcSpec;
use ascent_modes::Mode43;
use std::sync::Arc;

/// Intervals of the endo-only reference solve (the §6.2 open-loop 100).
pub const REFERENCE_INTERVALS: usize = 100;

/// One ready link problem.
#[derive(Debug)]
pub struct X33Link {
    /// The endo model (no acceleration limit).
    pub model: EndoModel,
    /// The state after the 5 s vertical rise.
    pub initial: InitialState,
    /// The endo-only extremal from `initial` to orbit (§6.1 four constraints, J = J*).
    pub reference: Solution,
    /// The exo arcs after the junction ([`exo_arcs_after`]).
    pub arcs: Vec<ArcSpec>,
    /// The same circular orbit as a §9 Mode 43 target (a = r*, e = 0, i = 51.6°).
    pub target: Mode43,
}

/// The circular 185.2 km target of `mission` as Mode 43 (the exo form of the endo §6.1 four
/// constraints with J = J*).
///
/// # Errors
/// From the geometry or the mode's validation (not for the example's missions).
pub fn circular_target(mission: X33Mission) -> Result<Mode43, LinkError> {
    let i = mission.inclination_rad();
    let (_, north) =
        launch_geometry(i).map_err(|source| LinkError::Endo { iteration: 0, source })?;
    Mode43::new(r_star(), 0.0, i, north).map_err(LinkError::Mode)
}

/// The problem with the junction at `junction_time_s` (for the arcs).
///
/// # Errors
/// A failed reference solve or model construction.
pub fn x33_link(junction_time_s: f64) -> Result<X33Link, LinkError> {
    let mission = X33Mission::I51_6;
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
