//! `vv endo --check`: compares a fresh run with the committed `docs/vv/endo.json` and names
//! every mission and quantity that drifted beyond its tolerance.
//!
//! Tolerances (the solver is deterministic, so any drift is a code or data change):
//! - t_f 0.01 s; m_f 2 kg (≈ 0.01 s of burn at the 4 g mass flow of ≈ 190 kg/s at insertion);
//! - max |qα| and max thrust acceleration 0.1 % of their committed values;
//! - convergence status must not change; Newton iterations and Jacobian evaluations may grow
//!   by at most 50 % + 5 (Jacobians only checked when the committed record has them),
//!   continuation steps and secant iterations by at most 2;
//! - insertion residuals: |new| ≤ max(10 |committed|, floor), floors 1 m, 0.01 m/s, 1e-4°.

use super::endo_record::{EndoVvRecord, Insertion, Mission};

/// t_f tolerance, s.
pub const TF_TOL_S: f64 = 0.01;
/// m_f tolerance, kg.
pub const MF_TOL_KG: f64 = 2.0;
/// Relative tolerance on the path-constraint peaks.
pub const PEAK_REL_TOL: f64 = 1e-3;
/// Growth factor of committed insertion residuals still accepted.
pub const ERROR_FACTOR: f64 = 10.0;
/// Floors of the insertion check: m, m/s, deg.
pub const FLOORS: (f64, f64, f64) = (1.0, 0.01, 1e-4);

/// Every drift of `new` against `committed`, as messages naming mission and quantity.
pub fn drifts(committed: &EndoVvRecord, new: &EndoVvRecord) -> Vec<String> {
    let mut out = Vec::new();
    for n in &new.missions {
        match committed.missions.iter().find(|c| c.name == n.name) {
            Some(c) => mission_drifts(c, n, &mut out),
            None => out.push(format!("{}: not in the committed docs/vv/endo.json", n.name)),
        }
    }
    let keyed =
        |r: &super::endo_closed::ClosedLoopRow| (r.mission.clone(), r.wind_pair, r.told_not_flown);
    let rows = |r: &EndoVvRecord| {
        let all = r.closed_loop_calm.iter().chain(&r.closed_loop_winds);
        all.chain(&r.closed_loop_told_not_flown).cloned().collect::<Vec<_>>()
    };
    let committed_rows = rows(committed);
    for n in &rows(new) {
        let id = match (n.wind_pair, n.told_not_flown) {
            (None, _) => format!("{} closed loop", n.mission),
            (Some(i), false) => format!("{} closed loop, wind pair {i}", n.mission),
            (Some(i), true) => format!("{} closed loop, wind pair {i} told != flown", n.mission),
        };
        let committed_row = committed_rows.iter().find(|c| keyed(c) == keyed(n));
        match committed_row {
            Some(c) => closed_loop_drifts(c, n, &id, &mut out),
            None => out.push(format!("{id}: not in the committed docs/vv/endo.json")),
        }
    }
    out
}

/// Closed-loop flights: the same outcome, t_f and m_f within the open-loop tolerances, no new
/// failed cycles, insertion errors inside the targets.
fn closed_loop_drifts(
    c: &super::endo_closed::ClosedLoopRow,
    n: &super::endo_closed::ClosedLoopRow,
    id: &str,
    out: &mut Vec<String>,
) {
    if c.inserted != n.inserted {
        out.push(format!("{id}: inserted changed from {} to {}", c.inserted, n.inserted));
        return;
    }
    close(out, id, "t_f (s)", c.t_f_s, n.t_f_s, TF_TOL_S);
    close(out, id, "m_f (kg)", c.m_f_kg, n.m_f_kg, MF_TOL_KG);
    if n.failed_cycles > c.failed_cycles {
        out.push(format!(
            "{id}: failed cycles grew from {} to {}",
            c.failed_cycles, n.failed_cycles
        ));
    }
    if c.meets_targets() && !n.meets_targets() {
        out.push(format!("{id}: no longer meets the closed-loop insertion targets"));
    }
}

fn close(out: &mut Vec<String>, id: &str, what: &str, old: f64, new: f64, tol: f64) {
    let within = (new - old).abs() <= tol; // false for NaN
    if !(within || old.is_nan() && new.is_nan()) {
        out.push(format!("{id}: {what} drifted from {old:.4} to {new:.4} (tolerance {tol:.4})"));
    }
}

fn mission_drifts(c: &Mission, n: &Mission, out: &mut Vec<String>) {
    let id = n.name.as_str();
    let (o, p) = (&c.open_loop, &n.open_loop);
    if o.converged != p.converged {
        out.push(format!(
            "{id}: convergence changed from {} to {} ({})",
            o.converged,
            p.converged,
            p.error.as_deref().unwrap_or("")
        ));
        return;
    }
    close(out, id, "t_f (s)", o.t_f_s, p.t_f_s, TF_TOL_S);
    close(out, id, "m_f (kg)", o.m_f_kg, p.m_f_kg, MF_TOL_KG);
    let rel = |x: f64| PEAK_REL_TOL * x.abs();
    close(
        out,
        id,
        "max |qα| (Pa rad)",
        o.max_q_alpha_pa_rad,
        p.max_q_alpha_pa_rad,
        rel(o.max_q_alpha_pa_rad),
    );
    close(
        out,
        id,
        "max thrust acceleration (m/s²)",
        o.max_thrust_accel_m_s2,
        p.max_thrust_accel_m_s2,
        rel(o.max_thrust_accel_m_s2),
    );
    let grow = |what: &str, old: usize, new: usize, allowed: usize, out: &mut Vec<String>| {
        if new > allowed {
            out.push(format!("{id}: {what} grew from {old} to {new} (allowed {allowed})"));
        }
    };
    grow(
        "Newton iterations",
        o.newton_iterations,
        p.newton_iterations,
        o.newton_iterations + o.newton_iterations / 2 + 5,
        out,
    );
    if o.jacobian_evals > 0 {
        grow(
            "Jacobian evaluations",
            o.jacobian_evals,
            p.jacobian_evals,
            o.jacobian_evals + o.jacobian_evals / 2 + 5,
            out,
        );
    }
    grow("continuation steps", o.epsilon_steps, p.epsilon_steps, o.epsilon_steps + 2, out);
    grow(
        "secant iterations",
        o.secant_iterations,
        p.secant_iterations,
        o.secant_iterations + 2,
        out,
    );
    insertion_drifts(id, &o.insertion, &p.insertion, out);
}

fn insertion_drifts(id: &str, o: &Insertion, p: &Insertion, out: &mut Vec<String>) {
    let (fm, fv, fd) = FLOORS;
    let mut rows = vec![
        ("Δr (m)", o.d_r_m, p.d_r_m, fm),
        ("ΔV (m/s)", o.d_v_m_s, p.d_v_m_s, fv),
        ("Δγ (deg)", o.d_gamma_deg, p.d_gamma_deg, fd),
        ("Δi (deg)", o.d_i_deg, p.d_i_deg, fd),
    ];
    if let (Some(a), Some(b)) = (o.d_raan_deg, p.d_raan_deg) {
        rows.push(("ΔΩ (deg)", a, b, fd));
    }
    for (what, old, new, floor) in rows {
        let limit = (ERROR_FACTOR * old.abs()).max(floor);
        let within = new.abs() <= limit; // false for NaN
        if !within {
            out.push(format!(
                "{id}: insertion residual {what} = {new:.3e} exceeds max({ERROR_FACTOR}× committed \
                 {old:.3e}, {floor:e})"
            ));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vv::endo_record::{DvBudget, OpenLoop, Start, TABLE1};

    fn record(t_f: f64, m_f: f64, d_r: f64) -> EndoVvRecord {
        let ol = OpenLoop {
            converged: true,
            error: None,
            intervals: 100,
            t_f_s: t_f,
            m_f_kg: m_f,
            newton_iterations: 60,
            jacobian_evals: 20,
            epsilon_steps: 11,
            epsilon_halvings: 0,
            secant_iterations: 4,
            residual_evals: 100,
            residual_norm: 1e-10,
            max_q_alpha_pa_rad: 626.74,
            q_alpha_limited_nodes: 10,
            max_thrust_accel_m_s2: 39.2,
            max_q_pa: 30_000.0,
            insertion: Insertion { d_r_m: d_r, d_v_m_s: 1e-4, ..Default::default() },
            budget: DvBudget::default(),
            solve_ms: 1.0,
        };
        EndoVvRecord {
            schema: 1,
            generated_by: String::new(),
            missions: vec![Mission {
                name: "x33-i51.6".into(),
                file: String::new(),
                target: String::new(),
                launch_mass_kg: 1.0,
                dry_mass_kg: 1.0,
                thrust_vac_newton: 1.0,
                exit_area_m2: 1.0,
                q_alpha_limit_pa_rad: 626.74,
                accel_limit_m_s2: 39.2,
                start: Start { time_s: 5.0, altitude_m: 35.0, speed_rel_m_s: 14.0, mass_kg: 1.0 },
                open_loop: ol,
                report: TABLE1[0].1,
                collocation: None,
            }],
            targets: vec![],
            launch_mass_study: None,
            closed_loop_calm: Vec::new(),
            closed_loop_winds: Vec::new(),
            closed_loop_told_not_flown: Vec::new(),
            runtime_s: 1.0,
        }
    }

    #[test]
    fn within_tolerance_passes_and_drift_is_named() {
        let old = record(336.6, 33_560.0, 1e-3);
        assert!(drifts(&old, &record(336.605, 33_561.5, 5e-3)).is_empty());
        let d = drifts(&old, &record(336.62, 33_560.0, 1e-3));
        assert_eq!(d.len(), 1, "{d:?}");
        assert!(d[0].contains("x33-i51.6") && d[0].contains("t_f"), "{d:?}");
        assert!(drifts(&old, &record(336.6, 33_563.0, 1e-3))[0].contains("m_f"));
        assert!(drifts(&old, &record(336.6, 33_560.0, 2.0))[0].contains("Δr"));
        let mut bad = record(336.6, 33_560.0, 1e-3);
        bad.missions[0].open_loop.converged = false;
        assert!(drifts(&old, &bad)[0].contains("convergence changed"));
        assert!(!drifts(&old, &record(f64::NAN, 33_560.0, 1e-3)).is_empty());
    }
}
