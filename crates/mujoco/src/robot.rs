//! A robot description compiled by MuJoCo, with one torque (motor) actuator
//! per joint of the controller's model and every [`Mismatch`] setting
//! applied: [`MujocoRobot::from_urdf`].

use crate::settings::PlantSettings;
use crate::{Mismatch, MujocoError};
use mujoco_rs::mujoco_c::{mjtJoint, mjtLimited, mjtTrn};
use mujoco_rs::prelude::{MjEditError, MjModel, MjSpec, MjtObjBase, SpecItem};
use selfmotion_model::chain::{JointKind, SerialChain};

/// The MuJoCo version the bindings (`mujoco-rs = "=7.0.0"`) were generated for.
pub const MUJOCO_VERSION: &str = "3.17.0";

/// Checks that the libmujoco this program loaded is [`MUJOCO_VERSION`]
/// (mujoco-rs would panic on a mismatch).
///
/// # Errors
/// [`MujocoError::LibraryVersion`] naming both versions.
pub fn check_library_version() -> Result<(), MujocoError> {
    let found = mujoco_rs::mujoco_version();
    if found == MUJOCO_VERSION {
        Ok(())
    } else {
        Err(MujocoError::LibraryVersion {
            found: found.to_string(),
            expected: MUJOCO_VERSION,
        })
    }
}

/// Where joint `i` of the controller's model lives in MuJoCo's arrays.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) struct JointAddress {
    /// Index into `qpos`.
    pub qpos: usize,
    /// Index into `qvel`, `qacc`, `qfrc_*` and the rows of `M`.
    pub dof: usize,
    /// Index of its motor actuator (into `ctrl`, `actuator_force`).
    pub actuator: usize,
}

/// A MuJoCo model of the controller's robot: compiled in-process from the
/// same URDF the controller's model reads (never through MJCF saved by
/// MuJoCo, which rounds numbers to 6 digits), with
///
/// - one motor actuator per joint (`gear = 1`, so `ctrl` is the joint
///   torque), unlimited unless [`Mismatch::torque_limits`] says otherwise;
/// - every joint's `armature`, `frictionloss`, `damping` and `limited` set
///   from [`Mismatch`], and its `actfrclimited` off (MuJoCo would make the
///   URDF's `effort` a force range and clip torques silently);
/// - gravity that of the controller's chain, the timestep and integrator of
///   [`PlantSettings`].
///
/// The joints are matched by name, so MuJoCo's joint order does not matter.
pub struct MujocoRobot {
    pub(crate) model: MjModel,
    pub(crate) joints: Vec<JointAddress>,
    pub(crate) settings: PlantSettings,
}

impl std::fmt::Debug for MujocoRobot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MujocoRobot")
            .field("joints", &self.joints)
            .field("settings", &self.settings)
            .finish_non_exhaustive()
    }
}

impl MujocoRobot {
    /// Compiles `urdf` (the text of the URDF that `chain` was read from)
    /// with `settings`, matching `chain`'s joints by name.
    ///
    /// # Errors
    /// [`MujocoError::LibraryVersion`]; [`MujocoError::NulCharacter`];
    /// MuJoCo's [`MujocoError::Parse`] and [`MujocoError::Compile`] messages;
    /// [`MujocoError::JointNotFound`] and [`MujocoError::JointKind`] when a
    /// joint of `chain` has no joint of its name and kind in MuJoCo,
    /// [`MujocoError::DegreesOfFreedom`] when MuJoCo has other joints too;
    /// bad `settings` ([`PlantSettings::check`]).
    pub fn from_urdf(
        urdf: &str,
        chain: &SerialChain,
        settings: PlantSettings,
    ) -> Result<Self, MujocoError> {
        check_library_version()?;
        settings.check(chain.dof())?;
        no_nul("robot description", urdf)?;
        for joint in chain.joints() {
            no_nul("joint name", &joint.name)?;
        }
        let mut spec = MjSpec::from_xml_string(urdf).map_err(|e| MujocoError::Parse {
            message: edit_message(e),
        })?;
        configure(&mut spec, chain, &settings)?;
        let model = spec.compile().map_err(|e| MujocoError::Compile {
            message: edit_message(e),
        })?;
        let joints = addresses(&model, chain)?;
        Ok(Self {
            model,
            joints,
            settings,
        })
    }

    /// Number of joints `n` (of the controller's model, and MuJoCo's `nv`).
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The settings the model was compiled with.
    pub fn settings(&self) -> &PlantSettings {
        &self.settings
    }

    /// The compiled MuJoCo model (read-only), for what this crate does not
    /// wrap.
    pub fn model(&self) -> &MjModel {
        &self.model
    }
}

fn no_nul(what: &'static str, text: &str) -> Result<(), MujocoError> {
    match text.find('\0') {
        None => Ok(()),
        Some(position) => Err(MujocoError::NulCharacter { what, position }),
    }
}

fn edit_message(error: MjEditError) -> String {
    match error {
        MjEditError::ParseFailed(m)
        | MjEditError::CompileFailed(m)
        | MjEditError::OperationFailed(m) => m,
        other => format!("{other:?}"),
    }
}

/// The name of the motor of joint `index`.
fn actuator_name(index: usize) -> String {
    format!("selfmotion_motor_{index}")
}

fn kind_name(kind: JointKind) -> &'static str {
    match kind {
        JointKind::Revolute => "revolute",
        JointKind::Prismatic => "prismatic",
    }
}

fn mujoco_kind_name(kind: mjtJoint) -> &'static str {
    match kind {
        mjtJoint::mjJNT_HINGE => "revolute (hinge)",
        mjtJoint::mjJNT_SLIDE => "prismatic (slide)",
        mjtJoint::mjJNT_BALL => "a ball joint",
        mjtJoint::mjJNT_FREE => "a free joint",
    }
}

fn limited(on: bool) -> mjtLimited {
    if on {
        mjtLimited::mjLIMITED_TRUE
    } else {
        mjtLimited::mjLIMITED_FALSE
    }
}

/// Applies `settings` to the parsed `spec` and adds the motors.
fn configure(
    spec: &mut MjSpec,
    chain: &SerialChain,
    settings: &PlantSettings,
) -> Result<(), MujocoError> {
    let option = spec.option_mut();
    option.timestep = settings.timestep;
    option.integrator = settings.integrator.ffi() as i32;
    option.gravity = (*chain.gravity()).into();
    let Mismatch {
        armature,
        frictionloss,
        damping,
        torque_limits,
        joint_limits,
    } = &settings.mismatch;
    for (index, joint) in chain.joints().iter().enumerate() {
        let not_found = || MujocoError::JointNotFound {
            index,
            name: joint.name.clone(),
        };
        let mj = spec.joint_mut(&joint.name).ok_or_else(not_found)?;
        let expected = match joint.kind {
            JointKind::Revolute => mjtJoint::mjJNT_HINGE,
            JointKind::Prismatic => mjtJoint::mjJNT_SLIDE,
        };
        if mj.type_() != expected {
            return Err(MujocoError::JointKind {
                name: joint.name.clone(),
                expected: kind_name(joint.kind),
                found: mujoco_kind_name(mj.type_()),
            });
        }
        mj.set_armature(armature[index]);
        mj.set_frictionloss(frictionloss[index]);
        let mut poly = [0.0; 3];
        poly[0] = damping[index];
        *mj.damping_mut() = poly;
        mj.set_limited(limited(*joint_limits));
        mj.set_actfrclimited(mjtLimited::mjLIMITED_FALSE);
    }
    for (index, joint) in chain.joints().iter().enumerate() {
        let motor = spec.add_actuator();
        motor.set_to_motor();
        motor.set_trntype(mjtTrn::mjTRN_JOINT);
        motor.set_target(&joint.name);
        motor
            .set_name(&actuator_name(index))
            .map_err(|e| MujocoError::Compile {
                message: edit_message(e),
            })?;
        motor.set_ctrllimited(mjtLimited::mjLIMITED_FALSE);
        match torque_limits {
            Some(limits) => {
                motor.set_forcelimited(mjtLimited::mjLIMITED_TRUE);
                *motor.forcerange_mut() = [-limits[index], limits[index]];
            }
            None => motor.set_forcelimited(mjtLimited::mjLIMITED_FALSE),
        }
    }
    Ok(())
}

/// The MuJoCo addresses of `chain`'s joints in the compiled `model`.
fn addresses(model: &MjModel, chain: &SerialChain) -> Result<Vec<JointAddress>, MujocoError> {
    let n = chain.dof();
    let nv = model.ffi().nv as usize;
    if nv != n {
        return Err(MujocoError::DegreesOfFreedom {
            mujoco: nv,
            model: n,
        });
    }
    chain
        .joints()
        .iter()
        .enumerate()
        .map(|(index, joint)| {
            let id = model
                .name_to_id(MjtObjBase::mjOBJ_JOINT, &joint.name)
                .ok_or_else(|| MujocoError::JointNotFound {
                    index,
                    name: joint.name.clone(),
                })?;
            let actuator = model
                .name_to_id(MjtObjBase::mjOBJ_ACTUATOR, &actuator_name(index))
                .ok_or_else(|| MujocoError::Compile {
                    message: format!("actuator of joint {index} missing after compilation"),
                })?;
            Ok(JointAddress {
                qpos: model.jnt_qposadr()[id] as usize,
                dof: model.jnt_dofadr()[id] as usize,
                actuator,
            })
        })
        .collect()
}
