//! Diagnostics of the closed-loop identities that need the true parameters:
//! the Lyapunov function (C1) and the filter identity (A3).

use super::Estimator;
use crate::EstimationError;
use crate::GainForm;
use faer::linalg::solvers::Solve;
use faer::{Col, ColRef, MatRef, Side};
use selfmotion_linalg::check::check_col;

impl Estimator {
    /// Lyapunov function (C1): `V₁ = ½ φ̃ᵀ Γ⁻¹ φ̃` with `φ̃ = φ − φ̂` (24), the
    /// gain from `state` and the true parameters `φ` (p); a diagnostic for
    /// (C3). Information form: `½ φ̃ᵀ R φ̃`, no allocation. Covariance form:
    /// through a Cholesky factor of `Γ`; square-root form: `½ |S⁻¹ φ̃|²`
    /// through an LU factor of `S`; these two allocate their factor (a
    /// diagnostic, not part of a controller step).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries; a covariance `Γ` that is not
    /// positive definite or a singular `S`.
    pub fn v1(&self, state: &[f64], phi_true: ColRef<'_, f64>) -> Result<f64, EstimationError> {
        let s = self.layout.split(state)?;
        check_col("phi_true", phi_true, self.layout.p)?;
        let p = self.layout.p;
        let error = |i: usize| phi_true[i] - s.phi[i];
        // The information form in place (the recorder calls this at every
        // sample); the other two through a factor of the gain.
        match self.settings.update.gain_form() {
            GainForm::Information => {
                let mut sum = 0.0;
                for j in 0..p {
                    for i in 0..p {
                        sum += error(i) * s.gain[(i, j)] * error(j);
                    }
                }
                Ok(0.5 * sum)
            }
            GainForm::Covariance => {
                let tilde = Col::from_fn(p, error);
                let factor = s.gain.llt(Side::Lower).map_err(|_| {
                    EstimationError::CovarianceNotPositiveDefinite {
                        lambda_min: smallest_eigenvalue(s.gain),
                    }
                })?;
                let solved = factor.solve(&tilde);
                Ok(0.5 * (tilde.transpose() * &solved))
            }
            GainForm::SquareRoot => {
                let solved = s.gain.partial_piv_lu().solve(Col::from_fn(p, error));
                if !solved.is_all_finite() {
                    return Err(EstimationError::SquareRootSingular);
                }
                Ok(0.5 * solved.squared_norm_l2())
            }
        }
    }

    /// Filter identity residual (A3): `‖τ_f − Y_f φ‖₂` (N·m) with `τ_f` from
    /// `state`, `Y_f` of the last [`Estimator::evaluate`] (at this `state`) and
    /// the true parameters `φ` (p); zero along exact solutions.
    ///
    /// # Errors
    /// [`EstimationError::NotEvaluated`]; wrong sizes or non-finite entries.
    pub fn filter_residual(
        &self,
        state: &[f64],
        phi_true: ColRef<'_, f64>,
    ) -> Result<f64, EstimationError> {
        self.require_evaluated()?;
        let s = self.layout.split(state)?;
        check_col("phi_true", phi_true, self.layout.p)?;
        let mut sum = 0.0;
        for i in 0..self.layout.n {
            let mut predicted = 0.0;
            for j in 0..self.layout.p {
                predicted += self.y_f[(i, j)] * phi_true[j];
            }
            sum += (s.tau_f[i] - predicted).powi(2);
        }
        Ok(sum.sqrt())
    }
}

/// The smallest eigenvalue of the symmetric `a`, to name how far from
/// definite a refused matrix is (`NaN` if the decomposition fails).
fn smallest_eigenvalue(a: MatRef<'_, f64>) -> f64 {
    a.self_adjoint_eigenvalues(Side::Lower)
        .ok()
        .and_then(|values| values.into_iter().reduce(f64::min))
        .unwrap_or(f64::NAN)
}
