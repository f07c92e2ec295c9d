//! The assembled estimator: filters (31)–(32), prediction error (33), update
//! (46)–(47) with the projection of Remark 4, on one flat state slice.
//!
//! Split by concept: the state's layout ([`StateLayout`], `layout.rs`), the
//! settings (`settings.rs`), the evaluation and the derivative (here), the
//! estimator's share of the control law's `u2`, `(d/dt M̂) z`
//! (`inertia_rate.rs`), read access to the last evaluation
//! (`last_evaluation.rs`) and the identity diagnostics (`identities.rs`).

mod identities;
mod inertia_rate;
mod last_evaluation;
mod layout;
mod settings;

pub use layout::StateLayout;
pub use settings::EstimatorSettings;

use crate::EstimationError;
use crate::filtered_regressor::{filter_state_rate, filtered_regressor, initial_filter_state};
use crate::filtered_torque::filtered_torque_rate;
use crate::gain::Gain;
use crate::least_squares::{gain_is_frozen, regressor_times_error};
use crate::prediction_error::PredictionError;
use crate::projection::{AdmissibleSet, positive};
use faer::{Col, ColRef, Mat, MatMut, MatRef};
use inertia_rate::EvaluationPoint;
use selfmotion_linalg::check::{check_col, check_mat, check_shape};
use selfmotion_model::Dynamics;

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
///
/// # Filtered regressor: eq. (31) in the α-consistent form of ERRATA E2
///
/// Eq. (31) defines `Y_f` (n×p) by `Ẏ_f = −α Y_f + α Y(θ, θ̇, θ̈)`, `Y_f(t0) = 0`,
/// which needs the unmeasured `θ̈`. With `Y(θ,θ̇,θ̈) = Y_M(θ,θ̈) + Y_N(θ,θ̇)` and
/// `d/dt Y_M(θ, θ̇) = Y_Ṁ(θ,θ̇,θ̇) + Y_M(θ,θ̈)`, the filter is realised with a state
/// `P` (n×p) as
///
/// ```text
/// Y_f   = α (P + Y_M(θ, θ̇))
/// Ṗ     = −Y_f − Y_Ṁ(θ, θ̇, θ̇) + Y_N(θ, θ̇)
/// P(t0) = −Y_M(θ(t0), θ̇(t0))                      so Y_f(t0) = 0,
/// ```
///
/// since then `Ẏ_f = α(Ṗ + Y_Ṁ(θ,θ̇,θ̇) + Y_M(θ,θ̈)) = −α Y_f + α Y`.
///
/// **Departure from the printed paper (ERRATA E2).** Appendix B, eqs. (B2)–(B4),
/// sets `Y_f = P + B θ̇` and `Ṗ = −α Y_f − Ḃ θ̇ + A`, which gives
/// `Ẏ_f = −α Y_f + Y`: eq. (31) only for `α = 1`. For any other `α` the filtered
/// torque (32), which carries the `α`, no longer equals `Y_f φ` (A3) and the
/// prediction error (34) is wrong. The form above is right for every `α > 0` and
/// agrees with Appendix B at `α = 1` (the paper's run).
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
    /// `Ṙ`, `Γ̇` or `Ṡ` (by the gain's form), p×p column-major without
    /// padding (copied as one slice too).
    gain_rate: Vec<f64>,
    h: f64,
    projection_weight: f64,
    /// `θ`, `θ̇` and `φ̂` of the last evaluation, for [`Estimator::inertia_rate_z`].
    point: EvaluationPoint,
    /// Scratch for `M(θ; φ̂̇)` and `Ṁ(θ, θ̇; φ̂)` (n×n).
    inertia_scratch: Mat<f64>,
    evaluated: bool,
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
            gain: Gain::new(n, p, settings.update.gain_form()),
            raw_update: Col::zeros(p),
            phi_dot: Col::zeros(p),
            gamma_gradient: Col::zeros(p),
            gain_rate: vec![0.0; p * p],
            h: f64::NAN,
            projection_weight: 0.0,
            point: EvaluationPoint::new(n, p),
            inertia_scratch: Mat::zeros(n, n),
            evaluated: false,
        })
    }

    /// Writes the state at `t0` into `out` (length [`StateLayout::dim`]):
    /// `φ̂(t0) = φ̂0`, the gain `R(t0) = Γ(t0)⁻¹` (Remark 3; or `Γ(t0)`, or
    /// `S(t0)` with `S(t0)S(t0)ᵀ = Γ(t0)`, by [`Update::gain_form`](crate::Update::gain_form)), `P(t0) = −Y_M(θ0, θ̇0)` (so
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
        self.gain.initial_state(
            gamma0,
            MatMut::from_column_major_slice_mut(&mut out[layout.gain()], p, p),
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
    /// `d = Γ Wᵀz` (46) with `Γ = R⁻¹` (or `Γ`, or `SSᵀ`); `h(φ̂)`; the
    /// projected `φ̂̇` and the gain's rate scaled by `1 − c`, `Ṙ = (1 − c) WᵀW`
    /// (47) or its covariance or square-root form (48) (`0` for the gradient
    /// law; [`Estimator::gain_rate`]).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries, model errors, `M̂` or the gain not positive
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
        let s = self.layout.split(state)?;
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
        self.gain.prepare(s.gain)?;
        regressor_times_error(
            self.prediction.w(),
            self.prediction.z(),
            self.raw_update.as_mut(),
        )?;
        self.gain.apply_gain(s.gain, self.raw_update.as_mut())?;
        self.phi_dot.copy_from(&self.raw_update);
        self.h = self.set.evaluate(s.phi)?;
        let gain = &mut self.gain;
        self.projection_weight = self.set.project(
            self.h,
            self.phi_dot.as_mut(),
            self.gamma_gradient.as_mut(),
            |x| gain.apply_gain(s.gain, x),
        )?;
        let weight = 1.0 - self.projection_weight;
        self.gain.rate(
            self.settings.update,
            s.gain,
            self.prediction.w(),
            weight,
            MatMut::from_column_major_slice_mut(&mut self.gain_rate, self.layout.p, self.layout.p),
        )?;
        if gain_is_frozen(self.settings.update, weight) {
            // The gain does not move: the next evaluation will likely see it again.
            self.gain.keep_for_reuse(s.gain);
        }
        self.point.keep(theta, dtheta, s.phi);
        self.evaluated = true;
        Ok(())
    }

    /// Writes the time derivative of `state` into `dstate` (both of length
    /// [`StateLayout::dim`]): `φ̂̇` and the gain's rate (46)–(48) with the projection, `Ṗ`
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
        dstate[layout.gain()].copy_from_slice(&self.gain_rate);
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

    /// The state layout (offsets of `φ̂`, the gain, `P`, `τ_f`).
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

    /// Fails with [`EstimationError::NotEvaluated`] unless the last evaluation succeeded.
    fn require_evaluated(&self) -> Result<(), EstimationError> {
        if self.evaluated {
            Ok(())
        } else {
            Err(EstimationError::NotEvaluated)
        }
    }
}
