//! The §10 link on the X-33 example (`ascent_link::example`, junction τ₁ = 200 s):
//! (a) `link_first`: the iteration from the endo-only trajectory (the first cycle of a linked
//! guidance, or a planning solve); (b) `link_next_cycle`: the next 1 Hz cycle — the state 1 s
//! later flown on the previous linked endo part ([`ascent_endo::Solution::flown_state`]), the
//! iteration started from the previous linked solution ([`ascent_link::LinkStart::Previous`]:
//! the exo and endo solves warm from the first iteration on). Inputs are built
//! outside the timed closures.

use ascent_endo::example::X33Mission;
use ascent_link::example::x33_link;
use ascent_link::{LinkOptions, LinkStart, link};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;
use std::time::Duration;

fn bench(c: &mut Criterion) {
    let tau1 = 200.0;
    let s = x33_link(X33Mission::I51_6, tau1).expect("the example problem solves");
    let opts = LinkOptions::auto(tau1);
    let first = link(
        &s.model,
        &s.initial,
        LinkStart::Trajectory(&s.reference),
        &s.arcs,
        s.target.as_ref(),
        &opts,
    )
    .expect("the example links");
    let next = first.endo.flown_state(&s.model, s.initial.time_s + 1.0);
    let second = link(
        &s.model,
        &next,
        LinkStart::Trajectory(&first.endo),
        &s.arcs,
        s.target.as_ref(),
        &opts,
    )
    .expect("the next cycle links");
    println!(
        "link_first: {} iterations; link_next_cycle: {} iterations",
        first.history.len(),
        second.history.len()
    );
    let mut g = c.benchmark_group("link");
    g.sample_size(20).warm_up_time(Duration::from_secs(1)).measurement_time(Duration::from_secs(5));
    g.bench_function("link_first/tau200", |b| {
        b.iter(|| {
            let start = LinkStart::Trajectory(&s.reference);
            link(&s.model, black_box(&s.initial), start, &s.arcs, s.target.as_ref(), &opts)
        })
    });
    g.bench_function("link_next_cycle/tau200", |b| {
        b.iter(|| {
            let start = LinkStart::Previous(&first);
            link(&s.model, black_box(&next), start, &s.arcs, s.target.as_ref(), &opts)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
