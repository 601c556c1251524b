//! Builds the derived parts of the V&V record from the per-case results: differences, per-family
//! mean/RMS, cost orderings and the targets as pass/fail rows.

use super::record::{CaseRecord, DiffRecord, FamilySummary, MeanRms, OrderingRecord, TargetRow};

/// Target: |Δa| < 1 km in closed loop, m.
pub const TARGET_DA_M: f64 = 1000.0;
/// Target: |Δe| < 1e-4.
pub const TARGET_DE: f64 = 1e-4;
/// Target: |Δi|, |ΔΩ| < 1e-3°.
pub const TARGET_DANGLE_DEG: f64 = 1e-3;
/// Target: open-loop final mass within 0.5 % of the collocation optimum.
pub const TARGET_MASS_REL: f64 = 5e-3;

/// Mean, RMS and max |x| (None for an empty set).
pub fn mean_rms(xs: &[f64]) -> Option<MeanRms> {
    if xs.is_empty() {
        return None;
    }
    let n = xs.len() as f64;
    Some(MeanRms {
        n: xs.len(),
        mean: xs.iter().sum::<f64>() / n,
        rms: (xs.iter().map(|x| x * x).sum::<f64>() / n).sqrt(),
        max_abs: xs.iter().fold(0.0, |a, x| a.max(x.abs())),
    })
}

/// The differences of one case (ours − reference).
pub fn diffs(c: &CaseRecord) -> DiffRecord {
    let ol = c.open_loop.converged.then_some(&c.open_loop);
    let cl = c.closed_loop.as_ref().filter(|x| x.completed);
    let col = c.collocation.as_ref().filter(|x| x.converged);
    let r = &c.report;
    DiffRecord {
        burn_ol_minus_ams_s: ol.map(|o| o.burn_s - r.ams.burn_s),
        burn_ol_minus_otis_s: ol.map(|o| o.burn_s - r.otis.burn_s),
        burn_cl_minus_ams_cl_s: cl.map(|o| o.burn_s - r.ams_closed_loop.burn_s),
        mass_ol_minus_otis_kg: ol.map(|o| o.final_mass_kg - r.otis.final_mass_kg),
        mass_cl_minus_otis_kg: cl.map(|o| o.final_mass_kg - r.otis.final_mass_kg),
        burn_ol_minus_colloc_s: ol.zip(col).map(|(o, k)| o.burn_s - k.burn_s),
        mass_ol_minus_colloc_rel: ol
            .zip(col)
            .map(|(o, k)| (o.final_mass_kg - k.final_mass_kg) / k.final_mass_kg),
        mass_cl_minus_colloc_kg: cl.zip(col).map(|(o, k)| o.final_mass_kg - k.final_mass_kg),
    }
}

/// Per-mode-family summaries in the order 31, 43, 41, 51, 46.
pub fn families(cases: &[CaseRecord]) -> Vec<FamilySummary> {
    [31, 43, 41, 51, 46]
        .iter()
        .filter_map(|&mode| {
            let fam: Vec<&CaseRecord> = cases.iter().filter(|c| c.mode == mode).collect();
            if fam.is_empty() {
                return None;
            }
            let col = |f: fn(&DiffRecord) -> Option<f64>| {
                mean_rms(&fam.iter().filter_map(|c| f(&c.diffs)).collect::<Vec<_>>())
            };
            Some(FamilySummary {
                mode,
                cases: fam.iter().map(|c| c.id).collect(),
                burn_ol_minus_ams_s: col(|d| d.burn_ol_minus_ams_s),
                burn_ol_minus_otis_s: col(|d| d.burn_ol_minus_otis_s),
                burn_cl_minus_ams_cl_s: col(|d| d.burn_cl_minus_ams_cl_s),
                mass_ol_minus_otis_kg: col(|d| d.mass_ol_minus_otis_kg),
                burn_ol_minus_colloc_s: col(|d| d.burn_ol_minus_colloc_s),
                mass_ol_minus_colloc_rel: col(|d| d.mass_ol_minus_colloc_rel),
            })
        })
        .collect()
}

/// The pairs (relation, easy case, hard case) of exo-test-state.md: a solution of the harder
/// mode is feasible for the easier one with the same a, e, i (and Ω), so t(easy) ≤ t(hard).
/// Table 6/9 pair case n (Mode 31, 1–8) with n + 8 (Mode 43) and n + 19 (Mode 41); Mode 43
/// case n (9–19) with n + 19 (Mode 51, incl. circular 17–19 ↔ 36–38); Mode 41 case n (20–27)
/// with n + 8 (Mode 51).
pub fn ordering_pairs() -> Vec<(&'static str, u32, u32)> {
    let mut v = Vec::new();
    for n in 1..=8 {
        v.push(("t(31) <= t(43)", n, n + 8));
    }
    for n in 9..=19 {
        v.push(("t(43) <= t(51)", n, n + 19));
    }
    for n in 1..=8 {
        v.push(("t(31) <= t(41)", n, n + 19));
    }
    for n in 20..=27 {
        v.push(("t(41) <= t(51)", n, n + 8));
    }
    v
}

/// Ordering margins for every pair whose two cases were run. `same_model(easy, hard)` gives the
/// easy case's burn in the hard case's gravity model.
pub fn orderings(
    cases: &[CaseRecord],
    same_model: &dyn Fn(u32, u32) -> Option<f64>,
) -> Vec<OrderingRecord> {
    let by_id = |id: u32| cases.iter().find(|c| c.id == id);
    ordering_pairs()
        .into_iter()
        .filter_map(|(relation, e, h)| {
            let (ce, ch) = (by_id(e)?, by_id(h)?);
            let ol = |c: &CaseRecord| c.open_loop.converged.then_some(c.open_loop.burn_s);
            let cl =
                |c: &CaseRecord| c.closed_loop.as_ref().filter(|x| x.completed).map(|x| x.burn_s);
            let col = |c: &CaseRecord| c.collocation.filter(|x| x.converged).map(|x| x.burn_s);
            Some(OrderingRecord {
                relation: relation.to_string(),
                easy_case: e,
                hard_case: h,
                ours_open_loop_s: ol(ch).zip(ol(ce)).map(|(a, b)| a - b),
                ours_same_model_s: ol(ch).zip(same_model(e, h)).map(|(a, b)| a - b),
                ours_closed_loop_s: cl(ch).zip(cl(ce)).map(|(a, b)| a - b),
                ams_s: ch.report.ams.burn_s - ce.report.ams.burn_s,
                otis_s: ch.report.otis.burn_s - ce.report.otis.burn_s,
                collocation_s: col(ch).zip(col(ce)).map(|(a, b)| a - b),
            })
        })
        .collect()
}

/// Margin below which an ordering counts as violated, s (round-off of converged solves).
pub const ORDERING_SLACK_S: f64 = 1e-6;

fn fmt_violations(orders: &[OrderingRecord], f: fn(&OrderingRecord) -> Option<f64>) -> String {
    let v: Vec<String> = orders
        .iter()
        .filter_map(|o| f(o).filter(|m| *m < -ORDERING_SLACK_S).map(|m| (o, m)))
        .map(|(o, m)| format!("{}↔{} ({m:+.3} s)", o.easy_case, o.hard_case))
        .collect();
    if v.is_empty() { "none".into() } else { v.join(", ") }
}

/// The targets as pass/fail rows with the measured numbers. `collocation_tol_kg` is
/// the cross-check optimum's own tolerance.
pub fn targets(
    cases: &[CaseRecord],
    orders: &[OrderingRecord],
    closed_loop_flown: bool,
    collocation_tol_kg: Option<f64>,
) -> Vec<TargetRow> {
    let mut rows = Vec::new();
    let n = cases.len();
    let conv = cases.iter().filter(|c| c.open_loop.converged).count();
    let failed: Vec<String> =
        cases.iter().filter(|c| !c.open_loop.converged).map(|c| c.id.to_string()).collect();
    rows.push(TargetRow {
        requirement: format!("all {n} cases converge open-loop from the cold-start guess"),
        measured: format!(
            "{conv}/{n} converged{}; iterations {}",
            if failed.is_empty() {
                String::new()
            } else {
                format!(" (failed: {})", failed.join(", "))
            },
            iter_range(cases)
        ),
        pass: Some(conv == n),
    });
    if closed_loop_flown {
        let done = cases.iter().filter(|c| c.closed_loop.as_ref().is_some_and(|x| x.completed));
        let done: Vec<&CaseRecord> = done.collect();
        let max = |f: fn(&CaseRecord) -> Option<f64>| {
            done.iter()
                .filter_map(|c| f(c))
                .fold(None, |a: Option<f64>, x| Some(a.map_or(x.abs(), |a| a.max(x.abs()))))
        };
        let da = max(|c| err(c).d_a_m);
        let de = max(|c| err(c).d_e);
        let di = max(|c| err(c).d_i_deg);
        let dr = max(|c| err(c).d_raan_deg);
        let fails: usize =
            cases.iter().filter_map(|c| c.closed_loop.as_ref()).map(|x| x.failures).sum();
        let ok = done.len() == n
            && da.is_none_or(|x| x < TARGET_DA_M)
            && de.is_none_or(|x| x < TARGET_DE)
            && di.is_none_or(|x| x < TARGET_DANGLE_DEG)
            && dr.is_none_or(|x| x < TARGET_DANGLE_DEG);
        let f = |x: Option<f64>, p: usize| x.map_or("—".into(), |x| format!("{x:.p$e}"));
        rows.push(TargetRow {
            requirement: "all cases fly closed-loop to insertion with |Δa| < 1 km, |Δe| < 1e-4, \
                          |Δi| < 1e-3°, |ΔΩ| < 1e-3° where targeted"
                .into(),
            measured: format!(
                "{}/{n} inserted; max |Δa| {} m, |Δe| {}, |Δi| {}°, |ΔΩ| {}°; {fails} failed guidance cycles",
                done.len(),
                f(da, 2),
                f(de, 2),
                f(di, 2),
                f(dr, 2)
            ),
            pass: Some(ok),
        });
    } else {
        rows.push(TargetRow {
            requirement: "all cases fly closed-loop to insertion within the element tolerances"
                .into(),
            measured: "closed loop not flown in this run".into(),
            pass: None,
        });
    }
    let rel: Vec<(u32, f64)> =
        cases.iter().filter_map(|c| c.diffs.mass_ol_minus_colloc_rel.map(|d| (c.id, d))).collect();
    if rel.is_empty() {
        rows.push(TargetRow {
            requirement: "open-loop final mass within 0.5 % of the collocation optimum".into(),
            measured: "no collocation results (docs/vv/exo-crosscheck.json absent)".into(),
            pass: None,
        });
    } else {
        let worst = rel
            .iter()
            .fold((0, 0.0_f64), |a, &(id, d)| if d.abs() > a.1.abs() { (id, d) } else { a });
        let bad: Vec<String> = rel
            .iter()
            .filter(|(_, d)| d.abs() > TARGET_MASS_REL)
            .map(|(id, d)| format!("{id} ({:+.2} %)", d * 100.0))
            .collect();
        rows.push(TargetRow {
            requirement: "open-loop final mass within 0.5 % of the collocation optimum".into(),
            measured: format!(
                "{} cases compared; worst case {} at {:+.3} %; outside: {}",
                rel.len(),
                worst.0,
                worst.1 * 100.0,
                if bad.is_empty() { "none".into() } else { bad.join(", ") }
            ),
            pass: Some(bad.is_empty() && rel.len() == n),
        });
    }
    let tol = collocation_tol_kg.unwrap_or(0.0);
    let above: Vec<(u32, f64)> =
        cases.iter().filter_map(|c| c.diffs.mass_cl_minus_colloc_kg.map(|d| (c.id, d))).collect();
    if above.is_empty() {
        rows.push(TargetRow {
            requirement:
                "closed-loop final mass never above the collocation optimum beyond its tolerance"
                    .into(),
            measured: "not evaluated (closed loop or collocation missing)".into(),
            pass: None,
        });
    } else {
        let bad: Vec<String> = above
            .iter()
            .filter(|(_, d)| *d > tol)
            .map(|(id, d)| format!("{id} ({d:+.2} kg)"))
            .collect();
        let max = above.iter().map(|x| x.1).fold(f64::NEG_INFINITY, f64::max);
        rows.push(TargetRow {
            requirement: format!(
                "closed-loop final mass never above the collocation optimum by more than its tolerance ({tol:.2} kg)"
            ),
            measured: format!(
                "{} cases; largest closed-loop − optimum {max:+.2} kg; above: {}",
                above.len(),
                if bad.is_empty() { "none".into() } else { bad.join(", ") }
            ),
            pass: Some(bad.is_empty()),
        });
    }
    let same = fmt_violations(orders, |o| o.ours_same_model_s);
    let indep = fmt_violations(orders, |o| o.ours_open_loop_s);
    let n_checked = orders.iter().filter(|o| o.ours_same_model_s.is_some()).count();
    rows.push(TargetRow {
        requirement: "t(31) ≤ t(43) ≤ t(51) and t(31) ≤ t(41) ≤ t(51) for corresponding cases (ours, one gravity model)".into(),
        measured: format!(
            "{n_checked} pairs checked; violations in one model: {same}; between independent solves: {indep}"
        ),
        pass: (n_checked > 0).then_some(same == "none"),
    });
    rows.push(TargetRow {
        requirement: "(report, for reference) the same orderings in the AMS and OTIS columns"
            .into(),
        measured: format!(
            "AMS violations: {}; OTIS violations: {}",
            fmt_violations(orders, |o| Some(o.ams_s)),
            fmt_violations(orders, |o| Some(o.otis_s))
        ),
        pass: None,
    });
    rows
}

fn err(c: &CaseRecord) -> super::record::InsertionErrors {
    c.closed_loop.as_ref().map(|x| x.errors).unwrap_or_default()
}

fn iter_range(cases: &[CaseRecord]) -> String {
    let it: Vec<usize> =
        cases.iter().filter(|c| c.open_loop.converged).map(|c| c.open_loop.iterations).collect();
    match (it.iter().min(), it.iter().max()) {
        (Some(a), Some(b)) => {
            let mut s = it.clone();
            s.sort_unstable();
            format!("{a}–{b} (median {})", s[s.len() / 2])
        }
        _ => "—".into(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_rms_of_known_values() {
        let m = mean_rms(&[1.0, -1.0, 3.0]).unwrap();
        assert!((m.mean - 1.0).abs() < 1e-15);
        assert!((m.rms - (11.0_f64 / 3.0).sqrt()).abs() < 1e-15);
        assert_eq!(m.max_abs, 3.0);
        assert!(mean_rms(&[]).is_none());
    }

    #[test]
    fn ordering_pairs_cover_the_table_correspondences() {
        let p = ordering_pairs();
        assert_eq!(p.len(), 8 + 11 + 8 + 8);
        assert!(p.contains(&("t(43) <= t(51)", 19, 38)));
        assert!(p.contains(&("t(41) <= t(51)", 25, 33)));
        assert!(p.contains(&("t(31) <= t(41)", 8, 27)));
    }
}
