//! `cargo xtask vv ares1 [--check]` and `cargo xtask vv rlv [--check]`: the §12 Monte Carlo
//! campaigns (`ascent_sim::monte_carlo`), the Ares I 500 runs of Tables 17–20 and the RLV 200
//! runs of Tables 14–16, beside the report → `docs/vv/ares1.md|json`, `docs/vv/rlv.md|json`.
//!
//! `--check` re-flies the first [`CHECK_RUNS`] runs (run k's draws depend on (seed, k) only, so
//! they are the same flights as the campaign's first runs) and fails when one differs from the
//! committed record (inserted or not, m_f beyond 0.5 kg, failed cycles) or misses the issue's
//! targets (every checked run inserts). Wall times are informative only.

use anyhow::{Context, bail};
use ascent_sim::config::load_mission_file;
use ascent_sim::monte_carlo::{
    CampaignOptions, CampaignSummary, RunOutcome, RunTable, dispersion_columns, run_campaign_with,
};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Runs re-flown by `--check`.
pub const CHECK_RUNS: usize = 16;

/// Wall-clock bound of one V&V run, s (the CLI's is 25 s).
const VV_MAX_WALL_PER_RUN_S: f64 = 600.0;

/// Worker threads of the V&V campaigns (this 2-core machine).
const THREADS: usize = 2;

/// 1 psf·deg in Pa·rad (report-notes.md "psf-deg").
const PSF_DEG_PA_RAD: f64 = 47.880_26 * std::f64::consts::PI / 180.0;

/// One campaign of the V&V.
struct Campaign {
    /// `vv` table name and file stem.
    name: &'static str,
    /// Mission fixture.
    mission: &'static str,
    /// Title of the doc.
    title: &'static str,
    /// The report's statistics (Table 20), when it gives them.
    report: &'static [ReportRow],
    /// What differs from the report and why.
    discussion: &'static str,
}

/// One row of the report's statistics table: (our metric, label, mean, std, max, min).
type ReportRow = (&'static str, &'static str, f64, f64, f64, f64);

/// Report Table 20 (500 dispersed Ares I trajectories), as printed.
const TABLE_20: &[ReportRow] = &[
    ("r_m", "r_f (m)", 6_507_775.52, 0.56, 6_507_776.95, 6_507_773.02),
    ("v_m_s", "V_f (m/s)", 7_797.74, 0.10, 7_798.022_71, 7_797.34),
    ("fpa_deg", "γ_f (deg)", 0.8089, 0.0061, 0.823_64, 0.7832),
    ("i_deg", "i (deg)", 51.600_01, 0.000_01, 51.600_07, 51.599_94),
    ("a_m", "a (m)", 6_460_810.91, 165.29, 6_461_273.58, 6_460_149.90),
    ("e", "e", 0.015_88, 0.0001, 0.016_11, 0.015_49),
    ("final_mass_kg", "m_f (kg)", 45_827.58, 336.45, 46_588.25, 44_490.092),
    ("peak_q_alpha_psf_deg", "peak α_t q (psf-deg)", 1_362.44, 327.91, 2_827.64, 705.82),
];

const CAMPAIGNS: [Campaign; 2] = [
    Campaign {
        name: "ares1",
        mission: "ares-i-iss.ron",
        title: "Ares I Monte Carlo (§12.2, Tables 17–20)",
        report: TABLE_20,
        discussion: ARES1_DISCUSSION,
    },
    Campaign {
        name: "rlv",
        mission: "rlv-mc.ron",
        title: "RLV Monte Carlo (§12.1, Tables 14–16)",
        report: &[],
        discussion: RLV_DISCUSSION,
    },
];

/// One run as committed (what `--check` compares).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignRun {
    /// Run index.
    pub run: usize,
    /// Wind pair flown.
    pub wind_pair: Option<usize>,
    /// Inserted and passed the physics checks.
    pub inserted: bool,
    /// Why not.
    pub failure: Option<String>,
    /// Final mass, kg (`None`: the run did not fly).
    pub final_mass_kg: Option<f64>,
    /// Final speed, m/s.
    pub v_m_s: Option<f64>,
    /// Final radius, m.
    pub r_m: Option<f64>,
    /// Failed guidance cycles.
    pub failed_cycles: usize,
}

/// The committed record of one campaign.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignRecord {
    /// Schema version.
    pub schema: u32,
    /// Mission fixture.
    pub mission: String,
    /// The campaign's summary (the `summary.json` of `ascent mc`).
    pub summary: CampaignSummary,
    /// Every run.
    pub runs: Vec<CampaignRun>,
}

fn fly(
    c: &Campaign,
    runs: Option<usize>,
) -> anyhow::Result<(Vec<RunOutcome>, CampaignSummary, f64)> {
    let root = super::workspace_root();
    let path = root.join("fixtures/missions").join(c.mission);
    let mission = load_mission_file(&path)?;
    let mut options = CampaignOptions::from_mission(&mission, THREADS)?;
    // The V&V outcome must not depend on the machine's speed: the CLI's per-run wall-clock
    // bound becomes a generous one (a run that reaches it is still recorded as failed).
    options.fly.max_wall_s = Some(VV_MAX_WALL_PER_RUN_S);
    if let Some(n) = runs {
        options.runs = n.min(options.runs);
    }
    let t = Instant::now();
    let rows = run_campaign_with(&mission, &options, &|_| {})
        .with_context(|| format!("campaign {}", c.mission))?;
    let wall_s = t.elapsed().as_secs_f64();
    let table = RunTable { dispersion_columns: dispersion_columns(&mission)?, rows: rows.clone() };
    let summary = CampaignSummary::new(&mission.name, options.seed, options.runs, None, &table);
    Ok((rows, summary, wall_s))
}

fn record_of(c: &Campaign, rows: &[RunOutcome], summary: CampaignSummary) -> CampaignRecord {
    CampaignRecord {
        schema: 1,
        mission: c.mission.to_owned(),
        summary,
        runs: rows
            .iter()
            .map(|r| CampaignRun {
                run: r.run,
                wind_pair: r.wind_pair,
                inserted: r.inserted,
                failure: r.failure.clone(),
                final_mass_kg: finite(r.final_mass_kg),
                v_m_s: finite(r.v_m_s),
                r_m: finite(r.r_m),
                failed_cycles: r.failed_cycles,
            })
            .collect(),
    }
}

fn finite(x: f64) -> Option<f64> {
    x.is_finite().then_some(x)
}

/// The statistic `metric` of the inserted runs (`None` when absent).
fn stat<'a>(
    s: &'a CampaignSummary,
    metric: &str,
) -> Option<&'a ascent_sim::output::MetricStatistics> {
    s.statistics.iter().find(|m| m.metric == metric)
}

fn markdown(c: &Campaign, rec: &CampaignRecord, wall_s: f64) -> String {
    let s = &rec.summary;
    let mut md = format!(
        "# {}\n\nGenerated by `cargo xtask vv {}` (do not edit; rerun). Machine-readable twin: \
         `docs/vv/{}.json`, which `cargo xtask vv {} --check` compares the first {CHECK_RUNS} runs \
         against (re-flown: inserted, m_f within 0.5 kg, failed cycles equal).\n\n\
         - **Campaign**: `ascent mc fixtures/missions/{}` — {} runs, master seed {}; run k \
         draws its wind pair, its vehicle and aerodynamic dispersions and its atmosphere seed \
         from (seed, k) alone (`docs/monte-carlo.md`). The guidance plans with the mission's \
         nominal models and is told the smoothed profile of the run's wind pair; the \
         simulator flies the dispersed vehicle, aerodynamics and atmosphere and the raw wind \
         profile.\n- **Targets** (the Monte Carlo issue): every run inserts; ≥ 99 % of the runs \
         with zero failed guidance cycles; for Ares I an insertion spread at least as tight \
         as Table 20 and peak α_t q ≤ 3000 psf-deg in every run.\n\n",
        c.title, c.name, c.name, c.name, c.mission, s.campaign_runs, s.master_seed,
    );
    md.push_str(&format!("**{}.**\n\n", s.rate_line()));
    let zero_failed = s.n_runs - s.runs_with_failed_cycles;
    md.push_str(&format!(
        "Runs with zero failed guidance cycles: {zero_failed}/{} ({:.1} %); failed cycles {} in \
         total, at most {} in one run.\n\n",
        s.n_runs,
        100.0 * zero_failed as f64 / s.n_runs.max(1) as f64,
        s.failed_cycles_total,
        s.max_failed_cycles
    ));
    if !s.failures.is_empty() {
        md.push_str("Runs that did not insert:\n\n");
        for f in &s.failures {
            md.push_str(&format!("- run {}: {}\n", f.run, f.reason));
        }
        md.push('\n');
    }
    md.push_str(
        "| quantity | mean | std | max | min | report mean | report std | report max | report min |\n\
         |---|---:|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    let rows: Vec<(&str, &str, Option<[f64; 4]>, f64)> = if c.report.is_empty() {
        vec![
            ("r_m", "r_f (m)", None, 1.0),
            ("v_m_s", "V_f (m/s)", None, 1.0),
            ("fpa_deg", "γ_f (deg)", None, 1.0),
            ("i_deg", "i (deg)", None, 1.0),
            ("raan_deg", "Ω (deg)", None, 1.0),
            ("a_m", "a (m)", None, 1.0),
            ("e", "e", None, 1.0),
            ("final_mass_kg", "m_f (kg)", None, 1.0),
            ("peak_q_pa", "peak q (Pa)", None, 1.0),
        ]
    } else {
        c.report
            .iter()
            .map(|&(m, l, mean, std, max, min)| {
                let scale = if m == "peak_q_alpha_psf_deg" { 1.0 / PSF_DEG_PA_RAD } else { 1.0 };
                let ours = if m == "peak_q_alpha_psf_deg" { "peak_q_alpha_pa_rad" } else { m };
                (ours, l, Some([mean, std, max, min]), scale)
            })
            .collect()
    };
    for (metric, label, report, scale) in rows {
        let Some(x) = stat(s, metric) else { continue };
        let r = report.map_or_else(
            || "— | — | — | —".to_owned(),
            |[a, b, c, d]| format!("{a} | {b} | {c} | {d}"),
        );
        md.push_str(&format!(
            "| {label} | {:.6} | {:.6} | {:.6} | {:.6} | {r} |\n",
            x.mean * scale,
            x.std * scale,
            x.max * scale,
            x.min * scale
        ));
    }
    md.push_str(&format!(
        "\nWall time of the campaign: {wall_s:.0} s on {THREADS} threads (this machine, \
         informative only).\n"
    ));
    md.push_str(c.discussion);
    md
}

const ARES1_DISCUSSION: &str = r#"
## Against the report

- **Dispersions** (`docs/monte-carlo.md`): Table 19 as written in `ares-i-iss.ron` (SRB mass
  flow and thrust, J-2X thrust and I_sp, C_A and C_N), the KSC-February density and pressure
  dispersions, and one pair of the committed synthetic wind library per run. The wind library
  and the atmosphere dispersion are not the report's data (neither is published).
- **Cut-off**: in the exo guidance's terminal hold the cut-off instant is re-predicted every
  cycle from the sensed thrust Δv and mass flow (`ascent_sim::guidance`, "Terminal phase"):
  a J-2X thrust the guidance is not told would otherwise become a speed error at insertion of
  ≈ 1 m/s per 1σ. The held steering is corrected every hold cycle for the same sensed thrust
  (`ascent_sim::guidance::terminal_steering`: a pitch correction linear in time that brings
  the predicted radius and radial speed at the sensed cut-off to the plan's). Without it the
  J-2X thrust draw becomes the r_f spread (2.7–2.9 m std, correlation −0.999 with the draw,
  measured on the first 60 runs and on the whole campaign before the correction); with it r_f
  and γ_f are at the millimetre and 1e-7° level, and the spread of a comes from V_f.
- **m_f** is ≈ 4.5 t above Table 20: the surrogate Ares I (aerodynamics, RSRM-shaped SRB
  trace) has a ≈ 4 t propellant margin on the nominal mission (`docs/vv/ascent.md`); the
  spread of m_f is the comparable figure.
- **Peak α_t q** sits at the 3000 psf-deg with-winds limit in the runs where the load-relief
  limiter of the default attitude law engages, against the report's 1362 psf-deg mean: the
  report's guidance flies its own attitude law through its winds; ours holds the limit in the
  raw wind.
"#;

const RLV_DISCUSSION: &str = r#"
## Against the report

- The report gives no statistics table for the RLV (§12.1, Figs. 30–36); it states that all
  200 dispersed runs reach orbit. Dispersions: Table 16 as corrected in report-notes.md, no
  atmosphere dispersion (§12.1 names only Table 16 and the winds).
- **Cut-off**: as for Ares I, the exo guidance's terminal hold re-predicts the cut-off from the
  sensed thrust and corrects the held steering for it (`docs/vv/ares1.md`).
"#;

/// `cargo xtask vv ares1|rlv [--check]`.
pub fn run(name: &str, args: &[String]) -> anyhow::Result<()> {
    let Some(c) = CAMPAIGNS.iter().find(|c| c.name == name) else {
        bail!("unknown campaign {name}");
    };
    let check = match args {
        [] => false,
        [a] if a == "--check" => true,
        _ => bail!("usage: cargo xtask vv {name} [--check]"),
    };
    let root = super::workspace_root();
    let json_path = root.join(format!("docs/vv/{name}.json"));
    if check {
        let text = std::fs::read_to_string(&json_path)
            .with_context(|| format!("reading {}", json_path.display()))?;
        let old: CampaignRecord = serde_json::from_str(&text)?;
        let (rows, _, wall_s) = fly(c, Some(CHECK_RUNS))?;
        let mut problems = Vec::new();
        for r in &rows {
            let Some(o) = old.runs.iter().find(|o| o.run == r.run) else {
                problems.push(format!("run {}: not in the committed record", r.run));
                continue;
            };
            if r.inserted != o.inserted {
                problems.push(format!(
                    "run {}: inserted {} (committed {})",
                    r.run, r.inserted, o.inserted
                ));
            }
            if !r.inserted {
                problems.push(format!(
                    "run {}: did not insert: {}",
                    r.run,
                    r.failure.clone().unwrap_or_default()
                ));
            }
            let same_mass = match (finite(r.final_mass_kg), o.final_mass_kg) {
                (Some(a), Some(b)) => (a - b).abs() <= 0.5,
                (None, None) => true,
                _ => false,
            };
            if !same_mass {
                problems.push(format!(
                    "run {}: m_f {:.2} kg (committed {:?})",
                    r.run, r.final_mass_kg, o.final_mass_kg
                ));
            }
            if r.failed_cycles != o.failed_cycles {
                problems.push(format!(
                    "run {}: {} failed cycles (committed {})",
                    r.run, r.failed_cycles, o.failed_cycles
                ));
            }
        }
        if !problems.is_empty() {
            bail!("vv {name} --check: {} problem(s):\n{}", problems.len(), problems.join("\n"));
        }
        println!(
            "vv {name} --check: the first {} runs match {} and insert ({wall_s:.1} s)",
            rows.len(),
            json_path.display()
        );
        return Ok(());
    }
    let (rows, summary, wall_s) = fly(c, None)?;
    let rec = record_of(c, &rows, summary);
    let md = markdown(c, &rec, wall_s);
    std::fs::write(root.join(format!("docs/vv/{name}.md")), md)?;
    std::fs::write(&json_path, serde_json::to_string_pretty(&rec)? + "\n")?;
    println!(
        "{}: wrote docs/vv/{name}.md and docs/vv/{name}.json ({wall_s:.0} s)",
        rec.summary.rate_line()
    );
    Ok(())
}
