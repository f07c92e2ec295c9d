//! `Controller::step` allocates nothing after construction: the paper's arm
//! and a 7-link horizontal arm with tip pose (m = 3), estimator included.

mod controller_support;

use controller_support::{
    OwnedReference, col, paper_controller, paper_phi, planar, planar_controller, wide_limits,
};
use faer::Mat;
use selfmotion_control::{Controller, Gains, SubTask};
use selfmotion_kinematics::{PlanarTask, TaskMap};
use selfmotion_model::{Dynamics, Plane};

/// Initial state at θ0 with θ̇0, `φ̂0 = ½φ`, `Γ = I`, then repeated steps at
/// moving states, counting allocations of the steps only.
fn assert_step_allocation_free<D: Dynamics, T: TaskMap, S: SubTask>(
    mut ctl: Controller<D, T, S>,
    phi: &faer::Col<f64>,
    theta0: &[f64],
    reference: &OwnedReference,
) {
    let (n, p) = (ctl.dof(), ctl.num_parameters());
    let half = faer::Col::from_fn(p, |i| 0.5 * phi[i]);
    let dtheta = col(&vec![0.1; n]);
    let mut state = vec![0.0; ctl.layout().dim()];
    ctl.initial_state(
        col(theta0).as_ref(),
        dtheta.as_ref(),
        half.as_ref(),
        Mat::identity(p, p).as_ref(),
        &mut state,
    )
    .unwrap();
    let mut dstate = vec![0.0; state.len()];
    let thetas: Vec<_> = (0..4)
        .map(|k| {
            col(&theta0
                .iter()
                .map(|t| t + 0.01 * k as f64)
                .collect::<Vec<_>>())
        })
        .collect();
    let info = allocation_counter::measure(|| {
        for theta in &thetas {
            ctl.step(
                theta.as_ref(),
                dtheta.as_ref(),
                reference.as_ref(),
                &state,
                &mut dstate,
            )
            .unwrap();
        }
    });
    assert_eq!(info.count_total, 0, "step allocated: {info:?}");
    assert!(ctl.torque().norm_max() > 0.0 && dstate.iter().all(|v| v.is_finite()));
}

#[test]
fn paper_arm_step_does_not_allocate() {
    let reference = OwnedReference::new(&[0.3, 0.5], &[0.0, 0.05], &[-0.005, 0.0]);
    assert_step_allocation_free(
        paper_controller(Gains::paper()),
        &paper_phi(),
        &[0.6, 0.6, 3.3],
        &reference,
    );
}

#[test]
fn seven_link_pose_step_does_not_allocate() {
    let (arm, map) = planar(7, Plane::Horizontal, PlanarTask::PositionAndOrientation);
    let ctl = planar_controller(&arm, &map, wide_limits(7), Gains::paper());
    let reference = OwnedReference::new(&[0.5, 0.8, 4.0], &[0.01, 0.0, 0.1], &[0.0, 0.0, 0.0]);
    assert_step_allocation_free(ctl, &arm.parameters(), &[0.4; 7], &reference);
}
