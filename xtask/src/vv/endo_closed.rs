//! The closed-loop rows of `cargo xtask vv endo`: report §6.3 Table 2 (closed loop without
//! wind, q ≤ q_max by the throttle feedback of §4.7 eqs. 49–52, 30 nodes, 1 Hz guidance), flown
//! by `ascent_sim::run::fly` of the mission files — the same code path as `ascent fly` — and
//! compared with the report's FD closed-loop and SOCS open-loop (with q ≤ q_max) columns.
//!
//! Table 3 (closed loop with winds) flies [`TABLE3_PAIRS`] pairs of the committed wind library
//! per mission in the report's setting: "the same smoothed wind profile was used in both the
//! guidance solution and simulation of the launch vehicle dynamics" (§6.3, perfect wind
//! information), |qα| ≤ 1671.32 N·rad/m² (eq. 19). The harder case the report mentions only in
//! words — the guidance told the smoothed profile while the vehicle flies the raw one of about
//! two hours later (`ascent fly --wind-pair N`) — is the told ≠ flown table
//! ([`table3_told_not_flown`]), the same pairs with the same default attitude law (see the
//! `ascent-sim` endo guidance doc, "Winds"). `--check` flies [`TOLD_CHECK_PAIRS`] of it only
//! (CI time); the regeneration flies all [`TABLE3_PAIRS`].
//!
//! The report's numbers are typed in from the report text (Tables 2–3); the surrogate vehicle
//! makes ours differ (Table 1 discussion in `docs/vv/endo.md`).

use ascent_sim::config::load_mission_file;
use ascent_sim::run::{FlyOptions, fly};
use serde::{Deserialize, Serialize};
use std::path::Path;

use super::endo_record::TfMf;

/// The report's Table 2 row of a mission: FD closed loop and SOCS open loop with q ≤ q_max.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Table2Row {
    /// The report's FD guidance in closed loop (30 nodes, no wind).
    pub fd_closed_loop: TfMf,
    /// SOCS open loop with the dynamic-pressure constraint (18).
    pub socs_open_loop: TfMf,
}

/// Report Table 2 (§6.3), in mission order 51.6°, 28.5°, Ω = −104°.
pub const TABLE2: [(&str, Table2Row); 3] = [
    (
        "x33-i51.6",
        Table2Row {
            fd_closed_loop: TfMf { t_f_s: 326.57, m_f_kg: 38182.4 },
            socs_open_loop: TfMf { t_f_s: 323.23, m_f_kg: 38293.6 },
        },
    ),
    (
        "x33-i28.5",
        Table2Row {
            fd_closed_loop: TfMf { t_f_s: 323.59, m_f_kg: 38706.7 },
            socs_open_loop: TfMf { t_f_s: 320.24, m_f_kg: 38828.6 },
        },
    ),
    (
        "x33-i51.6-raan-104",
        Table2Row {
            fd_closed_loop: TfMf { t_f_s: 327.33, m_f_kg: 38023.9 },
            socs_open_loop: TfMf { t_f_s: 324.5, m_f_kg: 38054.6 },
        },
    ),
];

/// Insertion-accuracy targets of the issue for every closed-loop flight (Table 3's order).
pub const DR_TARGET_M: f64 = 1.0;
/// Speed-error target, m/s.
pub const DV_TARGET_M_S: f64 = 0.5;
/// Inclination-error target, deg.
pub const DI_TARGET_DEG: f64 = 1e-3;

/// One closed-loop flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ClosedLoopRow {
    /// Mission name.
    pub mission: String,
    /// Wind-library pair flown (`None`: calm).
    pub wind_pair: Option<usize>,
    /// The guidance was told the pair's smoothed profile and the vehicle flew its raw one
    /// (`false`: calm, or perfect wind knowledge).
    #[serde(default)]
    pub told_not_flown: bool,
    /// The guidance cut the engine off on target.
    pub inserted: bool,
    /// Error of the run, if it did not complete.
    pub error: Option<String>,
    /// Cut-off time since lift-off, s.
    pub t_f_s: f64,
    /// Mass at cut-off, kg.
    pub m_f_kg: f64,
    /// Radius error, m.
    pub d_r_m: f64,
    /// Speed error, m/s.
    pub d_v_m_s: f64,
    /// Semi-major-axis error, m.
    pub d_a_m: f64,
    /// Inclination error, deg.
    pub d_i_deg: f64,
    /// RAAN error, deg (missions that target Ω).
    pub d_raan_deg: Option<f64>,
    /// Flight-path-angle error, deg.
    pub d_gamma_deg: f64,
    /// Peak dynamic pressure, Pa (every integration step).
    pub peak_q_pa: f64,
    /// Peak |qα|, N·rad/m².
    pub peak_q_alpha_pa_rad: f64,
    /// Peak axial thrust acceleration, g₀.
    pub peak_axial_g: f64,
    /// The q limit flown to, Pa.
    pub q_max_pa: Option<f64>,
    /// The |qα| limit flown to, N·rad/m².
    pub q_alpha_max_pa_rad: Option<f64>,
    /// Guidance cycles after the vertical rise.
    pub cycles: usize,
    /// Cold-started cycles.
    pub cold_cycles: usize,
    /// Failed cycles (the vehicle flew on the last good solution).
    pub failed_cycles: usize,
    /// Newton iterations over the flight.
    pub newton_iterations: usize,
    /// Largest Newton iteration count of one cycle.
    pub max_cycle_iterations: usize,
    /// Wall time of the whole flight, s (informative; dev or release profile as run).
    pub wall_s: f64,
}

impl ClosedLoopRow {
    /// Whether the flight meets the closed-loop targets.
    pub fn meets_targets(&self) -> bool {
        self.inserted
            && self.failed_cycles == 0
            && self.d_r_m.abs() < DR_TARGET_M
            && self.d_v_m_s.abs() < DV_TARGET_M_S
            && self.d_i_deg.abs() < DI_TARGET_DEG
            && self.d_raan_deg.is_none_or(|d| d.abs() < DI_TARGET_DEG)
    }
}

fn nan_row(mission: &str, wind: Wind, error: String) -> ClosedLoopRow {
    ClosedLoopRow {
        mission: mission.into(),
        wind_pair: wind.pair(),
        told_not_flown: wind.told_not_flown(),
        inserted: false,
        error: Some(error),
        t_f_s: f64::NAN,
        m_f_kg: f64::NAN,
        d_r_m: f64::NAN,
        d_v_m_s: f64::NAN,
        d_a_m: f64::NAN,
        d_i_deg: f64::NAN,
        d_raan_deg: None,
        d_gamma_deg: f64::NAN,
        peak_q_pa: f64::NAN,
        peak_q_alpha_pa_rad: f64::NAN,
        peak_axial_g: f64::NAN,
        q_max_pa: None,
        q_alpha_max_pa_rad: None,
        cycles: 0,
        cold_cycles: 0,
        failed_cycles: 0,
        newton_iterations: 0,
        max_cycle_iterations: 0,
        wall_s: f64::NAN,
    }
}

/// The wind library of Table 3.
pub const WIND_LIBRARY: &str = "fixtures/winds/ksc-february-114.ron";

/// The library pairs flown per mission in Table 3 (the report flies ten per mission).
pub const TABLE3_PAIRS: std::ops::Range<usize> = 0..10;

/// The wind of a closed-loop flight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Wind {
    /// No wind (Table 2).
    Calm,
    /// Library pair N, the vehicle flying the smoothed profile the guidance is told (Table 3).
    Perfect(usize),
    /// Library pair N, the guidance told the smoothed profile, the vehicle flying the raw one.
    ToldNotFlown(usize),
}

impl Wind {
    /// The library pair, if any.
    pub fn pair(self) -> Option<usize> {
        match self {
            Self::Calm => None,
            Self::Perfect(i) | Self::ToldNotFlown(i) => Some(i),
        }
    }

    /// Whether the guidance is told another profile than the vehicle flies.
    pub fn told_not_flown(self) -> bool {
        matches!(self, Self::ToldNotFlown(_))
    }
}

/// Pairs of the told ≠ flown table flown by `vv endo --check` (CI time; the regeneration flies
/// all of [`TABLE3_PAIRS`]).
pub const TOLD_CHECK_PAIRS: [usize; 2] = [0, 1];

/// A closed-loop V&V flight (calm, perfect knowledge or told ≠ flown) ends
/// ([`ascent_sim::flight::FlightOutcome::GuidanceLost`]) after more than this many consecutive
/// failed cycles: a V&V run-time bound (a failed cycle re-tries warm and cold solves, seconds
/// each; one such flight flown to ground impact took 408 s), not a flight rule; such a flight
/// counts as not inserted.
pub const MAX_CONSECUTIVE_FAILURES: u32 = 10;

/// Flies mission `name` (its file under `fixtures/missions/endo/`) in closed loop through
/// `wind`, with the default attitude law, as `ascent fly` does.
pub fn fly_mission(root: &Path, name: &str, wind: Wind) -> ClosedLoopRow {
    let clock = std::time::Instant::now();
    let path = root.join(super::endo::mission_path(name));
    let mission = match load_mission_file(&path) {
        Ok(m) => m,
        Err(e) => return nan_row(name, wind, e.to_string()),
    };
    // Perfect wind knowledge (§6.3): the vehicle flies the smoothed profile the guidance is
    // told, as `ascent fly --wind-pair N --perfect-wind`; told != flown as `--wind-pair N`.
    let wind_pair = wind.pair();
    let opts = FlyOptions {
        wind_pair,
        wind_library: wind_pair.map(|_| root.join(WIND_LIBRARY)),
        perfect_wind_knowledge: !wind.told_not_flown(),
        max_consecutive_failures: Some(MAX_CONSECUTIVE_FAILURES),
        ..FlyOptions::standard()
    };
    let flown = fly(&mission, &opts);
    let r = match flown {
        Ok(r) => r,
        Err(e) => return nan_row(name, wind, e.to_string()),
    };
    let e = &r.insertion_error;
    let nan = f64::NAN;
    ClosedLoopRow {
        mission: name.into(),
        wind_pair,
        told_not_flown: wind.told_not_flown(),
        inserted: r.inserted,
        error: None,
        t_f_s: r.final_state.t_s,
        m_f_kg: r.final_mass_kg,
        d_r_m: e.dr_m.unwrap_or(nan),
        d_v_m_s: e.dv_m_s.unwrap_or(nan),
        d_a_m: e.da_m.unwrap_or(nan),
        d_i_deg: e.di_rad.map_or(nan, f64::to_degrees),
        d_raan_deg: e.draan_rad.map(f64::to_degrees),
        d_gamma_deg: e.dfpa_rad.map_or(nan, f64::to_degrees),
        peak_q_pa: r.peaks.max_q_pa,
        peak_q_alpha_pa_rad: r.peaks.max_q_alpha_pa_rad,
        peak_axial_g: r.peaks.max_axial_accel_m_s2 / ascent_models::earth::G0_STANDARD_M_S2,
        q_max_pa: r.limits.q_max_pa,
        q_alpha_max_pa_rad: r.limits.q_alpha_max_pa_rad,
        cycles: r.guidance.n_cycles,
        cold_cycles: r.guidance.n_cold,
        failed_cycles: r.guidance.n_failures,
        newton_iterations: r.guidance.n_iterations,
        max_cycle_iterations: r.guidance.max_iterations,
        wall_s: clock.elapsed().as_secs_f64(),
    }
}

/// Table 2: the three missions in closed loop without wind.
pub fn table2(root: &Path) -> Vec<ClosedLoopRow> {
    TABLE2
        .iter()
        .map(|(name, _)| {
            let row = fly_mission(root, name, Wind::Calm);
            eprintln!(
                "{name} closed loop (calm): {} t_f {:.3} s, m_f {:.1} kg, Δr {:+.2e} m, ΔV {:+.2e} m/s, \
                 {} cycles, {} failed, {:.1} s",
                if row.inserted { "inserted" } else { "NOT inserted" },
                row.t_f_s,
                row.m_f_kg,
                row.d_r_m,
                row.d_v_m_s,
                row.cycles,
                row.failed_cycles,
                row.wall_s
            );
            row
        })
        .collect()
}

/// Table 3: each mission through each of [`TABLE3_PAIRS`] with perfect wind knowledge.
pub fn table3(root: &Path) -> Vec<ClosedLoopRow> {
    winds(root, TABLE3_PAIRS, Wind::Perfect)
}

/// The told ≠ flown table: each mission through `pairs`, the guidance told the smoothed
/// profile, the vehicle flying the raw one.
pub fn table3_told_not_flown(
    root: &Path,
    pairs: impl Iterator<Item = usize> + Clone,
) -> Vec<ClosedLoopRow> {
    winds(root, pairs, Wind::ToldNotFlown)
}

fn winds(
    root: &Path,
    pairs: impl Iterator<Item = usize> + Clone,
    wind: fn(usize) -> Wind,
) -> Vec<ClosedLoopRow> {
    let mut rows = Vec::new();
    for (name, _) in TABLE2 {
        for i in pairs.clone() {
            let w = wind(i);
            let row = fly_mission(root, name, w);
            eprintln!(
                "{name} closed loop ({w:?}): {} t_f {:.3} s, m_f {:.1} kg, Δr {:+.2e} m, ΔV {:+.2e} \
                 m/s, peak |qα| {:.0}, {} failed, {:.1} s",
                if row.inserted { "inserted" } else { "NOT inserted" },
                row.t_f_s,
                row.m_f_kg,
                row.d_r_m,
                row.d_v_m_s,
                row.peak_q_alpha_pa_rad,
                row.failed_cycles,
                row.wall_s
            );
            rows.push(row);
        }
    }
    rows
}

/// The report's Table 3 (min, mean, max over its ten flights per mission) of the quantities we
/// compare: Δr (m), ΔV (m/s), max |qα| (N·rad/m²), m_f (kg), t_f (s), Δa (km), Δi (°), Δγ (°).
pub const TABLE3: [(&str, [[f64; 3]; 8]); 3] = [
    (
        "x33-i51.6",
        [
            [-0.0165, 0.0128, 0.107],
            [0.1531, 0.2290, 0.3007],
            [919.4, 1268.3, 1608.3],
            [38010.4, 38131.1, 38238.5],
            [326.51, 328.66, 331.21],
            [0.2581, 0.3856, 0.5063],
            [2.4e-5, 4.6e-5, 5.9e-5],
            [-3.3e-4, 1.2e-4, 1.7e-3],
        ],
    ),
    (
        "x33-i28.5",
        [
            [-0.0115, 0.0152, 0.112],
            [0.1625, 0.2352, 0.3327],
            [694.2, 1157.8, 1641.8],
            [38507.2, 38626.3, 38785.4],
            [322.68, 326.77, 329.51],
            [0.2735, 0.3961, 0.5602],
            [-1.9e-6, -4.2e-7, 5.7e-7],
            [-2.6e-4, 1.3e-4, 1.5e-3],
        ],
    ),
    (
        "x33-i51.6-raan-104",
        [
            [-0.0145, 0.0484, 0.117],
            [0.1583, 0.1909, 0.25388],
            [1085.3, 1255.8, 1690.3],
            [37789.4, 37948.9, 38065.3],
            [327.29, 329.66, 333.19],
            [0.2665, 0.3215, 0.4275],
            [-5.8e-4, -2.4e-4, 7.9e-5],
            [-3.0e-4, 6.4e-4, 1.7e-3],
        ],
    ),
];

/// The report's Table 2 row of mission `name`.
pub fn report_row(name: &str) -> Option<Table2Row> {
    TABLE2.iter().find(|(n, _)| *n == name).map(|(_, r)| *r)
}
