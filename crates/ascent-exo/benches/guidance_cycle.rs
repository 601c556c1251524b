//! Criterion benches of the exo guidance cycle (issue targets: ≤ 50 µs warm, ≤ 1 ms cold,
//! median): one warm-started 1 Hz cycle of report case 9 mid-flight (`solve_warm` from the
//! previous cycle's solution, 1 s later, from the true state flown under inverse-square
//! gravity), and cold
//! solves of case 9 (Mode 43) and case 33 (Mode 51). All inputs are built outside the timed
//! closures (`benches/cycle_inputs/mod.rs`, shared with `examples/guidance_profile.rs`).

use ascent_exo::{SolverOptions, solve, solve_warm};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

mod cycle_inputs;

use cycle_inputs::{case_problem, case9_mode, case33_mode, warm_cycle_inputs};

fn benches(c: &mut Criterion) {
    let options = SolverOptions::standard();
    let m9 = case9_mode();
    let m33 = case33_mode();
    let problem = case_problem();
    let (previous, next) = warm_cycle_inputs(&m9);
    // Sanity outside the timing: every benched call succeeds.
    solve_warm(&next, &m9, &previous, 1.0, &options).expect("warm cycle");
    solve(&problem, &m33, &options).expect("case 33 cold solve");

    c.bench_function("exo warm cycle, case 9 at 250 s (solve_warm, 1 s later)", |b| {
        b.iter(|| {
            solve_warm(black_box(&next), &m9, black_box(&previous), black_box(1.0), &options)
                .expect("warm cycle")
        })
    });
    let mut cold = c.benchmark_group("exo cold solve");
    cold.sample_size(20);
    cold.bench_function("case 9 (Mode 43)", |b| {
        b.iter(|| solve(black_box(&problem), &m9, &options).expect("case 9"))
    });
    cold.bench_function("case 33 (Mode 51)", |b| {
        b.iter(|| solve(black_box(&problem), &m33, &options).expect("case 33"))
    });
    cold.finish();
}

criterion_group!(guidance_cycle, benches);
criterion_main!(guidance_cycle);
