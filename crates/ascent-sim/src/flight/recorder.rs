//! The recorded trajectory: plain [`TrajectorySample`]s at a fixed rate and at every event, with
//! the quantities of the report's closed-loop figures (§6.3 Figs. 10–13, §11 Figs. 16–17, §12):
//! state, geodetic altitude, mass, thrust direction in ECI and in the plumbline frame, pitch/yaw/
//! roll w.r.t. the plumbline frame (§3.5 eqs. (4)–(8)), yaw/pitch/roll w.r.t. NED, α, q, qα,
//! Mach, axial acceleration, throttle and stage. File writers live in the CLI; [`Trajectory::
//! to_csv_rows`] gives the numbers as rows.
//!
//! # The recorded body frame
//! The simulator flies the zero-sideslip frame of §4.3 with the heads-up sign reference of
//! eq. (4) (`super::dynamics`). A sample reports it in the roll convention of its
//! [`LaunchFrames::body_frame`] ([`RollConvention::orient`]): heads-down rolls 1_y and 1_z by
//! 180° about 1_b and flips the sign of α (and of q·α), so both roll angles read 180° from the
//! heads-up ones and α > 0 keeps meaning "the relative wind on the +1_z side". The flight is
//! 3-DOF (point mass): the roll only changes the reported attitude, never the forces (they
//! depend on 1_b, |α| and sgn(α)·1_n) nor the trajectory. Without launch frames the sample is
//! heads-up.

use super::dynamics::PointEval;
use super::options::LaunchFrames;
use ascent_frames::euler::BodyAxes;
use ascent_frames::{Eci, PitchYawRoll, RollConvention, YawPitchRoll, ZeroSideslipFrame};
use nalgebra::Vector3;

/// One recorded instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrajectorySample {
    /// Time, s since lift-off.
    pub t_s: f64,
    /// Stage index (the next stage during a coast).
    pub stage_index: usize,
    /// Whether the sample was taken at a discrete event (after it).
    pub at_event: bool,
    /// ECI position, m.
    pub r_eci_m: Vector3<f64>,
    /// ECI inertial velocity, m/s.
    pub v_eci_m_s: Vector3<f64>,
    /// Height above the WGS-84 ellipsoid, m.
    pub geodetic_alt_m: f64,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Delivered thrust, N.
    pub thrust_newton: f64,
    /// Core throttle η (effective, after clamping), 0 with the engines off.
    pub throttle: f64,
    /// Whether the core engines are on.
    pub engine_on: bool,
    /// Flown thrust direction / body axis 1_b in ECI.
    pub u_eci: Vector3<f64>,
    /// 1_b in the plumbline frame (`None` without [`LaunchFrames`]).
    pub u_plumbline: Option<Vector3<f64>>,
    /// Pitch–yaw–roll (2-3-1) of the body in the plumbline frame, §3.5 eq. (8).
    pub pitch_yaw_roll: Option<PitchYawRoll>,
    /// Yaw–pitch–roll (3-2-1) of the body relative to the launch-site NED frame.
    pub yaw_pitch_roll_ned: Option<YawPitchRoll>,
    /// Signed angle of attack α of the zero-sideslip frame in the recorded roll convention
    /// (heads-up: the sign reference of §4.3 eq. (4); heads-down: the opposite sign), rad.
    pub alpha_rad: f64,
    /// Dynamic pressure q = ½ρV_r², Pa (0 in vacuum).
    pub q_pa: f64,
    /// q·α with the recorded α, Pa·rad (the §6.3 eq. (19) load indicator).
    pub q_alpha_pa_rad: f64,
    /// Mach number (0 in vacuum).
    pub mach: f64,
    /// Earth-relative airspeed |V_r|, m/s.
    pub airspeed_m_s: f64,
    /// Sensed axial acceleration (T − A)/m along 1_b, m/s² (§6.3 Fig. 11).
    pub axial_accel_m_s2: f64,
}

/// Column names of [`Trajectory::to_csv_rows`], SI units in the names.
pub const CSV_COLUMNS: [&str; 33] = [
    "t_s",
    "stage",
    "at_event",
    "x_eci_m",
    "y_eci_m",
    "z_eci_m",
    "vx_eci_m_s",
    "vy_eci_m_s",
    "vz_eci_m_s",
    "geodetic_alt_m",
    "mass_kg",
    "thrust_newton",
    "throttle",
    "engine_on",
    "ux_eci",
    "uy_eci",
    "uz_eci",
    "ux_p",
    "uy_p",
    "uz_p",
    "pitch_p_rad",
    "yaw_p_rad",
    "roll_p_rad",
    "yaw_ned_rad",
    "pitch_ned_rad",
    "roll_ned_rad",
    "alpha_rad",
    "q_pa",
    "q_alpha_pa_rad",
    "mach",
    "airspeed_m_s",
    "axial_accel_m_s2",
    "speed_m_s",
];

/// The recorded samples, in time order.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Trajectory {
    /// Samples.
    pub samples: Vec<TrajectorySample>,
}

impl Trajectory {
    /// One row of numbers per sample, columns as [`CSV_COLUMNS`] (booleans as 0/1, missing
    /// frames as NaN).
    pub fn to_csv_rows(&self) -> Vec<[f64; 33]> {
        let nan3 = Vector3::repeat(f64::NAN);
        self.samples
            .iter()
            .map(|s| {
                let up = s.u_plumbline.unwrap_or(nan3);
                let pyr = s
                    .pitch_yaw_roll
                    .map_or([f64::NAN; 3], |a| [a.pitch_rad, a.yaw_rad, a.roll_rad]);
                let ypr = s
                    .yaw_pitch_roll_ned
                    .map_or([f64::NAN; 3], |a| [a.yaw_rad, a.pitch_rad, a.roll_rad]);
                [
                    s.t_s,
                    s.stage_index as f64,
                    f64::from(u8::from(s.at_event)),
                    s.r_eci_m.x,
                    s.r_eci_m.y,
                    s.r_eci_m.z,
                    s.v_eci_m_s.x,
                    s.v_eci_m_s.y,
                    s.v_eci_m_s.z,
                    s.geodetic_alt_m,
                    s.mass_kg,
                    s.thrust_newton,
                    s.throttle,
                    f64::from(u8::from(s.engine_on)),
                    s.u_eci.x,
                    s.u_eci.y,
                    s.u_eci.z,
                    up.x,
                    up.y,
                    up.z,
                    pyr[0],
                    pyr[1],
                    pyr[2],
                    ypr[0],
                    ypr[1],
                    ypr[2],
                    s.alpha_rad,
                    s.q_pa,
                    s.q_alpha_pa_rad,
                    s.mach,
                    s.airspeed_m_s,
                    s.axial_accel_m_s2,
                    s.v_eci_m_s.norm(),
                ]
            })
            .collect()
    }

    /// The sample with the largest dynamic pressure (`None` if empty).
    pub fn max_q(&self) -> Option<&TrajectorySample> {
        self.samples.iter().max_by(|a, b| a.q_pa.total_cmp(&b.q_pa))
    }
}

/// Builds a sample from an evaluation (with `full = true`) and the discrete state.
pub(crate) fn sample(
    t_s: f64,
    r: &Vector3<f64>,
    v: &Vector3<f64>,
    e: &PointEval,
    geodetic_alt_m: f64,
    stage_index: usize,
    engine_on: bool,
    throttle: f64,
    at_event: bool,
    frames: Option<&LaunchFrames>,
) -> TrajectorySample {
    let convention = frames.map_or(RollConvention::HeadsUp, |f| f.body_frame);
    let flown = ZeroSideslipFrame {
        alpha_rad: e.alpha_rad,
        axes: BodyAxes { x_b: e.u_b, y_b: e.y_b, z_b: e.u_b.cross(&e.y_b) },
    };
    let reported = convention.orient(flown);
    let dcm_eci_body = reported.axes.to_dcm::<Eci>();
    let (u_plumbline, pitch_yaw_roll, yaw_pitch_roll_ned) = match frames {
        Some(f) => {
            let dcm_p_body = f.dcm_p_eci() * dcm_eci_body;
            (
                Some(f.dcm_p_eci().apply(&e.u_b)),
                Some(PitchYawRoll::from_t_bp(&dcm_p_body)),
                Some(YawPitchRoll::from_body_axes_eci(&f.dcm_ned_eci(), &reported.axes)),
            )
        }
        None => (None, None, None),
    };
    TrajectorySample {
        t_s,
        stage_index,
        at_event,
        r_eci_m: *r,
        v_eci_m_s: *v,
        geodetic_alt_m,
        mass_kg: e.mass_kg,
        thrust_newton: e.thrust_newton,
        throttle: if engine_on { throttle } else { 0.0 },
        engine_on,
        u_eci: e.u_b,
        u_plumbline,
        pitch_yaw_roll,
        yaw_pitch_roll_ned,
        alpha_rad: reported.alpha_rad,
        q_pa: e.q_pa,
        q_alpha_pa_rad: e.q_pa * reported.alpha_rad,
        mach: e.mach,
        airspeed_m_s: e.v_rel_m_s.norm(),
        axial_accel_m_s2: (e.thrust_newton - e.axial_newton) / e.mass_kg,
    }
}
