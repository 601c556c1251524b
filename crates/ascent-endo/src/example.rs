//! A public example model: the X-33-class surrogate of the §6.2 missions, built from the same
//! numbers as the committed fixtures (`fixtures/vehicles/x33-surrogate.ron`,
//! `fixtures/aero/x33-lifting-body.ron`, `fixtures/sites/ksc-lc39b.ron`), for the benches, the
//! unit tests (`testkit`) and users who want a ready problem. File formats belong to
//! `ascent-sim`; a test in `xtask` (`vv::endo_model::tests`) checks that these numbers equal
//! what the fixture files load to, so there is one source of truth.
//!
//! | item | value | fixture provenance |
//! |---|---|---|
//! | engine | 2 × 1,151,500 N vacuum, I_sp 711.395 s, exit area 2 × 2.714 m², throttle 0.4–1.0 | report Table 4 (Super X-33), note §3.1 |
//! | launch mass | 139,926 kg (dry 37,557 kg + propellant 102,369 kg) | Table 4 dry mass; propellant \[E\] |
//! | aero | 24 Mach × 11 α body-axis table, S_ref 149.4 m² | surrogate \[E\], `fixtures/aero/PROVENANCE.md` |
//! | site | LC-39B, geodetic 28.627222° N, 80.620833° W, on the ellipsoid | note §6.2 |
//! | limits | \|qα\| ≤ 626.74 N·rad/m² (eq. 16), T ≤ 4 g (eq. 17) | §6.2 |
//! | target | 185.2 km circular; i = 51.6°, 28.5°, or 51.6° with Ω = −104° | §6.2 |
//!
//! The initial state is the vehicle's own 5 s vertical rise from the pad ([`crate::rise`]).

use crate::continuation::{InitialState, VacuumGuess};
use crate::dynamics::{Calm, EndoModel, ModelParams, PhaseParams, WindField};
use crate::error::EndoError;
use crate::rise::vertical_rise;
use ascent_frames::Scales;
use ascent_frames::launch::{
    LaunchSite, OrbitBranch, earth_rotation_in, north_pole_in, orbit_normal_eci,
};
use ascent_models::aero::{AeroData, AeroTable, Aerodynamics, AlphaSymmetry};
use ascent_models::atmosphere::Us76;
use ascent_models::propulsion::{Engine, EngineParams};
use ascent_modes::{FiveConstraint, FourConstraint};
use nalgebra::Vector3;
use std::sync::Arc;

/// Launch mass, kg (vehicle fixture: dry 31,000 + propellant 108,926; \[E\] from Table 1).
pub const LAUNCH_MASS_KG: f64 = 139_926.0;
/// Dry mass, kg (vehicle fixture: the low end of the X-33's public dry + residuals, \[C\]).
pub const DRY_MASS_KG: f64 = 31_000.0;
/// Vacuum thrust of one XRS-2200 with the doubled I_sp ("Super X-33"), N — report Table 4 / 2.
pub const THRUST_VAC_PER_ENGINE_NEWTON: f64 = 1_151_500.0;
/// Number of engines.
pub const ENGINE_COUNT: u32 = 2;
/// Vacuum I_sp, s — report Table 4.
pub const ISP_VAC_S: f64 = 711.395;
/// Back-pressure (nozzle exit) area per engine, m² (note §3.1 \[C\]).
pub const EXIT_AREA_PER_ENGINE_M2: f64 = 2.714;
/// Throttle range (vehicle fixture: 0.4 to 1.0).
pub const THROTTLE_RANGE: (f64, f64) = (0.4, 1.0);
/// g₀ of I_sp, m/s².
pub const G0_M_S2: f64 = 9.80665;
/// |qα| limit, N·rad/m² (§6.2 eq. 16, 750 psf-deg).
pub const Q_ALPHA_LIMIT_PA_RAD: f64 = 626.74;
/// Thrust-acceleration limit, m/s² (§6.2 eq. 17, 4 g).
pub const ACCEL_LIMIT_M_S2: f64 = 4.0 * G0_M_S2;
/// Target altitude above R₀, m (§6.2: 100 nm circular).
pub const TARGET_ALT_M: f64 = 185_200.0;
/// Vertical rise before guidance starts, s (§6.2).
pub const VERTICAL_RISE_S: f64 = 5.0;
/// Time step of the vertical-rise integration, s.
pub const RISE_STEP_S: f64 = 1e-3;
/// LC-39B geodetic latitude, deg (site fixture).
pub const SITE_LATITUDE_DEG: f64 = 28.627222;
/// LC-39B longitude, deg (site fixture).
pub const SITE_LONGITUDE_DEG: f64 = -80.620833;
/// Aero reference area, m² (aero fixture).
pub const REFERENCE_AREA_M2: f64 = 149.4;

const MACH: [f64; 24] = [
    0.0, 0.3, 0.6, 0.8, 0.9, 0.95, 1.0, 1.05, 1.1, 1.2, 1.3, 1.5, 1.75, 2.0, 2.5, 3.0, 4.0, 5.0,
    6.0, 8.0, 10.0, 15.0, 20.0, 25.0,
];
const ALPHA_DEG: [f64; 11] = [0.0, 2.0, 4.0, 6.0, 8.0, 10.0, 12.0, 15.0, 20.0, 25.0, 30.0];
#[rustfmt::skip]
const C_A: [[f64; 11]; 24] = [
    [0.07000, 0.06996, 0.06983, 0.06958, 0.06916, 0.06850, 0.06753, 0.06521, 0.05797, 0.04423, 0.02081], // Mach 0.0
    [0.07022, 0.07018, 0.07005, 0.06980, 0.06939, 0.06873, 0.06774, 0.06540, 0.05801, 0.04394, 0.01989], // Mach 0.3
    [0.07100, 0.07096, 0.07085, 0.07062, 0.07022, 0.06957, 0.06858, 0.06618, 0.05847, 0.04357, 0.01788], // Mach 0.6
    [0.07800, 0.07796, 0.07785, 0.07761, 0.07720, 0.07654, 0.07551, 0.07303, 0.06504, 0.04956, 0.02285], // Mach 0.8
    [0.10242, 0.10238, 0.10223, 0.10194, 0.10146, 0.10069, 0.09955, 0.09685, 0.08836, 0.07221, 0.04464], // Mach 0.9
    [0.12000, 0.11995, 0.11978, 0.11947, 0.11895, 0.11814, 0.11694, 0.11412, 0.10538, 0.08889, 0.06088], // Mach 0.95
    [0.14144, 0.14138, 0.14120, 0.14086, 0.14031, 0.13945, 0.13819, 0.13527, 0.12629, 0.10947, 0.08103], // Mach 1.0
    [0.16000, 0.15994, 0.15976, 0.15942, 0.15887, 0.15801, 0.15675, 0.15382, 0.14481, 0.12791, 0.09933], // Mach 1.05
    [0.17023, 0.17018, 0.17002, 0.16973, 0.16923, 0.16844, 0.16727, 0.16450, 0.15580, 0.13926, 0.11105], // Mach 1.1
    [0.17322, 0.17320, 0.17314, 0.17300, 0.17272, 0.17221, 0.17138, 0.16920, 0.16175, 0.14671, 0.12016], // Mach 1.2
    [0.16500, 0.16502, 0.16508, 0.16513, 0.16512, 0.16495, 0.16453, 0.16310, 0.15721, 0.14406, 0.11964], // Mach 1.3
    [0.14783, 0.14795, 0.14828, 0.14880, 0.14944, 0.15011, 0.15069, 0.15107, 0.14896, 0.14038, 0.12114], // Mach 1.5
    [0.13074, 0.13099, 0.13171, 0.13287, 0.13439, 0.13619, 0.13814, 0.14101, 0.14406, 0.14176, 0.12965], // Mach 1.75
    [0.11800, 0.11834, 0.11936, 0.12101, 0.12321, 0.12588, 0.12888, 0.13367, 0.14077, 0.14349, 0.13721], // Mach 2.0
    [0.09579, 0.09610, 0.09703, 0.09854, 0.10057, 0.10302, 0.10579, 0.11023, 0.11695, 0.11991, 0.11502], // Mach 2.5
    [0.08000, 0.08016, 0.08062, 0.08135, 0.08231, 0.08343, 0.08462, 0.08630, 0.08770, 0.08510, 0.07531], // Mach 3.0
    [0.06600, 0.06601, 0.06605, 0.06609, 0.06610, 0.06604, 0.06585, 0.06515, 0.06216, 0.05539, 0.04273], // Mach 4.0
    [0.05705, 0.05704, 0.05698, 0.05688, 0.05669, 0.05640, 0.05595, 0.05485, 0.05134, 0.04457, 0.03291], // Mach 5.0
    [0.05200, 0.05198, 0.05190, 0.05175, 0.05152, 0.05117, 0.05066, 0.04951, 0.04605, 0.03968, 0.02901], // Mach 6.0
    [0.04924, 0.04921, 0.04912, 0.04897, 0.04872, 0.04836, 0.04785, 0.04671, 0.04339, 0.03740, 0.02753], // Mach 8.0
    [0.04800, 0.04797, 0.04789, 0.04773, 0.04749, 0.04714, 0.04663, 0.04551, 0.04224, 0.03635, 0.02663], // Mach 10.0
    [0.04637, 0.04635, 0.04626, 0.04611, 0.04588, 0.04553, 0.04504, 0.04394, 0.04072, 0.03489, 0.02526], // Mach 15.0
    [0.04535, 0.04533, 0.04525, 0.04510, 0.04487, 0.04453, 0.04404, 0.04296, 0.03976, 0.03397, 0.02438], // Mach 20.0
    [0.04500, 0.04497, 0.04489, 0.04475, 0.04452, 0.04418, 0.04370, 0.04261, 0.03943, 0.03365, 0.02407], // Mach 25.0
];
#[rustfmt::skip]
const C_N: [[f64; 11]; 24] = [
    [0.00000, 0.06040, 0.12101, 0.18203, 0.24368, 0.30615, 0.36964, 0.46721, 0.63748, 0.81949, 1.01524], // Mach 0.0
    [0.00000, 0.06230, 0.12482, 0.18778, 0.25137, 0.31582, 0.38132, 0.48198, 0.65767, 0.84550, 1.04754], // Mach 0.3
    [0.00000, 0.06750, 0.13524, 0.20345, 0.27236, 0.34219, 0.41319, 0.52230, 0.71282, 0.91658, 1.13586], // Mach 0.6
    [0.00000, 0.07040, 0.14105, 0.21219, 0.28406, 0.35690, 0.43094, 0.54474, 0.74345, 0.95598, 1.18470], // Mach 0.8
    [0.00000, 0.07159, 0.14342, 0.21575, 0.28882, 0.36286, 0.43811, 0.55373, 0.75551, 0.97116, 1.20308], // Mach 0.9
    [0.00000, 0.07223, 0.14471, 0.21768, 0.29139, 0.36607, 0.44196, 0.55856, 0.76199, 0.97931, 1.21293], // Mach 0.95
    [0.00000, 0.07298, 0.14621, 0.21993, 0.29440, 0.36984, 0.44649, 0.56424, 0.76962, 0.98893, 1.22459], // Mach 1.0
    [0.00000, 0.07363, 0.14751, 0.22188, 0.29700, 0.37311, 0.45044, 0.56921, 0.77636, 0.99753, 1.23516], // Mach 1.05
    [0.00000, 0.07399, 0.14822, 0.22297, 0.29846, 0.37495, 0.45268, 0.57207, 0.78036, 1.00282, 1.24193], // Mach 1.1
    [0.00000, 0.07409, 0.14844, 0.22331, 0.29895, 0.37561, 0.45354, 0.57333, 0.78251, 1.00628, 1.24717], // Mach 1.2
    [0.00000, 0.07380, 0.14787, 0.22246, 0.29786, 0.37431, 0.45206, 0.57165, 0.78081, 1.00498, 1.24678], // Mach 1.3
    [0.00000, 0.07314, 0.14657, 0.22057, 0.29542, 0.37139, 0.44875, 0.56797, 0.77717, 1.00244, 1.24662], // Mach 1.5
    [0.00000, 0.07214, 0.14460, 0.21767, 0.29166, 0.36687, 0.44359, 0.56212, 0.77107, 0.99749, 1.24450], // Mach 1.75
    [0.00000, 0.07026, 0.14085, 0.21208, 0.28427, 0.35774, 0.43279, 0.54897, 0.75454, 0.97842, 1.22391], // Mach 2.0
    [0.00000, 0.06174, 0.12377, 0.18637, 0.24982, 0.31441, 0.38040, 0.48259, 0.66350, 0.86067, 1.07703], // Mach 2.5
    [0.00000, 0.05175, 0.10371, 0.15612, 0.20917, 0.26308, 0.31806, 0.40296, 0.55251, 0.71438, 0.89078], // Mach 3.0
    [0.00000, 0.03844, 0.07701, 0.11587, 0.15515, 0.19498, 0.23549, 0.29783, 0.40690, 0.52386, 0.65011], // Mach 4.0
    [0.00000, 0.03093, 0.06197, 0.09323, 0.12480, 0.15680, 0.18931, 0.23928, 0.32649, 0.41971, 0.51998], // Mach 5.0
    [0.00000, 0.02680, 0.05369, 0.08076, 0.10810, 0.13580, 0.16393, 0.20715, 0.28248, 0.36289, 0.44924], // Mach 6.0
    [0.00000, 0.02416, 0.04840, 0.07280, 0.09745, 0.12240, 0.14775, 0.18667, 0.25448, 0.32679, 0.40438], // Mach 8.0
    [0.00000, 0.02376, 0.04761, 0.07161, 0.09584, 0.12039, 0.14532, 0.18359, 0.25029, 0.32141, 0.39772], // Mach 10.0
    [0.00000, 0.02363, 0.04735, 0.07122, 0.09532, 0.11974, 0.14454, 0.18262, 0.24897, 0.31974, 0.39568], // Mach 15.0
    [0.00000, 0.02360, 0.04727, 0.07110, 0.09517, 0.11955, 0.14431, 0.18233, 0.24859, 0.31927, 0.39513], // Mach 20.0
    [0.00000, 0.02358, 0.04725, 0.07107, 0.09512, 0.11949, 0.14424, 0.18224, 0.24847, 0.31912, 0.39495], // Mach 25.0
];

/// The X-33 surrogate aero table (`fixtures/aero/x33-lifting-body.ron`), α mirrored.
pub fn x33_aero() -> Result<AeroData, EndoError> {
    let alpha = ALPHA_DEG.iter().map(|d| d.to_radians()).collect();
    let rows = |t: &[[f64; 11]; 24]| t.iter().map(|r| r.to_vec()).collect();
    let table =
        AeroTable::new(MACH.to_vec(), alpha, rows(&C_A), rows(&C_N), AlphaSymmetry::MirrorAlpha)?;
    Ok(AeroData::new(REFERENCE_AREA_M2, Aerodynamics::Table(table))?)
}

/// One XRS-2200 with the doubled I_sp (vehicle fixture).
pub fn x33_engine() -> Result<Engine, EndoError> {
    Ok(Engine::new(EngineParams {
        vacuum_thrust_newton: THRUST_VAC_PER_ENGINE_NEWTON,
        vacuum_isp_s: ISP_VAC_S,
        nozzle_exit_area_m2: EXIT_AREA_PER_ENGINE_M2,
        throttle_min: THROTTLE_RANGE.0,
        throttle_max: THROTTLE_RANGE.1,
        g0_m_s2: G0_M_S2,
    })?)
}

/// The launch site LC-39B (site fixture).
pub fn lc39b() -> Result<LaunchSite, EndoError> {
    LaunchSite::from_geodetic(SITE_LATITUDE_DEG.to_radians(), SITE_LONGITUDE_DEG.to_radians(), 0.0)
        .map_err(|_| EndoError::InvalidParameter {
            name: "launch-site latitude (deg)",
            value: SITE_LATITUDE_DEG,
            allowed: "-90 < latitude < 90",
        })
}

fn azimuth(site: &LaunchSite, inclination_rad: f64) -> Result<f64, EndoError> {
    site.launch_azimuth_rad(inclination_rad, OrbitBranch::Ascending).map_err(|_| {
        EndoError::InvalidParameter {
            name: "target inclination (rad) reachable from LC-39B",
            value: inclination_rad,
            allowed: "|cos i| <= cos(site geocentric latitude)",
        }
    })
}

/// Which of the three §6.2 missions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum X33Mission {
    /// 185.2 km circular, i = 51.6° (four constraints).
    I51_6,
    /// 185.2 km circular, i = 28.5° (four constraints).
    I28_5,
    /// 185.2 km circular, i = 51.6°, Ω = −104° (five constraints).
    I51_6Raan104,
}

impl X33Mission {
    /// Target inclination, rad.
    pub fn inclination_rad(self) -> f64 {
        match self {
            Self::I28_5 => 28.5_f64.to_radians(),
            _ => 51.6_f64.to_radians(),
        }
    }
}

/// The launch geometry: plumbline Earth rotation ω_E (rad/s) and north pole 1_N, for a launch
/// from LC-39B on the ascending branch towards `inclination_rad` (ECI X through Greenwich at
/// lift-off, §3.1).
pub fn launch_geometry(inclination_rad: f64) -> Result<(Vector3<f64>, Vector3<f64>), EndoError> {
    let site = lc39b()?;
    let t_ep = site.t_ep(azimuth(&site, inclination_rad)?);
    Ok((earth_rotation_in(&t_ep), north_pole_in(&t_ep)))
}

/// The X-33 model for `mission` with launch mass `launch_mass_kg` at t = 0, the two §6.2
/// limits (each optional) and a wind field.
pub fn x33_model(
    mission: X33Mission,
    launch_mass_kg: f64,
    q_alpha_limit_pa_rad: Option<f64>,
    accel_limit_m_s2: Option<f64>,
    wind: Arc<dyn WindField>,
) -> Result<EndoModel, EndoError> {
    let (omega, _) = launch_geometry(mission.inclination_rad())?;
    EndoModel::new(ModelParams {
        scales: Scales::earth(),
        atmosphere: Arc::new(Us76::new()),
        wind,
        earth_rotation_rad_s: omega,
        surface_radius_m: lc39b()?.radius_m(),
        phases: vec![PhaseParams {
            engine: x33_engine()?,
            engine_count: ENGINE_COUNT,
            solids: Vec::new(),
            aero: x33_aero()?,
            initial_mass_kg: launch_mass_kg,
            burn_time_s: None,
            throttle: 1.0,
            acceleration_limit_m_s2: accel_limit_m_s2,
        }],
        start_time_s: 0.0,
        q_alpha_limit_pa_rad,
    })
}

/// The §6.2 model of `mission`: fixture launch mass, both limits, no wind.
pub fn x33_surrogate(mission: X33Mission) -> Result<EndoModel, EndoError> {
    x33_model(
        mission,
        LAUNCH_MASS_KG,
        Some(Q_ALPHA_LIMIT_PA_RAD),
        Some(ACCEL_LIMIT_M_S2),
        Arc::new(Calm),
    )
}

/// The state after the 5 s vertical rise from the LC-39B pad, flown with `model`'s own
/// dynamics ([`vertical_rise`]).
pub fn x33_initial_state(model: &EndoModel) -> Result<InitialState, EndoError> {
    let pad = Vector3::new(lc39b()?.radius_m(), 0.0, 0.0);
    vertical_rise(model, pad, 0.0, VERTICAL_RISE_S, RISE_STEP_S)
}

/// Target radius r* (R₀ units).
pub fn r_star() -> f64 {
    let sc = Scales::earth();
    (sc.length_m() + TARGET_ALT_M) / sc.length_m()
}

/// Target energy J* = 1/r* − V*²/2 of the circular orbit (nd, §6.1).
pub fn target_energy_nd() -> f64 {
    crate::final_time::target_energy_nd(r_star(), 1.0 / r_star().sqrt())
}

/// The unit normal of the third mission's target plane (i = 51.6°, Ω = −104°) in the launch
/// plumbline frame.
///
/// # Errors
/// From the launch geometry (not for the example's site).
pub fn raan104_plane_normal() -> Result<Vector3<f64>, EndoError> {
    let i = X33Mission::I51_6Raan104.inclination_rad();
    let site = lc39b()?;
    let t_ep = site.t_ep(azimuth(&site, i)?);
    Ok(t_ep.apply(&orbit_normal_eci(i, (-104.0_f64).to_radians())))
}

/// The terminal conditions of `mission` (§6.1 four or five constraints).
pub fn x33_terminal(
    mission: X33Mission,
) -> Result<Box<dyn ascent_modes::TerminalConditions + Send + Sync>, EndoError> {
    let i = mission.inclination_rad();
    let (_, north) = launch_geometry(i)?;
    Ok(match mission {
        X33Mission::I51_6 | X33Mission::I28_5 => {
            Box::new(FourConstraint::new(r_star(), i, 0.0, north)?)
        }
        X33Mission::I51_6Raan104 => {
            Box::new(FiveConstraint::new(r_star(), raan104_plane_normal()?)?)
        }
    })
}

/// The ready problem of `mission`: its model ([`x33_surrogate`]), terminal conditions
/// ([`x33_terminal`]) and the state after the 5 s vertical rise ([`x33_initial_state`]).
///
/// # Errors
/// As those functions.
#[allow(clippy::type_complexity)]
pub fn x33_problem(
    mission: X33Mission,
) -> Result<
    (EndoModel, Box<dyn ascent_modes::TerminalConditions + Send + Sync>, InitialState),
    EndoError,
> {
    let model = x33_surrogate(mission)?;
    let tc = x33_terminal(mission)?;
    let init = x33_initial_state(&model)?;
    Ok((model, tc, init))
}

/// The §5.4 cold-start guess: final state on the target circle `downrange_rad` down the
/// plumbline Z (azimuth) axis, p_V(t_f) = V_f*, p_r = `p_r_up` along the final up direction
/// (a linear-tangent primer). (0.15, 2.0) converges for the three §6.2 missions.
pub fn vacuum_guess(downrange_rad: f64, p_r_up: f64) -> VacuumGuess {
    circular_guess(r_star(), 1.0 / r_star().sqrt(), downrange_rad, p_r_up)
}

/// The same guess for any target radius `r_star` (R₀) and speed `v_star` (√(R₀g₀)) in a
/// plumbline frame whose Z axis is the launch azimuth.
pub fn circular_guess(r_star: f64, v_star: f64, downrange_rad: f64, p_r_up: f64) -> VacuumGuess {
    let sc = Scales::earth();
    let (rs, vs) = (r_star, v_star);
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

/// The default cold-start guess of [`vacuum_guess`].
pub const COLD_GUESS: (f64, f64) = (0.15, 2.0);
/// A first guess of t_f for the secant search, mission s.
pub const T_F_GUESS_S: f64 = 330.0;

/// The cold-start optimum of `model` from `initial` to `terminal` (the §6.2 target energy):
/// the [`COLD_GUESS`] vacuum guess, continuation and the final-time search of `opts` from
/// [`T_F_GUESS_S`] (the reference solution of the benches, examples and tests).
///
/// # Errors
/// The solver's error.
pub fn x33_cold_solution<TC: ascent_modes::TerminalConditions + ?Sized>(
    model: &EndoModel,
    initial: &InitialState,
    terminal: &TC,
    opts: &crate::final_time::FinalTimeOptions,
) -> Result<crate::solution::Solution, EndoError> {
    let guess = vacuum_guess(COLD_GUESS.0, COLD_GUESS.1);
    crate::final_time::solve_free_final_time(
        model,
        initial,
        terminal,
        target_energy_nd(),
        T_F_GUESS_S,
        crate::final_time::Start::Cold(&guess),
        opts,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The typed-in constants build (no panic path is reachable) and the rise climbs.
    #[test]
    fn example_model_builds_and_rises() {
        for m in [X33Mission::I51_6, X33Mission::I28_5, X33Mission::I51_6Raan104] {
            let model = x33_surrogate(m).unwrap();
            let s = x33_initial_state(&model).unwrap();
            let h = s.position_m.norm() - lc39b().unwrap().radius_m();
            assert!(h > 20.0 && h < 60.0, "rise height {h} m");
            x33_terminal(m).unwrap();
        }
    }
}

/// The converged fixed-t_f solution on a uniform mesh of `n_intervals` intervals over `base`'s
/// [t₀, t_f] (a warm fixed-t_f solve from `base` re-meshed), with what an [`FdSystem`] of it
/// borrows: for the benches and examples that time one Newton iteration at a given M.
///
/// [`FdSystem`]: crate::transcription::FdSystem
#[derive(Debug)]
pub struct ConvergedMesh {
    /// The mesh ([`crate::transcription::Mesh::new`]).
    pub mesh: crate::transcription::Mesh,
    /// The converged unknowns Y on it.
    pub y: Vec<f64>,
    /// The solution.
    pub solution: crate::solution::Solution,
    x0: [f64; 6],
    hints: crate::transcription::AlphaHints,
}

impl ConvergedMesh {
    /// Solves (module doc of the type) from `base` with `initial` and `terminal`.
    ///
    /// # Errors
    /// The re-mesh's or the warm solve's [`EndoError`].
    pub fn new<TC: ascent_modes::TerminalConditions + ?Sized>(
        model: &EndoModel,
        initial: &InitialState,
        terminal: &TC,
        base: &crate::solution::Solution,
        n_intervals: usize,
    ) -> Result<Self, EndoError> {
        let tf = base.final_time_s();
        let (mesh, y0) = base.remesh(model, initial.time_s, tf, n_intervals)?;
        let opts = crate::newton::NewtonOptions::auto();
        let solution = crate::continuation::solve_warm(model, initial, terminal, mesh, y0, &opts)?;
        let mesh = crate::transcription::Mesh::new(model, initial.time_s, tf, n_intervals)?;
        let hints = crate::transcription::AlphaHints::new(mesh.n_intervals());
        let y = solution.unknowns_nd().to_vec();
        Ok(Self { mesh, y, solution, x0: initial.nd(model), hints })
    }

    /// The fixed-t_f system at this mesh, with α hints.
    pub fn system<'a, TC: ascent_modes::TerminalConditions + ?Sized>(
        &'a self,
        model: &'a EndoModel,
        terminal: &'a TC,
    ) -> crate::transcription::FdSystem<'a, TC> {
        crate::transcription::FdSystem {
            model,
            mesh: &self.mesh,
            x0: self.x0,
            terminal,
            alpha_hints: Some(&self.hints),
        }
    }
}
