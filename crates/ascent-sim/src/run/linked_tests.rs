//! Tests of the closed-loop flights from lift-off to orbit through staging (report §10, §12).

use super::*;
use crate::config::load_mission_file;
use std::path::PathBuf;

fn mission(name: &str) -> crate::config::MissionConfig {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/missions").join(name);
    load_mission_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// Ares I from the pad: the SRB's trace starts at 0 N, so the stack is held down until thrust
/// exceeds weight and never goes below the pad; the linked guidance flies the SRB with the
/// |α_t q| ≤ 500 psf-deg limit, stages at the SRB burnout and the exo guidance inserts on the
/// Table 18 conditions with no failed cycle, seamlessly across the hand-over.
#[test]
fn ares_i_flies_from_the_pad_to_orbit_through_staging() {
    let m = mission("ares-i-nominal.ron");
    assert_eq!(crate::setup::mission_kind(&m), crate::setup::MissionKind::Linked);
    let r = fly(&m, &FlyOptions::standard()).unwrap();
    assert!(r.inserted && r.verdict.feasible(), "{:?} {:?}", r.outcome, r.verdict);
    assert_eq!(r.guidance.n_failures, 0);
    let e = &r.insertion_error;
    assert!(e.dr_m.unwrap().abs() < 1.0 && e.dv_m_s.unwrap().abs() < 0.1, "{e:?}");
    assert!(e.dfpa_rad.unwrap().abs().to_degrees() < 0.01, "{e:?}");
    assert!(e.di_rad.unwrap().abs().to_degrees() < 1e-3, "{e:?}");
    let limit = r.limits.q_alpha_max_pa_rad.unwrap();
    assert!(r.peaks.max_q_alpha_pa_rad <= limit * 1.001, "{}", r.peaks.max_q_alpha_pa_rad);
    let linked = r.linked.unwrap();
    assert!((linked.junction_time_s - 125.0).abs() < 1e-6, "{}", linked.junction_time_s);
    assert!(linked.handover_plan_continuity_rad.to_degrees() < 0.05, "{linked:?}");
    // Two stages flown: the SRB to its burnout, then the J-2X to cut-off.
    assert_eq!(r.arcs.len(), 2, "{:?}", r.arcs);
    let lowest = r.trajectory.samples.iter().map(|s| s.geodetic_alt_m).fold(f64::MAX, f64::min);
    let pad = r.trajectory.samples[0].geodetic_alt_m;
    assert!(lowest >= pad - 1e-3, "sank below the pad: {lowest} < {pad}");
    // The plan is the closed loop's first linked cycle (the same state, the same solve), and
    // its insertion holds in the guidance model to the solvers' tolerance.
    let p = plan(&m, &FlyOptions::standard()).unwrap().linked().expect("a linked plan");
    assert_eq!(Some(p.final_mass_kg), linked.first_linked_final_mass_kg);
    assert!(p.verdict.feasible(), "{:?}", p.verdict);
    assert!(p.insertion_error.dr_m.unwrap().abs() < 1e-3, "{:?}", p.insertion_error);
    assert_eq!(p.junction_stage, 0);
    assert!((p.junction_time_s - 125.0).abs() < 1e-6);
    assert_eq!(p.arcs.len(), 2, "{:?}", p.arcs);
    assert!((p.final_mass_kg - r.final_mass_kg).abs() / r.final_mass_kg < 2e-3);
    let t = p.table().unwrap();
    let times = t.values(crate::output::names::T_S).unwrap();
    assert!(times.windows(2).all(|w| w[1] > w[0]), "table times increase");
    assert!((times[times.len() - 1] - p.insertion_time_s).abs() < 1e-6);
}

/// The same mission without the constraint flies a higher |α_t q| and delivers more mass: the
/// constraint's penalty is positive and small (report §12.2.2: ≈ 0.9 %).
#[test]
fn ares_i_constraint_costs_a_little_mass() {
    let c = fly(&mission("ares-i-nominal.ron"), &FlyOptions::standard()).unwrap();
    let u = fly(&mission("ares-i-unconstrained.ron"), &FlyOptions::standard()).unwrap();
    assert!(c.inserted && u.inserted);
    let penalty = (u.final_mass_kg - c.final_mass_kg) / u.final_mass_kg;
    assert!(penalty > 0.0 && penalty < 0.02, "penalty {penalty}");
    assert!(u.peaks.max_q_alpha_pa_rad > 5.0 * c.peaks.max_q_alpha_pa_rad);
}

/// The RLV with its junction at a fixed time 20 s before the first-stage burnout
/// (`AtTime(time_since_launch_s: 130)`): the exo part starts with the rest of stage 0's burn,
/// the exo guidance takes over at τ₁ without a staging, and the flight inserts with no failed
/// cycle; the guidance is continuous across the hand-over (the first exo command is the
/// direction the last linked plan had for that instant), the raw command changes by the
/// endo attitude's allowance for the air the exo model ignores (≈ 1.2° at 130 s), and the
/// delivered mass is within 0.5 % of the burnout junction's.
#[test]
fn rlv_flies_a_time_junction_inside_the_first_stage() {
    use crate::config::settings::SwitchDto;
    let nominal = mission("rlv-nominal.ron");
    let mut m = nominal.clone();
    m.phases.endo_exo_switch = SwitchDto::AtTime { time_since_launch_s: 130.0 };
    let r = fly(&m, &FlyOptions::standard()).unwrap();
    assert!(r.inserted && r.verdict.feasible(), "{:?} {:?}", r.outcome, r.verdict);
    assert_eq!(r.guidance.n_failures, 0);
    let e = &r.insertion_error;
    assert!(e.dr_m.unwrap().abs() < 1.0 && e.dv_m_s.unwrap().abs() < 0.1, "{e:?}");
    let l = r.linked.unwrap();
    assert_eq!(l.junction_stage, 0);
    assert!((l.junction_time_s - 130.0).abs() < 1e-9, "{l:?}");
    assert!((l.handover_s.unwrap() - 130.0).abs() < 1e-6, "{l:?}");
    assert!(l.handover_plan_continuity_rad.to_degrees() < 0.1, "{l:?}");
    assert!(l.handover_attitude_jump_rad.to_degrees() < 2.0, "{l:?}");
    let base = fly(&nominal, &FlyOptions::standard()).unwrap();
    let rel = (r.final_mass_kg - base.final_mass_kg).abs() / base.final_mass_kg;
    assert!(rel < 5e-3, "{} vs {}", r.final_mass_kg, base.final_mass_kg);
}

/// A time junction inside a solid stage (the Ares I SRB), or too close to a burnout, is refused
/// with the reason; the burnout junction of the same vehicle is accepted.
#[test]
fn time_junctions_the_exo_arcs_cannot_fly_are_refused() {
    use crate::config::settings::SwitchDto;
    let mut m = mission("ares-i-nominal.ron");
    m.phases.endo_exo_switch = SwitchDto::AtTime { time_since_launch_s: 100.0 };
    let e = crate::setup::linked_setup(&m, None).unwrap_err().to_string();
    assert!(e.contains("solid motors") && e.contains("AtTime"), "{e}");
    let mut r = mission("rlv-nominal.ron");
    r.phases.endo_exo_switch = SwitchDto::AtTime { time_since_launch_s: 148.0 };
    let e = crate::setup::linked_setup(&r, None).unwrap_err().to_string();
    assert!(e.contains("at least 5 s"), "{e}");
    r.phases.endo_exo_switch = SwitchDto::AtTime { time_since_launch_s: 3.0 };
    let e = crate::setup::linked_setup(&r, None).unwrap_err().to_string();
    assert!(e.contains("vertical rise"), "{e}");
    r.phases.endo_exo_switch = SwitchDto::AtTime { time_since_launch_s: 100.0 };
    let s = crate::setup::linked_setup(&r, None).unwrap();
    assert_eq!((s.junction_stage, s.exo_stage_offset()), (0, 0));
}

/// The RLV of `rlv-nominal.ron` to the other terminal sets of `ascent-modes` after the link
/// (§9): Mode 31 (a, e, i; insertion point free) and Mode 41 (with the node) into a slightly
/// elliptic orbit of 200 km perigee (a circle leaves their insertion point undefined:
/// `CircularDegenerate`), Mode 43 (insertion at perigee) into a slightly elliptic orbit, Mode 44 (insertion
/// at apogee, 200 km) and general element targeting with the argument of perigee (a, e, i, Ω,
/// ω; the insertion point free). Each inserts with no failed cycle and meets its own elements
/// (Mode 51, the Table 15 target, is the nominal flight).
#[test]
fn rlv_links_to_other_terminal_sets() {
    use crate::config::{ElementTargets, TargetSpec};
    let r0 = ascent_models::earth::EQUATORIAL_RADIUS_M;
    let base = mission("rlv-nominal.ron");
    let i = 49.1_f64.to_radians();
    let raan = (-107.5_f64).to_radians();
    let (rp, e) = (r0 + 200e3, 0.01);
    let a = rp / (1.0 - e);
    let mut mode43 = base.clone();
    mode43.target =
        TargetSpec::Mode43 { semi_major_axis_m: a, eccentricity: e, inclination_rad: i };
    let mut elements = base.clone();
    elements.target = TargetSpec::Elements(ElementTargets {
        semi_major_axis_m: Some(a),
        eccentricity: Some(e),
        inclination_rad: Some(i),
        raan_rad: Some(raan),
        arg_perigee_rad: Some(60.0_f64.to_radians()),
        ..ElementTargets::default()
    });
    let mut mode31 = base.clone();
    mode31.target =
        TargetSpec::Mode31 { semi_major_axis_m: a, eccentricity: e, inclination_rad: i };
    let mut mode41 = base.clone();
    mode41.target = TargetSpec::Mode41 {
        semi_major_axis_m: a,
        eccentricity: e,
        inclination_rad: i,
        raan_rad: raan,
    };
    let mut mode44 = base.clone();
    let e44 = 0.005;
    mode44.target = TargetSpec::Mode44 {
        semi_major_axis_m: (r0 + 200e3) / (1.0 + e44),
        eccentricity: e44,
        inclination_rad: i,
    };
    for m in [mode31, mode41, mode43, mode44, elements] {
        let r = fly(&m, &FlyOptions::standard()).unwrap();
        assert!(
            r.inserted && r.verdict.feasible(),
            "{}: {:?} {:?}",
            m.target.mode_name(),
            r.outcome,
            r.verdict
        );
        assert_eq!(r.guidance.n_failures, 0, "{}", m.target.mode_name());
        let err = &r.insertion_error;
        assert!(err.da_m.unwrap().abs() < 5.0, "{}: {err:?}", m.target.mode_name());
        assert!(err.de.unwrap().abs() < 1e-5, "{}: {err:?}", m.target.mode_name());
        assert!(err.di_rad.unwrap().abs().to_degrees() < 1e-3, "{}: {err:?}", m.target.mode_name());
        if let Some(dw) = err.dargp_rad {
            assert!(dw.abs().to_degrees() < 0.05, "{err:?}");
        }
        if let Some(dn) = err.draan_rad {
            assert!(dn.abs().to_degrees() < 1e-3, "{}: {err:?}", m.target.mode_name());
        }
        if let TargetSpec::Mode44 { .. } = m.target {
            let nu = r.insertion.elements.unwrap().true_anomaly_rad.to_degrees();
            assert!(
                (nu.rem_euclid(360.0) - 180.0).abs() < 0.05,
                "Mode 44 inserts at apogee: ν {nu}"
            );
        }
    }
}

/// A J-2X 0.5 % stronger than the guidance's model (≈ 2σ of Table 19): with the cut-off
/// re-predicted from the sensed acceleration in the terminal hold the insertion speed stays on
/// target; with the held cut-off the extra thrust over the 10 s hold becomes a speed error of
/// the order of 1 m/s (the Ares I Monte Carlo's failure mode, docs/monte-carlo.md). With the
/// held steering as planned (no terminal steering correction) the same thrust leaves metres
/// of radius error; with the correction, millimetres.
#[test]
fn the_sensed_cutoff_absorbs_a_thrust_dispersion_the_guidance_is_not_told() {
    use crate::config::monte_carlo::{DispersionParameter, DispersionScale};
    use crate::monte_carlo::{DrawnDispersion, dispersed_vehicle};
    let m = mission("ares-i-nominal.ron");
    let draws = [DrawnDispersion {
        parameter: DispersionParameter::ThrustVac(1),
        scale: DispersionScale::Relative,
        delta: 0.005,
    }];
    let flown = FlownDispersions {
        vehicle: Some(dispersed_vehicle(&m.model, &draws).unwrap()),
        ..FlownDispersions::NOMINAL
    };
    let fly_with = |sensed, steering| {
        let options = FlyOptions {
            exo_sensed_cutoff: sensed,
            exo_terminal_steering: steering,
            ..FlyOptions::standard()
        };
        fly_dispersed(&m, &options, None, &flown).unwrap()
    };
    let sensed = fly_with(true, true);
    assert!(sensed.inserted && sensed.verdict.feasible(), "{:?}", sensed.verdict);
    let e = &sensed.insertion_error;
    assert!(e.dv_m_s.unwrap().abs() < 0.05, "sensed cut-off: {e:?}");
    assert!(e.dr_m.unwrap().abs() < 0.05, "terminal steering: {e:?}");
    assert!(e.dfpa_rad.unwrap().abs().to_degrees() < 1e-4, "terminal steering: {e:?}");
    let planned = fly_with(true, false);
    let dr_planned = planned.insertion_error.dr_m.unwrap();
    assert!(dr_planned.abs() > 1.0, "held steering: Δr {dr_planned} m");
    let held = fly_with(false, false);
    let dv_held = held.insertion_error.dv_m_s.unwrap();
    assert!(dv_held.abs() > 0.5, "held cut-off: ΔV {dv_held} m/s");
}

/// The state of `linked_cycle_state` is the flight's own just before its cycle: running that
/// cycle reproduces the one the flight records there (the next state's record), and after
/// `replace_last_linked_solution` restores the warm start, running it again gives the same
/// solution.
#[test]
fn linked_cycle_state_runs_the_flights_own_cycle() {
    use crate::flight::Guidance;
    let m = mission("ares-i-nominal.ron");
    let opts = FlyOptions::standard();
    let mut at = linked_cycle_state(&m, &opts, 20.0).unwrap();
    assert_eq!(at.t_s, 20.0);
    assert_eq!(at.guidance.atmospheric_cycles().last().map(|c| c.t_s), Some(19.0));
    let next = linked_cycle_state(&m, &opts, 21.0).unwrap();
    let flown = *next.guidance.atmospheric_cycles().last().unwrap();
    assert_eq!(flown.t_s, 20.0);
    let prev = at.guidance.last_linked_solution().unwrap().clone();
    let rerun = |g: &mut crate::guidance::linked::LinkedGuidance| {
        g.update(at.t_s, &at.nav, &at.status).unwrap();
        let rec = *g.atmospheric_cycles().last().unwrap();
        let sol = g.replace_last_linked_solution(Some(prev.clone())).unwrap();
        (rec, sol)
    };
    let (first, sol_1) = rerun(&mut at.guidance);
    let (second, sol_2) = rerun(&mut at.guidance);
    let flown_sol = next.guidance.last_linked_solution().unwrap();
    for (rec, sol) in [(first, &sol_1), (second, &sol_2)] {
        assert_eq!(rec.kind, flown.kind);
        assert_eq!(rec.n_iterations, flown.n_iterations);
        assert_eq!(rec.cutoff_s, flown.cutoff_s);
        assert_eq!(sol.final_mass_kg(), flown_sol.final_mass_kg());
        assert_eq!(sol.endo.unknowns_nd(), flown_sol.endo.unknowns_nd());
    }
}

/// The Delta III benchmark (`delta-iii.ron`): six ground-lit boosters dropped at 75.2 s, three
/// air-lit ones from 75.2 s to 150.4 s, stage 1 to 261 s. The simulator fires the air-lit
/// group at its delay, the guidance models every booster interval as its own endo phase
/// (`setup::stage_pieces`) and the flight reaches the element set (a, e, i, Ω, ω) with no
/// failed cycle and a final mass near the benchmark's published optimum (≈ 7530 kg, with no
/// vertical rise; docs/vv/ascent.md compares it).
#[test]
fn delta_iii_flies_ground_lit_and_air_lit_boosters_to_its_element_set() {
    use crate::flight::EventKind;
    let m = mission("delta-iii.ron");
    // The benchmark's own Earth, from the site file: a sphere of 6,378,145 m, μ = 3.986012e14.
    assert_eq!(m.earth.origin, crate::config::earth::EarthOrigin::Site);
    assert_eq!(m.earth.earth.mu_m3_s2, 3.986012e14);
    assert!((m.site.site.radius_m() - 6_378_145.0).abs() < 1e-6);
    let r = fly(&m, &FlyOptions::standard()).unwrap();
    assert!(r.inserted && r.verdict.feasible(), "{:?} {:?}", r.outcome, r.verdict);
    assert_eq!(r.guidance.n_failures, 0);
    let at = |kind: EventKind| r.events.iter().find(|e| e.kind == kind).map(|e| e.t_s);
    let ign = at(EventKind::BoosterIgnition { stage: 0, group: 1 }).unwrap();
    let drop0 = at(EventKind::BoosterDrop { stage: 0, group: 0 }).unwrap();
    let drop1 = at(EventKind::BoosterDrop { stage: 0, group: 1 }).unwrap();
    assert!((ign - 75.2).abs() < 0.01 && (drop0 - 75.2).abs() < 0.01, "{ign} {drop0}");
    assert!((drop1 - 150.4).abs() < 0.01, "{drop1}");
    let e = &r.insertion_error;
    assert!(e.da_m.unwrap().abs() < 1000.0 && e.de.unwrap().abs() < 1e-5, "{e:?}");
    assert!(e.di_rad.unwrap().abs().to_degrees() < 1e-3, "{e:?}");
    assert!(e.draan_rad.unwrap().abs().to_degrees() < 1e-3, "{e:?}");
    assert!(e.dargp_rad.unwrap().abs().to_degrees() < 0.01, "{e:?}");
    assert!(r.final_mass_kg > 7400.0 && r.final_mass_kg < 7600.0, "{}", r.final_mass_kg);
    let linked = r.linked.unwrap();
    assert!((linked.junction_time_s - 261.0).abs() < 1e-6, "{}", linked.junction_time_s);
}

/// The RLV with its junction at 40 km above R₀ (`rlv-altitude-junction.ron`): the first cycle
/// finds that stage 0 reaches the altitude and when; every cycle re-predicts τ₁ from its own
/// solution. The plan's solution is at 40 km at its τ₁, the flight inserts with no failed cycle
/// and no cold restart after the first, the flown trajectory crosses 40 km within a second of
/// the last τ₁, and the delivered mass is within 0.5 % of the burnout junction's. Ares I cannot
/// hold an altitude junction (a solid first stage, then the last stage): refused at set-up.
#[test]
fn rlv_flies_an_altitude_junction_and_ares_i_refuses_one() {
    use crate::config::settings::SwitchDto;
    let m = mission("rlv-altitude-junction.ron");
    let p = plan(&m, &FlyOptions::standard()).unwrap().linked().expect("a linked plan");
    let r0 = ascent_frames::wgs84::EQUATORIAL_RADIUS_M;
    let h_tau1 = p.junction.r_eci_m.norm() - r0;
    assert!((h_tau1 - 40_000.0).abs() < 10.0, "plan altitude at τ₁ {h_tau1}");
    assert_eq!(p.junction_stage, 0);
    let r = fly(&m, &FlyOptions::standard()).unwrap();
    assert!(r.inserted && r.verdict.feasible(), "{:?} {:?}", r.outcome, r.verdict);
    assert_eq!(r.guidance.n_failures, 0);
    assert!(r.guidance.n_cold <= 2, "{:?}", r.guidance);
    let linked = r.linked.clone().unwrap();
    let crossing = r
        .trajectory
        .samples
        .iter()
        .find(|s| s.r_eci_m.norm() - r0 >= 40_000.0)
        .map(|s| s.t_s)
        .unwrap();
    assert!((crossing - linked.junction_time_s).abs() < 1.0, "{crossing} vs {linked:?}");
    let burnout = fly(&mission("rlv-nominal.ron"), &FlyOptions::standard()).unwrap();
    assert!((r.final_mass_kg - burnout.final_mass_kg).abs() / burnout.final_mass_kg < 5e-3);
    // 60 km is reached only by the last stage: every cycle fails with that reason, the flight
    // reports each failed cycle and is lost, not inserted.
    let mut high = m.clone();
    high.phases.endo_exo_switch = SwitchDto::AtAltitude { altitude_m: 60_000.0 };
    let lost = fly(&high, &FlyOptions::standard()).unwrap();
    assert!(!lost.inserted);
    assert_eq!(lost.failures.len(), lost.guidance.n_failures);
    assert!(!lost.failures.is_empty());
    assert!(
        lost.failures.iter().all(|f| f.failure.to_string().contains("junction altitude")),
        "{:?}",
        lost.failures
    );
    let mut ares = mission("ares-i-nominal.ron");
    ares.phases.endo_exo_switch = SwitchDto::AtAltitude { altitude_m: 40_000.0 };
    let e = fly(&ares, &FlyOptions::standard()).unwrap_err().to_string();
    assert!(e.contains("AtAltitude") && e.contains("no stage can hold"), "{e}");
}

/// Guidance faults (the adaptive-guidance issue) in both phases of the RLV's linked flight,
/// flown once with every 7th solve cycle failing and once with a burst of 10 consecutive failed
/// solve cycles from t = 60 s (the most consecutive failures a flight tolerates). The vehicle
/// flies the last good solution through each, the next cycle starts warm from it, and both
/// flights insert within the targets with a final mass within 0.5 % of the fault-free one;
/// every failure is an injected one.
#[test]
fn the_rlv_reaches_orbit_through_injected_guidance_faults() {
    let m = mission("rlv-nominal.ron");
    let clean = fly(&m, &FlyOptions::standard()).unwrap();
    let periodic = ascent_link::InjectedFaults { every_k_cycles: Some(7), ..Default::default() };
    let burst = ascent_link::InjectedFaults {
        burst_start_s: Some(60.0),
        burst_cycles: 10,
        ..Default::default()
    };
    for (faults, at_least) in [(periodic, 50), (burst, 10)] {
        let options = FlyOptions { injected_faults: Some(faults), ..FlyOptions::standard() };
        let r = fly(&m, &options).unwrap();
        assert!(r.inserted && r.verdict.feasible(), "{faults:?}: {:?} {:?}", r.outcome, r.verdict);
        assert!(
            r.failures
                .iter()
                .all(|f| matches!(f.failure, ascent_link::GuidanceFailure::Injected { .. })),
            "{:?}",
            r.failures
        );
        assert!(r.failures.len() >= at_least, "{faults:?}: {} failures", r.failures.len());
        assert!((r.final_mass_kg - clean.final_mass_kg).abs() / clean.final_mass_kg < 5e-3);
        let e = &r.insertion_error;
        assert!(e.dr_m.unwrap().abs() < 1.0 && e.dv_m_s.unwrap().abs() < 0.1, "{e:?}");
    }
}
