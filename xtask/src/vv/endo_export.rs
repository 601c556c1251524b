//! `cargo xtask vv endo-export [--out FILE]`: writes the open-loop problems of the three §6.2
//! missions, as our endo solver sees them, to one JSON file for the independent CasADi + IPOPT
//! cross-check (`xtask/crosscheck/endo_x33.py`; default `target/crosscheck/endo-model.json`).
//!
//! The file carries the *model* only: constants, the initial state after the vertical rise,
//! the prescribed throttle/mass schedule, the terminal targets, and the atmosphere (US-76 ρ, p,
//! speed of sound) and aerodynamic tables (C_A and C_N / sin α of the Rust interpolant) sampled
//! on fine grids for smooth B-spline interpolation in CasADi. Our FD results are added under
//! `fd` for the comparison table, and the FD nodes with the Rust acceleration V' at each
//! (`fd_nodes`) for the collocation code's *model check* (its own dynamics evaluated at the same
//! points); the collocation solver never uses them as a guess.

use super::endo::{MISSIONS, problem, solve_cold};
use super::endo_model::EndoProblem;
use ascent_models::atmosphere::{Atmosphere, Us76};
use serde_json::{Value, json};
use std::path::PathBuf;

fn grid(pieces: &[(f64, f64, f64)]) -> Vec<f64> {
    let mut v = Vec::new();
    for &(a, b, step) in pieces {
        let n = ((b - a) / step).round() as usize;
        for i in 0..n {
            v.push(a + step * i as f64);
        }
    }
    if let Some(&(_, b, _)) = pieces.last() {
        v.push(b);
    }
    v
}

/// Altitude grid of the atmosphere export, m.
pub fn altitude_grid() -> Vec<f64> {
    grid(&[(-500.0, 100_000.0, 25.0), (100_000.0, 300_000.0, 250.0)])
}

/// Mach grid of the aero export.
pub fn mach_grid() -> Vec<f64> {
    grid(&[(0.0, 3.0, 0.02), (3.0, 10.0, 0.1), (10.0, 30.0, 0.5)])
}

/// Signed α grid of the aero export, rad (C_A even, C_N / sin α even).
pub fn alpha_grid_rad() -> Vec<f64> {
    grid(&[(-45.0, 45.0, 0.5)]).into_iter().map(f64::to_radians).collect()
}

fn v3(v: &nalgebra::Vector3<f64>) -> Value {
    json!([v[0], v[1], v[2]])
}

fn mission_json(p: &EndoProblem, with_fd: bool) -> Value {
    let sc = p.model.scales();
    let phase = &p.model.phases()[0];
    let pp = phase.params();
    let t_vac = phase.vacuum_thrust_newton();
    let c = pp.engine.exhaust_velocity_m_s();
    let mdot = pp.throttle * t_vac / c;
    let (t_limit_s, m_limit_kg) = match pp.acceleration_limit_m_s2 {
        Some(a) => {
            let m_s = (pp.throttle * t_vac / a).min(pp.initial_mass_kg);
            ((pp.initial_mass_kg - m_s) / mdot, m_s)
        }
        None => (f64::INFINITY, 0.0),
    };
    let (fd, samples) = if with_fd {
        match solve_cold(p) {
            Ok(s) => {
                // The dynamics at the FD nodes (state, body axis, Rust acceleration) for the
                // collocation code's model check.
                let samples: Vec<Value> = s
                    .nodes
                    .iter()
                    .map(|n| {
                        let a = ascent_endo::costate::state_acceleration_m_s2(
                            &p.model,
                            n.time_s,
                            &n.position_m,
                            &n.velocity_m_s,
                            &n.one_b,
                        );
                        json!({"t_s": n.time_s, "r_m": v3(&n.position_m),
                               "v_m_s": v3(&n.velocity_m_s), "one_b": v3(&n.one_b),
                               "accel_m_s2": v3(&a), "mass_kg": n.mass_kg})
                    })
                    .collect();
                (
                    json!({"t_f_s": s.final_time_s(), "m_f_kg": s.final_mass_kg(),
                           "intervals": p.plan_nodes}),
                    Value::Array(samples),
                )
            }
            Err(e) => (json!({"error": e.to_string()}), Value::Null),
        }
    } else {
        (Value::Null, Value::Null)
    };
    json!({
        "omega_rad_s": v3(&(p.model.omega_nd() / sc.time_s())),
        "north": v3(&p.north),
        "plane_normal": p.plane_normal.as_ref().map(v3),
        "surface_radius_m": p.surface_radius_m,
        "initial": {"time_s": p.initial.time_s, "r_m": v3(&p.initial.position_m),
                    "v_m_s": v3(&p.initial.velocity_m_s)},
        "phase": {"m0_kg": pp.initial_mass_kg, "t_vac_n": t_vac, "c_m_s": c,
                  "exit_area_m2": phase.nozzle_exit_area_m2(), "throttle": pp.throttle,
                  "accel_limit_m_s2": pp.acceleration_limit_m_s2,
                  "t_limit_s": t_limit_s, "m_limit_kg": m_limit_kg,
                  "s_ref_m2": pp.aero.reference_area_m2()},
        "q_alpha_limit_pa_rad": p.q_alpha_limit_pa_rad,
        "target": {"r_m": p.r_star * sc.length_m(), "v_m_s": p.v_star * sc.speed_m_s(),
                   "i_rad": p.inclination_rad, "raan_rad": p.raan_rad},
        "dry_mass_kg": p.dry_mass_kg,
        "fd": fd,
        "fd_nodes": samples,
    })
}

/// Builds the export (with our FD results when `with_fd`).
pub fn build(with_fd: bool) -> anyhow::Result<Value> {
    let root = super::workspace_root();
    let mut missions = serde_json::Map::new();
    let mut first: Option<EndoProblem> = None;
    for name in MISSIONS {
        let p = problem(&root, name)?;
        missions.insert(name.to_string(), mission_json(&p, with_fd));
        first.get_or_insert(p);
    }
    let p = first.ok_or_else(|| anyhow::anyhow!("no missions"))?;
    let sc = p.model.scales();
    let atm = Us76::new();
    let alt = altitude_grid();
    let samples: Vec<_> = alt.iter().map(|&h| atm.sample(h)).collect();
    let aero = &p.model.phases()[0].params().aero;
    let mach = mach_grid();
    let alpha = alpha_grid_rad();
    let mut c_a = Vec::with_capacity(mach.len());
    let mut c_n_over_sin = Vec::with_capacity(mach.len());
    for &m in &mach {
        let mut ra = Vec::with_capacity(alpha.len());
        let mut rn = Vec::with_capacity(alpha.len());
        for &a in &alpha {
            let co = aero.coefficients(m, a.abs());
            ra.push(co.c_a);
            rn.push(if a.abs() < 1e-12 { co.dc_n_dalpha } else { co.c_n / a.abs().sin() });
        }
        c_a.push(ra);
        c_n_over_sin.push(rn);
    }
    Ok(json!({
        "schema": 1,
        "generated_by": "cargo xtask vv endo-export",
        "scales": {"length_m": sc.length_m(), "time_s": sc.time_s(), "speed_m_s": sc.speed_m_s(),
                   "mu_m3_s2": sc.mu_m3_s2()},
        "atmosphere": {
            "alt_m": alt,
            "density_kg_m3": samples.iter().map(|s| s.density_kg_m3).collect::<Vec<_>>(),
            "pressure_pa": samples.iter().map(|s| s.pressure_pa).collect::<Vec<_>>(),
            "speed_of_sound_m_s": samples.iter().map(|s| s.speed_of_sound_m_s).collect::<Vec<_>>(),
        },
        "aero": {"mach": mach, "alpha_rad": alpha, "c_a": c_a, "c_n_over_sin_alpha": c_n_over_sin},
        "missions": missions,
    }))
}

/// The command.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let root = super::workspace_root();
    let mut out = root.join("target/crosscheck/endo-model.json");
    let mut with_fd = true;
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => {
                out = PathBuf::from(it.next().ok_or_else(|| anyhow::anyhow!("--out needs a path"))?)
            }
            "--no-fd" => with_fd = false,
            other => anyhow::bail!("vv endo-export: unknown argument `{other}`"),
        }
    }
    let v = build(with_fd)?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&out, serde_json::to_string(&v)?)?;
    println!("vv endo-export: wrote {}", out.display());
    Ok(())
}
