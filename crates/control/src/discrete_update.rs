//! The controller's own states advanced over one sampling period at a held
//! measurement: exact filters and a linearly implicit least-squares step in
//! information form, with a fixed amount of work.
//!
//! Over a period `[t_k, t_k + h]` a sampled-data controller holds the
//! measurement `(θ_k, θ̇_k)` and the drives hold the torque `τ_a` (the one
//! computed at `t_k`, or what the drives report they applied). At a held
//! measurement the regressors `Y_M(θ_k, θ̇_k)`, `Y_N`, `Y_Ṁ` are constant, and
//! the state `[φ̂, R = Γ⁻¹, P, τ_f]` of [`selfmotion_estimation::StateLayout`]
//! moves as follows.
//!
//! - **Filters, exact.** `Ṗ = −α(P + Y_M) − Y_Ṁ + Y_N` (eq. 31, ERRATA E2)
//!   and `τ̇_f = −α τ_f + α τ_a` (32) are linear with constant coefficients,
//!   so `x(t_k + h) = x(t_k) + ((1 − e^{−αh})/α) ẋ(t_k)` for both: no
//!   discretization error, stable for every `h`.
//! - **Information matrix, explicit Euler.** `R_{k+1} = R_k + h Ṙ_k`
//!   with `Ṙ_k = (1 − c) W_kᵀ W_k` (47, scaled by the projection's weight
//!   `c`; `0` for the gradient law), `W_k = M̂_k⁻¹ Y_f,k`. The increment is
//!   positive semidefinite, so `R` stays symmetric positive definite for
//!   every `h`.
//! - **Estimate, linearly implicit Euler.** With `W` and `Γ = R_k⁻¹` held,
//!   the update (46) `φ̂̇ = Γ Wᵀ (b − W φ̂)` (`z = b − W φ̂`, `b = M̂⁻¹ τ_f`) is
//!   linear in `φ̂`; its backward-Euler step is `δ = h A⁻¹ W_kᵀ z_k` with
//!   `A = R_k + h W_kᵀ W_k` (`= R_{k+1}` for least squares outside the
//!   boundary layer, `c = 0`, where this is recursive least squares in
//!   information form, `R_{k+1} φ̂_{k+1} = R_k φ̂_k + h W_kᵀ b_k`). `A` keeps
//!   the full `WᵀW` also where `c > 0` stops `R` from growing, so that the
//!   step stays implicit in the estimate's stiff directions. The projection
//!   of Remark 4 acts on it as on the continuous rate, with the step's metric
//!   `A⁻¹` in place of `Γ`: when `c > 0` and `∇hᵀδ < 0`,
//!   `δ ← δ − c (∇hᵀδ / ∇hᵀA⁻¹∇h) A⁻¹∇h` (`∇h` at `φ̂_k`), so that at `c = 1`
//!   the step is tangent to the boundary. Then `φ̂_{k+1} = φ̂_k + δ`.
//!
//! **The admissible set.** A discrete step can leave `S = {h(φ̂) ≥ 0}`: in
//! one period it can cross the projection's boundary layer, and a step
//! tangent to the boundary of the convex `S` leaves it by its curvature,
//! `O(h²)`. Such a step is returned to the boundary by Newton steps on `h`
//! along `A⁻¹∇h` (the direction of the projection onto `S` in the metric
//! `A`; at most [`RETURN_ITERATIONS`]), so that `φ̂` slides along the
//! boundary as the continuous projection makes it do; what is then still
//! outside (`h` concave: a few ulps) is cut back along the step,
//! `φ̂_{k+1} = φ̂_k + λ Δ` with the largest `λ ∈ [0, 1]` found by
//! [`BISECTIONS`] bisections of `h` (`φ̂_k ∈ S`), and `φ̂` never leaves `S`.
//! Counted by [`crate::SampledController::boundary_cuts`]. Cutting alone (as
//! until 2026-12-17) stops `φ̂` on the boundary (`λ ≈ 0` for a tangent
//! step) while the continuous `φ̂` slides on: on the Panda the sampled loop
//! then converged, as the period shrank, to another closed loop than the
//! continuous one (tracking error 10 % larger at 0.4 s at every period from
//! 0.1 to 1 ms) and diverged at t ≈ 0.40 s; with the return it follows the
//! continuous loop at 0.1 ms (‖e‖ within 0.3 % of it at 1 s, 1.4 % at 2 s).
//!
//! **Order and stability.** First order in `h` (the estimate and `R`; the
//! filters are exact). For a held `W` and exact data `b = W φ` the parameter
//! error obeys `φ̃_{k+1} = A⁻¹ R_k φ̃_k`, whose eigenvalues lie in `(0, 1]` for
//! every `h > 0`: unconditionally stable, where an explicit step of (46) is
//! stable only for `h ‖Γ‖ ‖W‖² < 2`, the stiffness that forced the Panda demo
//! to `Γ(t0) = 0.02·I` under an adaptive integrator (issue 16). The Lyapunov
//! balance (C3) holds per step to second order:
//! `V₁,k − V₁,k+1 = ½ h |z_k|² − ½ h² φ̃_kᵀ Ṙ_k A⁻¹ Ṙ_k φ̃_k` with exact data.
//!
//! **Departure from the paper**, which is continuous-time: the estimate's
//! weight `M̂⁻¹` and `W` are held over the period (evaluated at `φ̂_k`, `θ_k`).
//!
//! **Known limit: `u2` at coarse periods.** The torque's `u2` (35) contains
//! the continuous-time rate `φ̂̇ = Γ Wᵀz` of [`crate::Controller::step`]
//! twice, in `Y_f φ̂̇` and in `M(θ; φ̂̇) z`. Since `z` contains `−α θ̇`, these
//! feed the measured joint rates back to the torque at a gain of the order
//! of `‖Γ‖ ‖W‖²`, the estimator's stiffness, and the zero-order hold makes
//! that feedback explicit over the period. On the Panda (the demo's
//! scenario, `Γ(t0) = 0.02·I`, where `R` stops growing on the admissible
//! set's boundary from t ≈ 0.13 s) the sampled loop diverges at
//! t ≈ 0.33–0.39 s at periods of 0.25–2 ms, the joint rates growing about
//! twofold per millisecond while `M̂ ≈ M` (the eigenvalues of `M⁻¹M̂` stay in
//! 0.77–1.06) and `φ̂` barely moves; at 0.1 ms it follows the continuous
//! loop. Measured on 2026-12-17: with both `φ̂̇` terms left out of `u2`
//! (an experiment, not kept) the 1 ms loop runs its 2 s without diverging,
//! but tracks worse (‖e‖ 0.11 m at 2 s: `u2` is what compensates the
//! estimate's motion); with only `Y_f φ̂̇` left out it diverges at 0.55 s;
//! with `u2` from the implicit step's rate `(R + hWᵀW)⁻¹Wᵀz` at 0.39 s. A
//! discrete-time `u2` consistent with the update is the open design
//! question.

use crate::SampledError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::linalg::matmul::matmul;
use faer::{Accum, Col, ColRef, Mat, MatRef, Par};
use selfmotion_estimation::{AdmissibleSet, StateLayout};

use selfmotion_linalg::dense::gemv;

/// Bisections of a step cut back to the admissible set's boundary: `λ` to
/// `2⁻³⁰ ≈ 1e-9` of the step.
pub const BISECTIONS: usize = 30;

/// Newton iterations on `h` that return a step which left the admissible set
/// to its boundary along `A⁻¹∇h` (module docs); quadratic convergence makes
/// the residual `h` a few ulps after three or four.
pub const RETURN_ITERATIONS: usize = 6;

/// What one period's advance needs from the controller evaluation at its
/// start, copied so that a later failed evaluation cannot change it.
#[derive(Debug)]
pub(crate) struct PeriodStart {
    /// The state's time derivative at `t_k` (layout of the estimator); its
    /// `τ_f` part is not used (the applied torque is known only later).
    pub(crate) rate: Vec<f64>,
    /// `W_k = M̂_k⁻¹ Y_f,k` (n×p).
    pub(crate) weighted_regressor: Mat<f64>,
    /// The projection's boundary-layer weight `c_k ∈ [0, 1]`.
    pub(crate) projection_weight: f64,
    /// The prediction error `z_k` (n).
    pub(crate) prediction_error: Col<f64>,
    /// `∇h(φ̂_k)` (p) of the admissible set.
    pub(crate) constraint_gradient: Col<f64>,
}

impl PeriodStart {
    pub(crate) fn new(layout: StateLayout, n: usize, p: usize) -> Self {
        Self {
            rate: vec![0.0; layout.dim()],
            weighted_regressor: Mat::zeros(n, p),
            projection_weight: 0.0,
            prediction_error: Col::zeros(n),
            constraint_gradient: Col::zeros(p),
        }
    }
}

/// Buffers of the discrete update, allocated once.
pub(crate) struct DiscreteUpdate {
    layout: StateLayout,
    alpha: f64,
    /// `A = R_k + h (1 − c) WᵀW`, then its Cholesky factor (p×p).
    system: Mat<f64>,
    /// `W_kᵀ z_k`, then `δ / h` (p).
    step: Col<f64>,
    /// `A⁻¹ ∇h` (p).
    gradient_step: Col<f64>,
    llt_buf: MemBuffer,
    /// The controller's admissible set (own buffers) and a candidate `φ̂`.
    set: AdmissibleSet,
    candidate: Col<f64>,
    /// Steps cut back to the boundary so far.
    cuts: u64,
}

impl DiscreteUpdate {
    pub(crate) fn new(layout: StateLayout, p: usize, alpha: f64, set: AdmissibleSet) -> Self {
        let req = llt::factor::cholesky_in_place_scratch::<f64>(p, Par::Seq, Default::default())
            .or(llt::solve::solve_in_place_scratch::<f64>(p, 1, Par::Seq));
        Self {
            layout,
            alpha,
            system: Mat::zeros(p, p),
            step: Col::zeros(p),
            gradient_step: Col::zeros(p),
            llt_buf: MemBuffer::new(req),
            set,
            candidate: Col::zeros(p),
            cuts: 0,
        }
    }

    /// Steps cut back to the admissible set's boundary so far.
    pub(crate) fn cuts(&self) -> u64 {
        self.cuts
    }

    /// Whether `φ̂_k + λ h step` lies in the admissible set (`h ≥ 0`; a `φ̂`
    /// where `h` is undefined is outside).
    fn inside(&mut self, phi_k: &[f64], scale: f64) -> bool {
        for (i, &value) in phi_k.iter().enumerate() {
            self.candidate[i] = value + scale * self.step[i];
        }
        self.set
            .evaluate(self.candidate.as_ref())
            .is_ok_and(|h| h >= 0.0)
    }

    /// Moves `candidate`, outside the set where `h` is defined, back to the
    /// boundary by Newton steps on `h` along `A⁻¹∇h` (the direction of the
    /// projection in the metric `A`; `A`'s factor is in `system`), and
    /// replaces `step` by `(candidate − φ̂_k)/h`. Stops at the first iterate
    /// with `h ≥ 0`, where `h` is undefined, or after [`RETURN_ITERATIONS`];
    /// the caller cuts what is still outside. `h` is concave, so each Newton
    /// step lands on or just outside the boundary.
    fn return_to_boundary(&mut self, phi_k: &[f64], h: f64) {
        for _ in 0..RETURN_ITERATIONS {
            let value = match self.set.evaluate(self.candidate.as_ref()) {
                Ok(value) if value < 0.0 => value,
                _ => break,
            };
            self.gradient_step.copy_from(self.set.gradient());
            llt::solve::solve_in_place(
                self.system.as_ref(),
                self.gradient_step.as_mut().as_mat_mut(),
                Par::Seq,
                MemStack::new(&mut self.llt_buf),
            );
            let curvature = dot(self.set.gradient(), self.gradient_step.as_ref());
            if !(curvature > 0.0 && curvature.is_finite()) {
                break;
            }
            let scale = -value / curvature;
            for i in 0..phi_k.len() {
                self.candidate[i] += scale * self.gradient_step[i];
            }
        }
        for (i, &value) in phi_k.iter().enumerate() {
            self.step[i] = (self.candidate[i] - value) / h;
        }
    }

    /// Writes into `next` the state a period of `h` seconds after `state`
    /// (both of the estimator's layout), from the evaluation `start` at the
    /// period's start and the torque `applied` (n, N·m) held over it (module
    /// docs). Allocates nothing.
    ///
    /// # Errors
    /// [`SampledError::UpdateNotPositiveDefinite`] if `A` is not numerically
    /// positive definite; [`SampledError::NonFiniteState`] if the new state is
    /// not finite (`next` is then unspecified).
    pub(crate) fn advance(
        &mut self,
        state: &[f64],
        start: &PeriodStart,
        h: f64,
        applied: ColRef<'_, f64>,
        next: &mut [f64],
    ) -> Result<(), SampledError> {
        let l = self.layout;
        let p = l.parameters().len();
        let rate = &start.rate;
        // Filters: x + ((1 − e^{−αh})/α) ẋ, exact at the held measurement.
        let decay = (-self.alpha * h).exp_m1();
        let gain = -decay / self.alpha;
        for i in l.filter() {
            next[i] = state[i] + gain * rate[i];
        }
        for (k, i) in l.filtered_torque().enumerate() {
            next[i] = applied[k] + (state[i] - applied[k]) * (1.0 + decay);
        }
        // R_{k+1} = R_k + h Ṙ_k, and A = R_k + h WᵀW.
        let info = l.gain();
        let r_k = &state[info.clone()];
        for ((r_next, &r), &r_rate) in next[info.clone()].iter_mut().zip(r_k).zip(&rate[info]) {
            *r_next = r + h * r_rate;
        }
        self.system
            .copy_from(MatRef::from_column_major_slice(r_k, p, p));
        let w = start.weighted_regressor.as_ref();
        matmul(
            self.system.as_mut(),
            Accum::Add,
            w.transpose(),
            w,
            h,
            Par::Seq,
        );
        // δ = h A⁻¹ W_kᵀ z_k, projected in the metric A⁻¹.
        let w = start.weighted_regressor.as_ref();
        gemv(
            self.step.as_mut(),
            0.0,
            w.transpose(),
            start.prediction_error.as_ref(),
            1.0,
        )
        .map_err(crate::ControlError::from)?;
        llt::factor::cholesky_in_place(
            self.system.as_mut(),
            Default::default(),
            Par::Seq,
            MemStack::new(&mut self.llt_buf),
            Default::default(),
        )
        .map_err(|e| match e {
            llt::factor::LltError::NonPositivePivot { index } => {
                SampledError::UpdateNotPositiveDefinite { pivot: index }
            }
        })?;
        llt::solve::solve_in_place(
            self.system.as_ref(),
            self.step.as_mut().as_mat_mut(),
            Par::Seq,
            MemStack::new(&mut self.llt_buf),
        );
        let c = start.projection_weight;
        let grad = start.constraint_gradient.as_ref();
        let outward = dot(grad, self.step.as_ref());
        if c > 0.0 && outward < 0.0 {
            self.gradient_step.copy_from(grad);
            llt::solve::solve_in_place(
                self.system.as_ref(),
                self.gradient_step.as_mut().as_mat_mut(),
                Par::Seq,
                MemStack::new(&mut self.llt_buf),
            );
            let curvature = dot(grad, self.gradient_step.as_ref());
            if curvature > 0.0 {
                let scale = c * outward / curvature;
                for i in 0..p {
                    self.step[i] -= scale * self.gradient_step[i];
                }
            }
        }
        let phi_k = &state[l.parameters()];
        let mut lambda = 1.0;
        if !self.inside(phi_k, h) {
            self.return_to_boundary(phi_k, h);
            self.cuts += 1;
        }
        if !self.inside(phi_k, h) {
            let (mut inside, mut outside) = (0.0, 1.0);
            for _ in 0..BISECTIONS {
                let mid = 0.5 * (inside + outside);
                if self.inside(phi_k, mid * h) {
                    inside = mid;
                } else {
                    outside = mid;
                }
            }
            lambda = inside;
        }
        for (k, i) in l.parameters().enumerate() {
            next[i] = state[i] + lambda * h * self.step[k];
        }
        if let Some(index) = next.iter().position(|v| !v.is_finite()) {
            return Err(SampledError::NonFiniteState {
                index,
                value: next[index],
            });
        }
        Ok(())
    }
}

/// `aᵀ b`.
fn dot(a: ColRef<'_, f64>, b: ColRef<'_, f64>) -> f64 {
    (0..a.nrows()).map(|i| a[i] * b[i]).sum()
}
