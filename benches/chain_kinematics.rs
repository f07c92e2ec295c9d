//! Spatial chain kinematics of the shipped 7-joint Franka Panda
//! (robots/panda.urdf): `x`, `J`, `J̇` and the second rate of the tool-position
//! map (`ChainTaskMap`, m = 3) and of the position-and-orientation map
//! (`ChainPoseMap`, m = 6) one by one, and `Redundancy::update` on each `J`.
#![allow(non_snake_case, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_kinematics::{ChainPoseMap, ChainTaskMap, Redundancy, TaskMap};
use selfmotion_model::chain::SerialChain;
use std::hint::black_box;

fn panda() -> SerialChain {
    SerialChain::from_urdf_str(include_str!("../robots/panda.urdf"), "panda_tool").unwrap()
}

/// The configuration, rate and second direction every map is timed at.
fn state(n: usize) -> [Col<f64>; 3] {
    [
        Col::from_fn(n, |i| 0.5 + 0.3 * i as f64),
        Col::from_fn(n, |i| 0.2 - 0.07 * i as f64),
        Col::from_fn(n, |i| 0.1 * i as f64 - 0.3),
    ]
}

fn bench_map<T: TaskMap>(c: &mut Criterion, name: &str, map: &T) {
    let (n, m) = (map.dof(), map.task_dim());
    let mut ws = map.workspace();
    let [theta, dtheta, w] = state(n);
    let mut x = Col::zeros(m);
    let [mut J, mut Jdot, mut second] = [0; 3].map(|_| Mat::zeros(m, n));
    let mut group = c.benchmark_group(name);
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

fn chain_kinematics(c: &mut Criterion) {
    let chain = panda();
    bench_map(c, "chain n=7 m=3", &ChainTaskMap::new(&chain).unwrap());
    // Reference: the tool orientation at θ − 0.2, so that ‖r(θ)‖ is away from
    // the series branch near 0 and from the singularity at π.
    let [theta, _, _] = state(chain.dof());
    let theta0 = Col::from_fn(chain.dof(), |i| theta[i] - 0.2);
    let reference = ChainPoseMap::tool_orientation(&chain, theta0.as_ref()).unwrap();
    bench_map(
        c,
        "chain pose n=7 m=6",
        &ChainPoseMap::new(&chain, reference).unwrap(),
    );
}

criterion_group!(benches, chain_kinematics);
criterion_main!(benches);
