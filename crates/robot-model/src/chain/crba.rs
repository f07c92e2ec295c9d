//! The joint-space inertia matrix of a serial chain by the composite-rigid-body
//! algorithm (Featherstone, *Rigid Body Dynamics Algorithms*, 2008, ch. 6),
//! generic over the scalar, in the base frame.
//!
//! Every spatial quantity is expressed in the axes of the base body, at its
//! origin (`M` does not depend on the frame chosen). There the composite
//! inertia of bodies `k … n` is a plain sum, `I^c_k = Σ_{i≥k} I_i`, with no
//! transform between bodies, and the motion subspace `s_k` of every joint is
//! a fixed 6-vector at a given `θ`. So
//!
//! ```text
//! M_jk = s_jᵀ I^c_k s_k   (j ≤ k),
//! ```
//!
//! one force `F_k = I^c_k s_k` per joint and one dot product per entry: the
//! backward sweep of Featherstone's CRBA, where carrying `F_k` to the ancestors'
//! frames is the identity. The O(n) part moves each body's inertia `I_i`
//! (10 parameters `π_i`, body axes, about the body origin) into the base frame.

use super::JointKind;
use super::frames::{Frames, Motion, Real};
use super::regressor::BODY_PARAMETERS;
use nalgebra::{Matrix3, Vector3};

/// A spatial inertia `[[Ī, [h]ₓ]; [[h]ₓᵀ, m 1]]` at a frame's origin: mass
/// `m`, first moment `h = m c` and the rotational inertia `Ī` about the
/// origin, stored as its upper triangle `[Ī_xx, Ī_xy, Ī_yy, Ī_xz, Ī_yz, Ī_zz]`
/// (the order of the body parameters).
#[derive(Debug, Clone, Copy)]
struct SpatialInertia<T: Real> {
    mass: T,
    first_moment: Vector3<T>,
    rotational: [T; 6],
}

impl<T: Real> SpatialInertia<T> {
    fn zero() -> Self {
        Self {
            mass: T::zero(),
            first_moment: Vector3::zeros(),
            rotational: [T::zero(); 6],
        }
    }

    /// The inertia of the 10 parameters `π = [m, h, I_xx, I_xy, I_yy, I_xz,
    /// I_yz, I_zz]` of a body whose frame has rotation `r` and origin `p` in
    /// this frame: `h' = r h + m p` and, with `h_r = r h`,
    /// `Ī' = r Ī rᵀ + p·(h_r + h') 1 − h_r pᵀ − p h'ᵀ`
    /// (the parallel-axis theorem for a body given by `m`, `h` and `Ī`;
    /// `h_r pᵀ + p h'ᵀ = h_r pᵀ + p h_rᵀ + m p pᵀ` is symmetric).
    fn from_body(parameters: [f64; 10], r: &Matrix3<T>, p: &Vector3<T>) -> Self {
        let [m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz] = parameters.map(T::from);
        let h = r * Vector3::new(hx, hy, hz);
        let first_moment = h + p * m;
        let shift = p.dot(&(h + first_moment));
        let ri = r * Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
        let entry = |a: usize, b: usize| {
            ri[(a, 0)] * r[(b, 0)] + ri[(a, 1)] * r[(b, 1)] + ri[(a, 2)] * r[(b, 2)]
                - h[a] * p[b]
                - p[a] * first_moment[b]
        };
        Self {
            mass: m,
            first_moment,
            rotational: [
                entry(0, 0) + shift,
                entry(0, 1),
                entry(1, 1) + shift,
                entry(0, 2),
                entry(1, 2),
                entry(2, 2) + shift,
            ],
        }
    }

    /// `self += other`.
    fn add(&mut self, other: &Self) {
        self.mass += other.mass;
        self.first_moment += other.first_moment;
        for (a, b) in self.rotational.iter_mut().zip(other.rotational) {
            *a += b;
        }
    }

    /// The force `I s = (Ī ω + h × v, m v − h × ω)` of the motion `s = (ω, v)`.
    fn force(&self, s: &Motion<T>) -> Motion<T> {
        let [xx, xy, yy, xz, yz, zz] = self.rotational;
        let w = &s.w;
        let h = &self.first_moment;
        Motion {
            w: Vector3::new(
                xx * w.x + xy * w.y + xz * w.z,
                xy * w.x + yy * w.y + yz * w.z,
                xz * w.x + yz * w.y + zz * w.z,
            ) + h.cross(&s.v),
            v: s.v * self.mass - h.cross(w),
        }
    }
}

/// Scratch memory of the CRBA: the joints' motion subspaces and the bodies'
/// inertias in the base frame.
#[derive(Debug, Clone)]
pub(crate) struct Crba<T: Real> {
    subspace: Vec<Motion<T>>,
    inertia: Vec<SpatialInertia<T>>,
}

impl<T: Real> Crba<T> {
    /// Buffers for `n` joints.
    pub fn new(n: usize) -> Self {
        Self {
            subspace: vec![Motion::zero(); n],
            inertia: vec![SpatialInertia::zero(); n],
        }
    }

    /// Writes `value(M_jk)` of the inertia matrix `M(θ;φ)` at the positions
    /// `frames` was posed at ([`Frames::pose`]) into `out` (n×n, column
    /// major, exactly symmetric), with body `i`'s parameters
    /// `π_i = parameters[10 i .. 10 i + 10]` (`parameters` holds the 10n body
    /// parameters; `value` picks the part of the scalar wanted).
    ///
    /// Forward pass: the base-frame pose `(R_i, p_i)` of body `i` from the
    /// joint poses, `s_i = (R_i S_ω, p_i × R_i S_ω)` (revolute) or `(0, R_i S_v)`
    /// (prismatic) and `I_i`;
    /// backward pass: `I^c_k = I^c_{k+1} + I_k`, `F_k = I^c_k s_k`,
    /// `M_jk = s_j · F_k`. The `Σ_i J_iᵀ I_i J_i` route this replaces
    /// needed the O(n²) body Jacobians (the joint subspaces carried to every
    /// body frame) and O(n³) dot products.
    ///
    /// Measured on the shipped Panda (n = 7, `ChainDynamics::inertia` with
    /// alternating `θ`, so that every call recomputes the joint poses, bench
    /// profile): callgrind (examples/inertia_instructions.rs) counts 6 729
    /// instructions a call, of which about 850 are the seven `sin_cos` and
    /// 225 the finiteness check of `φ`, against 11 904 for the
    /// `Σ_i J_iᵀ I_i J_i` route; criterion (benches/chain.rs,
    /// `chain7/inertia`), three alternating runs of each on the shared 2-core
    /// machine at load 4–5, medians 0.58–0.80 µs against 0.96–1.34 µs.
    pub fn inertia_matrix(
        &mut self,
        frames: &Frames<T>,
        parameters: &[f64],
        value: impl Fn(T) -> f64,
        out: &mut [f64],
    ) {
        let n = self.subspace.len();
        debug_assert_eq!((parameters.len(), out.len()), (BODY_PARAMETERS * n, n * n));
        let mut rotation = Matrix3::identity();
        let mut origin = Vector3::zeros();
        let body = frames
            .rotation
            .iter()
            .zip(&frames.translation)
            .zip(&frames.subspace)
            .zip(parameters.chunks_exact(BODY_PARAMETERS));
        let buffers = self.subspace.iter_mut().zip(self.inertia.iter_mut());
        for (i, ((((local_rotation, translation), local), pi), (subspace, inertia))) in
            body.zip(buffers).enumerate()
        {
            origin += rotation * translation;
            rotation *= local_rotation;
            *subspace = match frames.kind(i) {
                JointKind::Revolute => {
                    let w = rotation * local.w;
                    Motion {
                        w,
                        v: origin.cross(&w),
                    }
                }
                JointKind::Prismatic => Motion {
                    w: Vector3::zeros(),
                    v: rotation * local.v,
                },
            };
            let pi: [f64; BODY_PARAMETERS] = std::array::from_fn(|c| pi[c]);
            *inertia = SpatialInertia::from_body(pi, &rotation, &origin);
        }
        let mut composite = SpatialInertia::zero();
        for k in (0..n).rev() {
            composite.add(&self.inertia[k]);
            let force = composite.force(&self.subspace[k]);
            for (j, s) in self.subspace[..=k].iter().enumerate() {
                let entry = value(s.w.dot(&force.w) + s.v.dot(&force.v));
                out[j + n * k] = entry;
                out[k + n * j] = entry;
            }
        }
    }
}
