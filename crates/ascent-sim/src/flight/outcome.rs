//! The result of one flight: why it ended ([`FlightOutcome`]), the final state and its osculating
//! elements, deterministic counters ([`FlightCounters`]), peak loads, the event list and the
//! recorded trajectory; and the setup errors ([`FlightError`]).

use super::events::FlightEvent;
use super::recorder::Trajectory;
use super::time::SimTime;
use ascent_frames::OrbitalElements;
use ascent_link::command::{CommandError, GuidanceFailure};
use nalgebra::Vector3;

/// Why the flight ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FlightOutcome {
    /// The guidance cut off the last stage (orbit insertion).
    Inserted,
    /// The last stage stopped by itself: propellant depleted, thrust curve ended, or its timed
    /// staging came first.
    LastStageBurnout {
        /// Which of those.
        cause: super::events::CutoffCause,
    },
    /// The altitude fell below [`super::SimOptions::impact_altitude_m`] (located in the step).
    GroundImpact,
    /// [`super::SimOptions::time_limit`] was reached.
    TimeLimit,
    /// The run took more than [`super::SimOptions::wall_limit_s`] of wall-clock time.
    WallClockLimit {
        /// The limit, s.
        limit_s: f64,
    },
    /// More than [`super::SimOptions::max_consecutive_failures`] consecutive guidance failures.
    GuidanceLost {
        /// Consecutive failed cycles at the end.
        consecutive_failures: u32,
    },
}

impl std::fmt::Display for FlightOutcome {
    /// In words, for summaries.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        use super::events::CutoffCause;
        match self {
            Self::Inserted => f.write_str("inserted (the guidance cut the last stage off)"),
            Self::LastStageBurnout { cause } => f.write_str(match cause {
                CutoffCause::PropellantDepleted => {
                    "the last stage ran out of propellant before insertion"
                }
                CutoffCause::ThrustCurveEnded => {
                    "the last stage's motors burned out before insertion"
                }
                CutoffCause::StagingTime => "the last stage was staged by time before insertion",
                CutoffCause::Commanded => "the last stage was shut down before insertion",
            }),
            Self::GroundImpact => f.write_str("the vehicle hit the ground"),
            Self::TimeLimit => f.write_str("the flight-time limit was reached before insertion"),
            Self::WallClockLimit { limit_s } => write!(
                f,
                "the run was stopped after {limit_s} s of wall-clock time, before insertion (the \
                 work limit of one run)"
            ),
            Self::GuidanceLost { consecutive_failures } => write!(
                f,
                "the guidance lost the solution ({consecutive_failures} consecutive guidance cycles \
                 found no trajectory to the target)"
            ),
        }
    }
}

/// The state at the end of the flight (the insertion state for [`FlightOutcome::Inserted`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FinalState {
    /// Final instant (exact tick).
    pub time: SimTime,
    /// Final instant, s since lift-off.
    pub t_s: f64,
    /// ECI position, m.
    pub r_eci_m: Vector3<f64>,
    /// ECI inertial velocity, m/s.
    pub v_eci_m_s: Vector3<f64>,
    /// Mass, kg.
    pub mass_kg: f64,
    /// Stage index at the end.
    pub stage_index: usize,
}

/// Deterministic counters of one flight.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FlightCounters {
    /// Guidance cycles called (successful or not).
    pub n_guidance_cycles: u64,
    /// Cycles that failed (no command, or an invalid one); the previous command was flown.
    pub n_guidance_failures: u64,
    /// Longest run of consecutive failed cycles.
    pub max_consecutive_failures: u32,
    /// Accepted RK4 steps (including the partial steps ending at events).
    pub n_steps: u64,
    /// Steps shortened to end at an event instant.
    pub n_split_steps: u64,
    /// Evaluations of the equations of motion.
    pub n_derivative_evals: u64,
    /// Discrete events.
    pub n_events: u64,
}

/// Peak values along the flight, evaluated at every step end.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct FlightPeaks {
    /// Maximum dynamic pressure, Pa.
    pub max_q_pa: f64,
    /// Time of the maximum dynamic pressure, s since lift-off.
    pub max_q_t_s: f64,
    /// Maximum |q α|, Pa·rad.
    pub max_q_alpha_pa_rad: f64,
    /// Maximum sensed axial acceleration (T − A)/m, m/s².
    pub max_axial_accel_m_s2: f64,
}

/// One failed guidance cycle.
#[derive(Debug, Clone, PartialEq)]
pub struct FailureRecord {
    /// Cycle instant, s since lift-off.
    pub t_s: f64,
    /// What failed.
    pub failure: GuidanceFailure,
}

/// Everything a flight produces.
#[derive(Debug, Clone, PartialEq)]
pub struct FlightResult {
    /// Why the flight ended.
    pub outcome: FlightOutcome,
    /// State at the end (insertion state if inserted).
    pub final_state: FinalState,
    /// Osculating elements of the final state with the gravity model's μ (`None` if degenerate,
    /// e.g. a vertical trajectory).
    pub elements: Option<OrbitalElements>,
    /// Counters.
    pub counters: FlightCounters,
    /// Peak loads.
    pub peaks: FlightPeaks,
    /// Every discrete event, in time order.
    pub events: Vec<FlightEvent>,
    /// Every failed guidance cycle (at most [`MAX_FAILURE_RECORDS`] kept; the counter has all).
    pub failures: Vec<FailureRecord>,
    /// The recorded trajectory.
    pub trajectory: Trajectory,
}

/// Failed cycles whose details are kept in [`FlightResult::failures`].
pub const MAX_FAILURE_RECORDS: usize = 1000;

/// A flight that cannot be set up or continued.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FlightError {
    /// An option outside its range.
    #[error("simulation option {quantity} = {value} is out of range (allowed: {allowed})")]
    InvalidOption {
        /// Which option.
        quantity: &'static str,
        /// The offending value.
        value: f64,
        /// The allowed range.
        allowed: &'static str,
    },
    /// A non-finite or degenerate initial state.
    #[error("initial state {quantity} = {value} is invalid")]
    InvalidInitialState {
        /// Which quantity.
        quantity: &'static str,
        /// The offending value.
        value: f64,
    },
    /// The initial stage index does not exist.
    #[error("initial stage index {index} but the vehicle has {stage_count} stages")]
    StageIndex {
        /// Requested index.
        index: usize,
        /// Stages of the vehicle.
        stage_count: usize,
    },
    /// The first guidance cycle failed and no initial command was given.
    #[error("the first guidance cycle failed and no initial command was given: {0}")]
    InitialGuidanceFailed(GuidanceFailure),
    /// The initial command does not validate.
    #[error("invalid initial command: {0}")]
    InvalidInitialCommand(CommandError),
    /// The state became non-finite (e.g. a guidance that drove the vehicle through the Earth's
    /// centre).
    #[error("the simulated state became non-finite at t = {t_s} s")]
    NonFiniteState {
        /// Instant of the last finite state, s since lift-off.
        t_s: f64,
    },
}
