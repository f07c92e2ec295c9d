//! Shared fixtures for the spatial-chain tests: random serial chains of
//! revolute and prismatic joints (n = 4..8, random axes, origins, base and
//! tool), random states, and the evaluations as owned matrices.
#![allow(dead_code, non_snake_case)]

use faer::{Col, Mat};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use selfmotion_kinematics::{ChainTaskMap, TaskMap};
use selfmotion_model::chain::{Joint, RigidBody, SerialChain};

/// A chain, its task map and a state: `θ` (rad or m), `θ̇`, `w` and `θ̈`.
#[derive(Debug, Clone)]
pub struct ChainCase {
    pub chain: SerialChain,
    pub map: ChainTaskMap,
    pub theta: Col<f64>,
    pub dtheta: Col<f64>,
    pub w: Col<f64>,
    pub ddtheta: Col<f64>,
}

fn vector(range: f64) -> impl Strategy<Value = Vector3<f64>> {
    prop::array::uniform3(-range..range).prop_map(Vector3::from)
}

/// A pose with translation in `[−reach, reach]³` and any rotation.
fn pose(reach: f64) -> impl Strategy<Value = Isometry3<f64>> {
    (vector(reach), vector(std::f64::consts::PI)).prop_map(|(t, r)| {
        Isometry3::from_parts(Translation3::from(t), UnitQuaternion::from_scaled_axis(r))
    })
}

/// A unit point-mass body (the kinematics never reads it).
pub fn body(i: usize) -> RigidBody {
    RigidBody::new(
        format!("body{i}"),
        1.0,
        Vector3::zeros(),
        nalgebra::Matrix3::zeros(),
    )
    .unwrap()
}

/// A joint at a random origin (translation in `[−0.5, 0.5]³` m) about or
/// along a random axis; one joint in four is prismatic.
fn joint(i: usize) -> impl Strategy<Value = Joint> {
    (
        prop::bool::weighted(0.25),
        pose(0.5),
        vector(1.0).prop_filter("axis norm", |a| a.norm() > 0.1),
    )
        .prop_map(move |(prismatic, origin, axis)| {
            let name = format!("joint{i}");
            if prismatic {
                Joint::prismatic(name, origin, axis).unwrap()
            } else {
                Joint::revolute(name, origin, axis).unwrap()
            }
        })
}

/// A random chain of `n ∈ [4, 8]` joints with a random base and tool pose.
pub fn chain() -> impl Strategy<Value = SerialChain> {
    (4..=8usize).prop_flat_map(|n| {
        let joints: Vec<_> = (0..n).map(joint).collect();
        (joints, pose(1.0), pose(0.3)).prop_map(|(joints, base, tool)| {
            let bodies = (0..joints.len()).map(body).collect();
            SerialChain::new(joints, bodies, Vector3::new(0.0, 0.0, -9.81))
                .unwrap()
                .with_base(base)
                .unwrap()
                .with_tool("tool", tool)
                .unwrap()
        })
    })
}

fn col(n: usize, range: f64) -> impl Strategy<Value = Col<f64>> {
    prop::collection::vec(-range..range, n).prop_map(|v| Col::from_fn(v.len(), |i| v[i]))
}

/// A random chain with `θ ∈ [−π, π]ⁿ`, `θ̇, w, θ̈ ∈ [−1, 1]ⁿ`.
pub fn case() -> impl Strategy<Value = ChainCase> {
    chain().prop_flat_map(|chain| {
        let n = chain.dof();
        (
            Just(chain),
            col(n, std::f64::consts::PI),
            col(n, 1.0),
            col(n, 1.0),
            col(n, 1.0),
        )
            .prop_map(|(chain, theta, dtheta, w, ddtheta)| ChainCase {
                map: ChainTaskMap::new(&chain).unwrap(),
                chain,
                theta,
                dtheta,
                w,
                ddtheta,
            })
    })
}

/// Length scale (m) of the chain at `θ`: one metre plus the joint offsets,
/// the tool offset and the prismatic extensions. `x` moves within this
/// distance of the base, and the k-th derivative of `x` along a direction
/// with rate scale `ω` is of order `reach · ωᵏ`.
pub fn reach(case: &ChainCase) -> f64 {
    let joints: f64 = case
        .chain
        .joints()
        .iter()
        .enumerate()
        .map(|(i, j)| {
            let extension = match j.kind {
                selfmotion_model::chain::JointKind::Prismatic => 1.0 + case.theta[i].abs(),
                selfmotion_model::chain::JointKind::Revolute => 0.0,
            };
            j.origin.translation.vector.norm() + extension
        })
        .sum();
    1.0 + joints + case.chain.tool().translation.vector.norm()
}

/// `x(θ)` as a 3×1 matrix.
pub fn position(map: &ChainTaskMap, theta: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut x = Col::zeros(3);
    map.position(&mut ws, theta.as_ref(), x.as_mut()).unwrap();
    Mat::from_fn(3, 1, |i, _| x[i])
}

/// `J(θ)`.
pub fn jacobian(map: &ChainTaskMap, theta: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut J = Mat::zeros(3, map.dof());
    map.jacobian(&mut ws, theta.as_ref(), J.as_mut()).unwrap();
    J
}

/// `J̇(θ, θ̇)`.
pub fn jacobian_rate(map: &ChainTaskMap, theta: &Col<f64>, dtheta: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut Jdot = Mat::zeros(3, map.dof());
    map.jacobian_rate(&mut ws, theta.as_ref(), dtheta.as_ref(), Jdot.as_mut())
        .unwrap();
    Jdot
}

/// `Σ ∂²J/∂θ_k∂θ_l u_k w_l`.
pub fn second_rate(map: &ChainTaskMap, theta: &Col<f64>, u: &Col<f64>, w: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut out = Mat::zeros(3, map.dof());
    map.jacobian_second_rate(
        &mut ws,
        theta.as_ref(),
        u.as_ref(),
        w.as_ref(),
        out.as_mut(),
    )
    .unwrap();
    out
}
