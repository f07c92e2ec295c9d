//! The settings of the error-controlled integrators [`Dopri5`](super::Dopri5)
//! and [`Dop853`](super::Dop853): tolerances, step-size control and budgets,
//! with their documented ranges.

use crate::SimError;

/// The smallest nonzero relative tolerance, `10 ε ≈ 2.2e-15`: `f64` cannot
/// resolve a smaller relative change of the state, so no step could meet it
/// (the bound of Hairer & Wanner's codes, `rtol > 10·uround`). Below about
/// 1e-200 the weighted error norms would also overflow.
pub const MIN_RTOL: f64 = 10.0 * f64::EPSILON;

/// How the next step size follows from the error estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepController {
    /// Integral (classic) control: `h_new = h · safety · err^(−1/p)`, with
    /// `p = 5` for [`Dopri5`](super::Dopri5) and `p = 8` for [`Dop853`](super::Dop853).
    Integral,
    /// Proportional–integral control (Gustafsson; Hairer & Wanner IV.2):
    /// `h_new = h · safety · err^(−α) · err_prev^β`, with `α = 1/5 − 3β/4`
    /// for [`Dopri5`](super::Dopri5) and `α = 1/8 − β/5` for
    /// [`Dop853`](super::Dop853) (the exponents of Hairer's codes DOPRI5 and
    /// DOP853). Smoother step sequences; `beta = 0.04` is DOPRI5's default.
    ProportionalIntegral {
        /// β, in `[0, 0.2)`; 0 gives [`StepController::Integral`]. Usual value 0.04.
        beta: f64,
    },
}

impl StepController {
    /// `β` of the controller.
    pub(crate) fn beta(self) -> f64 {
        match self {
            Self::Integral => 0.0,
            Self::ProportionalIntegral { beta } => beta,
        }
    }
}

/// Settings of [`Dopri5`](super::Dopri5) and [`Dop853`](super::Dop853),
/// validated by their `new`.
///
/// The defaults are those of Hairer's code DOPRI5, for both integrators
/// (so that the two compare under one setting); Hairer's DOP853 defaults to
/// `min_factor = 1/3`, `max_factor = 6` and [`StepController::Integral`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AdaptiveOptions {
    /// Relative tolerance: 0 (absolute error control only) or in
    /// `[MIN_RTOL, ∞)`, finite. Usual value 1e-6.
    pub rtol: f64,
    /// Absolute tolerance (state units), finite and at least
    /// `f64::MIN_POSITIVE` (the smallest normal `f64`). Usual value 1e-9.
    ///
    /// A step is accepted when `sqrt(mean((errᵢ / skᵢ)²)) ≤ 1` with
    /// `skᵢ = atol + rtol · max(|yᵢ(t)|, |yᵢ(t + h)|)`.
    pub atol: f64,
    /// Safety factor on the predicted step, in `(0, 1]`. Usual value 0.9.
    pub safety: f64,
    /// Smallest step ratio `h_new / h`, in `(0, 1)`. Usual value 0.2.
    pub min_factor: f64,
    /// Largest step ratio `h_new / h`, finite and ≥ 1. Usual value 10.
    pub max_factor: f64,
    /// Step-size controller. Usual value PI with `beta = 0.04`.
    pub controller: StepController,
    /// First step (s), finite and > 0; `None` estimates it (Hairer's starting-step
    /// algorithm, one extra right-hand-side evaluation). Usual value `None`.
    pub initial_step: Option<f64>,
    /// Smallest step (s), finite and ≥ 0; below `max(min_step, 16 ε |t|)` the
    /// integration fails with [`SimError::StepSizeUnderflow`]. Usual value 0.
    pub min_step: f64,
    /// Largest step (s), > 0 (may be infinite). Usual value `f64::INFINITY`.
    pub max_step: f64,
    /// Budget of attempted steps (accepted + rejected) per integration, ≥ 1.
    /// Usual value 100 000.
    pub max_steps: usize,
    /// Fixed step (s), finite and > 0: every step is accepted whatever its error
    /// estimate (the last one is shortened to end on `t1`). For convergence
    /// studies; `None` (the usual value) keeps the error control.
    pub fixed_step: Option<f64>,
}

/// The settings of [`Dopri5`](super::Dopri5), under the name they had before
/// [`Dop853`](super::Dop853) shared them.
pub type Dopri5Options = AdaptiveOptions;

impl Default for AdaptiveOptions {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 10.0,
            controller: StepController::ProportionalIntegral { beta: 0.04 },
            initial_step: None,
            min_step: 0.0,
            max_step: f64::INFINITY,
            max_steps: 100_000,
            fixed_step: None,
        }
    }
}

impl AdaptiveOptions {
    /// Checks every setting against its documented range (what
    /// [`Dopri5::new`](super::Dopri5::new) and [`Dop853::new`](super::Dop853::new)
    /// do before they allocate).
    ///
    /// # Errors
    /// [`SimError::InvalidOption`] naming the first setting out of its range.
    pub fn validate(&self) -> Result<(), SimError> {
        let bad = |name, value, why| Err(SimError::InvalidOption { name, value, why });
        if !(self.rtol.is_finite() && (self.rtol == 0.0 || self.rtol >= MIN_RTOL)) {
            return bad(
                "rtol",
                self.rtol,
                "must be 0 or finite and >= 2.2e-15 (10 machine epsilons: f64 cannot resolve a smaller relative change)",
            );
        }
        if !(self.atol.is_finite() && self.atol >= f64::MIN_POSITIVE) {
            return bad(
                "atol",
                self.atol,
                "must be finite and >= 2.2e-308 (the smallest normal f64)",
            );
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return bad("safety", self.safety, "must be in (0, 1]");
        }
        if !(self.min_factor > 0.0 && self.min_factor < 1.0) {
            return bad("min_factor", self.min_factor, "must be in (0, 1)");
        }
        if !(self.max_factor.is_finite() && self.max_factor >= 1.0) {
            return bad("max_factor", self.max_factor, "must be finite and >= 1");
        }
        let beta = self.controller.beta();
        if !(0.0..0.2).contains(&beta) {
            return bad("beta", beta, "must be in [0, 0.2)");
        }
        for (name, step) in [
            ("initial_step", self.initial_step),
            ("fixed_step", self.fixed_step),
        ] {
            if let Some(h) = step {
                if !(h.is_finite() && h > 0.0) {
                    return bad(name, h, "must be finite and > 0");
                }
            }
        }
        if !(self.min_step.is_finite() && self.min_step >= 0.0) {
            return bad("min_step", self.min_step, "must be finite and >= 0");
        }
        if !(self.max_step > 0.0 && self.max_step >= self.min_step) {
            return bad("max_step", self.max_step, "must be > 0 and >= min_step");
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0, "must be >= 1");
        }
        Ok(())
    }
}
