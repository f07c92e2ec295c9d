//! Model-layer hot paths: the three regressors and M, for the paper's arm and
//! a 7-link vertical planar arm.

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_model::{Dynamics, PaperArm, PlanarArm, PlanarLink, Plane};
use std::hint::black_box;

fn bench_model<D: Dynamics>(c: &mut Criterion, name: &str, model: &D, phi: &Col<f64>) {
    let (n, p) = (model.dof(), model.num_parameters());
    let mut ws = model.workspace();
    let th = Col::<f64>::from_fn(n, |i| 0.3 + 0.4 * i as f64);
    let dth = Col::<f64>::from_fn(n, |i| 0.5 - 0.2 * i as f64);
    let v = Col::<f64>::from_fn(n, |i| 1.0 - 0.3 * i as f64);
    let mut y = Mat::<f64>::zeros(n, p);
    let mut m = Mat::<f64>::zeros(n, n);
    let mut thetas = common::Alternating::new(th.as_ref());
    let mut g = c.benchmark_group(name);
    g.bench_function("inertia_regressor", |b| {
        b.iter(|| {
            model.inertia_regressor(
                &mut ws,
                black_box(thetas.next()),
                black_box(v.as_ref()),
                y.as_mut(),
            )
        })
    });
    g.bench_function("nonlinear_regressor", |b| {
        b.iter(|| {
            model.nonlinear_regressor(
                &mut ws,
                black_box(thetas.next()),
                black_box(dth.as_ref()),
                y.as_mut(),
            )
        })
    });
    g.bench_function("inertia_rate_regressor", |b| {
        b.iter(|| {
            model.inertia_rate_regressor(
                &mut ws,
                black_box(thetas.next()),
                black_box(dth.as_ref()),
                black_box(v.as_ref()),
                y.as_mut(),
            )
        })
    });
    g.bench_function("inertia", |b| {
        b.iter(|| {
            model.inertia(
                &mut ws,
                black_box(thetas.next()),
                black_box(phi.as_ref()),
                m.as_mut(),
            )
        })
    });
    g.finish();
}

fn model(c: &mut Criterion) {
    bench_model(c, "paper_arm", &PaperArm, &PaperArm::printed_parameters());
    let links: Vec<PlanarLink> = (0..7)
        .map(|i| PlanarLink {
            length: 0.4 - 0.03 * i as f64,
            mass: 3.0 - 0.3 * i as f64,
            com: 0.15,
            inertia: 0.02,
            friction: 2.0,
        })
        .collect();
    let arm = PlanarArm::new(&links, Plane::Vertical { gravity: 9.81 }).expect("physical links");
    bench_model(c, "planar_arm_7_vertical", &arm, &arm.parameters());
}

criterion_group!(benches, model);
criterion_main!(benches);
