//! Where the cost of a cold endo solve goes as the mesh grows (`docs/benchmarks.md`, "Cold
//! solve at scale"): the X-33 §6.2 mission solved cold (§5.4 guess, density continuation,
//! §6.1 t_f search) on M intervals, plain (the whole cold start on M) or mesh-sequenced
//! (the cold start on [`ascent_endo::final_time::COLD_COARSE_INTERVALS`], then one bordered
//! warm run on M), with the solver's counters, the wall time (the median of R runs) and the
//! final mass. Tolerances are those of `ascent plan` (`ascent_sim::setup::endo`: ‖E‖ ≤ 1e-10,
//! stalls accepted at 1e-7, |J − J*| ≤ 1e-7), which the round-off floor of the fine meshes
//! needs (‖E‖ stalls at ≈ 1e-8 on 800 intervals).
//!
//! ```text
//! endo_cold_scaling MISSION MODE R M...   # MISSION: i51.6 | i28.5 | raan; MODE: plain | seq
//! ```

use ascent_endo::FinalTimeOptions;
use ascent_endo::example::{X33Mission, x33_cold_solution, x33_problem};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let usage = "usage: endo_cold_scaling i51.6|i28.5|raan plain|seq R M...";
    let args: Vec<String> = std::env::args().skip(1).collect();
    let mission = match args.first().map(String::as_str) {
        Some("i51.6") => X33Mission::I51_6,
        Some("i28.5") => X33Mission::I28_5,
        Some("raan") => X33Mission::I51_6Raan104,
        _ => return Err(usage.into()),
    };
    let sequenced = match args.get(1).map(String::as_str) {
        Some("plain") => false,
        Some("seq") => true,
        _ => return Err(usage.into()),
    };
    let repeats: usize = args.get(2).ok_or(usage)?.parse()?;
    let (model, tc, init) = x33_problem(mission)?;
    println!(
        "| M | mode | wall (s) | ε steps (halvings) | Newton | Jacobians | residuals | line-search halvings | secant | fallbacks | t_f (s) | m_f (kg) |"
    );
    for m in &args[3..] {
        let m: usize = m.parse()?;
        let mut opts = FinalTimeOptions::auto(m);
        opts.continuation.newton.tolerance = 1e-10;
        opts.continuation.newton.acceptable_tolerance = 1e-7;
        opts.energy_tolerance_nd = 1e-7;
        if !sequenced {
            opts.cold_coarse_intervals = None;
        }
        let mut walls = Vec::new();
        let mut last = None;
        for _ in 0..repeats.max(1) {
            let t = Instant::now();
            let s = x33_cold_solution(&model, &init, tc.as_ref(), &opts)?;
            walls.push(t.elapsed().as_secs_f64());
            last = Some(s);
        }
        walls.sort_by(f64::total_cmp);
        let wall = walls[walls.len() / 2];
        let s = last.ok_or(usage)?;
        let c = s.counters;
        println!(
            "| {m} | {} | {wall:.3} | {} ({}) | {} | {} | {} | {} | {} | {} | {:.6} | {:.4} |",
            if sequenced { "seq" } else { "plain" },
            c.epsilon_steps,
            c.epsilon_halvings,
            c.newton_iterations,
            c.jacobian_evals,
            c.residual_evals,
            c.halvings,
            c.final_time_iterations,
            c.final_time_fallbacks,
            s.final_time_s(),
            s.final_mass_kg()
        );
    }
    Ok(())
}
