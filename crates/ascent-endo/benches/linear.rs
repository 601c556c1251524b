//! Newton-step linear solvers on the block-bidiagonal structure of §5.1 at M = 30, 60, 100,
//! 200: faer sparse LU (symbolic analysis reused, as in Newton) vs the banded elimination.

use ascent_endo::linear::{BandedSolver, BlockSolver, SparseLuSolver};
use ascent_endo::transcription::{Block, BlockJacobian, NY};
use criterion::{BatchSize, Criterion, criterion_group, criterion_main};
use nalgebra::SMatrix;
use rand::{RngExt, SeedableRng};
use std::hint::black_box;

fn system(m: usize) -> (BlockJacobian, Vec<f64>) {
    let mut r = rand_pcg::Pcg64Mcg::seed_from_u64(m as u64);
    let mut blk = |d: f64| {
        Block::from_fn(|i, j| if i == j { d } else { 0.0 } + 0.05 * r.random_range(-1.0..1.0))
    };
    let lower = (0..m).map(|_| blk(-1.0)).collect();
    let upper = (0..m).map(|_| blk(1.0)).collect();
    let terminal = SMatrix::<f64, 6, NY>::from_fn(|i, j| if j == 6 + i { 1.0 } else { 0.1 });
    let b = (0..NY * (m + 1)).map(|i| (i as f64).sin()).collect();
    (BlockJacobian { lower, upper, terminal }, b)
}

fn bench(c: &mut Criterion) {
    let mut g = c.benchmark_group("newton_step");
    for m in [30usize, 60, 100, 200] {
        let (jac, b) = system(m);
        let mut sparse = SparseLuSolver::new();
        let mut warm = b.clone();
        sparse.solve(&jac, &mut warm).expect("sparse solve");
        g.bench_function(format!("sparse_lu_reused_symbolic/M={m}"), |bch| {
            bch.iter_batched(
                || b.clone(),
                |mut x| sparse.solve(black_box(&jac), &mut x).map(|_| x),
                BatchSize::SmallInput,
            )
        });
        let mut banded = BandedSolver::new();
        g.bench_function(format!("banded/M={m}"), |bch| {
            bch.iter_batched(
                || b.clone(),
                |mut x| banded.solve(black_box(&jac), &mut x).map(|_| x),
                BatchSize::SmallInput,
            )
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
