//! Controller gains: a validated value, built by name and checked once.

use crate::{ControlError, check_sub_task_gains};

/// The gains of the task-space, null-space and sub-task laws (sections 4–6 of
/// Tatlicioglu et al. 2009), valid by construction: α, σ1, σ2, k_n, k_y, δ
/// finite and > 0, k_s finite and ≥ 0.
///
/// Its fields are private, so a `Gains` can only come from
/// [`GainsBuilder::build`] (which checks every rule once) or from
/// [`Gains::paper`]; nothing downstream validates it again. The paper's run
/// (section 7) uses α = 1, σ1 = 4, σ2 = 8, k_n = 8, k_y = 1, k_s = 2
/// ([`Gains::paper`], also `Default`); δ is not given there (Remark 2 assumes
/// it) and is 1e-3 here.
///
/// ```
/// use selfmotion_control::Gains;
///
/// // The paper's gains with a slower filter and the sub-task off.
/// let gains = Gains::builder().alpha(0.5).k_s(0.0).build()?;
/// assert_eq!((gains.alpha(), gains.sigma1(), gains.k_s()), (0.5, 4.0, 0.0));
/// assert!(Gains::builder().sigma2(-1.0).build().is_err());
/// # Ok::<(), selfmotion_control::ControlError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gains {
    alpha: f64,
    sigma1: f64,
    sigma2: f64,
    k_n: f64,
    k_y: f64,
    k_s: f64,
    delta: f64,
}

impl Default for Gains {
    /// The paper's gains, [`Gains::paper`].
    fn default() -> Self {
        Self::paper()
    }
}

impl Gains {
    /// A builder that starts from the paper's gains ([`Gains::paper`]); set
    /// the ones to change by name, then [`GainsBuilder::build`].
    pub fn builder() -> GainsBuilder {
        GainsBuilder {
            values: Self::paper(),
        }
    }

    /// A builder that starts from these gains.
    pub fn to_builder(self) -> GainsBuilder {
        GainsBuilder { values: self }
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
        self.to_builder().k_s(k_s).build()
    }

    /// Filter pole α > 0 of eqs. (31)–(32), 1/s.
    #[must_use]
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// σ1 > 0 of the filtered tracking error r = ė + σ1 e (37), 1/s.
    #[must_use]
    pub fn sigma1(&self) -> f64 {
        self.sigma1
    }

    /// σ2 > 0, the decay rate of y (44), 1/s.
    #[must_use]
    pub fn sigma2(&self) -> f64 {
        self.sigma2
    }

    /// k_n > 0, the decay rate of ‖p‖ (55), 1/s.
    #[must_use]
    pub fn k_n(&self) -> f64 {
        self.k_n
    }

    /// k_y > 0 of y_a = exp(−k_y β) (56).
    #[must_use]
    pub fn k_y(&self) -> f64 {
        self.k_y
    }

    /// k_s ≥ 0 of g = −k_s J_sᵀ y_a (60); 0 switches the sub-task off.
    #[must_use]
    pub fn k_s(&self) -> f64 {
        self.k_s
    }

    /// δ > 0, the least singular value of J the controller accepts (Remark 2).
    #[must_use]
    pub fn delta(&self) -> f64 {
        self.delta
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

/// Named construction of [`Gains`]: each setter replaces one gain, nothing is
/// checked until [`GainsBuilder::build`]. `Default` (and [`Gains::builder`])
/// starts from the paper's gains.
#[derive(Debug, Clone, Copy, PartialEq)]
#[must_use]
pub struct GainsBuilder {
    /// The gains set so far, not yet validated.
    values: Gains,
}

impl Default for GainsBuilder {
    /// [`Gains::builder`]: the paper's gains.
    fn default() -> Self {
        Gains::builder()
    }
}

impl GainsBuilder {
    /// Sets the filter pole α of eqs. (31)–(32) (1/s; rule: finite and > 0).
    pub fn alpha(mut self, alpha: f64) -> Self {
        self.values.alpha = alpha;
        self
    }

    /// Sets σ1 of r = ė + σ1 e, eq. (37) (1/s; rule: finite and > 0).
    pub fn sigma1(mut self, sigma1: f64) -> Self {
        self.values.sigma1 = sigma1;
        self
    }

    /// Sets σ2, the decay rate of y, eq. (44) (1/s; rule: finite and > 0).
    pub fn sigma2(mut self, sigma2: f64) -> Self {
        self.values.sigma2 = sigma2;
        self
    }

    /// Sets k_n, the decay rate of ‖p‖, eq. (55) (1/s; rule: finite and > 0).
    pub fn k_n(mut self, k_n: f64) -> Self {
        self.values.k_n = k_n;
        self
    }

    /// Sets k_y of y_a = exp(−k_y β), eq. (56) (rule: finite and > 0).
    pub fn k_y(mut self, k_y: f64) -> Self {
        self.values.k_y = k_y;
        self
    }

    /// Sets k_s of g = −k_s J_sᵀ y_a, eq. (60) (rule: finite and ≥ 0; 0
    /// switches the sub-task off).
    pub fn k_s(mut self, k_s: f64) -> Self {
        self.values.k_s = k_s;
        self
    }

    /// Sets δ, the least singular value of J accepted (Remark 2; rule: finite
    /// and > 0).
    pub fn delta(mut self, delta: f64) -> Self {
        self.values.delta = delta;
        self
    }

    /// Checks every rule, once, and returns the gains.
    ///
    /// # Errors
    /// [`ControlError::InvalidGain`] naming the first bad gain, in the order
    /// α, σ1, σ2, k_n, δ, k_y, k_s.
    pub fn build(self) -> Result<Gains, ControlError> {
        let g = self.values;
        let positive = [
            ("alpha", g.alpha),
            ("sigma1", g.sigma1),
            ("sigma2", g.sigma2),
            ("k_n", g.k_n),
            ("delta", g.delta),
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
        check_sub_task_gains(g.k_y, g.k_s)?;
        Ok(g)
    }
}
