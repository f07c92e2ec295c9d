//! Controller gains, validated at construction.

use crate::{ControlError, check_sub_task_gains};

/// The gains of the task-space, null-space and sub-task laws (section 4–6 of
/// Tatlicioglu et al. 2009). Build with [`Gains::new`], which validates them.
///
/// The paper's run (section 7) uses α = 1, σ1 = 4, σ2 = 8, k_n = 8, k_y = 1,
/// k_s = 2 ([`Gains::paper`]); δ is not given there (Remark 2 assumes it).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    /// Filter pole α > 0 of eqs. (31)–(32), 1/s.
    pub alpha: f64,
    /// σ1 > 0 of the filtered tracking error r = ė + σ1 e (37), 1/s.
    pub sigma1: f64,
    /// σ2 > 0, the decay rate of y (44), 1/s.
    pub sigma2: f64,
    /// k_n > 0, the decay rate of ‖p‖ (55), 1/s.
    pub k_n: f64,
    /// k_y > 0 of y_a = exp(−k_y β) (56).
    pub k_y: f64,
    /// k_s ≥ 0 of g = −k_s J_sᵀ y_a (60); 0 switches the sub-task off.
    pub k_s: f64,
    /// δ > 0, the least singular value of J the controller accepts (Remark 2).
    pub delta: f64,
}

impl Gains {
    /// Validates and builds the gains: α, σ1, σ2, k_n, k_y, δ finite and > 0,
    /// k_s finite and ≥ 0.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] naming the first bad gain.
    pub fn new(
        alpha: f64,
        sigma1: f64,
        sigma2: f64,
        k_n: f64,
        k_y: f64,
        k_s: f64,
        delta: f64,
    ) -> Result<Self, ControlError> {
        let positive = [
            ("alpha", alpha),
            ("sigma1", sigma1),
            ("sigma2", sigma2),
            ("k_n", k_n),
            ("delta", delta),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControlError::InvalidGain {
                    name,
                    value,
                    rule: "finite and > 0",
                });
            }
        }
        check_sub_task_gains(k_y, k_s)?;
        Ok(Self {
            alpha,
            sigma1,
            sigma2,
            k_n,
            k_y,
            k_s,
            delta,
        })
    }

    /// The gains of the paper's section 7 (α = 1, σ1 = 4, σ2 = 8, k_n = 8,
    /// k_y = 1, k_s = 2) with δ = 1e-3, which the paper leaves open.
    #[must_use]
    pub fn paper() -> Self {
        Self {
            alpha: 1.0,
            sigma1: 4.0,
            sigma2: 8.0,
            k_n: 8.0,
            k_y: 1.0,
            k_s: 2.0,
            delta: 1e-3,
        }
    }

    /// The same gains with another k_s (k_s = 0: the paper's second run).
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] if `k_s` is negative or not finite.
    pub fn with_k_s(self, k_s: f64) -> Result<Self, ControlError> {
        Self::new(
            self.alpha,
            self.sigma1,
            self.sigma2,
            self.k_n,
            self.k_y,
            k_s,
            self.delta,
        )
    }

    /// k_v = σ1 + σ2, eq. (38).
    #[must_use]
    pub fn k_v(&self) -> f64 {
        self.sigma1 + self.sigma2
    }

    /// k_p = σ1 σ2, eq. (38).
    #[must_use]
    pub fn k_p(&self) -> f64 {
        self.sigma1 * self.sigma2
    }
}
