//! `[controller]` and `[controller.estimator]`.

use serde::{Deserialize, Serialize};

/// The parameter update laws.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum UpdateLaw {
    /// Least squares, eqs. (46)–(47), the gain in information form `R = Γ⁻¹`.
    LeastSquares,
    /// Least squares, eqs. (46), (48), the gain in covariance form `Γ`
    /// (continuous-time plants only: the sampled-data update is written in
    /// information form).
    LeastSquaresCovariance,
    /// Least squares, eqs. (46), (48), the gain in square-root form
    /// `Γ = SSᵀ` (continuous-time plants only).
    LeastSquaresSquareRoot,
    /// The gradient law with the constant gain `Γ = Γ(t0)`.
    Gradient,
}

/// `[controller.estimator]`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Estimator {
    /// `"least_squares"` (default; the gain in information form),
    /// `"least_squares_covariance"`, `"least_squares_square_root"` (the same
    /// law, the gain integrated as `Γ` or `S` with `Γ = SSᵀ`; continuous-time
    /// plants only) or `"gradient"`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub update: Option<UpdateLaw>,
    /// `Γ(t0) = gamma0 · I_p`, > 0; default 1 (the paper).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gamma0: Option<f64>,
    /// Margin μ of the admissible set (paper: kg·m², chains: kg); default 1e-3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub margin: Option<f64>,
    /// Boundary layer ε of the projection, same unit as μ; default 1e-3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub boundary_layer: Option<f64>,
}

/// φ̂(t0).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", deny_unknown_fields)]
pub enum InitialEstimate {
    /// `φ̂(t0) = f φ` (on a chain: every body factor f).
    Fraction(f64),
    /// Chains: one factor per body (n values) scaling its ten inertial
    /// parameters and its friction.
    BodyFactors(Vec<f64>),
    /// Exactly these p values, in the model's order.
    Values(Vec<f64>),
    /// URDF chains: the parameters of another URDF of the same chain (same
    /// tool frame and locked joints; same joints, kinds and count), a
    /// mismatched model; the path is relative to the scenario file
    /// (resolved: absolute).
    Urdf(std::path::PathBuf),
}

/// The null-space sub-tasks.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Subtask {
    /// No sub-task: β = 0, so g = ġ = 0 and the null-space motion only
    /// decays (eq. 55).
    None,
    /// Joint-limit avoidance, eq. (66): both limits of each joint must have
    /// the same sign and be nonzero (the paper's arm).
    #[default]
    JointLimits,
    /// The normalized form of (66) for limits of any sign
    /// ([`selfmotion_control::JointLimits::normalized`]); the default on
    /// chains.
    JointLimitsNormalized,
    /// Singularity avoidance: β = det(J Jᵀ)
    /// ([`selfmotion_control::Manipulability`]); not on the paper's arm.
    Manipulability,
}

/// `[controller]`: the gains default to the paper's ([`selfmotion_control::Gains::paper`]).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Controller {
    /// α, the filter pole of eqs. (31)–(32) (1/s); default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub alpha: Option<f64>,
    /// σ1 of r = ė + σ1 e, eq. (37) (1/s); default 4.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma1: Option<f64>,
    /// σ2, the decay rate of y, eq. (44) (1/s); default 8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma2: Option<f64>,
    /// k_n, the decay rate of ‖p‖, eq. (55) (1/s); default 8.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_n: Option<f64>,
    /// k_y of y_a = exp(−k_y β), eq. (56); default 1.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_y: Option<f64>,
    /// k_s of g = −k_s J_sᵀ y_a, eq. (60), ≥ 0 (0 switches the sub-task
    /// off); default 2.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub k_s: Option<f64>,
    /// δ, the least singular value of J accepted (Remark 2); default 1e-3.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delta: Option<f64>,
    /// `"none"`, `"joint_limits"` (default on the paper's and planar arms),
    /// `"joint_limits_normalized"` (default on chains) or `"manipulability"`;
    /// its gains are `k_y` and `k_s`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subtask: Option<Subtask>,
    /// φ̂(t0): `{ fraction = f }`, `{ body_factors = [...] }`,
    /// `{ values = [...] }` or `{ urdf = "other.urdf" }`; default
    /// `{ fraction = 0.5 }`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub initial_estimate: Option<InitialEstimate>,
    /// The estimator.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub estimator: Option<Estimator>,
}
