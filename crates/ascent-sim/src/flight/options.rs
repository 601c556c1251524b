//! Inputs of one flight besides the vehicle and the guidance: the [`Environment`] (gravity,
//! optional atmosphere, winds and aero dispersion), the [`InitialState`], the integration and
//! recording [`SimOptions`], and the [`LaunchFrames`] the recorder uses for Euler angles.

use super::outcome::FlightError;
use super::time::SimTime;
use ascent_frames::{Dcm, Earth, Eci, LaunchSite, Ned, Plumbline, RollConvention};
use ascent_link::command::Command;
use ascent_models::ModelError;
use ascent_models::aero::AeroDispersion;
use ascent_models::atmosphere::Atmosphere;
use ascent_models::gravity::{GravityModel, InverseSquare, J2Gravity};
use ascent_models::vehicle::Vehicle;
use ascent_models::wind::WindProfile;
use nalgebra::Vector3;
use std::fmt;

/// Which altitude the atmosphere and wind models are evaluated at.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AltitudeModel {
    /// Height above the environment Earth's ellipsoid (ECI → ECEF with the Earth rotation since
    /// lift-off, then geodetic). The default.
    Geodetic,
    /// Spherical altitude |r| − R (the report's spherical Earth, §4.4).
    Spherical {
        /// Reference radius R, m.
        radius_m: f64,
    },
}

/// The environment of one flight. Gravity is always on; the atmosphere (and with it the
/// aerodynamics and the nozzle back-pressure loss) and the winds are optional, and cost nothing
/// when absent.
pub struct Environment {
    /// The central body: its rotation (V_r, the pad) and ellipsoid (geodetic altitude). The
    /// gravity field is set separately ([`Environment::on`] builds both from one `Earth`).
    pub earth: Earth,
    /// Gravity field (inverse-square by default; J2 optional).
    pub gravity: GravityModel,
    /// Atmosphere (`None`: vacuum — no aerodynamic forces, no back-pressure loss).
    pub atmosphere: Option<Box<dyn Atmosphere>>,
    /// Wind the vehicle flies through (the *actual* profile of a [`ascent_models::wind::WindPair`];
    /// `None`: calm). Ignored without an atmosphere.
    pub wind: Option<WindProfile>,
    /// Multiplicative C_A/C_N dispersion unknown to the guidance (`None`: nominal).
    pub aero_dispersion: Option<AeroDispersion>,
    /// Altitude used for the atmosphere and the wind.
    pub altitude: AltitudeModel,
}

impl fmt::Debug for Environment {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Environment")
            .field("earth", &self.earth)
            .field("gravity", &self.gravity)
            .field("atmosphere", &self.atmosphere.as_ref().map(|_| "dyn Atmosphere"))
            .field("wind", &self.wind.as_ref().map(|w| w.alt_m().len()))
            .field("aero_dispersion", &self.aero_dispersion)
            .field("altitude", &self.altitude)
            .finish()
    }
}

impl Environment {
    /// Vacuum about WGS-84 with the central inverse-square field of its μ (the §11 exo closed
    /// loop).
    pub fn vacuum() -> Self {
        Self {
            earth: Earth::WGS84,
            gravity: GravityModel::InverseSquare(InverseSquare::earth()),
            atmosphere: None,
            wind: None,
            aero_dispersion: None,
            altitude: AltitudeModel::Geodetic,
        }
    }

    /// Vacuum about `earth`: its central field, or with `j2` its J2 field (pole along ECI Z).
    ///
    /// # Errors
    /// [`ModelError`] for an `earth` whose constants no gravity model accepts (a validated
    /// [`Earth`] never is one).
    pub fn on(earth: &Earth, j2: bool) -> Result<Self, ModelError> {
        let gravity = if j2 {
            GravityModel::J2(J2Gravity::of(earth, Vector3::z())?)
        } else {
            GravityModel::InverseSquare(InverseSquare::new(earth.mu_m3_s2)?)
        };
        Ok(Self { earth: *earth, gravity, ..Self::vacuum() })
    }

    /// Inverse-square gravity and the given atmosphere, calm, nominal aero, geodetic altitude.
    pub fn with_atmosphere(atmosphere: Box<dyn Atmosphere>) -> Self {
        Self { atmosphere: Some(atmosphere), ..Self::vacuum() }
    }

    /// The gravitational parameter of the gravity model, m³/s² (for orbital elements).
    pub fn mu_m3_s2(&self) -> f64 {
        match &self.gravity {
            GravityModel::InverseSquare(g) => g.mu_m3_s2(),
            GravityModel::J2(g) => g.mu_m3_s2(),
            GravityModel::Linear(g) => g.mu_m3_s2(),
        }
    }
}

/// The launch site and azimuth that define the plumbline frame (§3.2, eq. (3)) and the NED frame
/// (§3.3) used for the recorded Euler angles, and the roll convention of the recorded body
/// frame (§4.3 eq. (4)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LaunchFrames {
    /// Launch site (ECI frozen at lift-off through its meridian's Greenwich reference, §3.1).
    pub site: LaunchSite,
    /// Launch azimuth, rad from north towards east.
    pub azimuth_rad: f64,
    /// Heads-up or heads-down body frame of the recorded attitude (roll angles, sign of α).
    /// The simulator is 3-DOF: the convention changes what is reported, never the trajectory.
    pub body_frame: RollConvention,
}

impl LaunchFrames {
    /// T_EP: ECI → plumbline (§3.2 eq. (3)).
    pub fn dcm_p_eci(&self) -> Dcm<Plumbline, Eci> {
        self.site.t_ep(self.azimuth_rad)
    }

    /// ECI → launch-site NED (inertial, fixed at lift-off).
    pub fn dcm_ned_eci(&self) -> Dcm<Ned, Eci> {
        self.site.dcm_ned_eci()
    }
}

/// The state at the start of the simulation. The stage `stage_index` ignites at `time` with its
/// full load; the mass is the vehicle's ignition mass of that stage (for an exo run started
/// mid-ascent, describe the remaining burn of the current stage as its load).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InitialState {
    /// Start instant, since lift-off (sets the Earth rotation angle for ECEF conversions).
    pub time: SimTime,
    /// ECI position, m.
    pub r_eci_m: Vector3<f64>,
    /// ECI inertial velocity, m/s.
    pub v_eci_m_s: Vector3<f64>,
    /// Stage that ignites at the start.
    pub stage_index: usize,
}

impl InitialState {
    /// At rest on the launch site at lift-off (inertial velocity ω_E × r), first stage.
    pub fn on_pad(site: &LaunchSite) -> Self {
        Self {
            time: SimTime::ZERO,
            r_eci_m: site.position_eci_m(0.0),
            v_eci_m_s: site.velocity_eci_m_s(0.0),
            stage_index: 0,
        }
    }
}

/// Integration, guidance and recording rates, and the stopping rules.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimOptions {
    /// Nominal RK4 step (steps are also split at every event).
    /// ```text
    /// > 0 (10 ms = 100 Hz, §11)
    /// ```
    pub step: SimTime,
    /// Guidance cycle period, counted from the start instant.
    /// ```text
    /// > 0 (1 s, §6.3 and §11)
    /// ```
    pub guidance_period: SimTime,
    /// Trajectory sample period counted from the start (`None`: samples at events only).
    /// ```text
    /// > 0 if given
    /// ```
    pub sample_period: Option<SimTime>,
    /// Latest simulated instant (since lift-off).
    /// ```text
    /// > initial time
    /// ```
    pub time_limit: SimTime,
    /// Ground impact when the altitude falls below this, m.
    /// ```text
    /// finite
    /// ```
    pub impact_altitude_m: f64,
    /// End the flight (outcome `GuidanceLost`) after more than this many consecutive failed
    /// cycles (`None`: never).
    pub max_consecutive_failures: Option<u32>,
    /// Below this Earth-relative airspeed, m/s, the aerodynamic forces are zero and α = 0 (on the
    /// pad V_r = 0 and α is undefined).
    /// ```text
    /// finite, >= 0
    /// ```
    pub min_airspeed_m_s: f64,
    /// Stop the flight (outcome `WallClockLimit`) once it has taken this much wall-clock time,
    /// checked at every guidance cycle (`None`: never). A safety bound on the work of one run for
    /// hostile or mistaken inputs, not part of the physics: a flight that reaches it has no
    /// result, so no result ever depends on the machine's speed.
    /// ```text
    /// finite, > 0 if given
    /// ```
    pub wall_limit_s: Option<f64>,
    /// Hold the vehicle down on the pad until its thrust exceeds its weight (the stack rides
    /// the Earth's rotation while propellant burns), then release it: the lift-off of a solid
    /// motor whose thrust starts at 0 N at ignition (report-notes.md, "Lift-off of a solid
    /// motor"). Checked at the start of every integration step; a vehicle with thrust above
    /// weight at ignition is released at once. Time (and the vertical rise) counts from
    /// ignition.
    pub hold_down: bool,
}

impl SimOptions {
    /// 100 Hz RK4, 1 Hz guidance, 1 s samples, 3600 s limit, impact below 0 m, failures never end
    /// the flight, aero below 0.1 m/s airspeed off (report §6.3, §11).
    pub fn standard() -> Self {
        Self {
            step: SimTime::from_millis(10),
            guidance_period: SimTime::from_secs(1),
            sample_period: Some(SimTime::from_secs(1)),
            time_limit: SimTime::from_secs(3600),
            impact_altitude_m: 0.0,
            max_consecutive_failures: None,
            min_airspeed_m_s: 0.1,
            wall_limit_s: None,
            hold_down: false,
        }
    }

    /// Checks the ranges stated on the fields.
    pub fn validate(&self) -> Result<(), FlightError> {
        let bad = |quantity: &'static str, value: f64, allowed: &'static str| {
            Err(FlightError::InvalidOption { quantity, value, allowed })
        };
        if self.step == SimTime::ZERO {
            return bad("step (s)", 0.0, "> 0");
        }
        if self.guidance_period == SimTime::ZERO {
            return bad("guidance period (s)", 0.0, "> 0");
        }
        if self.sample_period == Some(SimTime::ZERO) {
            return bad("sample period (s)", 0.0, "> 0 if given");
        }
        if !self.impact_altitude_m.is_finite() {
            return bad("impact altitude (m)", self.impact_altitude_m, "finite");
        }
        if !self.min_airspeed_m_s.is_finite() || self.min_airspeed_m_s < 0.0 {
            return bad("minimum airspeed (m/s)", self.min_airspeed_m_s, "finite, >= 0");
        }
        Ok(())
    }
}

/// Everything that defines one flight except the guidance and the actuator hook.
#[derive(Debug, Clone, Copy)]
pub struct FlightSpec<'a> {
    /// The (possibly dispersed) vehicle actually flown.
    pub vehicle: &'a Vehicle,
    /// The environment actually flown through.
    pub environment: &'a Environment,
    /// Start state.
    pub initial: InitialState,
    /// Rates and limits.
    pub options: SimOptions,
    /// Frames for the recorded Euler angles (`None`: angles not recorded).
    pub frames: Option<LaunchFrames>,
    /// Command flown if the very first guidance cycle fails (`None`: that failure is an error).
    pub initial_command: Option<&'a Command>,
}
