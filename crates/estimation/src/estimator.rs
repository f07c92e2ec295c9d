//! The assembled estimator: filters (31)–(32), prediction error (33), update
//! (46)–(47) with the projection of Remark 4, on one flat state slice.

use crate::EstimationError;
use crate::filtered_regressor::{filter_state_rate, filtered_regressor, initial_filter_state};
use crate::filtered_torque::filtered_torque_rate;
use crate::least_squares::{
    Gain, Update, information_is_frozen, information_rate, regressor_times_error,
};
use crate::prediction_error::PredictionError;
use crate::projection::{AdmissibleSet, positive};
use core::ops::Range;
use faer::{Col, ColRef, Mat, MatMut, MatRef};
use selfmotion_linalg::check::{check_col, check_mat, check_shape};
use selfmotion_model::Dynamics;

/// Positions of the estimator's state in its flat slice, for `n` joints and
/// `p` parameters: `[φ̂ (p), R = Γ⁻¹ (p×p, column-major), P (n×p,
/// column-major), τ_f (n)]`, `p + p² + np + n` numbers in all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    n: usize,
    p: usize,
}

impl StateLayout {
    /// The layout for `n` joints and `p` parameters.
    pub fn new(n: usize, p: usize) -> Self {
        Self { n, p }
    }

    /// `φ̂`, the parameter estimate (p, the model's parameter units).
    pub fn parameters(&self) -> Range<usize> {
        0..self.p
    }

    /// `R = Γ⁻¹`, the information matrix of eq. (47) (p×p, column-major, symmetric).
    pub fn information(&self) -> Range<usize> {
        let start = self.parameters().end;
        start..start + self.p * self.p
    }

    /// `P`, the filtered-regressor state of eq. (31) per ERRATA E2 (n×p, column-major).
    pub fn filter(&self) -> Range<usize> {
        let start = self.information().end;
        start..start + self.n * self.p
    }

    /// `τ_f`, the filtered torque of eq. (32) (n, N·m).
    pub fn filtered_torque(&self) -> Range<usize> {
        let start = self.filter().end;
        start..start + self.n
    }

    /// Length of the whole state slice, `p + p² + np + n`.
    pub fn dim(&self) -> usize {
        self.filtered_torque().end
    }
}

/// Settings of an [`Estimator`]; `Default` gives the paper's run (`α = 1`, least squares).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EstimatorSettings {
    /// Filter gain `α > 0` of eqs. (31)–(32), 1/s. Usual value: 1 (the paper's run).
    pub alpha: f64,
    /// The update law: least squares (46)–(47) or the constant-gain gradient law.
    pub update: Update,
}

impl Default for EstimatorSettings {
    fn default() -> Self {
        Self {
            alpha: 1.0,
            update: Update::LeastSquares,
        }
    }
}

/// The parameter estimator of eqs. (31)–(34), (46)–(47) with the projection of
/// Remark 4, as a continuous-time system on a flat state (layout in [`StateLayout`]).
///
/// Use: [`Estimator::initial_state`] once; then per right-hand-side evaluation
/// [`Estimator::evaluate`] at the measured `(θ, θ̇)` and the current state, read
/// `z`, `φ̂̇`, `M̂` (and solve with it) for the control law, and
/// [`Estimator::write_derivative`] with the torque `τ` it applied. Every buffer
/// is allocated by [`Estimator::new`]; `evaluate` and `write_derivative`
/// allocate nothing. The accessors return the values of the last successful
/// `evaluate`.
#[derive(Debug)]
pub struct Estimator {
    layout: StateLayout,
    settings: EstimatorSettings,
    set: AdmissibleSet,
    y_m: Mat<f64>,
    y_n: Mat<f64>,
    y_mdot: Mat<f64>,
    y_f: Mat<f64>,
    /// `Ṗ`, n×p column-major without padding, so that it is copied into a
    /// state derivative as one slice.
    p_dot: Vec<f64>,
    m_hat: Mat<f64>,
    prediction: PredictionError,
    gain: Gain,
    raw_update: Col<f64>,
    phi_dot: Col<f64>,
    gamma_gradient: Col<f64>,
    /// `Ṙ`, p×p column-major without padding (copied as one slice too).
    r_dot: Vec<f64>,
    h: f64,
    projection_weight: f64,
    evaluated: bool,
}

/// The four parts of a state slice.
struct StateParts<'a> {
    phi: ColRef<'a, f64>,
    information: MatRef<'a, f64>,
    filter: MatRef<'a, f64>,
    tau_f: ColRef<'a, f64>,
}

impl Estimator {
    /// An estimator for `n` joints and `p` parameters with `settings` and the
    /// admissible set `set` (which keeps `M̂` positive definite; ERRATA E6).
    ///
    /// # Errors
    /// [`EstimationError::InvalidSetting`] for `α` not finite and `> 0` or `n = 0`;
    /// [`EstimationError::InvalidCertificate`] if `set` is not defined on `p` parameters.
    pub fn new(
        n: usize,
        p: usize,
        settings: EstimatorSettings,
        set: AdmissibleSet,
    ) -> Result<Self, EstimationError> {
        positive("alpha", settings.alpha)?;
        if n == 0 {
            return Err(EstimationError::InvalidSetting {
                what: "n",
                value: 0.0,
                why: "the estimator needs at least one joint",
            });
        }
        if set.num_parameters() != p {
            return Err(EstimationError::InvalidCertificate {
                block: 0,
                why: "parameter count differs from the estimator's p",
            });
        }
        Ok(Self {
            layout: StateLayout::new(n, p),
            settings,
            set,
            y_m: Mat::zeros(n, p),
            y_n: Mat::zeros(n, p),
            y_mdot: Mat::zeros(n, p),
            y_f: Mat::zeros(n, p),
            p_dot: vec![0.0; n * p],
            m_hat: Mat::zeros(n, n),
            prediction: PredictionError::new(n, p),
            gain: Gain::new(p),
            raw_update: Col::zeros(p),
            phi_dot: Col::zeros(p),
            gamma_gradient: Col::zeros(p),
            r_dot: vec![0.0; p * p],
            h: f64::NAN,
            projection_weight: 0.0,
            evaluated: false,
        })
    }

    /// Writes the state at `t0` into `out` (length [`StateLayout::dim`]):
    /// `φ̂(t0) = φ̂0`, `R(t0) = Γ(t0)⁻¹` (Remark 3), `P(t0) = −Y_M(θ0, θ̇0)` (so
    /// `Y_f(t0) = 0`, eq. 31 with ERRATA E2), `τ_f(t0) = 0` (eq. 32).
    /// `θ0`, `θ̇0`: n (rad, rad/s); `φ̂0`: p; `Γ0`: p×p symmetric positive definite.
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries ([`EstimationError::Model`]), a model of
    /// other dimensions ([`EstimationError::ModelMismatch`]), `φ̂0` outside the
    /// admissible set ([`EstimationError::OutsideAdmissibleSet`]: never clamped),
    /// `Γ0` not symmetric or not positive definite.
    pub fn initial_state<D: Dynamics>(
        &mut self,
        model: &D,
        ws: &mut D::Workspace,
        theta0: ColRef<'_, f64>,
        dtheta0: ColRef<'_, f64>,
        phi_hat0: ColRef<'_, f64>,
        gamma0: MatRef<'_, f64>,
        out: &mut [f64],
    ) -> Result<(), EstimationError> {
        self.evaluated = false;
        let (n, p) = self.check_model(model)?;
        check_col("phi_hat0", phi_hat0, p)?;
        check_mat("gamma0", gamma0, p, p)?;
        check_shape("estimator state", out.len(), 1, self.layout.dim(), 1)?;
        let h = self.set.evaluate(phi_hat0)?;
        if h < 0.0 {
            return Err(EstimationError::OutsideAdmissibleSet { h });
        }
        model.inertia_regressor(ws, theta0, dtheta0, self.y_m.as_mut())?;
        let layout = self.layout;
        for (slot, i) in out[layout.parameters()].iter_mut().zip(0..p) {
            *slot = phi_hat0[i];
        }
        self.gain.initial_information(
            gamma0,
            MatMut::from_column_major_slice_mut(&mut out[layout.information()], p, p),
        )?;
        initial_filter_state(
            self.y_m.as_ref(),
            MatMut::from_column_major_slice_mut(&mut out[layout.filter()], n, p),
        );
        out[layout.filtered_torque()].fill(0.0);
        Ok(())
    }

    /// Evaluates the estimator at the measured `θ`, `θ̇` (n, rad, rad/s) and
    /// `state` (length [`StateLayout::dim`]), keeping every intermediate:
    /// `Y_M(θ,θ̇)`, `Y_N(θ,θ̇)`, `Y_Ṁ(θ,θ̇,θ̇)`; `Y_f = α(P + Y_M)` and
    /// `Ṗ = −Y_f − Y_Ṁ + Y_N` (eq. 31, ERRATA E2); `M̂ = M(θ;φ̂)` and its Cholesky
    /// factor; `z = M̂⁻¹(τ_f − Y_f φ̂)` (33) and `W = M̂⁻¹Y_f`; the raw update
    /// `d = Γ Wᵀz` (46) with `Γ = R⁻¹`; `h(φ̂)`; the projected `φ̂̇` and
    /// `Ṙ = (1 − c) WᵀW` (47; `0` for the gradient law).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries, model errors, `M̂` or `R` not positive
    /// definite, `φ̂` far outside `S`. After an error the accessors and
    /// [`Estimator::write_derivative`] refuse until the next successful call.
    pub fn evaluate<D: Dynamics>(
        &mut self,
        model: &D,
        ws: &mut D::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        state: &[f64],
    ) -> Result<(), EstimationError> {
        self.evaluated = false;
        self.check_model(model)?;
        let s = self.split(state)?;
        model.inertia_regressor(ws, theta, dtheta, self.y_m.as_mut())?;
        model.nonlinear_regressor(ws, theta, dtheta, self.y_n.as_mut())?;
        model.inertia_rate_regressor(ws, theta, dtheta, dtheta, self.y_mdot.as_mut())?;
        filtered_regressor(
            self.settings.alpha,
            s.filter,
            self.y_m.as_ref(),
            self.y_f.as_mut(),
        );
        filter_state_rate(
            self.y_f.as_ref(),
            self.y_mdot.as_ref(),
            self.y_n.as_ref(),
            MatMut::from_column_major_slice_mut(&mut self.p_dot, self.layout.n, self.layout.p),
        );
        model.inertia(ws, theta, s.phi, self.m_hat.as_mut())?;
        self.prediction
            .compute(self.m_hat.as_ref(), s.tau_f, self.y_f.as_ref(), s.phi)?;
        self.gain.factor_information(s.information)?;
        regressor_times_error(
            self.prediction.w(),
            self.prediction.z(),
            self.raw_update.as_mut(),
        )?;
        self.gain.apply_gain(self.raw_update.as_mut())?;
        self.phi_dot.copy_from(&self.raw_update);
        self.h = self.set.evaluate(s.phi)?;
        let gain = &mut self.gain;
        self.projection_weight = self.set.project(
            self.h,
            self.phi_dot.as_mut(),
            self.gamma_gradient.as_mut(),
            |x| gain.apply_gain(x),
        )?;
        let weight = 1.0 - self.projection_weight;
        information_rate(
            self.settings.update,
            self.prediction.w(),
            weight,
            MatMut::from_column_major_slice_mut(&mut self.r_dot, self.layout.p, self.layout.p),
        )?;
        if information_is_frozen(self.settings.update, weight) {
            // R does not move: the next evaluation will likely see it again.
            self.gain.keep_for_reuse(s.information);
        }
        self.evaluated = true;
        Ok(())
    }

    /// Writes the time derivative of `state` into `dstate` (both of length
    /// [`StateLayout::dim`]): `φ̂̇` and `Ṙ` (46)–(47) with the projection, `Ṗ`
    /// (31, ERRATA E2) from the last [`Estimator::evaluate`] (which must have
    /// been at this `state`), and `τ̇_f = −α τ_f + α τ` (32) from `state` and the
    /// applied torque `τ` (n, N·m), known only once the control law has used
    /// `z` and `φ̂̇`.
    ///
    /// # Errors
    /// [`EstimationError::NotEvaluated`]; wrong sizes or non-finite `τ`.
    pub fn write_derivative(
        &self,
        tau: ColRef<'_, f64>,
        state: &[f64],
        dstate: &mut [f64],
    ) -> Result<(), EstimationError> {
        self.require_evaluated()?;
        let layout = self.layout;
        check_col("tau", tau, layout.n)?;
        check_shape("estimator state", state.len(), 1, layout.dim(), 1)?;
        check_shape(
            "estimator state derivative",
            dstate.len(),
            1,
            layout.dim(),
            1,
        )?;
        for (slot, i) in dstate[layout.parameters()].iter_mut().zip(0..layout.p) {
            *slot = self.phi_dot[i];
        }
        dstate[layout.information()].copy_from_slice(&self.r_dot);
        dstate[layout.filter()].copy_from_slice(&self.p_dot);
        filtered_torque_rate(
            self.settings.alpha,
            &state[layout.filtered_torque()],
            tau,
            &mut dstate[layout.filtered_torque()],
        );
        Ok(())
    }

    /// Overwrites `rhs` (n×k) with `M̂⁻¹ rhs`, through the Cholesky factor of
    /// `M̂ = M(θ; φ̂)` kept by the last [`Estimator::evaluate`] (no inverse formed).
    ///
    /// # Errors
    /// [`EstimationError::NotEvaluated`]; `rhs` without `n` rows.
    pub fn solve_inertia_in_place(&mut self, rhs: MatMut<'_, f64>) -> Result<(), EstimationError> {
        self.require_evaluated()?;
        check_shape("rhs", rhs.nrows(), rhs.ncols(), self.layout.n, rhs.ncols())?;
        self.prediction.factor_mut().solve_in_place(rhs)?;
        Ok(())
    }

    /// Lyapunov function (C1): `V₁ = ½ φ̃ᵀ R φ̃` with `φ̃ = φ − φ̂` (24), `R = Γ⁻¹`
    /// from `state`, and the true parameters `φ` (p); a diagnostic for (C3).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    pub fn v1(&self, state: &[f64], phi_true: ColRef<'_, f64>) -> Result<f64, EstimationError> {
        let s = self.split(state)?;
        check_col("phi_true", phi_true, self.layout.p)?;
        let p = self.layout.p;
        let mut sum = 0.0;
        for j in 0..p {
            let ej = phi_true[j] - s.phi[j];
            for i in 0..p {
                sum += (phi_true[i] - s.phi[i]) * s.information[(i, j)] * ej;
            }
        }
        Ok(0.5 * sum)
    }

    /// Filter identity residual (A3): `‖τ_f − Y_f φ‖₂` (N·m) with `τ_f` from
    /// `state`, `Y_f` of the last [`Estimator::evaluate`] (at this `state`) and
    /// the true parameters `φ` (p); zero along exact solutions.
    ///
    /// # Errors
    /// [`EstimationError::NotEvaluated`]; wrong sizes or non-finite entries.
    pub fn filter_residual(
        &self,
        state: &[f64],
        phi_true: ColRef<'_, f64>,
    ) -> Result<f64, EstimationError> {
        self.require_evaluated()?;
        let s = self.split(state)?;
        check_col("phi_true", phi_true, self.layout.p)?;
        let mut sum = 0.0;
        for i in 0..self.layout.n {
            let mut predicted = 0.0;
            for j in 0..self.layout.p {
                predicted += self.y_f[(i, j)] * phi_true[j];
            }
            sum += (s.tau_f[i] - predicted).powi(2);
        }
        Ok(sum.sqrt())
    }

    /// The state layout (offsets of `φ̂`, `R`, `P`, `τ_f`).
    pub fn layout(&self) -> StateLayout {
        self.layout
    }

    /// The settings given to [`Estimator::new`].
    pub fn settings(&self) -> EstimatorSettings {
        self.settings
    }

    /// The admissible set of the projection.
    pub fn admissible_set(&self) -> &AdmissibleSet {
        &self.set
    }

    /// Number of joints `n`.
    pub fn dof(&self) -> usize {
        self.layout.n
    }

    /// Number of parameters `p`.
    pub fn num_parameters(&self) -> usize {
        self.layout.p
    }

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

    /// Information rate `Ṙ = d/dt Γ⁻¹` (p×p, symmetric): eq. (47) scaled by the projection.
    pub fn information_rate(&self) -> MatRef<'_, f64> {
        MatRef::from_column_major_slice(&self.r_dot, self.layout.p, self.layout.p)
    }

    /// Constraint value `h(φ̂) = (Σ_k tr B_k(φ̂)⁻¹)⁻¹ − μ` of the last evaluation
    /// ([`crate::projection`]).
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

    /// Checks that `model` has the estimator's `n` and `p`; returns them.
    fn check_model<D: Dynamics>(&self, model: &D) -> Result<(usize, usize), EstimationError> {
        let (n, p) = (self.layout.n, self.layout.p);
        if model.dof() != n || model.num_parameters() != p {
            return Err(EstimationError::ModelMismatch {
                dof: n,
                parameters: p,
                model_dof: model.dof(),
                model_parameters: model.num_parameters(),
            });
        }
        Ok((n, p))
    }

    /// Checks a state slice's length and finiteness and views its four parts.
    fn split<'a>(&self, state: &'a [f64]) -> Result<StateParts<'a>, EstimationError> {
        let layout = self.layout;
        check_col("estimator state", ColRef::from_slice(state), layout.dim())?;
        Ok(StateParts {
            phi: ColRef::from_slice(&state[layout.parameters()]),
            information: MatRef::from_column_major_slice(
                &state[layout.information()],
                layout.p,
                layout.p,
            ),
            filter: MatRef::from_column_major_slice(&state[layout.filter()], layout.n, layout.p),
            tau_f: ColRef::from_slice(&state[layout.filtered_torque()]),
        })
    }

    /// Fails with [`EstimationError::NotEvaluated`] unless the last evaluation succeeded.
    fn require_evaluated(&self) -> Result<(), EstimationError> {
        if self.evaluated {
            Ok(())
        } else {
            Err(EstimationError::NotEvaluated)
        }
    }
}
