//! The error type of the model layer.

use selfmotion_linalg::LinalgError;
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
    /// An operation that holds for all-revolute chains only met a prismatic joint.
    #[error("{operation} needs revolute joints only; joint {joint} is prismatic")]
    RevoluteOnly {
        /// The operation (for example `"chain inertia certificate"`).
        operation: &'static str,
        /// Index of the first prismatic joint, from 1 at the base.
        joint: usize,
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
    /// A robot description could not be read: malformed XML, a missing
    /// required element or attribute, an unreadable file, or a joint that
    /// refers to a link that does not exist.
    #[error("robot description: {why}")]
    Urdf {
        /// What went wrong, with the parser's message where there is one.
        why: String,
    },
    /// A frame (URDF link) name that the description does not define.
    #[error("unknown frame {name:?}; the frames are {known:?}")]
    UnknownFrame {
        /// The name asked for.
        name: String,
        /// Every frame the description defines.
        known: Vec<String>,
    },
    /// A joint type the serial-chain model does not support (URDF `floating`,
    /// `planar`, `spherical`).
    #[error(
        "joint {name:?} is of type {kind}, which a serial chain does not support (revolute, continuous, prismatic and fixed only)"
    )]
    UnsupportedJoint {
        /// The joint's name.
        name: String,
        /// Its type, as written in the description.
        kind: String,
    },
    /// The description is not one open serial chain from its root to the
    /// tool: a link with two parents, a closed loop, several roots, or a
    /// moving joint on a branch off the root-to-tool path.
    #[error("not a serial chain at {name:?}: {why}")]
    NotAChain {
        /// The link or joint where the structure breaks.
        name: String,
        /// How it breaks.
        why: &'static str,
    },
    /// The data of one named element (link or joint) of a description are
    /// invalid.
    #[error("{element}: {source}")]
    InElement {
        /// The element, for example `link "panda_link2"` or `joint "j1"`.
        element: String,
        /// What is wrong with it.
        source: Box<ModelError>,
    },
}

/// Each numerical failure becomes the model error of the same name, with the
/// same fields.
impl From<LinalgError> for ModelError {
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
            LinalgError::NoConvergence { what, iterations } => {
                Self::NoConvergence { what, iterations }
            }
            LinalgError::NotPositiveDefinite { what, pivot, value } => {
                Self::NotPositiveDefinite { what, pivot, value }
            }
        }
    }
}
