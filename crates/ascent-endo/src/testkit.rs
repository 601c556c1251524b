//! Test fixtures shared by the unit tests: the X-33-class surrogate vehicle (a subset of
//! `fixtures/aero/x33-lifting-body.ron`, Super X-33 engine of Table 4) over US-76 at KSC, and
//! the §6.2 initial state and target. Also compiled into the benches (`#[path]`), hence the
//! `ascent_endo::` paths.
#![allow(dead_code)]

use ascent_endo::continuation::{InitialState, VacuumGuess};
use ascent_endo::dynamics::{Calm, EndoModel, ModelParams, PhaseParams};
use ascent_frames::Scales;
use ascent_frames::launch::{LaunchSite, OrbitBranch, earth_rotation_in, north_pole_in};
use ascent_models::aero::{AeroData, AeroTable, Aerodynamics, AlphaSymmetry};
use ascent_models::atmosphere::Us76;
use ascent_models::propulsion::{Engine, EngineParams};
use nalgebra::Vector3;
use std::sync::Arc;

/// Launch mass, kg (brief: "137,000 kg is a reasonable first estimate").
pub const LAUNCH_MASS_KG: f64 = 137_000.0;
/// Super X-33 vacuum thrust (two engines), N — report Table 4.
pub const T_VAC_NEWTON: f64 = 2_303_000.0;
/// Super X-33 vacuum Isp, s — report Table 4.
pub const ISP_VAC_S: f64 = 711.395;
/// Back-pressure area of two XRS-2200, m² (data note §3.1: 2 × 2.714 m² [C]).
pub const EXIT_AREA_M2: f64 = 2.0 * 2.714;
/// |qα| limit, Pa·rad (§6.2 eq. 16, 750 psf-deg).
pub const Q_ALPHA_LIMIT: f64 = 626.74;
/// Thrust-acceleration limit, m/s² (§6.2 eq. 17, 4 g).
pub const ACCEL_LIMIT: f64 = 4.0 * 9.80665;
/// Target altitude, m (§6.2: 100 nm circular).
pub const TARGET_ALT_M: f64 = 185_200.0;
/// Target inclination, rad (§6.2).
pub const TARGET_INC_RAD: f64 = 51.6 * std::f64::consts::PI / 180.0;

/// X-33 surrogate aero: rows of `fixtures/aero/x33-lifting-body.ron` at Mach 0, 0.8, 1.0, 1.2,
/// 2.0, 3.0, 5.0, 10.0, 25.0 and α = 0…20° (S_ref 149.4 m²).
pub fn x33_aero() -> AeroData {
    let mach = vec![0.0, 0.8, 1.0, 1.2, 2.0, 3.0, 5.0, 10.0, 25.0];
    let alpha_deg = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0];
    let alpha = alpha_deg.iter().map(|d: &f64| d.to_radians()).collect();
    let c_a = vec![
        vec![0.07000, 0.06996, 0.06983, 0.06958, 0.06916, 0.06850, 0.06753, 0.06521, 0.05797],
        vec![0.07800, 0.07796, 0.07785, 0.07761, 0.07720, 0.07654, 0.07551, 0.07303, 0.06504],
        vec![0.14144, 0.14138, 0.14120, 0.14086, 0.14031, 0.13945, 0.13819, 0.13527, 0.12629],
        vec![0.17322, 0.17320, 0.17314, 0.17300, 0.17272, 0.17221, 0.17138, 0.16920, 0.16175],
        vec![0.11800, 0.11834, 0.11936, 0.12101, 0.12321, 0.12588, 0.12888, 0.13367, 0.14077],
        vec![0.08000, 0.08016, 0.08062, 0.08135, 0.08231, 0.08343, 0.08462, 0.08630, 0.08770],
        vec![0.05705, 0.05704, 0.05698, 0.05688, 0.05669, 0.05640, 0.05595, 0.05485, 0.05134],
        vec![0.04800, 0.04797, 0.04789, 0.04773, 0.04749, 0.04714, 0.04663, 0.04551, 0.04224],
        vec![0.04500, 0.04497, 0.04489, 0.04475, 0.04452, 0.04418, 0.04370, 0.04261, 0.03943],
    ];
    let c_n = vec![
        vec![0.0, 0.06040, 0.12101, 0.18203, 0.24368, 0.30615, 0.36964, 0.46721, 0.63748],
        vec![0.0, 0.07040, 0.14105, 0.21219, 0.28406, 0.35690, 0.43094, 0.54474, 0.74345],
        vec![0.0, 0.07298, 0.14621, 0.21993, 0.29440, 0.36984, 0.44649, 0.56424, 0.76962],
        vec![0.0, 0.07409, 0.14844, 0.22331, 0.29895, 0.37561, 0.45354, 0.57333, 0.78251],
        vec![0.0, 0.07026, 0.14085, 0.21208, 0.28427, 0.35774, 0.43279, 0.54897, 0.75454],
        vec![0.0, 0.05175, 0.10371, 0.15612, 0.20917, 0.26308, 0.31806, 0.40296, 0.55251],
        vec![0.0, 0.03093, 0.06197, 0.09323, 0.12480, 0.15680, 0.18931, 0.23928, 0.32649],
        vec![0.0, 0.02376, 0.04761, 0.07161, 0.09584, 0.12039, 0.14532, 0.18359, 0.25029],
        vec![0.0, 0.02358, 0.04725, 0.07107, 0.09512, 0.11949, 0.14424, 0.18224, 0.24847],
    ];
    let table = AeroTable::new(mach, alpha, c_a, c_n, AlphaSymmetry::MirrorAlpha).unwrap();
    AeroData::new(149.4, Aerodynamics::Table(table)).unwrap()
}

/// The Super X-33 engine pair as one engine (throttle range 40–119 %, data note §3.1).
pub fn x33_engine() -> Engine {
    Engine::new(EngineParams {
        vacuum_thrust_newton: T_VAC_NEWTON,
        vacuum_isp_s: ISP_VAC_S,
        nozzle_exit_area_m2: EXIT_AREA_M2,
        throttle_min: 0.4,
        throttle_max: 1.19,
        g0_m_s2: 9.80665,
    })
    .unwrap()
}

/// The KSC geometry: (site, plumbline ω_E, north pole 1_N).
pub fn ksc() -> (LaunchSite, Vector3<f64>, Vector3<f64>) {
    // LC-39A, geodetic 28.6084° N, 80.6043° W.
    let site =
        LaunchSite::from_geodetic(28.6084_f64.to_radians(), (-80.6043_f64).to_radians(), 0.0)
            .unwrap();
    let az = site.launch_azimuth_rad(TARGET_INC_RAD, OrbitBranch::Ascending).unwrap();
    let t_ep = site.t_ep(az);
    (site, earth_rotation_in(&t_ep), north_pole_in(&t_ep))
}

/// The X-33 model (single stage) with mass `m0` at `t = 0` and optional qα / 4 g limits.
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
    let (site, omega, north) = ksc();
    let wind: Arc<dyn ascent_endo::dynamics::WindField> = if windy {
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
    EndoModel::new(ModelParams {
        scales: Scales::earth(),
        atmosphere: Arc::new(Us76::new()),
        wind,
        earth_rotation_rad_s: omega,
        surface_radius_m: site.radius_m(),
        phases: vec![PhaseParams {
            engine: x33_engine(),
            engine_count: 1,
            aero: x33_aero(),
            initial_mass_kg: launch_mass_kg,
            burn_time_s: None,
            throttle: 1.0,
            acceleration_limit_m_s2: accel_limit,
        }],
        start_time_s: 0.0,
        q_alpha_limit_pa_rad: q_alpha,
    })
    .unwrap()
}

/// State after a 5 s vertical rise from the pad (§6.2): the Earth-relative velocity is along
/// the plumbline X axis (geocentric up) and integrated with 1 ms Euler steps of
/// (T_vac − p₀A_e)/m − g (sea-level pressure and g held constant over the 40 m climb).
pub fn initial_state() -> InitialState {
    let (site, omega, _) = ksc();
    let r0 = site.radius_m();
    let g = Scales::earth().mu_m3_s2() / (r0 * r0);
    let mdot = T_VAC_NEWTON / (ISP_VAC_S * 9.80665);
    let (mut h, mut v, mut t) = (0.0, 0.0, 0.0);
    let dt = 1e-3;
    while t < 5.0 - 1e-12 {
        let m = LAUNCH_MASS_KG - mdot * t;
        let a = (T_VAC_NEWTON - 101_325.0 * EXIT_AREA_M2) / m - g;
        h += v * dt + 0.5 * a * dt * dt;
        v += a * dt;
        t += dt;
    }
    let r = Vector3::new(r0 + h, 0.0, 0.0);
    InitialState { time_s: 5.0, position_m: r, velocity_m_s: omega.cross(&r) + Vector3::x() * v }
}

/// Target radius r* in R₀ units.
pub fn r_star() -> f64 {
    let sc = Scales::earth();
    (sc.length_m() + TARGET_ALT_M) / sc.length_m()
}

/// The §5.4 cold-start guess: final state on the target circle `downrange_rad` down the
/// plumbline Z (azimuth) axis; p_V(t_f) = V_f*, p_r pointing up (linear primer guess).
pub fn vacuum_guess(downrange_rad: f64, p_r_up: f64) -> VacuumGuess {
    let sc = Scales::earth();
    let rs = r_star();
    let vs = 1.0 / rs.sqrt();
    let (s, c) = downrange_rad.sin_cos();
    let up = Vector3::new(c, 0.0, s);
    let fwd = Vector3::new(-s, 0.0, c);
    VacuumGuess {
        final_position_m: up * rs * sc.length_m(),
        final_velocity_m_s: fwd * vs * sc.speed_m_s(),
        p_r: up * p_r_up,
        p_v: fwd * vs,
    }
}

/// Target-plane normal 1_h in the plumbline frame (§6.1: 1_h^ECI = (sin Ω sin i, −cos Ω sin i,
/// cos i), ECI X through Greenwich at launch).
pub fn plane_normal(i_rad: f64, raan_rad: f64) -> Vector3<f64> {
    let site =
        LaunchSite::from_geodetic(28.6084_f64.to_radians(), (-80.6043_f64).to_radians(), 0.0)
            .unwrap();
    let az = site.launch_azimuth_rad(TARGET_INC_RAD, OrbitBranch::Ascending).unwrap();
    site.t_ep(az).apply(&ascent_frames::launch::orbit_normal_eci(i_rad, raan_rad))
}
