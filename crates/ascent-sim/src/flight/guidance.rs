//! The seams of the closed loop: the [`Guidance`] trait the exo/endo guidance plugs into, what it
//! sees ([`NavState`], perfect navigation, and [`VehicleStatus`], the discrete flight state), and
//! the optional [`ActuatorModel`] hook between the commanded and the flown body axis.

use super::events::FlightEvent;
use super::time::SimTime;
use ascent_link::command::{Command, GuidanceFailure};
use nalgebra::Vector3;

/// Navigation state handed to the guidance: the true simulated state (perfect navigation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavState {
    /// Time, s since lift-off.
    pub t_s: f64,
    /// The same instant in ticks.
    pub time: SimTime,
    /// ECI position (frame frozen at lift-off), m.
    pub r_eci_m: Vector3<f64>,
    /// ECI inertial velocity, m/s.
    pub v_eci_m_s: Vector3<f64>,
    /// Vehicle mass, kg.
    pub mass_kg: f64,
}

/// Where the vehicle is in its staging sequence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FlightPhase {
    /// The current stage's core is burning.
    Burning,
    /// The core is shut down (burnout or cut-off); the spent stage stays attached until its timed
    /// staging.
    BurnedOut {
        /// Staging instant, s since lift-off.
        staging_at_s: f64,
    },
    /// Between the staging of stage `next_stage − 1` and the ignition of `next_stage`.
    Coasting {
        /// Stage that ignites at the end of the coast.
        next_stage: usize,
        /// Earliest ignition, s since lift-off.
        earliest_ignition_s: f64,
        /// Latest ignition, s since lift-off (`None`: unbounded).
        latest_ignition_s: Option<f64>,
        /// Whether the guidance chooses the ignition instant ([`ascent_models::vehicle::Coast::Free`]).
        guidance_chooses: bool,
    },
    /// The flight has ended (insertion, burnout of the last stage, impact, time limit).
    Finished,
}

/// One strap-on booster group of the current stage.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoosterStatus {
    /// Still attached.
    pub attached: bool,
    /// Burning now.
    pub burning: bool,
    /// Propellant left per booster, kg.
    pub propellant_per_booster_kg: f64,
}

/// The discrete flight state the guidance may use (kept outside the ODE vector; it changes only at
/// detected event instants).
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleStatus {
    /// Index of the current stage (after staging, the next one even before its ignition).
    pub stage_index: usize,
    /// Number of stages of the vehicle.
    pub stage_count: usize,
    /// Phase in the staging sequence.
    pub phase: FlightPhase,
    /// Ignition instant of the current stage's core, s since lift-off (`None` before ignition).
    pub stage_ignition_s: Option<f64>,
    /// Core propellant left in the current stage, kg (negative if an unenforced load is
    /// overdrawn, exo V&V).
    pub core_propellant_kg: f64,
    /// Whether the core engines are on.
    pub engine_on: bool,
    /// Throttle η the core liquid engines fly (after clamping), or the last commanded value.
    pub throttle: f64,
    /// Strap-on booster groups of the current stage.
    pub boosters: Vec<BoosterStatus>,
    /// Loaded mass of the stages above the current one plus payload, kg.
    pub mass_above_stage_kg: f64,
    /// Whether the current stage is the last one (its cut-off is orbit insertion).
    pub is_last_stage: bool,
}

/// A closed-loop guidance, called at every guidance cycle (1 Hz by default, report §6.3/§11).
pub trait Guidance {
    /// Called at each guidance cycle with the navigation state (perfect navigation) and the
    /// vehicle's discrete state, **after** the discrete events of that instant (a staging that
    /// coincides with a cycle boundary is already done). Returns a command valid until the next
    /// cycle, or an error: the simulator then keeps flying on the previous command and counts the
    /// failure.
    fn update(
        &mut self,
        t_s: f64,
        nav: &NavState,
        vehicle: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure>;

    /// Told about every discrete event as it happens (staging, burnout, ignition, …), between
    /// cycles. Default: ignore.
    fn on_event(&mut self, _event: &FlightEvent) {}
}

/// Actuator/TVC hook between the commanded thrust direction and the flown body axis.
///
/// `body_axis` is called at every RK4 stage and must be a pure function of its inputs and the
/// hook's state; `advance` is called once after each accepted integration step to update any
/// internal actuator state (so an actuator lag is a zero-order-hold model at the integration rate).
pub trait ActuatorModel {
    /// The body axis 1_b actually flown at `t_s` given the commanded unit direction (ECI). Return
    /// any nonzero vector; it is normalised.
    fn body_axis(&self, t_s: f64, commanded_u_eci: &Vector3<f64>) -> Vector3<f64>;

    /// Update internal state after a step ending at `t_s`. Default: nothing.
    fn advance(&mut self, _t_s: f64, _commanded_u_eci: &Vector3<f64>, _nav: &NavState) {}
}

/// The default actuator: the body axis is the commanded direction (no actuator dynamics, §6.3).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct IdealActuator;

impl ActuatorModel for IdealActuator {
    fn body_axis(&self, _t_s: f64, commanded_u_eci: &Vector3<f64>) -> Vector3<f64> {
        *commanded_u_eci
    }
}
