//! The error type of the model layer.

use thiserror::Error;

/// Why a model could not be built or evaluated.
///
/// Every variant carries the offending values so that a caller can report them.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum ModelError {
    /// An argument has the wrong number of rows or columns.
    #[error("{what}: expected {expected_rows}x{expected_cols}, got {rows}x{cols}")]
    Dimension {
        /// Which argument (for example `"theta"` or `"regressor output"`).
        what: &'static str,
        /// Rows the model requires.
        expected_rows: usize,
        /// Columns the model requires.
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
    /// Physical link data that no real body can have (zero length, negative mass, ...).
    #[error("link {link}: {what} = {value} is not physical ({why})")]
    NonPhysical {
        /// Link index, from 0 at the base.
        link: usize,
        /// The quantity (for example `"mass"`).
        what: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks (for example `"must be > 0"`).
        why: &'static str,
    },
    /// An iterative routine stopped at its iteration bound before converging.
    #[error("{what} did not converge in {iterations} iterations")]
    NoConvergence {
        /// The routine (for example `"symmetric eigenvalues (Jacobi)"`).
        what: &'static str,
        /// Iterations (sweeps) performed.
        iterations: usize,
    },
    /// The model needs more joints than were given.
    #[error("a {what} needs at least {min} joints, got {got}")]
    TooFewJoints {
        /// The kind of model.
        what: &'static str,
        /// The least number of joints it supports.
        min: usize,
        /// The number given.
        got: usize,
    },
}
