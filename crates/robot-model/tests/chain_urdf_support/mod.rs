//! Shared fixtures of the URDF and DH tests: elementary homogeneous
//! transforms written out from cos/sin (independent of nalgebra's rotation
//! code), pose comparison, and random physical bodies.
#![allow(dead_code)]

use nalgebra::{Isometry3, Matrix3, Matrix4, Vector3};
use proptest::prelude::*;
use selfmotion_model::chain::{RigidBody, SerialChain};

/// `Rot_x(t)` as a 4×4 homogeneous matrix.
pub fn rot_x(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        1.0, 0.0, 0.0, 0.0, //
        0.0, c, -s, 0.0, //
        0.0, s, c, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    )
}

/// `Rot_y(t)` as a 4×4 homogeneous matrix.
pub fn rot_y(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        c, 0.0, s, 0.0, //
        0.0, 1.0, 0.0, 0.0, //
        -s, 0.0, c, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    )
}

/// `Rot_z(t)` as a 4×4 homogeneous matrix.
pub fn rot_z(t: f64) -> Matrix4<f64> {
    let (s, c) = t.sin_cos();
    Matrix4::new(
        c, -s, 0.0, 0.0, //
        s, c, 0.0, 0.0, //
        0.0, 0.0, 1.0, 0.0, //
        0.0, 0.0, 0.0, 1.0,
    )
}

/// `Trans(x, y, z)` as a 4×4 homogeneous matrix.
pub fn trans(x: f64, y: f64, z: f64) -> Matrix4<f64> {
    let mut m = Matrix4::identity();
    m[(0, 3)] = x;
    m[(1, 3)] = y;
    m[(2, 3)] = z;
    m
}

/// The URDF `<origin xyz rpy>` transform `Trans(xyz) Rot_z(y) Rot_y(p) Rot_x(r)`.
pub fn urdf_origin(xyz: [f64; 3], rpy: [f64; 3]) -> Matrix4<f64> {
    trans(xyz[0], xyz[1], xyz[2]) * rot_z(rpy[2]) * rot_y(rpy[1]) * rot_x(rpy[0])
}

/// The rotation block of a homogeneous matrix.
pub fn rotation(m: &Matrix4<f64>) -> Matrix3<f64> {
    m.fixed_view::<3, 3>(0, 0).into_owned()
}

/// Largest entry of `|a − b|`.
pub fn max_diff(a: &Matrix4<f64>, b: &Matrix4<f64>) -> f64 {
    (a - b).abs().max()
}

/// Tool pose `ᵂT_tool` of `chain` at `q`.
pub fn tool_pose(chain: &SerialChain, q: &[f64]) -> Matrix4<f64> {
    let poses = body_poses(chain, q);
    (poses.last().unwrap() * chain.tool()).to_homogeneous()
}

/// World poses of the bodies of `chain` at `q`.
pub fn body_poses(chain: &SerialChain, q: &[f64]) -> Vec<Isometry3<f64>> {
    let mut out = vec![Isometry3::identity(); chain.dof()];
    chain.body_poses(q, &mut out).unwrap();
    out
}

/// A physically consistent body: principal moments `tr(Σ)1 − Σ` of a
/// diagonal second moment `Σ ⪰ 0` (so the triangle inequalities hold),
/// turned by roll-pitch-yaw `rpy`.
pub fn body(name: &str, mass: f64, com: [f64; 3], sigma: [f64; 3], rpy: [f64; 3]) -> RigidBody {
    let principal = Matrix3::from_diagonal(&Vector3::new(
        sigma[1] + sigma[2],
        sigma[0] + sigma[2],
        sigma[0] + sigma[1],
    ));
    let r = rotation(&urdf_origin([0.0; 3], rpy));
    let inertia = r * principal * r.transpose();
    RigidBody::new(
        name,
        mass,
        Vector3::from(com),
        (inertia + inertia.transpose()) * 0.5,
    )
    .unwrap()
}

/// Strategy for a random consistent body with mass in [0.1, 5] kg.
pub fn any_body() -> impl Strategy<Value = RigidBody> {
    (
        0.1..5.0f64,
        prop::array::uniform3(-0.3..0.3f64),
        prop::array::uniform3(0.001..0.05f64),
        prop::array::uniform3(-3.0..3.0f64),
    )
        .prop_map(|(m, c, s, rpy)| body("link", m, c, s, rpy))
}
