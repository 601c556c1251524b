//! Upper bounds on what a configuration file may ask for: file size, masses, thrusts, burn
//! times, areas and list lengths (`docs/mission-format.md`, "Limits").
//!
//! The bounds are physical (a launch vehicle is lighter than 10,000 t, no engine has a vacuum
//! thrust above 100 MN), chosen generous enough for Saturn V (2,950 t, F-1 7.8 MN) and Starship /
//! Super Heavy (about 5,000 t, 33 Raptors) class vehicles. They exist so that every command does a
//! bounded amount of work on any input: a value past a bound is a range error naming the field,
//! never a computation that runs for hours or a read that fills the memory.

/// Largest configuration file read, bytes (16 MiB; the committed 114-pair wind library
/// `fixtures/winds/ksc-february-114.ron` is 0.9 MB). Larger files are refused unread.
pub const MAX_FILE_BYTES: u64 = 16 * 1024 * 1024;

/// [`MAX_FILE_BYTES`] in words, for messages.
pub const MAX_FILE_WORDS: &str = "16 MiB";

/// Largest mass, kg: any one mass field (dry, propellant, payload, booster, jettison), a
/// vehicle's lift-off mass and a mission's `initial_mass_kg` (10,000 t; Saturn V 2,950 t,
/// Starship / Super Heavy about 5,000 t).
pub const MAX_MASS_KG: f64 = 1e7;

/// Largest vacuum thrust of one engine or solid motor, N, rated or at any point of a thrust
/// curve (100 MN; F-1 7.8 MN, the five-segment SLS booster about 16 MN).
pub const MAX_THRUST_NEWTON: f64 = 1e8;

/// Most engines (or boosters) in one group (N1 first stage 30, Super Heavy 33).
pub const MAX_ENGINE_COUNT: u32 = 100;

/// Longest burn, s: a stage's nominal core burn (liquid: propellant / mass flow), the last
/// point of a thrust curve, and timed staging, booster drops and jettisons (about 2.8 h; the
/// longest launch-vehicle stage burns last under 20 min). With the thrust and I_sp bounds this
/// also bounds the mass flow from below for a given load; from above, one engine's mass flow
/// ṁ = T/(g₀ I_sp) is at most 1e8 N / (9 m/s² × 1 s) ≈ 1.1e7 kg/s.
pub const MAX_BURN_TIME_S: f64 = 10_000.0;

/// Longest coast between stages, s (one day; parking-orbit coasts last up to a few hours).
pub const MAX_COAST_S: f64 = 86_400.0;

/// Largest nozzle exit area of one engine or motor, m² (F-1 and the Shuttle SRB are about
/// 11 m²).
pub const MAX_EXIT_AREA_M2: f64 = 100.0;

/// Largest aerodynamic reference area, m² (Saturn V 80 m², the Shuttle orbiter wing 250 m²).
pub const MAX_REFERENCE_AREA_M2: f64 = 10_000.0;

/// Largest magnitude of a tabulated aerodynamic coefficient C_A or C_N (real tables stay
/// below about 30).
pub const MAX_AERO_COEFFICIENT: f64 = 1000.0;

/// Largest dynamic-pressure limit `q_max_pa`, Pa (1 MPa; launch vehicles fly below 50 kPa).
pub const MAX_Q_PA: f64 = 1e6;

/// Largest |qα| limit, N·rad/m² (1e6, about 1.2 million psf-deg; the report's limits are
/// 500 to 3,000 psf-deg).
pub const MAX_Q_ALPHA_N_RAD_M2: f64 = 1e6;

/// Largest `Absolute` dispersion (sigma or half-width) in the parameter's unit: the largest
/// bound of any dispersed parameter (a thrust, [`MAX_THRUST_NEWTON`] N, times the engine
/// count).
pub const MAX_ABSOLUTE_DISPERSION: f64 = 1e10;

/// Largest time since lift-off of an initial state, s (one day).
pub const MAX_TIME_SINCE_LAUNCH_S: f64 = 86_400.0;

/// Most stages in a vehicle.
pub const MAX_STAGES: usize = 16;

/// Most engine groups in one stage.
pub const MAX_ENGINE_GROUPS: usize = 64;

/// Most booster groups in one stage.
pub const MAX_BOOSTER_GROUPS: usize = 16;

/// Most jettisons in one stage.
pub const MAX_JETTISONS: usize = 64;

/// Most points in one thrust curve.
pub const MAX_CURVE_POINTS: usize = 10_000;

/// Most thrust-curve points in one vehicle, all motors together (the ideal-Δv quadrature
/// integrates between every pair of knots).
pub const MAX_VEHICLE_CURVE_POINTS: usize = 20_000;

/// Most breakpoints on one axis (Mach or α) of an aerodynamic table (the fixtures have 24 and
/// 11). A vehicle may reference one table per stage, so this also bounds the memory of a
/// mission: at most 16 tables of 200 × 200.
pub const MAX_AERO_BREAKPOINTS: usize = 200;

/// Most pairs in a wind library (the report's library has 114).
pub const MAX_WIND_PAIRS: usize = 10_000;

/// Most altitude levels on a wind library's grid (the committed library has 82).
pub const MAX_WIND_LEVELS: usize = 100_000;

/// Largest magnitude of a wind component, m/s (the strongest measured jet-stream winds are
/// about 110 m/s).
pub const MAX_WIND_SPEED_M_S: f64 = 300.0;

/// Most dispersions in a Monte Carlo block.
pub const MAX_DISPERSIONS: usize = 1000;

/// Most values whose positions the field locator records per file
/// ([`super::locate::FieldMap`]); values past it are still checked, but their errors carry
/// no line:column.
pub const MAX_LOCATED_VALUES: usize = 1 << 21;
