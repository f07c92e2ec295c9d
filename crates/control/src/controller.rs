//! The assembled controller: one continuous-time step of eq. (26) with the
//! estimator of eqs. (31)–(48) and the null-space law (49)–(60).

use crate::null_space::{null_space_auxiliary_error, null_space_error, null_space_input};
use crate::task_space::{
    auxiliary_error, auxiliary_input, estimation_input, filtered_error, task_input, tracking_errors,
};
use crate::{ControlError, Gains, SubTask, SubTaskEval, SubTaskSignals};
use faer::{Col, ColRef, Mat, MatRef};
use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings, StateLayout, Update};
use selfmotion_kinematics::{Redundancy, TaskMap};
use selfmotion_linalg::check::{check_col, check_shape};
use selfmotion_linalg::dense::gemv;
use selfmotion_linalg::smallest_eigenvalue::SmallestEigenvalue;
use selfmotion_model::Dynamics;

/// The desired task-space trajectory at one instant: `x_d`, `ẋ_d`, `ẍ_d`
/// (m entries each; m, m/s, m/s²), assumed bounded (section 4).
#[derive(Debug, Clone, Copy)]
pub struct Reference<'a> {
    /// Desired position `x_d`.
    pub position: ColRef<'a, f64>,
    /// Desired velocity `ẋ_d`.
    pub velocity: ColRef<'a, f64>,
    /// Desired acceleration `ẍ_d`.
    pub acceleration: ColRef<'a, f64>,
}

/// Every signal of one controller step, for logging and for the closed-loop
/// identities (ERRATA.md): the simulator and the reproduction read these, so
/// nobody recomputes them.
#[derive(Debug, Clone)]
pub struct Diagnostics {
    /// Task-space position `x(θ)` (m).
    pub x: Col<f64>,
    /// Tracking error `e = x_d − x`, eq. (17) (m).
    pub e: Col<f64>,
    /// Its rate `ė = ẋ_d − Jθ̇` (m/s).
    pub de: Col<f64>,
    /// Filtered tracking error `r = ė + σ1 e`, eq. (37) (m/s).
    pub r: Col<f64>,
    /// Auxiliary error `y = r − (1/α) J z`, eq. (41); `y(t) = y(t0) e^{−σ2 t}` (45).
    pub y: Col<f64>,
    /// Prediction error `z = M̂⁻¹(τ_f − Y_f φ̂)`, eq. (33) (n, rad/s²).
    pub z: Col<f64>,
    /// Null-space velocity error `ė_N`, eq. (49) (n, rad/s).
    pub de_n: Col<f64>,
    /// Null-space auxiliary error `p`, eq. (52); `‖p(t)‖ = ‖p(t0)‖ e^{−k_n t}` (55).
    pub p: Col<f64>,
    /// Null-space input `φ_N`, eq. (54) with ERRATA E4's sign (n, rad/s²).
    pub phi_n: Col<f64>,
    /// Sub-task function `β(θ)`.
    pub beta: f64,
    /// `y_a = exp(−k_y β)`, eq. (56).
    pub y_a: f64,
    /// Smallest singular value of `J` (Remark 2).
    pub sigma_min: f64,
    /// Smallest eigenvalue of `M̂ = M(θ; φ̂)` at the current θ.
    pub mhat_min_eig: f64,
    /// Constraint value `h(φ̂)` of the admissible set (≥ 0 inside).
    pub constraint: f64,
    /// Weight `c ∈ [0, 1]` with which the projection acted (0: inactive).
    pub projection_weight: f64,
}

impl Diagnostics {
    fn new(n: usize, m: usize) -> Self {
        Self {
            x: Col::zeros(m),
            e: Col::zeros(m),
            de: Col::zeros(m),
            r: Col::zeros(m),
            y: Col::zeros(m),
            z: Col::zeros(n),
            de_n: Col::zeros(n),
            p: Col::zeros(n),
            phi_n: Col::zeros(n),
            beta: 0.0,
            y_a: 1.0,
            sigma_min: 0.0,
            mhat_min_eig: 0.0,
            constraint: 0.0,
            projection_weight: 0.0,
        }
    }
}

/// Settings of the estimator inside a [`Controller`]: the update law; `α` is
/// taken from the [`Gains`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EstimatorChoice {
    /// Least squares (46)–(48), the paper's law, or the constant-gain gradient law.
    pub update: Update,
}

/// Buffers of one step, allocated once.
struct StepBuffers {
    jacobian: Mat<f64>,
    jacobian_rate: Mat<f64>,
    u_aux: Col<f64>,
    u1: Col<f64>,
    u2: Col<f64>,
    g_minus_dtheta: Col<f64>,
    work: Col<f64>,
    acceleration: Col<f64>,
    mhat_rate_z: Col<f64>,
    inertia_scratch: Mat<f64>,
    tau: Col<f64>,
    eigen: SmallestEigenvalue,
}

/// The adaptive controller of Tatlicioglu et al. (2009) for any model `D`,
/// task map `T` (n > m) and sub-task `S`: eq. (26)
/// `τ = M̂ (J⁺u1 + φ_N) + N̂ + u2` with `u1` (27), `u2` (35), `φ_N` (54), the
/// least-squares estimator with projection, and the sub-task law (60).
///
/// Its state is the estimator's ([`StateLayout`]): `φ̂`, `Γ⁻¹`, the filter
/// state `P` and `τ_f`. [`Controller::step`] reads measured `θ`, `θ̇`, the
/// reference and the state (never `θ̈` nor the true parameters) and writes the
/// torque, the state's time derivative and the [`Diagnostics`]. It allocates
/// nothing after [`Controller::new`].
pub struct Controller<D: Dynamics, T: TaskMap, S: SubTask> {
    model: D,
    model_ws: D::Workspace,
    task: T,
    task_ws: T::Workspace,
    sub_task: S,
    sub_task_ws: S::Workspace,
    gains: Gains,
    estimator: Estimator,
    redundancy: Redundancy,
    sub_task_eval: SubTaskEval,
    signals: SubTaskSignals,
    buffers: StepBuffers,
    diagnostics: Diagnostics,
    /// Per-joint torque limits (N·m), if the drives saturate.
    torque_limits: Option<Vec<f64>>,
}

impl<D: Dynamics, T: TaskMap, S: SubTask> Controller<D, T, S> {
    /// Builds the controller; all memory is allocated here.
    ///
    /// `model` is the controller's model structure (its parameters are
    /// estimated, never read), `task` the task map, `sub_task` the β of
    /// section 6, `set` the admissible parameter set that keeps `M̂`
    /// invertible (Remark 4, ERRATA E6).
    ///
    /// # Errors
    /// Dimension mismatches between the parts (`n` joints everywhere, `n > m`).
    pub fn new(
        model: D,
        task: T,
        sub_task: S,
        gains: Gains,
        set: AdmissibleSet,
        choice: EstimatorChoice,
    ) -> Result<Self, ControlError> {
        let (n, p, m) = (model.dof(), model.num_parameters(), task.task_dim());
        check_shape("task map joints", task.dof(), 1, n, 1)?;
        check_shape("sub-task joints", sub_task.dof(), 1, n, 1)?;
        let redundancy = Redundancy::new(n, m)?;
        let estimator = Estimator::new(
            n,
            p,
            EstimatorSettings {
                alpha: gains.alpha(),
                update: choice.update,
            },
            set,
        )?;
        let buffers = StepBuffers {
            jacobian: Mat::zeros(m, n),
            jacobian_rate: Mat::zeros(m, n),
            u_aux: Col::zeros(m),
            u1: Col::zeros(m),
            u2: Col::zeros(n),
            g_minus_dtheta: Col::zeros(n),
            work: Col::zeros(n),
            acceleration: Col::zeros(n),
            mhat_rate_z: Col::zeros(n),
            inertia_scratch: Mat::zeros(n, n),
            tau: Col::zeros(n),
            eigen: SmallestEigenvalue::new(n),
        };
        Ok(Self {
            model_ws: model.workspace(),
            task_ws: task.workspace(),
            sub_task_ws: sub_task.workspace(),
            model,
            task,
            sub_task,
            gains,
            estimator,
            redundancy,
            sub_task_eval: SubTaskEval::new(n),
            signals: SubTaskSignals::new(n),
            buffers,
            diagnostics: Diagnostics::new(n, m),
            torque_limits: None,
        })
    }

    /// Number of joints `n`.
    pub fn dof(&self) -> usize {
        self.model.dof()
    }

    /// Number of task coordinates `m`.
    pub fn task_dim(&self) -> usize {
        self.task.task_dim()
    }

    /// Number of estimated parameters `p`.
    pub fn num_parameters(&self) -> usize {
        self.model.num_parameters()
    }

    /// Length of the controller's state and where each part lies in it.
    pub fn layout(&self) -> StateLayout {
        self.estimator.layout()
    }

    /// The gains.
    pub fn gains(&self) -> Gains {
        self.gains
    }

    /// The model structure the controller estimates the parameters of.
    pub fn model(&self) -> &D {
        &self.model
    }

    /// The task map.
    pub fn task_map(&self) -> &T {
        &self.task
    }

    /// The estimator, with the intermediate values of the last step (`Y_f`, `M̂`, `φ̂̇`, …).
    pub fn estimator(&self) -> &Estimator {
        &self.estimator
    }

    /// The kinematic quantities of the last step (`J⁺`, `I − J⁺J`, `J_φ`, …).
    pub fn redundancy(&self) -> &Redundancy {
        &self.redundancy
    }

    /// Writes the state at `t0` into `out` (length `layout().dim()`):
    /// `φ̂(t0) = φ̂0`, `Γ(t0) = Γ0` (SPD), `Y_f(t0) = 0`, `τ_f(t0) = 0`.
    ///
    /// # Errors
    /// Bad sizes, `Γ0` not SPD, `φ̂0` outside the admissible set (never clamped).
    pub fn initial_state(
        &mut self,
        theta0: ColRef<'_, f64>,
        dtheta0: ColRef<'_, f64>,
        phi_hat0: ColRef<'_, f64>,
        gamma0: MatRef<'_, f64>,
        out: &mut [f64],
    ) -> Result<(), ControlError> {
        self.estimator.initial_state(
            &self.model,
            &mut self.model_ws,
            theta0,
            dtheta0,
            phi_hat0,
            gamma0,
            out,
        )?;
        Ok(())
    }

    /// One continuous-time evaluation of the control law at measured `θ`, `θ̇`
    /// (n; rad, rad/s), the `reference` and the controller `state`; writes the
    /// state's time derivative into `dstate` and keeps the torque
    /// ([`Controller::torque`]) and the [`Diagnostics`].
    ///
    /// In order: `x`, `J`, `J̇`; `J⁺`, `I − J⁺J`, `J_φ` (5), (14); the estimator
    /// (`Y_f`, `M̂`, `z`, `φ̂̇`); `e`, `ė`, `r`, `y` (17), (37), (41); `u_aux` (43),
    /// `u1` (27); `(d/dt M̂) z = M(θ; φ̂̇) z + Ṁ(θ, θ̇; φ̂) z` and `u2` (35);
    /// the sub-task `β`, `y_a`, `g`, `ġ` (56)–(60); `ė_N` (49), `p` (52),
    /// `φ_N` (54, ERRATA E4); `τ` (26); the filtered torque's rate (32).
    ///
    /// # Errors
    /// Bad sizes or non-finite inputs; `σ_min(J) < δ`
    /// ([`selfmotion_kinematics::KinematicsError::Singular`]); `M̂` not
    /// positive definite; a non-finite torque. On error `dstate` is not written.
    pub fn step(
        &mut self,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        reference: Reference<'_>,
        state: &[f64],
        dstate: &mut [f64],
    ) -> Result<(), ControlError> {
        self.step_inner(theta, dtheta, reference, state, dstate, None)
    }

    /// [`Controller::step`] for a loop in which the torque applied to the
    /// robot is not the one this step computes: held over a sampling period by
    /// a zero-order hold, or saturated by the drives. The filtered torque (32)
    /// must filter what the robot received, `τ̇_f = −α τ_f + α τ_applied`, or
    /// (A3) `τ_f = Y_f φ` fails by the difference; everything else is as in
    /// `step`, and [`Controller::torque`] is still the law's own τ (26).
    ///
    /// # Errors
    /// As [`Controller::step`]; `applied` without `n` finite entries.
    pub fn step_with_applied_torque(
        &mut self,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        reference: Reference<'_>,
        state: &[f64],
        dstate: &mut [f64],
        applied: ColRef<'_, f64>,
    ) -> Result<(), ControlError> {
        check_col("applied torque", applied, self.dof())?;
        self.step_inner(theta, dtheta, reference, state, dstate, Some(applied))
    }

    fn step_inner(
        &mut self,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        reference: Reference<'_>,
        state: &[f64],
        dstate: &mut [f64],
        applied: Option<ColRef<'_, f64>>,
    ) -> Result<(), ControlError> {
        let (n, m) = (self.dof(), self.task_dim());
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        check_col("x_d", reference.position, m)?;
        check_col("dx_d", reference.velocity, m)?;
        check_col("ddx_d", reference.acceleration, m)?;
        let g = self.gains;
        let b = &mut self.buffers;
        let d = &mut self.diagnostics;

        self.task.position(&mut self.task_ws, theta, d.x.as_mut())?;
        self.task
            .jacobian(&mut self.task_ws, theta, b.jacobian.as_mut())?;
        self.task
            .jacobian_rate(&mut self.task_ws, theta, dtheta, b.jacobian_rate.as_mut())?;
        self.redundancy.update_projection(
            b.jacobian.as_ref(),
            b.jacobian_rate.as_ref(),
            g.delta(),
        )?;
        d.sigma_min = self.redundancy.sigma_min();

        self.estimator
            .evaluate(&self.model, &mut self.model_ws, theta, dtheta, state)?;
        let est = &self.estimator;
        d.z.copy_from(est.prediction_error());
        d.constraint = est.constraint();
        d.projection_weight = est.projection_weight();
        let phi_hat = ColRef::from_slice(&state[est.layout().parameters()]);

        // Task space, section 4.
        let (jac, jac_rate) = (b.jacobian.as_ref(), b.jacobian_rate.as_ref());
        tracking_errors(
            reference.position,
            reference.velocity,
            d.x.as_ref(),
            jac,
            dtheta,
            d.e.as_mut(),
            d.de.as_mut(),
        )?;
        filtered_error(d.e.as_ref(), d.de.as_ref(), g.sigma1(), d.r.as_mut())?;
        auxiliary_error(d.r.as_ref(), jac, d.z.as_ref(), g.alpha(), d.y.as_mut())?;
        auxiliary_input(
            jac,
            jac_rate,
            d.z.as_ref(),
            g.alpha(),
            g.sigma2(),
            b.u_aux.as_mut(),
        )?;
        task_input(
            reference.acceleration,
            d.e.as_ref(),
            d.de.as_ref(),
            jac_rate,
            dtheta,
            b.u_aux.as_ref(),
            g.k_v(),
            g.k_p(),
            b.u1.as_mut(),
        )?;
        let phi_rate = est.parameter_rate();
        self.model.inertia(
            &mut self.model_ws,
            theta,
            phi_rate,
            b.inertia_scratch.as_mut(),
        )?;
        gemv(
            b.mhat_rate_z.as_mut(),
            0.0,
            b.inertia_scratch.as_ref(),
            d.z.as_ref(),
            1.0,
        )?;
        self.model.inertia_rate(
            &mut self.model_ws,
            theta,
            dtheta,
            phi_hat,
            b.inertia_scratch.as_mut(),
        )?;
        gemv(
            b.mhat_rate_z.as_mut(),
            1.0,
            b.inertia_scratch.as_ref(),
            d.z.as_ref(),
            1.0,
        )?;
        estimation_input(
            est.filtered_regressor(),
            phi_rate,
            b.mhat_rate_z.as_ref(),
            g.alpha(),
            b.u2.as_mut(),
        )?;

        // Sub-task and null space, sections 5–6.
        self.sub_task
            .evaluate(&mut self.sub_task_ws, theta, &mut self.sub_task_eval)?;
        self.signals
            .compute(g.k_y(), g.k_s(), &self.sub_task_eval, dtheta)?;
        d.beta = self.sub_task_eval.beta;
        d.y_a = self.signals.y_a();
        let sig = &self.signals;
        for i in 0..n {
            b.g_minus_dtheta[i] = sig.g()[i] - dtheta[i];
        }
        let projector = self.redundancy.null_space_projector();
        null_space_error(projector, b.g_minus_dtheta.as_ref(), d.de_n.as_mut())?;
        null_space_auxiliary_error(
            d.de_n.as_ref(),
            projector,
            d.z.as_ref(),
            g.alpha(),
            d.p.as_mut(),
        )?;
        null_space_input(
            projector,
            self.redundancy.j_phi(),
            sig.g_rate(),
            d.p.as_ref(),
            d.z.as_ref(),
            b.g_minus_dtheta.as_ref(),
            g.k_n(),
            g.alpha(),
            b.work.as_mut(),
            d.phi_n.as_mut(),
        )?;

        // Torque, eq. (26): τ = M̂ (J⁺u1 + φ_N) + Y_N φ̂ + u2.
        b.acceleration.copy_from(&d.phi_n);
        gemv(
            b.acceleration.as_mut(),
            1.0,
            self.redundancy.pseudo_inverse(),
            b.u1.as_ref(),
            1.0,
        )?;
        b.tau.copy_from(&b.u2);
        gemv(
            b.tau.as_mut(),
            1.0,
            est.estimated_inertia(),
            b.acceleration.as_ref(),
            1.0,
        )?;
        gemv(b.tau.as_mut(), 1.0, est.nonlinear_regressor(), phi_hat, 1.0)?;
        if let Some(i) = (0..n).find(|&i| !b.tau[i].is_finite()) {
            return Err(ControlError::NonFiniteSignal {
                what: "torque",
                value: b.tau[i],
            });
        }

        if let Some(limits) = &self.torque_limits {
            for i in 0..n {
                b.tau[i] = b.tau[i].clamp(-limits[i], limits[i]);
            }
        }

        // Smallest eigenvalue of M̂ (diagnostic), without the rest of the spectrum.
        d.mhat_min_eig = b.eigen.compute(est.estimated_inertia())?;

        let filtered = applied.unwrap_or(b.tau.as_ref());
        self.estimator.write_derivative(filtered, state, dstate)?;
        Ok(())
    }

    /// The same controller with drives that saturate at `±limits` (N·m, n
    /// values, each finite and > 0): [`Controller::torque`] is then the law's
    /// τ (26) clamped to the limits, and the filtered torque (32) filters the
    /// clamped torque, the one the robot receives, so that (A3) still holds. A
    /// departure from the paper, whose analysis assumes unbounded torque.
    ///
    /// # Errors
    /// [`ControlError::Argument`] for a wrong length or non-finite limit;
    /// [`ControlError::InvalidGain`] for a limit that is not > 0.
    pub fn with_torque_limits(mut self, limits: &[f64]) -> Result<Self, ControlError> {
        self.set_torque_limits(Some(limits))?;
        Ok(self)
    }

    /// Sets (`Some`) or removes (`None`) the torque limits of
    /// [`Controller::with_torque_limits`]; allocates.
    ///
    /// # Errors
    /// As [`Controller::with_torque_limits`]; the limits are then unchanged.
    pub fn set_torque_limits(&mut self, limits: Option<&[f64]>) -> Result<(), ControlError> {
        if let Some(limits) = limits {
            check_col("torque limits", ColRef::from_slice(limits), self.dof())?;
            if let Some(&value) = limits.iter().find(|&&l| l <= 0.0) {
                return Err(ControlError::InvalidGain {
                    name: "torque limit",
                    value,
                    rule: "> 0",
                });
            }
        }
        self.torque_limits = limits.map(<[f64]>::to_vec);
        Ok(())
    }

    /// The torque `τ` (n, N·m) of the last successful [`Controller::step`],
    /// eq. (26), clamped to the torque limits if there are any
    /// ([`Controller::with_torque_limits`]).
    pub fn torque(&self) -> ColRef<'_, f64> {
        self.buffers.tau.as_ref()
    }

    /// The diagnostics of the last successful [`Controller::step`].
    pub fn diagnostics(&self) -> &Diagnostics {
        &self.diagnostics
    }

    /// `‖p‖` of the last step: the quantity that decays as `e^{−k_n t}` (D5).
    pub fn null_space_error_norm(&self) -> f64 {
        self.diagnostics.p.norm_l2()
    }
}
