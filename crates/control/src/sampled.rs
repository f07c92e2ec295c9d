//! The controller as a robot's control loop calls it: one call per sampling
//! period with the measured `θ`, `θ̇` and the time, the torque out, the
//! controller's own states kept inside and advanced over each period with a
//! fixed amount of work ([`crate::discrete_update`]).

use crate::discrete_update::{DiscreteUpdate, PeriodStart};
use crate::{ControlError, Controller, Diagnostics, Reference, SubTask};
use faer::{Col, ColRef, MatRef};
use selfmotion_estimation::{GainForm, Update};
use selfmotion_kinematics::TaskMap;
use selfmotion_linalg::check::{check_col, check_shape};
use selfmotion_model::Dynamics;
use thiserror::Error;

/// Why a [`SampledController`] call was refused; after any of them the
/// controller is exactly as before the call (state, torque, diagnostics).
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum SampledError {
    /// The controller's evaluation at the new sample failed (bad sizes,
    /// non-finite measurement, singular `J`, `M̂` not positive definite,
    /// non-finite torque, …).
    #[error(transparent)]
    Control(#[from] ControlError),
    /// The sample time is not a finite number.
    #[error("sample time t = {t} s is not finite")]
    NonFiniteTime {
        /// The time given (s).
        t: f64,
    },
    /// The sample time does not come after the last successful sample's.
    #[error("sample time t = {t} s does not come after the last sample at {previous} s")]
    TimeNotIncreasing {
        /// The last successful sample's time (s).
        previous: f64,
        /// The time given (s).
        t: f64,
    },
    /// The period's update matrix `A = R_k + h(1 − c)W_kᵀW_k` lost positive
    /// definiteness to rounding (it is positive definite in exact arithmetic).
    #[error("the period's update matrix R + h(1 - c) W'W is not positive definite (pivot {pivot})")]
    UpdateNotPositiveDefinite {
        /// The Cholesky pivot that failed.
        pivot: usize,
    },
    /// The controller's estimator keeps its gain in another form than the
    /// information form `R = Γ⁻¹`, which the period's update is written in
    /// (`selfmotion_control::discrete_update`).
    #[error(
        "the sampled-data update integrates the gain in information form (Update::LeastSquares or Update::Gradient), not {update:?}"
    )]
    UnsupportedGainForm {
        /// The estimator's update law.
        update: Update,
    },
    /// The controller state after the period is not finite.
    #[error("controller state entry {index} is not finite after the period ({value})")]
    NonFiniteState {
        /// Index in the estimator's state layout.
        index: usize,
        /// Its value.
        value: f64,
    },
}

/// One sample of the robot, as its control loop reads it at time `t`.
#[derive(Debug, Clone, Copy)]
pub struct Measurement<'a> {
    /// Sample time `t_k` (s); it must increase from call to call, at any
    /// (also varying) period.
    pub t: f64,
    /// Measured joint positions `θ_k` (n, rad).
    pub theta: ColRef<'a, f64>,
    /// Measured joint rates `θ̇_k` (n, rad/s).
    pub dtheta: ColRef<'a, f64>,
    /// The torque the drives actually applied over the period that ends at
    /// `t` (n, N·m), when they report it (saturation, a torque filter);
    /// `None`: the torque the last successful call returned. Ignored at the
    /// first call, which ends no period.
    pub applied_torque: Option<ColRef<'a, f64>>,
}

/// The adaptive controller of Tatlicioglu et al. (2009) as a sampled-data
/// control loop runs it: [`SampledController::step`] once per period takes
/// the measurement at `t_k` and the reference `x_d(t_k)`, `ẋ_d`, `ẍ_d`, and
/// returns the torque `τ_k` of eq. (26) to hold until the next call.
///
/// **Inside one call**, in order: the controller's state `[φ̂, R, P, τ_f]` is
/// advanced over the period `h = t_k − t_{k−1}` that just ended, at the
/// measurement held from `t_{k−1}` and with the torque applied over it, by
/// the discrete update of [`crate::discrete_update`] (exact filters (31),
/// (32); recursive least squares in information form for (46), (47),
/// linearly implicit, unconditionally stable, first order in `h`); then one
/// [`Controller::step`] at the new measurement gives `τ_k` and the rates the
/// next period's update starts from. Bounded time: one controller evaluation,
/// one p×p Cholesky factorization and `O(p²)` more per call, whatever `h`;
/// a step that leaves the admissible set adds at most
/// [`crate::discrete_update::RETURN_ITERATIONS`] solves with that factor and
/// that many plus [`crate::discrete_update::BISECTIONS`] evaluations of the
/// set. Nothing is allocated after construction.
///
/// **The reference is needed at the sample only.** The state's equations
/// (31), (32), (46), (47) contain `θ`, `θ̇`, the applied torque and the state,
/// never `x_d`: only the torque (26) does, and it is computed once per period
/// at `t_k`. So a call takes the reference sample `x_d(t_k)` as a
/// [`Reference`] (from a trajectory generator, or a ROS topic), and no
/// trajectory type is needed in this crate.
///
/// **All or nothing.** A call that fails returns the error and changes
/// nothing: [`SampledController::torque`] is still the last good torque
/// (never NaN), the state and the last sample are kept, and the next
/// successful call advances over the whole time since that sample with the
/// torque applied in between (the last good torque, unless the measurement
/// says otherwise). Before the first successful call the torque is zero.
///
/// **Departures from the paper**, which is continuous-time: the controller
/// sees the robot only at the samples (zero-order hold of the measurement
/// and of the torque), so the closed loop matches the continuous one only as
/// the period goes to zero (first order), and (A3) `τ_f = Y_f φ` holds to
/// O(h); the update holds `M̂⁻¹` and `W` over each period.
pub struct SampledController<D: Dynamics, T: TaskMap, S: SubTask> {
    controller: Controller<D, T, S>,
    /// The state at the last successful sample.
    state: Vec<f64>,
    /// Scratch for the state at the new sample.
    next: Vec<f64>,
    /// Scratch for the rates of the new sample's evaluation.
    rate: Vec<f64>,
    /// What the advance over the current period needs from its start.
    start: PeriodStart,
    update: DiscreteUpdate,
    /// The last good torque (N·m).
    torque: Col<f64>,
    /// The last successful sample's time (s).
    last_time: Option<f64>,
}

impl<D: Dynamics, T: TaskMap, S: SubTask> SampledController<D, T, S> {
    /// Wraps `controller` with its state at `t0`: `φ̂(t0) = φ̂0` (p), `Γ(t0) =
    /// Γ0` (p×p, symmetric positive definite), and the filters started at
    /// `θ0`, `θ̇0` (n; rad, rad/s) as [`Controller::initial_state`] does. All
    /// memory is allocated here. The first [`SampledController::step`] should
    /// measure the robot at `θ0`, `θ̇0`.
    ///
    /// # Errors
    /// As [`Controller::initial_state`]: bad sizes, `Γ0` not SPD, `φ̂0`
    /// outside the admissible set; [`SampledError::UnsupportedGainForm`].
    pub fn new(
        mut controller: Controller<D, T, S>,
        theta0: ColRef<'_, f64>,
        dtheta0: ColRef<'_, f64>,
        phi_hat0: ColRef<'_, f64>,
        gamma0: MatRef<'_, f64>,
    ) -> Result<Self, SampledError> {
        let mut state = vec![0.0; controller.layout().dim()];
        controller.initial_state(theta0, dtheta0, phi_hat0, gamma0, &mut state)?;
        Self::from_state(controller, &state)
    }

    /// Wraps `controller` with a given state (the estimator's layout,
    /// [`Controller::layout`]), for example one made by
    /// [`Controller::initial_state`] or kept from an earlier run.
    ///
    /// # Errors
    /// A state of the wrong length or with non-finite entries;
    /// [`SampledError::UnsupportedGainForm`] for an estimator whose gain is
    /// not in information form.
    pub fn from_state(
        controller: Controller<D, T, S>,
        state: &[f64],
    ) -> Result<Self, SampledError> {
        let update = controller.estimator().settings().update;
        if update.gain_form() != GainForm::Information {
            return Err(SampledError::UnsupportedGainForm { update });
        }
        let layout = controller.layout();
        check_shape("controller state", state.len(), 1, layout.dim(), 1)
            .map_err(ControlError::from)?;
        check_col("controller state", ColRef::from_slice(state), layout.dim())
            .map_err(ControlError::from)?;
        let (n, p) = (controller.dof(), controller.num_parameters());
        let settings = controller.estimator().settings();
        Ok(Self {
            start: PeriodStart::new(layout, n, p),
            update: DiscreteUpdate::new(
                layout,
                p,
                settings.alpha,
                controller.estimator().admissible_set().clone(),
            ),
            state: state.to_vec(),
            next: state.to_vec(),
            rate: vec![0.0; layout.dim()],
            torque: Col::zeros(n),
            last_time: None,
            controller,
        })
    }

    /// One control period: advances the state from the last successful
    /// sample to `measurement.t` and returns the torque `τ_k` (n, N·m) of
    /// eq. (26) at the measured `θ_k`, `θ̇_k` and the `reference` at `t_k`,
    /// clamped to the controller's torque limits if it has any
    /// ([`Controller::with_torque_limits`]). Hold it until the next call.
    /// Allocates nothing; the work is bounded ([`SampledController`]).
    ///
    /// # Errors
    /// A non-finite `t`, or one not after the last successful sample; an
    /// `applied_torque` without n finite entries; the update's
    /// [`SampledError::UpdateNotPositiveDefinite`] and
    /// [`SampledError::NonFiniteState`]; every error of [`Controller::step`].
    /// On error nothing changes and [`SampledController::torque`] is the last
    /// good torque.
    pub fn step(
        &mut self,
        measurement: Measurement<'_>,
        reference: Reference<'_>,
    ) -> Result<ColRef<'_, f64>, SampledError> {
        let t = measurement.t;
        if !t.is_finite() {
            return Err(SampledError::NonFiniteTime { t });
        }
        match self.last_time {
            Some(previous) => {
                let h = t - previous;
                if !(h > 0.0 && h.is_finite()) {
                    return Err(SampledError::TimeNotIncreasing { previous, t });
                }
                let applied = match measurement.applied_torque {
                    Some(applied) => {
                        check_col("applied torque", applied, self.controller.dof())
                            .map_err(ControlError::from)?;
                        applied
                    }
                    None => self.torque.as_ref(),
                };
                self.update
                    .advance(&self.state, &self.start, h, applied, &mut self.next)?;
            }
            None => self.next.copy_from_slice(&self.state),
        }
        self.controller.step(
            measurement.theta,
            measurement.dtheta,
            reference,
            &self.next,
            &mut self.rate,
        )?;
        // Commit.
        std::mem::swap(&mut self.state, &mut self.next);
        std::mem::swap(&mut self.start.rate, &mut self.rate);
        let estimator = self.controller.estimator();
        self.start
            .weighted_regressor
            .copy_from(estimator.weighted_regressor());
        self.start.projection_weight = estimator.projection_weight();
        self.start
            .prediction_error
            .copy_from(estimator.prediction_error());
        self.start
            .constraint_gradient
            .copy_from(estimator.admissible_set().gradient());
        self.torque.copy_from(self.controller.torque());
        self.last_time = Some(t);
        Ok(self.torque.as_ref())
    }

    /// The torque (n, N·m) of the last successful [`SampledController::step`]
    /// (zero before the first): what the drives should keep applying.
    pub fn torque(&self) -> ColRef<'_, f64> {
        self.torque.as_ref()
    }

    /// The controller's state `[φ̂, R, P, τ_f]` at the last successful sample
    /// (the estimator's layout, [`Controller::layout`]).
    pub fn state(&self) -> &[f64] {
        &self.state
    }

    /// The estimate `φ̂` (p) at the last successful sample.
    pub fn parameters(&self) -> &[f64] {
        &self.state[self.controller.layout().parameters()]
    }

    /// How many periods' estimate steps were cut back to the admissible set's
    /// boundary so far ([`crate::discrete_update`]): the discrete counterpart
    /// of the projection acting.
    pub fn boundary_cuts(&self) -> u64 {
        self.update.cuts()
    }

    /// The time (s) of the last successful sample, `None` before the first.
    pub fn last_sample_time(&self) -> Option<f64> {
        self.last_time
    }

    /// The diagnostics (`e`, `z`, `p`, `β`, …) of the last successful sample
    /// ([`Controller::diagnostics`]).
    pub fn diagnostics(&self) -> &Diagnostics {
        self.controller.diagnostics()
    }

    /// The wrapped controller (gains, estimator, kinematics of the last sample).
    pub fn controller(&self) -> &Controller<D, T, S> {
        &self.controller
    }
}
