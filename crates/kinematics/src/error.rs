//! The error type of the kinematics layer.

use selfmotion_linalg::LinalgError;
use selfmotion_model::ModelError;
use thiserror::Error;

/// Why a kinematic quantity could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// Bad argument (size or non-finite entry), as reported by the model layer's checks.
    #[error(transparent)]
    Argument(#[from] ModelError),
    /// The Jacobian is singular or too close to it: its smallest singular value
    /// is below the bound `δ` of the paper's Remark 2.
    #[error("Jacobian near-singular: sigma_min(J) = {sigma_min:e} < delta = {delta:e}")]
    Singular {
        /// The smallest singular value of `J`.
        sigma_min: f64,
        /// The bound it fell below.
        delta: f64,
    },
    /// The singularity bound `δ` must be finite and positive.
    #[error("the singularity bound delta must be finite and > 0, got {0}")]
    InvalidBound(f64),
    /// A task needs at least one coordinate (`m ≥ 1`).
    #[error("a task needs at least one coordinate, got m = 0")]
    EmptyTask,
    /// The rotation-vector coordinates of an orientation task are singular:
    /// the angle `‖r‖` (rad) from the reference orientation is at or beyond
    /// the accepted limit `π − margin`, where `log` is ambiguous at `‖r‖ = π`.
    #[error("orientation coordinates near their singularity: |r| = {angle} rad >= {limit} rad")]
    OrientationSingular {
        /// The rotation angle `‖r‖` (rad).
        angle: f64,
        /// The largest accepted angle (rad).
        limit: f64,
    },
    /// A task map needs more joints than task coordinates (`n > m`).
    #[error("a redundant task needs n > m, got n = {n}, m = {m}")]
    NotRedundant {
        /// Joints.
        n: usize,
        /// Task coordinates.
        m: usize,
    },
}

/// A numerical kernel's failure (a failed argument check), as the model
/// error of the same name ([`KinematicsError::Argument`]).
impl From<LinalgError> for KinematicsError {
    fn from(e: LinalgError) -> Self {
        Self::Argument(ModelError::from(e))
    }
}
