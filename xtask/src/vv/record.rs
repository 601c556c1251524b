//! The machine-readable V&V record `docs/vv/exo.json` (serde types; the file format of this
//! table lives here, not in the domain crates) and the per-case differences derived from it.

use serde::{Deserialize, Serialize};

/// Schema version of `docs/vv/exo.json`.
pub const SCHEMA: u32 = 1;

/// One published row of the report (Tables 7, 8, 10, 11, 13).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct RowRecord {
    /// Coast, s.
    pub coast_s: f64,
    /// Second burn, s.
    pub burn_s: f64,
    /// Final mass, kg.
    pub final_mass_kg: f64,
    /// True anomaly at insertion, deg (None: N/A).
    pub true_anomaly_deg: Option<f64>,
}

/// The report's three rows of a case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ReportRecord {
    /// Provenance, e.g. "report Table 8".
    pub source: String,
    /// OTIS (direct collocation) row.
    pub otis: RowRecord,
    /// AMS open-loop row.
    pub ams: RowRecord,
    /// AMS closed-loop row.
    pub ams_closed_loop: RowRecord,
}

/// Our open-loop AMS solve (cold start, `ascent_exo::solve`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpenLoopRecord {
    /// Whether the cold solve converged.
    pub converged: bool,
    /// Error message when it did not.
    pub error: Option<String>,
    /// Coast, s.
    pub coast_s: f64,
    /// Second burn, s.
    pub burn_s: f64,
    /// Final mass, kg.
    pub final_mass_kg: f64,
    /// True anomaly at insertion, deg (None for circular targets and Mode 46).
    pub true_anomaly_deg: Option<f64>,
    /// Dog-leg iterations (all passes and seeds tried).
    pub iterations: usize,
    /// Index of the cold-start seed that converged.
    pub seed: usize,
    /// ω-update passes.
    pub passes: usize,
    /// κ₀ of §8 Property 1 (must be > 0).
    pub kappa0: f64,
    /// Wall time of the solve, ms (informative only: never drift-checked).
    pub solve_ms: f64,
}

/// Our closed loop (`ascent_sim::run::fly`): the flown trajectory under inverse-square gravity.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoopRecord {
    /// Whether the flight reached insertion (burn-out of the final burn).
    pub completed: bool,
    /// Error message when it did not.
    pub error: Option<String>,
    /// Flown coast, s.
    pub coast_s: f64,
    /// Flown second burn, s.
    pub burn_s: f64,
    /// Final mass, kg.
    pub final_mass_kg: f64,
    /// True anomaly at insertion, deg (None for circular targets and Mode 46).
    pub true_anomaly_deg: Option<f64>,
    /// Guidance cycles flown.
    pub cycles: usize,
    /// Guidance cycles whose solve failed (previous commands held).
    pub failures: usize,
    /// Insertion errors against the target where targeted: a m, e, i deg, Ω deg, radius m,
    /// speed m/s, flight-path angle deg.
    pub errors: InsertionErrors,
}

/// Insertion errors (achieved − target) of the quantities a mode targets; None elsewhere.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct InsertionErrors {
    /// Δa, m.
    pub d_a_m: Option<f64>,
    /// Δe.
    pub d_e: Option<f64>,
    /// Δi, deg.
    pub d_i_deg: Option<f64>,
    /// ΔΩ, deg.
    pub d_raan_deg: Option<f64>,
    /// Δr, m (Mode 46).
    pub d_r_m: Option<f64>,
    /// ΔV, m/s (Mode 46).
    pub d_v_m_s: Option<f64>,
    /// Δγ, deg (Modes 43, 51, 46).
    pub d_gamma_deg: Option<f64>,
}

/// The independent collocation optimum of `docs/vv/exo-crosscheck.json`.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct CollocationRecord {
    /// Coast, s.
    pub coast_s: f64,
    /// Second burn, s.
    pub burn_s: f64,
    /// Final mass, kg.
    pub final_mass_kg: f64,
    /// True anomaly at insertion, deg.
    pub true_anomaly_deg: Option<f64>,
    /// Whether IPOPT converged.
    pub converged: bool,
}

/// Differences of a case (ours − reference; None when a side is missing).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DiffRecord {
    /// Open-loop burn − AMS burn, s.
    pub burn_ol_minus_ams_s: Option<f64>,
    /// Open-loop burn − OTIS burn, s.
    pub burn_ol_minus_otis_s: Option<f64>,
    /// Closed-loop burn − AMS closed-loop burn, s.
    pub burn_cl_minus_ams_cl_s: Option<f64>,
    /// Open-loop mass − OTIS mass, kg (same ṁ convention).
    pub mass_ol_minus_otis_kg: Option<f64>,
    /// Closed-loop mass − OTIS mass, kg.
    pub mass_cl_minus_otis_kg: Option<f64>,
    /// Open-loop burn − collocation burn, s.
    pub burn_ol_minus_colloc_s: Option<f64>,
    /// (Open-loop mass − collocation mass) / collocation mass.
    pub mass_ol_minus_colloc_rel: Option<f64>,
    /// Closed-loop mass − collocation mass, kg.
    pub mass_cl_minus_colloc_kg: Option<f64>,
}

/// Everything about one case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CaseRecord {
    /// Report case number.
    pub id: u32,
    /// Mode number.
    pub mode: u32,
    /// Target in words.
    pub target: String,
    /// Our open-loop solve.
    pub open_loop: OpenLoopRecord,
    /// Our closed loop (None when not flown).
    pub closed_loop: Option<ClosedLoopRecord>,
    /// The report's rows.
    pub report: ReportRecord,
    /// The collocation optimum (None when the cross-check JSON is absent or lacks the case).
    pub collocation: Option<CollocationRecord>,
    /// Differences.
    pub diffs: DiffRecord,
}

/// Mean and RMS of a set of differences.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct MeanRms {
    /// Number of values.
    pub n: usize,
    /// Mean.
    pub mean: f64,
    /// Root mean square.
    pub rms: f64,
    /// Largest |value|.
    pub max_abs: f64,
}

/// Per-mode-family summary.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FamilySummary {
    /// Mode number.
    pub mode: u32,
    /// Cases in the family that were run.
    pub cases: Vec<u32>,
    /// Open-loop burn − AMS, s.
    pub burn_ol_minus_ams_s: Option<MeanRms>,
    /// Open-loop burn − OTIS, s.
    pub burn_ol_minus_otis_s: Option<MeanRms>,
    /// Closed-loop burn − AMS closed-loop, s.
    pub burn_cl_minus_ams_cl_s: Option<MeanRms>,
    /// Open-loop mass − OTIS, kg.
    pub mass_ol_minus_otis_kg: Option<MeanRms>,
    /// Open-loop burn − collocation, s.
    pub burn_ol_minus_colloc_s: Option<MeanRms>,
    /// Open-loop mass − collocation, relative.
    pub mass_ol_minus_colloc_rel: Option<MeanRms>,
}

/// One cost-ordering check t(easy) ≤ t(hard).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OrderingRecord {
    /// The relation, e.g. "t(31) <= t(43)".
    pub relation: String,
    /// Case of the less constrained mode.
    pub easy_case: u32,
    /// Case of the more constrained mode.
    pub hard_case: u32,
    /// Margins t(hard) − t(easy), s, per source: ours open-loop (independent solves).
    pub ours_open_loop_s: Option<f64>,
    /// Ours, the easy case re-solved in the gravity model of the hard case's solution (one
    /// ω pass warm from it): the comparison the optimality argument is about.
    pub ours_same_model_s: Option<f64>,
    /// Ours closed loop.
    pub ours_closed_loop_s: Option<f64>,
    /// Report AMS.
    pub ams_s: f64,
    /// Report OTIS.
    pub otis_s: f64,
    /// Collocation optimum.
    pub collocation_s: Option<f64>,
}

/// A target of the issue as a pass/fail row.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TargetRow {
    /// What is required.
    pub requirement: String,
    /// What was measured.
    pub measured: String,
    /// Pass, fail, or None when it could not be evaluated (missing input).
    pub pass: Option<bool>,
}

impl TargetRow {
    /// Prints the rows, one `PASS|FAIL|n/a  requirement — measured` line each.
    pub fn print_all(rows: &[TargetRow]) {
        for t in rows {
            let p = match t.pass {
                Some(true) => "PASS",
                Some(false) => "FAIL",
                None => "n/a ",
            };
            println!("  {p} {} — {}", t.requirement, t.measured);
        }
    }
}

/// The whole `docs/vv/exo.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExoVvRecord {
    /// [`SCHEMA`].
    pub schema: u32,
    /// The command that wrote it.
    pub generated_by: String,
    /// g₀ in our ṁ = T/(g₀ Isp), m/s².
    pub g0_m_s2: f64,
    /// Whether the closed loops were flown.
    pub closed_loop_flown: bool,
    /// Where the closed loop comes from.
    pub closed_loop_source: String,
    /// Cases.
    pub cases: Vec<CaseRecord>,
    /// Per-family summaries.
    pub families: Vec<FamilySummary>,
    /// Cost orderings.
    pub orderings: Vec<OrderingRecord>,
    /// The targets.
    pub targets: Vec<TargetRow>,
    /// Tolerance of the collocation optimum used in the closed-loop target, kg.
    pub collocation_tolerance_kg: Option<f64>,
    /// Wall time of the run, s.
    pub runtime_s: f64,
}
