//! Termination: ground impact located inside the step, and a stale cut-off time that passes
//! during a coast does not end the next burn.

use super::support::{
    Scripted, burn_x, deep_space_start, fly, liquid, options, stage_params, vehicle, zero_gravity,
};
use crate::flight::{
    AltitudeModel, Command, CutoffCause, DirectionLaw, Environment, EventKind, FlightOutcome,
    FlightSpec, InitialState, SimOptions, SimTime, simulate,
};
use ascent_frames::LaunchSite;
use ascent_models::vehicle::Coast;
use nalgebra::Vector3;

/// Impact altitude accuracy: the first tick below the surface, at a fall speed below 1 km/s, m.
const IMPACT_ALT_TOL_M: f64 = 1e-5;

#[test]
fn ground_impact_is_located_to_the_tick() {
    // A hop: 50 s of vertical burn (T/W ≈ 2), then an open-ended free coast that the guidance never ends.
    let mut s1 = stage_params("hopper", 500.0, 340.0, liquid(2.0e4, 300.0, 0.0));
    s1.coast_after = Coast::Free { min_duration_s: 0.0, max_duration_s: None };
    let s2 = stage_params("never lit", 100.0, 100.0, liquid(1.0e3, 300.0, 0.0));
    let v = vehicle(vec![s1, s2], 0.0);
    let site = LaunchSite::from_geodetic(0.5, 0.3, 0.0).unwrap();
    let up = site.position_eci_m(0.0).normalize();
    let env = Environment {
        altitude: AltitudeModel::Spherical { radius_m: site.radius_m() },
        ..Environment::vacuum()
    };
    let spec = FlightSpec {
        vehicle: &v,
        environment: &env,
        initial: InitialState { v_eci_m_s: Vector3::zeros(), ..InitialState::on_pad(&site) },
        options: SimOptions { time_limit: SimTime::from_secs(600), ..SimOptions::standard() },
        frames: None,
        initial_command: None,
    };
    let mut g = Scripted(move |_t: f64, _n: &_, s: &crate::flight::VehicleStatus| {
        Ok(if s.stage_index == 0 {
            Command::burn(DirectionLaw::fixed(up), 1.0)
        } else {
            Command::coast(DirectionLaw::fixed(up))
        })
    });
    let res = simulate(&spec, &mut g).unwrap();
    assert_eq!(res.outcome, FlightOutcome::GroundImpact);
    let alt = res.final_state.r_eci_m.norm() - site.radius_m();
    assert!(alt < 0.0 && alt > -IMPACT_ALT_TOL_M, "impact altitude {alt} m");
    assert!(res.final_state.t_s > 20.0, "impact at {} s", res.final_state.t_s);
    assert_eq!(res.events.last().unwrap().kind, EventKind::End);
}

#[test]
fn a_cutoff_time_that_passes_during_a_coast_does_not_end_the_next_burn() {
    let mut s1 = stage_params("s1", 500.0, 2000.0, liquid(8.0e4, 300.0, 0.0));
    s1.coast_after = Coast::Fixed { duration_s: 10.0 };
    let s2 = stage_params("s2", 200.0, 500.0, liquid(2.0e4, 350.0, 0.0));
    let v = vehicle(vec![s1, s2], 100.0);
    // Burnout of stage 1 at 73.55 s; the guidance keeps asking for a cut-off at 80 s, which falls
    // in the coast (73.55–83.55 s).
    let mut g = Scripted(|_t: f64, _n: &_, _s: &_| Ok(burn_x().with_cutoff_at(80.0)));
    let res = fly(&v, &zero_gravity(), deep_space_start(), options(400), &mut g);
    assert_eq!(
        res.outcome,
        FlightOutcome::LastStageBurnout { cause: CutoffCause::PropellantDepleted }
    );
    assert!(res.final_state.t_s > 150.0);
}
