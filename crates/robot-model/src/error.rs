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
    #[error("{what}[{index}] is not finite ({})", shown(*.value))]
    NonFinite {
        /// Which argument.
        what: &'static str,
        /// Index of the first non-finite entry (column-major for matrices).
        index: usize,
        /// The entry.
        value: f64,
    },
    /// Physical link data that no real body can have (zero length, negative mass, ...).
    #[error("link {link}: {what} = {} is not physical ({why})", shown(*.value))]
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
    #[error("{what}: pivot {pivot} is {}, not finite and > 0", shown(*.value))]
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
    #[error("a {what} needs at least {}, got {got}", joints(*.min))]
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
    #[error("{element}: {}", within(source))]
    InElement {
        /// The element, for example `link "panda_link2"` or `joint "j1"`.
        element: String,
        /// What is wrong with it.
        source: Box<ModelError>,
    },
    /// A joint name that the description does not define.
    #[error("unknown joint {name:?}; the moving joints are {known:?}")]
    UnknownJoint {
        /// The name asked for.
        name: String,
        /// The description's revolute, continuous and prismatic joints.
        known: Vec<String>,
    },
    /// A `<mimic>` joint that moves with another joint: the serial-chain
    /// model has independent joints only, so the mimic joint must be locked
    /// (and its leader with it, at consistent values).
    #[error(
        "joint {name:?} mimics joint {leader:?}, and a dependent joint is not supported: {why}"
    )]
    Mimic {
        /// The mimic joint.
        name: String,
        /// The joint it follows.
        leader: String,
        /// What to do about it.
        why: String,
    },
    /// An input larger than a documented limit, refused before anything of
    /// its size is allocated.
    #[error("{what}: {got} is more than the limit of {limit}")]
    TooLarge {
        /// What was counted (for example `"URDF file size (bytes)"`).
        what: &'static str,
        /// The limit.
        limit: usize,
        /// The size found (a lower bound where counting stopped early).
        got: usize,
    },
}

/// `value` for a message: `infinity`, `-infinity` and `NaN` spelled out.
pub(crate) fn shown(value: f64) -> String {
    if value == f64::INFINITY {
        "infinity".into()
    } else if value == f64::NEG_INFINITY {
        "-infinity".into()
    } else {
        value.to_string()
    }
}

/// `"1 joint"`, `"2 joints"`.
fn joints(count: usize) -> String {
    if count == 1 {
        "1 joint".into()
    } else {
        format!("{count} joints")
    }
}

/// The message of an error inside a named element: a [`ModelError::NonPhysical`]
/// without its link index (the element names the link or joint).
fn within(source: &ModelError) -> String {
    match source {
        ModelError::NonPhysical {
            what, value, why, ..
        } => format!("{what} = {} is not physical ({why})", shown(*value)),
        other => other.to_string(),
    }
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
