//! Spatial chain kinematics of the shipped 7-joint Franka Panda
//! (robots/panda.urdf): `x`, `J`, `J̇` and the
//! second rate of the tool-position task map (m = 3) one by one, and
//! `Redundancy::update` on its 3×7 Jacobian.
#![allow(non_snake_case, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_kinematics::{ChainTaskMap, Redundancy, TaskMap};
use selfmotion_model::chain::SerialChain;
use std::hint::black_box;

/// The shipped Panda.
fn panda() -> SerialChain {
    SerialChain::from_urdf_str(include_str!("../robots/panda.urdf"), "panda_tool").unwrap()
}

fn chain_kinematics(c: &mut Criterion) {
    let map = ChainTaskMap::new(&panda()).unwrap();
    let (n, m) = (map.dof(), map.task_dim());
    let mut ws = map.workspace();
    let theta = Col::from_fn(n, |i| 0.5 + 0.3 * i as f64);
    let dtheta = Col::from_fn(n, |i| 0.2 - 0.07 * i as f64);
    let w = Col::from_fn(n, |i| 0.1 * i as f64 - 0.3);
    let mut x = Col::zeros(m);
    let [mut J, mut Jdot, mut second] = [0; 3].map(|_| Mat::zeros(m, n));
    let mut group = c.benchmark_group("chain n=7 m=3");
    group.bench_function("x", |b| {
        b.iter(|| {
            map.position(&mut ws, black_box(theta.as_ref()), x.as_mut())
                .unwrap()
        })
    });
    group.bench_function("J", |b| {
        b.iter(|| {
            map.jacobian(&mut ws, black_box(theta.as_ref()), J.as_mut())
                .unwrap()
        })
    });
    group.bench_function("Jdot", |b| {
        b.iter(|| {
            map.jacobian_rate(
                &mut ws,
                black_box(theta.as_ref()),
                black_box(dtheta.as_ref()),
                Jdot.as_mut(),
            )
            .unwrap()
        })
    });
    group.bench_function("second rate", |b| {
        b.iter(|| {
            map.jacobian_second_rate(
                &mut ws,
                black_box(theta.as_ref()),
                black_box(dtheta.as_ref()),
                black_box(w.as_ref()),
                second.as_mut(),
            )
            .unwrap()
        })
    });
    let mut redundancy = Redundancy::new(n, m).unwrap();
    group.bench_function("Redundancy::update", |b| {
        b.iter(|| {
            redundancy
                .update(black_box(J.as_ref()), black_box(Jdot.as_ref()), 1e-3)
                .unwrap();
        })
    });
    group.finish();
}

criterion_group!(benches, chain_kinematics);
criterion_main!(benches);
