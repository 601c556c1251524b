//! ∂f/∂y by central finite differences (report §5.2) vs forward-mode AD, at one X-33 point in
//! the dense atmosphere, and the whole block Jacobian at M = 40.

#[path = "../src/testkit.rs"]
mod testkit;

use ascent_endo::continuation::linear_guess;
use ascent_endo::transcription::{FdSystem, JacobianMethod, Mesh};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn bench(c: &mut Criterion) {
    let model = testkit::x33_model(Some(testkit::Q_ALPHA_LIMIT), Some(testkit::ACCEL_LIMIT));
    let init = testkit::initial_state();
    let (_, _, north) = testkit::ksc();
    let tc =
        ascent_modes::FourConstraint::new(testkit::r_star(), testkit::TARGET_INC_RAD, 0.0, north)
            .expect("target");
    let mesh = Mesh::new(&model, init.time_s, 330.0, 40).expect("mesh");
    let y = linear_guess(&model, &mesh, &init, &testkit::vacuum_guess(0.15, 2.0));
    let sys = FdSystem {
        model: &model,
        mesh: &mesh,
        x0: init.nd(&model),
        terminal: &tc,
        alpha_hints: None,
    };
    let mut g = c.benchmark_group("jacobian");
    for (name, method) in
        [("fd", JacobianMethod::FiniteDifference), ("ad", JacobianMethod::ForwardAd)]
    {
        g.bench_function(format!("block_jacobian_M40/{name}"), |b| {
            b.iter(|| sys.jacobian(black_box(&y), method))
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
