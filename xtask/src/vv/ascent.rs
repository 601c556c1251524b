//! `cargo xtask vv ascent [--check]`: the report's §12 nominal flights from the pad to orbit
//! (two-stage RLV, §12.1; Ares I, §12.2.2), flown in closed loop by the linked guidance
//! (`ascent_sim::guidance::linked`) through staging, beside the report's numbers; written to
//! `docs/vv/ascent.md` and `docs/vv/ascent.json`.
//!
//! Flights: the calm nominal RLV and Ares I (with and without the α_t q ≤ 500 psf-deg
//! constraint, §12.2.2), and each vehicle through library wind pairs 0–2 (told the smoothed
//! profile, flying the raw one; Ares I with α_t q ≤ 3000 psf-deg, §12.2.1 eq. (2)); the RLV
//! with a time and with an altitude junction; the Delta III optimal-control benchmark (ground-lit and air-lit
//! strap-on boosters, an element-set target).
//!
//! Targets (issue "lift-off to orbit"): every flight inserts with zero failed guidance cycles,
//! |Δr| < 1 m, |ΔV| < 0.1 m/s, |Δγ| < 0.01°, |Δi| < 1e-3°, peak α_t q within the limit.
//! `--check` re-flies every case against the committed JSON: the targets, and drift tolerances
//! m_f 0.5 kg, failed cycles equal, cycles ± 2 (the code is deterministic; the tolerances only
//! absorb floating-point differences between builds).

use anyhow::{Context, bail};
use ascent_sim::config::load_mission_file;
use ascent_sim::run::{FlyOptions, FlyReport, fly};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// 1 psf·deg in Pa·rad (report-notes.md "psf-deg").
const PSF_DEG_PA_RAD: f64 = 47.880_26 * std::f64::consts::PI / 180.0;

/// The flights: (case name, mission fixture, wind pair).
const FLIGHTS: [(&str, &str, Option<usize>); 12] = [
    ("RLV nominal (calm)", "rlv-nominal.ron", None),
    ("RLV junction at t = 130 s (AtTime, calm)", "rlv-time-junction.ron", None),
    ("RLV junction at 40 km (AtAltitude, calm)", "rlv-altitude-junction.ron", None),
    ("RLV wind pair 0", "rlv-mc.ron", Some(0)),
    ("RLV wind pair 1", "rlv-mc.ron", Some(1)),
    ("RLV wind pair 2", "rlv-mc.ron", Some(2)),
    ("Ares I nominal, α_t q ≤ 500 psf-deg", "ares-i-nominal.ron", None),
    ("Ares I nominal, unconstrained", "ares-i-unconstrained.ron", None),
    ("Ares I wind pair 0, α_t q ≤ 3000 psf-deg", "ares-i-iss.ron", Some(0)),
    ("Ares I wind pair 1, α_t q ≤ 3000 psf-deg", "ares-i-iss.ron", Some(1)),
    ("Ares I wind pair 2, α_t q ≤ 3000 psf-deg", "ares-i-iss.ron", Some(2)),
    ("Delta III benchmark (6 ground-lit + 3 air-lit boosters)", "delta-iii.ron", None),
];

/// Targets of a flight to an element set without an insertion radius or speed (the Delta III
/// benchmark: a, e, i, Ω, ω): |Δa| (m), |Δe|, |Δi|, |ΔΩ| (deg), |Δω| (deg). The |Δa| bound is
/// ≈ 0.03 m/s of insertion speed at its perigee (δV = μ δa / (2 a² V)), the |Δω| bound
/// ≈ 2 km along its orbit at perigee.
const ELEMENT_TARGETS: (f64, f64, f64, f64, f64) = (1000.0, 1e-5, 1e-3, 1e-3, 0.01);

/// One flight.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AscentFlight {
    /// Case name.
    pub name: String,
    /// Mission fixture.
    pub mission: String,
    /// Wind pair of the library (`None`: calm).
    pub wind_pair: Option<usize>,
    /// Whether the vehicle inserted and passed the physics checks.
    pub feasible: bool,
    /// Final mass, kg.
    pub final_mass_kg: f64,
    /// Propellant margin above the empty stack, kg.
    pub propellant_margin_kg: f64,
    /// Final mass of the first linked solution (open-loop optimum after the rise), kg.
    pub open_loop_final_mass_kg: Option<f64>,
    /// Insertion time, s.
    pub insertion_time_s: f64,
    /// Junction τ₁ (staging), s.
    pub junction_time_s: f64,
    /// Attitude jump at the hand-over to the exo guidance, deg.
    pub handover_attitude_jump_deg: f64,
    /// First exo command against the last linked solution's plan for that instant, deg.
    pub handover_plan_continuity_deg: f64,
    /// |Δr| at insertion, m (NaN, `null` in the JSON, where the target leaves it free).
    #[serde(deserialize_with = "f64_or_nan")]
    pub dr_m: f64,
    /// |ΔV|, m/s (NaN, `null` in the JSON, where the target leaves it free).
    #[serde(deserialize_with = "f64_or_nan")]
    pub dv_m_s: f64,
    /// |Δγ|, deg (NaN, `null` in the JSON, where the target leaves it free).
    #[serde(deserialize_with = "f64_or_nan")]
    pub dfpa_deg: f64,
    /// |Δi|, deg.
    pub di_deg: f64,
    /// |Δa|, m (`None`: the target leaves a free or the flight did not insert).
    #[serde(default)]
    pub da_m: Option<f64>,
    /// |Δe|.
    #[serde(default)]
    pub de: Option<f64>,
    /// |ΔΩ|, deg.
    #[serde(default)]
    pub draan_deg: Option<f64>,
    /// |Δω|, deg.
    #[serde(default)]
    pub dargp_deg: Option<f64>,
    /// Guidance cycles.
    pub cycles: usize,
    /// Failed guidance cycles.
    pub failed_cycles: usize,
    /// Peak dynamic pressure, Pa.
    pub peak_q_pa: f64,
    /// Peak |α q|, psf-deg.
    pub peak_q_alpha_psf_deg: f64,
    /// The mission's |α q| limit, psf-deg (`None`: unconstrained).
    pub q_alpha_limit_psf_deg: Option<f64>,
    /// |α| at the peak dynamic pressure, deg.
    pub alpha_at_max_q_deg: f64,
    /// Mean NED yaw of the body axis over the first stage after 20 s minus the non-rotating
    /// launch azimuth asin(cos i / cos φ_c) (§12.2.2), deg.
    pub yaw_minus_azimuth_deg: f64,
    /// Wall time of the whole flight (this machine), s.
    pub wall_s: f64,
    /// Guidance wall time over all cycles, s.
    pub guidance_wall_s: f64,
    /// Median wall time of the warm linked (atmospheric) cycles (this machine), ms.
    pub median_linked_cycle_ms: f64,
}

/// A number that the JSON writes as `null` when it is NaN (serde_json's rule) read back.
fn f64_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

/// The committed record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AscentRecord {
    /// Schema version.
    pub schema: u32,
    /// Every flight.
    pub flights: Vec<AscentFlight>,
}

fn fly_case(name: &str, file: &str, pair: Option<usize>) -> anyhow::Result<AscentFlight> {
    let root = super::workspace_root();
    let path = root.join("fixtures/missions").join(file);
    let mission = load_mission_file(&path)?;
    let options = FlyOptions { wind_pair: pair, ..FlyOptions::standard() };
    let t = Instant::now();
    let r: FlyReport = fly(&mission, &options).with_context(|| format!("flying {file}"))?;
    let wall_s = t.elapsed().as_secs_f64();
    let e = &r.insertion_error;
    let junction = r.linked.as_ref().map_or(f64::NAN, |l| l.junction_time_s);
    let mut warm: Vec<f64> = r
        .cycles
        .iter()
        .filter(|c| c.t_s < junction && c.kind == ascent_link::CycleKind::Warm)
        .map(|c| c.wall_s * 1e3)
        .collect();
    warm.sort_by(f64::total_cmp);
    let median_linked_cycle_ms = warm.get(warm.len() / 2).copied().unwrap_or(f64::NAN);
    let abs = |x: Option<f64>| x.map_or(f64::NAN, f64::abs);
    let linked = r.linked.as_ref();
    let rise_s = match mission.initial_state {
        ascent_sim::config::InitialState::OnPad { vertical_rise_s } => vertical_rise_s,
        _ => 0.0,
    };
    let samples = &r.trajectory.samples;
    let stage1 = samples.iter().filter(|s| s.stage_index == 0 && s.t_s > rise_s + 1.0);
    let alpha_at_max_q = r.trajectory.max_q().map_or(f64::NAN, |s| s.alpha_rad.abs());
    let yaws: Vec<f64> = stage1
        .filter(|s| s.t_s >= 20.0)
        .filter_map(|s| s.yaw_pitch_roll_ned.map(|y| y.yaw_rad))
        .collect();
    let mean_yaw = yaws.iter().sum::<f64>() / yaws.len().max(1) as f64;
    let inc = mission.target.inclination_rad().unwrap_or(f64::NAN);
    let r0 = samples.first().map_or(nalgebra::Vector3::x(), |s| s.r_eci_m);
    let lat_c = (r0.z / r0.norm()).asin();
    let azimuth = (inc.cos() / lat_c.cos()).clamp(-1.0, 1.0).asin();
    Ok(AscentFlight {
        name: name.into(),
        mission: file.into(),
        wind_pair: pair,
        feasible: r.inserted && r.verdict.feasible(),
        final_mass_kg: r.final_mass_kg,
        propellant_margin_kg: r.verdict.propellant_margin_kg,
        open_loop_final_mass_kg: linked.and_then(|l| l.first_linked_final_mass_kg),
        insertion_time_s: r.final_state.t_s,
        junction_time_s: linked.map_or(f64::NAN, |l| l.junction_time_s),
        handover_attitude_jump_deg: linked
            .map_or(f64::NAN, |l| l.handover_attitude_jump_rad.to_degrees()),
        handover_plan_continuity_deg: linked
            .map_or(f64::NAN, |l| l.handover_plan_continuity_rad.to_degrees()),
        dr_m: abs(e.dr_m),
        dv_m_s: abs(e.dv_m_s),
        dfpa_deg: abs(e.dfpa_rad).to_degrees(),
        di_deg: abs(e.di_rad).to_degrees(),
        da_m: e.da_m.map(f64::abs),
        de: e.de.map(f64::abs),
        draan_deg: e.draan_rad.map(|x| x.abs().to_degrees()),
        dargp_deg: e.dargp_rad.map(|x| x.abs().to_degrees()),
        cycles: r.guidance.n_cycles,
        failed_cycles: r.guidance.n_failures,
        peak_q_pa: r.peaks.max_q_pa,
        peak_q_alpha_psf_deg: r.peaks.max_q_alpha_pa_rad / PSF_DEG_PA_RAD,
        q_alpha_limit_psf_deg: r.limits.q_alpha_max_pa_rad.map(|q| q / PSF_DEG_PA_RAD),
        alpha_at_max_q_deg: alpha_at_max_q.to_degrees(),
        yaw_minus_azimuth_deg: (mean_yaw - azimuth).to_degrees(),
        wall_s,
        guidance_wall_s: r.guidance.wall_total_s,
        median_linked_cycle_ms,
    })
}

/// Why a flight misses the issue's targets (`None`: it meets them).
fn target_miss(f: &AscentFlight) -> Option<String> {
    let mut m = Vec::new();
    if !f.feasible {
        m.push("not feasible".to_owned());
    }
    if f.failed_cycles > 0 {
        m.push(format!("{} failed cycles", f.failed_cycles));
    }
    // A missing (NaN) error is a miss.
    let within = |x: f64, limit: f64| x.partial_cmp(&limit) == Some(std::cmp::Ordering::Less);
    if f.dr_m.is_nan() && f.dargp_deg.is_some() {
        // An element target (module doc, ELEMENT_TARGETS).
        let (a, e, i, raan, argp) = ELEMENT_TARGETS;
        let nan = f64::NAN;
        for (what, x, limit) in [
            ("|Δa| (m)", f.da_m.unwrap_or(nan), a),
            ("|Δe|", f.de.unwrap_or(nan), e),
            ("|ΔΩ| (°)", f.draan_deg.unwrap_or(nan), raan),
            ("|Δω| (°)", f.dargp_deg.unwrap_or(nan), argp),
        ] {
            if !within(x, limit) {
                m.push(format!("{what} {x:.3e}"));
            }
        }
        if !within(f.di_deg, i) {
            m.push(format!("|Δi| {:.2e}°", f.di_deg));
        }
        return (!m.is_empty()).then(|| m.join(", "));
    }
    if !within(f.dr_m, 1.0) {
        m.push(format!("|Δr| {:.3} m", f.dr_m));
    }
    if !within(f.dv_m_s, 0.1) {
        m.push(format!("|ΔV| {:.4} m/s", f.dv_m_s));
    }
    if !within(f.dfpa_deg, 0.01) {
        m.push(format!("|Δγ| {:.5}°", f.dfpa_deg));
    }
    if !within(f.di_deg, 1e-3) {
        m.push(format!("|Δi| {:.2e}°", f.di_deg));
    }
    if let Some(limit) = f.q_alpha_limit_psf_deg
        && f.peak_q_alpha_psf_deg > limit * (1.0 + 1e-3)
    {
        m.push(format!("peak α_t q {:.1} > {limit:.1} psf-deg", f.peak_q_alpha_psf_deg));
    }
    (!m.is_empty()).then(|| m.join(", "))
}

fn drift(new: &AscentFlight, old: &AscentFlight) -> Option<String> {
    let mut d = Vec::new();
    if new.feasible != old.feasible {
        d.push(format!("feasible {} → {}", old.feasible, new.feasible));
    }
    if (new.final_mass_kg - old.final_mass_kg).abs() > 0.5 {
        d.push(format!("m_f {:.2} → {:.2} kg", old.final_mass_kg, new.final_mass_kg));
    }
    if new.failed_cycles != old.failed_cycles {
        d.push(format!("failed cycles {} → {}", old.failed_cycles, new.failed_cycles));
    }
    if new.cycles.abs_diff(old.cycles) > 2 {
        d.push(format!("cycles {} → {}", old.cycles, new.cycles));
    }
    (!d.is_empty()).then(|| d.join(", "))
}

/// A table number in `{:.1e}` form, "—" when absent (NaN: the target leaves it free).
struct Sci(f64);

impl std::fmt::Display for Sci {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        if self.0.is_nan() { f.write_str("—") } else { write!(f, "{:.1e}", self.0) }
    }
}

fn opt(x: Option<f64>, digits: usize) -> String {
    x.map_or("—".into(), |v| format!("{v:.digits$}"))
}

fn render(rec: &AscentRecord) -> String {
    let mut md = String::new();
    md.push_str("# Lift-off to orbit V&V: the §12 nominal flights in closed loop\n\n");
    md.push_str(
        "Generated by `cargo xtask vv ascent` (do not edit; rerun). Machine-readable twin: \
         `docs/vv/ascent.json`, which `cargo xtask vv ascent --check` compares against (m_f \
         0.5 kg, failed cycles equal, cycles ± 2, and the targets below).\n\n",
    );
    md.push_str(
        "- **Flights**: 3-DOF closed loop, 100 Hz RK4, guidance at 1 Hz, from rest on the pad \
         (KSC; the Delta III benchmark's own site; held down until thrust exceeds weight), the \
         vertical rise (RLV and Delta III 5 s, Ares I 6 s), then the linked guidance (§10: endo \
         from now to τ₁, exo from τ₁ to insertion, solved every cycle from the current state, \
         warm-started) through the first stage, τ₁ at its burnout (or at a time or an altitude \
         inside its burn), and the exo guidance alone to cut-off. No I-loads: the first cycle \
         is a cold start from the state after the rise.\n\
         - **Models**: US-76 (Delta III: the benchmark's exponential atmosphere) over the sphere \
         through the pad, inverse-square gravity, the surrogate aerodynamics of `fixtures/aero/` \
         (documented there), the Ares I SRB as the RSRM trace scaled to Table 17 and the Delta \
         III boosters along their curves in the guidance model and the simulator alike. Winds: \
         pairs of the committed synthetic KSC-February library, the guidance told the smoothed \
         profile and the vehicle flying the raw one (§12), with the load-relief limiter.\n\
         - **Targets**: every flight inserts with zero failed cycles, |Δr| < 1 m, |ΔV| < 0.1 \
         m/s, |Δγ| < 0.01°, |Δi| < 1e-3°, peak α_t q within the mission's limit. The Delta III \
         benchmark targets an element set (a, e, i, Ω, ω; r, V and γ free): |Δa| < 1 km \
         (≈ 0.03 m/s of perigee speed), |Δe| < 1e-5, |Δi| and |ΔΩ| < 1e-3°, |Δω| < 0.01°; its \
         elements errors are in the section below the table.\n\n",
    );
    md.push_str("| flight | inserted | m_f (kg) | open-loop m_f (kg) | margin (kg) | t_f (s) | τ₁ (s) | hand-over jump (°) | vs linked plan (°) | \\|Δr\\| (m) | \\|ΔV\\| (m/s) | \\|Δγ\\| (°) | \\|Δi\\| (°) | cycles | failed | peak q (kPa) | peak α_t q (psf-deg) | limit | α at max q (°) | yaw − ψ_az (°) | wall (s) | median warm linked cycle (ms) |\n");
    md.push_str(
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for f in &rec.flights {
        md.push_str(&format!(
            "| {} | {} | {:.1} | {} | {:.1} | {:.2} | {:.2} | {:.3} | {:.3} | {} | {} | {} | {} | {} | {} | {:.1} | {:.0} | {} | {:.2} | {:+.2} | {:.2} | {:.2} |\n",
            f.name,
            if f.feasible { "yes" } else { "**no**" },
            f.final_mass_kg,
            opt(f.open_loop_final_mass_kg, 1),
            f.propellant_margin_kg,
            f.insertion_time_s,
            f.junction_time_s,
            f.handover_attitude_jump_deg,
            f.handover_plan_continuity_deg,
            Sci(f.dr_m),
            Sci(f.dv_m_s),
            Sci(f.dfpa_deg),
            Sci(f.di_deg),
            f.cycles,
            f.failed_cycles,
            f.peak_q_pa / 1000.0,
            f.peak_q_alpha_psf_deg,
            opt(f.q_alpha_limit_psf_deg, 0),
            f.alpha_at_max_q_deg,
            f.yaw_minus_azimuth_deg,
            f.wall_s,
            f.median_linked_cycle_ms,
        ));
    }
    let find = |n: &str| rec.flights.iter().find(|f| f.name.starts_with(n));
    if let (Some(c), Some(u)) = (find("Ares I nominal, α"), find("Ares I nominal, unc")) {
        let pen = u.final_mass_kg - c.final_mass_kg;
        md.push_str(&format!(
            "\n**Ares I α_t q constraint penalty** (§12.2.2): {pen:.1} kg = {:.2} % of the \
             unconstrained final mass (report: ≈ 430 kg, 0.9 %). Unconstrained peak α_t q \
             {:.0} psf-deg, α {:.2}° at max q (report: ≈ 6000 psf-deg, α ≈ 5°); constrained \
             α {:.2}° at max q (report: about a tenth of the unconstrained).\n",
            100.0 * pen / u.final_mass_kg,
            u.peak_q_alpha_psf_deg,
            u.alpha_at_max_q_deg,
            c.alpha_at_max_q_deg,
        ));
    }
    for f in rec.flights.iter().filter(|f| f.dargp_deg.is_some() && f.dr_m.is_nan()) {
        let o = |x: Option<f64>| x.map_or("—".into(), |v| format!("{v:.2e}"));
        md.push_str(&format!(
            "\n**{}** (element target): |Δa| {} m, |Δe| {}, |Δi| {:.2e}°, |ΔΩ| {}°, |Δω| {}°.\n",
            f.name,
            o(f.da_m),
            o(f.de),
            f.di_deg,
            o(f.draan_deg),
            o(f.dargp_deg),
        ));
    }
    md.push_str(&collocation_section(rec));
    let misses: Vec<String> = rec
        .flights
        .iter()
        .filter_map(|f| target_miss(f).map(|m| format!("- {}: {m}", f.name)))
        .collect();
    if misses.is_empty() {
        md.push_str("\nEvery flight meets the targets.\n");
    } else {
        md.push_str("\n**Targets missed:**\n");
        md.push_str(&misses.join("\n"));
        md.push('\n');
    }
    md.push_str(DISCUSSION);
    md
}

/// One row of the collocation table: the flight `f` (its name and `mark`) against the
/// collocation optimum `m` kg.
fn collocation_row(f: &AscentFlight, mark: &str, m: f64) -> String {
    let rel = |x: f64| format!("{:+.3} %", 100.0 * (x - m) / m);
    format!(
        "| {}{mark} | {m:.1} | {} | {} | {:.1} | {} |\n",
        f.name,
        opt(f.open_loop_final_mass_kg, 1),
        f.open_loop_final_mass_kg.map_or("—".into(), rel),
        f.final_mass_kg,
        rel(f.final_mass_kg),
    )
}

/// The calm flights against the independent collocation optimum of the same model
/// (`docs/vv/ascent-crosscheck.json`, `xtask/crosscheck/run_ascent.sh`; issue targets: linked
/// open-loop m_f within 0.2 %, closed loop within 0.5 %). Empty when the file is absent.
fn collocation_section(rec: &AscentRecord) -> String {
    let path = super::workspace_root().join("docs/vv/ascent-crosscheck.json");
    let Ok(text) = std::fs::read_to_string(&path) else { return String::new() };
    let Ok(json) = serde_json::from_str::<serde_json::Value>(&text) else { return String::new() };
    let mut md = String::from(
        "\n## Against the independent collocation optimum\n\n`docs/vv/ascent-crosscheck.md`: \
         CasADi/IPOPT Hermite–Simpson collocation of the same pad-to-orbit problem \
         (inverse-square gravity and the atmosphere throughout, no code shared). Targets: linked \
         open-loop final mass within 0.2 %, closed loop within 0.5 %.\n\n\
         | flight | collocation m_f (kg) | linked open loop (kg) | Δ | closed loop (kg) | Δ |\n\
         |---|---|---|---|---|---|\n",
    );
    let cases = [
        ("RLV nominal", "rlv"),
        ("Ares I nominal, α", "ares-i-qalpha"),
        ("Ares I nominal, unc", "ares-i-unconstrained"),
    ];
    for (prefix, key) in cases {
        let Some(f) = rec.flights.iter().find(|f| f.name.starts_with(prefix)) else { continue };
        let Some(m) = json["cases"][key]["m_f_kg"].as_f64() else { continue };
        md.push_str(&collocation_row(f, "", m));
    }
    // The Delta III benchmark: our own collocation of the benchmark's equations and constants
    // with a 5 s vertical rise (variant B of docs/vv/delta-iii-crosscheck.md; the fixture flies
    // the benchmark's Earth from its site file's `earth` block).
    let d3 = super::workspace_root().join("docs/vv/delta-iii-crosscheck.json");
    if let Ok(text) = std::fs::read_to_string(&d3)
        && let Ok(json) = serde_json::from_str::<serde_json::Value>(&text)
        && let Some(m) = json["variants"]["B"]["m_f_kg"].as_f64()
        && let Some(f) = rec.flights.iter().find(|f| f.name.starts_with("Delta III"))
    {
        md.push_str(&collocation_row(f, " ¹", m));
        let published = json["published"]["m_f_kg"].as_f64().unwrap_or(f64::NAN);
        let a = json["variants"]["A"]["m_f_kg"].as_f64().unwrap_or(f64::NAN);
        md.push_str(&format!(
            "\n¹ `docs/vv/delta-iii-crosscheck.md` (`xtask/crosscheck/run_delta_iii.sh`): the \
             benchmark's own equations (drag along the air-relative velocity, constant thrust), \
             with its own Earth constants and the 5 s vertical rise we fly. The benchmark as \
             published (no rise): {a:.1} kg in that collocation, {published:.2} kg \
             published (GPOPS-II); the rise costs ≈ 19 kg. Our fixture resolves the drag in body \
             axes as C_A = C_D, C_N = C_D sin α (pure drag to second order in α, \
             `fixtures/aero/delta-iii-drag.ron`).\n",
        ));
    }
    md.push_str(
        "\nThe linked open loop is the first cycle's solution (after the vertical rise): its exo \
         part flies linear gravity per burn (§7.3) and no drag, so its predicted m_f carries \
         that model's error (largest for the RLV's 262 s upper-stage burn); the closed loop \
         flies the full dynamics and corrects it every cycle.\n",
    );
    md
}

/// What differs from the report and why (kept with the generator so that it is reviewed with
/// the numbers it explains).
const DISCUSSION: &str = r#"
## Against the report

- **Final masses.** The report gives no nominal final mass for the RLV; for Ares I its Table 20
  mean over the 500 dispersed flights is 45,828 kg, and the repository's payload (25,406 kg) is
  derived from that number with the J-2X burning to depletion (report-notes.md), so the
  report's Ares I has no propellant margin. Ours keeps ≈ 4 t: the surrogate aerodynamics and
  the RSRM-shaped SRB trace are not the report's (neither is published), and the margin is
  what that difference is worth. We do not tune either to match.
- **Constraint penalty and peak α_t q.** With the surrogate aerodynamics the unconstrained
  optimum flies a higher peak α_t q than the report's ≈ 6000 psf-deg (report-notes.md predicts
  ≈ 10,000); the constrained-minus-unconstrained penalty is the comparable figure.
- **Lift-off.** The simulator holds the stack on the pad until thrust exceeds weight (the
  Ares I SRB trace starts at 0 N); the collocation lets it sink from ignition, which costs a
  little propellant: part of why the closed-loop Ares I m_f can exceed the collocation
  optimum by ≈ 14 kg.
- **Wall times** are of this 2-core machine, one thread, in the build `cargo xtask` runs (the
  dev profile: opt-level 2, no LTO); the whole Ares I flight (≈ 0.6 s) against the issue's
  1.5 s target, the warm linked cycle (median column) against 2 ms. They are informative
  only: `--check` never compares times. The in-flight median column runs above the single
  cycles of the criterion bench `linked_cycle` (the dev profile, and whatever load the V&V
  run meets); that bench (`docs/benchmarks.md`: bench profile, instruction counts, where the
  time goes) is the measure of the 2 ms target.
- **Hand-over.** The exo guidance starts cold at its first cycle after staging, from the
  state there; it finds the extremal the linked exo part planned: "vs linked plan" is the
  angle between its first command and the direction the last linked solution planned for
  that instant. "Hand-over jump" is the change of the flown command there: the last
  atmospheric command (the endo part's last node, held from τ₁ to the next cycle) against the
  first exo one. For Ares I that jump is the optimal control's own discontinuity at staging:
  the SRB thrust tails off to 0 N at τ₁, where the endo 1_b only balances aerodynamics, and the
  J-2X then thrusts along the primer. For the RLV the first stage burns at full thrust to τ₁
  and the jump is small.
- **Time junction** (`rlv-time-junction.ron`, not a report case: §10 takes τ₁ at the end of
  the first stage). With τ₁ = 130 s, 20.6 s before the RLV's first-stage burnout, the exo part
  of every linked cycle starts with the rest of stage 0's burn, and the exo guidance takes
  over at 130 s without a staging. The guidance is continuous there ("vs linked plan" ≈ 0);
  the raw command changes by ≈ 1.2°, the endo attitude's allowance for the aerodynamic force
  at 130 s, which the exo model (vacuum, §7) ignores. The closed loop delivers within a few
  kilograms of the burnout junction: flying the last 20 s of the first stage with a model
  that ignores the thin air there costs little.
- **Altitude junction** (`rlv-altitude-junction.ron`, not a report case either): τ₁ where the
  trajectory reaches 40 km above R₀. The first cycle finds the stage (0) and the instant from
  the optimum to orbit and settles τ₁ on its own linked solution (the plan's state at τ₁ is at
  40 km); every later cycle re-predicts τ₁ from its solution (it moves by hundredths of a
  second), the warm start extended past its end when τ₁ moves later. The exo guidance takes
  over at the first cycle after τ₁, with the same continuity as the time junction.
- **Delta III benchmark** (`delta-iii.ron`, not a report case): the launch-vehicle ascent
  problem of Benson (2005), GPOPS/GPOPS-II and Betts (Ex. 6.15), here a test of strap-on
  boosters in the atmospheric phase: six ground-lit solids dropped at 75.2 s, three air-lit
  ones from 75.2 s to 150.4 s, stage 1 to 261 s (τ₁), stage 2 to a 0.73-eccentricity orbit
  given by a, e, i, Ω and ω. The guidance cuts stage 0's burn into three endo phases at the
  booster events (`setup/stage_pieces.rs`). What we fly differs from the benchmark: a 5 s
  vertical rise (≈ 19 kg in the collocation) and the drag resolved in body axes to second order
  in α (the exact resolution stalls our endo solver, the `ascent-endo` crate doc,
  Limitations). The Earth is the benchmark's (μ = 3.986012e14 m³/s², a sphere of
  R_e = 6,378,145 m, ω_E = 7.29211585e-5 rad/s: the `earth` block of its site file), the site on
  that sphere.
- **Yaw.** The report's Ares I yaw is "practically constant and only about 2.5 degrees
  different from the usual launch azimuth" (§12.2.2, Fig. 42); the column is the mean NED yaw
  over the first stage after 20 s minus asin(cos i / cos φ_c).
- **Not in these flights**: dispersions (the Monte Carlo issue), and the report's Figs. 30–47
  as overlay plots (`ascent fly --out DIR` writes each flight's figures).
"#;

/// `cargo xtask vv ascent [--check]`.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let check = match args {
        [] => false,
        [a] if a == "--check" => true,
        _ => bail!("usage: cargo xtask vv ascent [--check]"),
    };
    let root = super::workspace_root();
    let json_path = root.join("docs/vv/ascent.json");
    let t = Instant::now();
    let flights =
        FLIGHTS.iter().map(|&(n, f, p)| fly_case(n, f, p)).collect::<anyhow::Result<Vec<_>>>()?;
    let rec = AscentRecord { schema: 1, flights };
    let misses: Vec<String> = rec
        .flights
        .iter()
        .filter_map(|f| target_miss(f).map(|m| format!("{}: {m}", f.name)))
        .collect();
    if check {
        let text = std::fs::read_to_string(&json_path)
            .with_context(|| format!("reading {}", json_path.display()))?;
        let old: AscentRecord = serde_json::from_str(&text)
            .with_context(|| format!("parsing {}", json_path.display()))?;
        if old.flights.len() != rec.flights.len() {
            bail!(
                "{}: {} flights committed, {} flown; regenerate with `cargo xtask vv ascent`",
                json_path.display(),
                old.flights.len(),
                rec.flights.len()
            );
        }
        let drifts: Vec<String> = rec
            .flights
            .iter()
            .zip(&old.flights)
            .filter_map(|(n, o)| drift(n, o).map(|d| format!("{}: {d}", n.name)))
            .collect();
        if !drifts.is_empty() || !misses.is_empty() {
            bail!(
                "vv ascent --check: {} flight(s) drifted from {}, {} miss the targets:\n{}\n{}",
                drifts.len(),
                json_path.display(),
                misses.len(),
                drifts.join("\n"),
                misses.join("\n")
            );
        }
        println!(
            "vv ascent --check: {} flights match {} and meet the targets ({:.1} s)",
            rec.flights.len(),
            json_path.display(),
            t.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    std::fs::write(&json_path, serde_json::to_string_pretty(&rec)? + "\n")?;
    std::fs::write(root.join("docs/vv/ascent.md"), render(&rec))?;
    println!(
        "wrote docs/vv/ascent.md and docs/vv/ascent.json ({:.1} s)",
        t.elapsed().as_secs_f64()
    );
    if !misses.is_empty() {
        bail!("{} flight(s) miss the targets:\n{}", misses.len(), misses.join("\n"));
    }
    Ok(())
}
