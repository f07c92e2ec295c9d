//! The paper's closed loop over 100 s at the reproduction's tolerance
//! (rtol = 1e-9, atol = 1e-12, samples every 0.01 s), from the comparison
//! estimate φ̂(t0) = 0.9φ: the protocol's ½φ escapes at t ≈ 1.7 s (see
//! docs/reproduction/report.md), so it does not time a full run.

use criterion::{Criterion, criterion_group, criterion_main};
use selfmotion::sim::InitialEstimate;
use selfmotion::sim::paper::{PaperOptions, paper_loop};
use selfmotion::sim::{Dopri5Options, simulate};
use std::hint::black_box;

fn closed_loop(c: &mut Criterion) {
    let options = PaperOptions {
        initial_estimate: InitialEstimate::Fraction(0.9),
        ..PaperOptions::default()
    };
    let integrator = Dopri5Options {
        rtol: 1e-9,
        atol: 1e-12,
        ..Default::default()
    };
    let mut group = c.benchmark_group("paper_closed_loop");
    group.sample_size(10);
    group.bench_function("100s_ks2", |b| {
        b.iter(|| {
            let (mut cl, y0) = paper_loop(&options).expect("paper loop");
            let rec = simulate(&mut cl, &y0, 0.0, 100.0, 0.01, integrator).expect("runs");
            assert!(rec.completed());
            black_box(rec.table.rows().len())
        })
    });
    group.finish();
}

criterion_group!(benches, closed_loop);
criterion_main!(benches);
