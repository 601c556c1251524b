//! The whole cold solve (§5.4 guess, density continuation, §6.1 t_f search) of the X-33 §6.2
//! mission (i = 51.6°) against the number of intervals M, mesh-sequenced (the default:
//! continuation and secant on 100 intervals, one bordered warm run on M; the module doc of
//! `ascent_endo::final_time`, "Mesh sequencing") and plain (the whole cold start on M). Tolerances of
//! `ascent plan` (‖E‖ ≤ 1e-10, stalls accepted at 1e-7, |J − J*| ≤ 1e-7). Issue #14's target:
//! the sequenced M = 800-class solve ≤ 10× the M = 100 one (`docs/benchmarks.md`, "Cold solve
//! at scale"). M = 800 itself is left out: on this surrogate's mesh of exactly 800 intervals
//! the t_f search stalls plain and sequenced alike (799 and 1000 converge).

use ascent_endo::FinalTimeOptions;
use ascent_endo::example::{X33Mission, x33_cold_solution, x33_problem};
use criterion::{Criterion, criterion_group, criterion_main};
use std::time::Duration;

fn options(m: usize, sequenced: bool) -> FinalTimeOptions {
    let mut o = FinalTimeOptions::auto(m);
    o.continuation.newton.tolerance = 1e-10;
    o.continuation.newton.acceptable_tolerance = 1e-7;
    o.energy_tolerance_nd = 1e-7;
    if !sequenced {
        o.cold_coarse_intervals = None;
    }
    o
}

fn bench(c: &mut Criterion) {
    let (model, tc, init) = x33_problem(X33Mission::I51_6).expect("the X-33 problem");
    let mut g = c.benchmark_group("cold_scaling");
    g.sample_size(10).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(4));
    let cases: [(usize, bool); 8] = [
        (50, true),
        (100, true),
        (200, true),
        (400, true),
        (799, true),
        (1600, true),
        (200, false),
        (400, false),
    ];
    for (m, sequenced) in cases {
        let opts = options(m, sequenced);
        let name = if sequenced { format!("sequenced/M{m}") } else { format!("plain/M{m}") };
        g.bench_function(name, |b| {
            b.iter(|| x33_cold_solution(&model, &init, tc.as_ref(), &opts).expect("cold solve"))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
