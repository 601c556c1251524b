//! `cargo xtask vv endo [--check]`: the V&V of the endo-atmospheric guidance — open loop, report
//! §6.2 Table 1, and closed loop without wind, §6.3 Table 2 ([`super::endo_closed`]). The three X-33 missions of `fixtures/missions/endo/` are built from their
//! mission files ([`super::endo_model`]) and solved cold (the §5.4 vacuum guess, density
//! continuation, the §6.1 secant on t_f) at the mission's `plan_nodes` (100) intervals, then
//! joined with the report's FD / SOCS / DIDO columns and the independent CasADi + IPOPT
//! collocation optimum (`docs/vv/endo-crosscheck.json`, written by `xtask/crosscheck/`), and
//! written to `docs/vv/endo.{md,json}` — or, with `--check`, compared with the committed JSON
//! ([`super::endo_drift`]).

use super::endo_drift;
use super::endo_markdown;
use super::endo_model::{EndoProblem, Variant, cold_guess, endo_problem, endo_problem_variant};
use super::endo_record::{
    Collocation, DvBudget, EndoVvRecord, Insertion, LaunchMassStudy, Mission, OpenLoop, SCHEMA,
    Start, TABLE1, TargetRow,
};
use ascent_endo::{FinalTimeOptions, Solution, solve_free_final_time};
use ascent_models::atmosphere::{Atmosphere, Us76};
use ascent_sim::config::load_mission_file;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// The three missions of §6.2, in Table 1 order.
pub const MISSIONS: [&str; 3] = ["x33-i51.6", "x33-i28.5", "x33-i51.6-raan-104"];
/// First guess of t_f for the secant search, mission s (one value for all three missions).
pub const T_F_GUESS_S: f64 = ascent_endo::example::T_F_GUESS_S;
/// Target: FD final mass within this fraction of the collocation optimum (issue #4).
pub const COLLOCATION_MASS_TARGET: f64 = 0.002;
/// Target: path constraints met within this fraction of their limits (issue #4).
pub const PATH_TARGET: f64 = 0.01;

/// Options of the command.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Compare with the committed JSON instead of writing.
    pub check: bool,
}

/// Parses the command's arguments.
pub fn parse(args: &[String]) -> anyhow::Result<Options> {
    let mut o = Options { check: false };
    for a in args {
        match a.as_str() {
            "--check" => o.check = true,
            other => anyhow::bail!("vv endo: unknown argument `{other}`"),
        }
    }
    Ok(o)
}

/// The mission file of `name`, relative to the workspace.
pub fn mission_path(name: &str) -> String {
    format!("fixtures/missions/endo/{name}.ron")
}

/// Loads and builds the problem of mission `name`.
pub fn problem(root: &Path, name: &str) -> anyhow::Result<EndoProblem> {
    let m = load_mission_file(&root.join(mission_path(name)))?;
    endo_problem(&m)
}

/// The cold open-loop solve of Table 1.
pub fn solve_cold(p: &EndoProblem) -> Result<Solution, ascent_endo::EndoError> {
    solve_cold_from(p, T_F_GUESS_S)
}

/// The cold solve from a first t_f guess `t_f_guess_s`.
pub fn solve_cold_from(
    p: &EndoProblem,
    t_f_guess_s: f64,
) -> Result<Solution, ascent_endo::EndoError> {
    let guess = cold_guess(p);
    solve_free_final_time(
        &p.model,
        &p.initial,
        p.terminal.as_ref(),
        p.target_energy_nd,
        t_f_guess_s,
        ascent_endo::Start::Cold(&guess),
        &FinalTimeOptions::auto(p.plan_nodes),
    )
}

/// First t_f guesses of the sensitivity solves, offsets from the base t_f (s); the first that
/// converges is kept (the secant is sensitive to its start, crate doc of `ascent-endo`).
pub const STUDY_TF_OFFSETS_S: [f64; 4] = [0.0, -5.0, -10.0, 5.0];

fn solve_variant(root: &Path, base: &Mission, v: &Variant) -> anyhow::Result<Option<Solution>> {
    let m = load_mission_file(&root.join(mission_path(&base.name)))?;
    let p = endo_problem_variant(&m, v)?;
    Ok(STUDY_TF_OFFSETS_S.iter().find_map(|dt| solve_cold_from(&p, base.open_loop.t_f_s + dt).ok()))
}

fn deg(x: f64) -> f64 {
    x.to_degrees()
}

/// Insertion residuals at the last node.
pub fn insertion(p: &EndoProblem, s: &Solution) -> Insertion {
    let sc = p.model.scales();
    let Some(last) = s.nodes.last() else { return Insertion::default() };
    let (r, v) = (last.position_m, last.velocity_m_s);
    let h = r.cross(&v);
    let gamma = (r.dot(&v) / (r.norm() * v.norm())).asin();
    let inc = (h.dot(&p.north) / h.norm()).clamp(-1.0, 1.0).acos();
    let d_raan_deg = p.raan_rad.map(|raan| {
        let h_eci = p.t_ep.transpose() * h;
        let om = h_eci[0].atan2(-h_eci[1]);
        let d = (om - raan + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
            - std::f64::consts::PI;
        deg(d)
    });
    Insertion {
        d_r_m: r.norm() - p.r_star * sc.length_m(),
        d_v_m_s: v.norm() - p.v_star * sc.speed_m_s(),
        d_gamma_deg: deg(gamma),
        d_i_deg: deg(inc - p.inclination_rad),
        d_raan_deg,
    }
}

/// The Δv budget along the nodes (trapezoid rule; record doc).
pub fn budget(p: &EndoProblem, s: &Solution) -> DvBudget {
    let sc = p.model.scales();
    let omega = p.model.omega_nd() / sc.time_s();
    let atm = Us76::new();
    let phase = &p.model.phases()[0];
    let aero = &phase.params().aero;
    let c = phase.params().engine.exhaust_velocity_m_s();
    let rates: Vec<[f64; 3]> = s
        .nodes
        .iter()
        .map(|n| {
            let r = n.position_m;
            let alt = r.norm() - p.surface_radius_m;
            let a = atm.sample(alt);
            let vr = n.velocity_m_s - omega.cross(&r);
            let mach = vr.norm() / a.speed_of_sound_m_s;
            let ca = aero.coefficients(mach, n.alpha_rad).c_a;
            let drag = n.q_pa * aero.reference_area_m2() * ca / n.mass_kg;
            let bp = a.pressure_pa * p.exit_area_m2 / n.mass_kg;
            let g = sc.mu_m3_s2() / r.norm_squared();
            let sin_g = r.dot(&n.velocity_m_s) / (r.norm() * n.velocity_m_s.norm());
            [bp, drag, g * sin_g]
        })
        .collect();
    let mut acc = [0.0; 3];
    for k in 1..s.nodes.len() {
        let dt = s.nodes[k].time_s - s.nodes[k - 1].time_s;
        for i in 0..3 {
            acc[i] += 0.5 * dt * (rates[k][i] + rates[k - 1][i]);
        }
    }
    let (first, last) = (&s.nodes[0], &s.nodes[s.nodes.len() - 1]);
    DvBudget {
        ideal_m_s: c * (first.mass_kg / last.mass_kg).ln(),
        back_pressure_m_s: acc[0],
        axial_aero_m_s: acc[1],
        gravity_m_s: acc[2],
        speed_gain_m_s: last.velocity_m_s.norm() - first.velocity_m_s.norm(),
    }
}

fn open_loop(p: &EndoProblem) -> OpenLoop {
    let clock = std::time::Instant::now();
    let res = solve_cold(p);
    let solve_ms = clock.elapsed().as_secs_f64() * 1e3;
    match res {
        Ok(s) => {
            let max = |f: &dyn Fn(&ascent_endo::NodeSolution) -> f64| {
                s.nodes.iter().map(f).fold(0.0, f64::max)
            };
            OpenLoop {
                converged: true,
                error: None,
                intervals: p.plan_nodes,
                t_f_s: s.final_time_s(),
                m_f_kg: s.final_mass_kg(),
                newton_iterations: s.counters.newton_iterations,
                jacobian_evals: s.counters.jacobian_evals,
                epsilon_steps: s.counters.epsilon_steps,
                epsilon_halvings: s.counters.epsilon_halvings,
                secant_iterations: s.counters.final_time_iterations,
                residual_evals: s.counters.residual_evals,
                residual_norm: s.newton.residual_norm,
                max_q_alpha_pa_rad: max(&|n| n.q_alpha_pa_rad.abs()),
                q_alpha_limited_nodes: s
                    .nodes
                    .iter()
                    .filter(|n| n.alpha_status == ascent_endo::AlphaStatus::QAlphaLimited)
                    .count(),
                max_thrust_accel_m_s2: max(&|n| n.thrust_accel_m_s2),
                max_q_pa: max(&|n| n.q_pa),
                insertion: insertion(p, &s),
                budget: budget(p, &s),
                solve_ms,
            }
        }
        Err(e) => OpenLoop {
            converged: false,
            error: Some(e.to_string()),
            intervals: p.plan_nodes,
            t_f_s: f64::NAN,
            m_f_kg: f64::NAN,
            newton_iterations: 0,
            jacobian_evals: 0,
            epsilon_steps: 0,
            epsilon_halvings: 0,
            secant_iterations: 0,
            residual_evals: 0,
            residual_norm: f64::NAN,
            max_q_alpha_pa_rad: f64::NAN,
            q_alpha_limited_nodes: 0,
            max_thrust_accel_m_s2: f64::NAN,
            max_q_pa: f64::NAN,
            insertion: Insertion::default(),
            budget: DvBudget::default(),
            solve_ms,
        },
    }
}

/// Parses `docs/vv/endo-crosscheck.json` (owned by `xtask/crosscheck/endo_report.py`):
/// `missions[name].{t_f_s, m_f_kg, converged, mesh_check.m_f_kg}`. Lenient: incomplete
/// entries are skipped.
pub fn parse_collocation(text: &str) -> anyhow::Result<BTreeMap<String, Collocation>> {
    let v: Value = serde_json::from_str(text)?;
    let mut out = BTreeMap::new();
    if let Some(ms) = v.get("missions").and_then(Value::as_object) {
        for (name, m) in ms {
            let num = |k: &str| m.get(k).and_then(Value::as_f64);
            let (Some(t_f_s), Some(m_f_kg)) = (num("t_f_s"), num("m_f_kg")) else { continue };
            let fine = m.get("mesh_check").and_then(|c| c.get("m_f_kg")).and_then(Value::as_f64);
            out.insert(
                name.clone(),
                Collocation {
                    t_f_s,
                    m_f_kg,
                    converged: m.get("converged").and_then(Value::as_bool).unwrap_or(false),
                    mesh_delta_m_f_kg: fine.map(|f| (f - m_f_kg).abs()),
                },
            );
        }
    }
    Ok(out)
}

fn target_text(p: &EndoProblem) -> String {
    let alt = (p.r_star * p.model.scales().length_m() - 6_378_137.0) / 1e3;
    match p.raan_rad {
        None => format!("{alt:.1} km circular, i = {:.1}°", deg(p.inclination_rad)),
        Some(o) => {
            format!("{alt:.1} km circular, i = {:.1}°, Ω = {:.0}°", deg(p.inclination_rad), deg(o))
        }
    }
}

/// Launch-mass change of the sensitivity solve, kg.
pub const STUDY_DELTA_KG: f64 = -2000.0;

/// Re-solves the first mission with the launch mass changed by [`STUDY_DELTA_KG`] and
/// extrapolates linearly to the launch mass that gives the report's FD t_f.
fn launch_mass_study(root: &Path, base: &Mission) -> anyhow::Result<Option<LaunchMassStudy>> {
    if !base.open_loop.converged {
        return Ok(None);
    }
    let v = Variant {
        launch_mass_kg: Some(base.launch_mass_kg + STUDY_DELTA_KG),
        ..Default::default()
    };
    let Some(s) = solve_variant(root, base, &v)? else { return Ok(None) };
    let nbp = solve_variant(root, base, &Variant { no_back_pressure: true, ..Default::default() })?
        .map(|s| super::endo_record::TfMf { t_f_s: s.final_time_s(), m_f_kg: s.final_mass_kg() });
    let dtf = (s.final_time_s() - base.open_loop.t_f_s) / STUDY_DELTA_KG;
    let dmf = (s.final_mass_kg() - base.open_loop.m_f_kg) / STUDY_DELTA_KG;
    let dm0 = (base.report.fd.t_f_s - base.open_loop.t_f_s) / dtf;
    Ok(Some(LaunchMassStudy {
        mission: base.name.clone(),
        delta_kg: STUDY_DELTA_KG,
        t_f_s: s.final_time_s(),
        m_f_kg: s.final_mass_kg(),
        dtf_dm0_s_per_kg: dtf,
        dmf_dm0: dmf,
        m0_for_report_tf_kg: base.launch_mass_kg + dm0,
        m_f_at_report_tf_kg: base.open_loop.m_f_kg + dmf * dm0,
        no_back_pressure: nbp,
    }))
}

/// Runs the three missions and builds the record; with `check`, the told ≠ flown table flies
/// [`super::endo_closed::TOLD_CHECK_PAIRS`] only.
pub fn build(check: bool) -> anyhow::Result<EndoVvRecord> {
    let clock = std::time::Instant::now();
    let root = super::workspace_root();
    let cc_path = root.join("docs/vv/endo-crosscheck.json");
    let colloc = if cc_path.exists() {
        parse_collocation(&std::fs::read_to_string(&cc_path)?)?
    } else {
        BTreeMap::new()
    };
    let mut missions = Vec::new();
    for (name, row) in TABLE1 {
        let p = problem(&root, name)?;
        let ol = open_loop(&p);
        eprintln!(
            "{name}: {} t_f {:.3} s, m_f {:.1} kg, {} Newton it ({} Jacobians), {} eps steps, \
             {} secant, {:.0} ms",
            if ol.converged { "ok" } else { "FAILED" },
            ol.t_f_s,
            ol.m_f_kg,
            ol.newton_iterations,
            ol.jacobian_evals,
            ol.epsilon_steps,
            ol.secant_iterations,
            ol.solve_ms
        );
        let sc = p.model.scales();
        let omega = p.model.omega_nd() / sc.time_s();
        let r0 = p.initial.position_m;
        missions.push(Mission {
            name: name.into(),
            file: mission_path(name),
            target: target_text(&p),
            launch_mass_kg: p.launch_mass_kg,
            dry_mass_kg: p.dry_mass_kg,
            thrust_vac_newton: p.model.phases()[0].vacuum_thrust_newton(),
            exit_area_m2: p.exit_area_m2,
            q_alpha_limit_pa_rad: p.q_alpha_limit_pa_rad.unwrap_or(f64::NAN),
            accel_limit_m_s2: p.accel_limit_m_s2.unwrap_or(f64::NAN),
            start: Start {
                time_s: p.initial.time_s,
                altitude_m: r0.norm() - p.surface_radius_m,
                speed_rel_m_s: (p.initial.velocity_m_s - omega.cross(&r0)).norm(),
                mass_kg: p.model.mass_throttle(p.initial.time_s).0,
            },
            open_loop: ol,
            report: row,
            collocation: colloc.get(name).copied(),
        });
    }
    let launch_mass_study = launch_mass_study(&root, &missions[0])?;
    let closed_loop_calm = super::endo_closed::table2(&root);
    let closed_loop_winds = super::endo_closed::table3(&root);
    let closed_loop_told_not_flown = if check {
        super::endo_closed::table3_told_not_flown(
            &root,
            super::endo_closed::TOLD_CHECK_PAIRS.into_iter(),
        )
    } else {
        super::endo_closed::table3_told_not_flown(&root, super::endo_closed::TABLE3_PAIRS)
    };
    let mut targets = targets(&missions);
    targets.push(closed_loop_target(&closed_loop_calm, "without wind"));
    targets
        .push(closed_loop_target(&closed_loop_winds, "through winds (Table 3, perfect knowledge)"));
    targets.push(closed_loop_target(
        &closed_loop_told_not_flown,
        "through winds, guidance told the smoothed profile, vehicle flying the raw one",
    ));
    targets.push(q_alpha_target(&closed_loop_winds, &closed_loop_told_not_flown));
    Ok(EndoVvRecord {
        schema: SCHEMA,
        generated_by: "cargo xtask vv endo".into(),
        missions,
        targets,
        launch_mass_study,
        closed_loop_calm,
        closed_loop_winds,
        closed_loop_told_not_flown,
        runtime_s: clock.elapsed().as_secs_f64(),
    })
}

/// The issue's open-loop targets as pass/fail rows.
pub fn targets(ms: &[Mission]) -> Vec<TargetRow> {
    let mut t = Vec::new();
    let conv = ms.iter().filter(|m| m.open_loop.converged).count();
    t.push(TargetRow {
        requirement: "all three missions converge open-loop from a cold start".into(),
        measured: format!("{conv}/{} converged", ms.len()),
        pass: Some(conv == ms.len()),
    });
    let rel: Vec<(String, f64)> = ms
        .iter()
        .filter_map(|m| {
            let c = m.collocation?;
            Some((m.name.clone(), (m.open_loop.m_f_kg - c.m_f_kg) / c.m_f_kg))
        })
        .collect();
    t.push(TargetRow {
        requirement: format!(
            "FD final mass within {:.1} % of the independent collocation optimum",
            COLLOCATION_MASS_TARGET * 100.0
        ),
        measured: if rel.is_empty() {
            "no collocation results (docs/vv/endo-crosscheck.json absent)".into()
        } else {
            rel.iter()
                .map(|(n, r)| format!("{n}: {:+.3} %", r * 100.0))
                .collect::<Vec<_>>()
                .join(", ")
        },
        pass: if rel.len() == ms.len() {
            Some(rel.iter().all(|(_, r)| r.abs() <= COLLOCATION_MASS_TARGET))
        } else {
            None
        },
    });
    let worst_qa = ms
        .iter()
        .map(|m| m.open_loop.max_q_alpha_pa_rad / m.q_alpha_limit_pa_rad)
        .fold(0.0, f64::max);
    let worst_acc = ms
        .iter()
        .map(|m| m.open_loop.max_thrust_accel_m_s2 / m.accel_limit_m_s2)
        .fold(0.0, f64::max);
    t.push(TargetRow {
        requirement: format!(
            "path constraints met within {:.0} % of their limits (|qα| ≤ 626.74 N·rad/m², T ≤ 4 g)",
            PATH_TARGET * 100.0
        ),
        measured: format!(
            "max |qα| / limit = {worst_qa:.5}, max T / 4 g = {worst_acc:.5} (at the nodes)"
        ),
        pass: Some(worst_qa <= 1.0 + PATH_TARGET && worst_acc <= 1.0 + PATH_TARGET),
    });
    t
}

/// The issue's closed-loop target over the calm flights of Table 2.
pub fn closed_loop_target(rows: &[super::endo_closed::ClosedLoopRow], what: &str) -> TargetRow {
    use super::endo_closed::{DI_TARGET_DEG, DR_TARGET_M, DV_TARGET_M_S};
    let ok = rows.iter().filter(|r| r.meets_targets()).count();
    let worst = |f: &dyn Fn(&super::endo_closed::ClosedLoopRow) -> f64| {
        rows.iter().map(|r| f(r).abs()).fold(0.0, f64::max)
    };
    TargetRow {
        requirement: format!(
            "every closed-loop flight {what} reaches orbit with |Δr| < {DR_TARGET_M} m, \
             |ΔV| < {DV_TARGET_M_S} m/s, |Δi| < {DI_TARGET_DEG:e}° and zero failed guidance cycles"
        ),
        measured: format!(
            "{ok}/{} flights; max |Δr| {:.2e} m, |ΔV| {:.2e} m/s, |Δi| {:.1e}°, failed cycles {}",
            rows.len(),
            worst(&|r| r.d_r_m),
            worst(&|r| r.d_v_m_s),
            worst(&|r| r.d_i_deg),
            rows.iter().map(|r| r.failed_cycles).sum::<usize>()
        ),
        pass: Some(ok == rows.len() && !rows.is_empty()),
    }
}

/// Target: the flown peak |qα| within this fraction of the limit through winds (issue #4; the
/// report's Table 3 reaches +1.1 %).
pub const Q_ALPHA_WIND_TARGET: f64 = 0.01;

/// The issue's |qα| target over the flights through winds (both settings) that inserted.
pub fn q_alpha_target(
    perfect: &[super::endo_closed::ClosedLoopRow],
    told: &[super::endo_closed::ClosedLoopRow],
) -> TargetRow {
    let ratio = |rows: &[super::endo_closed::ClosedLoopRow]| {
        rows.iter()
            .filter(|r| r.inserted)
            .filter_map(|r| Some(r.peak_q_alpha_pa_rad / r.q_alpha_max_pa_rad?))
            .fold(f64::NAN, f64::max)
    };
    let (p, t) = (ratio(perfect), ratio(told));
    TargetRow {
        requirement: format!(
            "peak |qα| through winds within {:.0} % of the 1671.32 N·rad/m² limit (both settings)",
            Q_ALPHA_WIND_TARGET * 100.0
        ),
        measured: format!(
            "max peak / limit: perfect knowledge {p:.5}, told ≠ flown {t:.5} (every 10 ms step)"
        ),
        pass: Some(p <= 1.0 + Q_ALPHA_WIND_TARGET && t <= 1.0 + Q_ALPHA_WIND_TARGET),
    }
}

/// The command.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let o = parse(args)?;
    let root = super::workspace_root();
    let json_path = root.join("docs/vv/endo.json");
    let rec = build(o.check)?;
    if o.check {
        let text = std::fs::read_to_string(&json_path).map_err(|e| {
            anyhow::anyhow!("vv endo --check: cannot read {}: {e}", json_path.display())
        })?;
        let committed: EndoVvRecord = serde_json::from_str(&text)?;
        let d = endo_drift::drifts(&committed, &rec);
        if d.is_empty() {
            println!(
                "vv endo --check: {} missions match docs/vv/endo.json within tolerance ({:.1} s)",
                rec.missions.len(),
                rec.runtime_s
            );
            return Ok(());
        }
        for m in &d {
            eprintln!("DRIFT: {m}");
        }
        anyhow::bail!("vv endo --check: {} drift(s) from docs/vv/endo.json", d.len());
    }
    std::fs::create_dir_all(root.join("docs/vv"))?;
    std::fs::write(&json_path, serde_json::to_string_pretty(&rec)? + "\n")?;
    std::fs::write(root.join("docs/vv/endo.md"), endo_markdown::render(&rec))?;
    println!(
        "vv endo: wrote docs/vv/endo.md and docs/vv/endo.json ({} missions, {:.1} s)",
        rec.missions.len(),
        rec.runtime_s
    );
    TargetRow::print_all(&rec.targets);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_flags_and_collocation_json() {
        assert!(parse(&["--check".into()]).unwrap().check);
        assert!(parse(&["--bogus".into()]).is_err());
        let c = parse_collocation(
            r#"{"missions": {"x33-i51.6": {"t_f_s": 330.0, "m_f_kg": 34000.0, "converged": true,
                "mesh_check": {"m_f_kg": 34002.5}}, "bad": {"t_f_s": 1.0}}}"#,
        )
        .unwrap();
        assert_eq!(c.len(), 1);
        let m = c["x33-i51.6"];
        assert_eq!((m.t_f_s, m.m_f_kg, m.converged), (330.0, 34000.0, true));
        assert!((m.mesh_delta_m_f_kg.unwrap() - 2.5).abs() < 1e-12);
        assert!(parse_collocation("nope").is_err());
    }
}
