//! Prediction error, eq. (33): `z = M̂⁻¹ (τ_f − Y_f φ̂)`, and the weighted
//! regressor `W = M̂⁻¹ Y_f` that the update law (46)–(47) needs.
//!
//! `M̂ = M(θ; φ̂)` is symmetric, so `M̂⁻ᵀ = M̂⁻¹` and eq. (46) reads
//! `φ̂̇ = Γ Wᵀ z`, eq. (47) `d/dt Γ⁻¹ = Wᵀ W`. Both products go through one
//! Cholesky factor of `M̂`; no inverse is formed.

use crate::EstimationError;
use crate::spd_factor::SpdFactor;
use faer::{Col, ColRef, Mat, MatRef};
use selfmotion_linalg::dense;

/// Buffers for eq. (33): the factor of `M̂`, `z` (n) and `W` (n×p).
#[derive(Debug)]
pub(crate) struct PredictionError {
    factor: SpdFactor,
    z: Col<f64>,
    w: Mat<f64>,
}

impl PredictionError {
    /// Buffers for `n` joints and `p` parameters.
    pub(crate) fn new(n: usize, p: usize) -> Self {
        Self {
            factor: SpdFactor::new(n),
            z: Col::zeros(n),
            w: Mat::zeros(n, p),
        }
    }

    /// Prediction error, eq. (33): factors `M̂` (n×n), then computes
    /// `z = M̂⁻¹(τ_f − Y_f φ̂)` (n, rad/s², as `θ̈`) and `W = M̂⁻¹ Y_f` (n×p).
    ///
    /// # Errors
    /// [`EstimationError::InertiaNotPositiveDefinite`] if `M̂` has no Cholesky
    /// factor, with the failed pivot and `λ_min(M̂)`.
    pub(crate) fn compute(
        &mut self,
        m_hat: MatRef<'_, f64>,
        tau_f: ColRef<'_, f64>,
        y_f: MatRef<'_, f64>,
        phi_hat: ColRef<'_, f64>,
    ) -> Result<(), EstimationError> {
        self.factor
            .factor(m_hat, "estimated inertia")
            .map_err(|e| EstimationError::InertiaNotPositiveDefinite {
                pivot: e.pivot,
                lambda_min: e.lambda_min,
            })?;
        self.z.copy_from(tau_f);
        dense::gemv(self.z.as_mut(), 1.0, y_f, phi_hat, -1.0)?;
        self.factor.solve_in_place(self.z.as_mat_mut())?;
        dense::copy(self.w.as_mut(), y_f)?;
        self.factor.solve_in_place(self.w.as_mut())?;
        Ok(())
    }

    /// `z` of the last computation (n).
    pub(crate) fn z(&self) -> ColRef<'_, f64> {
        self.z.as_ref()
    }

    /// `W = M̂⁻¹ Y_f` of the last computation (n×p).
    pub(crate) fn w(&self) -> MatRef<'_, f64> {
        self.w.as_ref()
    }

    /// The factor of `M̂` (for solves with `M̂` by the controller).
    pub(crate) fn factor_mut(&mut self) -> &mut SpdFactor {
        &mut self.factor
    }

    /// The factor of `M̂`, read only.
    pub(crate) fn factor(&self) -> &SpdFactor {
        &self.factor
    }
}
