//! The spatial chain's task map against independent derivations: `x` against
//! the model layer's forward kinematics (`SerialChain::body_poses` composed
//! with the tool pose), a planar chain against `PlanarTaskMap` (closed form
//! over cumulative angles), and `Redundancy` on a 3×7 chain Jacobian.
#![allow(non_snake_case)]

mod chain_fixtures;
mod common;

use chain_fixtures::{body, case, chain, jacobian, jacobian_rate, position, reach, second_rate};
use common::{close, omega};
use faer::{Col, Mat};
use nalgebra::{Isometry3, Vector3};
use proptest::prelude::*;
use selfmotion_kinematics::{
    ChainTaskMap, KinematicsError, PlanarTask, PlanarTaskMap, Redundancy, TaskMap,
};
use selfmotion_model::chain::{Joint, SerialChain};

/// A planar chain in the world x–y plane: revolute joints about z, joint
/// `i + 1` at `lᵢ` along the x axis of body `i`, the tool at `lₙ` along the
/// last body's x axis.
fn planar_chain(lengths: &[f64]) -> SerialChain {
    let at = |x: f64| Isometry3::translation(x, 0.0, 0.0);
    let joints = (0..lengths.len())
        .map(|i| {
            let origin = if i == 0 { at(0.0) } else { at(lengths[i - 1]) };
            Joint::revolute(format!("joint{i}"), origin, Vector3::z()).unwrap()
        })
        .collect();
    let bodies = (0..lengths.len()).map(body).collect();
    SerialChain::new(joints, bodies, Vector3::new(0.0, -9.81, 0.0))
        .unwrap()
        .with_tool("tip", at(lengths[lengths.len() - 1]))
        .unwrap()
}

/// The planar arm's m = 2 result with a zero z row appended (3×n).
fn with_zero_row(planar: &Mat<f64>) -> Mat<f64> {
    Mat::from_fn(
        3,
        planar.ncols(),
        |i, j| if i < 2 { planar[(i, j)] } else { 0.0 },
    )
}

/// Evaluations of the planar arm as owned matrices: `x`, `J`, `J̇`, second rate.
fn planar_results(
    map: &PlanarTaskMap,
    theta: &Col<f64>,
    u: &Col<f64>,
    w: &Col<f64>,
) -> [Mat<f64>; 4] {
    let n = map.dof();
    let mut ws = map.workspace();
    let mut x = Col::zeros(2);
    let [mut J, mut Jdot, mut second] = [0; 3].map(|_| Mat::zeros(2, n));
    map.position(&mut ws, theta.as_ref(), x.as_mut()).unwrap();
    map.jacobian(&mut ws, theta.as_ref(), J.as_mut()).unwrap();
    map.jacobian_rate(&mut ws, theta.as_ref(), u.as_ref(), Jdot.as_mut())
        .unwrap();
    map.jacobian_second_rate(
        &mut ws,
        theta.as_ref(),
        u.as_ref(),
        w.as_ref(),
        second.as_mut(),
    )
    .unwrap();
    [x.as_mat().to_owned(), J, Jdot, second].map(|m| with_zero_row(&m))
}

fn col(n: usize, range: f64) -> impl Strategy<Value = Col<f64>> {
    prop::collection::vec(-range..range, n).prop_map(|v| Col::from_fn(v.len(), |i| v[i]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// `x(θ)` is the translation of `ᵂT_n · tool` from `SerialChain::body_poses`.
    /// Both round once per joint on quantities of size `reach`: tolerance
    /// `10⁻¹³ · n · reach`.
    #[test]
    fn position_matches_body_poses(case in case()) {
        let n = case.chain.dof();
        let mut poses = vec![Isometry3::identity(); n];
        let q: Vec<f64> = (0..n).map(|i| case.theta[i]).collect();
        case.chain.body_poses(&q, &mut poses).unwrap();
        let tool = poses[n - 1] * case.chain.tool();
        let expected = Mat::from_fn(3, 1, |i, _| tool.translation.vector[i]);
        let x = position(&case.map, &case.theta);
        close("x vs body_poses", x.as_ref(), expected.as_ref(), 1e-13 * n as f64 * reach(&case))?;
    }

    /// A planar chain (axes z, links along x) reproduces `PlanarTaskMap`
    /// (`PlanarTask::Position`) in its x, y rows, with a zero z row, for
    /// `x`, `J`, `J̇` and the second rate. Rounding of both routes: tolerance
    /// `10⁻¹³ · n · Σl · ω(u) ω(w)`.
    #[test]
    fn planar_chain_matches_planar_arm(
        (lengths, theta, u, w) in (4..=8usize).prop_flat_map(|n| (
            prop::collection::vec(0.1f64..1.0, n), col(n, std::f64::consts::PI), col(n, 1.0), col(n, 1.0),
        ))
    ) {
        let chain = ChainTaskMap::new(&planar_chain(&lengths)).unwrap();
        let planar = PlanarTaskMap::new(&lengths, PlanarTask::Position).unwrap();
        let [x, J, Jdot, second] = planar_results(&planar, &theta, &u, &w);
        let scale = 1e-13 * lengths.len() as f64 * lengths.iter().sum::<f64>();
        let (ou, ow) = (omega(&u), omega(&w));
        close("x", position(&chain, &theta).as_ref(), x.as_ref(), scale)?;
        close("J", jacobian(&chain, &theta).as_ref(), J.as_ref(), scale)?;
        close("Jdot", jacobian_rate(&chain, &theta, &u).as_ref(), Jdot.as_ref(), scale * ou)?;
        close("second rate", second_rate(&chain, &theta, &u, &w).as_ref(), second.as_ref(), scale * ou * ow)?;
    }

    /// `Redundancy` accepts the 3×7 Jacobian of a random 7-joint chain (away
    /// from singularities) and `J J⁺ = I₃` (eq. 6), `J (I − J⁺J) = 0` (eq. 11).
    #[test]
    fn redundancy_resolves_seven_joint_jacobian(
        (chain, theta, dtheta) in chain()
            .prop_filter("seven joints", |c| c.dof() == 7)
            .prop_flat_map(|c| (Just(c), col(7, std::f64::consts::PI), col(7, 1.0)))
    ) {
        let map = ChainTaskMap::new(&chain).unwrap();
        let (J, Jdot) = (jacobian(&map, &theta), jacobian_rate(&map, &theta, &dtheta));
        let mut r = Redundancy::new(7, 3).unwrap();
        match r.update(J.as_ref(), Jdot.as_ref(), common::DELTA) {
            Err(KinematicsError::Singular { .. }) => return Err(TestCaseError::reject("sigma_min(J) < delta")),
            other => other.unwrap(),
        }
        let tol = common::static_tol(&r);
        close("J J+", (&J * r.pseudo_inverse()).as_ref(), Mat::<f64>::identity(3, 3).as_ref(), tol)?;
        close("J (I - J+J)", (&J * r.null_space_projector()).as_ref(), Mat::<f64>::zeros(3, 7).as_ref(), tol * J.norm_l2())?;
    }
}
