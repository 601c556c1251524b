//! The endo branch of [`super::fly`]: the closed-loop endo-atmospheric flight of a mission (report §6.3): lift-off
//! from the pad, the vertical rise, then the atmospheric optimal guidance
//! ([`crate::guidance::EndoGuidance`], 1 Hz, warm-started, the mission's nodes) to insertion;
//! 100 Hz RK4 through US-76 with the vehicle's aerodynamics and, optionally, the `actual`
//! profile of a wind pair whose `guidance` profile the guidance is told. Reached through
//! [`super::fly`] and [`super::fly_with_wind`], which dispatch on the mission's phase split.

use std::path::{Path, PathBuf};
use std::time::Instant;

use ascent_models::wind::WindPair;

use super::RunError;
use super::flown::FlownDispersions;
use super::fly::{FlyOptions, FlyReport, PathLimits, sim_options};
use crate::config::MissionConfig;
use crate::config::settings::WindSelection;
use crate::flight::{AltitudeModel, Environment, FlightSpec, InitialState, SimTime, simulate};
use crate::guidance::{EndoGuidance, EndoGuidanceOptions};
use crate::setup::{EndoSetup, FlownWind, endo_setup};

/// The wind pair an endo flight flies: `options.wind_pair` of `options.wind_library` (or of the
/// mission's library), else the mission's `LibraryPair`, else calm; with
/// `options.perfect_wind_knowledge` the vehicle flies the profile the guidance is told.
///
/// # Errors
/// [`RunError::Wind`] when no library is known, it does not load, or the index is out of range.
pub fn resolve_wind(
    mission: &MissionConfig,
    options: &FlyOptions,
) -> Result<Option<FlownWind>, RunError> {
    let mission_library = match &mission.winds {
        WindSelection::None => None,
        WindSelection::LibraryPair { library, .. }
        | WindSelection::RandomFromLibrary { library } => Some(library.clone()),
    };
    let (library, index): (PathBuf, usize) = match (options.wind_pair, &mission.winds) {
        (Some(i), _) => {
            let Some(lib) = options.wind_library.clone().or(mission_library) else {
                return Err(RunError::Wind {
                    file: mission.file.clone(),
                    message: format!(
                        "wind pair {i} requested but neither the options nor the mission's \
                         `winds` name a wind library (give one, e.g. \
                         fixtures/winds/ksc-february-114.ron)"
                    ),
                });
            };
            (lib, i)
        }
        (None, WindSelection::LibraryPair { library, index }) => (library.clone(), *index),
        (None, WindSelection::RandomFromLibrary { .. }) => {
            return Err(RunError::Wind {
                file: mission.file.clone(),
                message: "winds = RandomFromLibrary draws a pair per Monte Carlo run; a single \
                          flight needs a pair index"
                    .into(),
            });
        }
        (None, WindSelection::None) => return Ok(None),
    };
    let pairs = load_pairs(mission, &library)?;
    let n = pairs.len();
    let pair = pairs.into_iter().nth(index).ok_or_else(|| RunError::Wind {
        file: mission.file.clone(),
        message: format!(
            "wind pair index {index} is out of range (allowed: 0 to {} for {})",
            n.saturating_sub(1),
            library.display()
        ),
    })?;
    let pair = if options.perfect_wind_knowledge { WindPair::same(pair.guidance) } else { pair };
    Ok(Some(FlownWind { index, pair }))
}

fn load_pairs(mission: &MissionConfig, library: &Path) -> Result<Vec<WindPair>, RunError> {
    crate::wind_library::load_library(library)
        .map_err(|e| RunError::Wind { file: mission.file.clone(), message: e.to_string() })
}

/// The closed-loop flight of an endo-atmospheric mission with the wind pair given directly
/// (`None`: calm), the endo branch of [`super::fly_with_wind`] (module doc).
///
/// # Errors
/// As [`super::fly`].
pub(super) fn fly_endo(
    mission: &MissionConfig,
    options: &FlyOptions,
    wind: Option<FlownWind>,
    flown: &FlownDispersions,
) -> Result<FlyReport, RunError> {
    options.validate()?;
    let wall = Instant::now();
    let wind_pair = wind.as_ref().map(|w| w.index);
    let perfect_wind_knowledge = wind.as_ref().is_some_and(|w| w.pair.guidance == w.pair.actual);
    let setup = endo_setup(mission, wind)?;
    let file = mission.file.clone();
    let mut environment = endo_environment(&setup, mission, options)?;
    flown.apply_to(&mut environment, setup.atmosphere.clone())?;
    let (mut sim, _) = sim_options(mission, options, SimTime::ZERO)?;
    sim.hold_down = true;
    let limits = PathLimits {
        q_alpha_max_pa_rad: setup.q_alpha_limit_pa_rad,
        q_max_pa: setup.throttle_law.q_feedback.map(|q| q.q_max_pa),
        accel_max_m_s2: setup.throttle_law.accel_limit_m_s2,
    };
    let spec = endo_flight_spec(flown.vehicle(&mission.model), &environment, &setup, sim);
    let standard = EndoGuidanceOptions::standard();
    let terminal_hold_s =
        options.terminal_hold_s.unwrap_or(crate::guidance::DEFAULT_ENDO_TERMINAL_HOLD_S);
    let guidance_options = EndoGuidanceOptions {
        terminal_hold_s,
        terminal_window_s: standard.terminal_window_s.max(terminal_hold_s),
        attitude: options.endo_attitude,
        nodes: options.endo_nodes,
        wind_estimate: options.endo_wind_estimate,
        injected_faults: options.injected_faults,
        ..standard
    };
    let mut guidance = EndoGuidance::new(setup, guidance_options);
    let result = simulate(
        &spec,
        &mut super::progress::Progress::new(
            &mut guidance,
            &mission.name,
            options.progress,
            mission.earth.earth.equatorial_radius_m,
        ),
    )
    .map_err(|source| RunError::Flight { file: file.clone(), source })?;
    let cycles = guidance.cycles().to_vec();
    let mut report =
        FlyReport::from_flight(mission, result, cycles, *guidance.stats(), &[false], wall);
    report.limits = limits;
    report.wind_pair = wind_pair;
    report.perfect_wind_knowledge = perfect_wind_knowledge;
    report.wind_estimate = options.endo_wind_estimate && wind_pair.is_some();
    report.atmospheric = true;
    Ok(report.with_verdict(mission))
}

/// The simulated environment of an endo flight: the mission Earth and its gravity
/// ([`super::fly::mission_environment`]), the mission's atmosphere, the wind the vehicle flies,
/// altitude over the launch-site sphere (as the guidance models it).
///
/// # Errors
/// As [`super::fly::mission_environment`].
pub(super) fn endo_environment(
    setup: &EndoSetup,
    mission: &MissionConfig,
    options: &FlyOptions,
) -> Result<Environment, RunError> {
    let mut environment = super::fly::mission_environment(mission, options)?;
    environment.atmosphere = Some(Box::new(setup.atmosphere.clone()));
    environment.wind = setup.actual_wind();
    environment.altitude = AltitudeModel::Spherical { radius_m: setup.surface_radius_m };
    Ok(environment)
}

/// The flight of an endo mission from rest on the pad at lift-off, flying `vehicle` (the
/// mission's `model`, or a dispersed one, [`super::FlownDispersions`]).
pub(super) fn endo_flight_spec<'a>(
    vehicle: &'a ascent_models::vehicle::Vehicle,
    environment: &'a Environment,
    setup: &EndoSetup,
    options: crate::flight::SimOptions,
) -> FlightSpec<'a> {
    FlightSpec {
        vehicle,
        environment,
        initial: InitialState {
            time: SimTime::ZERO,
            r_eci_m: setup.r_eci_m,
            v_eci_m_s: setup.v_eci_m_s,
            stage_index: 0,
        },
        options,
        frames: Some(setup.frames),
        initial_command: None,
    }
}
