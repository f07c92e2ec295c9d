//! One full `Controller::step` on the shipped Franka Emika Panda
//! (robots/panda.urdf, n = 7, p = 77, m = 3): estimator with least squares and
//! the projection, normalized joint-limit sub-task. Issue 6's target: 15 µs.
//! Its parts are in benches/chain.rs (dynamics and regressors) and
//! benches/chain_kinematics.rs (task map and `Redundancy`).
#![allow(missing_docs)]

mod common;
#[path = "common/state.rs"]
mod state;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_control::{Controller, EstimatorChoice, Gains, JointLimits, Reference};
use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings};
use selfmotion_kinematics::{ChainTaskMap, TaskMap};
use selfmotion_model::chain::SerialChain;
use selfmotion_model::{ChainDynamics, Dynamics, Friction};
use std::hint::black_box;

const URDF: &str = include_str!("../robots/panda.urdf");

fn panda(c: &mut Criterion) {
    let chain = SerialChain::from_urdf_str(URDF, "panda_tool").unwrap();
    let model = ChainDynamics::new(chain.clone(), Friction::Viscous).unwrap();
    let task = ChainTaskMap::new(&chain).unwrap();
    let (n, p, m) = (model.dof(), model.num_parameters(), task.task_dim());
    let limits = chain.limits().unwrap();
    let theta = Col::<f64>::from_fn(n, |i| 0.5 * (limits[i][0] + limits[i][1]) + 0.1);
    let dtheta = Col::<f64>::from_fn(n, |i| 0.3 - 0.08 * i as f64);
    let phi = model.parameters();
    let mut tws = task.workspace();
    let mut thetas = common::Alternating::new(theta.as_ref());
    let mut g = c.benchmark_group("panda n=7 p=77");
    // The admissible set at a quarter of the true parameters' H(φ) = 1/Σtr(B_k⁻¹).
    let certificate = model.inertia_certificate(0.1).unwrap();
    let h_true = AdmissibleSet::new(certificate.clone(), 1e-12, 1e-12)
        .unwrap()
        .evaluate(phi.as_ref())
        .unwrap()
        + 1e-12;
    let set = AdmissibleSet::new(certificate.clone(), 0.25 * h_true, 0.25 * h_true).unwrap();
    let estimator_set =
        AdmissibleSet::new(certificate.clone(), 0.25 * h_true, 0.25 * h_true).unwrap();
    let mut alone = AdmissibleSet::new(certificate, 0.25 * h_true, 0.25 * h_true).unwrap();
    let sub_task = JointLimits::normalized(
        &limits.iter().map(|l| l[0]).collect::<Vec<_>>(),
        &limits.iter().map(|l| l[1]).collect::<Vec<_>>(),
    )
    .unwrap();
    let mut ctl = Controller::new(
        model.clone(),
        task.clone(),
        sub_task,
        Gains::paper(),
        set,
        EstimatorChoice::default(),
    )
    .unwrap();
    let mut state = vec![0.0; ctl.layout().dim()];
    let phi_hat0 = &phi * faer::Scale(0.8);
    ctl.initial_state(
        theta.as_ref(),
        dtheta.as_ref(),
        phi_hat0.as_ref(),
        Mat::identity(p, p).as_ref(),
        &mut state,
    )
    .unwrap();
    let mut x = Col::<f64>::zeros(m);
    task.position(&mut tws, theta.as_ref(), x.as_mut()).unwrap();
    let dx_d = Col::<f64>::from_fn(m, |i| 0.05 * (i as f64 + 1.0));
    let ddx_d = Col::<f64>::from_fn(m, |i| -0.01 * i as f64);
    let mut dstate = vec![0.0; state.len()];
    let mut states = state::AlternatingState::new(&state, ctl.layout().information().start);
    g.bench_function("Controller::step (m = 3, joint limits)", |b| {
        b.iter(|| {
            let reference = Reference {
                position: black_box(x.as_ref()),
                velocity: dx_d.as_ref(),
                acceleration: ddx_d.as_ref(),
            };
            ctl.step(
                black_box(thetas.next()),
                dtheta.as_ref(),
                reference,
                states.next(),
                &mut dstate,
            )
            .unwrap()
        })
    });
    // Its largest part: the estimator's evaluation at the same state.
    let estimator_model = ctl.model().clone();
    let mut estimator = Estimator::new(n, p, EstimatorSettings::default(), estimator_set).unwrap();
    let mut mws = estimator_model.workspace();
    g.bench_function("part: Estimator::evaluate", |b| {
        b.iter(|| {
            estimator
                .evaluate(
                    &estimator_model,
                    &mut mws,
                    black_box(thetas.next()),
                    dtheta.as_ref(),
                    states.next(),
                )
                .unwrap()
        })
    });
    // The admissible set's constraint h and its gradient (7 blocks of 4×4).
    g.bench_function("part: AdmissibleSet::evaluate", |b| {
        b.iter(|| alone.evaluate(black_box(phi_hat0.as_ref())).unwrap())
    });
    g.finish();
}

criterion_group!(benches, panda);
criterion_main!(benches);
