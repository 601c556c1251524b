//! The summary of a campaign ([`CampaignSummary`], `summary.json` and `summary.md`): the
//! insertion rate with its 95 % Wilson score interval, failed guidance cycles, the statistics
//! of the insertion conditions over the inserted runs in the form of report Table 20 (mean,
//! standard deviation, maximum, minimum of r_f, V_f, γ_f, i, a, e, m_f and the peak α_t q),
//! the statistics of the drawn dispersions over all runs (a check of the sampling against
//! Tables 16 and 19), and the failed runs with their reasons. Everything in it is a function
//! of the rows only (no wall times), so a merged campaign's summary is the same bytes as an
//! unsharded one's.

use serde::{Deserialize, Serialize};

use super::campaign::{McError, RunOutcome};
use super::table::RunTable;
use crate::output::{MetricStatistics, statistics};

/// 1 psf·deg in Pa·rad (47.880259 Pa × π/180 rad; report-notes.md "psf-deg").
pub const PSF_DEG_PA_RAD: f64 = 47.880_258_980_335_84 * std::f64::consts::PI / 180.0;

/// z of the two-sided 95 % normal interval.
const Z_95: f64 = 1.959_963_984_540_054;

/// A run that did not insert.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FailedRun {
    /// Run index.
    pub run: usize,
    /// Why, in words.
    pub reason: String,
}

/// `summary.json` of `ascent mc` (module doc).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CampaignSummary {
    /// Always `"mc"`.
    pub command: String,
    /// Mission name.
    pub mission: String,
    /// Master seed.
    pub master_seed: u64,
    /// Runs of the whole campaign (all shards).
    pub campaign_runs: usize,
    /// `K/N` for one shard's output (`None`: the whole campaign, flown at once or merged).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shard: Option<String>,
    /// Runs in this output.
    pub n_runs: usize,
    /// Runs that reached insertion and passed the physics checks.
    pub n_inserted: usize,
    /// n_inserted / n_runs.
    pub insertion_rate: f64,
    /// 95 % Wilson score interval of the insertion rate, [low, high].
    pub insertion_rate_wilson_95: [f64; 2],
    /// Failed guidance cycles over all runs.
    pub failed_cycles_total: usize,
    /// Runs with at least one failed guidance cycle.
    pub runs_with_failed_cycles: usize,
    /// Most failed cycles in one run.
    pub max_failed_cycles: usize,
    /// Statistics of the insertion conditions and peaks over the inserted runs (Table 20).
    pub statistics: Vec<MetricStatistics>,
    /// Statistics of the drawn δ of each dispersion over all runs (columns of `runs.csv`).
    pub draw_statistics: Vec<MetricStatistics>,
    /// Runs that did not insert, by index.
    pub failures: Vec<FailedRun>,
}

/// The 95 % Wilson score interval of `successes` out of `n` ([0, 1] for n = 0).
pub fn wilson_interval(successes: usize, n: usize) -> [f64; 2] {
    if n == 0 {
        return [0.0, 1.0];
    }
    let n_f = n as f64;
    let p = successes as f64 / n_f;
    let z2 = Z_95 * Z_95;
    let denom = 1.0 + z2 / n_f;
    let centre = (p + z2 / (2.0 * n_f)) / denom;
    let half = Z_95 * (p * (1.0 - p) / n_f + z2 / (4.0 * n_f * n_f)).sqrt() / denom;
    [(centre - half).max(0.0), (centre + half).min(1.0)]
}

/// The Table 20 rows: (metric, label, value of a run).
type Metric = (&'static str, &'static str, fn(&RunOutcome) -> f64);

const METRICS: [Metric; 13] = [
    ("r_m", "r_f (m)", |r| r.r_m),
    ("v_m_s", "V_f (m/s)", |r| r.v_m_s),
    ("fpa_deg", "γ_f (deg)", |r| r.fpa_deg),
    ("i_deg", "i (deg)", |r| r.i_deg),
    ("raan_deg", "Ω (deg)", |r| r.raan_deg),
    ("a_m", "a (m)", |r| r.a_m),
    ("e", "e", |r| r.e),
    ("final_mass_kg", "m_f (kg)", |r| r.final_mass_kg),
    ("peak_q_alpha_psf_deg", "peak α_t q (psf-deg)", |r| r.peak_q_alpha_pa_rad / PSF_DEG_PA_RAD),
    ("peak_q_alpha_pa_rad", "peak α_t q (Pa·rad)", |r| r.peak_q_alpha_pa_rad),
    ("peak_q_pa", "peak q (Pa)", |r| r.peak_q_pa),
    ("flight_time_s", "t_f (s)", |r| r.flight_time_s),
    ("failed_cycles", "failed guidance cycles", |r| r.failed_cycles as f64),
];

impl CampaignSummary {
    /// The summary of `table` (rows by run index) of mission `mission`.
    pub fn new(
        mission: &str,
        master_seed: u64,
        campaign_runs: usize,
        shard: Option<String>,
        table: &RunTable,
    ) -> Self {
        let rows = &table.rows;
        let inserted: Vec<&RunOutcome> = rows.iter().filter(|r| r.inserted).collect();
        let n_inserted = inserted.len();
        let n_runs = rows.len();
        let statistics_out = METRICS
            .iter()
            .filter_map(|(name, _, f)| {
                statistics(name, &inserted.iter().map(|r| f(r)).collect::<Vec<_>>())
            })
            .collect();
        let draw_statistics = table
            .dispersion_columns
            .iter()
            .enumerate()
            .filter_map(|(j, name)| {
                statistics(name, &rows.iter().map(|r| r.dispersions[j]).collect::<Vec<_>>())
            })
            .collect();
        Self {
            command: "mc".to_owned(),
            mission: mission.to_owned(),
            master_seed,
            campaign_runs,
            shard,
            n_runs,
            n_inserted,
            insertion_rate: if n_runs == 0 { 0.0 } else { n_inserted as f64 / n_runs as f64 },
            insertion_rate_wilson_95: wilson_interval(n_inserted, n_runs),
            failed_cycles_total: rows.iter().map(|r| r.failed_cycles).sum(),
            runs_with_failed_cycles: rows.iter().filter(|r| r.failed_cycles > 0).count(),
            max_failed_cycles: rows.iter().map(|r| r.failed_cycles).max().unwrap_or(0),
            statistics: statistics_out,
            draw_statistics,
            failures: rows
                .iter()
                .filter(|r| !r.inserted)
                .map(|r| FailedRun {
                    run: r.run,
                    reason: r.failure.clone().unwrap_or_else(|| "not inserted".into()),
                })
                .collect(),
        }
    }

    /// Whether every run inserted.
    pub fn all_inserted(&self) -> bool {
        self.n_inserted == self.n_runs
    }

    /// `summary.json` (pretty, newline-terminated).
    ///
    /// # Errors
    /// [`McError::Io`] if serialisation fails.
    pub fn json(&self) -> Result<String, McError> {
        serde_json::to_string_pretty(self).map(|s| s + "\n").map_err(|e| McError::Io {
            path: super::SUMMARY_JSON_FILE.into(),
            message: e.to_string(),
        })
    }

    /// The insertion-rate line: "500/500 inserted (100.0 %, 95 % Wilson interval 99.2–100.0 %)".
    pub fn rate_line(&self) -> String {
        let [lo, hi] = self.insertion_rate_wilson_95;
        format!(
            "{}/{} inserted ({:.1} %, 95 % Wilson interval {:.1}–{:.1} %)",
            self.n_inserted,
            self.n_runs,
            100.0 * self.insertion_rate,
            100.0 * lo,
            100.0 * hi
        )
    }

    /// `summary.md`: the Table 20 form (module doc).
    pub fn markdown(&self) -> String {
        use std::fmt::Write as _;
        let mut s = String::new();
        let shard = self.shard.as_ref().map(|k| format!(", shard {k}")).unwrap_or_default();
        let _ = writeln!(s, "# Monte Carlo: {}{shard}\n", self.mission);
        let _ = writeln!(
            s,
            "Master seed {}, {} of {} campaign runs. {}.\n",
            self.master_seed,
            self.n_runs,
            self.campaign_runs,
            self.rate_line()
        );
        let _ = writeln!(
            s,
            "Failed guidance cycles: {} in total, in {} runs (at most {} in one run).\n",
            self.failed_cycles_total, self.runs_with_failed_cycles, self.max_failed_cycles
        );
        let _ = writeln!(
            s,
            "Statistics of the {} inserted runs (report Table 20 form; std is the sample \
             standard deviation):\n",
            self.n_inserted
        );
        let _ = writeln!(s, "| quantity | mean | std. deviation | maximum | minimum |");
        let _ = writeln!(s, "|---|---:|---:|---:|---:|");
        for (name, label, _) in METRICS {
            if let Some(m) = self.statistics.iter().find(|m| m.metric == name) {
                let _ = writeln!(
                    s,
                    "| {label} | {} | {} | {} | {} |",
                    sig(m.mean),
                    sig(m.std),
                    sig(m.max),
                    sig(m.min)
                );
            }
        }
        if !self.draw_statistics.is_empty() {
            let _ = writeln!(s, "\nDrawn dispersions δ over all {} runs:\n", self.n_runs);
            let _ = writeln!(s, "| column | mean | std. deviation | maximum | minimum |");
            let _ = writeln!(s, "|---|---:|---:|---:|---:|");
            for m in &self.draw_statistics {
                let _ = writeln!(
                    s,
                    "| {} | {} | {} | {} | {} |",
                    m.metric,
                    sig(m.mean),
                    sig(m.std),
                    sig(m.max),
                    sig(m.min)
                );
            }
        }
        if self.failures.is_empty() {
            let _ = writeln!(s, "\nEvery run inserted.");
        } else {
            let _ = writeln!(s, "\nRuns that did not insert:\n");
            for f in &self.failures {
                let _ = writeln!(s, "- run {}: {}", f.run, f.reason);
            }
        }
        s
    }
}

/// A value with 9 significant digits (Table 20 prints up to 9).
fn sig(x: f64) -> String {
    if x == 0.0 || !x.is_finite() {
        return format!("{x}");
    }
    let digits = 9_i32 - 1 - x.abs().log10().floor() as i32;
    format!("{x:.*}", digits.clamp(0, 12) as usize)
}
