//! Chains from Denavit–Hartenberg tables: body frames, tool frame and
//! inertial data against an independent product of the four elementary
//! transforms of each row, for both conventions.

mod chain_urdf_support;

use chain_urdf_support::{any_body, body_poses, max_diff, rot_x, rot_z, rotation, trans};
use nalgebra::{Matrix4, Vector3};
use proptest::prelude::*;
use selfmotion_model::ModelError;
use selfmotion_model::chain::{DhLink, JointKind, RigidBody, SerialChain};

const TOL: f64 = 1e-12;

fn any_row() -> impl Strategy<Value = DhLink> {
    (
        any::<bool>(),
        -0.5..0.5f64,
        -3.2..3.2f64,
        -0.5..0.5f64,
        -3.2..3.2f64,
        any_body(),
    )
        .prop_map(|(prismatic, a, alpha, d, theta, body)| {
            if prismatic {
                DhLink::prismatic(a, alpha, d, theta, body)
            } else {
                DhLink::revolute(a, alpha, d, theta, body)
            }
        })
}

fn any_table() -> impl Strategy<Value = (Vec<DhLink>, Vec<f64>)> {
    prop::collection::vec(any_row(), 1..=7).prop_flat_map(|rows| {
        let n = rows.len();
        (Just(rows), prop::collection::vec(-3.0..3.0f64, n))
    })
}

/// `(θ, d)` of a row at joint position `q`.
fn variables(row: &DhLink, q: f64) -> (f64, f64) {
    match row.kind {
        JointKind::Revolute => (row.theta + q, row.d),
        JointKind::Prismatic => (row.theta, row.d + q),
    }
}

/// The joint's own motion about or along `z`.
fn motion(row: &DhLink, q: f64) -> Matrix4<f64> {
    match row.kind {
        JointKind::Revolute => rot_z(q),
        JointKind::Prismatic => trans(0.0, 0.0, q),
    }
}

/// Standard DH: `Rot_z(θ) Trans_z(d) Trans_x(a) Rot_x(α)`.
fn standard(row: &DhLink, q: f64) -> Matrix4<f64> {
    let (theta, d) = variables(row, q);
    rot_z(theta) * trans(0.0, 0.0, d) * trans(row.a, 0.0, 0.0) * rot_x(row.alpha)
}

/// Craig's DH: `Rot_x(α) Trans_x(a) Rot_z(θ) Trans_z(d)`.
fn craig(row: &DhLink, q: f64) -> Matrix4<f64> {
    let (theta, d) = variables(row, q);
    rot_x(row.alpha) * trans(row.a, 0.0, 0.0) * rot_z(theta) * trans(0.0, 0.0, d)
}

/// World centre of mass and world-axes inertia of `body` in a frame at `pose`.
fn in_world(body: &RigidBody, pose: &Matrix4<f64>) -> (Vector3<f64>, nalgebra::Matrix3<f64>) {
    let r = rotation(pose);
    let c = pose.transform_point(&body.com.into()).coords;
    (c, r * body.inertia_com * r.transpose())
}

fn assert_same_body_in_world(
    a: &RigidBody,
    pose_a: &Matrix4<f64>,
    b: &RigidBody,
    pose_b: &Matrix4<f64>,
) -> Result<(), TestCaseError> {
    let (ca, ia) = in_world(a, pose_a);
    let (cb, ib) = in_world(b, pose_b);
    prop_assert!((a.mass - b.mass).abs() <= TOL * a.mass.max(1.0));
    prop_assert!((ca - cb).abs().max() < 1e-11, "com {ca} vs {cb}");
    prop_assert!((ia - ib).abs().max() < 1e-11, "inertia {ia} vs {ib}");
    Ok(())
}

proptest! {
    /// Standard DH: body `i` is DH frame `i − 1` moved by joint `i`, the tool
    /// is DH frame `n`, and each body is the given one re-expressed.
    #[test]
    fn standard_dh_matches_elementary_transforms((rows, q) in any_table()) {
        let chain = SerialChain::from_dh(&rows, Vector3::new(0.0, 0.0, -9.81)).unwrap();
        let poses = body_poses(&chain, &q);
        let mut dh_frame = Matrix4::identity();
        for (i, row) in rows.iter().enumerate() {
            let body_frame = dh_frame * motion(row, q[i]);
            prop_assert!(max_diff(&poses[i].to_homogeneous(), &body_frame) < TOL, "body {}", i + 1);
            dh_frame *= standard(row, q[i]);
            assert_same_body_in_world(
                &chain.bodies()[i], &poses[i].to_homogeneous(), &row.body, &dh_frame,
            )?;
        }
        let tool = (poses[rows.len() - 1] * chain.tool()).to_homogeneous();
        prop_assert!(max_diff(&tool, &dh_frame) < TOL);
    }

    /// Craig's DH: body `i` is Craig frame `i`, its data are taken as given,
    /// and the tool is frame `n`.
    #[test]
    fn modified_dh_matches_elementary_transforms((rows, q) in any_table()) {
        let chain = SerialChain::from_modified_dh(&rows, Vector3::zeros()).unwrap();
        let poses = body_poses(&chain, &q);
        let mut frame = Matrix4::identity();
        for (i, row) in rows.iter().enumerate() {
            frame *= craig(row, q[i]);
            prop_assert!(max_diff(&poses[i].to_homogeneous(), &frame) < TOL, "body {}", i + 1);
            prop_assert_eq!(&chain.bodies()[i], &row.body);
        }
        prop_assert!(max_diff(&chain.tool().to_homogeneous(), &Matrix4::identity()) < TOL);
    }
}

#[test]
fn joints_carry_kind_limits_and_friction() {
    let body = RigidBody::new("l", 1.0, Vector3::zeros(), nalgebra::Matrix3::identity()).unwrap();
    let mut slide = DhLink::prismatic(0.1, 0.2, 0.3, 0.4, body.clone()).with_limits(-0.2, 0.5);
    slide.damping = 2.0;
    slide.coulomb = 0.5;
    let rows = [DhLink::revolute(0.0, 0.0, 0.0, 0.0, body.clone()), slide];
    for chain in [
        SerialChain::from_dh(&rows, Vector3::zeros()).unwrap(),
        SerialChain::from_modified_dh(&rows, Vector3::zeros()).unwrap(),
    ] {
        let joints = chain.joints();
        assert_eq!(joints[0].kind, JointKind::Revolute);
        assert_eq!(joints[1].kind, JointKind::Prismatic);
        assert_eq!(joints[0].limits, None);
        assert_eq!(joints[1].limits, Some([-0.2, 0.5]));
        assert_eq!((joints[1].damping, joints[1].coulomb), (2.0, 0.5));
        assert_eq!(
            (joints[0].name.as_str(), joints[1].name.as_str()),
            ("joint1", "joint2")
        );
    }
}

#[test]
fn bad_tables_are_errors() {
    let body = RigidBody::new("l", 1.0, Vector3::zeros(), nalgebra::Matrix3::identity()).unwrap();
    let good = DhLink::revolute(0.1, 0.0, 0.0, 0.0, body.clone());
    let mut nan = good.clone();
    nan.d = f64::NAN;
    let inverted = good.clone().with_limits(1.0, -1.0);
    for build in [SerialChain::from_dh, SerialChain::from_modified_dh] {
        let err = build(&[good.clone(), nan.clone()], Vector3::zeros()).unwrap_err();
        assert!(
            matches!(err, ModelError::NonFinite { index: 6, .. }),
            "{err:?}"
        );
        let err = build(std::slice::from_ref(&inverted), Vector3::zeros()).unwrap_err();
        assert!(
            matches!(err, ModelError::NonPhysical { link: 1, .. }),
            "{err:?}"
        );
        let err = build(&[], Vector3::zeros()).unwrap_err();
        assert!(matches!(err, ModelError::TooFewJoints { .. }), "{err:?}");
    }
}
