//! `evaluate` and `write_derivative` allocate nothing after construction, in
//! every form of the gain (`Update`).

mod common;

use common::*;
use faer::{Col, ColRef, Mat};
use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings, Update};
use selfmotion_model::{Dynamics, PaperArm, PlanarArm, PlanarLink, Plane};

/// The update laws and gain forms, each of which must allocate nothing.
const UPDATES: [Update; 4] = [
    Update::LeastSquares,
    Update::LeastSquaresCovariance,
    Update::LeastSquaresSquareRoot,
    Update::Gradient,
];

/// Runs, for every law of [`UPDATES`], evaluations under the allocation
/// counter (more than one covariance check period, so that the covariance
/// form's periodic factorization runs inside); `sign` flips the torque
/// filter's offset (to steer the raw update). Returns whether the projection
/// acted.
fn assert_no_allocation<D: Dynamics>(
    model: &D,
    set: AdmissibleSet,
    phi_hat: Col<f64>,
    move_to: Option<Col<f64>>,
    sign: f64,
) -> bool {
    let mut active = false;
    for update in UPDATES {
        active |= assert_no_allocation_with(
            update,
            model,
            set.clone(),
            phi_hat.clone(),
            move_to.clone(),
            sign,
        );
    }
    active
}

/// [`assert_no_allocation`] for one law.
fn assert_no_allocation_with<D: Dynamics>(
    update: Update,
    model: &D,
    set: AdmissibleSet,
    phi_hat: Col<f64>,
    move_to: Option<Col<f64>>,
    sign: f64,
) -> bool {
    let (n, p) = (model.dof(), model.num_parameters());
    let mut est = Estimator::new(n, p, EstimatorSettings { alpha: 2.0, update }, set).unwrap();
    let mut ws = model.workspace();
    let theta = Col::from_fn(n, |i| 0.3 + 0.2 * i as f64);
    let dtheta = Col::from_fn(n, |i| 0.5 - 0.15 * i as f64);
    let tau = Col::from_fn(n, |i| 1.0 + i as f64);
    let mut state = vec![0.0; est.layout().dim()];
    est.initial_state(
        model,
        &mut ws,
        theta.as_ref(),
        dtheta.as_ref(),
        phi_hat.as_ref(),
        Mat::<f64>::identity(p, p).as_ref(),
        &mut state,
    )
    .unwrap();
    for i in est.layout().filter() {
        state[i] += ((i * 31 % 7) as f64 - 3.0) * 2.0;
    }
    for i in est.layout().filtered_torque() {
        state[i] += sign * 20.0 * (1.0 + i as f64);
    }
    if let Some(phi) = move_to {
        for i in 0..p {
            state[i] = phi[i];
        }
    }
    let mut dstate = vec![0.0; state.len()];
    let mut rhs = Mat::<f64>::zeros(n, 2);
    let info = allocation_counter::measure(|| {
        for _ in 0..=selfmotion_estimation::COVARIANCE_CHECK_PERIOD {
            est.evaluate(
                model,
                &mut ws,
                theta.as_ref(),
                ColRef::from(dtheta.as_ref()),
                &state,
            )
            .unwrap();
            est.write_derivative(tau.as_ref(), &state, &mut dstate)
                .unwrap();
            est.solve_inertia_in_place(rhs.as_mut()).unwrap();
        }
    });
    assert_eq!(info.count_total, 0, "{update:?}: allocations: {info:?}");
    est.projection_active()
}

#[test]
fn paper_arm_evaluation_allocates_nothing() {
    assert!(!assert_no_allocation(
        &PaperArm,
        paper_set(),
        phi_true(),
        None,
        1.0
    ));
    // Also with the projection acting (φ̂ on the boundary of S, update pointing out).
    let mut set = paper_set();
    let boundary = rescale_to(&mut set, &phi_true(), 0.0);
    let mut active = false;
    for sign in [1.0, -1.0] {
        active |= assert_no_allocation(
            &PaperArm,
            paper_set(),
            phi_true(),
            Some(boundary.clone()),
            sign,
        );
    }
    assert!(active, "the projection should act in this case");
}

#[test]
fn seven_link_arm_evaluation_allocates_nothing() {
    let links: Vec<PlanarLink> = (0..7)
        .map(|i| PlanarLink {
            length: 0.3 - 0.02 * i as f64,
            mass: 3.0 - 0.3 * i as f64,
            com: 0.12,
            inertia: 0.01,
            friction: 2.0,
        })
        .collect();
    let arm = PlanarArm::new(&links, Plane::Horizontal).unwrap();
    let set = AdmissibleSet::new(arm.inertia_certificate(), 1e-4, 1e-4).unwrap();
    assert_no_allocation(&arm, set, arm.parameters(), None, 1.0);
}
