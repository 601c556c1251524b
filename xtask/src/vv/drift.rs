//! `--check`: compares a fresh run with the committed `docs/vv/exo.json` and names every case
//! and quantity that drifted beyond its tolerance.
//!
//! Tolerances (the solver is deterministic, so any drift is a code or data change):
//! - burn durations 0.01 s, final masses 0.1 kg (≈ 0.011 s of burn 2);
//! - coasts 0.5 s: the optimum is flat in the coast (§11.2–11.3), so a change of the solver's
//!   convergence path moves it far more than the cost;
//! - true anomaly 0.5° (same reason);
//! - convergence status must not change; open-loop iterations may grow by at most 50 % + 5;
//! - closed-loop insertion errors: |new| ≤ max(10 |committed|, floor) with floors 10 m (a, r),
//!   1e-6 (e), 1e-5° (i, Ω, γ), 0.01 m/s (V); closed-loop failures may not increase.

use super::record::{CaseRecord, ExoVvRecord, InsertionErrors};

/// Burn-duration tolerance, s.
pub const BURN_TOL_S: f64 = 0.01;
/// Final-mass tolerance, kg.
pub const MASS_TOL_KG: f64 = 0.1;
/// Coast tolerance, s (flat optimum).
pub const COAST_TOL_S: f64 = 0.5;
/// True-anomaly tolerance, deg (flat optimum).
pub const ANOMALY_TOL_DEG: f64 = 0.5;
/// Growth factor of committed insertion errors that is still accepted.
pub const ERROR_FACTOR: f64 = 10.0;
/// Floors of the insertion-error check: a and r m, e, angles deg, V m/s.
pub const FLOOR_M: f64 = 10.0;
/// Floor on |Δe|.
pub const FLOOR_E: f64 = 1e-6;
/// Floor on angle errors, deg.
pub const FLOOR_DEG: f64 = 1e-5;
/// Floor on |ΔV|, m/s.
pub const FLOOR_M_S: f64 = 0.01;

/// Every drift of `new` against `committed` (cases present in both), as messages naming the
/// case and the quantity. Empty: no drift.
pub fn drifts(committed: &ExoVvRecord, new: &ExoVvRecord) -> Vec<String> {
    let mut out = Vec::new();
    for n in &new.cases {
        match committed.cases.iter().find(|c| c.id == n.id) {
            Some(c) => case_drifts(c, n, &mut out),
            None => out.push(format!("case {}: not in the committed docs/vv/exo.json", n.id)),
        }
    }
    out
}

fn close(out: &mut Vec<String>, id: u32, what: &str, old: f64, new: f64, tol: f64, unit: &str) {
    let both_nan = old.is_nan() && new.is_nan();
    let within = (new - old).abs() <= tol; // false for NaN
    if !both_nan && !within {
        out.push(format!(
            "case {id}: {what} drifted from {old:.4} to {new:.4} {unit} (tolerance {tol} {unit})"
        ));
    }
}

fn case_drifts(c: &CaseRecord, n: &CaseRecord, out: &mut Vec<String>) {
    let id = n.id;
    let (o, p) = (&c.open_loop, &n.open_loop);
    if o.converged != p.converged {
        out.push(format!(
            "case {id}: open-loop convergence changed from {} to {} ({})",
            o.converged,
            p.converged,
            p.error.as_deref().unwrap_or("")
        ));
        return;
    }
    close(out, id, "open-loop burn", o.burn_s, p.burn_s, BURN_TOL_S, "s");
    close(out, id, "open-loop final mass", o.final_mass_kg, p.final_mass_kg, MASS_TOL_KG, "kg");
    close(out, id, "open-loop coast", o.coast_s, p.coast_s, COAST_TOL_S, "s");
    if let (Some(a), Some(b)) = (o.true_anomaly_deg, p.true_anomaly_deg) {
        close(out, id, "open-loop true anomaly", a, b, ANOMALY_TOL_DEG, "deg");
    }
    let max_iter = o.iterations + o.iterations / 2 + 5;
    if p.iterations > max_iter {
        out.push(format!(
            "case {id}: open-loop iterations grew from {} to {} (allowed {max_iter})",
            o.iterations, p.iterations
        ));
    }
    let (Some(o), Some(p)) = (&c.closed_loop, &n.closed_loop) else { return };
    if o.completed != p.completed {
        out.push(format!(
            "case {id}: closed-loop completion changed from {} to {} ({})",
            o.completed,
            p.completed,
            p.error.as_deref().unwrap_or("")
        ));
        return;
    }
    close(out, id, "closed-loop burn", o.burn_s, p.burn_s, BURN_TOL_S, "s");
    close(out, id, "closed-loop final mass", o.final_mass_kg, p.final_mass_kg, MASS_TOL_KG, "kg");
    close(out, id, "closed-loop coast", o.coast_s, p.coast_s, COAST_TOL_S, "s");
    if p.failures > o.failures {
        out.push(format!(
            "case {id}: closed-loop guidance failures grew from {} to {}",
            o.failures, p.failures
        ));
    }
    error_drifts(id, &o.errors, &p.errors, out);
}

fn error_drifts(id: u32, o: &InsertionErrors, p: &InsertionErrors, out: &mut Vec<String>) {
    let rows = [
        ("Δa", o.d_a_m, p.d_a_m, FLOOR_M, "m"),
        ("Δe", o.d_e, p.d_e, FLOOR_E, ""),
        ("Δi", o.d_i_deg, p.d_i_deg, FLOOR_DEG, "deg"),
        ("ΔΩ", o.d_raan_deg, p.d_raan_deg, FLOOR_DEG, "deg"),
        ("Δr", o.d_r_m, p.d_r_m, FLOOR_M, "m"),
        ("ΔV", o.d_v_m_s, p.d_v_m_s, FLOOR_M_S, "m/s"),
        ("Δγ", o.d_gamma_deg, p.d_gamma_deg, FLOOR_DEG, "deg"),
    ];
    for (name, old, new, floor, unit) in rows {
        match (old, new) {
            (Some(a), Some(b)) => {
                let limit = (ERROR_FACTOR * a.abs()).max(floor);
                let within = b.abs() <= limit; // false for NaN
                if !within {
                    out.push(format!(
                        "case {id}: closed-loop insertion error {name} = {b:.3e} {unit} exceeds \
                         {ERROR_FACTOR}× the committed {a:.3e} (limit {limit:.3e} {unit})"
                    ));
                }
            }
            (None, None) => {}
            _ => {
                out.push(format!("case {id}: closed-loop insertion error {name} appeared/vanished"))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vv::record::{ClosedLoopRecord, OpenLoopRecord, ReportRecord, RowRecord};

    fn record(burn_s: f64, mass_kg: f64, d_a_m: f64) -> ExoVvRecord {
        let row =
            RowRecord { coast_s: 1.0, burn_s: 2.0, final_mass_kg: 3.0, true_anomaly_deg: None };
        let case = CaseRecord {
            id: 9,
            mode: 43,
            target: String::new(),
            open_loop: OpenLoopRecord {
                converged: true,
                error: None,
                coast_s: 30.0,
                burn_s,
                final_mass_kg: mass_kg,
                true_anomaly_deg: Some(0.0),
                iterations: 20,
                seed: 0,
                passes: 4,
                kappa0: 1.0,
                solve_ms: 50.0,
            },
            closed_loop: Some(ClosedLoopRecord {
                completed: true,
                error: None,
                coast_s: 31.0,
                burn_s: burn_s - 2.0,
                final_mass_kg: mass_kg + 18.0,
                true_anomaly_deg: Some(0.0),
                cycles: 400,
                failures: 0,
                errors: InsertionErrors {
                    d_a_m: Some(d_a_m),
                    d_e: Some(1e-7),
                    ..Default::default()
                },
            }),
            report: ReportRecord {
                source: String::new(),
                otis: row,
                ams: row,
                ams_closed_loop: row,
            },
            collocation: None,
            diffs: Default::default(),
        };
        ExoVvRecord {
            schema: 1,
            generated_by: String::new(),
            g0_m_s2: 9.80665,
            closed_loop_flown: true,
            closed_loop_source: String::new(),
            cases: vec![case],
            families: vec![],
            orderings: vec![],
            targets: vec![],
            collocation_tolerance_kg: None,
            runtime_s: 1.0,
        }
    }

    #[test]
    fn within_tolerance_passes() {
        let old = record(334.417, 2418.0, 3.0);
        let new = record(334.417 + 0.009, 2418.0 - 0.09, 29.0);
        assert!(drifts(&old, &new).is_empty(), "{:?}", drifts(&old, &new));
        // A tiny committed error is compared with its floor, not 10× itself.
        assert!(drifts(&record(334.4, 2418.0, 0.01), &record(334.4, 2418.0, 9.0)).is_empty());
    }

    #[test]
    fn drift_beyond_tolerance_names_case_and_quantity() {
        let old = record(334.417, 2418.0, 3.0);
        let d = drifts(&old, &record(334.417 + 0.02, 2418.0, 3.0));
        assert_eq!(d.len(), 2, "{d:?}"); // open- and closed-loop burn
        assert!(d[0].contains("case 9") && d[0].contains("open-loop burn"), "{d:?}");
        let d = drifts(&old, &record(334.417, 2418.2, 3.0));
        assert!(d.iter().any(|m| m.contains("open-loop final mass")), "{d:?}");
        let d = drifts(&old, &record(334.417, 2418.0, 31.0));
        assert_eq!(d.len(), 1);
        assert!(d[0].contains("Δa"), "{d:?}");
        let mut bad = record(334.417, 2418.0, 3.0);
        bad.cases[0].open_loop.converged = false;
        assert!(drifts(&old, &bad)[0].contains("convergence changed"));
        let mut nan = record(334.417, 2418.0, 3.0);
        nan.cases[0].open_loop.burn_s = f64::NAN;
        assert!(!drifts(&old, &nan).is_empty(), "NaN must not pass as within tolerance");
    }
}
