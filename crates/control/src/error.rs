//! The error type of the control layer.

use selfmotion_estimation::EstimationError;
use selfmotion_kinematics::KinematicsError;
use selfmotion_linalg::LinalgError;
use selfmotion_model::ModelError;
use thiserror::Error;

/// Why a control quantity could not be built or evaluated.
///
/// Every variant carries the offending values so that a caller can report them.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ControlError {
    /// Bad argument (size or non-finite entry), as reported by the model layer's checks.
    #[error(transparent)]
    Argument(#[from] ModelError),
    /// A kinematic quantity failed (bad argument, singular Jacobian, ...).
    #[error(transparent)]
    Kinematics(#[from] KinematicsError),
    /// The estimator failed (for example `M̂` not positive definite, or an
    /// initial estimate outside the admissible set).
    #[error(transparent)]
    Estimation(#[from] EstimationError),
    /// A gain breaks its rule (for example `k_y` must be finite and > 0).
    #[error("gain {name} = {value} must be {rule}")]
    InvalidGain {
        /// The gain's name as in the paper (`"k_y"`, `"k_s"`, ...).
        name: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// A joint's limits cannot be used by the joint-limit function, eq. (66).
    #[error("joint {joint}: limits [{min}, {max}] rejected: {rule}")]
    InvalidJointLimits {
        /// Joint index, from 0 at the base.
        joint: usize,
        /// The lower limit θᵢᵐⁱⁿ (rad).
        min: f64,
        /// The upper limit θᵢᵐᵃˣ (rad).
        max: f64,
        /// The rule they break.
        rule: &'static str,
    },
    /// A task map's dimension `m` is outside what a sub-task supports.
    #[error("{what} supports task dimensions 1..={max}, got m = {m}")]
    UnsupportedTaskDimension {
        /// The sub-task.
        what: &'static str,
        /// The task dimension given.
        m: usize,
        /// The largest one supported.
        max: usize,
    },
    /// A computed signal is not finite (for example `y_a = exp(−k_y β)` overflowed,
    /// or a user-defined β returned NaN).
    #[error("{what} is not finite ({value})")]
    NonFiniteSignal {
        /// Which signal.
        what: &'static str,
        /// Its value (or the first non-finite entry of it).
        value: f64,
    },
}

/// A numerical kernel's failure (a failed argument check), as the model
/// error of the same name ([`ControlError::Argument`]).
impl From<LinalgError> for ControlError {
    fn from(e: LinalgError) -> Self {
        Self::Argument(ModelError::from(e))
    }
}
