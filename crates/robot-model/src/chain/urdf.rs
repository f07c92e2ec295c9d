//! Serial chains from URDF descriptions (cargo feature `urdf`, on by
//! default), parsed with the `urdf-rs` crate; the mapping is stated on
//! [`SerialChain::from_urdf_str`].

use super::{Joint, JointKind, RigidBody, SerialChain, merge};
use crate::ModelError;
use nalgebra::{Isometry3, Matrix3, Translation3, UnitQuaternion, Vector3};
use std::collections::HashMap;
use std::path::Path;
use urdf_rs::JointType;

/// Gravity of chains read from URDF (m/s², world frame).
const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

impl SerialChain {
    /// The serial chain from the root link of the URDF text `xml` to the link
    /// named `tool`, whose frame becomes the tool frame (cargo feature `urdf`,
    /// on by default).
    ///
    /// The model is one open serial chain, and the description is mapped so:
    /// - `revolute` and `continuous` joints become [`JointKind::Revolute`]
    ///   (limits from `<limit lower upper>` for `revolute`, none for
    ///   `continuous` or where URDF ≥ 1.2 leaves a bound out), `prismatic`
    ///   becomes [`JointKind::Prismatic`]; `floating`, `planar` and
    ///   `spherical` are refused; `<mimic>` is ignored (each joint stays
    ///   independent);
    /// - a joint's `<origin>` is its frame in the parent link's frame, `rpy`
    ///   meaning `R = Rot_z(yaw) Rot_y(pitch) Rot_x(roll)` as in the URDF
    ///   specification; `<axis>` defaults to `1 0 0` and is normalised;
    /// - `<dynamics damping friction>` becomes [`Joint::damping`] and
    ///   [`Joint::coulomb`];
    /// - a link's `<inertial>`: `origin xyz` is the centre of mass, `origin
    ///   rpy` the axes in which `<inertia>` (about the centre of mass) is
    ///   written, so the tensor becomes `R I Rᵀ` in the link frame; a link
    ///   without `<inertial>` is massless;
    /// - fixed joints are merged: a link attached by a fixed joint adds its
    ///   mass, first moment and inertia (moved into the frame, parallel-axis
    ///   theorem) to the moving body it hangs from, or to the base, which the
    ///   dynamics ignore; fixed joints between two moving joints fold into the
    ///   next joint's origin; those after the last moving joint give the tool
    ///   pose;
    /// - the root link's frame is the world frame (base pose identity);
    ///   gravity is `[0, 0, −9.81]` m/s² (change it with
    ///   [`SerialChain::with_gravity`]).
    ///
    /// Refused structures: a link with two parent joints, a closed loop, more
    /// than one root, and a moving joint off the root-to-tool path (the model
    /// cannot carry a branch that moves; fixed branches are merged as above).
    ///
    /// # Errors
    /// [`ModelError::Urdf`] for text that is not a readable URDF or a joint
    /// that names an unknown link, [`ModelError::UnknownFrame`] (listing the
    /// links) for an unknown `tool`, [`ModelError::UnsupportedJoint`],
    /// [`ModelError::NotAChain`], [`ModelError::InElement`] wrapping the
    /// error of a link whose inertial data are not physical or a joint whose
    /// data are invalid, and [`ModelError::TooFewJoints`] if no moving joint
    /// lies between the root and `tool`.
    pub fn from_urdf_str(xml: &str, tool: &str) -> Result<Self, ModelError> {
        let robot =
            urdf_rs::read_from_string(xml).map_err(|e| ModelError::Urdf { why: e.to_string() })?;
        chain_from_robot(&robot, tool)
    }

    /// [`SerialChain::from_urdf_str`] on the contents of the file at `path`.
    ///
    /// # Errors
    /// [`ModelError::Urdf`] if the file cannot be read, then as
    /// [`SerialChain::from_urdf_str`].
    pub fn from_urdf_file(path: impl AsRef<Path>, tool: &str) -> Result<Self, ModelError> {
        let path = path.as_ref();
        let xml = std::fs::read_to_string(path).map_err(|e| ModelError::Urdf {
            why: format!("{}: {e}", path.display()),
        })?;
        Self::from_urdf_str(&xml, tool)
    }
}

/// The links and joints of a description as a tree: `parent[l]` is the joint
/// whose child is link `l`.
struct Tree<'a> {
    robot: &'a urdf_rs::Robot,
    index: HashMap<&'a str, usize>,
    parent: Vec<Option<usize>>,
    /// `(parent link, child link)` of every joint.
    ends: Vec<(usize, usize)>,
}

impl<'a> Tree<'a> {
    fn new(robot: &'a urdf_rs::Robot) -> Result<Self, ModelError> {
        let mut index = HashMap::with_capacity(robot.links.len());
        for (i, link) in robot.links.iter().enumerate() {
            if index.insert(link.name.as_str(), i).is_some() {
                return Err(ModelError::Urdf {
                    why: format!("two links are named {:?}", link.name),
                });
            }
        }
        let mut parent = vec![None; robot.links.len()];
        let mut ends = Vec::with_capacity(robot.joints.len());
        for (j, joint) in robot.joints.iter().enumerate() {
            if matches!(
                joint.joint_type,
                JointType::Floating | JointType::Planar | JointType::Spherical
            ) {
                return Err(ModelError::UnsupportedJoint {
                    name: joint.name.clone(),
                    kind: format!("{:?}", joint.joint_type).to_lowercase(),
                });
            }
            let find = |name: &str| {
                index.get(name).copied().ok_or_else(|| ModelError::Urdf {
                    why: format!("joint {:?} refers to an unknown link {name:?}", joint.name),
                })
            };
            let (p, c) = (find(&joint.parent.link)?, find(&joint.child.link)?);
            if parent[c].replace(j).is_some() {
                return Err(ModelError::NotAChain {
                    name: joint.child.link.clone(),
                    why: "the link has two parent joints (a closed loop)",
                });
            }
            ends.push((p, c));
        }
        let tree = Self {
            robot,
            index,
            parent,
            ends,
        };
        tree.check_single_root()?;
        Ok(tree)
    }

    /// One root, and every link reaches it (no loop among the parents).
    fn check_single_root(&self) -> Result<(), ModelError> {
        let links = &self.robot.links;
        let mut roots = (0..links.len()).filter(|&l| self.parent[l].is_none());
        if roots.next().is_none() {
            return Err(ModelError::NotAChain {
                name: self.robot.name.clone(),
                why: "every link has a parent joint (a closed loop)",
            });
        }
        if let Some(second) = roots.next() {
            return Err(ModelError::NotAChain {
                name: links[second].name.clone(),
                why: "a second root link (the description is not one tree)",
            });
        }
        for start in 0..links.len() {
            let mut link = start;
            for _ in 0..=links.len() {
                match self.parent[link] {
                    Some(j) => link = self.ends[j].0,
                    None => break,
                }
            }
            if self.parent[link].is_some() {
                return Err(ModelError::NotAChain {
                    name: links[start].name.clone(),
                    why: "the link's ancestors form a closed loop",
                });
            }
        }
        Ok(())
    }

    /// The joints from the root to link `tool`, in order.
    fn path_to(&self, tool: usize) -> Vec<usize> {
        let mut path = Vec::new();
        let mut link = tool;
        while let Some(j) = self.parent[link] {
            path.push(j);
            link = self.ends[j].0;
        }
        path.reverse();
        path
    }
}

fn chain_from_robot(robot: &urdf_rs::Robot, tool: &str) -> Result<SerialChain, ModelError> {
    let tree = Tree::new(robot)?;
    let tool_link = *tree
        .index
        .get(tool)
        .ok_or_else(|| ModelError::UnknownFrame {
            name: tool.to_owned(),
            known: robot.links.iter().map(|l| l.name.clone()).collect(),
        })?;
    let path = tree.path_to(tool_link);
    let mut on_path = vec![false; robot.links.len()];
    for &j in &path {
        on_path[tree.ends[j].0] = true;
        on_path[tree.ends[j].1] = true;
    }
    on_path[tool_link] = true;

    // Each path link's body with the fixed branches hanging from it, in its frame.
    let mut gathered = robot
        .links
        .iter()
        .map(link_body)
        .collect::<Result<Vec<_>, _>>()?;
    for link in (0..robot.links.len()).filter(|&l| !on_path[l]) {
        let (anchor, pose) = fixed_anchor(&tree, link, &on_path)?;
        let moved = merge::express(&gathered[link], &pose);
        gathered[anchor] = moved
            .and_then(|b| merge::combine(&gathered[anchor], &b))
            .map_err(|e| in_link(&robot.links[anchor].name, e))?;
    }

    // Walk the path: moving joints start bodies, fixed ones merge into them.
    let mut joints = Vec::new();
    let mut bodies: Vec<RigidBody> = Vec::new();
    let mut offset = Isometry3::identity();
    for &j in &path {
        let joint = &robot.joints[j];
        let child = tree.ends[j].1;
        let origin = offset * pose(&joint.origin);
        match kind(joint) {
            None => {
                offset = origin;
                if let Some(body) = bodies.last_mut() {
                    *body = merge::express(&gathered[child], &offset)
                        .and_then(|b| merge::combine(body, &b))
                        .map_err(|e| in_link(&robot.links[child].name, e))?;
                }
            }
            Some(kind) => {
                joints.push(chain_joint(joint, kind, origin)?);
                bodies.push(gathered[child].clone());
                offset = Isometry3::identity();
            }
        }
    }
    let names: Vec<String> = joints.iter().map(|j: &Joint| j.name.clone()).collect();
    let chain = SerialChain::new(joints, bodies, Vector3::from(GRAVITY)).map_err(|e| match e {
        ModelError::NonPhysical { link, .. } if (1..=names.len()).contains(&link) => {
            in_joint(&names[link - 1], e)
        }
        other => other,
    })?;
    chain.with_tool(tool, offset)
}

/// The path link that the off-path `link` hangs from, and `link`'s pose in
/// it, through fixed joints only.
fn fixed_anchor(
    tree: &Tree<'_>,
    link: usize,
    on_path: &[bool],
) -> Result<(usize, Isometry3<f64>), ModelError> {
    let mut pose = Isometry3::identity();
    let mut at = link;
    while !on_path[at] {
        // Every off-path link has a parent: the single root is on the path.
        let Some(j) = tree.parent[at] else { break };
        let joint = &tree.robot.joints[j];
        if kind(joint).is_some() {
            return Err(ModelError::NotAChain {
                name: joint.name.clone(),
                why: "a moving joint off the root-to-tool path (the model is one serial chain)",
            });
        }
        pose = self::pose(&joint.origin) * pose;
        at = tree.ends[j].0;
    }
    Ok((at, pose))
}

/// The chain's joint kind of a URDF joint, `None` for a fixed joint.
fn kind(joint: &urdf_rs::Joint) -> Option<JointKind> {
    match joint.joint_type {
        JointType::Revolute | JointType::Continuous => Some(JointKind::Revolute),
        JointType::Prismatic => Some(JointKind::Prismatic),
        _ => None,
    }
}

fn chain_joint(
    joint: &urdf_rs::Joint,
    kind: JointKind,
    origin: Isometry3<f64>,
) -> Result<Joint, ModelError> {
    let axis = Vector3::from(joint.axis.xyz.0);
    let mut out = match kind {
        JointKind::Revolute => Joint::revolute(joint.name.clone(), origin, axis),
        JointKind::Prismatic => Joint::prismatic(joint.name.clone(), origin, axis),
    }
    .map_err(|e| in_joint(&joint.name, e))?;
    let [lower, upper] = [joint.limit.lower, joint.limit.upper];
    // URDF ≥ 1.2 writes an omitted limit as ±∞: no limit.
    let limited =
        joint.joint_type != JointType::Continuous && lower.is_finite() && upper.is_finite();
    out.limits = limited.then_some([lower, upper]);
    if let Some(dynamics) = &joint.dynamics {
        out.damping = dynamics.damping;
        out.coulomb = dynamics.friction;
    }
    Ok(out)
}

/// A link's inertial data in its own frame, checked for physical consistency.
fn link_body(link: &urdf_rs::Link) -> Result<RigidBody, ModelError> {
    let inertial = &link.inertial;
    let i = &inertial.inertia;
    let tensor = Matrix3::new(
        i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz,
    );
    let own = RigidBody::new(
        link.name.clone(),
        inertial.mass.value,
        Vector3::zeros(),
        tensor,
    );
    own.and_then(|body| merge::express(&body, &pose(&inertial.origin)))
        .map_err(|e| in_link(&link.name, e))
}

/// A URDF `<origin xyz rpy>` as a pose: `Trans(xyz) · Rot_z(y) Rot_y(p) Rot_x(r)`.
fn pose(origin: &urdf_rs::Pose) -> Isometry3<f64> {
    let [x, y, z] = origin.xyz.0;
    let [roll, pitch, yaw] = origin.rpy.0;
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_euler_angles(roll, pitch, yaw),
    )
}

fn in_link(name: &str, source: ModelError) -> ModelError {
    ModelError::InElement {
        element: format!("link {name:?}"),
        source: Box::new(source),
    }
}

fn in_joint(name: &str, source: ModelError) -> ModelError {
    ModelError::InElement {
        element: format!("joint {name:?}"),
        source: Box::new(source),
    }
}
