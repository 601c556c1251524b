//! The X-33 link problems of the crate tests and benches: the `ascent_endo::example` surrogate
//! on the three §6.2 missions with its |qα| limit but **no 4 g limit** (the exo burns are full
//! thrust, so the vehicle after τ₁ must be too), its endo-only extremal to orbit (the oracle
//! and the start trajectory) and the exo target of the same circular orbit (Mode 43 for the
//! two four-constraint missions, Mode 51 at perigee for the Ω = −104° plane).

use crate::arcs::exo_arcs_after;
use crate::error::LinkError;
use ascent_endo::example::{
    ENGINE_COUNT, LAUNCH_MASS_KG, Q_ALPHA_LIMIT_PA_RAD, X33Mission, launch_geometry, lc39b, r_star,
    raan104_plane_normal, x33_aero, x33_cold_solution, x33_engine, x33_initial_state, x33_model,
    x33_terminal,
};
use ascent_endo::{
    Calm, EndoModel, FinalTimeOptions, InitialState, ModelParams, PhaseParams, Solution,
};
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

/// The single-stage model of `mission` (|qα| limit, no acceleration limit, calm).
///
/// # Errors
/// From the model's validation (not for the example).
pub fn x33_link_model(mission: X33Mission) -> Result<EndoModel, LinkError> {
    x33_model(mission, LAUNCH_MASS_KG, Some(Q_ALPHA_LIMIT_PA_RAD), None, Arc::new(Calm))
        .map_err(|source| LinkError::Endo { iteration: 0, source })
}

/// A two-stage variant of [`x33_link_model`] (mission i = 51.6°): the same engine and aero,
/// `dropped_kg` jettisoned at `staging_s` (the first stage burns for `staging_s`, the second to
/// the end).
///
/// # Errors
/// From the model's validation (e.g. a drop larger than the mass at staging).
pub fn x33_two_stage_model(staging_s: f64, dropped_kg: f64) -> Result<EndoModel, LinkError> {
    let endo = |source| LinkError::Endo { iteration: 0, source };
    let mission = X33Mission::I51_6;
    let one = x33_link_model(mission)?;
    let phase = |m0: f64, burn: Option<f64>| -> Result<PhaseParams, LinkError> {
        Ok(PhaseParams {
            engine: x33_engine().map_err(endo)?,
            engine_count: ENGINE_COUNT,
            solids: Vec::new(),
            aero: x33_aero().map_err(endo)?,
            initial_mass_kg: m0,
            burn_time_s: burn,
            throttle: 1.0,
            acceleration_limit_m_s2: None,
        })
    };
    let m_stage = one.mass_throttle(staging_s).0;
    let (omega, _) = launch_geometry(mission.inclination_rad()).map_err(endo)?;
    EndoModel::new(ModelParams {
        scales: *one.scales(),
        atmosphere: Arc::new(ascent_models::atmosphere::Us76::new()),
        wind: Arc::new(Calm),
        earth_rotation_rad_s: omega,
        surface_radius_m: lc39b().map_err(endo)?.radius_m(),
        phases: vec![phase(LAUNCH_MASS_KG, Some(staging_s))?, phase(m_stage - dropped_kg, None)?],
        start_time_s: 0.0,
        q_alpha_limit_pa_rad: Some(Q_ALPHA_LIMIT_PA_RAD),
    })
    .map_err(endo)
}

/// The problem of `mission` on `model` (from [`x33_link_model`] or [`x33_two_stage_model`])
/// with the junction at `junction_time_s` (for the arcs).
///
/// # Errors
/// A failed reference solve.
pub fn x33_link_on(
    model: EndoModel,
    mission: X33Mission,
    junction_time_s: f64,
) -> Result<X33Link, LinkError> {
    let endo = |source| LinkError::Endo { iteration: 0, source };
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

/// The problem of `mission` with the junction at `junction_time_s` (for the arcs).
///
/// # Errors
/// A failed reference solve or model construction.
pub fn x33_link(mission: X33Mission, junction_time_s: f64) -> Result<X33Link, LinkError> {
    x33_link_on(x33_link_model(mission)?, mission, junction_time_s)
}
