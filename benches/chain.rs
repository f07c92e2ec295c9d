//! Spatial-chain dynamics on a fixed 7-joint arm: inverse dynamics, the full
//! regressor `Y`, `Y_M`, `Y_N`, `Y_Ṁ` and `M`.

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_model::chain::{Joint, RigidBody, SerialChain};
use selfmotion_model::{ChainDynamics, Dynamics, Friction};
use std::hint::black_box;

/// A 7-joint arm with the joint layout of a KUKA LBR iiwa (offsets along z,
/// axes z, y, z, −y, z, y, z) and full, non-diagonal body inertias (made up).
fn seven_joint_arm() -> ChainDynamics {
    let offsets = [0.1575, 0.2025, 0.2045, 0.2155, 0.1845, 0.2155, 0.081];
    let axes = [
        [0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, -1.0, 0.0],
        [0.0, 0.0, 1.0],
        [0.0, 1.0, 0.0],
        [0.0, 0.0, 1.0],
    ];
    let (mut joints, mut bodies) = (Vec::new(), Vec::new());
    for i in 0..7 {
        let x = i as f64;
        let mut joint = Joint::revolute(
            format!("j{i}"),
            [0.0, 0.0, offsets[i]].into(),
            axes[i].into(),
        )
        .unwrap();
        joint.damping = 0.5;
        joints.push(joint);
        let k = (4.0 - 0.5 * x) / 4.0;
        let inertia = [
            [0.03, 0.001, 0.002],
            [0.001, 0.025, -0.002],
            [0.002, -0.002, 0.012],
        ]
        .map(|c| c.map(|v| v * k));
        let com = [0.01 * x, -0.02, 0.05];
        bodies.push(RigidBody::new(format!("b{i}"), 4.0 * k, com.into(), inertia.into()).unwrap());
    }
    let chain = SerialChain::new(joints, bodies, [0.0, 0.0, -9.81].into()).unwrap();
    ChainDynamics::new(chain, Friction::Viscous).unwrap()
}

fn bench_chain(c: &mut Criterion) {
    let model = seven_joint_arm();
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
    let mut g = c.benchmark_group("chain7");
    g.bench_function("inverse_dynamics", |b| {
        b.iter(|| {
            model.inverse_dynamics(
                &mut ws,
                black_box(th),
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
                black_box(th),
                black_box(dth),
                black_box(v),
                y.as_mut(),
            )
        })
    });
    g.bench_function("inertia_regressor", |b| {
        b.iter(|| model.inertia_regressor(&mut ws, black_box(th), black_box(v), y.as_mut()))
    });
    g.bench_function("nonlinear_regressor", |b| {
        b.iter(|| model.nonlinear_regressor(&mut ws, black_box(th), black_box(dth), y.as_mut()))
    });
    g.bench_function("inertia_rate_regressor", |b| {
        b.iter(|| {
            model.inertia_rate_regressor(
                &mut ws,
                black_box(th),
                black_box(dth),
                black_box(v),
                y.as_mut(),
            )
        })
    });
    g.bench_function("inertia", |b| {
        b.iter(|| model.inertia(&mut ws, black_box(th), black_box(phi), m.as_mut()))
    });
    g.bench_function("nonlinear", |b| {
        b.iter(|| model.nonlinear(&mut ws, black_box(th), black_box(dth), phi, tau.as_mut()))
    });
    g.bench_function("inertia_rate", |b| {
        b.iter(|| model.inertia_rate(&mut ws, black_box(th), black_box(dth), phi, m.as_mut()))
    });
    g.finish();
}

criterion_group!(benches, bench_chain);
criterion_main!(benches);
