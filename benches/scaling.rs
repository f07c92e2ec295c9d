//! How cost grows with the number of joints (issue 16): over the DH chains
//! of benches/common/dh_family.rs (n = 3, 5, 7, 10, 14 revolute joints,
//! p = 11n), recursive Newton–Euler inverse dynamics, the full regressor `Y`,
//! `M` (composite rigid bodies), the tool position's `J` and `J̇`, and, from
//! n = 5 (the controller needs n > m), one `Controller::step` (m = 3, joint
//! limits, as benches/panda.rs) with each estimator form: least squares from `Γ(t0) = 0.02 I` (a new `R`, so a new
//! factorization, at every step) and the gradient law (its factor reused).
//! Criterion ids `scaling/<what>/<n>`; `cargo xtask scaling` fits the
//! exponents and draws the curves.
#![allow(missing_docs)]

mod common;
#[path = "common/state.rs"]
mod state;
// Its `controller` and `inputs` are for benches/panda.rs's parts.
#[allow(dead_code)]
#[path = "common/chain_step.rs"]
mod chain_step;
#[path = "common/dh_family.rs"]
mod dh_family;

use chain_step::ChainStep;
use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_estimation::Update;
use selfmotion_kinematics::{ChainTaskMap, TaskMap};
use selfmotion_model::{ChainDynamics, Dynamics, Friction};
use std::hint::black_box;
use std::time::Duration;

/// `Γ(t0) = GAMMA0 · I`, as the Panda demo starts (scenarios/panda_circle.toml).
const GAMMA0: f64 = 0.02;

fn scaling(c: &mut Criterion) {
    let mut g = c.benchmark_group("scaling");
    // 35 benchmarks: short runs, the family in a few minutes.
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500));
    for n in dh_family::SIZES {
        let chain = dh_family::chain(n);
        let model = ChainDynamics::new(chain.clone(), Friction::Viscous).unwrap();
        let task = ChainTaskMap::new(&chain).unwrap();
        let [theta, dtheta, ddtheta] = dh_family::state(n);
        let (dth, ddth) = (dtheta.as_ref(), ddtheta.as_ref());
        let phi = model.parameters();
        let mut ws = model.workspace();
        let mut tws = task.workspace();
        let mut thetas = common::Alternating::new(theta.as_ref());
        let mut tau = Col::<f64>::zeros(n);
        let mut y = Mat::<f64>::zeros(n, model.num_parameters());
        let mut m = Mat::<f64>::zeros(n, n);
        let mut j = Mat::<f64>::zeros(task.task_dim(), n);
        g.bench_function(BenchmarkId::new("rnea", n), |b| {
            b.iter(|| {
                model.inverse_dynamics(
                    &mut ws,
                    black_box(thetas.next()),
                    black_box(dth),
                    black_box(ddth),
                    phi.as_ref(),
                    tau.as_mut(),
                )
            })
        });
        g.bench_function(BenchmarkId::new("regressor", n), |b| {
            b.iter(|| {
                model.regressor(
                    &mut ws,
                    black_box(thetas.next()),
                    black_box(dth),
                    black_box(ddth),
                    y.as_mut(),
                )
            })
        });
        g.bench_function(BenchmarkId::new("inertia", n), |b| {
            b.iter(|| model.inertia(&mut ws, black_box(thetas.next()), phi.as_ref(), m.as_mut()))
        });
        g.bench_function(BenchmarkId::new("jacobian", n), |b| {
            b.iter(|| task.jacobian(&mut tws, black_box(thetas.next()), j.as_mut()))
        });
        g.bench_function(BenchmarkId::new("jacobian_rate", n), |b| {
            b.iter(|| {
                task.jacobian_rate(
                    &mut tws,
                    black_box(thetas.next()),
                    black_box(dth),
                    j.as_mut(),
                )
            })
        });
        // The controller needs a redundant arm: n > m = 3.
        if n <= task.task_dim() {
            continue;
        }
        for (name, update) in [
            ("step_least_squares", Update::LeastSquares),
            ("step_covariance", Update::LeastSquaresCovariance),
            ("step_square_root", Update::LeastSquaresSquareRoot),
            ("step_gradient", Update::Gradient),
        ] {
            let mut step = ChainStep::new(&chain, theta.as_ref(), dth, update, GAMMA0);
            g.bench_function(BenchmarkId::new(name, n), |b| b.iter(|| step.step()));
        }
    }
    g.finish();
}

criterion_group!(benches, scaling);
criterion_main!(benches);
