//! Misuse of the spatial chain task map is refused with an error, never a
//! panic: too few joints (`n ≤ 3`), wrong sizes, non-finite entries, a
//! workspace of another map; and the four evaluations allocate nothing.
#![allow(non_snake_case)]

mod chain_fixtures;

use chain_fixtures::body;
use faer::{Col, Mat};
use nalgebra::{Isometry3, Vector3};
use selfmotion_kinematics::{ChainTaskMap, KinematicsError, Redundancy, TaskMap};
use selfmotion_model::ModelError;
use selfmotion_model::chain::{Joint, SerialChain};

/// An n-joint arm with alternating z / y axes and one prismatic joint (the
/// third), links of 0.2–0.4 m, the tool 0.1 m out along z.
fn arm(n: usize) -> SerialChain {
    let joints = (0..n)
        .map(|i| {
            let origin = Isometry3::translation(0.0, 0.02 * i as f64, 0.4 - 0.03 * i as f64);
            let axis = if i % 2 == 0 {
                Vector3::z()
            } else {
                Vector3::y()
            };
            if i == 2 {
                Joint::prismatic(format!("joint{i}"), origin, Vector3::x()).unwrap()
            } else {
                Joint::revolute(format!("joint{i}"), origin, axis).unwrap()
            }
        })
        .collect();
    let bodies = (0..n).map(body).collect();
    SerialChain::new(joints, bodies, Vector3::new(0.0, 0.0, -9.81))
        .unwrap()
        .with_tool("flange", Isometry3::translation(0.0, 0.0, 0.1))
        .unwrap()
}

/// Issue 12: a chain of three or fewer joints has a task map (for
/// `inspect`); only the redundancy resolution the controller builds refuses
/// it.
#[test]
fn issue_12_non_redundant_chains_have_a_task_map_but_no_redundancy() {
    for n in 1..=3 {
        let map = ChainTaskMap::new(&arm(n)).unwrap();
        assert_eq!(map.task_dim(), 3);
        assert_eq!(
            Redundancy::new(n, map.task_dim()).err(),
            Some(KinematicsError::NotRedundant { n, m: 3 })
        );
    }
    assert!(ChainTaskMap::new(&arm(4)).is_ok());
}

fn is_dimension(r: Result<(), KinematicsError>, name: &str) -> bool {
    matches!(r, Err(KinematicsError::Argument(ModelError::Dimension { what, .. })) if what == name)
}

fn is_non_finite(r: Result<(), KinematicsError>, name: &str, at: usize) -> bool {
    matches!(r, Err(KinematicsError::Argument(ModelError::NonFinite { what, index, .. })) if what == name && index == at)
}

#[test]
fn wrong_sizes_are_refused() {
    let map = ChainTaskMap::new(&arm(5)).unwrap();
    let mut ws = map.workspace();
    let (good, short) = (Col::<f64>::zeros(5), Col::<f64>::zeros(4));
    let (mut x, mut x_bad) = (Col::zeros(3), Col::zeros(2));
    let (mut J, mut J_bad) = (Mat::zeros(3, 5), Mat::zeros(3, 4));
    assert!(is_dimension(
        map.position(&mut ws, short.as_ref(), x.as_mut()),
        "theta"
    ));
    assert!(is_dimension(
        map.position(&mut ws, good.as_ref(), x_bad.as_mut()),
        "x output"
    ));
    assert!(is_dimension(
        map.jacobian(&mut ws, good.as_ref(), J_bad.as_mut()),
        "J output"
    ));
    assert!(is_dimension(
        map.jacobian_rate(&mut ws, good.as_ref(), short.as_ref(), J.as_mut()),
        "dtheta"
    ));
    assert!(is_dimension(
        map.jacobian_rate(&mut ws, good.as_ref(), good.as_ref(), J_bad.as_mut()),
        "Jdot output"
    ));
    for (u, w, name) in [(&short, &good, "u"), (&good, &short, "w")] {
        assert!(is_dimension(
            map.jacobian_second_rate(&mut ws, good.as_ref(), u.as_ref(), w.as_ref(), J.as_mut()),
            name
        ));
    }
    assert!(is_dimension(
        map.jacobian_second_rate(
            &mut ws,
            good.as_ref(),
            good.as_ref(),
            good.as_ref(),
            J_bad.as_mut()
        ),
        "second-rate output"
    ));
    let mut other_ws = ChainTaskMap::new(&arm(6)).unwrap().workspace();
    assert!(is_dimension(
        map.position(&mut other_ws, good.as_ref(), x.as_mut()),
        "workspace"
    ));
}

#[test]
fn non_finite_entries_are_refused() {
    let map = ChainTaskMap::new(&arm(5)).unwrap();
    let mut ws = map.workspace();
    let good = Col::<f64>::zeros(5);
    let nan = Col::from_fn(5, |i| if i == 3 { f64::NAN } else { 0.0 });
    let (mut x, mut J) = (Col::zeros(3), Mat::zeros(3, 5));
    assert!(is_non_finite(
        map.position(&mut ws, nan.as_ref(), x.as_mut()),
        "theta",
        3
    ));
    assert!(is_non_finite(
        map.jacobian(&mut ws, nan.as_ref(), J.as_mut()),
        "theta",
        3
    ));
    assert!(is_non_finite(
        map.jacobian_rate(&mut ws, good.as_ref(), nan.as_ref(), J.as_mut()),
        "dtheta",
        3
    ));
    for (u, w, name) in [(&nan, &good, "u"), (&good, &nan, "w")] {
        assert!(is_non_finite(
            map.jacobian_second_rate(&mut ws, good.as_ref(), u.as_ref(), w.as_ref(), J.as_mut()),
            name,
            3
        ));
    }
}

#[test]
fn seven_joint_evaluations_do_not_allocate() {
    let map = ChainTaskMap::new(&arm(7)).unwrap();
    let mut ws = map.workspace();
    let theta = Col::from_fn(7, |i| 0.3 + 0.25 * i as f64);
    let dtheta = Col::from_fn(7, |i| 0.1 - 0.05 * i as f64);
    let mut x = Col::zeros(3);
    let [mut J, mut Jdot, mut second] = [0; 3].map(|_| Mat::zeros(3, 7));
    let mut r = Redundancy::new(7, 3).unwrap();
    let mut results = Vec::with_capacity(5);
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
    });
    assert_eq!(info.count_total, 0, "{} allocations", info.count_total);
    assert!(results.iter().all(Result::is_ok), "{results:?}");
    assert!(second.norm_max() > 0.0 && Jdot.norm_max() > 0.0);
}
