//! The evaluation paths allocate nothing after construction: the task map's
//! four evaluations and `Redundancy::update`, on the paper arm (n = 3, m = 2)
//! and a 7-link arm with m = 3, including an update refused as singular.
#![allow(non_snake_case)]

use faer::{Col, Mat};
use selfmotion_kinematics::{PlanarTask, PlanarTaskMap, Redundancy, TaskMap};

fn assert_allocation_free(lengths: &[f64], task: PlanarTask) {
    let map = PlanarTaskMap::new(lengths, task).unwrap();
    let (n, m) = (map.dof(), map.task_dim());
    let mut ws = map.workspace();
    let theta = Col::from_fn(n, |i| 0.3 + 0.25 * i as f64);
    let dtheta = Col::from_fn(n, |i| 0.1 - 0.05 * i as f64);
    let stretched = Col::<f64>::zeros(n);
    let mut x = Col::zeros(m);
    let mut J = Mat::zeros(m, n);
    let mut Jdot = Mat::zeros(m, n);
    let mut second = Mat::zeros(m, n);
    let mut J_singular = Mat::zeros(m, n);
    let mut r = Redundancy::new(n, m).unwrap();
    let mut results = Vec::with_capacity(7);
    let info = allocation_counter::measure(|| {
        results.push(map.position(&mut ws, theta.as_ref(), x.as_mut()));
        results.push(map.jacobian(&mut ws, theta.as_ref(), J.as_mut()));
        results.push(map.jacobian_rate(&mut ws, theta.as_ref(), dtheta.as_ref(), Jdot.as_mut()));
        results.push(map.jacobian_second_rate(
            &mut ws,
            theta.as_ref(),
            dtheta.as_ref(),
            theta.as_ref(),
            second.as_mut(),
        ));
        results.push(r.update(J.as_ref(), Jdot.as_ref(), 1e-3));
        results.push(map.jacobian(&mut ws, stretched.as_ref(), J_singular.as_mut()));
        results.push(r.update(J_singular.as_ref(), Jdot.as_ref(), 1e-3));
    });
    assert_eq!(
        info.count_total, 0,
        "{lengths:?}: {} allocations",
        info.count_total
    );
    assert!(results[..6].iter().all(Result::is_ok), "{results:?}");
    assert!(results[6].is_err(), "the stretched arm must be refused");
    assert!(r.pseudo_inverse()[(0, 0)].is_finite());
}

#[test]
fn paper_arm_evaluations_do_not_allocate() {
    assert_allocation_free(&[0.40, 0.36, 0.32], PlanarTask::Position);
}

#[test]
fn seven_link_pose_evaluations_do_not_allocate() {
    assert_allocation_free(
        &[0.3, 0.28, 0.26, 0.24, 0.2, 0.16, 0.1],
        PlanarTask::PositionAndOrientation,
    );
}
