//! Body-frame spatial kinematics of a serial chain, generic over the scalar
//! (`f64`, or `num_dual::Dual64` for derivatives along a direction).
//!
//! Featherstone's conventions: a motion vector `(ω, v)` holds the angular
//! velocity and the velocity of the frame's origin, both in the frame's axes;
//! a spatial acceleration `(ω̇, a)` is its time derivative as a spatial vector
//! (the classical acceleration of the origin is `a + ω × v`).

use super::{JointKind, SerialChain};
use nalgebra::{Matrix3, RealField, Vector3};
use num_dual::Dual64;

/// The scalars the recursions run on: `f64` and `num_dual::Dual64`.
pub(crate) trait Real: RealField + Copy + From<f64> {
    /// Bit-for-bit equality (both parts of a dual number; `PartialEq` of a
    /// dual number compares only the real part).
    fn same_bits(&self, other: &Self) -> bool;
}

impl Real for f64 {
    fn same_bits(&self, other: &Self) -> bool {
        self.to_bits() == other.to_bits()
    }
}

impl Real for Dual64 {
    fn same_bits(&self, other: &Self) -> bool {
        self.re.to_bits() == other.re.to_bits() && self.eps.to_bits() == other.eps.to_bits()
    }
}

/// A spatial motion vector `(ω, v)` (rad/s, m/s, or their rates).
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Motion<T: Real> {
    /// Angular part.
    pub w: Vector3<T>,
    /// Linear part (at the frame origin).
    pub v: Vector3<T>,
}

impl<T: Real> Motion<T> {
    pub fn zero() -> Self {
        Self {
            w: Vector3::zeros(),
            v: Vector3::zeros(),
        }
    }

    /// The same motion in a child frame whose pose in this frame is `(r, p)`:
    /// `ω' = rᵀ ω`, `v' = rᵀ (v + ω × p)`.
    pub fn in_child(&self, r: &Matrix3<T>, p: &Vector3<T>) -> Self {
        Self {
            w: r.tr_mul(&self.w),
            v: r.tr_mul(&(self.v + self.w.cross(p))),
        }
    }

    /// Spatial cross product of motions `self ×ₘ m = (ω × ω_m, ω × v_m + v × ω_m)`.
    pub fn cross(&self, m: &Self) -> Self {
        Self {
            w: self.w.cross(&m.w),
            v: self.w.cross(&m.v) + self.v.cross(&m.w),
        }
    }

    /// `self + k m`.
    pub fn add_scaled(&self, m: &Self, k: T) -> Self {
        Self {
            w: self.w + m.w * k,
            v: self.v + m.v * k,
        }
    }
}

/// The constant geometry of one joint in the scalar `T`.
#[derive(Debug, Clone)]
struct JointGeometry<T: Real> {
    origin_rotation: Matrix3<T>,
    origin_translation: Vector3<T>,
    axis: Vector3<T>,
    kind: JointKind,
    /// `[O k kᵀ, O (1 − k kᵀ), O [k]ₓ]` for the origin rotation `O` and the
    /// unit axis `k`, so that `O Rot(k, q) = O k kᵀ + cos q O (1 − k kᵀ) +
    /// sin q O [k]ₓ` (Rodrigues: `Rot(k, q) = k kᵀ + cos q (1 − k kᵀ) +
    /// sin q [k]ₓ`): 18 products a revolute pose.
    rodrigues: [Matrix3<T>; 3],
}

/// Poses, velocities and accelerations of the bodies of a chain (all in body
/// axes), with the joint state they were computed from.
#[derive(Debug, Clone)]
pub(crate) struct Frames<T: Real> {
    geometry: Vec<JointGeometry<T>>,
    /// Base acceleration `(0, −ᴮg)` (gravity in the base frame, negated).
    base_acceleration: Motion<T>,
    /// Joint positions, rates and accelerations the caller loads.
    pub q: Vec<T>,
    pub dq: Vec<T>,
    pub ddq: Vec<T>,
    /// `rotation[i]`, `translation[i]`: pose of body `i` in its parent's frame.
    pub rotation: Vec<Matrix3<T>>,
    pub translation: Vec<Vector3<T>>,
    /// Joint motion subspace `S_i` of joint `i` in body `i`'s frame.
    pub subspace: Vec<Motion<T>>,
    /// Spatial velocity and acceleration of body `i` in its own frame.
    pub velocity: Vec<Motion<T>>,
    pub acceleration: Vec<Motion<T>>,
    /// Scratch: joint subspaces carried out to a later body's frame.
    pub carried: Vec<Motion<T>>,
    /// The `q` that `rotation`, `translation` and `subspace` were computed
    /// from, once `posed`: the poses are reused while the same `q` (bit for
    /// bit) comes back (a controller step evaluates the chain's dynamics six
    /// times at one `θ`, four of them in `f64`).
    posed_q: Vec<T>,
    posed: bool,
}

impl<T: Real> Frames<T> {
    /// Frames for `chain`, with every state zero.
    pub fn new(chain: &SerialChain) -> Self {
        let n = chain.dof();
        let real = |x: f64| <T as From<f64>>::from(x);
        let geometry = chain
            .joints()
            .iter()
            .map(|joint| {
                let origin = joint.origin.rotation.to_rotation_matrix().into_inner();
                let k = joint.axis.into_inner();
                let along = origin * k * k.transpose();
                JointGeometry {
                    origin_rotation: origin.map(real),
                    origin_translation: joint.origin.translation.vector.map(real),
                    axis: k.map(real),
                    kind: joint.kind,
                    rodrigues: [along, origin - along, origin * k.cross_matrix()]
                        .map(|m| m.map(real)),
                }
            })
            .collect();
        let g = chain
            .base()
            .rotation
            .inverse_transform_vector(chain.gravity());
        Self {
            geometry,
            base_acceleration: Motion {
                w: Vector3::zeros(),
                v: -g.map(real),
            },
            q: vec![T::zero(); n],
            dq: vec![T::zero(); n],
            ddq: vec![T::zero(); n],
            rotation: vec![Matrix3::identity(); n],
            translation: vec![Vector3::zeros(); n],
            subspace: vec![Motion::zero(); n],
            velocity: vec![Motion::zero(); n],
            acceleration: vec![Motion::zero(); n],
            carried: vec![Motion::zero(); n],
            posed_q: vec![T::zero(); n],
            posed: false,
        }
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        self.geometry.len()
    }

    /// Kind of joint `i`.
    pub fn kind(&self, i: usize) -> JointKind {
        self.geometry[i].kind
    }

    /// The forward pass from the loaded `q, dq, ddq`: poses
    /// `ⁱ⁻¹T_i = origin_i · motion_i(q_i)` (kept if `q` is the last one), and
    /// `v_i = X_i v_{i−1} + S_i q̇_i`,
    /// `a_i = X_i a_{i−1} + S_i q̈_i + v_i ×ₘ S_i q̇_i`,
    /// from `v_0 = 0` and `a_0 = (0, −g)` if `gravity`, else `a_0 = 0`.
    pub fn forward(&mut self, gravity: bool) {
        self.pose();
        let mut velocity = Motion::zero();
        let mut acceleration = if gravity {
            self.base_acceleration
        } else {
            Motion::zero()
        };
        for i in 0..self.dof() {
            let (rotation, translation) = (&self.rotation[i], &self.translation[i]);
            let subspace = self.subspace[i];
            velocity = velocity
                .in_child(rotation, translation)
                .add_scaled(&subspace, self.dq[i]);
            acceleration = acceleration
                .in_child(rotation, translation)
                .add_scaled(&subspace, self.ddq[i])
                .add_scaled(&velocity.cross(&subspace), self.dq[i]);
            self.velocity[i] = velocity;
            self.acceleration[i] = acceleration;
        }
    }

    /// Poses and joint subspaces of every body from the loaded `q`, unless
    /// they are those of the same `q` already.
    pub fn pose(&mut self) {
        let n = self.dof();
        if self.posed && (0..n).all(|i| self.q[i].same_bits(&self.posed_q[i])) {
            return;
        }
        for (i, g) in self.geometry.iter().enumerate() {
            let q = self.q[i];
            let (rotation, translation, subspace) = match g.kind {
                JointKind::Revolute => (
                    {
                        let (s, c) = q.sin_cos();
                        let [along, across, cross] = &g.rodrigues;
                        along + across * c + cross * s
                    },
                    g.origin_translation,
                    Motion {
                        w: g.axis,
                        v: Vector3::zeros(),
                    },
                ),
                JointKind::Prismatic => (
                    g.origin_rotation,
                    g.origin_translation + g.origin_rotation * g.axis * q,
                    Motion {
                        w: Vector3::zeros(),
                        v: g.axis,
                    },
                ),
            };
            self.rotation[i] = rotation;
            self.translation[i] = translation;
            self.subspace[i] = subspace;
            self.posed_q[i] = q;
        }
        self.posed = true;
    }

    /// Calls `visit(i, carried)` for each body `i` in order, where
    /// `carried[j]` (`j ≤ i`) is the motion subspace of joint `j` expressed in
    /// body `i`'s frame (`X_{i←j} S_j`); O(n²) motion transforms in all.
    pub fn for_each_body(&mut self, mut visit: impl FnMut(usize, &Self, &[Motion<T>])) {
        let mut carried = std::mem::take(&mut self.carried);
        for i in 0..self.dof() {
            for s in &mut carried[..i] {
                *s = s.in_child(&self.rotation[i], &self.translation[i]);
            }
            carried[i] = self.subspace[i];
            visit(i, self, &carried[..=i]);
        }
        self.carried = carried;
    }
}
