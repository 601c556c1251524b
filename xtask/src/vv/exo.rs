//! `cargo xtask vv exo [--check] [--cases 1,9,17] [--closed-loop|--no-closed-loop]
//! [--local-loop]`: runs the 41 exo V&V cases open-loop (`ascent_sim::run::plan`) and
//! closed-loop (`ascent_sim::run::fly` of the mission files, or with `--local-loop` the
//! xtask's reference loop of [`super::closed_loop`]), joins them with the report's Tables 7, 8,
//! 10, 11, 13 and the independent collocation optimum, and writes `docs/vv/exo.{md,json}` — or,
//! with `--check`, compares with the committed JSON and fails on drift.

use super::cases::{self, Case};
use super::closed_loop;
use super::crosscheck;
use super::drift;
use super::markdown;
use super::open_loop;
use super::record::{CaseRecord, ExoVvRecord, ReportRecord, RowRecord, SCHEMA};
use super::sim_loop;
use super::summary;
use ascent_exo::ExoSolution;
use std::collections::BTreeMap;

/// g₀ of our ṁ = T/(g₀ Isp), m/s² (standard gravity; report-notes.md).
pub const G0_M_S2: f64 = 9.80665;

/// Options of the command.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Compare with the committed JSON instead of writing.
    pub check: bool,
    /// Case ids (empty: all 41).
    pub cases: Vec<u32>,
    /// Fly the closed loops.
    pub closed_loop: bool,
    /// Fly them with the xtask's reference loop instead of `ascent_sim::run::fly`.
    pub local_loop: bool,
}

/// Parses the command's arguments.
pub fn parse(args: &[String]) -> anyhow::Result<Options> {
    let mut o = Options { check: false, cases: Vec::new(), closed_loop: true, local_loop: false };
    let mut it = args.iter();
    while let Some(a) = it.next() {
        match a.as_str() {
            "--check" => o.check = true,
            "--closed-loop" => o.closed_loop = true,
            "--no-closed-loop" => o.closed_loop = false,
            "--local-loop" => o.local_loop = true,
            "--cases" => {
                let list = it.next().ok_or_else(|| anyhow::anyhow!("--cases needs a list"))?;
                o.cases = parse_list(list)?;
            }
            other => anyhow::bail!("vv exo: unknown argument `{other}`"),
        }
    }
    Ok(o)
}

/// Parses `1,9,17` or ranges `1-8,20`.
pub fn parse_list(s: &str) -> anyhow::Result<Vec<u32>> {
    let mut out = Vec::new();
    for part in s.split(',').filter(|p| !p.is_empty()) {
        if let Some((a, b)) = part.split_once('-') {
            let (a, b): (u32, u32) = (a.trim().parse()?, b.trim().parse()?);
            anyhow::ensure!(a <= b, "bad range `{part}`");
            out.extend(a..=b);
        } else {
            out.push(part.trim().parse()?);
        }
    }
    Ok(out)
}

fn row(r: &cases::ReportRow) -> RowRecord {
    RowRecord {
        coast_s: r.coast_s,
        burn_s: r.burn_s,
        final_mass_kg: r.mass_kg,
        true_anomaly_deg: r.true_anomaly_deg,
    }
}

fn describe(c: &Case) -> String {
    use cases::Target::*;
    match c.target {
        M31 { hp_m, e, i_deg } | M43 { hp_m, e, i_deg } => {
            format!("hp {:.0} km, e {e}, i {i_deg}°", hp_m / 1e3)
        }
        M41 { hp_m, e, i_deg, raan_deg } | M51 { hp_m, e, i_deg, raan_deg } => {
            format!("hp {:.0} km, e {e}, i {i_deg}°, Ω {raan_deg}°", hp_m / 1e3)
        }
        M46 { h_m, v_m_s, i_deg, gamma_deg } => {
            format!("h {:.0} km, V {v_m_s} m/s, i {i_deg}°, γ {gamma_deg}°", h_m / 1e3)
        }
    }
}

/// Runs the selected cases and builds the record.
pub fn build(o: &Options) -> anyhow::Result<ExoVvRecord> {
    let clock = std::time::Instant::now();
    let root = super::workspace_root();
    let selected = cases::select(&o.cases)?;
    let colloc = crosscheck::read(&root.join("docs/vv/exo-crosscheck.json"))?;
    let mut sols: BTreeMap<u32, ExoSolution> = BTreeMap::new();
    let mut records = Vec::new();
    for c in &selected {
        let (ol, sol) = open_loop::plan(&root, c);
        eprintln!(
            "case {:2} open loop: {} burn {:.3} s, coast {:.3} s, {} it, {:.0} ms",
            c.id,
            if ol.converged { "ok" } else { "FAILED" },
            ol.burn_s,
            ol.coast_s,
            ol.iterations,
            ol.solve_ms
        );
        if let Some(s) = sol {
            sols.insert(c.id, s);
        }
        let cl = if o.closed_loop {
            let clock = std::time::Instant::now();
            let r = if o.local_loop { closed_loop::fly(c) } else { sim_loop::fly(&root, c) };
            eprintln!(
                "case {:2} closed loop: {} burn {:.3} s, {} cycles, {} failures, {:.1} s",
                c.id,
                if r.completed { "ok" } else { "FAILED" },
                r.burn_s,
                r.cycles,
                r.failures,
                clock.elapsed().as_secs_f64()
            );
            Some(r)
        } else {
            None
        };
        let mut rec = CaseRecord {
            id: c.id,
            mode: c.target.mode_number(),
            target: describe(c),
            open_loop: ol,
            closed_loop: cl,
            report: ReportRecord {
                source: format!("report Table {} (§11)", c.table),
                otis: row(&c.otis),
                ams: row(&c.ams),
                ams_closed_loop: row(&c.ams_closed_loop),
            },
            collocation: colloc.as_ref().and_then(|k| k.cases.get(&c.id).copied()),
            diffs: Default::default(),
        };
        rec.diffs = summary::diffs(&rec);
        records.push(rec);
    }
    let same_model = |easy: u32, hard: u32| {
        let e = selected.iter().find(|c| c.id == easy)?;
        open_loop::burn_in_model_of(e, sols.get(&hard)?)
    };
    let orderings = summary::orderings(&records, &same_model);
    let tol = colloc.as_ref().and_then(|k| k.tolerance_kg);
    let targets = summary::targets(&records, &orderings, o.closed_loop, tol);
    Ok(ExoVvRecord {
        schema: SCHEMA,
        generated_by: "cargo xtask vv exo".into(),
        g0_m_s2: G0_M_S2,
        closed_loop_flown: o.closed_loop,
        closed_loop_source: if o.local_loop { closed_loop::SOURCE } else { sim_loop::SOURCE }
            .into(),
        families: summary::families(&records),
        cases: records,
        orderings,
        targets,
        collocation_tolerance_kg: tol,
        runtime_s: clock.elapsed().as_secs_f64(),
    })
}

/// The command.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let o = parse(args)?;
    let root = super::workspace_root();
    let json_path = root.join("docs/vv/exo.json");
    let rec = build(&o)?;
    if o.check {
        let text = std::fs::read_to_string(&json_path).map_err(|e| {
            anyhow::anyhow!(
                "vv exo --check: cannot read the committed {}: {e}",
                json_path.display()
            )
        })?;
        let committed: ExoVvRecord = serde_json::from_str(&text)?;
        let mut d = drift::drifts(&committed, &rec);
        if o.closed_loop && !committed.closed_loop_flown {
            d.push("the committed docs/vv/exo.json has no closed loops to compare".into());
        }
        if d.is_empty() {
            println!(
                "vv exo --check: {} cases match docs/vv/exo.json within tolerance ({:.1} s)",
                rec.cases.len(),
                rec.runtime_s
            );
            return Ok(());
        }
        for m in &d {
            eprintln!("DRIFT: {m}");
        }
        anyhow::bail!("vv exo --check: {} drift(s) from docs/vv/exo.json", d.len());
    }
    if !o.cases.is_empty() {
        anyhow::bail!(
            "vv exo: a subset run is only for --check (docs/vv/exo.json holds all 41 cases)"
        );
    }
    std::fs::create_dir_all(root.join("docs/vv"))?;
    std::fs::write(&json_path, serde_json::to_string_pretty(&rec)? + "\n")?;
    std::fs::write(root.join("docs/vv/exo.md"), markdown::render(&rec))?;
    println!(
        "vv exo: wrote docs/vv/exo.md and docs/vv/exo.json ({} cases, {:.1} s)",
        rec.cases.len(),
        rec.runtime_s
    );
    super::record::TargetRow::print_all(&rec.targets);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_case_lists_and_flags() {
        assert_eq!(parse_list("1,9,17").unwrap(), vec![1, 9, 17]);
        assert_eq!(parse_list("1-3,20").unwrap(), vec![1, 2, 3, 20]);
        assert!(parse_list("3-1").is_err());
        assert!(parse_list("x").is_err());
        let o = parse(&["--check".into(), "--cases".into(), "9".into(), "--no-closed-loop".into()])
            .unwrap();
        assert_eq!(
            o,
            Options { check: true, cases: vec![9], closed_loop: false, local_loop: false }
        );
        assert!(parse(&["--bogus".into()]).is_err());
    }
}
