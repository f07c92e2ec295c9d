//! The estimator's settings: the filter gain and the update law.

use crate::least_squares::Update;

/// Settings of an [`Estimator`](super::Estimator); `Default` gives the paper's
/// run (`α = 1`, least squares).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorSettings {
    /// Filter gain `α > 0` of eqs. (31)–(32), 1/s. Usual value: 1 (the paper's run).
    pub alpha: f64,
    /// The update law: least squares (46)–(47) or the constant-gain gradient law.
    pub update: Update,
}

impl Default for EstimatorSettings {
    fn default() -> Self {
        Self {
            alpha: 1.0,
            update: Update::LeastSquares,
        }
    }
}
