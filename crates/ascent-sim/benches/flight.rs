//! One whole closed-loop flight from the pad to insertion on one thread, as `ascent fly` flies
//! it (`ascent_sim::run::fly`): the vertical rise, every 1 Hz linked cycle through staging, the
//! exo guidance to cut-off, the simulator at 100 Hz. The missions of `cargo xtask vv ascent`:
//! - `flight/ares_i_nominal`: Ares I with α_t q ≤ 500 psf-deg (`ares-i-nominal.ron`);
//! - `flight/ares_i_wind0`: Ares I through wind pair 0 of its library, α_t q ≤ 3000 psf-deg;
//! - `flight/rlv_nominal`: the two-stage RLV (`rlv-nominal.ron`).
//!
//! Timed: `fly(mission, options)` with the mission loaded outside the timed closure. Before
//! timing each bench flies once and checks the flight inserts with no failed cycle. Target
//! (issue: lift-off to orbit): one whole Ares I closed-loop flight ≤ 1.5 s on one thread on the
//! 2-core dev machine (docs/benchmarks.md).

use ascent_sim::config::{MissionConfig, load_mission_file};
use ascent_sim::run::{FlyOptions, fly};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::Duration;

/// (bench name, mission fixture, wind pair of the mission's library).
const CASES: [(&str, &str, Option<usize>); 3] = [
    ("ares_i_nominal", "ares-i-nominal.ron", None),
    ("ares_i_wind0", "ares-i-iss.ron", Some(0)),
    ("rlv_nominal", "rlv-nominal.ron", None),
];

fn mission(file: &str) -> MissionConfig {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/missions").join(file);
    load_mission_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn flights(c: &mut Criterion) {
    let mut group = c.benchmark_group("flight");
    group.sample_size(10).measurement_time(Duration::from_secs(10));
    for (name, file, pair) in CASES {
        let m = mission(file);
        let options = FlyOptions { wind_pair: pair, ..FlyOptions::standard() };
        let first = fly(&m, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert!(first.inserted && first.guidance.n_failures == 0, "{name}: {:?}", first.outcome);
        eprintln!(
            "{name}: inserted at t = {:.1} s, m_f {:.1} kg, {} cycles",
            first.final_state.t_s, first.final_mass_kg, first.guidance.n_cycles
        );
        group.bench_function(name, |b| b.iter(|| black_box(fly(&m, &options))));
    }
    group.finish();
}

criterion_group!(benches, flights);
criterion_main!(benches);
