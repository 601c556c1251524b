//! Atmospheric flight: a vertical rise with drag through US-76 has a max-q and a drag loss,
//! the back-pressure loss is applied, a crosswind changes α and the zero-sideslip roll, qα is
//! recorded, and an open-loop pitch-over-and-hold flies end to end through the guidance seam.

use super::support::{Scripted, drag_only, liquid, stage_params, vehicle};
use crate::flight::open_loop::{FixedDirection, PitchProgram};
use crate::flight::{
    CutoffCause, Environment, EventKind, FlightOutcome, FlightResult, FlightSpec, Guidance,
    InitialState, LaunchFrames, SimOptions, SimTime, simulate,
};
use ascent_frames::LaunchSite;
use ascent_models::atmosphere::Us76;
use ascent_models::vehicle::Vehicle;
use ascent_models::wind::WindProfile;
use nalgebra::Vector3;

/// US-76 sea-level pressure, Pa (NOAA-S/T 76-1562).
const P0_PA: f64 = 101_325.0;

fn ksc() -> LaunchSite {
    // LC-39A, geodetic 28.6083° N, 80.6041° W (public coordinates), ellipsoid height 0.
    LaunchSite::from_geodetic(28.6083_f64.to_radians(), (-80.6041_f64).to_radians(), 0.0).unwrap()
}

fn sounding_rocket(with_aero: bool) -> Vehicle {
    let mut s = stage_params("booster", 2500.0, 7000.0, liquid(1.5e5, 300.0, 0.1));
    s.aero = with_aero.then(|| drag_only(0.5, 3.0));
    vehicle(vec![s], 500.0)
}

fn fly_from_pad(
    v: &Vehicle,
    env: &Environment,
    frames: Option<LaunchFrames>,
    g: &mut dyn Guidance,
) -> FlightResult {
    let site = ksc();
    let spec = FlightSpec {
        vehicle: v,
        environment: env,
        initial: InitialState::on_pad(&site),
        options: SimOptions { time_limit: SimTime::from_secs(400), ..SimOptions::standard() },
        frames,
        initial_command: None,
    };
    simulate(&spec, g).unwrap()
}

fn vertical() -> FixedDirection {
    FixedDirection {
        u_eci: ksc().position_eci_m(0.0).normalize(),
        throttle: 1.0,
        cutoff_at_s: None,
    }
}

#[test]
fn vertical_rise_through_us76_has_max_q_and_a_drag_loss() {
    let env = Environment::with_atmosphere(Box::new(Us76::new()));
    let res = fly_from_pad(&sounding_rocket(true), &env, None, &mut vertical());
    assert_eq!(
        res.outcome,
        FlightOutcome::LastStageBurnout { cause: CutoffCause::PropellantDepleted }
    );
    let s = &res.trajectory.samples;
    // Back-pressure loss at lift-off: T = T_vac − p_a A_e (§4.4 eq. (13)).
    assert!(
        (s[0].thrust_newton - (1.5e5 - P0_PA * 0.1)).abs() < 1e-6,
        "lift-off thrust {}",
        s[0].thrust_newton
    );
    assert!((s[0].axial_accel_m_s2 - s[0].thrust_newton / 10_000.0).abs() < 1e-9);
    // q rises from 0, peaks, and falls off (max-q), and the peak tracker agrees with the samples.
    let (i_max, max) = s.iter().enumerate().max_by(|a, b| a.1.q_pa.total_cmp(&b.1.q_pa)).unwrap();
    assert!(i_max > 5 && i_max + 5 < s.len(), "max-q at sample {i_max} of {}", s.len());
    assert!(s[i_max / 2].q_pa < max.q_pa && s.last().unwrap().q_pa < 0.1 * max.q_pa);
    assert!(res.peaks.max_q_pa >= max.q_pa && res.peaks.max_q_pa < 1.01 * max.q_pa);
    for w in s[..i_max].windows(2) {
        assert!(w[1].q_pa >= w[0].q_pa, "q not rising before max-q at {}", w[1].t_s);
    }
    for w in s[i_max..].windows(2) {
        assert!(w[1].q_pa <= w[0].q_pa, "q not falling after max-q at {}", w[1].t_s);
    }
    assert!(
        max.mach > 0.5 && max.geodetic_alt_m > 3000.0,
        "max-q at Mach {} / {} m",
        max.mach,
        max.geodetic_alt_m
    );
    // Drag loss: the same flight without aero data is faster at burnout; the difference is close
    // to ∫ A/m dt (trapezoid over the 1 s samples; the trajectories differ slightly, so 25 %).
    let clean = fly_from_pad(&sounding_rocket(false), &env, None, &mut vertical());
    let loss = clean.final_state.v_eci_m_s.norm() - res.final_state.v_eci_m_s.norm();
    let integral: f64 = s
        .windows(2)
        .map(|w| {
            let drag = |x: &crate::flight::TrajectorySample| {
                x.thrust_newton / x.mass_kg - x.axial_accel_m_s2
            };
            0.5 * (drag(&w[0]) + drag(&w[1])) * (w[1].t_s - w[0].t_s)
        })
        .sum();
    assert!(loss > 10.0, "drag loss {loss} m/s");
    assert!(
        (loss - integral).abs() < 0.25 * integral,
        "drag loss {loss} m/s vs ∫A/m dt = {integral} m/s"
    );
    eprintln!(
        "vertical rise: max q {:.0} Pa at {:.0} s (Mach {:.2}), drag loss {loss:.1} m/s",
        max.q_pa, max.t_s, max.mach
    );
}

fn frames() -> LaunchFrames {
    LaunchFrames {
        site: ksc(),
        azimuth_rad: 90_f64.to_radians(),
        body_frame: ascent_frames::RollConvention::HeadsUp,
    }
}

fn program() -> PitchProgram {
    PitchProgram::pitch_over_and_hold(&frames(), 8.0, 25.0, 70_f64.to_radians(), 1.0).unwrap()
}

#[test]
fn a_crosswind_changes_alpha_and_the_zero_sideslip_roll() {
    let calm_env = Environment::with_atmosphere(Box::new(Us76::new()));
    // 40 m/s wind toward the north (across the eastward launch plane) between 2 and 20 km.
    let alt = vec![0.0, 2000.0, 5000.0, 15_000.0, 20_000.0, 30_000.0];
    let north = vec![0.0, 10.0, 40.0, 40.0, 10.0, 0.0];
    let wind = WindProfile::from_east_north(alt, vec![0.0; 6], north).unwrap();
    let windy_env =
        Environment { wind: Some(wind), ..Environment::with_atmosphere(Box::new(Us76::new())) };
    let v = sounding_rocket(true);
    let calm = fly_from_pad(&v, &calm_env, Some(frames()), &mut program());
    let windy = fly_from_pad(&v, &windy_env, Some(frames()), &mut program());
    let at = |r: &FlightResult, t: f64| *r.trajectory.samples.iter().find(|s| s.t_s == t).unwrap();
    let (c, w) = (at(&calm, 40.0), at(&windy, 40.0));
    assert!(
        c.geodetic_alt_m > 2500.0 && c.geodetic_alt_m < 15_000.0,
        "altitude {} m at 40 s",
        c.geodetic_alt_m
    );
    // Same commanded body axis (a function of time), so the same pitch and yaw…
    let (pc, pw) = (c.pitch_yaw_roll.unwrap(), w.pitch_yaw_roll.unwrap());
    assert!((pc.pitch_rad - pw.pitch_rad).abs() < 1e-12 && (pc.yaw_rad - pw.yaw_rad).abs() < 1e-12);
    // …but the wind tilts V_r out of the launch plane: another α and another roll.
    assert!(
        (c.alpha_rad - w.alpha_rad).abs() > 0.5_f64.to_radians(),
        "α calm {} windy {}",
        c.alpha_rad,
        w.alpha_rad
    );
    assert!(
        (pc.roll_rad - pw.roll_rad).abs() > 5_f64.to_radians(),
        "roll calm {} windy {}",
        pc.roll_rad,
        pw.roll_rad
    );
    // In calm air the eastward launch stays nearly in its plane: roll near 0 (heads-up) or π;
    // not exactly, since V_r = V − ω_E × r leaves the inertial launch plane as the Earth turns
    // (measured 0.7° at 40 s).
    assert!(pc.roll_rad.sin().abs() < 0.05, "calm roll {}", pc.roll_rad);
    eprintln!(
        "crosswind at 40 s: alpha {:.3}° -> {:.3}°, roll {:.3}° -> {:.3}°",
        c.alpha_rad.to_degrees(),
        w.alpha_rad.to_degrees(),
        pc.roll_rad.to_degrees(),
        pw.roll_rad.to_degrees()
    );
    for s in windy.trajectory.samples.iter().chain(&calm.trajectory.samples) {
        assert!((s.q_alpha_pa_rad - s.q_pa * s.alpha_rad).abs() <= 1e-9 * s.q_pa.max(1.0));
    }
    assert!(windy.peaks.max_q_alpha_pa_rad > 0.0);
}

/// Heads-down (§4.3 eq. (4)) is the heads-up body frame rolled by 180°: the same trajectory
/// (3-DOF), the same pitch and yaw in both frames, both rolls 180° away, α and qα of opposite
/// sign; in calm air pitched over due east the NED roll reads ≈ 0° heads-up and ≈ ±180°
/// heads-down, and the NED yaw ≈ 90° (east).
#[test]
fn heads_down_rolls_the_recorded_body_frame_by_180_deg_and_nothing_else() {
    use ascent_frames::RollConvention;
    let wind = WindProfile::from_east_north(
        vec![0.0, 2000.0, 5000.0, 15_000.0, 20_000.0, 30_000.0],
        vec![0.0; 6],
        vec![0.0, 10.0, 40.0, 40.0, 10.0, 0.0],
    )
    .unwrap();
    let env =
        Environment { wind: Some(wind), ..Environment::with_atmosphere(Box::new(Us76::new())) };
    let v = sounding_rocket(true);
    let down_frames = LaunchFrames { body_frame: RollConvention::HeadsDown, ..frames() };
    let up = fly_from_pad(&v, &env, Some(frames()), &mut program());
    let down = fly_from_pad(&v, &env, Some(down_frames), &mut program());
    assert_eq!(up.trajectory.samples.len(), down.trajectory.samples.len());
    assert_eq!(up.peaks, down.peaks);
    let wrap = |a: f64| {
        (a + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU) - std::f64::consts::PI
    };
    let mut n_checked = 0;
    for (u, d) in up.trajectory.samples.iter().zip(&down.trajectory.samples) {
        assert_eq!(
            (u.t_s, u.r_eci_m, u.v_eci_m_s, u.mass_kg),
            (d.t_s, d.r_eci_m, d.v_eci_m_s, d.mass_kg)
        );
        assert_eq!(u.alpha_rad, -d.alpha_rad, "t {}", u.t_s);
        assert_eq!(u.q_alpha_pa_rad, -d.q_alpha_pa_rad);
        let (pu, pd) = (u.pitch_yaw_roll.unwrap(), d.pitch_yaw_roll.unwrap());
        let (nu, nd) = (u.yaw_pitch_roll_ned.unwrap(), d.yaw_pitch_roll_ned.unwrap());
        if nu.pitch_rad.cos() < 1e-3 || pu.yaw_rad.cos() < 1e-3 {
            continue; // gimbal lock: the vertical rise
        }
        assert!(
            (pu.pitch_rad - pd.pitch_rad).abs() < 1e-9 && (pu.yaw_rad - pd.yaw_rad).abs() < 1e-9
        );
        assert!(
            (nu.pitch_rad - nd.pitch_rad).abs() < 1e-9 && (nu.yaw_rad - nd.yaw_rad).abs() < 1e-9
        );
        assert!((wrap(pu.roll_rad - pd.roll_rad).abs() - std::f64::consts::PI).abs() < 1e-9);
        assert!((wrap(nu.roll_rad - nd.roll_rad).abs() - std::f64::consts::PI).abs() < 1e-9);
        n_checked += 1;
    }
    assert!(n_checked > 20, "{n_checked} samples past the vertical rise");
    // Calm air, pitched over due east (the program's 70° hold at 40 s): NED yaw ≈ 90°.
    let calm_env = Environment::with_atmosphere(Box::new(Us76::new()));
    let calm_up = fly_from_pad(&v, &calm_env, Some(frames()), &mut program());
    let calm_down = fly_from_pad(&v, &calm_env, Some(down_frames), &mut program());
    let at = |r: &FlightResult, t: f64| *r.trajectory.samples.iter().find(|s| s.t_s == t).unwrap();
    let (u, d) = (at(&calm_up, 40.0), at(&calm_down, 40.0));
    let (nu, nd) = (u.yaw_pitch_roll_ned.unwrap(), d.yaw_pitch_roll_ned.unwrap());
    assert!((nu.yaw_rad.to_degrees() - 90.0).abs() < 1.0, "NED yaw {}", nu.yaw_rad.to_degrees());
    assert!(nu.pitch_rad > 0.0 && nu.pitch_rad < 89_f64.to_radians());
    assert!(nu.roll_rad.abs() < 0.05, "heads-up NED roll {}", nu.roll_rad);
    assert!((nd.roll_rad.abs() - std::f64::consts::PI).abs() < 0.05, "heads-down {}", nd.roll_rad);
}

#[test]
fn pitch_over_and_hold_flies_end_to_end() {
    let mut s1 = stage_params("first", 2500.0, 7000.0, liquid(1.5e5, 300.0, 0.1));
    s1.aero = Some(drag_only(0.5, 3.0));
    let mut s2 = stage_params("second", 300.0, 1200.0, liquid(2.0e4, 340.0, 0.0));
    s2.aero = Some(drag_only(0.3, 1.0));
    let v = vehicle(vec![s1, s2], 100.0);
    let env = Environment::with_atmosphere(Box::new(Us76::new()));
    let hold = 70_f64.to_radians();
    let res = fly_from_pad(&v, &env, Some(frames()), &mut program());
    let kinds: Vec<EventKind> = res.events.iter().map(|e| e.kind).collect();
    let depleted = CutoffCause::PropellantDepleted;
    assert_eq!(
        kinds,
        vec![
            EventKind::Start,
            EventKind::Ignition { stage: 0 },
            EventKind::Cutoff { stage: 0, cause: depleted },
            EventKind::Staging { stage: 0 },
            EventKind::Ignition { stage: 1 },
            EventKind::Cutoff { stage: 1, cause: depleted },
            EventKind::End,
        ]
    );
    assert_eq!(res.outcome, FlightOutcome::LastStageBurnout { cause: depleted });
    for s in res.trajectory.samples.iter().filter(|s| s.t_s >= 25.0) {
        let a = s.pitch_yaw_roll.unwrap();
        // §3.5: nose elevation above the site's horizontal plane is 90° + θ (ψ = 0).
        assert!(
            (a.pitch_rad - (hold - core::f64::consts::FRAC_PI_2)).abs() < 1e-9,
            "pitch {} at {}",
            a.pitch_rad,
            s.t_s
        );
        assert!(a.yaw_rad.abs() < 1e-9 && s.u_plumbline.unwrap().y.abs() < 1e-9);
        let ned = s.yaw_pitch_roll_ned.unwrap();
        assert!(
            (ned.yaw_rad - 90_f64.to_radians()).abs() < 0.5_f64.to_radians(),
            "heading {}",
            ned.yaw_rad
        );
    }
    for s in res.trajectory.samples.iter().filter(|s| s.t_s <= 8.0) {
        assert!(s.pitch_yaw_roll.unwrap().pitch_rad.abs() < 1e-9, "vertical rise pitch");
    }
    // Invariants: mass never increases, the body axis is a unit vector.
    for w in res.trajectory.samples.windows(2) {
        assert!(w[1].mass_kg <= w[0].mass_kg, "mass increased at {}", w[1].t_s);
        assert!((w[1].u_eci.norm() - 1.0).abs() < 1e-12);
    }
    let last = res.trajectory.samples.last().unwrap();
    assert!(last.geodetic_alt_m > 50_000.0, "burnout altitude {} m", last.geodetic_alt_m);
    // Scripted and library guidances are interchangeable behind the seam.
    let mut p = program();
    let mut scripted = Scripted(move |t: f64, n: &_, s: &_| p.update(t, n, s));
    let again = fly_from_pad(&v, &env, Some(frames()), &mut scripted);
    assert_eq!(again.final_state, res.final_state);
    let _ = Vector3::<f64>::zeros();
}
