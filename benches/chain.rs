//! Spatial-chain dynamics of the shipped 7-joint Franka Panda
//! (robots/panda.urdf, p = 77): inverse dynamics, the full
//! regressor `Y`, `Y_M`, `Y_N`, `Y_Ṁ` and `M`.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_model::chain::SerialChain;
use selfmotion_model::{ChainDynamics, Dynamics, Friction};
use std::hint::black_box;

/// The shipped Panda.
fn panda() -> ChainDynamics {
    ChainDynamics::new(
        SerialChain::from_urdf_str(include_str!("../robots/panda.urdf"), "panda_tool").unwrap(),
        Friction::Viscous,
    )
    .unwrap()
}

fn bench_chain(c: &mut Criterion) {
    let model = panda();
    let (n, p) = (model.dof(), model.num_parameters());
    let mut ws = model.workspace();
    let th = Col::<f64>::from_fn(n, |i| 0.3 + 0.4 * i as f64);
    let dth = Col::<f64>::from_fn(n, |i| 0.5 - 0.2 * i as f64);
    let v = Col::<f64>::from_fn(n, |i| 1.0 - 0.3 * i as f64);
    let phi = model.parameters();
    let (th, dth, v, phi) = (th.as_ref(), dth.as_ref(), v.as_ref(), phi.as_ref());
    let mut y = Mat::<f64>::zeros(n, p);
    let mut m = Mat::<f64>::zeros(n, n);
    let mut tau = Col::<f64>::zeros(n);
    let mut thetas = common::Alternating::new(th);
    let mut g = c.benchmark_group("chain7");
    g.bench_function("inverse_dynamics", |b| {
        b.iter(|| {
            model.inverse_dynamics(
                &mut ws,
                black_box(thetas.next()),
                black_box(dth),
                black_box(v),
                phi,
                tau.as_mut(),
            )
        })
    });
    g.bench_function("regressor", |b| {
        b.iter(|| {
            model.regressor(
                &mut ws,
                black_box(thetas.next()),
                black_box(dth),
                black_box(v),
                y.as_mut(),
            )
        })
    });
    g.bench_function("inertia_regressor", |b| {
        b.iter(|| {
            model.inertia_regressor(&mut ws, black_box(thetas.next()), black_box(v), y.as_mut())
        })
    });
    g.bench_function("nonlinear_regressor", |b| {
        b.iter(|| {
            model.nonlinear_regressor(
                &mut ws,
                black_box(thetas.next()),
                black_box(dth),
                y.as_mut(),
            )
        })
    });
    g.bench_function("inertia_rate_regressor", |b| {
        b.iter(|| {
            model.inertia_rate_regressor(
                &mut ws,
                black_box(thetas.next()),
                black_box(dth),
                black_box(v),
                y.as_mut(),
            )
        })
    });
    g.bench_function("inertia", |b| {
        b.iter(|| {
            model.inertia(
                &mut ws,
                black_box(thetas.next()),
                black_box(phi),
                m.as_mut(),
            )
        })
    });
    g.bench_function("nonlinear", |b| {
        b.iter(|| {
            model.nonlinear(
                &mut ws,
                black_box(thetas.next()),
                black_box(dth),
                phi,
                tau.as_mut(),
            )
        })
    });
    g.bench_function("inertia_rate", |b| {
        b.iter(|| {
            model.inertia_rate(
                &mut ws,
                black_box(thetas.next()),
                black_box(dth),
                phi,
                m.as_mut(),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bench_chain);
criterion_main!(benches);
