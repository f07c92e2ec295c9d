//! One full `Controller::step` on the shipped Franka Emika Panda
//! (robots/panda.urdf, n = 7, p = 77, m = 3): estimator with least squares and
//! the projection, normalized joint-limit sub-task. Issue 6's target: 15 µs.
//! Its parts are in benches/chain.rs (dynamics and regressors) and
//! benches/chain_kinematics.rs (task map and `Redundancy`).
#![allow(missing_docs)]

#[path = "common/chain_step.rs"]
mod chain_step;
mod common;
#[path = "common/state.rs"]
mod state;

use chain_step::{ChainStep, INITIAL_FRACTION, admissible_set};
use criterion::{Criterion, criterion_group, criterion_main};
use faer::Col;
use selfmotion_estimation::{Estimator, EstimatorSettings, Update};
use selfmotion_model::Dynamics;
use selfmotion_model::chain::SerialChain;
use std::hint::black_box;

const URDF: &str = include_str!("../robots/panda.urdf");

fn panda(c: &mut Criterion) {
    let chain = SerialChain::from_urdf_str(URDF, "panda_tool").unwrap();
    let limits = chain.limits().unwrap();
    let n = limits.len();
    let theta = Col::<f64>::from_fn(n, |i| 0.5 * (limits[i][0] + limits[i][1]) + 0.1);
    let dtheta = Col::<f64>::from_fn(n, |i| 0.3 - 0.08 * i as f64);
    let mut g = c.benchmark_group("panda n=7 p=77");
    // The least-squares gain in its three forms (information (47),
    // covariance (48), square root), the state's gain nudged every call so
    // that no factor is reused.
    for (form, update) in [
        ("covariance", Update::LeastSquaresCovariance),
        ("square root", Update::LeastSquaresSquareRoot),
    ] {
        let mut step = ChainStep::new(&chain, theta.as_ref(), dtheta.as_ref(), update, 1.0);
        g.bench_function(
            format!("Controller::step (m = 3, joint limits, {form})"),
            |b| b.iter(|| step.step()),
        );
    }
    let mut step = ChainStep::new(
        &chain,
        theta.as_ref(),
        dtheta.as_ref(),
        Update::LeastSquares,
        1.0,
    );
    g.bench_function("Controller::step (m = 3, joint limits)", |b| {
        b.iter(|| step.step())
    });
    // Its largest part: the estimator's evaluation at the same state.
    let model = step.controller().model().clone();
    let p = model.num_parameters();
    let mut estimator =
        Estimator::new(n, p, EstimatorSettings::default(), admissible_set(&model)).unwrap();
    let mut mws = model.workspace();
    g.bench_function("part: Estimator::evaluate", |b| {
        b.iter(|| {
            let (theta, dtheta, state) = step.inputs();
            estimator
                .evaluate(&model, &mut mws, black_box(theta), dtheta, state)
                .unwrap()
        })
    });
    // The admissible set's constraint h and its gradient (7 blocks of 4×4).
    let mut alone = admissible_set(&model);
    let phi_hat0 = model.parameters() * faer::Scale(INITIAL_FRACTION);
    g.bench_function("part: AdmissibleSet::evaluate", |b| {
        b.iter(|| alone.evaluate(black_box(phi_hat0.as_ref())).unwrap())
    });
    g.finish();
}

criterion_group!(benches, panda);
criterion_main!(benches);
