//! The machine-readable endo V&V record `docs/vv/endo.json` (serde types; the file format of
//! this table lives here) and the report's published numbers it is compared with (§6.2
//! Table 1, typed in from the report text).
//!
//! Structured per table so that the closed-loop Tables 2–3 (§6.3) can be added beside
//! `open_loop` without changing the Table 1 fields.

use serde::{Deserialize, Serialize};

/// Schema version of `docs/vv/endo.json`.
pub const SCHEMA: u32 = 1;

/// One published (t_f, m_f) pair.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TfMf {
    /// Final time, s.
    pub t_f_s: f64,
    /// Final mass, kg.
    pub m_f_kg: f64,
}

/// The report's Table 1 row of a mission (FD, SOCS 100 nodes, DIDO 20 nodes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Table1Row {
    /// The report's FD method.
    pub fd: TfMf,
    /// SOCS (collocation, 100 nodes, minimum t_f).
    pub socs: TfMf,
    /// DIDO (pseudospectral, 20 nodes, minimum t_f).
    pub dido: TfMf,
}

/// Report Table 1 (§6.2), in mission order 51.6°, 28.5°, Ω = −104°.
pub const TABLE1: [(&str, Table1Row); 3] = [
    (
        "x33-i51.6",
        Table1Row {
            fd: TfMf { t_f_s: 320.48, m_f_kg: 38627.5 },
            socs: TfMf { t_f_s: 321.00, m_f_kg: 38476.2 },
            dido: TfMf { t_f_s: 321.12, m_f_kg: 38471.8 },
        },
    ),
    (
        "x33-i28.5",
        Table1Row {
            fd: TfMf { t_f_s: 317.73, m_f_kg: 39135.7 },
            socs: TfMf { t_f_s: 318.05, m_f_kg: 39011.0 },
            dido: TfMf { t_f_s: 318.18, m_f_kg: 39007.2 },
        },
    ),
    (
        "x33-i51.6-raan-104",
        Table1Row {
            fd: TfMf { t_f_s: 322.71, m_f_kg: 38220.1 },
            socs: TfMf { t_f_s: 322.33, m_f_kg: 38236.5 },
            dido: TfMf { t_f_s: 322.81, m_f_kg: 38166.9 },
        },
    ),
];

/// Insertion residuals: achieved − target at the last node.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct Insertion {
    /// r_f − r*, m.
    pub d_r_m: f64,
    /// V_f − V*, m/s.
    pub d_v_m_s: f64,
    /// γ_f − γ*, deg.
    pub d_gamma_deg: f64,
    /// i_f − i*, deg.
    pub d_i_deg: f64,
    /// Ω_f − Ω*, deg (five-constraint missions).
    pub d_raan_deg: Option<f64>,
}

/// The Δv budget of a solution (integrals along the nodes, trapezoid rule), m/s.
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct DvBudget {
    /// Ideal Δv c·ln(m₀/m_f) from the start of guidance.
    pub ideal_m_s: f64,
    /// ∫ p A_e/m dt: thrust lost to back pressure (eq. 13).
    pub back_pressure_m_s: f64,
    /// ∫ A/m dt: axial aerodynamic force.
    pub axial_aero_m_s: f64,
    /// ∫ g sin γ dt (γ from the inertial velocity): gravity loss.
    pub gravity_m_s: f64,
    /// Inertial speed gained, |V_f| − |V₀|.
    pub speed_gain_m_s: f64,
}

/// Our open-loop FD solve of a mission (Table 1 column "ours").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OpenLoop {
    /// Whether the cold solve (continuation + secant) converged.
    pub converged: bool,
    /// Error message when it did not.
    pub error: Option<String>,
    /// Mesh intervals (nodes − 1 … the report's "100 nodes" as M = 100 intervals).
    pub intervals: usize,
    /// Final time, mission s.
    pub t_f_s: f64,
    /// Final mass, kg.
    pub m_f_kg: f64,
    /// Total Newton iterations (all ε steps and all t_f; full and chord steps, i.e. linear
    /// solves).
    pub newton_iterations: usize,
    /// Jacobian evaluations (= LU factorisations; chord steps reuse the factors,
    /// `ascent_endo::newton`). 0 in records written before chord steps existed.
    #[serde(default)]
    pub jacobian_evals: usize,
    /// Continuation ε steps (including retries).
    pub epsilon_steps: usize,
    /// Halvings of the ε step.
    pub epsilon_halvings: usize,
    /// Secant iterations on t_f.
    pub secant_iterations: usize,
    /// Residual evaluations.
    pub residual_evals: usize,
    /// Final ‖E‖₂ (nd).
    pub residual_norm: f64,
    /// Largest |qα| over the nodes, Pa·rad.
    pub max_q_alpha_pa_rad: f64,
    /// Nodes on the |qα| limit.
    pub q_alpha_limited_nodes: usize,
    /// Largest thrust acceleration (axial, with back pressure) over the nodes, m/s².
    pub max_thrust_accel_m_s2: f64,
    /// Largest dynamic pressure over the nodes, Pa.
    pub max_q_pa: f64,
    /// Insertion residuals.
    pub insertion: Insertion,
    /// Δv budget.
    pub budget: DvBudget,
    /// Wall time, ms (informative only: never drift-checked).
    pub solve_ms: f64,
}

/// The independent collocation optimum (docs/vv/endo-crosscheck.json).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Collocation {
    /// Final time, s.
    pub t_f_s: f64,
    /// Final mass, kg.
    pub m_f_kg: f64,
    /// IPOPT converged.
    pub converged: bool,
    /// |m_f(2× mesh) − m_f|, kg, when the mesh check ran.
    pub mesh_delta_m_f_kg: Option<f64>,
}

/// The initial state after the vertical rise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Start {
    /// Mission time, s.
    pub time_s: f64,
    /// Altitude over the site sphere, m.
    pub altitude_m: f64,
    /// Earth-relative speed, m/s.
    pub speed_rel_m_s: f64,
    /// Mass, kg.
    pub mass_kg: f64,
}

/// One mission.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Mission {
    /// Mission name (file stem).
    pub name: String,
    /// Mission file, relative to the workspace.
    pub file: String,
    /// Target in words.
    pub target: String,
    /// Launch mass, kg.
    pub launch_mass_kg: f64,
    /// Dry mass, kg.
    pub dry_mass_kg: f64,
    /// Total vacuum thrust, N.
    pub thrust_vac_newton: f64,
    /// Total nozzle exit (back-pressure) area, m².
    pub exit_area_m2: f64,
    /// |qα| limit, Pa·rad.
    pub q_alpha_limit_pa_rad: f64,
    /// Thrust-acceleration limit, m/s².
    pub accel_limit_m_s2: f64,
    /// State after the vertical rise.
    pub start: Start,
    /// Table 1: our open loop.
    pub open_loop: OpenLoop,
    /// Table 1: the report's row.
    pub report: Table1Row,
    /// Table 1: the collocation column.
    pub collocation: Option<Collocation>,
}

/// Launch-mass sensitivity of the first mission (the fixture's launch mass is a first estimate,
/// report-notes.md: "choose it so that the 51.6° mission lands near Table 1's t_f").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LaunchMassStudy {
    /// Mission studied.
    pub mission: String,
    /// Launch-mass change of the second solve, kg.
    pub delta_kg: f64,
    /// t_f of the second solve, s.
    pub t_f_s: f64,
    /// m_f of the second solve, kg.
    pub m_f_kg: f64,
    /// dt_f/dm₀ (finite difference), s/kg.
    pub dtf_dm0_s_per_kg: f64,
    /// dm_f/dm₀ (finite difference).
    pub dmf_dm0: f64,
    /// Launch mass that would put t_f on the report's FD value (linear), kg.
    pub m0_for_report_tf_kg: f64,
    /// m_f at that launch mass (linear), kg.
    pub m_f_at_report_tf_kg: f64,
    /// The same mission without the back-pressure loss (nozzle exit area 0), if it converged.
    pub no_back_pressure: Option<TfMf>,
}

/// A target of the issue as a pass/fail row (the exo record's type; same JSON shape).
pub use super::record::TargetRow;

/// The whole `docs/vv/endo.json`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EndoVvRecord {
    /// [`SCHEMA`].
    pub schema: u32,
    /// The command that wrote it.
    pub generated_by: String,
    /// Table 1 (§6.2), one entry per mission.
    pub missions: Vec<Mission>,
    /// Targets of the issue.
    pub targets: Vec<TargetRow>,
    /// Launch-mass sensitivity (None if a solve failed).
    pub launch_mass_study: Option<LaunchMassStudy>,
    /// Table 2 (§6.3): closed loop without wind, one entry per mission.
    #[serde(default)]
    pub closed_loop_calm: Vec<super::endo_closed::ClosedLoopRow>,
    /// Table 3 (§6.3): closed loop with winds (perfect knowledge), ten pairs per mission.
    #[serde(default)]
    pub closed_loop_winds: Vec<super::endo_closed::ClosedLoopRow>,
    /// The told ≠ flown table: the Table 3 pairs with the guidance told the smoothed profile and
    /// the vehicle flying the raw one.
    #[serde(default)]
    pub closed_loop_told_not_flown: Vec<super::endo_closed::ClosedLoopRow>,
    /// Wall time of the run, s (informative).
    pub runtime_s: f64,
}
