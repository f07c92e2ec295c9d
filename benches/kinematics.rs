//! Kinematics hot paths: the planar task map (`x`, `J`, `J̇`) and
//! `Redundancy::update` (J⁺, d/dt J⁺, I − J⁺J, J_φ, d/dt(J⁺J)) for the paper
//! arm (n = 3, m = 2) and a 7-link arm with tip pose (m = 3).
#![allow(non_snake_case, missing_docs)]

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_kinematics::{PlanarTask, PlanarTaskMap, Redundancy, TaskMap};
use std::hint::black_box;

fn bench_arm(c: &mut Criterion, name: &str, lengths: &[f64], task: PlanarTask) {
    let map = PlanarTaskMap::new(lengths, task).unwrap();
    let (n, m) = (map.dof(), map.task_dim());
    let mut ws = map.workspace();
    let theta = Col::from_fn(n, |i| 0.5 + 0.3 * i as f64);
    let dtheta = Col::from_fn(n, |i| 0.2 - 0.07 * i as f64);
    let mut x = Col::zeros(m);
    let mut J = Mat::zeros(m, n);
    let mut Jdot = Mat::zeros(m, n);
    let mut thetas = common::Alternating::new(theta.as_ref());
    let mut group = c.benchmark_group(name);
    group.bench_function("task map x, J, Jdot", |b| {
        b.iter(|| {
            let theta = black_box(thetas.next());
            map.position(&mut ws, theta, x.as_mut()).unwrap();
            map.jacobian(&mut ws, theta, J.as_mut()).unwrap();
            map.jacobian_rate(&mut ws, theta, black_box(dtheta.as_ref()), Jdot.as_mut())
                .unwrap();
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

fn kinematics(c: &mut Criterion) {
    bench_arm(
        c,
        "paper arm n=3 m=2",
        &[0.40, 0.36, 0.32],
        PlanarTask::Position,
    );
    bench_arm(
        c,
        "7-link n=7 m=3",
        &[0.3, 0.28, 0.26, 0.24, 0.2, 0.16, 0.1],
        PlanarTask::PositionAndOrientation,
    );
}

criterion_group!(benches, kinematics);
criterion_main!(benches);
