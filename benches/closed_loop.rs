//! The paper's closed loop over 100 s, sampled every 0.01 s, from the
//! comparison estimate φ̂(t0) = 0.9φ (the reproduction's `comparison_ks2`
//! run): at the reproduction's tolerance (rtol = 1e-9, atol = 1e-12) with
//! DOPRI5, and at rtol = 1e-10 (atol = 1e-13, the reproduction's 1e-3 rtol)
//! with DOPRI5 and with DOP853, for k_s = 2 and k_s = 0 (`integrators/*`;
//! the evaluation counts of each run are printed once before timing).

use criterion::{Criterion, criterion_group, criterion_main};
use selfmotion::sim::InitialEstimate;
use selfmotion::sim::paper::{PaperLoop, PaperOptions, paper_loop};
use selfmotion::sim::{
    AdaptiveOptions, Dop853, Dopri5, Dopri5Options, Integrator, Recording, simulate, simulate_with,
};
use std::hint::black_box;

/// The loop from φ̂(t0) = 0.9φ with the sub-task gain `k_s`.
fn comparison_loop(k_s: f64) -> (PaperLoop, Vec<f64>) {
    let mut options = PaperOptions {
        initial_estimate: InitialEstimate::Fraction(0.9),
        ..PaperOptions::default()
    };
    options.gains = options.gains.with_k_s(k_s).expect("gain");
    paper_loop(&options).expect("paper loop")
}

fn closed_loop(c: &mut Criterion) {
    let integrator = Dopri5Options {
        rtol: 1e-9,
        atol: 1e-12,
        ..Default::default()
    };
    let mut group = c.benchmark_group("paper_closed_loop");
    group.sample_size(10);
    group.bench_function("100s_ks2", |b| {
        b.iter(|| {
            let (mut cl, y0) = comparison_loop(2.0);
            let rec = simulate(&mut cl, &y0, 0.0, 100.0, 0.01, integrator).expect("runs");
            assert!(rec.completed());
            black_box(rec.table.rows().len())
        })
    });
    group.finish();
}

/// One 100 s run with `k_s` and `solver` (built anew for each run, as `simulate` does).
fn run<I: Integrator>(k_s: f64, make: impl Fn(usize) -> I) -> Recording {
    let (mut cl, y0) = comparison_loop(k_s);
    let mut solver = make(y0.len());
    let rec = simulate_with(&mut cl, &mut solver, &y0, 0.0, 100.0, 0.01).expect("runs");
    assert!(rec.completed());
    rec
}

fn integrators(c: &mut Criterion) {
    let options = AdaptiveOptions {
        rtol: 1e-10,
        atol: 1e-13,
        ..Default::default()
    };
    let dopri5 = |n| Dopri5::new(n, options).expect("options");
    let dop853 = |n| Dop853::new(n, options).expect("options");
    let mut group = c.benchmark_group("integrators");
    group.sample_size(10);
    for k_s in [2.0, 0.0] {
        for (name, stats) in [
            ("dopri5", run(k_s, dopri5).stats),
            ("dop853", run(k_s, dop853).stats),
        ] {
            println!(
                "integrators/{name}_ks{k_s}_100s_rtol1e-10: {} evaluations, {} accepted and {} rejected steps",
                stats.rhs_evaluations, stats.accepted_steps, stats.rejected_steps
            );
        }
        group.bench_function(format!("dopri5_ks{k_s}_100s_rtol1e-10"), |b| {
            b.iter(|| black_box(run(k_s, dopri5).table.rows().len()))
        });
        group.bench_function(format!("dop853_ks{k_s}_100s_rtol1e-10"), |b| {
            b.iter(|| black_box(run(k_s, dop853).table.rows().len()))
        });
    }
    group.finish();
}

criterion_group!(benches, closed_loop, integrators);
criterion_main!(benches);
