//! The guidance seam: failed cycles keep the previous command and are counted, the
//! consecutive-failure limit ends the flight, a first failure without an initial command is an
//! error, direction laws are flown continuously inside a cycle, the actuator hook is applied, and
//! flights are deterministic.

use super::support::{
    Scripted, burn_x, deep_space_start, fly, liquid, options, stage_params, vehicle, zero_gravity,
};
use crate::flight::{
    ActuatorModel, Command, DirectionLaw, FlightError, FlightOutcome, FlightSpec, GuidanceFailure,
    simulate, simulate_with_actuator,
};
use nalgebra::Vector3;

fn test_vehicle() -> ascent_models::vehicle::Vehicle {
    vehicle(vec![stage_params("s1", 1000.0, 3000.0, liquid(1.0e5, 300.0, 0.0))], 0.0)
}

/// Direction commanded at cycle k: rotates by 10° per cycle in the x–y plane.
fn dir(k: f64) -> Vector3<f64> {
    let a = (10.0 * k).to_radians();
    Vector3::new(a.cos(), a.sin(), 0.0)
}

#[test]
fn failed_cycles_keep_the_previous_command_and_are_counted() {
    let failing = [2_u32, 3, 5];
    let mut g = Scripted(|t: f64, _n: &_, _s: &_| {
        let k = t.round() as u32;
        if failing.contains(&k) {
            return Err(GuidanceFailure::NotConverged { n_iterations: 20, residual_norm: 1e-3 });
        }
        Ok(Command::burn(DirectionLaw::fixed(dir(f64::from(k))), 1.0))
    });
    let res = fly(&test_vehicle(), &zero_gravity(), deep_space_start(), options(10), &mut g);
    assert_eq!(res.outcome, FlightOutcome::TimeLimit);
    assert_eq!(res.counters.n_guidance_cycles, 11); // t = 0..=9 plus the cycle due at t = 10
    assert_eq!(res.counters.n_guidance_failures, 3);
    assert_eq!(res.counters.max_consecutive_failures, 2);
    assert_eq!(res.failures.iter().map(|f| f.t_s).collect::<Vec<_>>(), vec![2.0, 3.0, 5.0]);
    // Flown directions: cycle 1's during 2..4, cycle 4's during 5..6.
    for s in &res.trajectory.samples {
        let k = s.t_s.floor();
        let flown = match k as u32 {
            2 | 3 => dir(1.0),
            5 => dir(4.0),
            k => dir(f64::from(k)),
        };
        assert!(
            (s.u_eci - flown).norm() < 1e-12,
            "t = {}: flew {:?}, expected {:?}",
            s.t_s,
            s.u_eci,
            flown
        );
    }
}

#[test]
fn too_many_consecutive_failures_end_the_flight() {
    let mut g = Scripted(|t: f64, _n: &_, _s: &_| {
        if t > 2.5 {
            Err(GuidanceFailure::UnsupportedState { quantity: "test", value: t })
        } else {
            Ok(burn_x())
        }
    });
    let mut opts = options(50);
    opts.max_consecutive_failures = Some(3);
    let res = fly(&test_vehicle(), &zero_gravity(), deep_space_start(), opts, &mut g);
    assert_eq!(res.outcome, FlightOutcome::GuidanceLost { consecutive_failures: 4 });
    assert_eq!(res.final_state.t_s, 6.0);
}

#[test]
fn a_failed_first_cycle_needs_an_initial_command() {
    let v = test_vehicle();
    let env = zero_gravity();
    let mut g = Scripted(|t: f64, _n: &_, _s: &_| {
        if t < 0.5 {
            Err(GuidanceFailure::NotConverged { n_iterations: 1, residual_norm: 1.0 })
        } else {
            Ok(burn_x())
        }
    });
    let mut spec = FlightSpec {
        vehicle: &v,
        environment: &env,
        initial: deep_space_start(),
        options: options(3),
        frames: None,
        initial_command: None,
    };
    assert!(matches!(simulate(&spec, &mut g), Err(FlightError::InitialGuidanceFailed(_))));
    let init = Command::burn(DirectionLaw::fixed(Vector3::y()), 1.0);
    spec.initial_command = Some(&init);
    let res = simulate(&spec, &mut g).unwrap();
    assert_eq!(res.counters.n_guidance_failures, 1);
    assert!((res.trajectory.samples[0].u_eci - Vector3::y()).norm() < 1e-15);
    assert!((res.trajectory.samples[2].u_eci - Vector3::x()).norm() < 1e-15);
}

#[test]
fn a_harmonic_law_is_flown_continuously_between_cycles() {
    // Guidance updates every 5 s; the law rotates the direction at 0.01 rad/s in between.
    let omega = 0.01;
    let mut g = Scripted(|t: f64, _n: &_, _s: &_| {
        let a = Vector3::new((omega * t).cos(), (omega * t).sin(), 0.0);
        let b = Vector3::new(-(omega * t).sin(), (omega * t).cos(), 0.0) * omega;
        Ok(Command::burn(DirectionLaw::Harmonic { t0_s: t, a, b, omega_rad_s: omega }, 1.0))
    });
    let mut opts = options(20);
    opts.guidance_period = crate::flight::SimTime::from_secs(5);
    let res = fly(&test_vehicle(), &zero_gravity(), deep_space_start(), opts, &mut g);
    for s in &res.trajectory.samples {
        let expect = Vector3::new((omega * s.t_s).cos(), (omega * s.t_s).sin(), 0.0);
        assert!((s.u_eci - expect).norm() < 1e-12, "t = {}", s.t_s);
    }
}

/// Tilts the commanded direction by a fixed small rotation about Z (a TVC misalignment).
struct Tilt(f64);

impl ActuatorModel for Tilt {
    fn body_axis(&self, _t_s: f64, u: &Vector3<f64>) -> Vector3<f64> {
        nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), self.0) * u
    }
}

#[test]
fn the_actuator_hook_changes_the_flown_axis() {
    let v = test_vehicle();
    let env = zero_gravity();
    let spec = FlightSpec {
        vehicle: &v,
        environment: &env,
        initial: deep_space_start(),
        options: options(5),
        frames: None,
        initial_command: None,
    };
    let mut g = Scripted(|_t: f64, _n: &_, _s: &_| Ok(burn_x()));
    let res = simulate_with_actuator(&spec, &mut g, &mut Tilt(0.1)).unwrap();
    let s = res.trajectory.samples.last().unwrap();
    assert!((s.u_eci - Vector3::new(0.1_f64.cos(), 0.1_f64.sin(), 0.0)).norm() < 1e-12);
    let vel = res.final_state.v_eci_m_s;
    assert!((vel.y.atan2(vel.x) - 0.1).abs() < 1e-12, "velocity along the tilted axis");
}

#[test]
fn flights_are_deterministic() {
    let run = || {
        let mut g =
            Scripted(|t: f64, _n: &_, _s: &_| Ok(Command::burn(DirectionLaw::fixed(dir(t)), 0.7)));
        fly(&test_vehicle(), &zero_gravity(), deep_space_start(), options(30), &mut g)
    };
    assert_eq!(run(), run());
}

#[test]
fn flight_inputs_can_be_shared_across_monte_carlo_threads() {
    fn shareable<T: Send + Sync>() {}
    shareable::<crate::flight::Environment>();
    shareable::<ascent_models::vehicle::Vehicle>();
    shareable::<crate::flight::FlightSpec<'static>>();
    shareable::<crate::flight::FlightResult>();
}
