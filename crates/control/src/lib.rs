//! # selfmotion-control: adaptive task-space control with null-space sub-tasks
//!
//! The control layer of `selfmotion`: the controller of Tatlicioglu,
//! Braganza, Burg and Dawson, "Adaptive control of redundant robot
//! manipulators with sub-task objectives" (Robotica 2009), for any model
//! linear in its parameters ([`selfmotion_model::Dynamics`]), any task map
//! ([`selfmotion_kinematics::TaskMap`], `m < n`) and any sub-task ([`SubTask`]).
//! With `e = x_d − x`, `J⁺ = Jᵀ(JJᵀ)⁻¹`, `M̂ = M(θ; φ̂)`, `N̂ = N(θ, θ̇; φ̂)`, the
//! prediction error `z = M̂⁻¹(τ_f − Y_f φ̂)` (33) and `k_v = σ1 + σ2`,
//! `k_p = σ1 σ2` (38), one step computes
//!
//! ```text
//! τ     = M̂ (J⁺ u1 + φ_N) + N̂ + u2                                   (26)
//! u1    = ẍ_d + k_v ė + k_p e − J̇ θ̇ + u_aux                           (27)
//! u2    = (1/α) Y_f φ̂̇ + (1/α) (d/dt M̂) z                              (35)
//! u_aux = (1 − σ2/α) J z − (1/α) J̇ z                                  (43)
//! φ_N   = (I − J⁺J)(ġ + k_n p + z) − J_φ (g − θ̇ − z/α)                (54, ERRATA E4)
//! g     = −k_s J_sᵀ y_a,  y_a = exp(−k_y β(θ)),  J_s = ∂y_a/∂θ         (60), (56), (58)
//! ```
//!
//! with `ė_N = (I − J⁺J)(g − θ̇)` (49), `p = ė_N − (1/α)(I − J⁺J) z` (52) and
//! `(d/dt M̂) z = M(θ; φ̂̇) z + Ṁ(θ, θ̇; φ̂) z`. The estimate `φ̂` follows the
//! least-squares law (46)–(47) with the filtered regressor of ERRATA E2 and a
//! projection onto an admissible set that keeps `M̂` positive definite
//! (Remark 4, ERRATA E3, E6), all from `selfmotion-estimation`.
//!
//! Departures from the printed paper: the sign of the `J_φ` term in (54) is
//! `−` (ERRATA E4: only then does (53) give (55)); the gain in (29) is `k_p`,
//! not `k_n` (E5). Under the law, `y = r − (1/α) J z` decays as `e^{−σ2 t}`
//! (44)–(45) and `‖p‖` as `e^{−k_n t}` (55).
//!
//! ## Modules
//! - [`task_space`]: errors (17), (37), (41) and inputs (27), (35), (43);
//! - [`null_space`]: `ė_N` (49), `p` (52), `φ_N` (54, E4);
//! - [`Gains`]: validated gains α, σ1, σ2, k_n, k_y, k_s and the bound δ of Remark 2;
//! - [`SubTask`], [`SubTaskSignals`]: the sub-task interface and the signals
//!   (56)–(60) with `ġ`; [`JointLimits`] (66), [`Manipulability`]
//!   (`det(JJᵀ)`) and [`UserSubTask`] (any β, derivatives by automatic
//!   differentiation);
//! - [`Controller`]: the assembled step with its [`Diagnostics`];
//! - [`SampledController`]: the controller as a robot's control loop calls
//!   it, once per sampling period, its states advanced by the
//!   [`discrete_update`] (below);
//! - [`ControlError`]: every way the layer can refuse its input.
//!
//! ## Re-exports
//! The estimation types that the controller's API takes or returns are
//! re-exported here on purpose, so that building and reading a controller
//! needs this crate only: [`AdmissibleSet`] (taken by [`Controller::new`]),
//! [`Update`] (in [`EstimatorChoice`]), [`StateLayout`] ([`Controller::layout`]),
//! [`Estimator`] ([`Controller::estimator`]) and [`EstimationError`] (in
//! [`ControlError::Estimation`]). They are the items of
//! `selfmotion-estimation`, not copies.
//!
//! So are the math crates the API exposes, [`faer`] (every matrix view),
//! [`nalgebra`] and [`num_dual`] (an [`Objective`]'s β), so that a user
//! sub-task needs no direct dependency at a matching version.
//!
//! ## Example
//! The paper's controller (section 7): its arm with ERRATA E1, the tip
//! position (m = 2), joint-limit avoidance, one step from `φ̂(t0) = ½φ`:
//!
//! ```
//! use faer::{Col, Mat};
//! use selfmotion_control::{
//!     AdmissibleSet, Controller, EstimatorChoice, Gains, JointLimits, Reference,
//! };
//! use selfmotion_kinematics::{PlanarTask, PlanarTaskMap};
//! use selfmotion_model::PaperArm;
//!
//! let task = PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position)?;
//! let limits = JointLimits::new(&[0.5, 0.5, 0.1], &[2.0, 2.0, 6.0])?;
//! let set = AdmissibleSet::new(PaperArm.inertia_certificate(), 1e-3, 1e-3)?;
//! let mut controller = Controller::new(
//!     PaperArm,
//!     task,
//!     limits,
//!     Gains::paper(),
//!     set,
//!     EstimatorChoice::default(),
//! )?;
//!
//! // State at t0: φ̂ = ½φ, Γ = I₉ (ERRATA E3: φ̂ = 0 is outside the set).
//! let phi = PaperArm::parameters_from_links(&PaperArm::links());
//! let phi_hat0 = Col::from_fn(9, |i| 0.5 * phi[i]);
//! let theta = Col::from_fn(3, |i| [0.6, 0.6, 3.3][i]); // rad
//! let dtheta = Col::from_fn(3, |i| [0.1, 0.0, -0.1][i]); // rad/s
//! let mut state = vec![0.0; controller.layout().dim()];
//! controller.initial_state(
//!     theta.as_ref(),
//!     dtheta.as_ref(),
//!     phi_hat0.as_ref(),
//!     Mat::identity(9, 9).as_ref(),
//!     &mut state,
//! )?;
//!
//! // One step: x_d, ẋ_d, ẍ_d (m, m/s, m/s²).
//! let x_d = Col::from_fn(2, |i| [0.3, 0.5][i]);
//! let dx_d = Col::from_fn(2, |i| [0.0, 0.05][i]);
//! let ddx_d = Col::<f64>::zeros(2);
//! let reference = Reference {
//!     position: x_d.as_ref(),
//!     velocity: dx_d.as_ref(),
//!     acceleration: ddx_d.as_ref(),
//! };
//! let mut dstate = vec![0.0; state.len()];
//! controller.step(theta.as_ref(), dtheta.as_ref(), reference, &state, &mut dstate)?;
//!
//! let tau = controller.torque(); // N·m, eq. (26)
//! let d = controller.diagnostics();
//! assert!((0..3).all(|i| tau[i].is_finite()));
//! // e = x_d − x (17); the projection rests inside the set.
//! assert!((d.e[0] - (x_d[0] - d.x[0])).abs() < 1e-15);
//! assert_eq!(d.projection_weight, 0.0);
//! assert!(d.mhat_min_eig > 0.0 && d.sigma_min >= Gains::paper().delta());
//! // dstate holds φ̂̇, Γ⁻¹̇, Ṗ and τ̇_f for an integrator.
//! assert!(dstate.iter().all(|v| v.is_finite()));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! ## On a real robot
//! A control loop (a real-time thread, a ROS 2 node's timer) calls
//! [`SampledController::step`] once per period with the measured `θ`, `θ̇`,
//! the time and the reference at that time, and sends the torque to the
//! drives until the next call. The controller's own states (`φ̂`, `R = Γ⁻¹`,
//! the filters) live inside and are advanced over each period by a discrete
//! update with a fixed amount of work; nothing is allocated after
//! construction. A failed call keeps the last good torque and returns the
//! error. Here 1 kHz on the paper's arm, with drives that report the torque
//! they applied:
//!
//! ```
//! use faer::{Col, ColRef, Mat};
//! use selfmotion_control::{
//!     Controller, EstimatorChoice, Gains, JointLimits, Measurement, Reference, SampledController,
//! };
//! use selfmotion_estimation::AdmissibleSet;
//! use selfmotion_kinematics::{PlanarTask, PlanarTaskMap};
//! use selfmotion_model::PaperArm;
//!
//! let task = PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position)?;
//! let limits = JointLimits::new(&[0.5, 0.5, 0.1], &[2.0, 2.0, 6.0])?;
//! let set = AdmissibleSet::new(PaperArm.inertia_certificate(), 1e-3, 1e-3)?;
//! let controller = Controller::new(
//!     PaperArm, task, limits, Gains::paper(), set, EstimatorChoice::default(),
//! )?
//! .with_torque_limits(&[5.0, 5.0, 5.0])?; // N·m
//! let phi = PaperArm::parameters_from_links(&PaperArm::links());
//! let phi_hat0 = Col::from_fn(9, |i| 0.5 * phi[i]);
//! let theta0 = [0.6, 0.6, 3.3];
//! let mut robot = SampledController::new(
//!     controller,
//!     ColRef::from_slice(&theta0),
//!     ColRef::from_slice(&[0.0; 3]),
//!     phi_hat0.as_ref(),
//!     Mat::identity(9, 9).as_ref(),
//! )?;
//!
//! let period = 1e-3; // s
//! let (theta, dtheta, mut applied) = (theta0, [0.0; 3], [0.0; 3]);
//! for k in 0..5 {
//!     let t = k as f64 * period;
//!     // Read the encoders and the drives (here: a robot that does not move).
//!     let measurement = Measurement {
//!         t,
//!         theta: ColRef::from_slice(&theta),
//!         dtheta: ColRef::from_slice(&dtheta),
//!         applied_torque: Some(ColRef::from_slice(&applied)),
//!     };
//!     // The reference at t (from a trajectory generator or a topic).
//!     let (x_d, dx_d, ddx_d) = ([0.3, 0.5], [0.0, 0.05], [0.0, 0.0]);
//!     let reference = Reference {
//!         position: ColRef::from_slice(&x_d),
//!         velocity: ColRef::from_slice(&dx_d),
//!         acceleration: ColRef::from_slice(&ddx_d),
//!     };
//!     match robot.step(measurement, reference) {
//!         Ok(tau) => {
//!             // Send τ to the drives; they report what they applied.
//!             for i in 0..3 {
//!                 applied[i] = tau[i];
//!             }
//!         }
//!         // The last good torque stays available: hold it, or stop safely.
//!         Err(error) => eprintln!("control error at t = {t} s: {error}"),
//!     }
//!     assert!((0..3).all(|i| robot.torque()[i].abs() <= 5.0));
//! }
//! assert_eq!(robot.last_sample_time(), Some(4.0 * period));
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod controller;
pub mod discrete_update;
mod error;
mod finite_signal;
mod gains;
mod joint_limits;
mod manipulability;
pub mod null_space;
mod sampled;
mod sub_task;
pub mod task_space;
mod user_defined;

pub use controller::{Controller, Diagnostics, EstimatorChoice, Reference};
pub use error::ControlError;
pub use gains::{Gains, GainsBuilder};
pub use joint_limits::{JointLimits, JointLimitsWorkspace};
pub use manipulability::{Manipulability, ManipulabilityWorkspace};
pub use sampled::{Measurement, SampledController, SampledError};
pub use sub_task::{SubTask, SubTaskEval, SubTaskSignals, check_sub_task_gains};
pub use user_defined::{Objective, UserSubTask};

// Deliberate re-exports: the estimation types of the controller's API (crate docs).
pub use selfmotion_estimation::{AdmissibleSet, EstimationError, Estimator, StateLayout, Update};

/// faer, whose matrix views ([`faer::ColRef`], [`faer::MatRef`], …) every
/// controller step takes and writes: a downstream crate uses it from here, at
/// the version this crate was built with, without a direct dependency.
pub use faer;
/// nalgebra, whose [`nalgebra::SVector`] carries `θ` into an [`Objective`].
pub use nalgebra;
/// num-dual, whose [`num_dual::DualNum`] an [`Objective`]'s β is written
/// for (the automatic differentiation of [`UserSubTask`]).
pub use num_dual;
