//! Fixtures of the chain tests: random spatial chains, a 7-joint test arm,
//! and independent reference computations (world-frame CRBA, potential energy).
#![allow(dead_code, non_snake_case)]

use faer::{Col, ColRef, Mat};
use nalgebra::{Isometry3, Matrix3, Matrix6, Rotation3, Translation3, Vector3, Vector6};
use proptest::prelude::*;
use selfmotion_model::chain::{Joint, JointKind, RigidBody, SerialChain};
use selfmotion_model::{ChainDynamics, Dynamics, Friction};
use std::f64::consts::FRAC_PI_2;

/// Random 3-vector in `[-r, r]³`.
pub fn vec3(r: f64) -> impl Strategy<Value = Vector3<f64>> {
    [-r..r, -r..r, -r..r].prop_map(|[x, y, z]| Vector3::new(x, y, z))
}

/// Random rotation (axis-angle from a vector in `[-π, π]³`).
pub fn rotation() -> impl Strategy<Value = Rotation3<f64>> {
    vec3(std::f64::consts::PI).prop_map(Rotation3::new)
}

/// Random physical body: mass in [0.1, 5] kg, centre of mass in
/// `[-0.3, 0.3]³` m, second moments `Σ_c = R diag(x, y, z) Rᵀ` with
/// x, y, z in [0.001, 0.1] kg·m² (so `I_c = tr(Σ_c) 1 − Σ_c` meets the
/// triangle inequalities).
pub fn body() -> impl Strategy<Value = RigidBody> {
    (
        0.1..5.0f64,
        vec3(0.3),
        [0.001..0.1f64, 0.001..0.1, 0.001..0.1],
        rotation(),
    )
        .prop_map(|(mass, com, [x, y, z], r)| {
            let sigma = r.matrix()
                * Matrix3::from_diagonal(&Vector3::new(x, y, z))
                * r.matrix().transpose();
            let inertia = Matrix3::identity() * sigma.trace() - sigma;
            RigidBody::new("body", mass, com, inertia).unwrap()
        })
}

/// Random joint: origin within 0.5 m and any rotation, an axis of any
/// direction, revolute (or prismatic one time in four if `prismatic`),
/// damping in [0, 2], Coulomb level in [0, 1].
pub fn joint(prismatic: bool) -> impl Strategy<Value = Joint> {
    let kind = if prismatic { 0..4u8 } else { 1..4u8 };
    (
        vec3(0.5),
        rotation(),
        vec3(1.0).prop_filter("axis not near zero", |a| a.norm() > 0.2),
        kind,
        0.0..2.0f64,
        0.0..1.0f64,
    )
        .prop_map(|(t, r, axis, kind, damping, coulomb)| {
            let origin = Isometry3::from_parts(Translation3::from(t), r.into());
            let mut joint = if kind == 0 {
                Joint::prismatic("j", origin, axis).unwrap()
            } else {
                Joint::revolute("j", origin, axis).unwrap()
            };
            joint.damping = damping;
            joint.coulomb = coulomb;
            joint
        })
}

/// Random chain of `n` in `sizes` joints, any base pose, gravity of 9.81 m/s²
/// in a random direction.
pub fn chain(
    sizes: std::ops::RangeInclusive<usize>,
    prismatic: bool,
) -> impl Strategy<Value = SerialChain> {
    (
        prop::collection::vec((joint(prismatic), body()), sizes),
        vec3(1.0).prop_filter("gravity direction", |g| g.norm() > 0.2),
        vec3(0.5),
        rotation(),
    )
        .prop_map(|(links, g, t, r)| {
            let (joints, bodies) = links.into_iter().unzip();
            SerialChain::new(joints, bodies, g.normalize() * 9.81)
                .unwrap()
                .with_base(Isometry3::from_parts(Translation3::from(t), r.into()))
                .unwrap()
        })
}

/// The chain with a random friction model (viscous, or with Coulomb
/// smoothing in [0.01, 1] rad/s).
pub fn dynamics(
    sizes: std::ops::RangeInclusive<usize>,
    prismatic: bool,
) -> impl Strategy<Value = ChainDynamics> {
    (
        chain(sizes, prismatic),
        prop_oneof![
            Just(Friction::Viscous),
            (0.01..1.0f64).prop_map(|smoothing| Friction::ViscousAndCoulomb { smoothing })
        ],
    )
        .prop_map(|(chain, friction)| ChainDynamics::new(chain, friction).unwrap())
}

/// A 7-joint test arm: the kinematics of the Franka Emika Panda (modified DH
/// table of Franka's documentation: `a = [0, 0, 0, 0.0825, −0.0825, 0, 0.088]`
/// m, `d = [0.333, 0, 0.316, 0, 0.384, 0, 0]` m,
/// `α = [0, −π/2, π/2, π/2, −π/2, π/2, π/2]`), with plausible but made-up
/// inertias, viscous damping 0.5 N·m·s/rad and Coulomb 0.2 N·m, gravity −z.
pub fn test_arm() -> SerialChain {
    let a = [0.0, 0.0, 0.0, 0.0825, -0.0825, 0.0, 0.088];
    let d = [0.333, 0.0, 0.316, 0.0, 0.384, 0.0, 0.0];
    let alpha = [
        0.0, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2, -FRAC_PI_2, FRAC_PI_2, FRAC_PI_2,
    ];
    let mass = [4.0, 3.5, 3.0, 2.5, 2.0, 1.5, 0.8];
    let mut joints = Vec::new();
    let mut bodies = Vec::new();
    for i in 0..7 {
        let origin =
            Isometry3::rotation(Vector3::x() * alpha[i]) * Isometry3::translation(a[i], 0.0, d[i]);
        let mut joint = Joint::revolute(format!("joint{}", i + 1), origin, Vector3::z()).unwrap();
        joint.damping = 0.5;
        joint.coulomb = 0.2;
        joints.push(joint);
        let com = Vector3::new(0.01 * i as f64, -0.03, 0.05 - 0.01 * i as f64);
        let inertia = Matrix3::new(0.03, 0.001, 0.0, 0.001, 0.025, -0.002, 0.0, -0.002, 0.01)
            * (mass[i] / 4.0);
        bodies.push(RigidBody::new(format!("link{}", i + 1), mass[i], com, inertia).unwrap());
    }
    SerialChain::new(joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap()
}

/// World-frame composite-rigid-body inertia matrix of the chain's physical
/// bodies (independent of the crate's body-frame recursions): with world
/// Plücker coordinates at the world origin, `M_jk = S_jᵀ I^c_{max(j,k)} S_k`,
/// `I^c_i = Σ_{l≥i} I_l`, `S_j = (z_j, p_j × z_j)` (revolute) or `(0, z_j)`
/// (prismatic) from the world joint axis `z_j` through the point `p_j`.
pub fn crba(chain: &SerialChain, theta: ColRef<'_, f64>) -> Mat<f64> {
    let n = chain.dof();
    let q: Vec<f64> = (0..n).map(|i| theta[i]).collect();
    let mut poses = vec![Isometry3::identity(); n];
    chain.body_poses(&q, &mut poses).unwrap();
    let cross = |v: Vector3<f64>| v.cross_matrix();
    let inertias: Vec<Matrix6<f64>> = chain
        .bodies()
        .iter()
        .zip(&poses)
        .map(|(body, pose)| {
            let r = pose.rotation.to_rotation_matrix().into_inner();
            let c = pose * nalgebra::Point3::from(body.com);
            let cx = cross(c.coords);
            let mut m = Matrix6::zeros();
            let rot = r * body.inertia_com * r.transpose() + body.mass * cx * cx.transpose();
            m.fixed_view_mut::<3, 3>(0, 0).copy_from(&rot);
            m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(body.mass * cx));
            m.fixed_view_mut::<3, 3>(3, 0)
                .copy_from(&(body.mass * cx.transpose()));
            m.fixed_view_mut::<3, 3>(3, 3)
                .copy_from(&(Matrix3::identity() * body.mass));
            m
        })
        .collect();
    let subspaces: Vec<Vector6<f64>> = chain
        .joints()
        .iter()
        .zip(&poses)
        .map(|(joint, pose)| {
            let z = pose.rotation * joint.axis.into_inner();
            let p = pose.translation.vector;
            match joint.kind {
                JointKind::Revolute => {
                    let v = p.cross(&z);
                    Vector6::new(z.x, z.y, z.z, v.x, v.y, v.z)
                }
                JointKind::Prismatic => Vector6::new(0.0, 0.0, 0.0, z.x, z.y, z.z),
            }
        })
        .collect();
    let mut composite = Matrix6::zeros();
    let mut m = Mat::zeros(n, n);
    for i in (0..n).rev() {
        composite += inertias[i];
        for j in 0..=i {
            let value = (subspaces[j].transpose() * composite * subspaces[i])[0];
            m[(i, j)] = value;
            m[(j, i)] = value;
        }
    }
    m
}

/// Potential energy `U = −Σ_i m_i gᵀ c_i` (J) of the physical bodies at `θ`.
pub fn potential_energy(chain: &SerialChain, theta: ColRef<'_, f64>) -> f64 {
    let n = chain.dof();
    let q: Vec<f64> = (0..n).map(|i| theta[i]).collect();
    let mut poses = vec![Isometry3::identity(); n];
    chain.body_poses(&q, &mut poses).unwrap();
    chain
        .bodies()
        .iter()
        .zip(&poses)
        .map(|(body, pose)| {
            -body.mass
                * chain
                    .gravity()
                    .dot(&(pose * nalgebra::Point3::from(body.com)).coords)
        })
        .sum()
}

/// `φ` with every friction parameter set to zero.
pub fn without_friction(model: &ChainDynamics, phi: &Col<f64>) -> Col<f64> {
    let n = model.dof();
    Col::from_fn(model.num_parameters(), |k| {
        if k < 10 * n { phi[k] } else { 0.0 }
    })
}

/// `τ = ID(θ, θ̇, θ̈; φ)`, allocating.
pub fn inverse_dynamics(
    model: &ChainDynamics,
    ws: &mut selfmotion_model::ChainWorkspace,
    state: [ColRef<'_, f64>; 3],
    phi: ColRef<'_, f64>,
) -> Col<f64> {
    let mut tau = Col::zeros(model.dof());
    model
        .inverse_dynamics(ws, state[0], state[1], state[2], phi, tau.as_mut())
        .unwrap();
    tau
}

/// `Y(θ, θ̇, θ̈)`, allocating.
pub fn regressor(
    model: &ChainDynamics,
    ws: &mut selfmotion_model::ChainWorkspace,
    state: [ColRef<'_, f64>; 3],
) -> Mat<f64> {
    let mut y = Mat::zeros(model.dof(), model.num_parameters());
    model
        .regressor(ws, state[0], state[1], state[2], y.as_mut())
        .unwrap();
    y
}
