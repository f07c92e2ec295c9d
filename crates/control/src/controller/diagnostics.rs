//! The signals of one controller step, kept for logging and for the
//! closed-loop identities.

use crate::ControlError;
use crate::finite_signal::finite;
use faer::Col;

/// Every signal of one controller step, for logging and for the closed-loop
/// identities (ERRATA.md): the simulator and the reproduction read these, so
/// nobody recomputes them. All entries of a successful step are finite.
#[derive(Debug, Clone)]
pub struct Diagnostics {
    /// Task-space position `x(θ)` (m).
    pub x: Col<f64>,
    /// Tracking error `e = x_d − x`, eq. (17) (m).
    pub e: Col<f64>,
    /// Its rate `ė = ẋ_d − Jθ̇` (m/s).
    pub de: Col<f64>,
    /// Filtered tracking error `r = ė + σ1 e`, eq. (37) (m/s).
    pub r: Col<f64>,
    /// Auxiliary error `y = r − (1/α) J z`, eq. (41); `y(t) = y(t0) e^{−σ2 t}` (45).
    pub y: Col<f64>,
    /// Prediction error `z = M̂⁻¹(τ_f − Y_f φ̂)`, eq. (33) (n, rad/s²).
    pub z: Col<f64>,
    /// Null-space velocity error `ė_N`, eq. (49) (n, rad/s).
    pub de_n: Col<f64>,
    /// Null-space auxiliary error `p`, eq. (52); `‖p(t)‖ = ‖p(t0)‖ e^{−k_n t}` (55).
    pub p: Col<f64>,
    /// Null-space input `φ_N`, eq. (54) with ERRATA E4's sign (n, rad/s²).
    pub phi_n: Col<f64>,
    /// Sub-task function `β(θ)`.
    pub beta: f64,
    /// `y_a = exp(−k_y β)`, eq. (56).
    pub y_a: f64,
    /// Smallest singular value of `J` (Remark 2).
    pub sigma_min: f64,
    /// Smallest eigenvalue of `M̂ = M(θ; φ̂)` at the current θ.
    pub mhat_min_eig: f64,
    /// Constraint value `h(φ̂)` of the admissible set (≥ 0 inside).
    pub constraint: f64,
    /// Weight `c ∈ [0, 1]` with which the projection acted (0: inactive).
    pub projection_weight: f64,
}

impl Diagnostics {
    /// Zeroed diagnostics for `n` joints and `m` task coordinates (`y_a = 1`).
    pub(super) fn new(n: usize, m: usize) -> Self {
        Self {
            x: Col::zeros(m),
            e: Col::zeros(m),
            de: Col::zeros(m),
            r: Col::zeros(m),
            y: Col::zeros(m),
            z: Col::zeros(n),
            de_n: Col::zeros(n),
            p: Col::zeros(n),
            phi_n: Col::zeros(n),
            beta: 0.0,
            y_a: 1.0,
            sigma_min: 0.0,
            mhat_min_eig: 0.0,
            constraint: 0.0,
            projection_weight: 0.0,
        }
    }

    /// Checks the signals a step computed before its torque, in the order the
    /// stages compute them (`x`, `z`, `e`, `de`, `r`, `y`, `de_n`, `p`,
    /// `phi_n`), so that the first non-finite one names the stage that
    /// overflowed (NaN and ±∞ propagate to every later signal).
    ///
    /// # Errors
    /// [`ControlError::NonFiniteSignal`] naming that signal.
    pub(super) fn check_finite(&self) -> Result<(), ControlError> {
        let signals = [
            &self.x,
            &self.z,
            &self.e,
            &self.de,
            &self.r,
            &self.y,
            &self.de_n,
            &self.p,
            &self.phi_n,
        ];
        // One branch-free pass (`0·v` is 0 exactly for finite v); the names
        // are needed only on failure.
        let probe: f64 = signals
            .iter()
            .map(|v| match v.as_ref().try_as_col_major() {
                Some(contiguous) => contiguous.as_slice().iter().map(|x| x * 0.0).sum(),
                None => f64::NAN,
            })
            .sum();
        if probe == 0.0 {
            return Ok(());
        }
        let names = ["x", "z", "e", "de", "r", "y", "de_n", "p", "phi_n"];
        for (what, signal) in names.into_iter().zip(signals) {
            finite(what, signal.as_ref())?;
        }
        Ok(())
    }
}
