//! `cargo xtask vv adaptive [--check]`: the adaptive-guidance studies built so far (the issue
//! "Adaptive guidance flown"), written to `docs/vv/adaptive.md|json`:
//!
//! - **Injected guidance faults** over the 41 exo report cases and the three §6.2 X-33 missions:
//!   each flown three times, nominal, with every 5th solve cycle failing, and with a burst of 10
//!   consecutive failed cycles 30 s into the guided flight (`FlyOptions::injected_faults`). A
//!   failed cycle never reaches the simulator: it flies the last good solution's law. Target:
//!   every faulty flight inserts.
//! - **J2 in the simulator** (`FlyOptions::j2`), the guidance keeping its central-field model:
//!   the RLV and Ares I from the pad, the three X-33 missions and exo cases 9, 25 and 39, each
//!   flown with and without J2: the insertion errors, the final mass it costs, and the failed
//!   cycles.
//!
//! `--check` re-flies a fixed subset (exo cases 9 and 39 and X-33 i51.6 with the faults; the RLV
//! with J2) against the committed JSON: inserted, failed cycles equal, m_f within 0.5 kg.

use anyhow::{Context, bail};
use ascent_link::InjectedFaults;
use ascent_sim::config::load_mission_file;
use ascent_sim::run::{FlyOptions, FlyReport, fly};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// Missions of the fault study: the 41 exo cases, then the X-33 missions (fixture paths).
fn fault_missions() -> Vec<String> {
    let mut out: Vec<String> = (1..=41).map(|k| format!("exo/case-{k:02}.ron")).collect();
    out.extend(
        ["endo/x33-i51.6.ron", "endo/x33-i28.5.ron", "endo/x33-i51.6-raan-104.ron"]
            .map(String::from),
    );
    out
}

/// Missions of the J2 study.
const J2_MISSIONS: [&str; 8] = [
    "rlv-nominal.ron",
    "ares-i-nominal.ron",
    "endo/x33-i51.6.ron",
    "endo/x33-i28.5.ron",
    "endo/x33-i51.6-raan-104.ron",
    "exo/case-09.ron",
    "exo/case-25.ron",
    "exo/case-39.ron",
];

/// The subset `--check` re-flies: (fault missions, J2 missions).
const CHECK_FAULTS: [&str; 3] = ["exo/case-09.ron", "exo/case-39.ron", "endo/x33-i51.6.ron"];
const CHECK_J2: [&str; 1] = ["rlv-nominal.ron"];

/// Period of the periodic faults, solve cycles.
const EVERY_K: usize = 5;
/// Length of the burst, solve cycles.
const BURST_CYCLES: usize = 10;
/// Start of the burst after the flight's first guided instant, s.
const BURST_AFTER_S: f64 = 30.0;
/// m_f drift tolerance of `--check`, kg.
const MASS_TOL_KG: f64 = 0.5;

/// One flight's outcome.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// Reached the target (the guidance cut the last stage off on it).
    pub inserted: bool,
    /// Inserted and passed the physics checks (the exo report cases burn more propellant
    /// than the X-37 holds and fail the check nominally, exo-test-state.md).
    pub feasible: bool,
    /// Why the flight is not feasible (the verdict's reasons; empty when feasible).
    pub why: String,
    /// Final mass, kg.
    pub final_mass_kg: f64,
    /// Failed guidance cycles (injected ones included).
    pub failed_cycles: usize,
    /// Guidance cycles.
    pub cycles: usize,
    /// |Δr| at insertion (NaN where the target leaves r free), m.
    #[serde(deserialize_with = "f64_or_nan")]
    pub dr_m: f64,
    /// |ΔV| at insertion (NaN where free), m/s.
    #[serde(deserialize_with = "f64_or_nan")]
    pub dv_m_s: f64,
    /// |Δi| at insertion, deg.
    #[serde(deserialize_with = "f64_or_nan")]
    pub di_deg: f64,
    /// |ΔΩ| at insertion (NaN where the target leaves Ω free), deg.
    #[serde(deserialize_with = "f64_or_nan")]
    pub draan_deg: f64,
}

/// One mission of the fault study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FaultCase {
    /// Mission fixture.
    pub mission: String,
    /// Without faults.
    pub nominal: Outcome,
    /// Every 5th solve cycle failing.
    pub periodic: Outcome,
    /// A burst of 10 failed cycles.
    pub burst: Outcome,
    /// Start of the burst, s since lift-off.
    pub burst_start_s: f64,
}

/// One mission of the J2 study.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct J2Case {
    /// Mission fixture.
    pub mission: String,
    /// Central gravity (the guidance's model).
    pub central: Outcome,
    /// J2 in the simulator.
    pub j2: Outcome,
}

/// The committed record.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AdaptiveRecord {
    /// Schema version.
    pub schema: u32,
    /// The fault study.
    pub faults: Vec<FaultCase>,
    /// The J2 study.
    pub j2: Vec<J2Case>,
}

/// A number the JSON writes as `null` when it is NaN (serde_json's rule), read back.
fn f64_or_nan<'de, D: serde::Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(d)?.unwrap_or(f64::NAN))
}

fn outcome(r: &FlyReport) -> Outcome {
    let e = &r.insertion_error;
    let abs = |x: Option<f64>| x.map_or(f64::NAN, f64::abs);
    let feasible = r.inserted && r.verdict.feasible();
    Outcome {
        inserted: r.inserted,
        feasible,
        why: if feasible {
            String::new()
        } else {
            r.verdict.reason().unwrap_or_else(|| format!("{:?}", r.outcome))
        },
        final_mass_kg: r.final_mass_kg,
        failed_cycles: r.guidance.n_failures,
        cycles: r.guidance.n_cycles,
        dr_m: abs(e.dr_m),
        dv_m_s: abs(e.dv_m_s),
        di_deg: abs(e.di_rad).to_degrees(),
        draan_deg: abs(e.draan_rad).to_degrees(),
    }
}

fn fly_file(file: &str, options: &FlyOptions) -> anyhow::Result<FlyReport> {
    let path = super::workspace_root().join("fixtures/missions").join(file);
    let mission = load_mission_file(&path)?;
    fly(&mission, options).with_context(|| format!("flying {file}"))
}

fn fault_case(file: &str) -> anyhow::Result<FaultCase> {
    let nominal = fly_file(file, &FlyOptions::standard())?;
    let first_guided_s = nominal.cycles.first().map_or(0.0, |c| c.t_s);
    let burst_start_s = first_guided_s + BURST_AFTER_S;
    let with = |faults| FlyOptions { injected_faults: Some(faults), ..FlyOptions::standard() };
    let periodic = fly_file(
        file,
        &with(InjectedFaults {
            every_k_cycles: Some(EVERY_K),
            burst_start_s: None,
            burst_cycles: 0,
        }),
    )?;
    let burst = fly_file(
        file,
        &with(InjectedFaults {
            every_k_cycles: None,
            burst_start_s: Some(burst_start_s),
            burst_cycles: BURST_CYCLES,
        }),
    )?;
    Ok(FaultCase {
        mission: file.into(),
        nominal: outcome(&nominal),
        periodic: outcome(&periodic),
        burst: outcome(&burst),
        burst_start_s,
    })
}

fn j2_case(file: &str) -> anyhow::Result<J2Case> {
    let central = fly_file(file, &FlyOptions::standard())?;
    let j2 = fly_file(file, &FlyOptions { j2: true, ..FlyOptions::standard() })?;
    Ok(J2Case { mission: file.into(), central: outcome(&central), j2: outcome(&j2) })
}

fn fmt(x: f64) -> String {
    if x.is_nan() { "—".into() } else { format!("{x:.1e}") }
}

fn row(o: &Outcome) -> String {
    format!(
        "{} | {:.1} | {} | {} | {} | {} |",
        match (o.inserted, o.feasible) {
            (true, true) => "yes",
            (true, false) => "yes (propellant)",
            _ => "**no**",
        },
        o.final_mass_kg,
        o.failed_cycles,
        fmt(o.dr_m),
        fmt(o.dv_m_s),
        fmt(o.di_deg),
    )
}

fn markdown(rec: &AdaptiveRecord, wall_s: f64) -> String {
    let mut md = String::from(
        "# Adaptive guidance: injected faults and J2 (issue \"Adaptive guidance flown\")\n\n\
         Generated by `cargo xtask vv adaptive` (do not edit; rerun). Machine-readable twin: \
         `docs/vv/adaptive.json`, which `cargo xtask vv adaptive --check` compares a subset \
         against (exo cases 9 and 39 and X-33 i51.6 with faults, the RLV with J2: inserted, \
         failed cycles equal, m_f within 0.5 kg).\n\n",
    );
    let faulty: Vec<&Outcome> = rec.faults.iter().flat_map(|c| [&c.periodic, &c.burst]).collect();
    let inserted = faulty.iter().filter(|o| o.inserted).count();
    let same_verdict = rec
        .faults
        .iter()
        .flat_map(|c| [(&c.nominal, &c.periodic), (&c.nominal, &c.burst)])
        .filter(|(n, f)| n.feasible == f.feasible)
        .count();
    let nominal_infeasible: Vec<&str> =
        rec.faults.iter().filter(|c| !c.nominal.feasible).map(|c| c.mission.as_str()).collect();
    let worst_dm = rec
        .faults
        .iter()
        .flat_map(|c| {
            [c.periodic.final_mass_kg, c.burst.final_mass_kg].map(|m| c.nominal.final_mass_kg - m)
        })
        .fold(f64::NEG_INFINITY, f64::max);
    md.push_str(&format!(
        "## Injected guidance faults\n\n\
         Each mission flown nominal, with every {EVERY_K}th solve cycle failing \
         (`InjectedFaults {{ every_k_cycles: {EVERY_K} }}`), and with a burst of {BURST_CYCLES} \
         consecutive failed solve cycles from {BURST_AFTER_S} s after the first guided cycle. \
         A failed cycle returns no command: the simulator keeps flying the last good \
         solution's law (its direction law, throttle and cut-off), and the next cycle re-solves \
         from the current state (warm from the last good solution).\n\n\
         **{inserted}/{} faulty flights insert** (target: all); {same_verdict} of them end with \
         the physics verdict of their nominal flight. The largest final-mass loss against the \
         nominal flight: {worst_dm:.1} kg. The nominal flights of {} burn more propellant than \
         the X-37 holds (the report's cases do not bound the last burn, exo-test-state.md): \
         they insert and fail the propellant check with and without faults (`yes \
         (propellant)` below; the verdict is in the JSON's `why`).\n\n\
         | mission | nominal m_f (kg) | every {EVERY_K}th: inserted | m_f (kg) | failed | \\|Δr\\| (m) | \\|ΔV\\| (m/s) | \\|Δi\\| (°) | burst at (s) | burst: inserted | m_f (kg) | failed | \\|Δr\\| (m) | \\|ΔV\\| (m/s) | \\|Δi\\| (°) |\n\
         |---|---:|---|---:|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|\n",
        faulty.len(),
        nominal_infeasible.join(", ")
    ));
    for c in &rec.faults {
        md.push_str(&format!(
            "| {} | {:.1} | {} {:.1} | {}\n",
            c.mission,
            c.nominal.final_mass_kg,
            row(&c.periodic),
            c.burst_start_s,
            row(&c.burst)
        ));
    }
    md.push_str(
        "\n## J2 in the simulator\n\n\
         Each mission flown with the simulator's gravity the central field (the guidance's \
         model) and with J2 (EGM96, the mission Earth's `j2`), the guidance not told. The \
         insertion errors are of the osculating elements at cut-off, which are what the \
         targets fix.\n\n\
         | mission | central: inserted | m_f (kg) | failed | \\|Δr\\| (m) | \\|ΔV\\| (m/s) | \\|Δi\\| (°) | J2: inserted | m_f (kg) | failed | \\|Δr\\| (m) | \\|ΔV\\| (m/s) | \\|Δi\\| (°) | \\|ΔΩ\\| (°) | Δm_f (kg) |\n\
         |---|---|---:|---:|---:|---:|---:|---|---:|---:|---:|---:|---:|---:|---:|\n",
    );
    for c in &rec.j2 {
        md.push_str(&format!(
            "| {} | {} {} {} | {:.1} |\n",
            c.mission,
            row(&c.central),
            row(&c.j2),
            fmt(c.j2.draan_deg),
            c.j2.final_mass_kg - c.central.final_mass_kg
        ));
    }
    let j2_ok = rec
        .j2
        .iter()
        .filter(|c| c.j2.inserted && c.j2.feasible == c.central.feasible && c.j2.failed_cycles == 0)
        .count();
    let max_dm = rec
        .j2
        .iter()
        .map(|c| (c.j2.final_mass_kg - c.central.final_mass_kg).abs())
        .fold(0.0, f64::max);
    let max_di = rec.j2.iter().map(|c| c.j2.di_deg).filter(|x| x.is_finite()).fold(0.0, f64::max);
    let max_dn =
        rec.j2.iter().map(|c| c.j2.draan_deg).filter(|x| x.is_finite()).fold(0.0, f64::max);
    md.push_str(&format!(
        "\n**{j2_ok}/{} J2 flights insert with no failed cycle** (with their central-field \
         verdict); the largest |Δm_f| against the central-field flight is {max_dm:.1} kg, the \
         largest |Δi| {max_di:.1e}° and |ΔΩ| {max_dn:.1e}°.\n",
        rec.j2.len()
    ));
    md.push_str(J2_DISCUSSION);
    md.push_str(&format!(
        "\nWall time: {wall_s:.0} s (this machine, dev profile; informative only).\n"
    ));
    md
}

const J2_DISCUSSION: &str = "
**Does the guidance need to know J2?** Compare the Δ columns of the two flights of a mission:
each cycle re-solves from the state J2 has produced, so the model error J2 introduces is
corrected cycle by cycle and only the last seconds (the exo terminal hold, which flies the
last solution with its steering corrected for the sensed thrust, not for gravity) carry it to
the insertion. Δm_f is the propellant J2 moves. What J2 does after insertion — the secular
drift of the node and perigee (dΩ/dt = −(3/2) n J2 (R₀/p)² cos i, −5.5°/day at 200 km and
51.6°) — is not a guidance error: the targets are osculating elements at cut-off, and a mission
that needs a node at a later epoch targets the osculating Ω that drifts there.
";

/// `cargo xtask vv adaptive [--check]`.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let check = match args {
        [] => false,
        [a] if a == "--check" => true,
        _ => bail!("usage: cargo xtask vv adaptive [--check]"),
    };
    let root = super::workspace_root();
    let json_path = root.join("docs/vv/adaptive.json");
    let t = Instant::now();
    if check {
        let text = std::fs::read_to_string(&json_path)
            .with_context(|| format!("reading {}", json_path.display()))?;
        let committed: AdaptiveRecord = serde_json::from_str(&text)?;
        let mut drift = Vec::new();
        let same = |what: &str, a: &Outcome, b: &Outcome, drift: &mut Vec<String>| {
            if a.feasible != b.feasible
                || a.inserted != b.inserted
                || a.failed_cycles != b.failed_cycles
                || (a.final_mass_kg - b.final_mass_kg).abs() > MASS_TOL_KG
                || !a.inserted
            {
                drift.push(format!("{what}: now {a:?}, committed {b:?}"));
            }
        };
        for file in CHECK_FAULTS {
            let now = fault_case(file)?;
            let Some(old) = committed.faults.iter().find(|c| c.mission == file) else {
                bail!("{file} is not in {}", json_path.display());
            };
            same(&format!("{file} periodic"), &now.periodic, &old.periodic, &mut drift);
            same(&format!("{file} burst"), &now.burst, &old.burst, &mut drift);
        }
        for file in CHECK_J2 {
            let now = j2_case(file)?;
            let Some(old) = committed.j2.iter().find(|c| c.mission == file) else {
                bail!("{file} is not in {}", json_path.display());
            };
            same(&format!("{file} J2"), &now.j2, &old.j2, &mut drift);
        }
        if !drift.is_empty() {
            bail!("vv adaptive --check: {} drifted:\n{}", drift.len(), drift.join("\n"));
        }
        println!(
            "vv adaptive --check: the subset matches {} and inserts ({:.1} s)",
            json_path.display(),
            t.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    let mut faults = Vec::new();
    for file in fault_missions() {
        let c = fault_case(&file)?;
        eprintln!(
            "{file}: periodic {} ({} failed) {}, burst {} ({} failed) {}",
            c.periodic.inserted,
            c.periodic.failed_cycles,
            c.periodic.why,
            c.burst.inserted,
            c.burst.failed_cycles,
            c.burst.why
        );
        faults.push(c);
    }
    let mut j2 = Vec::new();
    for file in J2_MISSIONS {
        let c = j2_case(file)?;
        eprintln!(
            "{file}: J2 {} Δm_f {:.1} kg",
            c.j2.feasible,
            c.j2.final_mass_kg - c.central.final_mass_kg
        );
        j2.push(c);
    }
    let rec = AdaptiveRecord { schema: 1, faults, j2 };
    let wall_s = t.elapsed().as_secs_f64();
    std::fs::write(&json_path, serde_json::to_string_pretty(&rec)? + "\n")?;
    std::fs::write(root.join("docs/vv/adaptive.md"), markdown(&rec, wall_s))?;
    let all: Vec<&Outcome> = rec.faults.iter().flat_map(|c| [&c.periodic, &c.burst]).collect();
    let bad = rec
        .faults
        .iter()
        .flat_map(|c| [(&c.nominal, &c.periodic), (&c.nominal, &c.burst)])
        .filter(|(n, f)| !f.inserted || f.feasible != n.feasible)
        .count();
    println!(
        "wrote docs/vv/adaptive.md and docs/vv/adaptive.json ({wall_s:.1} s): {}/{} faulty \
         flights insert",
        all.len() - bad,
        all.len()
    );
    if bad > 0 {
        bail!("{bad} faulty flight(s) did not insert or lost their verdict (docs/vv/adaptive.md)");
    }
    Ok(())
}
