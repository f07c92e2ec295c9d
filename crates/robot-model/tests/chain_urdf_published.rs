//! Regression tests for issue 12, "URDFs as they are published": a root link
//! with an inertia, massless dummy links with a tiny inertia, grippers whose
//! fingers are locked, mimic joints, NaN limits, and the wording of the
//! reader's messages.
#![cfg(feature = "urdf")]

use faer::{Col, Mat};
use selfmotion_model::chain::{SerialChain, UrdfOptions, UrdfWarning};
use selfmotion_model::{ChainDynamics, Dynamics, Friction, ModelError};

/// After the LBR iiwa 14 as distributed with pybullet: the root link has mass
/// 0 and an inertia, the tool link is a massless dummy with a tiny inertia.
const IIWA: &str = include_str!("urdf/iiwa_like.urdf");
const TOOL: &str = "tool0";
const TOL: f64 = 1e-12;

/// The same description without the root link's `<inertial>`.
fn iiwa_without_root_inertia() -> String {
    let start = IIWA.find("<inertial>").unwrap();
    let end = IIWA.find("</inertial>").unwrap() + "</inertial>".len();
    assert!(IIWA[..start].contains("lbr_iiwa_link_0") && !IIWA[..start].contains("link_1"));
    format!("{}{}", &IIWA[..start], &IIWA[end..])
}

/// A state of `n` joints from the seed `k` (deterministic, far from zero).
fn state(n: usize, k: usize) -> [Col<f64>; 3] {
    let f = |scale: f64, shift: f64| {
        Col::from_fn(n, |i| {
            scale * ((1.7 * i as f64 + 0.9 * k as f64 + shift).sin())
        })
    };
    [f(1.2, 0.3), f(0.8, 1.1), f(2.0, 2.5)]
}

fn max_abs(m: &Mat<f64>) -> f64 {
    (0..m.nrows())
        .flat_map(|i| (0..m.ncols()).map(move |j| (i, j)))
        .map(|(i, j)| m[(i, j)].abs())
        .fold(0.0, f64::max)
}

/// `M(θ)` and `τ(θ, θ̇, θ̈)` of two chains agree, at several states, and
/// so do their parameters.
fn assert_same_dynamics(a: &SerialChain, b: &SerialChain) {
    let a = ChainDynamics::new(a.clone(), Friction::Viscous).unwrap();
    let b = ChainDynamics::new(b.clone(), Friction::Viscous).unwrap();
    assert_eq!((a.dof(), a.num_parameters()), (b.dof(), b.num_parameters()));
    let (pa, pb) = (a.parameters(), b.parameters());
    let scale = 1.0 + (0..pa.nrows()).map(|i| pa[i].abs()).fold(0.0, f64::max);
    for i in 0..pa.nrows() {
        assert!(
            (pa[i] - pb[i]).abs() < TOL * scale,
            "φ[{i}]: {} vs {}",
            pa[i],
            pb[i]
        );
    }
    let n = a.dof();
    let (mut wa, mut wb) = (a.workspace(), b.workspace());
    for k in 0..5 {
        let [q, dq, ddq] = state(n, k);
        let (mut ma, mut mb) = (Mat::zeros(n, n), Mat::zeros(n, n));
        a.inertia(&mut wa, q.as_ref(), pa.as_ref(), ma.as_mut())
            .unwrap();
        b.inertia(&mut wb, q.as_ref(), pb.as_ref(), mb.as_mut())
            .unwrap();
        let (mut ta, mut tb) = (Col::zeros(n), Col::zeros(n));
        let args = (q.as_ref(), dq.as_ref(), ddq.as_ref());
        a.inverse_dynamics(&mut wa, args.0, args.1, args.2, pa.as_ref(), ta.as_mut())
            .unwrap();
        b.inverse_dynamics(&mut wb, args.0, args.1, args.2, pb.as_ref(), tb.as_mut())
            .unwrap();
        assert!(
            max_abs(&(&ma - &mb)) < TOL * (1.0 + max_abs(&ma)),
            "M at state {k}"
        );
        let dt = (0..n).map(|i| (ta[i] - tb[i]).abs()).fold(0.0, f64::max);
        assert!(dt < 1e-10 * (1.0 + ta.norm_l2()), "τ at state {k}: {dt:e}");
    }
}

#[test]
fn issue_12_root_link_inertia_is_ignored() {
    let read = SerialChain::from_urdf_str_with(IIWA, TOOL, &UrdfOptions::default()).unwrap();
    assert_eq!(read.chain.dof(), 7);
    assert!(
        read.warnings.contains(&UrdfWarning::RootInertiaIgnored {
            links: vec!["lbr_iiwa_link_0".into()],
            mass: 0.0
        }),
        "{:?}",
        read.warnings
    );
    let plain = SerialChain::from_urdf_str(&iiwa_without_root_inertia(), TOOL).unwrap();
    assert_same_dynamics(&read.chain, &plain);
    // Even data that would be refused on a moving link do not matter there.
    let negative = IIWA.replacen("<mass value=\"0\"/>", "<mass value=\"-3\"/>", 1);
    let chain = SerialChain::from_urdf_str(&negative, TOOL).unwrap();
    assert_same_dynamics(&chain, &plain);
}

#[test]
fn issue_12_massless_dummy_link_with_tiny_inertia_is_kept_with_a_warning() {
    let read = SerialChain::from_urdf_str_with(IIWA, TOOL, &UrdfOptions::default()).unwrap();
    assert!(read.warnings.contains(&UrdfWarning::InertiaWithoutMass {
        link: TOOL.into(),
        inertia: 1e-6
    }));
    let message = read
        .warnings
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>();
    assert!(
        message
            .iter()
            .any(|m| m.contains("\"tool0\"") && m.contains("no mass"))
    );
    // The dummy adds exactly its tensor (no mass, so no parallel-axis shift)
    // to body 7, which it is fixed to.
    let without = IIWA.replace(
        r#"<inertial><mass value="0"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial>"#,
        "",
    );
    let plain = SerialChain::from_urdf_str(&without, TOOL).unwrap();
    let (a, b) = (
        read.chain.bodies()[6].parameters(),
        plain.bodies()[6].parameters(),
    );
    let added = [0.0, 0.0, 0.0, 0.0, 1e-6, 0.0, 1e-6, 0.0, 0.0, 1e-6];
    for c in 0..10 {
        assert!(
            (a[c] - b[c] - added[c]).abs() < 1e-15,
            "entry {c}: {} vs {}",
            a[c],
            b[c]
        );
    }
}

/// The iiwa with a two-finger gripper on link 7: a hand fixed to the flange
/// and two prismatic fingers (`finger2` mimics `finger1`), as published
/// grippers are written; `fingers` gives the two finger joints' text.
fn with_gripper(fingers: &str) -> String {
    let hand = format!(
        r#"<link name="hand"><inertial><origin xyz="0 0 0.04"/><mass value="0.7"/><inertia ixx="0.002" ixy="0" ixz="0" iyy="0.0005" iyz="0" izz="0.0018"/></inertial></link>
        <joint name="hand_joint" type="fixed"><parent link="lbr_iiwa_link_7"/><child link="hand"/><origin xyz="0 0 0.05" rpy="0 0 -0.785"/></joint>
        <link name="left"><inertial><origin xyz="0 0.01 0.02"/><mass value="0.1"/><inertia ixx="2e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="1e-5"/></inertial></link>
        <link name="right"><inertial><origin xyz="0 -0.01 0.02"/><mass value="0.1"/><inertia ixx="2e-5" ixy="0" ixz="0" iyy="2e-5" iyz="0" izz="1e-5"/></inertial></link>
        {fingers}</robot>"#
    );
    IIWA.replace("</robot>", &hand)
}

const MOVING_FINGERS: &str = r#"
    <joint name="finger1" type="prismatic"><parent link="hand"/><child link="left"/><origin xyz="0 0 0.06"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/></joint>
    <joint name="finger2" type="prismatic"><parent link="hand"/><child link="right"/><origin xyz="0 0 0.06"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04" effort="20" velocity="0.2"/><mimic joint="finger1"/></joint>"#;

/// The fingers written as fixed joints at an opening of 0.025 m each.
const FIXED_FINGERS: &str = r#"
    <joint name="finger1" type="fixed"><parent link="hand"/><child link="left"/><origin xyz="0 0.025 0.06"/></joint>
    <joint name="finger2" type="fixed"><parent link="hand"/><child link="right"/><origin xyz="0 -0.025 0.06"/></joint>"#;

#[test]
fn issue_12_locked_gripper_fingers_equal_fingers_fixed_at_that_value() {
    let options = UrdfOptions::default()
        .lock("finger1", 0.025)
        .lock("finger2", 0.025);
    let locked = SerialChain::from_urdf_str_with(&with_gripper(MOVING_FINGERS), TOOL, &options)
        .unwrap()
        .chain;
    let fixed = SerialChain::from_urdf_str(&with_gripper(FIXED_FINGERS), TOOL).unwrap();
    assert_eq!(locked.dof(), 7);
    assert_same_dynamics(&locked, &fixed);
    // The fingers' mass is in body 7.
    let plain = SerialChain::from_urdf_str(IIWA, TOOL).unwrap();
    let extra = locked.bodies()[6].mass - plain.bodies()[6].mass;
    assert!((extra - 0.9).abs() < TOL, "{extra}");
}

#[test]
fn issue_12_a_joint_on_the_path_can_be_locked_too() {
    // Joint 4 turns about its z axis from an origin with rpy "1.5708 0 0";
    // locked at 0.4 it is that origin followed by Rot_z(0.4).
    let options = UrdfOptions::default().lock("lbr_iiwa_joint_4", 0.4);
    let locked = SerialChain::from_urdf_str_with(IIWA, TOOL, &options)
        .unwrap()
        .chain;
    assert_eq!(locked.dof(), 6);
    let full = SerialChain::from_urdf_str(IIWA, TOOL).unwrap();
    let q6 = [0.3, -0.5, 0.7, 0.2, -0.9, 1.1];
    let q7 = [0.3, -0.5, 0.7, 0.4, 0.2, -0.9, 1.1];
    let (mut a, mut b) = (vec![Default::default(); 6], vec![Default::default(); 7]);
    locked.body_poses(&q6, &mut a).unwrap();
    full.body_poses(&q7, &mut b).unwrap();
    let tool_a = a[5] * locked.tool();
    let tool_b = b[6] * full.tool();
    let d = (tool_a.to_homogeneous() - tool_b.to_homogeneous())
        .abs()
        .max();
    assert!(d < TOL, "{d}");
}

#[test]
fn issue_12_unlocked_moving_branch_and_mimic_joints_are_refused_by_name() {
    // The mimic joint is refused first, with what to do.
    let err = SerialChain::from_urdf_str(&with_gripper(MOVING_FINGERS), TOOL).unwrap_err();
    assert!(
        matches!(&err, ModelError::Mimic { name, leader, .. } if name == "finger2" && leader == "finger1"),
        "{err:?}"
    );
    assert!(err.to_string().contains("--lock finger2=VALUE"), "{err}");
    // Without <mimic>, both unlocked fingers are named.
    let no_mimic = MOVING_FINGERS.replace(r#"<mimic joint="finger1"/>"#, "");
    let err = SerialChain::from_urdf_str(&with_gripper(&no_mimic), TOOL).unwrap_err();
    assert!(
        matches!(&err, ModelError::NotAChain { name, .. } if name == "finger1, finger2"),
        "{err:?}"
    );
    assert!(err.to_string().contains("--lock"), "{err}");
    // A mimic locked without its leader, or at an inconsistent value.
    let xml = with_gripper(MOVING_FINGERS);
    for options in [
        UrdfOptions::default().lock("finger2", 0.01),
        UrdfOptions::default()
            .lock("finger1", 0.02)
            .lock("finger2", 0.01),
    ] {
        let err = SerialChain::from_urdf_str_with(&xml, TOOL, &options).unwrap_err();
        assert!(
            matches!(err, ModelError::Mimic { .. }),
            "{options:?}: {err:?}"
        );
    }
    // Multiplier and offset are honoured: 2 · 0.01 + 0.005.
    let scaled = MOVING_FINGERS.replace(
        r#"<mimic joint="finger1"/>"#,
        r#"<mimic joint="finger1" multiplier="2" offset="0.005"/>"#,
    );
    let options = UrdfOptions::default()
        .lock("finger1", 0.01)
        .lock("finger2", 0.025);
    SerialChain::from_urdf_str_with(&with_gripper(&scaled), TOOL, &options).unwrap();
}

#[test]
fn issue_12_bad_locks_are_errors() {
    let xml = with_gripper(MOVING_FINGERS);
    let both = |a: f64, b: f64| UrdfOptions::default().lock("finger1", a).lock("finger2", b);
    let err = SerialChain::from_urdf_str_with(&xml, TOOL, &both(0.0, 0.0).lock("thumb", 0.0))
        .unwrap_err();
    assert!(
        matches!(&err, ModelError::UnknownJoint { name, known } if name == "thumb" && known.contains(&"finger1".to_owned())),
        "{err:?}"
    );
    let err = SerialChain::from_urdf_str_with(&xml, TOOL, &both(0.0, 0.0).lock("hand_joint", 0.0))
        .unwrap_err();
    assert!(matches!(err, ModelError::UnknownJoint { .. }), "{err:?}");
    let err = SerialChain::from_urdf_str_with(&xml, TOOL, &both(0.0, 0.0).lock("finger1", 0.0))
        .unwrap_err();
    assert!(err.to_string().contains("locked twice"), "{err}");
    for value in [0.05, -0.01, f64::NAN] {
        let err = SerialChain::from_urdf_str_with(&xml, TOOL, &both(value, value)).unwrap_err();
        assert!(
            matches!(&err, ModelError::InElement { element, .. } if element == "joint \"finger1\""),
            "{value}: {err:?}"
        );
        assert!(err.to_string().contains("locked position"), "{err}");
    }
}

const ONE_JOINT: &str = r#"<robot name="r"><link name="base"/><link name="l1"><inertial><mass value="MASS"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
    <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="LOWER" upper="UPPER" effort="1" velocity="1"/></joint></robot>"#;

fn one_joint(mass: &str, lower: &str, upper: &str) -> String {
    ONE_JOINT
        .replace("MASS", mass)
        .replace("LOWER", lower)
        .replace("UPPER", upper)
}

#[test]
fn issue_12_nan_joint_limit_is_an_error() {
    for (lower, upper) in [("nan", "1"), ("-1", "NaN")] {
        let err = SerialChain::from_urdf_str(&one_joint("1", lower, upper), "l1").unwrap_err();
        let ModelError::InElement { element, source } = &err else {
            panic!("{err:?}")
        };
        assert_eq!(element, "joint \"j1\"");
        assert!(
            matches!(**source, ModelError::NonFinite { .. }),
            "{source:?}"
        );
    }
}

#[test]
fn issue_12_one_sided_limit_is_unlimited_with_a_warning() {
    let read = SerialChain::from_urdf_str_with(
        &one_joint("1", "-1", "inf"),
        "l1",
        &UrdfOptions::default(),
    )
    .unwrap();
    assert_eq!(read.chain.joints()[0].limits, None);
    assert_eq!(read.warnings.len(), 1);
    let message = read.warnings[0].to_string();
    assert!(
        message.contains("[-1, infinity]") && message.contains("\"j1\""),
        "{message}"
    );
}

#[test]
fn issue_12_messages_name_the_element_and_spell_infinity() {
    let err = SerialChain::from_urdf_str(&one_joint("-1", "-1", "1"), "l1").unwrap_err();
    let message = err.to_string();
    assert!(message.starts_with("link \"l1\": mass = -1"), "{message}");
    assert!(!message.contains("link 0"), "{message}");
    let err = SerialChain::from_urdf_str(&one_joint("inf", "-1", "1"), "l1").unwrap_err();
    assert!(err.to_string().contains("(infinity)"), "{err}");
    let xml = r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="f" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
    let err = SerialChain::from_urdf_str(xml, "b").unwrap_err();
    assert!(err.to_string().contains("at least 1 joint,"), "{err}");
}
