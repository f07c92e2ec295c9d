//! Forward kinematics shared by the spatial-chain task maps: the constant
//! joint geometry of a [`SerialChain`] and a forward pass generic over the
//! scalar (`f64` and dual numbers).

use faer::{ColRef, MatMut};
use nalgebra::{Matrix3, SMatrix, Vector3};
use num_dual::DualNum;
use selfmotion_linalg::LinalgError;
use selfmotion_linalg::check::{check_col, check_shape};
use selfmotion_model::chain::{JointKind, SerialChain};

/// The scalars the recursions run on: `f64`, and dual numbers for derivatives.
pub(crate) trait Real: DualNum<Primitive = f64> + Copy {}

impl<T: DualNum<Primitive = f64> + Copy> Real for T {}

/// A constant `f64` matrix as a matrix of `T` (free for `T = f64`).
pub(crate) fn lift<T: Real, const R: usize, const C: usize>(
    m: &SMatrix<f64, R, C>,
) -> SMatrix<T, R, C> {
    m.map(T::from)
}

/// How a joint places its child body in its parent body's frame, with the
/// joint's origin rotation `R_o` folded in.
#[derive(Debug, Clone, PartialEq)]
enum Motion {
    /// `R_o Rot(a, θ) = fixed + cos θ · cosine + sin θ · sine` (Rodrigues:
    /// `fixed = R_o a aᵀ`, `cosine = R_o (1 − a aᵀ)`, `sine = R_o [a]ₓ`).
    Revolute {
        fixed: Matrix3<f64>,
        cosine: Matrix3<f64>,
        sine: Matrix3<f64>,
    },
    /// `R_o` (the joint translates by `θ a` and does not rotate).
    Prismatic { rotation: Matrix3<f64> },
}

/// The constant geometry of one joint, in its parent body's frame.
#[derive(Debug, Clone, PartialEq)]
struct JointGeometry {
    /// Origin of the joint frame (m).
    offset: Vector3<f64>,
    /// Unit joint axis `R_o a`.
    axis: Vector3<f64>,
    motion: Motion,
}

/// World-frame quantities of one evaluation, per joint.
#[derive(Debug, Clone)]
pub(crate) struct Frames<T> {
    /// World unit axes `z_j`.
    pub(crate) axis: Vec<Vector3<T>>,
    /// World joint-frame origins `p_j` (m).
    pub(crate) point: Vec<Vector3<T>>,
    /// Angular velocity `ω_{j−1}` of the parent body of joint `j` along the
    /// rate direction (rad/s), used by the tool-position rate recursion.
    pub(crate) omega: Vec<Vector3<T>>,
}

impl<T: Real> Frames<T> {
    pub(crate) fn new(n: usize) -> Self {
        let zero = Vector3::from_element(T::from(0.0));
        Self {
            axis: vec![zero; n],
            point: vec![zero; n],
            omega: vec![zero; n],
        }
    }
}

/// World pose of the tool frame: origin `p` (m) and rotation `R`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ToolPose<T: Real> {
    pub(crate) origin: Vector3<T>,
    pub(crate) rotation: Matrix3<T>,
}

/// The joint kinds, origins, axes, base pose and tool pose of a chain.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct ChainGeometry {
    base_rotation: Matrix3<f64>,
    base_translation: Vector3<f64>,
    joints: Vec<JointGeometry>,
    /// Tool frame origin in the last body's frame (m).
    tool: Vector3<f64>,
    /// Tool frame rotation in the last body's frame.
    tool_rotation: Matrix3<f64>,
}

impl ChainGeometry {
    pub(crate) fn new(chain: &SerialChain) -> Self {
        let joints = chain
            .joints()
            .iter()
            .map(|joint| {
                let rotation = joint.origin.rotation.to_rotation_matrix().into_inner();
                let a = joint.axis.into_inner();
                let motion = match joint.kind {
                    JointKind::Revolute => {
                        let outer = a * a.transpose();
                        Motion::Revolute {
                            fixed: rotation * outer,
                            cosine: rotation * (Matrix3::identity() - outer),
                            sine: rotation * a.cross_matrix(),
                        }
                    }
                    JointKind::Prismatic => Motion::Prismatic { rotation },
                };
                JointGeometry {
                    offset: joint.origin.translation.vector,
                    axis: rotation * a,
                    motion,
                }
            })
            .collect();
        Self {
            base_rotation: chain.base().rotation.to_rotation_matrix().into_inner(),
            base_translation: chain.base().translation.vector,
            joints,
            tool: chain.tool().translation.vector,
            tool_rotation: chain.tool().rotation.to_rotation_matrix().into_inner(),
        }
    }

    /// Number of joints `n`.
    /// Checks that a workspace's real frames (`frames`) fit this chain and
    /// that `theta` has n finite entries.
    pub(crate) fn check_theta(
        &self,
        frames: &Frames<f64>,
        theta: ColRef<'_, f64>,
    ) -> Result<(), LinalgError> {
        let n = self.dof();
        check_shape("workspace", frames.axis.len(), 1, n, 1)?;
        check_col("theta", theta, n)
    }

    /// Checks that a Jacobian-shaped output is m×n.
    pub(crate) fn check_out(
        &self,
        what: &'static str,
        out: &MatMut<'_, f64>,
        m: usize,
    ) -> Result<(), LinalgError> {
        check_shape(what, out.nrows(), out.ncols(), m, self.dof())
    }

    pub(crate) fn dof(&self) -> usize {
        self.joints.len()
    }

    /// Whether joint `j` is revolute (else prismatic).
    pub(crate) fn is_revolute(&self, j: usize) -> bool {
        matches!(self.joints[j].motion, Motion::Revolute { .. })
    }

    /// Forward pass `ᵂT_j = ᵂT_{j−1} · origin_j · motion_j(θ_j)`: fills the
    /// world axes `z_j` and joint origins `p_j`, returns the last body's
    /// rotation and origin.
    fn last_body<T: Real>(
        &self,
        theta: impl Fn(usize) -> T,
        frames: &mut Frames<T>,
    ) -> (Matrix3<T>, Vector3<T>) {
        let mut rotation: Matrix3<T> = lift(&self.base_rotation);
        let mut origin: Vector3<T> = lift(&self.base_translation);
        for (j, joint) in self.joints.iter().enumerate() {
            let point = origin + rotation * lift(&joint.offset);
            let axis = rotation * lift(&joint.axis);
            frames.axis[j] = axis;
            frames.point[j] = point;
            match &joint.motion {
                Motion::Revolute {
                    fixed,
                    cosine,
                    sine,
                } => {
                    let (s, c) = theta(j).sin_cos();
                    rotation *= lift(fixed) + lift(cosine) * c + lift(sine) * s;
                    origin = point;
                }
                Motion::Prismatic { rotation: r } => {
                    rotation *= lift(r);
                    origin = point + axis * theta(j);
                }
            }
        }
        (rotation, origin)
    }

    /// [`ChainGeometry::last_body`], returning the world tool origin `p` (m).
    pub(crate) fn place<T: Real>(
        &self,
        theta: impl Fn(usize) -> T,
        frames: &mut Frames<T>,
    ) -> Vector3<T> {
        let (rotation, origin) = self.last_body(theta, frames);
        origin + rotation * lift(&self.tool)
    }

    /// [`ChainGeometry::last_body`], returning the world tool pose.
    pub(crate) fn place_pose<T: Real>(
        &self,
        theta: impl Fn(usize) -> T,
        frames: &mut Frames<T>,
    ) -> ToolPose<T> {
        let (rotation, origin) = self.last_body(theta, frames);
        ToolPose {
            origin: origin + rotation * lift(&self.tool),
            rotation: rotation * lift(&self.tool_rotation),
        }
    }

    /// Column `j` of the tool-position Jacobian: `z_j × (p − p_j)` (revolute)
    /// or `z_j` (prismatic).
    pub(crate) fn column<T: Real>(
        &self,
        frames: &Frames<T>,
        tip: &Vector3<T>,
        j: usize,
    ) -> Vector3<T> {
        if self.is_revolute(j) {
            frames.axis[j].cross(&(tip - frames.point[j]))
        } else {
            frames.axis[j]
        }
    }
}
