//! Reads the independent direct-collocation optimum `docs/vv/exo-crosscheck.json` (written by
//! `xtask/crosscheck/report.py`, CasADi + IPOPT; owned by that tool) when it exists: per case
//! `cases["N"].ours.{coast_s, burn2_s, final_mass_kg, true_anomaly_deg, converged}`, and its
//! mesh check `mesh_check[*].delta_burn2_s` (burn-2 change under mesh refinement). The tolerance
//! of that optimum is ṁ₂ × max(largest |Δburn₂| of the mesh check, [`MESH_TARGET_S`]).

use super::cases::BURN2;
use super::record::CollocationRecord;
use serde_json::Value;
use std::collections::BTreeMap;
use std::path::Path;

/// The cross-check's own accuracy target on burn 2 between the base and the doubled mesh, s
/// (`docs/vv/exo-crosscheck.md`, "Mesh check": |Δ burn 2| < 0.05 s).
pub const MESH_TARGET_S: f64 = 0.05;

/// The collocation results by case, and the optimum's tolerance in final mass (kg).
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Collocation {
    /// Results by case number.
    pub cases: BTreeMap<u32, CollocationRecord>,
    /// ṁ₂ × max(largest |Δburn₂| of the mesh check, [`MESH_TARGET_S`]), kg (None without a
    /// mesh check).
    pub tolerance_kg: Option<f64>,
}

/// Parses the cross-check JSON text (lenient: cases missing a field are skipped).
pub fn parse(text: &str) -> anyhow::Result<Collocation> {
    let v: Value = serde_json::from_str(text)?;
    let mut out = Collocation::default();
    if let Some(cases) = v.get("cases").and_then(Value::as_object) {
        for (key, c) in cases {
            let Ok(id) = key.parse::<u32>() else { continue };
            let Some(o) = c.get("ours") else { continue };
            let num = |k: &str| o.get(k).and_then(Value::as_f64);
            let (Some(coast_s), Some(burn_s), Some(final_mass_kg)) =
                (num("coast_s"), num("burn2_s"), num("final_mass_kg"))
            else {
                continue;
            };
            out.cases.insert(
                id,
                CollocationRecord {
                    coast_s,
                    burn_s,
                    final_mass_kg,
                    true_anomaly_deg: num("true_anomaly_deg"),
                    converged: o.get("converged").and_then(Value::as_bool).unwrap_or(false),
                },
            );
        }
    }
    if let Some(mc) = v.get("mesh_check").and_then(Value::as_object) {
        let worst = mc
            .values()
            .filter_map(|m| m.get("delta_burn2_s").and_then(Value::as_f64))
            .map(f64::abs)
            .fold(None, |acc: Option<f64>, x| Some(acc.map_or(x, |a| a.max(x))));
        out.tolerance_kg = worst.map(|w| w.max(MESH_TARGET_S) * BURN2.1);
    }
    Ok(out)
}

/// Reads `path` if it exists (None when absent).
pub fn read(path: &Path) -> anyhow::Result<Option<Collocation>> {
    if !path.exists() {
        return Ok(None);
    }
    Ok(Some(parse(&std::fs::read_to_string(path)?)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_cases_and_mesh_tolerance_and_skips_incomplete_entries() {
        let text = r#"{"cases": {
            "9": {"ours": {"coast_s": 30.0, "burn2_s": 334.5, "final_mass_kg": 2418.0,
                           "true_anomaly_deg": 0.0, "converged": true}},
            "10": {"ours": {"coast_s": 1.0}},
            "x": {}},
          "mesh_check": {"9": {"delta_burn2_s": -0.02}, "25": {"delta_burn2_s": 0.07}}}"#;
        let c = parse(text).unwrap();
        assert_eq!(c.cases.len(), 1);
        let r = c.cases[&9];
        assert_eq!((r.burn_s, r.final_mass_kg, r.converged), (334.5, 2418.0, true));
        assert!((c.tolerance_kg.unwrap() - 0.07 * BURN2.1).abs() < 1e-12);
        let small = parse(r#"{"mesh_check": {"1": {"delta_burn2_s": 1e-10}}}"#).unwrap();
        assert!((small.tolerance_kg.unwrap() - MESH_TARGET_S * BURN2.1).abs() < 1e-12);
        assert!(parse("not json").is_err());
    }
}
