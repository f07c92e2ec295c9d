//! Chains from URDF text: round trips against chains built by hand, merging
//! of fixed links against a direct sum of inertial parameters, the `rpy`
//! convention against hand-written rotation matrices, joint types, and every
//! refused description.
#![cfg(feature = "urdf")]

mod chain_urdf_support;

use chain_urdf_support::{any_body, body_poses, max_diff, rot_z, rotation, tool_pose, urdf_origin};
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use selfmotion_model::ModelError;
use selfmotion_model::chain::{Joint, JointKind, RigidBody, SerialChain};
use std::fmt::Write;

const TOL: f64 = 1e-12;

/// `<origin>` text of sampled `xyz` and `rpy`, and its pose by nalgebra's
/// roll-pitch-yaw (the URDF convention, checked against hand-written
/// matrices in `inertial_rpy_rotates_the_tensor` and
/// `fixed_joint_between_moving_joints_folds_into_the_next_origin`). The text
/// keeps the sampled angles: recovering them from the pose is ill-conditioned
/// near pitch = ±π/2.
fn sampled_origin(t: [f64; 3], r: [f64; 3]) -> (Isometry3<f64>, String) {
    let pose = Isometry3::from_parts(
        Translation3::new(t[0], t[1], t[2]),
        UnitQuaternion::from_euler_angles(r[0], r[1], r[2]),
    );
    (pose, origin(t, r))
}

/// `<inertial>` of a body, centre of mass as origin, tensor in link axes.
fn inertial_xml(b: &RigidBody) -> String {
    let (c, i) = (b.com, b.inertia_com);
    format!(
        r#"<inertial><origin xyz="{} {} {}"/><mass value="{}"/><inertia ixx="{}" ixy="{}" ixz="{}" iyy="{}" iyz="{}" izz="{}"/></inertial>"#,
        c.x,
        c.y,
        c.z,
        b.mass,
        i[(0, 0)],
        i[(0, 1)],
        i[(0, 2)],
        i[(1, 1)],
        i[(1, 2)],
        i[(2, 2)]
    )
}

/// The URDF text of a chain: links `l0 … ln`, joints as in the chain
/// (`continuous` for an unlimited revolute joint) at the `<origin>` texts
/// `origins`, and a fixed `tool` link at `tool`.
fn write_urdf(chain: &SerialChain, origins: &[String], tool: &str) -> String {
    let mut xml = String::from(r#"<robot name="hand"><link name="l0"/>"#);
    for (i, (joint, b)) in chain.joints().iter().zip(chain.bodies()).enumerate() {
        let kind = match (joint.kind, joint.limits) {
            (JointKind::Prismatic, _) => "prismatic",
            (JointKind::Revolute, Some(_)) => "revolute",
            (JointKind::Revolute, None) => "continuous",
        };
        let a = joint.axis;
        write!(
            xml,
            r#"<link name="l{k}">{inertial}</link><joint name="{name}" type="{kind}">{origin}<parent link="l{i}"/><child link="l{k}"/><axis xyz="{} {} {}"/>"#,
            a.x,
            a.y,
            a.z,
            k = i + 1,
            inertial = inertial_xml(b),
            name = joint.name,
            origin = origins[i],
        )
        .unwrap();
        if let Some([lo, hi]) = joint.limits {
            write!(
                xml,
                r#"<limit lower="{lo}" upper="{hi}" effort="1" velocity="1"/>"#
            )
            .unwrap();
        }
        write!(
            xml,
            r#"<dynamics damping="{}" friction="{}"/></joint>"#,
            joint.damping, joint.coulomb
        )
        .unwrap();
    }
    write!(
        xml,
        r#"<link name="tool"/><joint name="tool_joint" type="fixed">{}<parent link="l{}"/><child link="tool"/></joint></robot>"#,
        tool,
        chain.dof()
    )
    .unwrap();
    xml
}

fn any_pose() -> impl Strategy<Value = (Isometry3<f64>, String)> {
    (
        prop::array::uniform3(-0.5..0.5f64),
        prop::array::uniform3(-3.0..3.0f64),
    )
        .prop_map(|(t, r)| sampled_origin(t, r))
}

fn any_joint() -> impl Strategy<Value = (Joint, String)> {
    (
        0..3usize,
        any_pose(),
        prop::array::uniform3(-1.0..1.0f64),
        -2.0..0.0f64,
        0.1..2.0f64,
        0.0..3.0f64,
        0.0..1.0f64,
    )
        .prop_filter_map(
            "zero axis",
            |(kind, (origin, text), axis, lo, hi, damping, coulomb)| {
                let axis = Vector3::from(axis);
                if axis.norm() < 0.1 {
                    return None;
                }
                let mut joint = if kind == 2 {
                    Joint::prismatic("j", origin, axis)
                } else {
                    Joint::revolute("j", origin, axis)
                }
                .ok()?;
                joint.limits = (kind != 0).then_some([lo, hi]);
                joint.damping = damping;
                joint.coulomb = coulomb;
                Some((joint, text))
            },
        )
}

/// A random chain with its joint and tool `<origin>` texts, and a `q`.
fn any_chain() -> impl Strategy<Value = (SerialChain, Vec<String>, String, Vec<f64>)> {
    prop::collection::vec((any_joint(), any_body()), 1..=7).prop_flat_map(|parts| {
        let n = parts.len();
        let (joints, bodies): (Vec<_>, Vec<_>) = parts.into_iter().unzip();
        let (mut joints, origins): (Vec<_>, Vec<_>) = joints.into_iter().unzip();
        for (i, j) in joints.iter_mut().enumerate() {
            j.name = format!("j{}", i + 1);
        }
        let chain = SerialChain::new(joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap();
        (any_pose(), prop::collection::vec(-3.0..3.0f64, n)).prop_map(move |((tool, text), q)| {
            let chain = chain.clone().with_tool("tool", tool).unwrap();
            (chain, origins.clone(), text, q)
        })
    })
}

proptest! {
    /// A chain written as URDF and read back has the same joints, the same
    /// body and tool poses at random `q`, and the same inertial parameters.
    #[test]
    fn hand_built_chain_round_trips((chain, origins, tool, q) in any_chain()) {
        let read = SerialChain::from_urdf_str(&write_urdf(&chain, &origins, &tool), "tool").unwrap();
        prop_assert_eq!(read.dof(), chain.dof());
        prop_assert_eq!(read.tool_name(), "tool");
        prop_assert_eq!(read.gravity(), chain.gravity());
        let (a, b) = (body_poses(&chain, &q), body_poses(&read, &q));
        for i in 0..chain.dof() {
            prop_assert!(max_diff(&a[i].to_homogeneous(), &b[i].to_homogeneous()) < 1e-12, "body {}", i + 1);
            let (ja, jb) = (&chain.joints()[i], &read.joints()[i]);
            prop_assert_eq!(ja.kind, jb.kind);
            prop_assert_eq!(ja.limits, jb.limits);
            prop_assert_eq!((ja.damping, ja.coulomb), (jb.damping, jb.coulomb));
            prop_assert_eq!(&ja.name, &jb.name);
            let (pa, pb) = (chain.bodies()[i].parameters(), read.bodies()[i].parameters());
            for k in 0..10 {
                prop_assert!((pa[k] - pb[k]).abs() < 1e-12, "body {} parameter {k}", i + 1);
            }
        }
        prop_assert!(max_diff(&tool_pose(&chain, &q), &tool_pose(&read, &q)) < 1e-12);
    }
}

const LINK_XYZ: [f64; 3] = [0.05, -0.02, 0.1];
const LINK_RPY: [f64; 3] = [0.3, -0.7, 1.1];
const LINK_MOMENTS: [f64; 3] = [0.02, 0.03, 0.04];
const FIXED_XYZ: [f64; 3] = [0.2, 0.1, -0.05];
const FIXED_RPY: [f64; 3] = [-0.4, 0.9, 0.25];
const PAYLOAD_XYZ: [f64; 3] = [0.03, 0.04, -0.06];
const PAYLOAD_RPY: [f64; 3] = [1.2, 0.1, -0.8];
const PAYLOAD_MOMENTS: [f64; 3] = [0.01, 0.015, 0.012];

fn inertial(xyz: [f64; 3], rpy: [f64; 3], mass: f64, moments: [f64; 3]) -> String {
    format!(
        r#"<inertial><origin xyz="{} {} {}" rpy="{} {} {}"/><mass value="{mass}"/><inertia ixx="{}" ixy="0" ixz="0" iyy="{}" iyz="0" izz="{}"/></inertial>"#,
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2], moments[0], moments[1], moments[2]
    )
}

fn origin(xyz: [f64; 3], rpy: [f64; 3]) -> String {
    format!(
        r#"<origin xyz="{} {} {}" rpy="{} {} {}"/>"#,
        xyz[0], xyz[1], xyz[2], rpy[0], rpy[1], rpy[2]
    )
}

/// One revolute link `l1` with a payload on a fixed joint, and a massive
/// link fixed to the base.
fn payload_urdf() -> String {
    format!(
        r#"<robot name="payload">
          <link name="base"/>
          <link name="plate">{plate}</link>
          <joint name="plate_joint" type="fixed"><parent link="base"/><child link="plate"/></joint>
          <link name="l1">{link}</link>
          <joint name="j1" type="revolute"><origin xyz="0 0 0.3"/><parent link="base"/><child link="l1"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
          <link name="payload">{payload}</link>
          <joint name="fix" type="fixed">{fixed}<parent link="l1"/><child link="payload"/></joint>
        </robot>"#,
        plate = inertial([0.1, 0.0, 0.0], [0.0; 3], 7.0, [1.0, 1.0, 1.0]),
        link = inertial(LINK_XYZ, LINK_RPY, 2.0, LINK_MOMENTS),
        payload = inertial(PAYLOAD_XYZ, PAYLOAD_RPY, 0.5, PAYLOAD_MOMENTS),
        fixed = origin(FIXED_XYZ, FIXED_RPY),
    )
}

/// `[m, m c, I about the origin]` of a part: centre of mass `c`, tensor
/// `R diag(moments) Rᵀ` about it.
fn origin_parameters(mass: f64, c: Vector3<f64>, r: Matrix3<f64>, moments: [f64; 3]) -> [f64; 10] {
    let ic = r * Matrix3::from_diagonal(&Vector3::from(moments)) * r.transpose();
    let io = ic + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * mass;
    let h = c * mass;
    [
        mass,
        h.x,
        h.y,
        h.z,
        io[(0, 0)],
        io[(0, 1)],
        io[(1, 1)],
        io[(0, 2)],
        io[(1, 2)],
        io[(2, 2)],
    ]
}

/// The payload merged into body 1, on the path (tool = payload) and as a
/// fixed branch (tool = l1), equals the sum of the two parts' parameters
/// about body 1's origin, each part's tensor rotated by its `rpy`.
#[test]
fn fixed_child_is_merged_into_its_moving_body() {
    let link = origin_parameters(
        2.0,
        Vector3::from(LINK_XYZ),
        rotation(&urdf_origin([0.0; 3], LINK_RPY)),
        LINK_MOMENTS,
    );
    let fixed = urdf_origin(FIXED_XYZ, FIXED_RPY);
    let payload_com = fixed
        .transform_point(&Vector3::from(PAYLOAD_XYZ).into())
        .coords;
    let payload_axes = rotation(&fixed) * rotation(&urdf_origin([0.0; 3], PAYLOAD_RPY));
    let payload = origin_parameters(0.5, payload_com, payload_axes, PAYLOAD_MOMENTS);
    let xml = payload_urdf();
    for tool in ["payload", "l1"] {
        let chain = SerialChain::from_urdf_str(&xml, tool).unwrap();
        assert_eq!(chain.dof(), 1);
        let merged = chain.bodies()[0].parameters();
        for k in 0..10 {
            let direct = link[k] + payload[k];
            assert!(
                (merged[k] - direct).abs() < TOL,
                "{tool}: parameter {k}: {} vs {direct}",
                merged[k]
            );
        }
        assert_eq!(chain.bodies()[0].name, "l1");
    }
    let on_path = SerialChain::from_urdf_str(&xml, "payload").unwrap();
    assert!(max_diff(&on_path.tool().to_homogeneous(), &fixed) < TOL);
}

/// The inertial `rpy` rotates the tensor into the link frame as
/// `R I Rᵀ`, `R = Rot_z(y) Rot_y(p) Rot_x(r)` (not `Rᵀ I R`).
#[test]
fn inertial_rpy_rotates_the_tensor() {
    let xml = format!(
        r#"<robot name="r"><link name="base"/><link name="l1">{}</link>
        <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/></joint></robot>"#,
        inertial(LINK_XYZ, LINK_RPY, 2.0, LINK_MOMENTS)
    );
    let chain = SerialChain::from_urdf_str(&xml, "l1").unwrap();
    let r = rotation(&urdf_origin([0.0; 3], LINK_RPY));
    let d = Matrix3::from_diagonal(&Vector3::from(LINK_MOMENTS));
    let b = &chain.bodies()[0];
    assert!((b.inertia_com - r * d * r.transpose()).abs().max() < TOL);
    assert!((b.inertia_com - r.transpose() * d * r).abs().max() > 1e-3);
    assert!((b.com - Vector3::from(LINK_XYZ)).abs().max() < TOL);
}

/// A fixed joint between two moving joints folds into the second joint's
/// origin: body poses equal the product of the URDF origins written out.
#[test]
fn fixed_joint_between_moving_joints_folds_into_the_next_origin() {
    let (o1, f, o2) = (
        ([0.0, 0.0, 0.2], [0.0, 0.0, 0.0]),
        (FIXED_XYZ, FIXED_RPY),
        ([0.1, 0.2, 0.0], [0.5, -0.3, 0.2]),
    );
    let xml = format!(
        r#"<robot name="r"><link name="base"/><link name="l1"/><link name="mid">{mid}</link><link name="l2"/>
        <joint name="j1" type="continuous">{o1}<parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint>
        <joint name="f" type="fixed">{f}<parent link="l1"/><child link="mid"/></joint>
        <joint name="j2" type="continuous">{o2}<parent link="mid"/><child link="l2"/><axis xyz="0 0 1"/></joint>
        </robot>"#,
        mid = inertial([0.0; 3], [0.0; 3], 1.5, [0.1, 0.1, 0.1]),
        o1 = origin(o1.0, o1.1),
        f = origin(f.0, f.1),
        o2 = origin(o2.0, o2.1),
    );
    let chain = SerialChain::from_urdf_str(&xml, "l2").unwrap();
    assert_eq!(chain.dof(), 2);
    assert_eq!(chain.bodies()[0].mass, 1.5);
    assert_eq!(chain.bodies()[1].mass, 0.0);
    for q in [[0.0, 0.0], [0.7, -1.3], [-2.5, 2.9]] {
        let b1 = urdf_origin(o1.0, o1.1) * rot_z(q[0]);
        let b2 = b1 * urdf_origin(f.0, f.1) * urdf_origin(o2.0, o2.1) * rot_z(q[1]);
        let poses = body_poses(&chain, &q);
        assert!(max_diff(&poses[0].to_homogeneous(), &b1) < TOL);
        assert!(max_diff(&poses[1].to_homogeneous(), &b2) < TOL);
    }
}

fn one_joint(kind: &str, extra: &str) -> String {
    format!(
        r#"<robot name="r"><link name="base"/><link name="l1"/>
        <joint name="j1" type="{kind}"><origin xyz="0.1 0 0.2" rpy="0 0.5 0"/><parent link="base"/><child link="l1"/>
        <axis xyz="0 2 0"/>{extra}</joint></robot>"#
    )
}

const LIMIT: &str = r#"<limit lower="-0.5" upper="1.5" effort="1" velocity="1"/>"#;

/// `continuous` and `revolute` move alike; only `revolute` has limits.
#[test]
fn continuous_and_revolute_joints() {
    let revolute = SerialChain::from_urdf_str(&one_joint("revolute", LIMIT), "l1").unwrap();
    let continuous = SerialChain::from_urdf_str(&one_joint("continuous", LIMIT), "l1").unwrap();
    assert_eq!(revolute.joints()[0].kind, JointKind::Revolute);
    assert_eq!(continuous.joints()[0].kind, JointKind::Revolute);
    assert_eq!(revolute.joints()[0].limits, Some([-0.5, 1.5]));
    assert_eq!(continuous.joints()[0].limits, None);
    for q in [-2.0, 0.3, 3.0] {
        assert!(max_diff(&tool_pose(&revolute, &[q]), &tool_pose(&continuous, &[q])) < TOL);
    }
}

/// A prismatic joint slides its body along the unit axis, in the joint frame.
#[test]
fn prismatic_joint_slides_along_its_axis() {
    let chain = SerialChain::from_urdf_str(&one_joint("prismatic", LIMIT), "l1").unwrap();
    assert_eq!(chain.joints()[0].kind, JointKind::Prismatic);
    assert_eq!(chain.joints()[0].limits, Some([-0.5, 1.5]));
    let frame = urdf_origin([0.1, 0.0, 0.2], [0.0, 0.5, 0.0]);
    for q in [-0.4, 0.0, 1.2] {
        let expected = frame * chain_urdf_support::trans(0.0, q, 0.0);
        assert!(max_diff(&tool_pose(&chain, &[q]), &expected) < TOL);
    }
}

/// `<dynamics>` gives the friction; a link without `<inertial>` is massless.
#[test]
fn dynamics_and_missing_inertial() {
    let xml = one_joint(
        "revolute",
        &format!(r#"{LIMIT}<dynamics damping="0.7" friction="0.2"/>"#),
    );
    let chain = SerialChain::from_urdf_str(&xml, "l1").unwrap();
    assert_eq!(
        (chain.joints()[0].damping, chain.joints()[0].coulomb),
        (0.7, 0.2)
    );
    assert_eq!(chain.bodies()[0].parameters(), [0.0; 10]);
    let tuned = chain.with_gravity(Vector3::new(0.0, -9.8, 0.0)).unwrap();
    assert_eq!(tuned.gravity(), &Vector3::new(0.0, -9.8, 0.0));
    assert!(
        tuned
            .with_gravity(Vector3::new(f64::NAN, 0.0, 0.0))
            .is_err()
    );
}

#[test]
fn unknown_tool_lists_the_links() {
    let err = SerialChain::from_urdf_str(&payload_urdf(), "gripper").unwrap_err();
    let ModelError::UnknownFrame { name, known } = &err else {
        panic!("{err:?}")
    };
    assert_eq!(name, "gripper");
    assert_eq!(known, &["base", "plate", "l1", "payload"]);
    let message = err.to_string();
    for link in known {
        assert!(message.contains(link.as_str()), "{message}");
    }
}

#[test]
fn unsupported_joints_are_refused() {
    for kind in ["floating", "planar"] {
        let err = SerialChain::from_urdf_str(&one_joint(kind, ""), "l1").unwrap_err();
        assert_eq!(
            err,
            ModelError::UnsupportedJoint {
                name: "j1".into(),
                kind: kind.into()
            }
        );
    }
}

/// Two arms on one base: a moving joint off the base-to-tool path.
#[test]
fn moving_branch_off_the_path_is_refused() {
    let xml = r#"<robot name="r"><link name="base"/><link name="a"/><link name="b"/>
        <joint name="ja" type="continuous"><parent link="base"/><child link="a"/></joint>
        <joint name="jb" type="continuous"><parent link="base"/><child link="b"/></joint></robot>"#;
    let err = SerialChain::from_urdf_str(xml, "a").unwrap_err();
    assert!(
        matches!(&err, ModelError::NotAChain { name, .. } if name == "jb"),
        "{err:?}"
    );
    assert!(SerialChain::from_urdf_str(xml, "b").is_err());
}

#[test]
fn loops_and_forests_are_refused() {
    let joint = |name: &str, parent: &str, child: &str| {
        format!(
            r#"<joint name="{name}" type="continuous"><parent link="{parent}"/><child link="{child}"/></joint>"#
        )
    };
    let robot = |links: &[&str], joints: &[String]| {
        let links: String = links
            .iter()
            .map(|l| format!(r#"<link name="{l}"/>"#))
            .collect();
        format!(r#"<robot name="r">{links}{}</robot>"#, joints.concat())
    };
    // The structure is checked before the tool is looked up.
    let cases = [
        (
            robot(
                &["base", "a", "b"],
                &[
                    joint("j1", "base", "a"),
                    joint("j2", "base", "b"),
                    joint("j3", "a", "b"),
                ],
            ),
            "two parent joints",
        ),
        (
            robot(&["a", "b"], &[joint("j1", "a", "b"), joint("j2", "b", "a")]),
            "every link has a parent",
        ),
        (
            robot(
                &["base", "t", "a", "b"],
                &[
                    joint("j1", "base", "t"),
                    joint("j2", "a", "b"),
                    joint("j3", "b", "a"),
                ],
            ),
            "ancestors form a closed loop",
        ),
        (
            robot(&["base", "t", "other"], &[joint("j1", "base", "t")]),
            "second root",
        ),
    ];
    for (xml, expected) in &cases {
        let err = SerialChain::from_urdf_str(xml, "t").unwrap_err();
        assert!(
            matches!(&err, ModelError::NotAChain { why, .. } if why.contains(expected)),
            "{xml}: {err:?}"
        );
    }
}

#[test]
fn malformed_text_and_missing_files_are_errors() {
    for xml in [
        "",
        "<robot",
        "<robot name=\"r\"><link name=\"a\"></robot>",
        r#"<robot name="r"><link name="a"/><joint name="j" type="continuous"><parent link="a"/><child link="nowhere"/></joint></robot>"#,
        r#"<robot name="r"><link name="a"/><link name="a"/></robot>"#,
    ] {
        let err = SerialChain::from_urdf_str(xml, "a").unwrap_err();
        assert!(matches!(err, ModelError::Urdf { .. }), "{xml}: {err:?}");
    }
    let err = SerialChain::from_urdf_file("/nonexistent/robot.urdf", "a").unwrap_err();
    assert!(
        matches!(&err, ModelError::Urdf { why } if why.contains("/nonexistent/robot.urdf")),
        "{err:?}"
    );
}

#[test]
fn non_physical_data_name_the_element() {
    let link = |inertia: &str| {
        format!(
            r#"<robot name="r"><link name="base"/><link name="l1"><inertial><mass value="{inertia}"/></inertial></link>
            <joint name="j1" type="continuous"><parent link="base"/><child link="l1"/></joint></robot>"#
        )
    };
    let triangle = link(r#"1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="3"#);
    let negative = link(r#"-1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"#);
    for xml in [triangle, negative] {
        let err = SerialChain::from_urdf_str(&xml, "l1").unwrap_err();
        let ModelError::InElement { element, source } = &err else {
            panic!("{err:?}")
        };
        assert_eq!(element, "link \"l1\"");
        assert!(
            matches!(**source, ModelError::NonPhysical { .. }),
            "{source:?}"
        );
    }
    // A revolute joint without <limit> (URDF 1.0 reads it as [0, 0]).
    let err = SerialChain::from_urdf_str(&one_joint("revolute", ""), "l1").unwrap_err();
    assert!(
        matches!(&err, ModelError::InElement { element, .. } if element == "joint \"j1\""),
        "{err:?}"
    );
    let err = SerialChain::from_urdf_str(
        &one_joint("revolute", LIMIT).replace("0 2 0", "0 0 0"),
        "l1",
    )
    .unwrap_err();
    assert!(
        matches!(&err, ModelError::InElement { element, .. } if element == "joint \"j1\""),
        "{err:?}"
    );
    // No moving joint between the root and the tool.
    let xml = r#"<robot name="r"><link name="a"/><link name="b"/>
        <joint name="f" type="fixed"><parent link="a"/><child link="b"/></joint></robot>"#;
    let err = SerialChain::from_urdf_str(xml, "b").unwrap_err();
    assert!(matches!(err, ModelError::TooFewJoints { .. }), "{err:?}");
}

#[test]
fn massive_body_fixed_to_the_base_is_ignored() {
    let chain = SerialChain::from_urdf_str(&payload_urdf(), "l1").unwrap();
    let total: f64 = chain.bodies().iter().map(|b| b.mass).sum();
    assert!((total - 2.5).abs() < TOL, "{total}");
}
