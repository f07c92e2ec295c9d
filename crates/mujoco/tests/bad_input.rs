//! Bad input gives an error naming the problem, never a panic: a
//! description MuJoCo cannot parse or compile, joint names that differ
//! between the controller's model and MuJoCo, bad settings, bad states,
//! torques and periods.

mod common;

use common::{panda_chain, panda_plant, panda_urdf};
use faer::ColRef;
use selfmotion_mujoco::{MujocoError, MujocoPlant, MujocoRobot, PlantSettings};
use selfmotion_sim::Plant;

fn build(urdf: &str, settings: PlantSettings) -> Result<MujocoRobot, MujocoError> {
    MujocoRobot::from_urdf(urdf, &panda_chain(), settings)
}

fn exact() -> PlantSettings {
    PlantSettings::exact(&panda_chain())
}

#[test]
fn a_description_mujoco_cannot_parse_is_reported_with_its_message() {
    let broken = panda_urdf().replace("</robot>", "");
    match build(&broken, exact()) {
        Err(MujocoError::Parse { message }) => assert!(!message.is_empty()),
        other => panic!("expected a parse error, got {other:?}"),
    }
}

#[test]
fn a_description_mujoco_cannot_compile_is_reported_with_its_message() {
    // A joint whose child link does not exist parses as XML, but MuJoCo
    // cannot build its tree.
    let urdf = panda_urdf().replace(
        r#"<child link="panda_link3"/>"#,
        r#"<child link="no_such_link"/>"#,
    );
    assert_ne!(urdf, panda_urdf());
    let err = build(&urdf, exact()).unwrap_err();
    assert!(
        matches!(&err, MujocoError::Parse { message } | MujocoError::Compile { message } if !message.is_empty()),
        "{err:?}"
    );
}

#[test]
fn a_joint_name_mujoco_does_not_have_is_named() {
    let urdf = panda_urdf().replace(r#"name="panda_joint3""#, r#"name="joint_three""#);
    assert_eq!(
        build(&urdf, exact()).unwrap_err(),
        MujocoError::JointNotFound {
            index: 2,
            name: "panda_joint3".into()
        }
    );
}

#[test]
fn a_joint_of_another_kind_is_named() {
    let urdf = panda_urdf().replacen(r#"type="revolute""#, r#"type="prismatic""#, 1);
    let err = build(&urdf, exact()).unwrap_err();
    assert!(
        matches!(err, MujocoError::JointKind { ref name, .. } if name == "panda_joint1"),
        "{err}"
    );
}

#[test]
fn settings_are_checked() {
    let mut s = exact();
    s.mismatch.armature = vec![0.0; 6];
    assert!(matches!(
        build(&panda_urdf(), s).unwrap_err(),
        MujocoError::Dimension {
            what: "armature",
            expected: 7,
            got: 6
        }
    ));
    let mut s = exact();
    s.mismatch.frictionloss[4] = -1.0;
    assert!(matches!(
        build(&panda_urdf(), s).unwrap_err(),
        MujocoError::Invalid {
            what: "frictionloss",
            index: 4,
            ..
        }
    ));
    let mut s = exact();
    s.mismatch.damping[0] = f64::NAN;
    assert!(matches!(
        build(&panda_urdf(), s).unwrap_err(),
        MujocoError::Invalid {
            what: "damping",
            index: 0,
            ..
        }
    ));
    let mut s = exact();
    s.mismatch.torque_limits = Some(vec![1.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0]);
    assert!(matches!(
        build(&panda_urdf(), s).unwrap_err(),
        MujocoError::Invalid {
            what: "torque limits",
            index: 2,
            ..
        }
    ));
    let mut s = exact();
    s.timestep = 0.0;
    assert!(matches!(
        build(&panda_urdf(), s).unwrap_err(),
        MujocoError::Invalid {
            what: "timestep",
            ..
        }
    ));
    let with_nul = panda_urdf().replace("<robot", "<robot\0");
    assert!(matches!(
        build(&with_nul, exact()).unwrap_err(),
        MujocoError::NulCharacter { .. }
    ));
}

#[test]
fn states_torques_and_periods_are_checked() {
    let chain = panda_chain();
    let robot = MujocoRobot::from_urdf(&panda_urdf(), &chain, exact()).unwrap();
    let mut theta = [0.0; 7];
    theta[5] = f64::INFINITY;
    assert!(matches!(
        MujocoPlant::new(robot, 0.0, &theta, &[0.0; 7]).unwrap_err(),
        MujocoError::Invalid {
            what: "theta",
            index: 5,
            ..
        }
    ));
    let mut plant = panda_plant(exact());
    assert!(matches!(
        plant
            .apply(ColRef::from_slice(&[0.0; 6]), 0.001)
            .unwrap_err(),
        MujocoError::Dimension { what: "torque", .. }
    ));
    let mut tau = [0.0; 7];
    tau[1] = f64::NAN;
    assert!(matches!(
        plant.apply(ColRef::from_slice(&tau), 0.001).unwrap_err(),
        MujocoError::Invalid {
            what: "torque",
            index: 1,
            ..
        }
    ));
    // 1.5 timesteps: the plant does not round the period silently.
    assert!(matches!(
        plant
            .apply(ColRef::from_slice(&[0.0; 7]), 0.0015)
            .unwrap_err(),
        MujocoError::Invalid { what: "period", .. }
    ));
    assert!(matches!(
        plant
            .apply(ColRef::from_slice(&[0.0; 7]), -0.001)
            .unwrap_err(),
        MujocoError::Invalid { what: "period", .. }
    ));
    // Nothing moved.
    assert_eq!(plant.time(), 0.0);
    assert_eq!(plant.steps(), 0);
}
