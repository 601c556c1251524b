//! # `plan` and `fly` as library functions (used by the CLI and the V&V xtask)
//!
//! One pipeline over every mission kind ([`crate::setup::MissionKind`]: exo only, endo only,
//! linked), dispatched on the mission's phase split:
//! - [`plan`]: the open-loop optimal trajectory from the initial state ([`MissionPlan`]): for an
//!   exo mission one cold `ascent-exo` solve (§7–8: arcs and durations, final mass, insertion
//!   orbit, solver termination and counters, κ₀ of §8 Property 1, the trajectory sampled for
//!   output, [`PlanReport`]); for an endo mission the vertical rise, then one cold `ascent-endo`
//!   solve (§6.2, [`EndoPlanReport`]); for a linked mission the vertical rise, then the cold
//!   linked solve of the closed loop's first cycle (§10, [`LinkedPlanReport`]). Each holds in
//!   its guidance model only; the CLI flies it through the full dynamics to verify it;
//! - [`fly`] / [`fly_with_wind`]: the closed loop — the 3-DOF simulator ([`crate::flight`]) at
//!   the mission's integration rate (100 Hz), guided at the mission's guidance rate (1 Hz) by
//!   the library's one cycle policy ([`ascent_link::ClosedLoop`]) flying the mission's phase
//!   ([`crate::guidance::ExoGuidance`]: inverse-square gravity, J2 optional,
//!   [`FlyOptions::j2`], §11; [`crate::guidance::EndoGuidance`]: lift-off, vertical rise, US-76,
//!   winds, §6.3; [`crate::guidance::linked::LinkedGuidance`]: lift-off, vertical rise, the
//!   linked cycles to the junction τ₁, staging, the exo guidance to cut-off, §10, §12);
//!   insertion accuracy against the target, final mass, coast and burn durations actually
//!   flown, guidance cycles and failures, the recorded trajectory ([`FlyReport`]; the phases
//!   and the hand-over of a linked flight, [`LinkedPhases`]);
//! - [`linked_cycle_state`]: a linked mission's closed loop flown up to one guidance cycle and
//!   stopped before it ([`LinkedCycleState`]), to run that cycle on its own (the criterion
//!   bench `benches/linked_cycle.rs`).
//!
//! The reports convert into the output module's JSON summary ([`PlanReport::summary`],
//! [`FlyReport::summary`]) and trajectory table ([`PlanReport::table`], [`FlyReport::table`]);
//! [`write_outputs`] writes the CSV and the SVG figures into a directory.
//!
//! Errors are [`RunError`]s naming the mission file; nothing here panics on any mission.

mod flown;
mod fly;
mod fly_endo;
mod fly_linked;
mod insertion;
mod output;
mod plan;
mod plan_endo;
mod plan_linked;
mod progress;

#[cfg(test)]
mod earth_tests;
#[cfg(test)]
mod endo_tests;
#[cfg(test)]
mod linked_tests;
#[cfg(test)]
mod tests;

use std::path::PathBuf;

pub use flown::{AtmosphereDispersion, FlownDispersions};
pub use fly::{
    DEFAULT_CLI_MAX_WALL_S, DEFAULT_MAX_CONSECUTIVE_FAILURES, FlownArc, FlyOptions, FlyReport,
    LinkedPhases, PathLimits, last_solve_converged,
};
pub use fly_endo::resolve_wind;
pub use fly_linked::{LinkedCycleState, linked_cycle_state};
pub use insertion::{Insertion, InsertionErrors, insertion_errors};
pub use output::{
    FIGURE_FILE, FigureSet, GEODETIC_ALT_M, RunFigures, TRAJECTORY_FILE, write_outputs,
};
pub(crate) use plan::launch_frames;
pub use plan::{PLAN_SAMPLE_PERIOD_S, PlanArc, PlanReport, PlanSample};
pub use plan_endo::{EndoPlanOptions, EndoPlanReport, MAX_PLAN_NODES, final_mass_text};
pub use plan_linked::LinkedPlanReport;

use crate::config::MissionConfig;
use crate::flight::FlightError;
use crate::setup::{FlownWind, MissionKind, mission_kind};

/// The open-loop plan of a mission, by its kind ([`plan`]).
#[derive(Debug)]
pub enum MissionPlan {
    /// An exo-atmospheric mission: one cold `ascent-exo` solve from the initial state.
    Exo(Box<PlanReport>),
    /// An endo-atmospheric mission: the vertical rise, then one cold `ascent-endo` solve.
    Endo(Box<EndoPlanReport>),
    /// A linked mission: the vertical rise, then the cold linked solve (§10: endo to τ₁, exo
    /// to insertion).
    Linked(Box<LinkedPlanReport>),
}

impl MissionPlan {
    /// The exo plan (`None` for another mission kind).
    pub fn exo(self) -> Option<PlanReport> {
        match self {
            Self::Exo(r) => Some(*r),
            Self::Endo(_) | Self::Linked(_) => None,
        }
    }

    /// The endo plan (`None` for another mission kind).
    pub fn endo(self) -> Option<EndoPlanReport> {
        match self {
            Self::Endo(r) => Some(*r),
            Self::Exo(_) | Self::Linked(_) => None,
        }
    }

    /// The linked plan (`None` for another mission kind).
    pub fn linked(self) -> Option<LinkedPlanReport> {
        match self {
            Self::Linked(r) => Some(*r),
            Self::Exo(_) | Self::Endo(_) => None,
        }
    }
}

/// The open-loop optimal trajectory of any mission: the exo plan of an exo-atmospheric
/// mission, the endo plan of an endo-atmospheric one, the linked plan of a linked one
/// (`options.wind_pair` or the mission's `LibraryPair` selects the wind the endo and linked
/// planners are told; an exo plan uses no option).
///
/// # Errors
/// [`RunError::Setup`] for a mission the guidance cannot fly, [`RunError::Solve`] /
/// [`RunError::EndoSolve`] / [`RunError::LinkSolve`] when the solver fails, [`RunError::Flight`] if the vertical rise
/// cannot be flown, [`RunError::InvalidOption`] / [`RunError::Wind`] for bad endo options.
pub fn plan(mission: &MissionConfig, options: &FlyOptions) -> Result<MissionPlan, RunError> {
    plan_with(mission, options, &EndoPlanOptions::default())
}

/// [`plan`] with the mesh options of an endo-atmospheric plan ([`EndoPlanOptions`]: the
/// number of intervals, and the mesh-extrapolated accurate mode).
///
/// # Errors
/// As [`plan`].
pub fn plan_with(
    mission: &MissionConfig,
    options: &FlyOptions,
    endo: &EndoPlanOptions,
) -> Result<MissionPlan, RunError> {
    match mission_kind(mission) {
        MissionKind::EndoOnly => plan_endo::plan_endo_with(mission, options, endo)
            .map(|r| MissionPlan::Endo(Box::new(r))),
        MissionKind::Linked => {
            plan_linked::plan_linked(mission, options).map(|r| MissionPlan::Linked(Box::new(r)))
        }
        MissionKind::ExoOnly => plan::plan_exo(mission).map(|r| MissionPlan::Exo(Box::new(r))),
    }
}

/// The closed-loop flight of any mission (module doc): the wind pair of an endo mission is
/// resolved from `options` (or the mission's `LibraryPair`), then [`fly_with_wind`].
///
/// # Errors
/// [`RunError::Setup`] for a mission the guidance cannot fly, [`RunError::Flight`] when the simulation cannot start
/// (including a failed first guidance cycle) or diverges, [`RunError::InvalidOption`] for bad
/// options, [`RunError::Wind`] for a wind pair that cannot be resolved.
pub fn fly(mission: &MissionConfig, options: &FlyOptions) -> Result<FlyReport, RunError> {
    options.validate()?;
    let wind = match mission_kind(mission) {
        MissionKind::EndoOnly | MissionKind::Linked => fly_endo::resolve_wind(mission, options)?,
        MissionKind::ExoOnly => None,
    };
    fly_with_wind(mission, options, wind)
}

/// [`fly`] with the wind pair given directly (`None`: calm), e.g. a pair whose guidance and
/// actual profiles are the same (perfect wind knowledge, §6.3); `options.wind_pair` and
/// `options.wind_library` are ignored. An exo-atmospheric mission flies in vacuum and refuses
/// a wind.
///
/// # Errors
/// As [`fly`].
pub fn fly_with_wind(
    mission: &MissionConfig,
    options: &FlyOptions,
    wind: Option<FlownWind>,
) -> Result<FlyReport, RunError> {
    fly_dispersed(mission, options, wind, &FlownDispersions::NOMINAL)
}

/// [`fly_with_wind`] with the simulator flying the dispersed vehicle, aerodynamics and
/// atmosphere of `flown` while the guidance keeps the mission's nominal models (§12: the
/// Monte Carlo's dispersions are unknown to the guidance). [`FlownDispersions::NOMINAL`] is
/// [`fly_with_wind`]. An exo-atmospheric mission accepts only the nominal set.
///
/// # Errors
/// As [`fly`]; [`RunError::InvalidOption`] for dispersions of an exo-atmospheric mission or
/// density-dispersion parameters out of range.
pub fn fly_dispersed(
    mission: &MissionConfig,
    options: &FlyOptions,
    wind: Option<FlownWind>,
    flown: &FlownDispersions,
) -> Result<FlyReport, RunError> {
    match mission_kind(mission) {
        MissionKind::EndoOnly => fly_endo::fly_endo(mission, options, wind, flown),
        MissionKind::Linked => fly_linked::fly_linked(mission, options, wind, flown),
        MissionKind::ExoOnly => {
            if !flown.is_nominal() {
                return Err(RunError::InvalidOption {
                    quantity: "flown dispersions of an exo-atmospheric mission",
                    value: 1.0,
                    allowed: "none (Monte Carlo flies endo and linked missions)",
                });
            }
            if wind.is_some() {
                return Err(RunError::InvalidOption {
                    quantity: "wind pair of an exo-atmospheric mission (it flies in vacuum)",
                    value: 1.0,
                    allowed: "none",
                });
            }
            fly::fly_exo(mission, options)
        }
    }
}

/// Lowest point (geodetic altitude, time) of a trajectory table with ECI positions
/// ([`crate::feasibility::lowest_altitude`]).
pub fn lowest_altitude_of_table(
    table: &crate::output::Table,
    earth: &ascent_frames::Earth,
) -> Option<(f64, f64)> {
    use crate::output::names;
    let t = table.values(names::T_S).ok()?;
    let x = table.values(names::R_ECI_X_M).ok()?;
    let y = table.values(names::R_ECI_Y_M).ok()?;
    let z = table.values(names::R_ECI_Z_M).ok()?;
    crate::feasibility::lowest_altitude(
        (0..t.len()).map(|k| (t[k], nalgebra::Vector3::new(x[k], y[k], z[k]))),
        earth,
    )
}
use crate::output::OutputError;
use crate::setup::SetupError;

/// Why `plan` or `fly` failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RunError {
    /// The mission cannot be set up for the exo guidance.
    #[error(transparent)]
    Setup(#[from] SetupError),
    /// The open-loop solve failed.
    #[error("{}: the exo solver failed from the initial state: {source}", file.display())]
    Solve {
        /// Mission file.
        file: PathBuf,
        /// The exo crate's error.
        source: ascent_exo::ExoError,
    },
    /// The simulation could not be set up or continued.
    #[error("{}: simulation: {source}", file.display())]
    Flight {
        /// Mission file.
        file: PathBuf,
        /// The simulator's error.
        source: FlightError,
    },
    /// A run option is out of range.
    #[error("run option {quantity} = {value} is out of range (allowed: {allowed})")]
    InvalidOption {
        /// Which option.
        quantity: &'static str,
        /// The value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// The wind pair of an endo flight cannot be resolved.
    #[error("{}: winds: {message}", file.display())]
    Wind {
        /// Mission file.
        file: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// The endo open-loop solve failed.
    #[error("{}: the endo solver failed from the initial state: {source}", file.display())]
    EndoSolve {
        /// Mission file.
        file: PathBuf,
        /// The endo crate's error.
        source: ascent_endo::EndoError,
    },
    /// The linked open-loop solve (the first linked cycle after the vertical rise) failed.
    #[error("{}: the linked solver failed from the state after the vertical rise: {message}", file.display())]
    LinkSolve {
        /// Mission file.
        file: PathBuf,
        /// Why, with the cycle's failure.
        message: String,
    },
    /// Writing the outputs failed.
    #[error(transparent)]
    Output(#[from] OutputError),
}
