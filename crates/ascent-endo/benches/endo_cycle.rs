//! The endo guidance cycle on the X-33 §6.2 mission (i = 51.6°, `ascent_endo::example`):
//! (a) one **warm closed-loop cycle** at 30 nodes (§6.3): the previous cycle's solution, the
//! vehicle's state 1 s later (flown from the previous solution's first node with its body axis,
//! [`ascent_endo::Solution::flown_state`]), and the call the closed loop makes — `solve_free_final_time`
//! warm-started from the previous solution (re-mesh at ε = 1, one Newton run on (Y, t_f) with
//! the §6.1 condition J = J* bordered onto the system, `ascent_endo::bordered`) — at two points
//! of the flight (t = 5 s, the start of guidance, and t = 100 s), on the uniform mesh and on
//! the graded mesh the closed loop flies (`warm_cycle_M30_graded`: the density of
//! `ascent_sim::setup::endo::CLOSED_LOOP_MESH_GRADING`, twice the nodes per second before
//! 150 s);
//! (b) the **cold solve** (§5.4 vacuum guess, density continuation, secant) at 30 and 100
//! nodes. Target of issue #4: (a) ≤ 1 ms median on the 2-core dev machine.

use ascent_endo::example::{
    COLD_GUESS, T_F_GUESS_S, X33Mission, target_energy_nd, vacuum_guess, x33_problem,
};
use ascent_endo::{
    EndoModel, FinalTimeOptions, InitialState, MeshGrading, Solution, Start, solve_free_final_time,
};
use ascent_modes::TerminalConditions;
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn solve(
    model: &EndoModel,
    tc: &(dyn TerminalConditions + Send + Sync),
    init: &InitialState,
    tf_guess: f64,
    start: Start<'_>,
    m: usize,
    grading: Option<MeshGrading>,
) -> Solution {
    let mut opts = FinalTimeOptions::auto(m);
    opts.mesh_grading = grading;
    solve_free_final_time(model, init, tc, target_energy_nd(), tf_guess, start, &opts)
        .expect("the X-33 example mission converges")
}

/// The closed loop's mesh density (the value of `ascent_sim`'s `CLOSED_LOOP_MESH_GRADING`,
/// which this crate cannot import).
const GRADED: MeshGrading = MeshGrading { dense_until_s: 150.0, density_ratio: 2.0 };

fn bench(c: &mut Criterion) {
    let (model, tc, init) = x33_problem(X33Mission::I51_6).expect("the X-33 problem");
    let guess = vacuum_guess(COLD_GUESS.0, COLD_GUESS.1);
    let mut g = c.benchmark_group("endo_cycle");
    g.warm_up_time(Duration::from_secs(2)).measurement_time(Duration::from_secs(8));
    for (name, grading) in [("warm_cycle_M30", None), ("warm_cycle_M30_graded", Some(GRADED))] {
        let cold30 =
            solve(&model, tc.as_ref(), &init, T_F_GUESS_S, Start::Cold(&guess), 30, grading);
        for t_prev in [init.time_s, 100.0] {
            // The previous cycle's solution starts at t_prev (from the flight's state there).
            let prev = if t_prev == init.time_s {
                cold30.clone()
            } else {
                let s = cold30.flown_state(&model, t_prev);
                let tf = cold30.final_time_s();
                solve(&model, tc.as_ref(), &s, tf, Start::Warm(&cold30), 30, grading)
            };
            // The state the vehicle reaches flying `prev` for one cycle (RK4 on the model).
            let next = prev.flown_state(&model, t_prev + 1.0);
            let tf = prev.final_time_s();
            let check = solve(&model, tc.as_ref(), &next, tf, Start::Warm(&prev), 30, grading);
            eprintln!(
                "{name} at t = {:.0} s: {} Newton iterations ({} Jacobians), {} secant steps, t_f {:.3} s",
                next.time_s,
                check.counters.newton_iterations,
                check.counters.jacobian_evals,
                check.counters.final_time_iterations,
                check.final_time_s()
            );
            g.bench_function(format!("{name}/t{:.0}", t_prev), |b| {
                b.iter(|| {
                    solve(
                        &model,
                        tc.as_ref(),
                        black_box(&next),
                        tf,
                        Start::Warm(&prev),
                        30,
                        grading,
                    )
                })
            });
        }
    }
    g.finish();

    let mut g = c.benchmark_group("endo_cold");
    g.sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(20));
    for m in [30usize, 100] {
        g.bench_function(format!("cold_solve/M{m}"), |b| {
            b.iter(|| {
                let start = Start::Cold(&guess);
                solve(&model, tc.as_ref(), black_box(&init), T_F_GUESS_S, start, m, None)
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
