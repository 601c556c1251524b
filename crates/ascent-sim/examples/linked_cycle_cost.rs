//! Load-independent cost and counters of one cycle of the linked guidance's atmospheric phase,
//! the call timed by `benches/linked_cycle.rs`, for `valgrind --tool=callgrind` instruction
//! counts (`docs/benchmarks.md`, "Linked guidance cycle").
//!
//! ```text
//! linked_cycle_cost MISSION PAIR T K
//! ```
//! Flies `fixtures/missions/MISSION` (wind pair PAIR of its library, `-` for calm) in closed
//! loop up to its guidance cycle at T s and stops before it (`ascent_sim::run::linked_cycle_state`),
//! prints the counters of that cycle (kind, fixed-point iterations, endo Newton and exo dog-leg
//! iterations per iteration, m_f), then runs the cycle K times, its warm start restored before
//! each run. The setup is identical for every K, so (I(K = 20) − I(K = 0)) / 20 is the
//! instruction count of one cycle.

use ascent_sim::config::load_mission_file;
use ascent_sim::flight::Guidance;
use ascent_sim::run::{FlyOptions, linked_cycle_state};
use std::hint::black_box;
use std::path::PathBuf;

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [file, pair, t, k] = args.as_slice() else {
        eprintln!("usage: linked_cycle_cost MISSION PAIR|- T K");
        std::process::exit(2);
    };
    let pair: Option<usize> = (pair != "-").then(|| pair.parse().expect("PAIR: an index or -"));
    let t_s: f64 = t.parse().expect("T: seconds");
    let k: usize = k.parse().expect("K: a count");
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/missions").join(file);
    let mission = load_mission_file(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let options = FlyOptions { wind_pair: pair, ..FlyOptions::standard() };
    let mut state = linked_cycle_state(&mission, &options, t_s).expect("the flight to T");
    let start = state.guidance.last_linked_solution().cloned();
    let run = |state: &mut ascent_sim::run::LinkedCycleState| {
        state.guidance.replace_last_linked_solution(start.clone());
        let cmd = state.guidance.update(state.t_s, &state.nav, &state.status);
        black_box(cmd).expect("the cycle converges");
    };
    run(&mut state);
    let rec = state.guidance.atmospheric_cycles().last().copied().expect("a cycle record");
    let sol = state.guidance.last_linked_solution().expect("a linked solution");
    let endo: Vec<usize> = sol.history.iter().map(|h| h.endo_iterations).collect();
    let exo: Vec<usize> = sol.history.iter().map(|h| h.exo_iterations).collect();
    println!(
        "{file} pair {pair:?} at t = {} s: {:?}, {} fixed-point iterations, endo Newton {endo:?}, \
         exo dog-leg {exo:?}, m_f {:.6} kg",
        state.t_s,
        rec.kind,
        sol.history.len(),
        sol.final_mass_kg()
    );
    for _ in 0..k {
        run(&mut state);
    }
}
