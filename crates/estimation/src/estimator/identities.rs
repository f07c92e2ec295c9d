//! Diagnostics of the closed-loop identities that need the true parameters:
//! the Lyapunov function (C1) and the filter identity (A3).

use super::Estimator;
use crate::EstimationError;
use faer::ColRef;
use selfmotion_linalg::check::check_col;

impl Estimator {
    /// Lyapunov function (C1): `V₁ = ½ φ̃ᵀ R φ̃` with `φ̃ = φ − φ̂` (24), `R = Γ⁻¹`
    /// from `state`, and the true parameters `φ` (p); a diagnostic for (C3).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    pub fn v1(&self, state: &[f64], phi_true: ColRef<'_, f64>) -> Result<f64, EstimationError> {
        let s = self.layout.split(state)?;
        check_col("phi_true", phi_true, self.layout.p)?;
        let p = self.layout.p;
        let mut sum = 0.0;
        for j in 0..p {
            let ej = phi_true[j] - s.phi[j];
            for i in 0..p {
                sum += (phi_true[i] - s.phi[i]) * s.information[(i, j)] * ej;
            }
        }
        Ok(0.5 * sum)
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
