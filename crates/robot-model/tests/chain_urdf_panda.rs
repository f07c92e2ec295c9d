//! The shipped Franka Emika Panda (robots/panda.urdf) against its published
//! DH table, written both in Craig's convention (as Franka publishes it) and
//! in the standard convention (the same table with `a` and `α` moved up one
//! row): all three chains must place the flange alike, and the bodies in
//! the frames each convention defines.
#![cfg(feature = "urdf")]

mod chain_urdf_support;

use chain_urdf_support::{body_poses, max_diff, tool_pose, trans};
use nalgebra::{Matrix3, Matrix4, SymmetricEigen, Vector3};
use proptest::prelude::*;
use selfmotion_model::chain::{DhLink, JointKind, RigidBody, SerialChain, modified_dh_transform};
use std::f64::consts::FRAC_PI_2;

const PANDA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/panda.urdf");

/// Franka's DH table (Craig): rows `(a_{i−1}, d_i, α_{i−1})` of joints 1–7,
/// then the flange.
const CRAIG: [[f64; 3]; 8] = [
    [0.0, 0.333, 0.0],
    [0.0, 0.0, -FRAC_PI_2],
    [0.0, 0.316, FRAC_PI_2],
    [0.0825, 0.0, FRAC_PI_2],
    [-0.0825, 0.384, -FRAC_PI_2],
    [0.0, 0.0, FRAC_PI_2],
    [0.088, 0.0, FRAC_PI_2],
    [0.0, 0.107, 0.0],
];

/// Franka's datasheet joint limits (rad).
const LIMITS: [[f64; 2]; 7] = [
    [-2.8973, 2.8973],
    [-1.7628, 1.7628],
    [-2.8973, 2.8973],
    [-3.0718, -0.0698],
    [-2.8973, 2.8973],
    [-0.0175, 3.7525],
    [-2.8973, 2.8973],
];

fn panda() -> SerialChain {
    SerialChain::from_urdf_file(PANDA, "panda_tool").unwrap()
}

fn massless() -> RigidBody {
    RigidBody::new("l", 0.0, Vector3::zeros(), Matrix3::zeros()).unwrap()
}

/// The table as Craig rows, the flange as the tool pose.
fn craig_chain() -> SerialChain {
    let rows: Vec<_> = CRAIG[..7]
        .iter()
        .map(|&[a, d, alpha]| DhLink::revolute(a, alpha, d, 0.0, massless()))
        .collect();
    let [a, d, alpha] = CRAIG[7];
    SerialChain::from_modified_dh(&rows, Vector3::zeros())
        .unwrap()
        .with_tool("flange", modified_dh_transform(a, alpha, d, 0.0))
        .unwrap()
}

/// Standard row `i` takes `d_i` from Craig row `i` and `(a_i, α_i)` from
/// Craig row `i + 1`; the flange's `d` joins row 7 (`Trans_z` commutes with
/// `Rot_z`) and its `(a, α) = (0, 0)` close the table.
fn standard_chain() -> SerialChain {
    let rows: Vec<_> = (0..7)
        .map(|i| {
            let [a, _, alpha] = CRAIG[i + 1];
            let d = CRAIG[i][1] + if i == 6 { CRAIG[7][1] } else { 0.0 };
            DhLink::revolute(a, alpha, d, 0.0, massless())
        })
        .collect();
    SerialChain::from_dh(&rows, Vector3::zeros()).unwrap()
}

fn any_q() -> impl Strategy<Value = Vec<f64>> {
    LIMITS.iter().map(|&[lo, hi]| lo..hi).collect::<Vec<_>>()
}

proptest! {
    /// Tool (flange) and body poses of the URDF chain equal those of both DH
    /// chains at random θ within the limits.
    #[test]
    fn urdf_and_dh_chains_agree(q in any_q()) {
        let (urdf, craig, standard) = (panda(), craig_chain(), standard_chain());
        let t = tool_pose(&urdf, &q);
        prop_assert!(max_diff(&t, &tool_pose(&craig, &q)) < 1e-12);
        prop_assert!(max_diff(&t, &tool_pose(&standard, &q)) < 1e-12);
        let (pu, pc, ps) = (body_poses(&urdf, &q), body_poses(&craig, &q), body_poses(&standard, &q));
        for i in 0..7 {
            let u = pu[i].to_homogeneous();
            prop_assert!(max_diff(&u, &pc[i].to_homogeneous()) < 1e-12, "body {}", i + 1);
            // Standard body i is DH frame i − 1 turned by θ_i: on the same
            // axis as Craig frame i, d_i below it.
            let lowered = u * trans(0.0, 0.0, -CRAIG[i][1]);
            prop_assert!(max_diff(&lowered, &ps[i].to_homogeneous()) < 1e-12, "body {}", i + 1);
        }
    }
}

proptest! {
    /// Truncated or corrupted text gives a result or an error, never a panic.
    #[test]
    fn damaged_text_does_not_panic(cut in 0.0..1.0f64, at in 0.0..1.0f64, byte in 0u8..128) {
        let xml = std::fs::read(PANDA).unwrap();
        let cut = (cut * xml.len() as f64) as usize;
        let mut damaged = xml.clone();
        damaged[(at * (xml.len() - 1) as f64) as usize] = byte;
        for bytes in [&xml[..cut], &damaged[..]] {
            if let Ok(text) = std::str::from_utf8(bytes) {
                let _ = SerialChain::from_urdf_str(text, "panda_tool");
            }
        }
    }
}

/// At θ = 0 the flange of the Panda's DH table sits at
/// `(a_4 + a_5 + a_7, 0, d_1 + d_3 + d_5 − d_F)` with its `z` pointing down.
#[test]
fn zero_pose_is_the_table_sum() {
    let t = tool_pose(&panda(), &[0.0; 7]);
    let x = CRAIG[3][0] + CRAIG[4][0] + CRAIG[6][0];
    let z = CRAIG[0][1] + CRAIG[2][1] + CRAIG[4][1] - CRAIG[7][1];
    let mut expected = Matrix4::identity();
    expected[(1, 1)] = -1.0;
    expected[(2, 2)] = -1.0;
    expected[(0, 3)] = x;
    expected[(2, 3)] = z;
    assert!(max_diff(&t, &expected) < 1e-12, "{t}");
}

#[test]
fn joints_and_limits_are_read() {
    let chain = panda();
    assert_eq!(chain.dof(), 7);
    assert_eq!(chain.tool_name(), "panda_tool");
    assert_eq!(chain.limits().unwrap(), LIMITS);
    for (i, joint) in chain.joints().iter().enumerate() {
        assert_eq!(joint.kind, JointKind::Revolute);
        assert_eq!(joint.name, format!("panda_joint{}", i + 1));
        assert_eq!((joint.damping, joint.coulomb), (0.0, 0.0));
    }
    assert_eq!(chain.gravity(), &Vector3::new(0.0, 0.0, -9.81));
}

/// Every body has positive mass and a positive semidefinite pseudo-inertia
/// (checked here by its eigenvalues, apart from RigidBody::new's own check).
#[test]
fn every_body_is_physically_consistent() {
    let chain = panda();
    let masses: Vec<f64> = chain.bodies().iter().map(|b| b.mass).collect();
    assert!(masses.iter().all(|&m| m > 0.0), "{masses:?}");
    for (i, body) in chain.bodies().iter().enumerate() {
        let pseudo = RigidBody::pseudo_inertia(&body.parameters());
        let lowest = SymmetricEigen::new(pseudo).eigenvalues.min();
        assert!(lowest >= 0.0, "body {}: λ_min = {lowest}", i + 1);
        assert_eq!(body.name, format!("panda_link{}", i + 1));
    }
}
