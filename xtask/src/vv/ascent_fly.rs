//! `cargo xtask vv ascent-fly --replay FILE [--out FILE]`: flies the optimal body-axis programs
//! of the independent §12 collocation (`xtask/crosscheck/ascent_collocation.py --replay-out`)
//! open loop through the Rust 100 Hz simulator (`ascent_sim::flight::simulate`), so that the
//! Python dynamics can be checked against the Rust model they claim to reproduce (default output
//! `target/crosscheck/ascent-fly.json`).
//!
//! The flight: the mission's vehicle (`ascent_sim::config`, staging at burn-out, no coast, no
//! hold-down) from the pad state at lift-off, inverse-square gravity of WGS-84 μ, US-76 with the
//! altitude over the sphere through the pad (`AltitudeModel::Spherical`, R_site), calm, nominal
//! aerodynamics; the body axis follows the collocation's 1_b(t) samples (nodes and midpoints,
//! the rise included) as one polyline, η = 1, cut-off at the collocation's t_f. The ground-impact
//! altitude is lowered to −100 m: the Ares I stack sinks a few centimetres under the SRB's
//! ignition ramp (there is no hold-down), which the standard 0 m would end as an impact.
//! Reported per case: the final state and mass at t_f, peak q and |q α| of the simulator.

use super::ascent_export::MISSIONS;
use ascent_frames::LaunchSite;
use ascent_frames::geodesy::dcm_eci_ecef_from_angle;
use ascent_models::atmosphere::Us76;
use ascent_sim::config::load_mission_file;
use ascent_sim::flight::{
    AltitudeModel, Command, DirectionLaw, Environment, FlightSpec, Guidance, GuidanceFailure,
    InitialState, NavState, SimOptions, SimTime, VehicleStatus, simulate,
};
use nalgebra::Vector3;
use serde_json::{Value, json};
use std::path::PathBuf;

/// The replayed program: a polyline of body axes and the cut-off instant.
struct Replay {
    times_s: Vec<f64>,
    directions_eci: Vec<Vector3<f64>>,
    cutoff_s: f64,
}

impl Guidance for Replay {
    fn update(
        &mut self,
        _t_s: f64,
        _nav: &NavState,
        _vehicle: &VehicleStatus,
    ) -> Result<Command, GuidanceFailure> {
        let law = DirectionLaw::Polyline {
            times_s: self.times_s.clone(),
            directions_eci: self.directions_eci.clone(),
        };
        Ok(Command::burn(law, 1.0).with_cutoff_at(self.cutoff_s))
    }
}

fn num(v: &Value, key: &str) -> anyhow::Result<f64> {
    v[key].as_f64().ok_or_else(|| anyhow::anyhow!("replay: `{key}` is not a number"))
}

fn fly_case(name: &str, case: &Value) -> anyhow::Result<Value> {
    let key = case["mission"].as_str().ok_or_else(|| anyhow::anyhow!("{name}: no mission"))?;
    let (_, file) = MISSIONS
        .iter()
        .find(|(k, _)| *k == key)
        .ok_or_else(|| anyhow::anyhow!("{name}: unknown mission `{key}`"))?;
    let root = super::workspace_root();
    let mission =
        load_mission_file(&root.join(file)).map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
    let rot = dcm_eci_ecef_from_angle(mission.earth_rotation_angle_rad(0.0));
    let site = LaunchSite::from_ecef(&rot.apply(&mission.site.site.position_ecef_m()))?;
    let (state, _) = mission.initial_eci_state()?;
    let samples =
        case["samples"].as_array().ok_or_else(|| anyhow::anyhow!("{name}: no samples"))?;
    let mut times_s = Vec::with_capacity(samples.len());
    let mut directions_eci = Vec::with_capacity(samples.len());
    for s in samples {
        let row: Vec<f64> =
            s.as_array().map(|a| a.iter().filter_map(Value::as_f64).collect()).unwrap_or_default();
        anyhow::ensure!(row.len() == 4, "{name}: a sample is not [t, bx, by, bz]");
        times_s.push(row[0]);
        directions_eci.push(Vector3::new(row[1], row[2], row[3]));
    }
    let t_f = num(case, "t_f_s")?;
    let mut guidance = Replay { times_s, directions_eci, cutoff_s: t_f };
    let mut env = Environment::with_atmosphere(Box::new(Us76::new()));
    env.altitude = AltitudeModel::Spherical { radius_m: site.radius_m() };
    let mut options = SimOptions::standard();
    options.impact_altitude_m = -100.0;
    options.sample_period = None;
    let spec = FlightSpec {
        vehicle: &mission.model,
        environment: &env,
        initial: InitialState {
            time: SimTime::ZERO,
            r_eci_m: state.r_m,
            v_eci_m_s: state.v_m_s,
            stage_index: 0,
        },
        options,
        frames: None,
        initial_command: None,
    };
    let res = simulate(&spec, &mut guidance)?;
    let f = &res.final_state;
    let v3 = |v: &Vector3<f64>| json!([v[0], v[1], v[2]]);
    let r_c = case["r_f_m"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect());
    let v_c = case["v_f_m_s"].as_array().map(|a| a.iter().filter_map(Value::as_f64).collect());
    let diff = |c: Option<Vec<f64>>, x: &Vector3<f64>| {
        c.filter(|c| c.len() == 3).map(|c| (Vector3::new(c[0], c[1], c[2]) - x).norm())
    };
    Ok(json!({
        "outcome": res.outcome.to_string(),
        "t_s": f.t_s,
        "stage_index": f.stage_index,
        "r_eci_m": v3(&f.r_eci_m),
        "v_eci_m_s": v3(&f.v_eci_m_s),
        "mass_kg": f.mass_kg,
        "collocation_m_f_kg": num(case, "m_f_kg")?,
        "d_mass_kg": f.mass_kg - num(case, "m_f_kg")?,
        "d_pos_vs_collocation_m": diff(r_c, &f.r_eci_m),
        "d_vel_vs_collocation_m_s": diff(v_c, &f.v_eci_m_s),
        "peak_q_pa": res.peaks.max_q_pa,
        "peak_q_alpha_pa_rad": res.peaks.max_q_alpha_pa_rad,
        "steps": res.counters.n_steps,
    }))
}

/// The command.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let root = super::workspace_root();
    let mut replay = root.join("target/crosscheck/ascent-replay.json");
    let mut out = root.join("target/crosscheck/ascent-fly.json");
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut path = || -> anyhow::Result<PathBuf> {
            Ok(PathBuf::from(it.next().ok_or_else(|| anyhow::anyhow!("{a} needs a path"))?))
        };
        match a.as_str() {
            "--replay" => replay = path()?,
            "--out" => out = path()?,
            other => anyhow::bail!("vv ascent-fly: unknown argument `{other}`"),
        }
    }
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&replay)?)?;
    let cases = v["cases"]
        .as_object()
        .ok_or_else(|| anyhow::anyhow!("{}: no `cases`", replay.display()))?;
    let mut results = serde_json::Map::new();
    for (name, case) in cases {
        let r = fly_case(name, case)?;
        println!(
            "vv ascent-fly: {name}: {}, m = {:.2} kg (collocation {:+.3} kg), |dr| = {:.2} m, \
             |dv| = {:.4} m/s",
            r["outcome"].as_str().unwrap_or("?"),
            r["mass_kg"].as_f64().unwrap_or(f64::NAN),
            r["d_mass_kg"].as_f64().unwrap_or(f64::NAN),
            r["d_pos_vs_collocation_m"].as_f64().unwrap_or(f64::NAN),
            r["d_vel_vs_collocation_m_s"].as_f64().unwrap_or(f64::NAN),
        );
        results.insert(name.clone(), r);
    }
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    let doc = json!({"schema": 1, "generated_by": "cargo xtask vv ascent-fly", "cases": results});
    std::fs::write(&out, serde_json::to_string_pretty(&doc)?)?;
    println!("vv ascent-fly: wrote {}", out.display());
    Ok(())
}
