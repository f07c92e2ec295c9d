//! The scratch of one controller step, allocated once.

use faer::{Col, Mat};
use selfmotion_linalg::smallest_eigenvalue::SmallestEigenvalue;

/// Intermediate signals of one step that are not [`Diagnostics`](super::Diagnostics),
/// and the step's torque before it is committed.
pub(super) struct StepBuffers {
    /// `J` (m×n).
    pub(super) jacobian: Mat<f64>,
    /// `J̇` (m×n).
    pub(super) jacobian_rate: Mat<f64>,
    /// `u_aux` (m), eq. (43).
    pub(super) u_aux: Col<f64>,
    /// `u1` (m), eq. (27).
    pub(super) u1: Col<f64>,
    /// `(d/dt M̂) z` (n), from the estimator.
    pub(super) mhat_rate_z: Col<f64>,
    /// `u2` (n), eq. (35).
    pub(super) u2: Col<f64>,
    /// `g − θ̇` (n).
    pub(super) g_minus_dtheta: Col<f64>,
    /// Scratch of the null-space input (n).
    pub(super) work: Col<f64>,
    /// `J⁺u1 + φ_N` (n), the acceleration M̂ multiplies in eq. (26).
    pub(super) acceleration: Col<f64>,
    /// The step's torque τ (n), eq. (26), until the step succeeds.
    pub(super) tau: Col<f64>,
    /// Solver of `λ_min(M̂)`.
    pub(super) eigen: SmallestEigenvalue,
}

impl StepBuffers {
    /// Buffers for `n` joints and `m` task coordinates.
    pub(super) fn new(n: usize, m: usize) -> Self {
        Self {
            jacobian: Mat::zeros(m, n),
            jacobian_rate: Mat::zeros(m, n),
            u_aux: Col::zeros(m),
            u1: Col::zeros(m),
            mhat_rate_z: Col::zeros(n),
            u2: Col::zeros(n),
            g_minus_dtheta: Col::zeros(n),
            work: Col::zeros(n),
            acceleration: Col::zeros(n),
            tau: Col::zeros(n),
            eigen: SmallestEigenvalue::new(n),
        }
    }
}
