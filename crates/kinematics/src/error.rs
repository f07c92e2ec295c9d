//! The error type of the kinematics layer.

use selfmotion_linalg::LinalgError;
use thiserror::Error;

/// Why a kinematic quantity could not be computed.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum KinematicsError {
    /// An argument has the wrong number of rows or columns (as
    /// [`selfmotion_linalg::check`] reports it).
    #[error("{what}: expected {expected_rows}x{expected_cols}, got {rows}x{cols}")]
    Dimension {
        /// Which argument (for example `"theta"` or `"J output"`).
        what: &'static str,
        /// Rows required.
        expected_rows: usize,
        /// Columns required.
        expected_cols: usize,
        /// Rows given.
        rows: usize,
        /// Columns given.
        cols: usize,
    },
    /// An argument holds a NaN or an infinity.
    #[error("{what}[{index}] is not finite ({value})")]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// Index of the first non-finite entry (column-major for matrices).
        index: usize,
        /// The entry.
        value: f64,
    },
    /// A link length that is not finite and > 0.
    #[error("link {link}: length = {value} m must be finite and > 0")]
    InvalidLength {
        /// Link index, from 0 at the base.
        link: usize,
        /// The length given (m).
        value: f64,
    },
    /// A task map and a model given together describe different arms.
    #[error("link {link}: the task map's length {map} m differs from the model's {model} m")]
    LengthMismatch {
        /// Link index, from 0 at the base.
        link: usize,
        /// The task map's length (m).
        map: f64,
        /// The model's length (m).
        model: f64,
    },
    /// A numerical kernel failed on input that passed the argument checks
    /// (a Cholesky pivot of `JJᵀ` lost to rounding, an eigenvalue iteration
    /// that did not converge): an internal failure, not a bad argument.
    #[error("numerical failure: {0}")]
    Numerical(LinalgError),
    /// The task map does not provide an optional evaluation (for example
    /// [`TaskMap::jacobian_second_rate`](crate::TaskMap::jacobian_second_rate),
    /// which only sub-tasks that depend on `J` need).
    #[error("the task map does not provide {what}")]
    NotProvided {
        /// The evaluation (for example `"jacobian_second_rate"`).
        what: &'static str,
    },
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

/// A failed argument check becomes [`KinematicsError::Dimension`] or
/// [`KinematicsError::NonFinite`] with the same fields; any other kernel
/// failure is [`KinematicsError::Numerical`].
impl From<LinalgError> for KinematicsError {
    fn from(e: LinalgError) -> Self {
        match e {
            LinalgError::Dimension {
                what,
                expected_rows,
                expected_cols,
                rows,
                cols,
            } => Self::Dimension {
                what,
                expected_rows,
                expected_cols,
                rows,
                cols,
            },
            LinalgError::NonFinite { what, index, value } => Self::NonFinite { what, index, value },
            e => Self::Numerical(e),
        }
    }
}
