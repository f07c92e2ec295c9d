//! Spatial chain kinematics for a 7-joint arm (the KUKA LBR iiwa 14's joint
//! offsets along z with axes z, y, z, −y, z, y, z): `x`, `J`, `J̇` and the
//! second rate of the tool-position task map (m = 3) one by one, and
//! `Redundancy::update` on its 3×7 Jacobian.
#![allow(non_snake_case, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_kinematics::{ChainTaskMap, Redundancy, TaskMap};
use selfmotion_model::chain::{Joint, RigidBody, SerialChain};
use std::hint::black_box;

fn seven_joint_arm() -> SerialChain {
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
    let joints = (0..7)
        .map(|i| {
            Joint::revolute(
                format!("joint{i}"),
                [0.0, 0.0, offsets[i]].into(),
                axes[i].into(),
            )
            .unwrap()
        })
        .collect();
    let bodies = (0..7)
        .map(|i| {
            RigidBody::new(
                format!("link{i}"),
                1.0,
                [0.0; 3].into(),
                [[0.0; 3]; 3].into(),
            )
            .unwrap()
        })
        .collect();
    SerialChain::new(joints, bodies, [0.0, 0.0, -9.81].into())
        .unwrap()
        .with_tool("flange", [0.0, 0.0, 0.045].into())
        .unwrap()
}

fn chain_kinematics(c: &mut Criterion) {
    let map = ChainTaskMap::new(&seven_joint_arm()).unwrap();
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
