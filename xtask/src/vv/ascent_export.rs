//! `cargo xtask vv ascent-export [--out FILE]`: writes the two §12 lift-off-to-orbit problems
//! (Ares I, `fixtures/missions/ares-i-iss.ron`; the two-stage RLV, `fixtures/missions/rlv-mc.ron`)
//! as the project's config loader builds them, to one JSON file for the independent CasADi +
//! IPOPT cross-check `xtask/crosscheck/ascent_collocation.py` (default
//! `target/crosscheck/ascent-model.json`).
//!
//! The file carries the *model* only, sampled from the Rust types so that the Python side uses
//! the same numbers and tables (it reuses no Rust code):
//! - the Earth constants (WGS-84 μ and ω_E, `ascent_frames::Earth::WGS84`; the exported missions
//!   are refused unless they fly WGS-84),
//!   the pad's ECI position at lift-off (ECI frozen at lift-off, X through Greenwich rotated by
//!   the mission's θ₀, §3.1) and its geocentric radius R_site (the atmosphere's altitude is
//!   |r| − R_site, the sphere through the pad, as `setup::endo` uses), the launch azimuth of
//!   the target inclination (§3.2 eq. (1), the mission's branch);
//! - per stage: dry mass, propellant, burn time, staging event and coast; per engine group: the
//!   count, vacuum thrust, I_sp, g₀, exit area and mass flow (liquid), or the solid motor's
//!   tabulated T_vac(t) and ṁ(t) after the file's `ToStageImpulse` scaling (the
//!   `ThrustCurve` accessors) with its interpolation; the stage's aero reference area and
//!   C_A(M, α), C_N(M, α)/sin α sampled on a (Mach, signed α) grid from the Rust interpolant;
//! - the US-76 density, pressure and speed of sound on an altitude grid (−0.5 to 300 km:
//!   the RLV's 200 km target above R₀ is ≈ 205 km above the pad sphere);
//! - the payload, the vertical rise, the |q α| limits and the target as the config code turns
//!   it into radii (altitudes above R₀ = 6 378 137 m, the WGS-84 a of the missions' Earth) and, for Mode 51,
//!   the orbit normal of `ascent_frames::launch::orbit_normal_eci` (Ω in the lift-off ECI
//!   frame).

use super::endo_export::{altitude_grid, mach_grid};
use ascent_frames::LaunchSite;
use ascent_frames::geodesy::{dcm_eci_ecef_from_angle, earth_rotation_eci_rad_s};
use ascent_frames::launch::orbit_normal_eci;
use ascent_models::aero::AeroData;
use ascent_models::atmosphere::{Atmosphere, Us76};
use ascent_models::propulsion::Propulsion;
use ascent_sim::config::{InitialState, MissionConfig, TargetSpec, load_mission_file};
use serde_json::{Value, json};
use std::path::PathBuf;

/// The two §12 missions: (key in the JSON, file under the workspace root).
pub const MISSIONS: [(&str, &str); 2] =
    [("ares-i", "fixtures/missions/ares-i-iss.ron"), ("rlv", "fixtures/missions/rlv-mc.ron")];

/// Signed α grid of this export, rad: −90° to 90° every 0.5° (the upper stages fly large α in
/// near vacuum; the Rust tables are clamped beyond their last α and the samples show it).
fn alpha_grid_rad() -> Vec<f64> {
    (0..=360).map(|i| (-90.0 + 0.5 * f64::from(i)).to_radians()).collect()
}

fn v3(v: &nalgebra::Vector3<f64>) -> Value {
    json!([v[0], v[1], v[2]])
}

/// C_A and C_N / sin α (dC_N/dα at α = 0) on the Mach × signed-α grid, `[mach][alpha]`.
fn aero_json(aero: &AeroData) -> Value {
    let mach = mach_grid();
    let alpha = alpha_grid_rad();
    let mut c_a = Vec::with_capacity(mach.len());
    let mut c_ns = Vec::with_capacity(mach.len());
    for &m in &mach {
        let (mut ra, mut rn) = (Vec::with_capacity(alpha.len()), Vec::with_capacity(alpha.len()));
        for &a in &alpha {
            let co = aero.coefficients(m, a.abs());
            ra.push(co.c_a);
            rn.push(if a.abs() < 1e-12 { co.dc_n_dalpha } else { co.c_n / a.abs().sin() });
        }
        c_a.push(ra);
        c_ns.push(rn);
    }
    json!({"s_ref_m2": aero.reference_area_m2(), "mach": mach, "alpha_rad": alpha,
           "definition": "c_a[i][j] = C_A(mach[i], |alpha[j]|); c_n_over_sin_alpha[i][j] = \
               C_N(mach[i], |alpha[j]|) / sin|alpha[j]| (dC_N/dalpha at alpha = 0), so \
               C_N = c_n_over_sin_alpha sin|alpha| (ascent_models::aero::AeroData::coefficients)",
           "c_a": c_a, "c_n_over_sin_alpha": c_ns})
}

fn stages_json(mission: &MissionConfig) -> anyhow::Result<Vec<Value>> {
    let model = &mission.model;
    let mut out = Vec::new();
    for (k, stage) in model.stages().iter().enumerate() {
        anyhow::ensure!(
            stage.boosters().is_empty() && stage.jettisons().is_empty(),
            "stage {k}: boosters/jettisons are not exported"
        );
        let mut engines = Vec::new();
        for g in stage.engines() {
            engines.push(match &g.propulsion {
                Propulsion::Liquid(e) => {
                    let eta = e.nominal_throttle();
                    json!({"kind": "liquid", "name": g.name, "count": g.count,
                           "thrust_vac_n": e.vacuum_thrust_newton(), "isp_vac_s": e.vacuum_isp_s(),
                           "g0_m_s2": e.g0_m_s2(), "exit_area_m2": e.nozzle_exit_area_m2(),
                           "nominal_throttle": eta, "mass_flow_kg_s": e.mass_flow_kg_s(eta)})
                }
                Propulsion::Solid(c) => {
                    json!({"kind": "solid", "name": g.name, "count": g.count,
                           "interpolation": format!("{:?}", c.interpolation()),
                           "time_s": c.times_s(),
                           "thrust_vac_n": c.vacuum_thrust_table_newton(),
                           "mass_flow_kg_s": c.mass_flow_table_kg_s(),
                           "g0_m_s2": c.g0_m_s2(), "exit_area_m2": c.nozzle_exit_area_m2(),
                           "isp_vac_s": c.effective_vacuum_isp_s(),
                           "burn_time_s": c.burn_time_s(),
                           "total_impulse_n_s": c.total_impulse_newton_s(),
                           "total_propellant_kg": c.total_propellant_kg()})
                }
            });
        }
        out.push(json!({
            "name": stage.name(),
            "dry_mass_kg": stage.dry_mass_kg(),
            "propellant_kg": stage.propellant_mass_kg(),
            "ignition_mass_kg": model.ignition_mass_kg(k),
            "burn_time_s": stage.burn_time_s(),
            "staging_time_s": stage.staging_time_s(),
            "staging": format!("{:?}", stage.staging()),
            "coast_after": format!("{:?}", stage.coast_after()),
            "engines": engines,
            "aero": stage.aero().map(aero_json),
        }));
    }
    Ok(out)
}

fn target_json(mission: &MissionConfig, mu: f64) -> anyhow::Result<Value> {
    let r0 = json!({"R0_m": mission.earth.earth.equatorial_radius_m,
        "definition": "target altitudes are above R0 = the mission Earth's equatorial radius \
        (WGS-84 a): r = R0 + altitude_m"});
    Ok(match mission.target {
        TargetSpec::EndoFour { radius_m, speed_m_s, inclination_rad, flight_path_angle_rad } => {
            json!({"kind": "EndoFour", "r_m": radius_m, "v_m_s": speed_m_s,
                   "i_rad": inclination_rad, "gamma_rad": flight_path_angle_rad, "altitude": r0,
                   "constraints": "|r| = r*, |V| = V*, r.V = r* V* sin(gamma*), \
                                   (r x V).1_z = |r x V| cos(i*) (report §6.1 eqs. (2)-(4))"})
        }
        TargetSpec::Mode51 { semi_major_axis_m: a, eccentricity: e, inclination_rad, raan_rad } => {
            let rp = a * (1.0 - e);
            json!({"kind": "Mode51", "a_m": a, "e": e, "r_m": rp,
                   "v_m_s": (mu * (1.0 + e) / rp).sqrt(), "gamma_rad": 0.0,
                   "i_rad": inclination_rad, "raan_rad": raan_rad,
                   "orbit_normal_eci": v3(&orbit_normal_eci(inclination_rad, raan_rad)),
                   "altitude": r0,
                   "raan_definition": "Omega in the ECI frame frozen at lift-off (X through \
                       Greenwich rotated by theta0); 1_h = (sin O sin i, -cos O sin i, cos i), \
                       ascent_frames::launch::orbit_normal_eci (report §9 eq. (14))",
                   "constraints": "perigee insertion: |r| = a(1-e), |V| = sqrt(mu(1+e)/(a(1-e))), \
                       r.V = 0, r.1_h = 0, V.1_h = 0 (report §9.5)"})
        }
        _ => {
            anyhow::bail!("{}: target {} is not exported", mission.name, mission.target.mode_name())
        }
    })
}

fn mission_json(mission: &MissionConfig) -> anyhow::Result<Value> {
    // The collocation scripts read one Earth (the file's top-level block, WGS-84).
    if mission.earth.earth != ascent_frames::Earth::WGS84 {
        anyhow::bail!("{}: the export supports WGS-84 missions only", mission.name);
    }
    let mu = mission.earth.earth.mu_m3_s2;
    let rot = dcm_eci_ecef_from_angle(mission.earth_rotation_angle_rad(0.0));
    let r_eci = rot.apply(&mission.site.site.position_ecef_m());
    let inertial = LaunchSite::from_ecef(&r_eci)?;
    let incl = mission
        .target
        .inclination_rad()
        .ok_or_else(|| anyhow::anyhow!("{}: target without an inclination", mission.name))?;
    let azimuth = inertial.launch_azimuth_rad(incl, mission.launch_branch)?;
    let InitialState::OnPad { vertical_rise_s } = mission.initial_state else {
        anyhow::bail!("{}: not an on-pad start", mission.name)
    };
    let (state, t0) = mission.initial_eci_state()?;
    let c = &mission.constraints;
    Ok(json!({
        "name": mission.name,
        "file": mission.file.display().to_string(),
        "site": {"name": mission.site.name, "r_eci_m": v3(&r_eci), "radius_m": r_eci.norm(),
                 "geocentric_latitude_rad": inertial.geocentric_latitude_rad(),
                 "inertial_longitude_rad": inertial.longitude_rad(),
                 "earth_rotation_angle_at_liftoff_rad": mission.earth_rotation_angle_at_liftoff_rad},
        "initial": {"time_s": t0, "r_m": v3(&state.r_m), "v_m_s": v3(&state.v_m_s)},
        "launch_azimuth_rad": azimuth,
        "launch_branch": format!("{:?}", mission.launch_branch),
        "vertical_rise_s": vertical_rise_s,
        "liftoff_mass_kg": mission.initial_mass_kg,
        "payload_kg": mission.model.payload_mass_kg(),
        "enforce_last_stage_propellant": mission.enforce_last_stage_propellant,
        "stages": stages_json(mission)?,
        "q_alpha_limit_pa_rad": c.q_alpha_max_n_rad_m2,
        "q_alpha_limit_with_winds_pa_rad": c.q_alpha_max_with_winds_n_rad_m2,
        "q_max_pa": c.q_max_pa,
        "axial_accel_max_m_s2": c.axial_accel_max_m_s2,
        "phase_switch": format!("{:?}", mission.phases.endo_exo_switch),
        "target": target_json(mission, mu)?,
    }))
}

/// Builds the export.
pub fn build() -> anyhow::Result<Value> {
    let root = super::workspace_root();
    let mut missions = serde_json::Map::new();
    for (key, file) in MISSIONS {
        let m = load_mission_file(&root.join(file)).map_err(|e| anyhow::anyhow!("{file}: {e}"))?;
        missions.insert(key.to_string(), mission_json(&m)?);
    }
    let atm = Us76::new();
    let alt = altitude_grid();
    let samples: Vec<_> = alt.iter().map(|&h| atm.sample(h)).collect();
    Ok(json!({
        "schema": 1,
        "generated_by": "cargo xtask vv ascent-export",
        "earth": {"mu_m3_s2": ascent_models::earth::MU_M3_S2,
                  "omega_eci_rad_s": v3(&earth_rotation_eci_rad_s()),
                  "equatorial_radius_m": ascent_frames::wgs84::EQUATORIAL_RADIUS_M,
                  "g0_m_s2": ascent_models::earth::G0_STANDARD_M_S2},
        "atmosphere": {
            "model": "US-76 (ascent_models::atmosphere::Us76), altitude = |r| - R_site",
            "alt_m": alt,
            "density_kg_m3": samples.iter().map(|s| s.density_kg_m3).collect::<Vec<_>>(),
            "pressure_pa": samples.iter().map(|s| s.pressure_pa).collect::<Vec<_>>(),
            "speed_of_sound_m_s": samples.iter().map(|s| s.speed_of_sound_m_s).collect::<Vec<_>>(),
        },
        "missions": missions,
    }))
}

/// The command.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let root = super::workspace_root();
    let mut out = root.join("target/crosscheck/ascent-model.json");
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--out" => {
                out = PathBuf::from(it.next().ok_or_else(|| anyhow::anyhow!("--out needs a path"))?)
            }
            other => anyhow::bail!("vv ascent-export: unknown argument `{other}`"),
        }
    }
    let v = build()?;
    if let Some(dir) = out.parent() {
        std::fs::create_dir_all(dir)?;
    }
    std::fs::write(&out, serde_json::to_string(&v)?)?;
    println!("vv ascent-export: wrote {}", out.display());
    Ok(())
}
