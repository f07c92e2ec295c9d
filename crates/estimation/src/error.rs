//! The error type of the estimation layer.

use selfmotion_linalg::LinalgError;
use selfmotion_model::ModelError;
use thiserror::Error;

/// Why the estimator could not be built, initialised or evaluated.
///
/// Every variant carries the offending values so that a caller can report them.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum EstimationError {
    /// Bad argument (wrong size, NaN or infinity), detected by the model layer's
    /// checks, or an error of the model's own evaluation.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The model does not have the joint and parameter counts the estimator was built for.
    #[error(
        "model has n = {model_dof}, p = {model_parameters}; the estimator was built for n = {dof}, p = {parameters}"
    )]
    ModelMismatch {
        /// Joints the estimator was built for.
        dof: usize,
        /// Parameters the estimator was built for.
        parameters: usize,
        /// Joints of the model given.
        model_dof: usize,
        /// Parameters of the model given.
        model_parameters: usize,
    },
    /// A scalar setting is out of its range (for example `α ≤ 0`, `μ ≤ 0`, `ε ≤ 0`).
    #[error("{what} = {value} is invalid: {why}")]
    InvalidSetting {
        /// The setting (`"alpha"`, `"margin"`, `"boundary_layer"`, ...).
        what: &'static str,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        why: &'static str,
    },
    /// An inertia certificate that cannot define an admissible set (no block,
    /// blocks with a parameter count other than `p`, non-square or non-symmetric
    /// coefficient matrices, non-finite entries or scale).
    #[error("inertia certificate block {block}: {why}")]
    InvalidCertificate {
        /// The offending block.
        block: usize,
        /// What is wrong with it.
        why: &'static str,
    },
    /// The initial gain `Γ(t0)` is not symmetric.
    #[error("Gamma(t0) is not symmetric: entry ({row}, {col}) = {value}, its mirror = {mirror}")]
    GainNotSymmetric {
        /// Row of the first asymmetric pair.
        row: usize,
        /// Column of the first asymmetric pair.
        col: usize,
        /// `Γ[(row, col)]`.
        value: f64,
        /// `Γ[(col, row)]`.
        mirror: f64,
    },
    /// The initial gain `Γ(t0)` is not positive definite.
    #[error("Gamma(t0) is not positive definite: lambda_min = {lambda_min:e}")]
    GainNotPositiveDefinite {
        /// Its smallest eigenvalue.
        lambda_min: f64,
    },
    /// The information matrix `R = Γ⁻¹` of the state is not positive definite
    /// (it cannot lose definiteness under eq. (47); a corrupted state does).
    #[error(
        "information matrix R = Gamma^-1 is not positive definite: lambda_min = {lambda_min:e}"
    )]
    InformationNotPositiveDefinite {
        /// Its smallest eigenvalue.
        lambda_min: f64,
    },
    /// The covariance form's `Γ` has left the positive definite cone: an
    /// explicit step of (48) can do that (the information form cannot), and
    /// [`crate::Estimator::evaluate`] checks it at a bounded cost
    /// ([`crate::COVARIANCE_CHECK_PERIOD`]); it is never repaired.
    #[error(
        "covariance Gamma of the state is not positive definite: lambda_min = {lambda_min:e} (an explicit step of eq. (48) left the cone; the information form cannot)"
    )]
    CovarianceNotPositiveDefinite {
        /// Its smallest eigenvalue.
        lambda_min: f64,
    },
    /// The square-root form's `S` of the state is numerically singular, so
    /// `Γ = SSᵀ` is only semidefinite and `Γ⁻¹` of (C1) does not exist.
    #[error("square-root gain S of the state is singular: Gamma = S S^T is not invertible")]
    SquareRootSingular,
    /// `M̂ = M(θ; φ̂)` has no Cholesky factor, so `M̂⁻¹` in eq. (33) does not exist.
    #[error(
        "estimated inertia M(theta; phi_hat) is not positive definite: pivot {pivot} failed, lambda_min = {lambda_min:e}"
    )]
    InertiaNotPositiveDefinite {
        /// Index of the first non-positive Cholesky pivot.
        pivot: usize,
        /// The smallest eigenvalue of `M̂`.
        lambda_min: f64,
    },
    /// The estimate lies outside the admissible set `S = {h(φ) ≥ 0}` (an initial
    /// estimate must lie in it; it is never clamped), or so far outside that the
    /// constraint gradient vanishes (`h ≤ −μ`).
    #[error("parameter estimate outside the admissible set: h = {h:e} (must be >= 0)")]
    OutsideAdmissibleSet {
        /// The constraint value `h(φ̂) = (Σ_k tr B_k(φ̂)⁻¹)⁻¹ − μ`.
        h: f64,
    },
    /// A block of the admissible set's certificate is not positive definite at
    /// the estimate, where the constraint `h` is not defined: the estimate is
    /// far outside the set (an integrator's trial stage can land there; the
    /// step is then rejected).
    #[error("certificate block {block} is not positive definite at the estimate (pivot {pivot})")]
    BlockNotPositiveDefinite {
        /// Index of the block.
        block: usize,
        /// The first Cholesky pivot that was not positive.
        pivot: usize,
    },
    /// A symmetric eigenvalue decomposition did not converge.
    #[error("eigenvalue decomposition of {what} did not converge")]
    EigenNoConvergence {
        /// The matrix.
        what: &'static str,
    },
    /// [`crate::Estimator::write_derivative`] (or a helper that needs an
    /// evaluation) was called before a successful [`crate::Estimator::evaluate`].
    #[error("the estimator has not been evaluated at this state")]
    NotEvaluated,
}

/// A numerical kernel's failure, as the model error of the same name
/// ([`EstimationError::Model`]).
impl From<LinalgError> for EstimationError {
    fn from(e: LinalgError) -> Self {
        Self::Model(e.into())
    }
}
