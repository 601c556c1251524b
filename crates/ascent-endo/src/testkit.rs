//! Test fixtures shared by the unit tests: thin wrappers over [`crate::example`] (the X-33-class
//! surrogate of the fixtures, LC-39B, US-76, §6.2 limits and target, the 5 s vertical rise),
//! plus a made-up jet-stream wind profile for the wind tests. Also compiled into the benches
//! (`#[path]`), hence the `ascent_endo::` paths.
#![allow(dead_code, unused_imports)]

use ascent_endo::continuation::{InitialState, VacuumGuess};
use ascent_endo::dynamics::{Calm, EndoModel, WindField};
use ascent_endo::example::{self, X33Mission};
use nalgebra::Vector3;
use std::sync::Arc;

pub use ascent_endo::example::{
    ACCEL_LIMIT_M_S2 as ACCEL_LIMIT, LAUNCH_MASS_KG, Q_ALPHA_LIMIT_PA_RAD as Q_ALPHA_LIMIT, r_star,
    vacuum_guess, x33_aero,
};

/// Target inclination of the first §6.2 mission, rad.
pub const TARGET_INC_RAD: f64 = 51.6 * std::f64::consts::PI / 180.0;

/// The engine pair of the surrogate (one engine per phase entry, `ENGINE_COUNT` of them).
pub fn x33_engine() -> ascent_models::propulsion::Engine {
    example::x33_engine().unwrap()
}

/// The launch geometry of the 51.6° mission: (site, plumbline ω_E, north pole 1_N).
pub fn ksc() -> (ascent_frames::launch::LaunchSite, Vector3<f64>, Vector3<f64>) {
    let (omega, north) = example::launch_geometry(TARGET_INC_RAD).unwrap();
    (example::lc39b().unwrap(), omega, north)
}

/// The X-33 model (single stage, fixture launch mass) with optional qα / 4 g limits.
pub fn x33_model(q_alpha: Option<f64>, accel_limit: Option<f64>) -> EndoModel {
    x33_model_with_mass(LAUNCH_MASS_KG, q_alpha, accel_limit)
}

/// As [`x33_model`] with launch mass `launch_mass_kg`.
pub fn x33_model_with_mass(
    launch_mass_kg: f64,
    q_alpha: Option<f64>,
    accel_limit: Option<f64>,
) -> EndoModel {
    x33_model_full(launch_mass_kg, q_alpha, accel_limit, false)
}

/// As [`x33_model_with_mass`], optionally with a jet-stream-like wind profile (up to 60 m/s
/// from the west-south-west at 12 km; a made-up smooth test profile, not KSC data).
pub fn x33_model_full(
    launch_mass_kg: f64,
    q_alpha: Option<f64>,
    accel_limit: Option<f64>,
    windy: bool,
) -> EndoModel {
    let (site, _, north) = ksc();
    let wind: Arc<dyn WindField> = if windy {
        let alt = vec![0.0, 3_000.0, 8_000.0, 12_000.0, 16_000.0, 25_000.0];
        let east = vec![3.0, 12.0, 35.0, 55.0, 30.0, 8.0];
        let nrth = vec![1.0, 4.0, 10.0, 20.0, 12.0, 2.0];
        Arc::new(ascent_endo::dynamics::ProfileWind {
            profile: ascent_models::wind::WindProfile::from_east_north(alt, east, nrth).unwrap(),
            pole_unit: north,
            surface_radius_m: site.radius_m(),
        })
    } else {
        Arc::new(Calm)
    };
    example::x33_model(X33Mission::I51_6, launch_mass_kg, q_alpha, accel_limit, wind).unwrap()
}

/// A two-stage variant of the full-limit [`x33_model`]: the same engine and aero, `dropped_kg`
/// jettisoned at `staging_s` (the first stage burns for `staging_s`, the second to depletion).
pub fn x33_two_stage_model(staging_s: f64, dropped_kg: f64) -> EndoModel {
    use ascent_endo::dynamics::{ModelParams, PhaseParams};
    let one = x33_model(Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT));
    let (site, omega, _) = ksc();
    let (m_stage, _, _) = one.mass_throttle(staging_s);
    let phase = |m0: f64, burn: Option<f64>| PhaseParams {
        engine: x33_engine(),
        engine_count: example::ENGINE_COUNT,
        solids: Vec::new(),
        aero: x33_aero().unwrap(),
        initial_mass_kg: m0,
        burn_time_s: burn,
        throttle: 1.0,
        acceleration_limit_m_s2: Some(ACCEL_LIMIT),
    };
    EndoModel::new(ModelParams {
        scales: *one.scales(),
        atmosphere: Arc::new(ascent_models::atmosphere::Us76::new()),
        wind: Arc::new(Calm),
        earth_rotation_rad_s: omega,
        surface_radius_m: site.radius_m(),
        phases: vec![phase(LAUNCH_MASS_KG, Some(staging_s)), phase(m_stage - dropped_kg, None)],
        start_time_s: 0.0,
        q_alpha_limit_pa_rad: Some(Q_ALPHA_LIMIT),
    })
    .unwrap()
}

/// State after the 5 s vertical rise from the pad (§6.2), flown by the full-limit model.
pub fn initial_state() -> InitialState {
    example::x33_initial_state(&x33_model(Some(Q_ALPHA_LIMIT), Some(ACCEL_LIMIT))).unwrap()
}

/// The default cold-start guess.
pub fn cold_guess() -> VacuumGuess {
    vacuum_guess(example::COLD_GUESS.0, example::COLD_GUESS.1)
}

/// Target-plane normal 1_h in the plumbline frame (§6.1: 1_h^ECI = (sin Ω sin i, −cos Ω sin i,
/// cos i), ECI X through Greenwich at launch).
pub fn plane_normal(i_rad: f64, raan_rad: f64) -> Vector3<f64> {
    let site = example::lc39b().unwrap();
    let az = site
        .launch_azimuth_rad(TARGET_INC_RAD, ascent_frames::launch::OrbitBranch::Ascending)
        .unwrap();
    site.t_ep(az).apply(&ascent_frames::launch::orbit_normal_eci(i_rad, raan_rad))
}
