//! The force model at one instant: axial force along −1_b, normal force along the body normal
//! on the side away from the cross-flow (§4.3 eq. (6)), q and Mach from US-76, thrust with the
//! back-pressure loss.

use super::super::dynamics::Segment;
use super::super::stage_run::Burners;
use super::support::liquid;
use crate::flight::{AltitudeModel, DirectionLaw, Environment, IdealActuator};
use ascent_frames::geodesy::earth_rotation_eci_rad_s;
use ascent_models::aero::{AeroData, AeroTable, Aerodynamics, AlphaSymmetry};
use ascent_models::atmosphere::{Atmosphere, Us76};
use ascent_models::gravity::Gravity;
use ascent_models::propulsion::Propulsion;
use nalgebra::Vector3;

const R_M: f64 = 6_378_137.0;
/// Relative agreement of the specific force with the hand-built forces (one evaluation).
const FORCE_REL_TOL: f64 = 1e-12;

fn table() -> AeroData {
    // C_A = 0.3, C_N = 2α (linear between the α nodes 0 and 0.5 rad).
    let t = AeroTable::new(
        vec![0.0, 5.0],
        vec![0.0, 0.5],
        vec![vec![0.3, 0.3], vec![0.3, 0.3]],
        vec![vec![0.0, 1.0], vec![0.0, 1.0]],
        AlphaSymmetry::MirrorAlpha,
    )
    .unwrap();
    AeroData::new(2.0, Aerodynamics::Table(t)).unwrap()
}

#[test]
fn normal_force_points_away_from_the_cross_flow_and_drag_along_minus_1b() {
    let env = Environment {
        altitude: AltitudeModel::Spherical { radius_m: R_M },
        ..Environment::with_atmosphere(Box::new(Us76::new()))
    };
    let aero = table();
    let burners = Burners::default();
    let alpha = 5_f64.to_radians();
    let r = Vector3::new(R_M + 10_000.0, 0.0, 0.0);
    let v_rel = Vector3::new(0.0, 300.0, 0.0);
    let v = v_rel + earth_rotation_eci_rad_s().cross(&r);
    // Nose pitched up (towards +x, away from the Earth) by α from the relative wind.
    let u = Vector3::new(alpha.sin(), alpha.cos(), 0.0);
    let law = DirectionLaw::fixed(u);
    let seg = Segment {
        env: &env,
        burners: &burners,
        aero: Some(&aero),
        direction: &law,
        air: None,
        actuator: &IdealActuator,
        fallback_u: u,
        mass_start_kg: 1000.0,
        min_airspeed_m_s: 0.1,
    };
    let e = seg.evaluate(0.0, &r, &v, false);
    let atm = Us76::new().sample(10_000.0);
    let q = 0.5 * atm.density_kg_m3 * 300.0 * 300.0;
    assert!((e.q_pa - q).abs() < 1e-9 * q);
    assert!((e.mach - 300.0 / atm.speed_of_sound_m_s).abs() < 1e-12);
    assert!((e.alpha_rad.abs() - alpha).abs() < 1e-12);
    let n_up = Vector3::new(alpha.cos(), -alpha.sin(), 0.0); // ⊥ 1_b, on the side away from V_r
    let expected = (-u * 0.3 + n_up * (2.0 * alpha)) * (q * 2.0);
    let specific = (e.accel_m_s2 - env.gravity.acceleration_m_s2(&r)) * 1000.0;
    let err = (specific - expected).norm() / expected.norm();
    assert!(err < FORCE_REL_TOL, "aero force {specific:?} vs {expected:?}");
    assert!(specific.x > 0.0, "lift must point up for a nose-up attitude");
}

#[test]
fn thrust_has_the_back_pressure_loss_and_no_loss_in_vacuum() {
    let engine = liquid(1.0e5, 300.0, 0.4);
    let Propulsion::Liquid(ref e) = engine else { unreachable!() };
    assert!(e.nozzle_exit_area_m2() > 0.0);
    let v = super::support::vehicle(
        vec![super::support::stage_params("s", 1000.0, 1000.0, engine.clone())],
        0.0,
    );
    let mut run = super::super::stage_run::StageRun::new(&v, 0, 1.0);
    run.ignite(&v, crate::flight::SimTime::ZERO);
    let burners = run.burners(&v, crate::flight::SimTime::ZERO);
    let r = Vector3::new(R_M + 5_000.0, 0.0, 0.0);
    let u = Vector3::x();
    let law = DirectionLaw::fixed(u);
    for (env, p_a) in [
        (
            Environment {
                altitude: AltitudeModel::Spherical { radius_m: R_M },
                ..Environment::with_atmosphere(Box::new(Us76::new()))
            },
            Us76::new().sample(5_000.0).pressure_pa,
        ),
        (Environment::vacuum(), 0.0),
    ] {
        let seg = Segment {
            env: &env,
            burners: &burners,
            aero: None,
            direction: &law,
            air: None,
            actuator: &IdealActuator,
            fallback_u: u,
            mass_start_kg: 2000.0,
            min_airspeed_m_s: 0.1,
        };
        let ev = seg.evaluate(0.0, &r, &earth_rotation_eci_rad_s().cross(&r), false);
        assert!(
            (ev.thrust_newton - (1.0e5 - 0.4 * p_a)).abs() < 1e-9,
            "thrust {}",
            ev.thrust_newton
        );
    }
}
