//! Estimation-layer hot path: one `Estimator::evaluate` + `write_derivative`
//! (eqs. 31–34, 46–47 with the projection) for the paper's arm (p = 9) and a
//! 7-link horizontal planar arm (p = 20).

use criterion::{Criterion, criterion_group, criterion_main};
use faer::{Col, Mat};
use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings};
use selfmotion_model::{Dynamics, InertiaCertificate, PaperArm, PlanarArm, PlanarLink, Plane};
use std::hint::black_box;

fn bench_estimator<D: Dynamics>(
    c: &mut Criterion,
    name: &str,
    model: &D,
    phi: &Col<f64>,
    certificate: InertiaCertificate,
) {
    let (n, p) = (model.dof(), model.num_parameters());
    let set = AdmissibleSet::new(certificate, 1e-4, 1e-4).expect("valid set");
    let mut est = Estimator::new(n, p, EstimatorSettings::default(), set).expect("valid estimator");
    let mut ws = model.workspace();
    let th = Col::<f64>::from_fn(n, |i| 0.3 + 0.4 * i as f64);
    let dth = Col::<f64>::from_fn(n, |i| 0.5 - 0.2 * i as f64);
    let phi_hat = Col::<f64>::from_fn(p, |i| 0.9 * phi[i]);
    let gamma = Mat::<f64>::identity(p, p);
    let mut state = vec![0.0; est.layout().dim()];
    est.initial_state(
        model,
        &mut ws,
        th.as_ref(),
        dth.as_ref(),
        phi_hat.as_ref(),
        gamma.as_ref(),
        &mut state,
    )
    .expect("initial state");
    let tau_f = est.layout().filtered_torque();
    for (k, slot) in state[tau_f].iter_mut().enumerate() {
        *slot = 0.1 * (k as f64 + 1.0);
    }
    let tau = Col::<f64>::from_fn(n, |i| 0.2 * i as f64);
    let mut dstate = vec![0.0; state.len()];
    c.bench_function(&format!("{name}/evaluate+write_derivative"), |b| {
        b.iter(|| {
            est.evaluate(
                model,
                &mut ws,
                black_box(th.as_ref()),
                black_box(dth.as_ref()),
                black_box(&state),
            )
            .expect("evaluates");
            est.write_derivative(tau.as_ref(), &state, &mut dstate)
                .expect("writes");
        })
    });
}

fn estimation(c: &mut Criterion) {
    let paper = PaperArm;
    let phi = PaperArm::parameters_from_links(&PaperArm::links());
    bench_estimator(c, "paper_arm", &paper, &phi, paper.inertia_certificate());
    let links: Vec<PlanarLink> = (0..7)
        .map(|i| PlanarLink {
            length: 0.3 - 0.02 * i as f64,
            mass: 3.0 - 0.3 * i as f64,
            com: 0.15 - 0.01 * i as f64,
            inertia: 0.02,
            friction: 2.0,
        })
        .collect();
    let arm = PlanarArm::new(&links, Plane::Horizontal).expect("physical arm");
    let phi = arm.parameters();
    let certificate = arm.inertia_certificate();
    bench_estimator(c, "planar_7_link", &arm, &phi, certificate);
}

criterion_group!(benches, estimation);
criterion_main!(benches);
