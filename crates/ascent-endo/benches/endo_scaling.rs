//! Growth of the endo solver's cost with the number of intervals M = 30, 60, 100, 200 on the
//! X-33 §6.2 mission (i = 51.6°): one **Newton iteration** (residual E, AD block Jacobian,
//! banded solve of the §5.1 block-bidiagonal system) at the converged solution, and one
//! **warm Newton solve** at fixed t_f from the state 1 s later (the inner solve of a guidance
//! cycle). The block structure should make both linear in M (`docs/benchmarks.md` fits them).

use ascent_endo::example::{ConvergedMesh, X33Mission, x33_cold_solution, x33_problem};
use ascent_endo::linear::{BandedSolver, BlockSolver};
use ascent_endo::transcription::JacobianMethod;
use ascent_endo::{FinalTimeOptions, NewtonOptions, solve_warm};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let (model, tc, init) = x33_problem(X33Mission::I51_6).expect("the X-33 problem");
    let base = x33_cold_solution(&model, &init, tc.as_ref(), &FinalTimeOptions::auto(100))
        .expect("cold solve");
    let tf = base.final_time_s();
    let mut g = c.benchmark_group("endo_scaling");
    g.warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(6));
    for m in [30usize, 60, 100, 200] {
        // The converged solution on this mesh (warm from the M = 100 solution, fixed t_f).
        let converged =
            ConvergedMesh::new(&model, &init, tc.as_ref(), &base, m).expect("converged mesh");
        let sys = converged.system(&model, tc.as_ref());
        let (y, sol) = (&converged.y, &converged.solution);
        let mut e = vec![0.0; y.len()];
        g.bench_function(format!("newton_iteration/M{m}"), |b| {
            let mut solver = BandedSolver::new();
            b.iter(|| {
                sys.residual(black_box(y), &mut e);
                let jac = sys.jacobian(y, JacobianMethod::ForwardAd);
                let mut d: Vec<f64> = e.iter().map(|v| -v).collect();
                solver.solve(&jac, &mut d).expect("solve");
                d
            })
        });
        // The inner solve of a cycle: from the state 1 s later, fixed t_f.
        let next = sol.interpolated_state(init.time_s + 1.0);
        let (mesh_n, y_n) = sol.remesh(&model, next.time_s, tf, m).expect("remesh");
        g.bench_function(format!("warm_newton_solve/M{m}"), |b| {
            b.iter(|| {
                solve_warm(
                    &model,
                    black_box(&next),
                    tc.as_ref(),
                    mesh_n.clone(),
                    y_n.clone(),
                    &NewtonOptions::auto(),
                )
                .expect("warm solve")
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
