//! Coasting flight under inverse-square gravity: RK4 at 100 Hz conserves energy and angular
//! momentum over a full orbit (the free oracle of two-body motion).

use super::support::{Scripted, fly, liquid, options, stage_params, vehicle};
use crate::flight::{Command, DirectionLaw, Environment, FlightOutcome, InitialState, SimTime};
use ascent_frames::wgs84::MU_M3_S2;
use nalgebra::Vector3;

/// Relative drift of the specific energy and angular momentum allowed over one orbit. RK4's
/// truncation error at h = 10 ms is (ω h)⁴ ≈ 2e-20 per step for ω = 1.2e-3 rad/s, far below
/// round-off; the measured drift is ~1e-13 (round-off of 5.4e5 steps), asserted with margin.
const INVARIANT_DRIFT_TOL: f64 = 1e-11;

#[test]
fn coast_conserves_energy_and_angular_momentum_over_one_orbit() {
    // 300 km × 600 km altitude LEO-like ellipse, inclined 51.6°; engine at zero throttle.
    let v = vehicle(vec![stage_params("coaster", 1000.0, 100.0, liquid(1.0e4, 300.0, 0.0))], 0.0);
    let r_p = 6_678_137.0;
    let r_a = 6_978_137.0;
    let a = 0.5 * (r_p + r_a);
    let v_p = (MU_M3_S2 * (2.0 / r_p - 1.0 / a)).sqrt();
    let inc = 51.6_f64.to_radians();
    let initial = InitialState {
        time: SimTime::ZERO,
        r_eci_m: Vector3::new(r_p, 0.0, 0.0),
        v_eci_m_s: Vector3::new(0.0, v_p * inc.cos(), v_p * inc.sin()),
        stage_index: 0,
    };
    let period_s = 2.0 * core::f64::consts::PI * (a.powi(3) / MU_M3_S2).sqrt();
    let mut opts = options(0);
    opts.time_limit = SimTime::from_seconds(period_s).unwrap();
    let mut g = Scripted(|_t: f64, _n: &_, _s: &_| {
        let mut c = Command::burn(DirectionLaw::fixed(Vector3::y()), 0.0);
        c.engine_on = true;
        Ok(c)
    });
    let res = fly(&v, &Environment::vacuum(), initial, opts, &mut g);
    assert_eq!(res.outcome, FlightOutcome::TimeLimit);
    let energy = |r: &Vector3<f64>, v: &Vector3<f64>| 0.5 * v.norm_squared() - MU_M3_S2 / r.norm();
    let e0 = energy(&initial.r_eci_m, &initial.v_eci_m_s);
    let h0 = initial.r_eci_m.cross(&initial.v_eci_m_s);
    let f = &res.final_state;
    let de = ((energy(&f.r_eci_m, &f.v_eci_m_s) - e0) / e0).abs();
    let dh = (f.r_eci_m.cross(&f.v_eci_m_s) - h0).norm() / h0.norm();
    assert!(de < INVARIANT_DRIFT_TOL, "energy drift {de:e} (tol {INVARIANT_DRIFT_TOL:e})");
    assert!(
        dh < INVARIANT_DRIFT_TOL,
        "angular momentum drift {dh:e} (tol {INVARIANT_DRIFT_TOL:e})"
    );
    // After one period the vehicle is back at perigee (phase error of RK4 + period rounding).
    let back = (f.r_eci_m - initial.r_eci_m).norm();
    assert!(back < 1.0, "position after one period is {back} m from the start");
    assert!((f.mass_kg - 1100.0).abs() < 1e-9, "mass changed at zero throttle: {}", f.mass_kg);
    assert_eq!(res.counters.n_guidance_cycles, period_s.ceil() as u64);
    eprintln!(
        "coast drift over one orbit: energy {de:e}, angular momentum {dh:e}, position {back:e} m"
    );
}
