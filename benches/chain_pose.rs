//! Spatial chain kinematics of the shipped 7-joint Franka Panda
//! (robots/panda.urdf) with the position-and-orientation task (m = 6):
//! `x`, `J`, `J̇` and the second rate of `ChainPoseMap` one by one.
#![allow(non_snake_case, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_kinematics::{ChainPoseMap, TaskMap};
use selfmotion_model::chain::SerialChain;
use std::hint::black_box;

fn chain_pose(c: &mut Criterion) {
    let chain =
        SerialChain::from_urdf_str(include_str!("../robots/panda.urdf"), "panda_tool").unwrap();
    let n = chain.dof();
    let theta = Col::from_fn(n, |i| 0.5 + 0.3 * i as f64);
    let dtheta = Col::from_fn(n, |i| 0.2 - 0.07 * i as f64);
    let w = Col::from_fn(n, |i| 0.1 * i as f64 - 0.3);
    // Reference: the tool orientation at θ0 = θ − 0.2 (‖r(θ)‖ away from the
    // series branch near 0 and from the singularity at π).
    let theta0 = Col::from_fn(n, |i| theta[i] - 0.2);
    let reference = ChainPoseMap::tool_orientation(&chain, theta0.as_ref()).unwrap();
    let map = ChainPoseMap::new(&chain, reference).unwrap();
    let m = map.task_dim();
    let mut ws = map.workspace();
    let mut x = Col::zeros(m);
    let [mut J, mut Jdot, mut second] = [0; 3].map(|_| Mat::zeros(m, n));
    let mut group = c.benchmark_group("chain pose n=7 m=6");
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
    group.finish();
}

criterion_group!(benches, chain_pose);
criterion_main!(benches);
