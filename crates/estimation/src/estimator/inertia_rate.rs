//! The estimator's share of the control law's `u2` (35): `(d/dt M̂) z`, formed
//! here so that the measured `θ` reaches the model only through the estimator.

use super::Estimator;
use crate::EstimationError;
use faer::reborrow::ReborrowMut;
use faer::{ColMut, ColRef};
use selfmotion_linalg::check::check_shape;
use selfmotion_linalg::dense::gemv;
use selfmotion_model::Dynamics;

/// `θ`, `θ̇` (n) and `φ̂` (p) of the last successful evaluation.
#[derive(Debug)]
pub(super) struct EvaluationPoint {
    theta: Vec<f64>,
    dtheta: Vec<f64>,
    phi_hat: Vec<f64>,
}

impl EvaluationPoint {
    /// Zeroed buffers for `n` joints and `p` parameters.
    pub(super) fn new(n: usize, p: usize) -> Self {
        Self {
            theta: vec![0.0; n],
            dtheta: vec![0.0; n],
            phi_hat: vec![0.0; p],
        }
    }

    /// Keeps copies of `θ`, `θ̇` and `φ̂` (their lengths already checked by
    /// the evaluation).
    pub(super) fn keep(
        &mut self,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi_hat: ColRef<'_, f64>,
    ) {
        copy_into(&mut self.theta, theta);
        copy_into(&mut self.dtheta, dtheta);
        copy_into(&mut self.phi_hat, phi_hat);
    }
}

/// Copies `src` into `dst` (same length): one slice copy when `src` is
/// contiguous (a tenth of the instructions of faer's indexing at n = 3).
fn copy_into(dst: &mut [f64], src: ColRef<'_, f64>) {
    match src.try_as_col_major() {
        Some(contiguous) => dst.copy_from_slice(contiguous.as_slice()),
        None => dst
            .iter_mut()
            .zip(src.iter())
            .for_each(|(slot, &value)| *slot = value),
    }
}

impl Estimator {
    /// `(d/dt M̂) z = M(θ; φ̂̇) z + Ṁ(θ, θ̇; φ̂) z` (n, N·m/s) at the `θ`, `θ̇`
    /// and state of the last successful [`Estimator::evaluate`], with its `z`
    /// (33) and projected `φ̂̇` (46): the inertia-rate term of the control
    /// law's `u2 = (1/α) Y_f φ̂̇ + (1/α)(d/dt M̂) z` (35). `M̂ = M(θ; φ̂)` is
    /// linear in `φ̂`, so its time derivative along the closed loop is the
    /// model's `M` at the parameter rate plus its `Ṁ` at the estimate.
    ///
    /// Writes it into `out` (n). `model` and `ws` must be those given to
    /// `evaluate`. Allocates nothing.
    ///
    /// # Errors
    /// [`EstimationError::NotEvaluated`]; [`EstimationError::ModelMismatch`];
    /// `out` without `n` rows; an error of the model's evaluation.
    pub fn inertia_rate_z<D: Dynamics>(
        &mut self,
        model: &D,
        ws: &mut D::Workspace,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), EstimationError> {
        self.require_evaluated()?;
        self.check_model(model)?;
        check_shape("(d/dt M_hat) z output", out.nrows(), 1, self.layout.n, 1)?;
        let point = &self.point;
        let z = self.prediction.z();
        model.inertia(
            ws,
            ColRef::from_slice(&point.theta),
            self.phi_dot.as_ref(),
            self.inertia_scratch.as_mut(),
        )?;
        gemv(out.rb_mut(), 0.0, self.inertia_scratch.as_ref(), z, 1.0)?;
        model.inertia_rate(
            ws,
            ColRef::from_slice(&point.theta),
            ColRef::from_slice(&point.dtheta),
            ColRef::from_slice(&point.phi_hat),
            self.inertia_scratch.as_mut(),
        )?;
        gemv(out.rb_mut(), 1.0, self.inertia_scratch.as_ref(), z, 1.0)?;
        Ok(())
    }
}
