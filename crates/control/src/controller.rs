//! The assembled controller: one continuous-time step of eq. (26) with the
//! estimator of eqs. (31)–(48) and the null-space law (49)–(60).
//!
//! Split by concept: the controller, its construction and the step's boundary
//! (here); the step's stages in order, each checking the signals it produced
//! (`stages.rs`); the scratch of one step (`step_buffers.rs`); the signals a
//! step keeps (`diagnostics.rs`).
//!
//! **All or nothing.** A step computes into scratch (the pending diagnostics
//! and the pending torque) and commits both, by swapping them with the kept
//! ones, only once every stage and the state derivative have succeeded; so
//! after a failed step [`Controller::torque`] and [`Controller::diagnostics`]
//! are bit for bit those of the last successful step, and `dstate` is not
//! written.

mod diagnostics;
mod stages;
mod step_buffers;

pub use diagnostics::Diagnostics;

use crate::{ControlError, Gains, SubTask, SubTaskEval, SubTaskSignals};
use faer::{Col, ColRef, MatRef};
use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings, StateLayout, Update};
use selfmotion_kinematics::{Redundancy, TaskMap};
use selfmotion_linalg::check::{check_col, check_shape};
use selfmotion_model::Dynamics;
use step_buffers::StepBuffers;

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

/// Settings of the estimator inside a [`Controller`]: the update law; `α` is
/// taken from the [`Gains`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct EstimatorChoice {
    /// Least squares (46)–(48), the paper's law, or the constant-gain gradient law.
    pub update: Update,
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
    /// The diagnostics being computed by the current step.
    pending: Diagnostics,
    /// The diagnostics of the last successful step.
    diagnostics: Diagnostics,
    /// The torque of the last successful step (n, N·m).
    torque: Col<f64>,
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
            buffers: StepBuffers::new(n, m),
            pending: Diagnostics::new(n, m),
            diagnostics: Diagnostics::new(n, m),
            torque: Col::zeros(n),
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

    /// The estimator, with the intermediate values of the last step evaluated
    /// (`Y_f`, `M̂`, `φ̂̇`, …): its working state, which a failed step may have
    /// overwritten (the step's results are [`Controller::torque`] and
    /// [`Controller::diagnostics`]).
    pub fn estimator(&self) -> &Estimator {
        &self.estimator
    }

    /// The kinematic quantities of the last step evaluated (`J⁺`, `I − J⁺J`,
    /// `J_φ`, …): working state, as [`Controller::estimator`].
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
    /// All or nothing: on error `dstate` is not written, and
    /// [`Controller::torque`] and [`Controller::diagnostics`] keep, bit for
    /// bit, the values of the last successful step.
    ///
    /// # Errors
    /// [`ControlError::Argument`] for bad sizes or non-finite inputs; an error
    /// of the task map or `σ_min(J) < δ`
    /// ([`selfmotion_kinematics::KinematicsError::Singular`]); an estimator
    /// error (`M̂` not positive definite, a state that is not finite);
    /// [`ControlError::NonFiniteSignal`] for a signal that overflowed inside
    /// the step: `phi_hat_rate`; the sub-task's `beta`, `y_a`, `g`, `g_rate`;
    /// then the first of `x`, `z`, `e`, `de`, `r`, `y`, `de_n`, `p`, `phi_n`
    /// (stage order); then `torque`.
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
        self.step_inner(theta, dtheta, reference, state, dstate, Some(applied))
    }

    /// The step: checks every input once (the boundary: nothing downstream
    /// checks them again), runs the stages in order, writes `dstate` and only
    /// then commits the pending torque and diagnostics.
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
        if let Some(applied) = applied {
            check_col("applied torque", applied, n)?;
        }
        let dim = self.layout().dim();
        check_shape("controller state", state.len(), 1, dim, 1)?;
        check_shape("controller state derivative", dstate.len(), 1, dim, 1)?;

        self.kinematics_stage(theta, dtheta)?;
        // The estimator checks the state's finiteness, once.
        self.estimation_stage(theta, dtheta, state)?;
        self.task_space_stage(dtheta, reference)?;
        self.null_space_stage(theta, dtheta)?;
        self.pending.check_finite()?;
        self.torque_stage(state)?;

        let filtered = applied.unwrap_or(self.buffers.tau.as_ref());
        self.estimator.write_derivative(filtered, state, dstate)?;
        core::mem::swap(&mut self.diagnostics, &mut self.pending);
        core::mem::swap(&mut self.torque, &mut self.buffers.tau);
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
        self.torque.as_ref()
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
