//! One period of the deployment API (`SampledController::step`: the discrete
//! update of the controller's states over the period that ended, then one
//! controller evaluation at the new measurement) on the paper's arm (n = 3,
//! p = 9) and on the Panda (n = 7, p = 77), each from its scenario's initial
//! state, at 1 kHz, the measurement alternating between two nearby states as
//! a moving robot's does.
#![allow(missing_docs)]

mod common;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, ColRef};
use selfmotion_control::{Measurement, Reference, SampledController, SubTask};
use selfmotion_kinematics::TaskMap;
use selfmotion_model::Dynamics;
use selfmotion_sim::paper::{PaperOptions, paper_loop};
use selfmotion_sim::{ChainScenario, RobotSource, Trajectory};
use std::hint::black_box;

fn bench_period<D: Dynamics, T: TaskMap, S: SubTask, R: Trajectory>(
    c: &mut Criterion,
    name: &str,
    mut controller: SampledController<D, T, S>,
    trajectory: &R,
    theta: &[f64],
    dtheta: &[f64],
) {
    let m = trajectory.dim();
    let (mut x, mut dx, mut ddx) = (vec![0.0; m], vec![0.0; m], vec![0.0; m]);
    trajectory.evaluate(0.0, &mut x, &mut dx, &mut ddx);
    let mut thetas = common::Alternating::new(ColRef::from_slice(theta));
    let dtheta = Col::from_fn(dtheta.len(), |i| dtheta[i]);
    let applied = Col::from_fn(dtheta.nrows(), |i| 0.1 * (i as f64 + 1.0));
    let mut k = 0u64;
    c.bench_function(name, |b| {
        b.iter(|| {
            k += 1;
            let measurement = Measurement {
                t: k as f64 * 1e-3,
                theta: black_box(thetas.next()),
                dtheta: black_box(dtheta.as_ref()),
                applied_torque: Some(applied.as_ref()),
            };
            let reference = Reference {
                position: ColRef::from_slice(&x),
                velocity: ColRef::from_slice(&dx),
                acceleration: ColRef::from_slice(&ddx),
            };
            black_box(controller.step(measurement, reference).unwrap());
        })
    });
}

fn deployment(c: &mut Criterion) {
    let options = selfmotion_sim::Dopri5Options::default();
    let (closed_loop, y0) = paper_loop(&PaperOptions::default()).unwrap();
    let parts = closed_loop.into_sampled(0.0, &y0, options).unwrap();
    let n = 3;
    bench_period(
        c,
        "SampledController::step paper arm n=3 p=9",
        parts.controller,
        &parts.trajectory,
        &y0[..n],
        &y0[n..2 * n],
    );

    let urdf = RobotSource::Text(include_str!("../robots/panda.urdf").into());
    let (closed_loop, y0) = ChainScenario::panda(urdf, 2.0, 0.02)
        .unwrap()
        .build()
        .unwrap();
    let parts = closed_loop.into_sampled(0.0, &y0, options).unwrap();
    let n = 7;
    bench_period(
        c,
        "SampledController::step panda n=7 p=77",
        parts.controller,
        &parts.trajectory,
        &y0[..n],
        &y0[n..2 * n],
    );
}

criterion_group!(benches, deployment);
criterion_main!(benches);
