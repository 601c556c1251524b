//! Builders shared by the flight tests: engines, motors, stages, vehicles, environments and
//! scripted guidances.

use crate::flight::{
    Command, DirectionLaw, Environment, FlightResult, FlightSpec, Guidance, GuidanceFailure,
    InitialState, NavState, SimOptions, SimTime, VehicleStatus, simulate,
};
use ascent_models::aero::{AeroData, Aerodynamics, DragOnly};
use ascent_models::earth::G0_STANDARD_M_S2;
use ascent_models::gravity::{GravityModel, InverseSquare};
use ascent_models::propulsion::{
    CurveInterpolation, CurveMassFlow, Engine, EngineParams, Propulsion, ThrustCurve,
    ThrustCurveParams,
};
use ascent_models::vehicle::{
    BoosterGroup, Coast, EngineGroup, Jettison, Stage, StageParams, StagingEvent, Vehicle,
    VehicleParams,
};
use nalgebra::Vector3;

pub const G0: f64 = G0_STANDARD_M_S2;

/// A liquid engine with throttle range [0, 1].
pub fn liquid(thrust_newton: f64, isp_s: f64, exit_area_m2: f64) -> Propulsion {
    Propulsion::Liquid(
        Engine::new(EngineParams {
            vacuum_thrust_newton: thrust_newton,
            vacuum_isp_s: isp_s,
            nozzle_exit_area_m2: exit_area_m2,
            throttle_min: 0.0,
            throttle_max: 1.0,
            g0_m_s2: G0,
        })
        .unwrap(),
    )
}

/// A linear solid-motor thrust curve with constant I_sp.
pub fn motor(times_s: Vec<f64>, thrust_newton: Vec<f64>, isp_s: f64) -> ThrustCurve {
    ThrustCurve::new(ThrustCurveParams {
        times_s,
        vacuum_thrust_newton: thrust_newton,
        mass_flow: CurveMassFlow::ConstantIsp { vacuum_isp_s: isp_s },
        nozzle_exit_area_m2: 0.0,
        g0_m_s2: G0,
        interpolation: CurveInterpolation::Linear,
    })
    .unwrap()
}

/// Stage parameters with one engine group and no boosters/jettisons/aero.
pub fn stage_params(
    name: &str,
    dry_kg: f64,
    propellant_kg: f64,
    engine: Propulsion,
) -> StageParams {
    StageParams {
        name: name.to_owned(),
        dry_mass_kg: dry_kg,
        propellant_mass_kg: propellant_kg,
        propellant_limit_enforced: true,
        engines: vec![EngineGroup { name: format!("{name} engine"), count: 1, propulsion: engine }],
        boosters: Vec::<BoosterGroup>::new(),
        jettisons: Vec::<Jettison>::new(),
        aero: None,
        staging: StagingEvent::AtBurnout,
        coast_after: Coast::None,
    }
}

pub fn vehicle(stages: Vec<StageParams>, payload_kg: f64) -> Vehicle {
    Vehicle::new(VehicleParams {
        name: "test".to_owned(),
        stages: stages.into_iter().map(|s| Stage::new(s).unwrap()).collect(),
        payload_mass_kg: payload_kg,
    })
    .unwrap()
}

pub fn drag_only(c_d: f64, area_m2: f64) -> AeroData {
    AeroData::new(area_m2, Aerodynamics::DragOnly(DragOnly::new(c_d).unwrap())).unwrap()
}

/// Vacuum with negligible gravity (μ = 1 m³/s²: ≤ 1e-13 m/s² at these distances).
pub fn zero_gravity() -> Environment {
    Environment {
        gravity: GravityModel::InverseSquare(InverseSquare::new(1.0).unwrap()),
        ..Environment::vacuum()
    }
}

/// A start far from everything, at rest.
pub fn deep_space_start() -> InitialState {
    InitialState {
        time: SimTime::ZERO,
        r_eci_m: Vector3::new(1.0e7, 0.0, 0.0),
        v_eci_m_s: Vector3::zeros(),
        stage_index: 0,
    }
}

pub fn options(time_limit_s: u64) -> SimOptions {
    SimOptions { time_limit: SimTime::from_secs(time_limit_s), ..SimOptions::standard() }
}

pub fn fly(
    vehicle: &Vehicle,
    env: &Environment,
    initial: InitialState,
    options: SimOptions,
    guidance: &mut dyn Guidance,
) -> FlightResult {
    let spec = FlightSpec {
        vehicle,
        environment: env,
        initial,
        options,
        frames: None,
        initial_command: None,
    };
    simulate(&spec, guidance).unwrap()
}

/// A guidance driven by a closure of (t, nav, status).
pub struct Scripted<F>(pub F);

impl<F> Guidance for Scripted<F>
where
    F: FnMut(f64, &NavState, &VehicleStatus) -> Result<Command, GuidanceFailure>,
{
    fn update(
        &mut self,
        t_s: f64,
        nav: &NavState,
        vehicle: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        (self.0)(t_s, nav, vehicle)
    }
}

/// Burn along +X at full throttle.
pub fn burn_x() -> Command {
    Command::burn(DirectionLaw::fixed(Vector3::x()), 1.0)
}
