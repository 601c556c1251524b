//! Tests of the physics checks: the Δv bounds against explicit impulsive transfers (a lower
//! bound must never exceed the Δv of a transfer that exists), and the diagnoses of the shipped
//! missions and of missions made infeasible on purpose.

use std::path::PathBuf;

use super::*;
use crate::config::load_mission_file;
use ascent_frames::wgs84::{EQUATORIAL_RADIUS_M as R0_M, MU_M3_S2};

fn mission(name: &str) -> MissionConfig {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/missions").join(name);
    load_mission_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn circular_state(r_m: f64, inclination_rad: f64) -> (Vector3<f64>, Vector3<f64>) {
    let v = (MU_M3_S2 / r_m).sqrt();
    // At the ascending node on the X axis, velocity in the plane of inclination i.
    (
        Vector3::new(r_m, 0.0, 0.0),
        Vector3::new(0.0, v * inclination_rad.cos(), v * inclination_rad.sin()),
    )
}

fn bound(r0: &Vector3<f64>, v0: &Vector3<f64>, target: &TargetSpec) -> f64 {
    let (e, p) = delta_v_needed(r0, v0, target, &Earth::WGS84).unwrap();
    e.max(p)
}

/// Hohmann transfers between circular orbits: the bound is below their Δv (both impulses),
/// and within the Oberth slack of it (for a low transfer the bound is close).
#[test]
fn energy_bound_never_exceeds_a_hohmann_transfer() {
    let i = 51.6_f64.to_radians();
    for (h1, h2) in [(200e3, 400e3), (200e3, 35_786e3), (300e3, 1000e3), (1000e3, 300e3)] {
        let (r1, r2) = (R0_M + h1, R0_M + h2);
        let (r0, v0) = circular_state(r1, i);
        let a_t = 0.5 * (r1 + r2);
        let dv1 = ((MU_M3_S2 * (2.0 / r1 - 1.0 / a_t)).sqrt() - (MU_M3_S2 / r1).sqrt()).abs();
        let dv2 = ((MU_M3_S2 / r2).sqrt() - (MU_M3_S2 * (2.0 / r2 - 1.0 / a_t)).sqrt()).abs();
        let target =
            TargetSpec::Mode31 { semi_major_axis_m: r2, eccentricity: 0.0, inclination_rad: i };
        let b = bound(&r0, &v0, &target);
        assert!(b <= dv1 + dv2 + 1e-6, "{h1} -> {h2}: bound {b} > Hohmann {}", dv1 + dv2);
        if h2 > h1 {
            assert!(b > 0.5 * (dv1 + dv2), "{h1} -> {h2}: bound {b} uselessly low");
        }
    }
}

/// A pure plane change of a circular orbit: the bound is below the impulsive 2 V sin(Δi/2) and
/// grows with Δi.
#[test]
fn plane_bound_never_exceeds_an_impulsive_plane_change() {
    let r = R0_M + 400e3;
    let v = (MU_M3_S2 / r).sqrt();
    let (r0, v0) = circular_state(r, 51.6_f64.to_radians());
    let mut last = 0.0;
    for di_deg in [1.0_f64, 5.0, 10.0, 30.0] {
        let i1 = (51.6 - di_deg).to_radians();
        let target =
            TargetSpec::Mode31 { semi_major_axis_m: r, eccentricity: 0.0, inclination_rad: i1 };
        let b = bound(&r0, &v0, &target);
        let impulsive = 2.0 * v * (0.5 * di_deg.to_radians()).sin();
        assert!(b <= impulsive + 1e-6, "Δi {di_deg}°: bound {b} > impulsive {impulsive}");
        assert!(b > last, "Δi {di_deg}°: bound {b} not increasing");
        last = b;
    }
}

#[test]
fn shipped_missions_are_not_diagnosed_unreachable() {
    for name in [
        "endo/x33-i51.6.ron",
        "endo/x33-i28.5.ron",
        "exo/case-09.ron",
        "exo/case-39.ron",
        "ares-i-iss.ron",
        "rlv-mc.ron",
    ] {
        let d = diagnose(&mission(name));
        assert!(d.possibly_reachable(), "{name}: {}", d.reasons());
        let b = d.budget.expect("budget");
        assert!(
            b.needed_lower_bound_m_s > 1000.0 && b.available_m_s > b.needed_lower_bound_m_s,
            "{name}: {b:?}"
        );
    }
}

#[test]
fn a_pad_launch_to_an_orbit_from_the_ground_needs_its_orbital_speed() {
    // 200 km circular from KSC: the bound is the orbital energy without losses (≈ 7.6 km/s);
    // the real need is ≈ 9.3 km/s.
    let d = diagnose(&mission("endo/x33-i51.6.ron"));
    let b = d.budget.unwrap();
    assert!((7.0e3..8.2e3).contains(&b.needed_lower_bound_m_s), "{b:?}");
}

#[test]
fn inclination_below_the_site_latitude_has_no_launch_azimuth() {
    let mut m = mission("endo/x33-i51.6.ron");
    m.target = match m.target {
        TargetSpec::EndoFour { radius_m, speed_m_s, flight_path_angle_rad, .. } => {
            TargetSpec::EndoFour {
                radius_m,
                speed_m_s,
                inclination_rad: 10.0_f64.to_radians(),
                flight_path_angle_rad,
            }
        }
        other => panic!("unexpected target {other:?}"),
    };
    let d = diagnose(&m);
    assert!(matches!(d.unreachable[0], Unreachable::NoLaunchAzimuth { .. }), "{d:?}");
    assert!(
        d.reasons().contains("no launch azimuth reaches inclination 10.000°"),
        "{}",
        d.reasons()
    );
}

#[test]
fn a_geo_target_for_the_x37_is_out_of_delta_v() {
    let mut m = mission("exo/case-09.ron");
    m.target = TargetSpec::Mode31 {
        semi_major_axis_m: 42_164e3,
        eccentricity: 0.0,
        inclination_rad: 51.6_f64.to_radians(),
    };
    let d = diagnose(&m);
    let Some(Unreachable::NotEnoughDeltaV { needed_m_s, available_m_s }) =
        d.unreachable.first().cloned()
    else {
        panic!("{d:?}")
    };
    assert!(needed_m_s > available_m_s + 500.0, "{needed_m_s} vs {available_m_s}");
}

#[test]
fn a_perigee_below_the_surface_is_refused() {
    let mut m = mission("exo/case-09.ron");
    m.target = TargetSpec::Mode43 {
        semi_major_axis_m: (R0_M - 400e3) / 0.9,
        eccentricity: 0.1,
        inclination_rad: 51.6_f64.to_radians(),
    };
    let d = diagnose(&m);
    assert!(
        matches!(d.unreachable[0], Unreachable::TargetBelowSurface { altitude_m, .. } if (altitude_m + 400e3).abs() < 1.0),
        "{d:?}"
    );
}

#[test]
fn thrust_below_weight_and_a_sub_g_limit_cannot_lift_off() {
    let mut m = mission("endo/x33-i51.6.ron");
    m.initial_mass_kg *= 3.0;
    m.constraints.axial_accel_max_m_s2 = Some(9.0);
    let d = diagnose(&m);
    assert!(d.unreachable.iter().any(|u| matches!(u, Unreachable::CannotLiftOff { .. })), "{d:?}");
    assert!(
        d.unreachable
            .iter()
            .any(|u| matches!(u, Unreachable::AccelerationLimitBelowGravity { .. })),
        "{d:?}"
    );
}

/// The X-33 mission on a heavier stack whose core alone lifts `core_tw` × its weight, with
/// a strap-on pair of 2 × 2 MN lit `ignition_s` after lift-off (0: at lift-off; later: air-lit,
/// its trace 0 N until then).
fn with_strap_ons(core_tw: f64, ignition_s: f64) -> MissionConfig {
    use ascent_models::propulsion::{
        CurveInterpolation, CurveMassFlow, Propulsion, ThrustCurve, ThrustCurveParams,
    };
    use ascent_models::vehicle::{BoosterDrop, BoosterGroup, Stage, Vehicle};
    let mut m = mission("endo/x33-i51.6.ron");
    let mut params = m.model.params().clone();
    let mut s0 = params.stages[0].params().clone();
    let (times_s, thrust) = if ignition_s > 0.0 {
        (vec![0.0, ignition_s, ignition_s + 0.5, ignition_s + 60.0], vec![0.0, 0.0, 2e6, 0.0])
    } else {
        (vec![0.0, 0.5, 60.0], vec![0.0, 2e6, 0.0])
    };
    let motor = ThrustCurve::new(ThrustCurveParams {
        times_s,
        vacuum_thrust_newton: thrust,
        mass_flow: CurveMassFlow::ConstantIsp { vacuum_isp_s: 260.0 },
        nozzle_exit_area_m2: 0.0,
        g0_m_s2: 9.80665,
        interpolation: CurveInterpolation::Linear,
    })
    .unwrap();
    s0.boosters = vec![BoosterGroup {
        name: "strap-on".into(),
        count: 2,
        propellant_mass_kg: motor.total_propellant_kg(),
        propulsion: Propulsion::Solid(motor),
        inert_mass_kg: 5_000.0,
        drop: BoosterDrop::AtBurnout,
        ignition_delay_s: 0.0,
    }];
    // Dry mass so that the core's sea-level thrust is core_tw × the lift-off weight.
    let with_boosters = Vehicle::new({
        let mut p = params.clone();
        p.stages[0] = Stage::new(s0.clone()).unwrap();
        p
    })
    .unwrap();
    let core_sl = m.model.summary().stages[0].sea_level_thrust_at_ignition_newton;
    let target_mass = core_sl / (core_tw * ascent_models::earth::G0_STANDARD_M_S2);
    s0.dry_mass_kg += target_mass - with_boosters.liftoff_mass_kg();
    params.stages[0] = Stage::new(s0).unwrap();
    m.model = Vehicle::new(params).unwrap();
    m.initial_mass_kg = m.model.liftoff_mass_kg();
    assert!((m.initial_mass_kg - target_mass).abs() < 1e-6);
    m
}

/// Strap-ons lit at lift-off count in the lift-off T/W; the same strap-ons lit in the air
/// (30 s after lift-off) do not: a core with T/W 0.8 cannot lift off although core and
/// strap-ons together would lift 0.8 + 4 MN/W.
#[test]
fn air_lit_strap_ons_do_not_count_at_lift_off() {
    let cannot = |m: &MissionConfig| {
        diagnose(m).unreachable.iter().find_map(|u| match u {
            Unreachable::CannotLiftOff { thrust_to_weight } => Some(*thrust_to_weight),
            _ => None,
        })
    };
    let ground = with_strap_ons(0.8, 0.0);
    let tw_ground = liftoff_thrust_to_weight(&ground).unwrap();
    let weight = ground.initial_mass_kg * ascent_models::earth::G0_STANDARD_M_S2;
    assert!((tw_ground - (0.8 + 4e6 / weight)).abs() < 1e-9, "{tw_ground}");
    assert!(tw_ground > 1.0);
    assert_eq!(cannot(&ground), None);
    let air = with_strap_ons(0.8, 30.0);
    let tw_air = liftoff_thrust_to_weight(&air).unwrap();
    assert!((tw_air - 0.8).abs() < 1e-9, "air-lit strap-ons counted: {tw_air}");
    assert!((cannot(&air).unwrap() - 0.8).abs() < 1e-9);
    let text = Unreachable::CannotLiftOff { thrust_to_weight: tw_air }.to_string();
    assert!(text.contains("0.800") && text.contains("peak of the first 1 s"), "{text}");
    // The upper stage never counts: the X-33 mission's vehicle is one stage; Ares I's J-2X
    // (2.1 MN) is not in its lift-off figure (the SRB's first-second peak over 0.9 Mt).
    let ares = mission("ares-i-iss.ron");
    let s = ares.model.summary();
    let srb = s.stages[0].sea_level_thrust_at_ignition_newton;
    let tw = liftoff_thrust_to_weight(&ares).unwrap();
    let w = ares.initial_mass_kg * ascent_models::earth::G0_STANDARD_M_S2;
    assert!((tw - srb / w).abs() < 1e-12 && tw > 1.0, "{tw}");
}

#[test]
fn a_final_mass_below_the_empty_stack_is_a_violation() {
    let m = mission("exo/case-09.ron");
    let empty = empty_mass_kg(&m, 1);
    assert!((empty - (1270.0 + 544.31)).abs() < 1e-6, "{empty}");
    let facts = ResultFacts {
        stage_index: 1,
        final_mass_kg: 87.5,
        lowest_altitude: Some((90e3, 0.0)),
        insertion_error: None,
    };
    let v = check_result(&m, &facts, &InsertionTolerance::standard());
    assert!(!v.feasible());
    assert!((v.propellant_margin_kg - (87.5 - empty)).abs() < 1e-9);
    assert!(v.reason().unwrap().contains("not enough propellant"), "{:?}", v.reason());
    let ok = ResultFacts { final_mass_kg: 2000.0, ..facts };
    assert!(check_result(&m, &ok, &InsertionTolerance::standard()).feasible());
}

#[test]
fn a_trajectory_below_the_surface_and_a_missed_target_are_violations() {
    let m = mission("exo/case-09.ron");
    let errors = InsertionErrors { dr_m: Some(-400e3), ..InsertionErrors::default() };
    let facts = ResultFacts {
        stage_index: 1,
        final_mass_kg: 2000.0,
        lowest_altitude: lowest_altitude(
            [
                (0.0, Vector3::new(R0_M + 90e3, 0.0, 0.0)),
                (5.0, Vector3::new(R0_M - 400e3, 0.0, 0.0)),
            ],
            &Earth::WGS84,
        ),
        insertion_error: Some(&errors),
    };
    let v = check_result(&m, &facts, &InsertionTolerance::standard());
    assert_eq!(v.violations.len(), 2, "{v:?}");
    assert!(matches!(v.violations[0], Violation::BelowSurface { t_s, .. } if t_s == 5.0));
    assert!(matches!(v.violations[1], Violation::TargetMissed { quantity: "r", .. }));
}
