//! The error type of the numerics floor.

use thiserror::Error;

/// Why a numerical kernel refused its input or failed.
///
/// Every variant carries the offending values so that a caller can report
/// them; each layer above converts it into its own error type, variant for
/// variant where it has the same one.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LinalgError {
    /// An argument has the wrong number of rows or columns.
    #[error("{what}: expected {expected_rows}x{expected_cols}, got {rows}x{cols}")]
    Dimension {
        /// Which argument (for example `"theta"` or `"gemv out"`).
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
    /// An iterative routine stopped at its iteration bound before converging.
    #[error("{what} did not converge in {iterations} iterations")]
    NoConvergence {
        /// The routine (for example `"symmetric eigenvalues (Jacobi)"`).
        what: &'static str,
        /// Iterations (sweeps) performed.
        iterations: usize,
    },
    /// A matrix that must be positive definite (or the Cholesky factor of
    /// one) has a pivot that is not finite and > 0.
    #[error("{what}: pivot {pivot} is {value}, not finite and > 0")]
    NotPositiveDefinite {
        /// Which matrix.
        what: &'static str,
        /// Index of the offending pivot (diagonal entry).
        pivot: usize,
        /// Its value.
        value: f64,
    },
}
