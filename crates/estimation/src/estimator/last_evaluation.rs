//! Read access to the intermediate values of the last evaluation (`Y_f`, `M̂`,
//! `z`, `φ̂̇`, the projection's state, …).

use super::Estimator;
use faer::{ColRef, MatRef};

impl Estimator {
    /// `Y_M(θ, θ̇)` (n×p) of the last evaluation: `M(θ;φ) θ̇ = Y_M φ`.
    pub fn inertia_regressor(&self) -> MatRef<'_, f64> {
        self.y_m.as_ref()
    }

    /// `Y_N(θ, θ̇)` (n×p) of the last evaluation: `N̂ = Y_N φ̂` for the control law (26).
    pub fn nonlinear_regressor(&self) -> MatRef<'_, f64> {
        self.y_n.as_ref()
    }

    /// `Y_Ṁ(θ, θ̇, θ̇)` (n×p) of the last evaluation: `Ṁ(θ,θ̇;φ) θ̇ = Y_Ṁ φ`.
    pub fn inertia_rate_regressor(&self) -> MatRef<'_, f64> {
        self.y_mdot.as_ref()
    }

    /// Filtered regressor `Y_f` (n×p) of the last evaluation, eq. (31) per ERRATA E2.
    pub fn filtered_regressor(&self) -> MatRef<'_, f64> {
        self.y_f.as_ref()
    }

    /// Filter state rate `Ṗ` (n×p, per second) of the last evaluation (ERRATA E2).
    pub fn filter_state_rate(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.p_dot, self.layout.n, self.layout.p)
    }

    /// `M̂ = M(θ; φ̂)` (n×n) of the last evaluation.
    pub fn estimated_inertia(&self) -> MatRef<'_, f64> {
        self.m_hat.as_ref()
    }

    /// Lower Cholesky factor `L` of `M̂ = L Lᵀ` (n×n; entries above the diagonal unspecified).
    pub fn inertia_factor(&self) -> MatRef<'_, f64> {
        self.prediction.factor().lower()
    }

    /// Prediction error `z = M̂⁻¹(τ_f − Y_f φ̂)` (n, rad/s²) of eq. (33).
    pub fn prediction_error(&self) -> ColRef<'_, f64> {
        self.prediction.z()
    }

    /// Weighted regressor `W = M̂⁻¹ Y_f` (n×p): eq. (46) is `φ̂̇ = Γ Wᵀ z`.
    pub fn weighted_regressor(&self) -> MatRef<'_, f64> {
        self.prediction.w()
    }

    /// Raw update `d = Γ Wᵀ z` (p) of eq. (46), before the projection.
    pub fn raw_update(&self) -> ColRef<'_, f64> {
        self.raw_update.as_ref()
    }

    /// Parameter rate `φ̂̇` (p): eq. (46) after the projection.
    pub fn parameter_rate(&self) -> ColRef<'_, f64> {
        self.phi_dot.as_ref()
    }

    /// The gain's rate (p×p), scaled by the projection as the state's
    /// [`GainForm`](crate::GainForm) asks: the information rate
    /// `Ṙ = d/dt Γ⁻¹` of eq. (47) (symmetric), `Γ̇` of eq. (48) (symmetric)
    /// or `Ṡ` (square-root form; [`Update`](crate::Update)).
    pub fn gain_rate(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.gain_rate, self.layout.p, self.layout.p)
    }

    /// Constraint value `h(φ̂) = (Σ_k tr B_k(φ̂)⁻¹)⁻¹ − μ` of the last evaluation
    /// ([`crate::AdmissibleSet`]).
    pub fn constraint(&self) -> f64 {
        self.h
    }

    /// Boundary-layer weight `c ∈ [0, 1]` of the last evaluation: `0` where the
    /// projection is inactive (`h ≥ ε`), else the factor removing the outward
    /// part of the update and scaling `Ṙ = (1 − c) WᵀW`.
    pub fn projection_weight(&self) -> f64 {
        self.projection_weight
    }

    /// Whether the projection acted in the last evaluation (`c > 0`: `φ̂` in
    /// the boundary layer; (C3) then holds only as an inequality).
    pub fn projection_active(&self) -> bool {
        self.projection_weight > 0.0
    }
}
