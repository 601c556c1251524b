//! Runs the calls of the `guidance_cycle` benches a given number of times, for instruction
//! counts under `valgrind --tool=callgrind` (load-independent, unlike criterion timings):
//!
//! ```text
//! cargo build --release -p ascent-exo --example guidance_profile
//! valgrind --tool=callgrind --callgrind-out-file=cg.warm \
//!     $CARGO_TARGET_DIR/release/examples/guidance_profile warm 20
//! callgrind_annotate --inclusive=yes cg.warm | grep -E 'solve_warm|ascent_exo::solver::solve'
//! ```
//!
//! `warm N`: N warm cycles (case 9 at 250 s, 1 s later); `cold9 N` / `cold33 N`: N cold solves.
//! The inputs (`benches/cycle_inputs/mod.rs`) are built once before the timed calls; divide the
//! inclusive count of `solve_warm` / `solve` by its call count (the setup makes one cold solve
//! and one warm solve of its own).

#[path = "../benches/cycle_inputs/mod.rs"]
mod cycle_inputs;

use ascent_exo::{SolverOptions, solve, solve_warm};
use cycle_inputs::{case_problem, case9_mode, case33_mode, warm_cycle_inputs};
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(String::as_str).unwrap_or("warm");
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10);
    let options = SolverOptions::standard();
    let m9 = case9_mode();
    let m33 = case33_mode();
    let problem = case_problem();
    match what {
        "warm" => {
            let (previous, next) = warm_cycle_inputs(&m9);
            let mut iters = 0;
            for _ in 0..n {
                let s = solve_warm(black_box(&next), &m9, black_box(&previous), 1.0, &options)
                    .expect("warm cycle");
                iters = s.stats().n_iterations;
            }
            println!("warm cycle x{n}: {iters} iterations each");
        }
        "cold9" | "cold33" => {
            let mode: &dyn ascent_modes::TerminalConditions =
                if what == "cold9" { &m9 } else { &m33 };
            let mut st = None;
            for _ in 0..n {
                st = Some(*solve(black_box(&problem), mode, &options).expect("cold").stats());
            }
            println!("{what} x{n}: {st:?}");
        }
        other => {
            eprintln!("unknown case `{other}` (warm | cold9 | cold33)");
            std::process::exit(2);
        }
    }
}
