//! Plain recursive Newton–Euler inverse dynamics (Featherstone's RNEA) in
//! 6×6 Plücker form, written independently of the regressor so that each
//! checks the other.

use super::{JointKind, SerialChain};
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Scratch memory of the RNEA: one transform, motion subspace and wrench per
/// body.
#[derive(Debug, Clone)]
pub(crate) struct Rnea {
    transform: Vec<Matrix6<f64>>,
    subspace: Vec<Vector6<f64>>,
    wrench: Vec<Vector6<f64>>,
}

/// Copies a 3×3 block into a 6×6 matrix at block `(row, col)` (blocks of 3).
fn put(m: &mut Matrix6<f64>, row: usize, col: usize, block: &Matrix3<f64>) {
    m.fixed_view_mut::<3, 3>(3 * row, 3 * col).copy_from(block);
}

/// Motion cross-product operator `crm(v) = [[ω]ₓ 0; [v]ₓ [ω]ₓ]`, `v = (ω, v)`.
fn motion_cross(v: &Vector6<f64>) -> Matrix6<f64> {
    let w = Vector3::new(v[0], v[1], v[2]).cross_matrix();
    let l = Vector3::new(v[3], v[4], v[5]).cross_matrix();
    let mut m = Matrix6::zeros();
    put(&mut m, 0, 0, &w);
    put(&mut m, 1, 0, &l);
    put(&mut m, 1, 1, &w);
    m
}

/// Spatial inertia at the body origin from `π = [m, h, I_xx, I_xy, I_yy,
/// I_xz, I_yz, I_zz]`: `[[Ī, [h]ₓ]; [[h]ₓᵀ, m 1]]`.
fn spatial_inertia(pi: &[f64]) -> Matrix6<f64> {
    let h = Vector3::new(pi[1], pi[2], pi[3]).cross_matrix();
    let inertia = Matrix3::new(
        pi[4], pi[5], pi[7], pi[5], pi[6], pi[8], pi[7], pi[8], pi[9],
    );
    let mut m = Matrix6::zeros();
    put(&mut m, 0, 0, &inertia);
    put(&mut m, 0, 1, &h);
    put(&mut m, 1, 0, &h.transpose());
    put(&mut m, 1, 1, &(Matrix3::identity() * pi[0]));
    m
}

impl Rnea {
    pub fn new(n: usize) -> Self {
        Self {
            transform: vec![Matrix6::zeros(); n],
            subspace: vec![Vector6::zeros(); n],
            wrench: vec![Vector6::zeros(); n],
        }
    }

    /// Writes the rigid-body torques `τ_i = S_iᵀ f_i` into `tau` (friction
    /// not included). Forward: `X_i = [[Rᵀ, 0]; [−Rᵀ[p]ₓ, Rᵀ]]` from the
    /// joint transform `ⁱ⁻¹T_i = (R, p)`, `v_i = X_i v_{i−1} + S_i q̇_i`,
    /// `a_i = X_i a_{i−1} + S_i q̈_i + crm(v_i) S_i q̇_i` with `a_0 = (0, −g)`,
    /// `f_i = I_i a_i − crm(v_i)ᵀ I_i v_i`. Backward: `f_{i−1} += X_iᵀ f_i`.
    /// `body_parameters[10 i..10 i + 10]` is `π_i`.
    pub fn torques(
        &mut self,
        chain: &SerialChain,
        q: &[f64],
        dq: &[f64],
        ddq: &[f64],
        body_parameters: &[f64],
        tau: &mut [f64],
    ) {
        let g = chain
            .base()
            .rotation
            .inverse_transform_vector(chain.gravity());
        let mut velocity = Vector6::zeros();
        let mut acceleration = Vector6::new(0.0, 0.0, 0.0, -g.x, -g.y, -g.z);
        for (i, joint) in chain.joints().iter().enumerate() {
            let pose = joint.transform(q[i]);
            let rt = pose.rotation.to_rotation_matrix().matrix().transpose();
            let p = pose.translation.vector.cross_matrix();
            let x = &mut self.transform[i];
            *x = Matrix6::zeros();
            put(x, 0, 0, &rt);
            put(x, 1, 0, &(-rt * p));
            put(x, 1, 1, &rt);
            let k = joint.axis.into_inner();
            let s = match joint.kind {
                JointKind::Revolute => Vector6::new(k.x, k.y, k.z, 0.0, 0.0, 0.0),
                JointKind::Prismatic => Vector6::new(0.0, 0.0, 0.0, k.x, k.y, k.z),
            };
            velocity = *x * velocity + s * dq[i];
            let crm = motion_cross(&velocity);
            acceleration = *x * acceleration + s * ddq[i] + crm * s * dq[i];
            let inertia = spatial_inertia(&body_parameters[10 * i..10 * i + 10]);
            self.wrench[i] = inertia * acceleration - crm.transpose() * (inertia * velocity);
            self.subspace[i] = s;
        }
        for i in (0..q.len()).rev() {
            tau[i] = self.subspace[i].dot(&self.wrench[i]);
            if i > 0 {
                let parent = self.transform[i].transpose() * self.wrench[i];
                self.wrench[i - 1] += parent;
            }
        }
    }
}
