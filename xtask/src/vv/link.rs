//! `cargo xtask vv link [--check]`: the §10 link of the endo and exo solutions
//! (`ascent-link`) on the X-33 surrogate, against the endo-only extremal of each problem,
//! written to `docs/vv/link.md` and `docs/vv/link.json`.
//!
//! The report has no table for §10 itself (its §12 full-ascent results need the winged RLV and
//! Ares I models, not in the repository), so the oracle is internal. The endo solver alone
//! already flies each X-33 problem from the pad to orbit. The linked extremal must therefore
//! reproduce that extremal up to what the exo model leaves out after τ₁: drag, and
//! inverse-square gravity in its linear-gravity burns. That excess must shrink as τ₁ grows.
//!
//! Cases:
//! - the three §6.2 missions at τ₁ = 230 s;
//! - mission i = 51.6° at τ₁ = 200, 260 and 290 s;
//! - the report's plain eq. (1) at ε = 0.4 (no Anderson acceleration) at 200 s;
//! - a junction-state-only start, 5 km / 100 m/s off the extremal;
//! - a two-stage variant (3 t dropped at 240 s) linked at its staging instant.
//!
//! `--check` reruns every case and compares it with the committed JSON. Tolerances: t_f 1 ms,
//! m_f 0.01 kg, iterations +50 % + 2. The code is deterministic, so these only absorb
//! floating-point differences between builds.

use super::endo::MISSIONS;
use anyhow::{Context, bail};
use ascent_endo::example::X33Mission;
use ascent_link::example::{X33Link, x33_link, x33_link_on, x33_two_stage_model};
use ascent_link::{LinkOptions, LinkStart, LinkTermination, link};
use serde::{Deserialize, Serialize};
use std::time::Instant;

/// The staging time and drop of the two-stage case.
const TWO_STAGE: (f64, f64) = (240.0, 3000.0);
/// Offset of the junction-state-only start from the extremal's state (m, m/s).
const JUNCTION_OFFSET: (f64, f64) = (5_000.0, 100.0);

/// One linked case.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinkCase {
    /// What is linked.
    pub name: String,
    /// τ₁, s.
    pub junction_time_s: f64,
    /// How the iteration is run.
    pub method: String,
    /// Whether it converged (δ = 1 mm, 1 mm/s).
    pub converged: bool,
    /// Fixed-point iterations.
    pub iterations: usize,
    /// Linked insertion time, s.
    pub final_time_s: f64,
    /// Linked final mass, kg.
    pub final_mass_kg: f64,
    /// Endo-only insertion time, s.
    pub reference_final_time_s: f64,
    /// Endo-only final mass, kg.
    pub reference_final_mass_kg: f64,
    /// max(|Δp_r|, |Δp_V|) at τ₁ between the endo end and the exo start, relative to |p_V|.
    pub costate_gap_rel: f64,
    /// Wall time of the link (this machine, dev or release profile as run), ms.
    pub wall_ms: f64,
}

/// The whole table.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinkRecord {
    /// Schema version.
    pub schema: u32,
    /// The cases.
    pub cases: Vec<LinkCase>,
}

fn run_case(
    name: &str,
    method: &str,
    s: &X33Link,
    start: LinkStart<'_>,
    opts: &LinkOptions,
) -> anyhow::Result<LinkCase> {
    let t = Instant::now();
    let l = link(&s.model, &s.initial, start, &s.arcs, s.target.as_ref(), opts)
        .with_context(|| format!("{name} at τ₁ = {} s", opts.junction_time_s))?;
    let wall_ms = t.elapsed().as_secs_f64() * 1e3;
    let end = l.endo.nodes.last().context("empty endo part")?;
    let (p_r, p_v) = l.exo.initial_costate_nd();
    let gap = (end.p_r - p_r).norm().max((end.p_v - p_v).norm()) / p_v.norm();
    let case = LinkCase {
        name: name.to_string(),
        junction_time_s: opts.junction_time_s,
        method: method.to_string(),
        converged: l.termination == LinkTermination::Converged,
        iterations: l.history.len(),
        final_time_s: l.final_time_s(),
        final_mass_kg: l.final_mass_kg(),
        reference_final_time_s: s.reference.final_time_s(),
        reference_final_mass_kg: s.reference.final_mass_kg(),
        costate_gap_rel: gap,
        wall_ms,
    };
    println!(
        "{name} τ₁ {} s ({method}): {} in {} iterations, t_f {:.4} s, m_f {:.3} kg ({:+.2} kg vs endo-only), {:.1} ms",
        case.junction_time_s,
        if case.converged { "converged" } else { "NOT converged" },
        case.iterations,
        case.final_time_s,
        case.final_mass_kg,
        case.final_mass_kg - case.reference_final_mass_kg,
        wall_ms
    );
    Ok(case)
}

/// All cases.
fn run_all() -> anyhow::Result<LinkRecord> {
    let mut cases = Vec::new();
    let anderson = "Anderson m = 4, ε = 0.4";
    // The same order as the endo V&V's mission files.
    let missions = [X33Mission::I51_6, X33Mission::I28_5, X33Mission::I51_6Raan104];
    for (m, name) in missions.into_iter().zip(MISSIONS) {
        let s = x33_link(m, 230.0)?;
        let start = LinkStart::Trajectory(&s.reference);
        cases.push(run_case(name, anderson, &s, start, &LinkOptions::auto(230.0))?);
    }
    let i51 = MISSIONS[0];
    for tau1 in [200.0, 260.0, 290.0] {
        let s = x33_link(X33Mission::I51_6, tau1)?;
        let start = LinkStart::Trajectory(&s.reference);
        cases.push(run_case(i51, anderson, &s, start, &LinkOptions::auto(tau1))?);
    }
    let s = x33_link(X33Mission::I51_6, 200.0)?;
    let mut plain = LinkOptions::auto(200.0);
    plain.anderson_depth = 0;
    plain.max_iterations = 60;
    let start = LinkStart::Trajectory(&s.reference);
    cases.push(run_case(i51, "eq. (1) alone, ε = 0.4", &s, start, &plain)?);
    let x = s.reference.interpolated_state(200.0);
    let (r, v) = (x.position_m, x.velocity_m_s);
    let start = LinkStart::JunctionState {
        position_m: r + r.normalize() * JUNCTION_OFFSET.0,
        velocity_m_s: v - v.normalize() * JUNCTION_OFFSET.1,
    };
    let method = "junction-state start 5 km / 100 m/s off, Anderson";
    cases.push(run_case(i51, method, &s, start, &LinkOptions::auto(200.0))?);
    let (staging_s, dropped_kg) = TWO_STAGE;
    let model = x33_two_stage_model(staging_s, dropped_kg)?;
    let s = x33_link_on(model, X33Mission::I51_6, staging_s)?;
    let start = LinkStart::Trajectory(&s.reference);
    let name = "x33-i51.6 two-stage (3 t at 240 s)";
    cases.push(run_case(name, anderson, &s, start, &LinkOptions::auto(staging_s))?);
    Ok(LinkRecord { schema: 1, cases })
}

fn render(rec: &LinkRecord) -> String {
    let mut md = String::new();
    md.push_str(
        "# Link V&V: one lift-off-to-orbit extremal from the endo and exo solvers (§10)\n\n",
    );
    md.push_str(
        "Generated by `cargo xtask vv link` (do not edit; rerun). Machine-readable twin: \
         `docs/vv/link.json`, which `cargo xtask vv link --check` compares against (t_f 1 ms, \
         m_f 0.01 kg, iterations +50 % + 2).\n\n",
    );
    md.push_str(
        "- **Problem**: the X-33 surrogate of `ascent_endo::example` with its |qα| limit and no \
         4 g limit (the exo burns are full thrust), calm, from the state after the 5 s vertical \
         rise; exo part from τ₁: the remaining burn(s) of the endo model's phases \
         (`ascent_link::exo_arcs_after`) to the same 185.2 km circular orbit as a §9 target \
         (Mode 43; Mode 51 at perigee for the Ω = −104° plane); endo part on [5 s, τ₁], 60 \
         intervals, p(τ₁) = p̂ of the exo solution (App. C eq. 16).\n\
         - **Iteration**: §10 eq. (1) on x(τ₁), δ = 1 mm and 1 mm/s, with Anderson acceleration \
         (depth 4, mixing ε = 0.4) unless the method says otherwise (`ascent_link::fixed_point`).\n\
         - **Oracle**: the endo-only extremal of the same problem (cold start, §6.1 four or five \
         constraints with J = J*, 100 intervals): the endo solver flies it from the pad to orbit \
         by itself, so the linked extremal must approach it as the vacuum part shrinks. The \
         excess Δm_f = linked − endo-only is what the exo model leaves out after τ₁: drag (q ≈ \
         10 Pa at 200 s, < 1 Pa from 230 s) and inverse-square gravity (its burns use linear \
         gravity, §7.3).\n\
         - The report has no §10 table; the §12 flights from the pad to orbit through staging \
         (RLV, Ares I) are in `docs/vv/ascent.md` (`cargo xtask vv ascent`).\n\n",
    );
    md.push_str("| case | τ₁ (s) | method | converged | iterations | linked t_f (s) | linked m_f (kg) | endo-only t_f (s) | endo-only m_f (kg) | Δt_f (s) | Δm_f (kg) | costate gap at τ₁ | wall (ms) |\n");
    md.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for c in &rec.cases {
        md.push_str(&format!(
            "| {} | {:.0} | {} | {} | {} | {:.4} | {:.3} | {:.4} | {:.3} | {:+.4} | {:+.2} | {:.1e} | {:.1} |\n",
            c.name,
            c.junction_time_s,
            c.method,
            if c.converged { "yes" } else { "**no**" },
            c.iterations,
            c.final_time_s,
            c.final_mass_kg,
            c.reference_final_time_s,
            c.reference_final_mass_kg,
            c.final_time_s - c.reference_final_time_s,
            c.final_mass_kg - c.reference_final_mass_kg,
            c.costate_gap_rel,
            c.wall_ms
        ));
    }
    md.push_str(
        "\nReading: every case converges with the costate continuous at τ₁ (relative gap at the \
         endo Newton tolerance). For mission i = 51.6° the excess falls monotonically with τ₁. \
         The three missions agree at 230 s, which is expected with the same vehicle and the same \
         vacuum time. The report's plain eq. (1) reaches the same extremal, more slowly. With \
         ε = 1 it diverges on this problem and with ε = 0.5 it stalls: the linearised map has an \
         eigenvalue ≈ −2.9 (`ascent_link::fixed_point::Anderson`). A junction-state guess alone \
         gives the same extremal, and so does the two-stage variant linked at its staging \
         instant (the drop becomes the exo burn's jettison).\n",
    );
    md
}

/// Tolerances of `--check`.
fn drift(new: &LinkCase, old: &LinkCase) -> Option<String> {
    let mut d = Vec::new();
    if new.converged != old.converged {
        d.push(format!("converged {} → {}", old.converged, new.converged));
    }
    if (new.final_time_s - old.final_time_s).abs() > 1e-3 {
        d.push(format!("t_f {:.4} → {:.4} s", old.final_time_s, new.final_time_s));
    }
    if (new.final_mass_kg - old.final_mass_kg).abs() > 0.01 {
        d.push(format!("m_f {:.3} → {:.3} kg", old.final_mass_kg, new.final_mass_kg));
    }
    if new.iterations > old.iterations + old.iterations / 2 + 2 {
        d.push(format!("iterations {} → {}", old.iterations, new.iterations));
    }
    (!d.is_empty()).then(|| d.join(", "))
}

/// `cargo xtask vv link [--check]`.
pub fn run(args: &[String]) -> anyhow::Result<()> {
    let check = match args {
        [] => false,
        [a] if a == "--check" => true,
        _ => bail!("usage: cargo xtask vv link [--check]"),
    };
    let root = super::workspace_root();
    let json_path = root.join("docs/vv/link.json");
    let t = Instant::now();
    let rec = run_all()?;
    let failed: Vec<&LinkCase> = rec.cases.iter().filter(|c| !c.converged).collect();
    if check {
        let text = std::fs::read_to_string(&json_path)
            .with_context(|| format!("reading {}", json_path.display()))?;
        let old: LinkRecord = serde_json::from_str(&text)
            .with_context(|| format!("parsing {}", json_path.display()))?;
        if old.cases.len() != rec.cases.len() {
            bail!(
                "{}: {} cases committed, {} run; regenerate with `cargo xtask vv link`",
                json_path.display(),
                old.cases.len(),
                rec.cases.len()
            );
        }
        let drifts: Vec<String> = rec
            .cases
            .iter()
            .zip(&old.cases)
            .filter_map(|(n, o)| {
                drift(n, o)
                    .map(|d| format!("{} τ₁ {} s ({}): {d}", n.name, n.junction_time_s, n.method))
            })
            .collect();
        if !drifts.is_empty() || !failed.is_empty() {
            bail!(
                "vv link --check: {} case(s) drifted from {}, {} not converged:\n{}",
                drifts.len(),
                json_path.display(),
                failed.len(),
                drifts.join("\n")
            );
        }
        println!(
            "vv link --check: {} cases match {} ({:.1} s)",
            rec.cases.len(),
            json_path.display(),
            t.elapsed().as_secs_f64()
        );
        return Ok(());
    }
    std::fs::write(&json_path, serde_json::to_string_pretty(&rec)? + "\n")?;
    std::fs::write(root.join("docs/vv/link.md"), render(&rec))?;
    println!("wrote docs/vv/link.md and docs/vv/link.json ({:.1} s)", t.elapsed().as_secs_f64());
    if !failed.is_empty() {
        bail!("{} case(s) did not converge", failed.len());
    }
    Ok(())
}
