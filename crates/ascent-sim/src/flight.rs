//! # Closed-loop 3-DOF flight simulation (report §6.3, §11, §12)
//!
//! ## Executive summary
//! This module flies one vehicle from an initial state to orbit insertion (or burnout, impact,
//! time limit) under a closed-loop [`Guidance`]: point-mass dynamics in the ECI frame frozen at
//! lift-off, inverse-square (or J2) gravity, thrust with the nozzle back-pressure loss, optional
//! atmosphere with axial/normal aerodynamic forces in the zero-sideslip frame, optional winds,
//! multi-stage vehicles with strap-on boosters, solid-motor thrust curves, timed jettisons,
//! staging and coasts. The guidance is called once per cycle (1 Hz by default); the command it
//! returns (a thrust-direction law over the cycle, throttle, engine on/off, scheduled cut-off or
//! ignition) is flown until the next cycle — "the first point of the guidance solution", §6.3.
//! A cycle that fails keeps the last good command and is counted.
//!
//! It owns the simulation time ([`SimTime`]), the guidance seam ([`Guidance`], [`NavState`],
//! [`VehicleStatus`]; the commands it flies — [`Command`], [`DirectionLaw`], [`ThrottleLaw`],
//! [`AirRelativeAttitude`] — are the guidance library's, `ascent_link`, re-exported here, and
//! the simulator names no solver crate), the actuator hook ([`ActuatorModel`]),
//! the event model ([`FlightEvent`]), the termination ([`FlightOutcome`], [`FlightResult`]), the
//! trajectory recorder ([`Trajectory`]) and two simple open-loop guidances ([`open_loop`]).
//! File formats (RON/CSV/SVG), Monte Carlo and the CLI are elsewhere in `ascent-sim`.
//!
//! ## Assumptions and limitations
//! - **Point mass**, 3 DOF; the body axis 1_b is the thrust direction (no misalignment) and, with
//!   the default [`IdealActuator`], exactly the commanded direction: no actuator or attitude
//!   dynamics (§6.3: "No delays or actuator dynamics were simulated") unless an
//!   [`ActuatorModel`] is given.
//! - **Perfect navigation**: the guidance sees the true state.
//! - **ECI frozen at lift-off** (`ascent_frames`, §3.1); Earth rotation enters through the
//!   Earth-relative velocity V_r = V − ω_E × r − V_w (§4.4 eq. (14)) and the ECEF conversion for
//!   the geodetic altitude.
//! - **Zero sideslip** (§4.3): the vehicle is rolled so that V_r lies in its plane of symmetry;
//!   the aero coefficients are evaluated at the total angle of attack.
//! - **Winds** are horizontal, altitude-only profiles (the *actual* profile of a wind pair; the
//!   guidance is told its own).
//! - **Throttle** is held over a guidance cycle, unless the command carries a [`ThrottleLaw`]
//!   (acceleration limit and q ≤ q_max feedback, §4.7), which the simulator evaluates at the
//!   start of every integration step and holds over the step; each stage's core ignites once
//!   and shuts down once (no restarts), so coast/burn never chatters. Strap-on boosters fly
//!   their nominal throttle.
//! - **Attitude** is the commanded direction law of time, unless the command carries an
//!   [`AirRelativeAttitude`]: then the simulator flies the planned angle of attack about the
//!   vehicle's air-relative velocity with a q·α load-relief limiter, a state feedback evaluated
//!   at every derivative evaluation (perfect air data).
//!
//! ## Event model
//! The discrete state (stage, core on/off, propellant levels, boosters, jettisons, throttle) is
//! kept outside the ODE vector and changes only at event instants, which are exact integer ticks:
//! - *scheduled* events — guidance cycle boundaries, commanded cut-off and ignition times, timed
//!   staging, booster drops and burnouts, jettisons, ends of thrust curves, fixed coast ends,
//!   samples, the time limit — end the integration step exactly at their tick;
//! - *located* events — core propellant depletion (the level is an exact monotone function of
//!   time over a step, bisected to the first tick at or below the floor: error < 1 ns) and ground
//!   impact (bisection on re-integrated partial steps, to the tick).
//!
//! See [`simulator`] for the order of things at one instant. Mass flows depend on time and the
//! discrete state only, so the mass is an exact quadrature of the propulsion models' own integrals
//! and the ODE state is (r, V); the vehicle state reported everywhere includes the mass.
//!
//! ## Integration accuracy
//! Classical RK4 at a fixed step (10 ms by default), steps split at events so that no derivative
//! discontinuity falls inside a step. Measured in the tests: over one 300 × 600 km orbit
//! (5 600 s) at 100 Hz the relative drift of energy is 1.8e-14 and of angular momentum 2.8e-14
//! (round-off level; the position after one period is 4 µm from the start); a vacuum burn
//! matches the rocket equation to better than 1e-9 relative; located events are exact to the
//! tick (1 ns) up to the f64 rounding of the root.
//!
//! ## User guide
//! ```text
//! let env = Environment::with_atmosphere(Box::new(Us76::new()));
//! let spec = FlightSpec { vehicle: &vehicle, environment: &env,
//!                         initial: InitialState::on_pad(&site), options: SimOptions::standard(),
//!                         frames: Some(LaunchFrames { site, azimuth_rad,
//!                                                     body_frame: RollConvention::HeadsUp }),
//!                         initial_command: None };
//! let result = simulate(&spec, &mut my_guidance)?;
//! match result.outcome { FlightOutcome::Inserted => …, _ => … }
//! ```
//!
//! # References
//! - The report: §3 (frames), §4.2–4.4 (dynamics, zero-sideslip frame, eqs. (10)–(14)), §6.3
//!   (closed loop), §11 (exo closed loop: 100 Hz, inverse-square gravity, 1 Hz guidance), §12
//!   (staging, SRB thrust curves, wind pairs, dispersions).
//! - Basilisk (`sec2nano`) and hifitime for integer simulation time (style.md L7).

mod dynamics;
mod events;
mod guidance;
pub mod open_loop;
mod options;
mod outcome;
mod recorder;
pub mod simulator;
mod stage_run;
mod time;

#[cfg(test)]
mod tests;

pub use ascent_link::{
    AirData, AirRelativeAttitude, AlphaBlend, Command, CommandError, DirectionLaw, GuidanceFailure,
    MIN_DIRECTION_NORM, QFeedback, ThrottleLaw,
};
pub use events::{CutoffCause, EventKind, FlightEvent};
pub use guidance::{
    ActuatorModel, BoosterStatus, FlightPhase, Guidance, IdealActuator, NavState, VehicleStatus,
};
pub use options::{AltitudeModel, Environment, FlightSpec, InitialState, LaunchFrames, SimOptions};
pub use outcome::{
    FailureRecord, FinalState, FlightCounters, FlightError, FlightOutcome, FlightPeaks,
    FlightResult, MAX_FAILURE_RECORDS,
};
pub use recorder::{CSV_COLUMNS, Trajectory, TrajectorySample};
pub use simulator::{simulate, simulate_with_actuator};
pub use time::{SimTime, TICKS_PER_SECOND};
