//! The closed loop: a plant with the true parameters, driven by the
//! controller, on one flat state for the integrators.

use crate::{OdeSystem, Trajectory};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::{Col, ColRef, Mat, Par};
use selfmotion_control::{ControlError, Controller, Reference, SubTask};
use selfmotion_kinematics::TaskMap;
use selfmotion_linalg::check::{check_col, check_mat, check_shape};
use selfmotion_model::{Dynamics, ModelError};
use std::ops::Range;
use thiserror::Error;

/// Why the closed loop's right-hand side could not be evaluated.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum LoopError {
    /// The controller failed (singular `J`, `M̂` not invertible, …).
    #[error("controller: {0}")]
    Control(#[from] ControlError),
    /// The plant model failed (bad sizes, non-finite state).
    #[error("plant: {0}")]
    Plant(#[from] ModelError),
    /// The plant's inertia matrix `M(θ; φ)` is not positive definite.
    #[error("plant inertia M(theta; phi) is not positive definite")]
    PlantInertia,
    /// A joint moves faster than the loop's speed limit
    /// ([`ClosedLoop::with_speed_limit`]): the run is taken to have diverged.
    #[error("joint {joint} speed {speed} rad/s exceeds the limit {limit} rad/s")]
    SpeedLimit {
        /// Joint index, from 0.
        joint: usize,
        /// Its speed |θ̇ᵢ| (rad/s).
        speed: f64,
        /// The limit (rad/s).
        limit: f64,
    },
    /// The trajectory and the task map disagree on the task dimension.
    #[error("trajectory has {trajectory} coordinates, the task map {task}")]
    TaskDimension {
        /// The trajectory's dimension.
        trajectory: usize,
        /// The task map's `m`.
        task: usize,
    },
}

/// A failed argument check, as the model error of the same name
/// ([`LoopError::Plant`]).
impl From<selfmotion_linalg::LinalgError> for LoopError {
    fn from(e: selfmotion_linalg::LinalgError) -> Self {
        Self::Plant(ModelError::from(e))
    }
}

/// Where each part of the closed loop's state lies:
/// `[θ (n), θ̇ (n), controller state, ∫₀ᵗ zᵀz dt (1), ∫₀ᵗ c dt (1)]`, with `c`
/// the projection's boundary-layer weight.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LoopLayout {
    n: usize,
    controller: usize,
}

impl LoopLayout {
    /// Joint positions `θ` (rad).
    pub fn theta(&self) -> Range<usize> {
        0..self.n
    }
    /// Joint rates `θ̇` (rad/s).
    pub fn dtheta(&self) -> Range<usize> {
        self.n..2 * self.n
    }
    /// The controller's state (its own layout: `Controller::layout`).
    pub fn controller(&self) -> Range<usize> {
        2 * self.n..2 * self.n + self.controller
    }
    /// Index of `∫ zᵀz`, integrated as a state for the identity (C3).
    pub fn int_zz(&self) -> usize {
        2 * self.n + self.controller
    }
    /// Index of `∫ c dt`, the integral of the projection's boundary-layer
    /// weight `c ∈ [0, 1]`: it is constant over an interval exactly when the
    /// projection was inactive throughout it, between samples included, which
    /// is where (C3) holds with equality.
    pub fn int_projection(&self) -> usize {
        self.int_zz() + 1
    }
    /// Total state length.
    pub fn dim(&self) -> usize {
        2 * self.n + self.controller + 2
    }
}

/// The closed loop of section 7: plant `M(θ;φ)θ̈ + N(θ,θ̇;φ) = τ` with the true
/// `φ`, the controller's torque `τ`, the desired trajectory, and `∫zᵀz`.
///
/// Each right-hand-side evaluation calls [`Controller::step`] once, then solves
/// the plant's `M θ̈ = τ − N` through a Cholesky factor. Nothing allocates after
/// [`ClosedLoop::new`].
pub struct ClosedLoop<P: Dynamics, D: Dynamics, T: TaskMap, S: SubTask, R: Trajectory> {
    plant: P,
    plant_ws: P::Workspace,
    phi: Col<f64>,
    truth: Col<f64>,
    controller: Controller<D, T, S>,
    trajectory: R,
    layout: LoopLayout,
    speed_limit: f64,
    mass: Mat<f64>,
    accel: Col<f64>,
    bias: Col<f64>,
    x_d: Vec<f64>,
    dx_d: Vec<f64>,
    ddx_d: Vec<f64>,
    llt_buf: MemBuffer,
    hold: Hold,
}

/// The zero-order hold of a sampled-data loop ([`ClosedLoop::hold`]): the
/// measurement `(θ_k, θ̇_k)` the controller sees and the torque `τ_k` the plant
/// receives over one period.
#[derive(Debug, Clone)]
struct Hold {
    active: bool,
    theta: Col<f64>,
    dtheta: Col<f64>,
    tau: Col<f64>,
    /// Scratch for the derivative computed at the start of a period.
    scratch: Vec<f64>,
    /// Measurement noise added to each held sample, and its generator.
    noise: Option<(MeasurementNoise, NormalSource)>,
}

/// Gaussian measurement noise of a sampled-data loop
/// ([`ClosedLoop::with_measurement_noise`]): independent zero-mean normal
/// errors on every joint's sampled angle and rate, from a seeded generator so
/// that a run is reproducible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MeasurementNoise {
    /// Standard deviation of each sampled joint angle (rad), ≥ 0.
    pub theta: f64,
    /// Standard deviation of each sampled joint rate (rad/s), ≥ 0.
    pub dtheta: f64,
    /// Seed of the generator.
    pub seed: u64,
}

/// Standard normal numbers: SplitMix64 uniforms through Box–Muller.
#[derive(Debug, Clone)]
struct NormalSource {
    state: u64,
    spare: Option<f64>,
}

impl NormalSource {
    fn new(seed: u64) -> Self {
        Self {
            state: seed,
            spare: None,
        }
    }

    /// A uniform number in (0, 1] (SplitMix64, top 53 bits).
    fn uniform(&mut self) -> f64 {
        self.state = self.state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        ((z >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    fn normal(&mut self) -> f64 {
        if let Some(value) = self.spare.take() {
            return value;
        }
        let radius = (-2.0 * self.uniform().ln()).sqrt();
        let angle = std::f64::consts::TAU * self.uniform();
        self.spare = Some(radius * angle.sin());
        radius * angle.cos()
    }
}

impl<P: Dynamics, D: Dynamics, T: TaskMap, S: SubTask, R: Trajectory> ClosedLoop<P, D, T, S, R> {
    /// Builds the loop: `plant` with its true parameters `phi` (in the
    /// plant's parameterization), the `controller` and the desired
    /// `trajectory` (its dimension must be the task map's `m`).
    ///
    /// `truth` is the same robot's true parameter vector in the controller
    /// model's parameterization; it is read only by the diagnostics
    /// ([`ClosedLoop::sample_row`]: `‖τ_f − Y_f φ‖`, `V1`), never by the
    /// controller. The plant and the controller may be different models of
    /// the same robot (for example the general planar arm driving a
    /// controller built on the paper's printed model).
    ///
    /// # Errors
    /// Mismatched dimensions; non-finite `phi` or `truth`.
    pub fn new(
        plant: P,
        phi: ColRef<'_, f64>,
        controller: Controller<D, T, S>,
        truth: ColRef<'_, f64>,
        trajectory: R,
    ) -> Result<Self, LoopError> {
        let n = controller.dof();
        selfmotion_linalg::check::check_shape("plant joints", plant.dof(), 1, n, 1)?;
        check_col("phi", phi, plant.num_parameters())?;
        check_col("truth", truth, controller.num_parameters())?;
        let m = controller.task_dim();
        if trajectory.dim() != m {
            return Err(LoopError::TaskDimension {
                trajectory: trajectory.dim(),
                task: m,
            });
        }
        let layout = LoopLayout {
            n,
            controller: controller.layout().dim(),
        };
        let llt_req =
            llt::factor::cholesky_in_place_scratch::<f64>(n, Par::Seq, Default::default());
        Ok(Self {
            plant_ws: plant.workspace(),
            plant,
            phi: phi.to_owned(),
            truth: truth.to_owned(),
            controller,
            trajectory,
            layout,
            speed_limit: f64::INFINITY,
            mass: Mat::zeros(n, n),
            accel: Col::zeros(n),
            bias: Col::zeros(n),
            x_d: vec![0.0; m],
            dx_d: vec![0.0; m],
            ddx_d: vec![0.0; m],
            llt_buf: MemBuffer::new(llt_req),
            hold: Hold {
                active: false,
                theta: Col::zeros(n),
                dtheta: Col::zeros(n),
                tau: Col::zeros(n),
                scratch: vec![0.0; layout.dim()],
                noise: None,
            },
        })
    }

    /// Stops the run with [`LoopError::SpeedLimit`] as soon as a joint rate
    /// exceeds `limit` (rad/s, > 0) at any evaluation: a real arm's speed
    /// limit, and a cheap way to end a run whose solution escapes (the
    /// integrator would otherwise shrink its step without end). Default, and for a `limit` that is not
    /// a number > 0: no limit.
    #[must_use]
    pub fn with_speed_limit(mut self, limit: f64) -> Self {
        self.speed_limit = if limit > 0.0 { limit } else { f64::INFINITY };
        self
    }

    /// Starts a sampling period at `(t, y)` (a sampled-data loop, as on a real
    /// robot at a fixed rate): the measurement `(θ_k, θ̇_k)` is taken from `y`
    /// (plus measurement noise, [`ClosedLoop::with_measurement_noise`]) and held, the controller computes `τ_k` from it and its state in `y`,
    /// and until the next `hold` (or [`ClosedLoop::release`]) the right-hand
    /// side feeds the plant the held `τ_k` (zero-order hold) while the
    /// controller's own states evolve by its ODE at the held measurement and the
    /// reference at the current time: the same [`Controller::step`] advanced
    /// over one period. [`crate::simulate_sampled`] drives it.
    ///
    /// The filtered torque (32) filters the held `τ_k`, the torque the plant
    /// receives ([`Controller::step_with_applied_torque`]). A departure from
    /// the paper, which is continuous-time: over a period the controller does
    /// not see the motion, so the loop matches the continuous one only as the
    /// period goes to zero, and (A3) holds only to O(period).
    ///
    /// # Errors
    /// Wrong `y` length, non-finite state, the controller's errors.
    pub fn hold(&mut self, t: f64, y: &[f64]) -> Result<(), LoopError> {
        let l = self.layout;
        check_shape("loop state", y.len(), 1, l.dim(), 1)?;
        let hold = &mut self.hold;
        for i in 0..l.n {
            hold.theta[i] = y[i];
            hold.dtheta[i] = y[l.n + i];
        }
        if let Some((noise, source)) = &mut hold.noise {
            for i in 0..l.n {
                hold.theta[i] += noise.theta * source.normal();
                hold.dtheta[i] += noise.dtheta * source.normal();
            }
        }
        // The controller's step at the held measurement gives τ_k; the
        // derivative computed with it is discarded.
        hold.active = true;
        let mut scratch = std::mem::take(&mut self.hold.scratch);
        let evaluated = self.rhs(t, y, &mut scratch);
        self.hold.scratch = scratch;
        if let Err(e) = evaluated {
            self.hold.active = false;
            return Err(e);
        }
        for i in 0..l.n {
            self.hold.tau[i] = self.controller.torque()[i];
        }
        Ok(())
    }

    /// The same loop with Gaussian measurement noise on the samples of a
    /// sampled-data loop ([`ClosedLoop::hold`], [`crate::simulate_sampled`]):
    /// the controller sees `θ_k + n_θ`, `θ̇_k + n_θ̇`. The continuous loop
    /// ([`crate::simulate`]) ignores it: white noise has no meaning inside an
    /// ODE's right-hand side.
    ///
    /// # Errors
    /// A standard deviation that is not finite and ≥ 0.
    pub fn with_measurement_noise(mut self, noise: MeasurementNoise) -> Result<Self, LoopError> {
        for (what, value) in [("theta noise", noise.theta), ("dtheta noise", noise.dtheta)] {
            if !(value.is_finite() && value >= 0.0) {
                return Err(LoopError::Control(ControlError::InvalidGain {
                    name: what,
                    value,
                    rule: "finite and >= 0",
                }));
            }
        }
        self.hold.noise = Some((noise, NormalSource::new(noise.seed)));
        Ok(self)
    }

    /// Ends sampled-data operation: the right-hand side is the continuous loop again.
    pub fn release(&mut self) {
        self.hold.active = false;
    }

    /// The same loop with drives that saturate at `±limits` (N·m, n values):
    /// the plant receives the controller's torque clamped to them, and the
    /// controller's filtered torque filters the clamped torque
    /// ([`Controller::with_torque_limits`]).
    ///
    /// # Errors
    /// A wrong length, a non-finite limit or one that is not > 0.
    pub fn with_torque_limits(mut self, limits: &[f64]) -> Result<Self, LoopError> {
        self.controller.set_torque_limits(Some(limits))?;
        Ok(self)
    }

    /// The state layout.
    pub fn layout(&self) -> LoopLayout {
        self.layout
    }

    /// The controller, with the diagnostics of the last evaluation.
    pub fn controller(&self) -> &Controller<D, T, S> {
        &self.controller
    }

    /// The plant's true parameters `φ` (plant parameterization).
    pub fn plant_parameters(&self) -> ColRef<'_, f64> {
        self.phi.as_ref()
    }

    /// The true parameters in the controller's parameterization (diagnostics only).
    pub fn true_parameters(&self) -> ColRef<'_, f64> {
        self.truth.as_ref()
    }

    /// The desired trajectory.
    pub fn trajectory(&self) -> &R {
        &self.trajectory
    }

    /// The desired position `x_d` of the last evaluation.
    pub fn desired_position(&self) -> &[f64] {
        &self.x_d
    }

    /// The plant's acceleration `θ̈` of the last evaluation (rad/s²).
    pub fn acceleration(&self) -> ColRef<'_, f64> {
        self.accel.as_ref()
    }

    /// The initial state: the plant at `θ0`, `θ̇0`, the controller from `φ̂0`,
    /// `Γ0` (see [`Controller::initial_state`]), `∫zᵀz = 0`.
    ///
    /// # Errors
    /// Bad sizes, `Γ0` not SPD, `φ̂0` outside the admissible set.
    pub fn initial_state(
        &mut self,
        theta0: ColRef<'_, f64>,
        dtheta0: ColRef<'_, f64>,
        phi_hat0: ColRef<'_, f64>,
        gamma0: faer::MatRef<'_, f64>,
    ) -> Result<Vec<f64>, LoopError> {
        let l = self.layout;
        check_col("theta0", theta0, l.n)?;
        check_col("dtheta0", dtheta0, l.n)?;
        check_mat("gamma0", gamma0, phi_hat0.nrows(), phi_hat0.nrows())?;
        let mut y = vec![0.0; l.dim()];
        for i in 0..l.n {
            y[i] = theta0[i];
            y[l.n + i] = dtheta0[i];
        }
        self.controller
            .initial_state(theta0, dtheta0, phi_hat0, gamma0, &mut y[l.controller()])?;
        Ok(y)
    }
}

impl<P: Dynamics, D: Dynamics, T: TaskMap, S: SubTask, R: Trajectory> OdeSystem
    for ClosedLoop<P, D, T, S, R>
{
    type Error = LoopError;

    fn dim(&self) -> usize {
        self.layout.dim()
    }

    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), LoopError> {
        let l = self.layout;
        let theta = ColRef::from_slice(&y[l.theta()]);
        let dtheta = ColRef::from_slice(&y[l.dtheta()]);
        if let Some(joint) = (0..l.n).find(|&i| dtheta[i].abs() > self.speed_limit) {
            return Err(LoopError::SpeedLimit {
                joint,
                speed: dtheta[joint].abs(),
                limit: self.speed_limit,
            });
        }
        self.trajectory
            .evaluate(t, &mut self.x_d, &mut self.dx_d, &mut self.ddx_d);
        let reference = Reference {
            position: ColRef::from_slice(&self.x_d),
            velocity: ColRef::from_slice(&self.dx_d),
            acceleration: ColRef::from_slice(&self.ddx_d),
        };
        let (head, tail) = dy.split_at_mut(l.controller().start);
        let (dcontroller, dint) = tail.split_at_mut(l.controller);
        if self.hold.active {
            // Sampled data: the controller sees the held measurement, and its
            // filtered torque filters the held torque the plant receives.
            self.controller.step_with_applied_torque(
                self.hold.theta.as_ref(),
                self.hold.dtheta.as_ref(),
                reference,
                &y[l.controller()],
                dcontroller,
                self.hold.tau.as_ref(),
            )?;
        } else {
            self.controller
                .step(theta, dtheta, reference, &y[l.controller()], dcontroller)?;
        }

        // Plant, eq. (1) with the true φ: M θ̈ = τ − N.
        self.plant.inertia(
            &mut self.plant_ws,
            theta,
            self.phi.as_ref(),
            self.mass.as_mut(),
        )?;
        self.plant.nonlinear(
            &mut self.plant_ws,
            theta,
            dtheta,
            self.phi.as_ref(),
            self.bias.as_mut(),
        )?;
        let tau = if self.hold.active {
            self.hold.tau.as_ref()
        } else {
            self.controller.torque()
        };
        for i in 0..l.n {
            self.accel[i] = tau[i] - self.bias[i];
        }
        llt::factor::cholesky_in_place(
            self.mass.as_mut(),
            Default::default(),
            Par::Seq,
            MemStack::new(&mut self.llt_buf),
            Default::default(),
        )
        .map_err(|_| LoopError::PlantInertia)?;
        llt::solve::solve_in_place(
            self.mass.as_ref(),
            self.accel.as_mut().as_mat_mut(),
            Par::Seq,
            MemStack::new(&mut self.llt_buf),
        );
        for i in 0..l.n {
            head[i] = dtheta[i];
            head[l.n + i] = self.accel[i];
        }
        let z = &self.controller.diagnostics().z;
        dint[0] = (0..l.n).map(|i| z[i] * z[i]).sum();
        dint[1] = self.controller.diagnostics().projection_weight;
        Ok(())
    }
}
