//! Sub-task objectives and the sub-task signals of section 6 (eqs. 56–61).
//!
//! A sub-task is a scalar function `β(θ) ≥ 0` of the joint angles that should
//! stay large (joint-limit distance, manipulability, ...). The controller does
//! not use β directly but
//!
//! - `y_a = exp(−k_y β)`, eq. (56), in (0, 1] while β ≥ 0;
//! - `J_s = ∂y_a/∂θ = −k_y y_a ∇βᵀ` (1×n), eq. (58);
//! - the null-space velocity reference `g = −k_s J_sᵀ y_a = k_s k_y y_a² ∇β`, eq. (60);
//! - its time derivative `ġ = (∂g/∂θ) θ̇`, which the null-space law (54) needs.
//!
//! ## Derivation of ġ (not printed in the paper)
//! With `∂y_a/∂θ = −k_y y_a ∇βᵀ`,
//!
//! `∂J_sᵀ/∂θ = −k_y (∇β ∂y_a/∂θ + y_a ∇²β) = −k_y y_a (∇²β − k_y ∇β∇βᵀ)`,
//!
//! `∂g/∂θ = −k_s (y_a ∂J_sᵀ/∂θ + J_sᵀ J_s)
//!        = k_s k_y y_a² (∇²β − k_y ∇β∇βᵀ) − k_s k_y² y_a² ∇β∇βᵀ
//!        = k_s k_y y_a² (∇²β − 2 k_y ∇β∇βᵀ)`,
//!
//! so `ġ = k_s k_y y_a² (∇²β θ̇ − 2 k_y (∇β·θ̇) ∇β)`, O(n²) without forming ∂g/∂θ.
//! (The same result follows from differentiating `g = k_s k_y y_a² ∇β` directly.)
//!
//! A sub-task implements [`SubTask`] and writes β, ∇β and ∇²β into a
//! preallocated [`SubTaskEval`]; [`SubTaskSignals::compute`] turns that into
//! the signals above. Both are allocation-free after construction.

use crate::ControlError;
use crate::finite_signal::{finite, finite_scalar};
use faer::{Col, ColRef, Mat};
use selfmotion_linalg::check::{check_col, check_mat};
use selfmotion_model::ModelError;

/// A sub-task objective `β(θ)` (dimensionless, ≥ 0 where the sub-task is met)
/// with its gradient and Hessian, the inputs of eqs. (56)–(60).
///
/// An implementation is immutable; [`SubTask::Workspace`] holds every buffer
/// an evaluation needs (a sub-task that depends on a task map owns the map and
/// its workspace), so [`SubTask::evaluate`] needs only θ and never allocates.
pub trait SubTask {
    /// Preallocated scratch memory for [`SubTask::evaluate`].
    type Workspace;

    /// Number of joints `n`.
    fn dof(&self) -> usize;

    /// A workspace sized for this sub-task (the only allocation).
    fn workspace(&self) -> Self::Workspace;

    /// Writes `β(θ)`, `∇β(θ)` (n) and `∇²β(θ)` (n×n) into `out`; θ in rad (n).
    ///
    /// # Errors
    /// Wrong sizes of `theta` or `out`, non-finite θ, or a failure of the
    /// quantities β is built from (for example the task map).
    fn evaluate(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        out: &mut SubTaskEval,
    ) -> Result<(), ControlError>;
}

/// The value, gradient and Hessian of a sub-task function at one θ:
/// `β(θ)`, `∇β = ∂β/∂θ` (n, 1/rad) and `∇²β = ∂²β/∂θ²` (n×n, symmetric, 1/rad²).
#[derive(Debug, Clone)]
pub struct SubTaskEval {
    /// `β(θ)`, dimensionless.
    pub beta: f64,
    /// `∇β(θ)`, n entries (1/rad).
    pub gradient: Col<f64>,
    /// `∇²β(θ)`, n×n (1/rad²).
    pub hessian: Mat<f64>,
}

impl SubTaskEval {
    /// A zeroed evaluation for `n` joints (the only allocation).
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            beta: 0.0,
            gradient: Col::zeros(n),
            hessian: Mat::zeros(n, n),
        }
    }

    /// Number of joints `n` it is sized for.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.gradient.nrows()
    }

    /// Checks that the buffers are sized for `n` joints (contents not read).
    ///
    /// # Errors
    /// [`ModelError::Dimension`] naming the wrong buffer.
    pub fn check_dof(&self, n: usize) -> Result<(), ControlError> {
        selfmotion_linalg::check::check_shape("sub-task gradient", self.gradient.nrows(), 1, n, 1)?;
        selfmotion_linalg::check::check_shape(
            "sub-task hessian",
            self.hessian.nrows(),
            self.hessian.ncols(),
            n,
            n,
        )?;
        Ok(())
    }
}

/// Checks the sub-task gains: `k_y` finite and > 0 (eq. 56), `k_s` finite and
/// ≥ 0 (eq. 60; `k_s = 0` switches the sub-task off).
///
/// # Errors
/// [`ControlError::InvalidGain`] naming the bad gain.
pub fn check_sub_task_gains(k_y: f64, k_s: f64) -> Result<(), ControlError> {
    if !(k_y.is_finite() && k_y > 0.0) {
        return Err(ControlError::InvalidGain {
            name: "k_y",
            value: k_y,
            rule: "finite and > 0",
        });
    }
    if !(k_s.is_finite() && k_s >= 0.0) {
        return Err(ControlError::InvalidGain {
            name: "k_s",
            value: k_s,
            rule: "finite and >= 0",
        });
    }
    Ok(())
}

/// The sub-task signals of eqs. (56)–(60) and `ġ` at one state, in
/// preallocated buffers; [`SubTaskSignals::compute`] fills them.
#[derive(Debug, Clone)]
pub struct SubTaskSignals {
    y_a: f64,
    y_a_rate: f64,
    j_s: Col<f64>,
    g: Col<f64>,
    g_rate: Col<f64>,
}

impl SubTaskSignals {
    /// Zeroed signals for `n` joints (the only allocation).
    #[must_use]
    pub fn new(n: usize) -> Self {
        Self {
            y_a: 1.0,
            y_a_rate: 0.0,
            j_s: Col::zeros(n),
            g: Col::zeros(n),
            g_rate: Col::zeros(n),
        }
    }

    /// Number of joints `n` it is sized for.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.g.nrows()
    }

    /// Computes the signals from a sub-task evaluation `eval` at θ and the
    /// joint rate `dtheta` = θ̇ (n, rad/s), gains `k_y` > 0, `k_s` ≥ 0:
    ///
    /// - `y_a = exp(−k_y β)`, eq. (56);
    /// - `J_s = −k_y y_a ∇βᵀ`, eq. (58);
    /// - `ẏ_a = J_s θ̇`, eq. (57);
    /// - `g = −k_s J_sᵀ y_a = k_s k_y y_a² ∇β` (rad/s), eq. (60);
    /// - `ġ = k_s k_y y_a² (∇²β θ̇ − 2 k_y (∇β·θ̇) ∇β)` (rad/s²), derived in the
    ///   module docs.
    ///
    /// With `k_s = 0`, `g` and `ġ` are exactly zero (the sub-task is off).
    /// β < 0 (a sub-task violated, for example a joint past one limit) gives
    /// `y_a > 1`; that is not an error, it is what the controller must see.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] for bad gains; [`ModelError`] sizes or
    /// non-finite entries of `eval` or `dtheta`; [`ControlError::NonFiniteSignal`]
    /// if a signal overflows (for example `y_a`, β very negative). On error
    /// the signals are unspecified.
    pub fn compute(
        &mut self,
        k_y: f64,
        k_s: f64,
        eval: &SubTaskEval,
        dtheta: ColRef<'_, f64>,
    ) -> Result<(), ControlError> {
        check_sub_task_gains(k_y, k_s)?;
        let n = self.dof();
        eval.check_dof(n)?;
        if !eval.beta.is_finite() {
            return Err(ModelError::NonFinite {
                what: "beta",
                index: 0,
                value: eval.beta,
            }
            .into());
        }
        check_col("sub-task gradient", eval.gradient.as_ref(), n)?;
        check_mat("sub-task hessian", eval.hessian.as_ref(), n, n)?;
        check_col("dtheta", dtheta, n)?;
        self.update(k_y, k_s, eval, dtheta)
    }

    /// [`SubTaskSignals::compute`] for the controller, whose gains are valid
    /// by construction and whose `θ̇` was checked once at the step's
    /// boundary: computes the signals and checks that each is finite (the
    /// sub-task's output enters only through them, and a non-finite β, ∇β or
    /// ∇²β shows in them).
    ///
    /// # Errors
    /// [`ModelError::Dimension`] for buffers not sized for `n` joints;
    /// [`ControlError::NonFiniteSignal`] naming the first non-finite signal
    /// (`beta`, `y_a`, `g`, `g_rate`).
    pub(crate) fn update(
        &mut self,
        k_y: f64,
        k_s: f64,
        eval: &SubTaskEval,
        dtheta: ColRef<'_, f64>,
    ) -> Result<(), ControlError> {
        let n = self.dof();
        // A sub-task's evaluation may have resized the buffers it was given.
        eval.check_dof(n)?;
        finite_scalar("beta", eval.beta)?;
        let y_a = (-k_y * eval.beta).exp();
        finite_scalar("y_a", y_a)?;
        let grad = eval.gradient.as_ref();
        let grad_dot_rate: f64 = (0..n).map(|i| grad[i] * dtheta[i]).sum();
        self.y_a = y_a;
        self.y_a_rate = -k_y * y_a * grad_dot_rate;
        for i in 0..n {
            self.j_s[i] = -k_y * y_a * grad[i];
        }
        if k_s == 0.0 {
            self.g.as_mut().fill(0.0);
            self.g_rate.as_mut().fill(0.0);
            return Ok(());
        }
        let scale = k_s * k_y * y_a * y_a;
        let hess = eval.hessian.as_ref();
        for i in 0..n {
            self.g[i] = scale * grad[i];
            let hess_rate: f64 = (0..n).map(|j| hess[(i, j)] * dtheta[j]).sum();
            self.g_rate[i] = scale * (hess_rate - 2.0 * k_y * grad_dot_rate * grad[i]);
        }
        finite("g", self.g.as_ref())?;
        finite("g_rate", self.g_rate.as_ref())
    }

    /// `y_a = exp(−k_y β)`, eq. (56), dimensionless.
    #[must_use]
    pub fn y_a(&self) -> f64 {
        self.y_a
    }

    /// `ẏ_a = J_s θ̇`, eq. (57), 1/s.
    #[must_use]
    pub fn y_a_rate(&self) -> f64 {
        self.y_a_rate
    }

    /// `J_sᵀ = −k_y y_a ∇β` (n, 1/rad): the transpose of the 1×n row of eq. (58).
    #[must_use]
    pub fn j_s_transpose(&self) -> ColRef<'_, f64> {
        self.j_s.as_ref()
    }

    /// `g = −k_s J_sᵀ y_a`, eq. (60), n entries (rad/s).
    #[must_use]
    pub fn g(&self) -> ColRef<'_, f64> {
        self.g.as_ref()
    }

    /// `ġ = (∂g/∂θ) θ̇`, n entries (rad/s²); see the module docs for ∂g/∂θ.
    #[must_use]
    pub fn g_rate(&self) -> ColRef<'_, f64> {
        self.g_rate.as_ref()
    }
}
