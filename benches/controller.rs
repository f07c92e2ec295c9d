//! One full `Controller::step` (kinematics, estimator, task- and null-space
//! laws, sub-task, λ_min(M̂) diagnostic) for the paper's arm (n = 3, m = 2,
//! joint limits) and a 7-link horizontal arm with tip pose (m = 3, joint limits),
//! and, to see which part dominates, the estimator's evaluation alone and
//! the `λ_min(M̂)` diagnostic alone.
#![allow(missing_docs)]

mod common;
#[path = "common/state.rs"]
mod state;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_control::{Controller, EstimatorChoice, Gains, JointLimits, Reference, SubTask};
use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings};
use selfmotion_kinematics::{PlanarTask, PlanarTaskMap, TaskMap};
use selfmotion_linalg::smallest_eigenvalue::SmallestEigenvalue;
use selfmotion_model::{Dynamics, InertiaCertificate, PaperArm, PlanarArm, PlanarLink, Plane};
use std::hint::black_box;

fn bench_step<D: Dynamics, T: TaskMap, S: SubTask>(
    c: &mut Criterion,
    name: &str,
    (model, task, sub_task): (D, T, S),
    certificate: InertiaCertificate,
    phi: &Col<f64>,
    theta: &[f64],
    x_d: &[f64],
) {
    let (n, m, p) = (model.dof(), task.task_dim(), model.num_parameters());
    let set = AdmissibleSet::new(certificate.clone(), 1e-3, 1e-3).unwrap();
    let mut ctl = Controller::new(
        model,
        task,
        sub_task,
        Gains::paper(),
        set,
        EstimatorChoice::default(),
    )
    .unwrap();
    let theta = Col::from_fn(n, |i| theta[i]);
    let dtheta = Col::from_fn(n, |i| 0.2 - 0.05 * i as f64);
    let phi_hat0 = Col::from_fn(p, |i| 0.5 * phi[i]);
    let mut state = vec![0.0; ctl.layout().dim()];
    ctl.initial_state(
        theta.as_ref(),
        dtheta.as_ref(),
        phi_hat0.as_ref(),
        Mat::identity(p, p).as_ref(),
        &mut state,
    )
    .unwrap();
    let x_d = Col::from_fn(m, |i| x_d[i]);
    let dx_d = Col::from_fn(m, |i| 0.05 * (i as f64 + 1.0));
    let ddx_d = Col::from_fn(m, |i| -0.005 * i as f64);
    let mut dstate = vec![0.0; state.len()];
    let mut thetas = common::Alternating::new(theta.as_ref());
    let mut states = state::AlternatingState::new(&state, ctl.layout().gain().start);
    let mut group = c.benchmark_group(name);
    group.bench_function("Controller::step", |b| {
        b.iter(|| {
            let reference = Reference {
                position: black_box(x_d.as_ref()),
                velocity: dx_d.as_ref(),
                acceleration: ddx_d.as_ref(),
            };
            ctl.step(
                black_box(thetas.next()),
                black_box(dtheta.as_ref()),
                reference,
                black_box(states.next()),
                &mut dstate,
            )
            .unwrap();
        })
    });

    let set = AdmissibleSet::new(certificate, 1e-3, 1e-3).unwrap();
    let mut estimator = Estimator::new(n, p, EstimatorSettings::default(), set).unwrap();
    let model = ctl.model();
    let mut ws = model.workspace();
    group.bench_function("part: Estimator::evaluate", |b| {
        b.iter(|| {
            estimator
                .evaluate(
                    model,
                    &mut ws,
                    black_box(thetas.next()),
                    black_box(dtheta.as_ref()),
                    black_box(states.next()),
                )
                .unwrap();
        })
    });

    let m_hat = ctl.estimator().estimated_inertia().to_owned();
    let mut eigen = SmallestEigenvalue::new(n);
    group.bench_function("part: smallest eigenvalue of M_hat", |b| {
        b.iter(|| eigen.compute(black_box(m_hat.as_ref())).unwrap())
    });
    group.finish();
}

fn controller(c: &mut Criterion) {
    let task = PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position).unwrap();
    let limits = JointLimits::new(&[0.5, 0.5, 0.1], &[2.0, 2.0, 6.0]).unwrap();
    bench_step(
        c,
        "controller paper arm n=3 m=2",
        (PaperArm, task, limits),
        PaperArm.inertia_certificate(),
        &PaperArm::parameters_from_links(&PaperArm::links()),
        &[0.6, 0.6, 3.3],
        &[0.3, 0.5],
    );

    let links: Vec<_> = (0..7)
        .map(|i| {
            let length = 0.3 - 0.025 * i as f64;
            PlanarLink {
                length,
                mass: 3.0 - 0.3 * i as f64,
                com: 0.45 * length,
                inertia: 0.01,
                friction: 2.0,
            }
        })
        .collect();
    let arm = PlanarArm::new(&links, Plane::Horizontal).unwrap();
    let task = PlanarTaskMap::from_arm(&arm, PlanarTask::PositionAndOrientation).unwrap();
    let limits = JointLimits::new(&[0.1; 7], &[3.0; 7]).unwrap();
    let (certificate, phi) = (arm.inertia_certificate(), arm.parameters());
    bench_step(
        c,
        "controller 7-link n=7 m=3",
        (arm, task, limits),
        certificate,
        &phi,
        &[0.4; 7],
        &[0.5, 0.8, 3.0],
    );
}

criterion_group!(benches, controller);
criterion_main!(benches);
