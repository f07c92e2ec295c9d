//! The paper's closed loop over 100 s, sampled every 0.01 s, from the
//! comparison estimate φ̂(t0) = 0.9φ (the reproduction's `comparison_ks2`
//! run): at the reproduction's tolerance (rtol = 1e-9, atol = 1e-12) with
//! DOPRI5, and at rtol = 1e-10 (atol = 1e-13, the reproduction's 1e-3 rtol)
//! with DOPRI5 and with DOP853, for k_s = 2 and k_s = 0 (`integrators/*`;
//! the evaluation counts of each run are printed once before timing), and
//! the first of these with the least-squares gain in each of its three
//! forms (`gain_forms/*`: information (47), covariance (48), square root).

use criterion::{Criterion, criterion_group, criterion_main};
use selfmotion::estimation::Update;
use selfmotion::sim::InitialEstimate;
use selfmotion::sim::paper::{PaperLoop, PaperOptions, paper_loop};
use selfmotion::sim::{
    AdaptiveOptions, Dop853, Dopri5, Dopri5Options, Integrator, Recording, simulate, simulate_with,
};
use std::hint::black_box;

/// The loop from φ̂(t0) = 0.9φ with the sub-task gain `k_s`.
fn comparison_loop(k_s: f64) -> (PaperLoop, Vec<f64>) {
    comparison_loop_with(k_s, Update::LeastSquares)
}

/// [`comparison_loop`] with the update law `update`.
fn comparison_loop_with(k_s: f64, update: Update) -> (PaperLoop, Vec<f64>) {
    let mut options = PaperOptions {
        initial_estimate: InitialEstimate::Fraction(0.9),
        update,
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
            black_box(
                run_100s(Update::LeastSquares, integrator)
                    .table
                    .rows()
                    .len(),
            )
        })
    });
    group.finish();
    let mut group = c.benchmark_group("gain_forms");
    group.sample_size(10);
    for (name, update) in [
        ("information", Update::LeastSquares),
        ("covariance", Update::LeastSquaresCovariance),
        ("square_root", Update::LeastSquaresSquareRoot),
    ] {
        let stats = run_100s(update, integrator).stats;
        println!(
            "gain_forms/{name}_100s_ks2: {} evaluations, {} accepted and {} rejected steps",
            stats.rhs_evaluations, stats.accepted_steps, stats.rejected_steps
        );
        group.bench_function(format!("{name}_100s_ks2"), |b| {
            b.iter(|| black_box(run_100s(update, integrator).table.rows().len()))
        });
    }
    group.finish();
}

/// The k_s = 2 comparison run over 100 s with `update` and DOPRI5 at `integrator`.
fn run_100s(update: Update, integrator: Dopri5Options) -> Recording {
    let (mut cl, y0) = comparison_loop_with(2.0, update);
    let rec = simulate(&mut cl, &y0, 0.0, 100.0, 0.01, integrator).expect("runs");
    assert!(rec.completed(), "{update:?}: {:?}", rec.failure);
    rec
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
