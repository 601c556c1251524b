//! One 1 Hz cycle of the linked guidance's atmospheric phase (report §10, §12) on the V&V
//! missions of `cargo xtask vv ascent`: the Ares I and the RLV nominal (calm) flights and the
//! Ares I through wind pair 0 of its library (`ares-i-iss.ron`, the guidance told the smoothed
//! profile, the vehicle flying the raw one), flown as `ascent_sim::run::fly` flies them.
//!
//! Inputs are built outside the timed closures: the closed loop is flown from the pad up to the
//! guidance cycle at t and stopped just before it (`ascent_sim::run::linked_cycle_state`), so
//! the guidance holds the previous cycle's linked solution and the cycle's inputs are the
//! flight's own navigation state and vehicle status. Timed: that one cycle,
//! `LinkedGuidance::update(t, nav, status)` — the problem from the current state (endo model
//! with the stages up to τ₁, exo arcs), the §10 fixed point warm from the previous linked
//! solution (`ascent_link::link` with `LinkStart::Previous`, mesh retries included if any) and
//! the command — with the warm start restored before each iteration
//! (`LinkedGuidance::replace_last_linked_solution`, outside the timed region):
//! - `warm/<mission>/t40`, `warm/<mission>/t90`: mid-atmospheric warm cycles;
//! - `cold/<mission>/t<rise>`: the first cycle at the end of the vertical rise, with no previous
//!   solution (the endo solver's optimum from the pad state to orbit by density continuation,
//!   then the fixed point from it).
//!
//! Each bench flies its mission at its first call (a filtered run flies only the benches it
//! runs) and, before timing, runs its cycle once and prints the cycle's counters (fixed-point
//! iterations, endo Newton and exo dog-leg iterations per iteration, endo mesh intervals) on
//! stderr. Target: median warm cycle ≤ 2 ms on the 2-core dev machine (docs/benchmarks.md).

use ascent_link::{CycleKind, LinkedSolution};
use ascent_sim::config::{InitialState, MissionConfig, load_mission_file};
use ascent_sim::flight::Guidance;
use ascent_sim::run::{FlyOptions, LinkedCycleState, linked_cycle_state};
use criterion::{Bencher, Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// (bench name, mission fixture, wind pair of the mission's library).
const CASES: [(&str, &str, Option<usize>); 3] = [
    ("ares_i_nominal", "ares-i-nominal.ron", None),
    ("rlv_nominal", "rlv-nominal.ron", None),
    ("ares_i_wind0", "ares-i-iss.ron", Some(0)),
];

/// Instants of the warm cycles, s since lift-off.
const WARM_CYCLES_S: [f64; 2] = [40.0, 90.0];

fn mission(file: &str) -> MissionConfig {
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/missions").join(file);
    load_mission_file(&p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

fn vertical_rise_s(m: &MissionConfig) -> f64 {
    match m.initial_state {
        InitialState::OnPad { vertical_rise_s } => vertical_rise_s,
        _ => panic!("{}: a linked mission starts on the pad", m.name),
    }
}

/// Runs the cycle of `state` once from the warm start `start` and prints its counters.
fn check_cycle(name: &str, state: &mut LinkedCycleState, start: Option<&LinkedSolution>) {
    let g = &mut state.guidance;
    g.replace_last_linked_solution(start.cloned());
    g.update(state.t_s, &state.nav, &state.status)
        .unwrap_or_else(|e| panic!("{name}: the cycle at {} s fails: {e}", state.t_s));
    let rec = *g.atmospheric_cycles().last().expect("the cycle is recorded");
    let want = if start.is_some() { CycleKind::Warm } else { CycleKind::Cold };
    assert_eq!(rec.kind, want, "{name}: cycle at {} s", state.t_s);
    let sol = g.last_linked_solution().expect("the cycle leaves a solution");
    let endo: Vec<usize> = sol.history.iter().map(|h| h.endo_iterations).collect();
    let exo: Vec<usize> = sol.history.iter().map(|h| h.exo_iterations).collect();
    eprintln!(
        "{name} at t = {:.0} s: {:?}, {} fixed-point iterations, endo Newton {:?}, exo dog-leg \
         {:?}, {} endo intervals, τ₁ {:.2} s, m_f {:.1} kg ({:.2} ms in this call)",
        state.t_s,
        rec.kind,
        sol.history.len(),
        endo,
        exo,
        sol.endo.nodes.len() - 1,
        sol.junction_time_s,
        sol.final_mass_kg(),
        rec.wall_s * 1e3,
    );
}

/// Times the cycle of `state`, its warm start reset to `start` before every iteration.
fn time_cycle(b: &mut Bencher<'_>, state: &mut LinkedCycleState, start: Option<&LinkedSolution>) {
    b.iter_custom(|iters| {
        let mut total = Duration::ZERO;
        for _ in 0..iters {
            let g = &mut state.guidance;
            drop(g.replace_last_linked_solution(start.cloned()));
            let t0 = Instant::now();
            let cmd = g.update(state.t_s, black_box(&state.nav), &state.status);
            total += t0.elapsed();
            black_box(cmd).expect("the cycle converges");
        }
        total
    });
}

fn bench(c: &mut Criterion) {
    let options = |pair| FlyOptions { wind_pair: pair, ..FlyOptions::standard() };

    let mut g = c.benchmark_group("linked_cycle");
    g.sample_size(20).warm_up_time(Duration::from_secs(2)).measurement_time(Duration::from_secs(8));
    for (name, file, pair) in CASES {
        let m = mission(file);
        for t_s in WARM_CYCLES_S {
            // Built at the bench's first call: only the benches that run fly their missions.
            let mut input = None;
            g.bench_function(format!("warm/{name}/t{t_s:.0}"), |b| {
                let (state, prev) = input.get_or_insert_with(|| {
                    let mut state = linked_cycle_state(&m, &options(pair), t_s)
                        .unwrap_or_else(|e| panic!("{name}: flying to {t_s} s: {e}"));
                    let prev =
                        state.guidance.last_linked_solution().cloned().expect("a previous cycle");
                    check_cycle(name, &mut state, Some(&prev));
                    (state, prev)
                });
                time_cycle(b, state, Some(prev))
            });
        }
    }
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(10));
    for (name, file, pair) in CASES {
        let m = mission(file);
        let rise_s = vertical_rise_s(&m);
        let mut input = None;
        g.bench_function(format!("cold/{name}/t{rise_s:.0}"), |b| {
            let state = input.get_or_insert_with(|| {
                let mut state = linked_cycle_state(&m, &options(pair), rise_s)
                    .unwrap_or_else(|e| panic!("{name}: flying to {rise_s} s: {e}"));
                let before = state.guidance.last_linked_solution();
                assert!(before.is_none(), "{name}: a linked cycle before the rise");
                check_cycle(name, &mut state, None);
                state
            });
            time_cycle(b, state, None)
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
