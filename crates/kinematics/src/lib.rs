//! # selfmotion-kinematics: task maps, pseudo-inverse, null-space projector
//!
//! The kinematics layer of `selfmotion` (Tatlicioglu et al., Robotica 2009).
//! For a redundant manipulator with `n` joints and `m < n` task coordinates,
//!
//! ```text
//! ẋ = J(θ) θ̇,                      J ∈ R^{m×n}                  (4)
//! J⁺ = Jᵀ (JJᵀ)⁻¹,                 J⁺ ∈ R^{n×m}, J J⁺ = I_m     (5)
//! d/dt(J⁺J) = J_φ + J⁺ J̇ (I_n − J⁺J)                             (13)
//! J_φ = J̇⁺ J + J⁺ J̇ J⁺ J,          J_φ ∈ R^{n×n}                (14)
//! ```
//!
//! with `I_n − J⁺J` the projector onto the null space of `J` (self-motion).
//! [`TaskMap`] is the interface of a forward-kinematic map (`x`, `J`, `J̇` and
//! the second directional derivative of `J`); [`PlanarTaskMap`] implements it
//! for planar arms, [`ChainTaskMap`] for the tool position of spatial serial
//! chains (m = 3) and [`ChainPoseMap`] for their tool position and orientation
//! (m = 6, the orientation as a rotation vector relative to a reference,
//! singular at a rotation of π). [`Redundancy`] turns `(J, J̇)` into `J⁺`, `d/dt J⁺`,
//! `I − J⁺J`, `J_φ` and `d/dt(J⁺J)`, refusing a Jacobian whose smallest
//! singular value is below a bound `δ` (Remark 2). Evaluations write into
//! preallocated buffers and never allocate.
//!
//! ```
//! use faer::{Col, Mat};
//! use selfmotion_kinematics::{PlanarTask, PlanarTaskMap, Redundancy, TaskMap};
//!
//! // The arm of the paper's section 7: three links, tip position (m = 2).
//! let arm = PlanarTaskMap::new(&[0.40, 0.36, 0.32], PlanarTask::Position)?;
//! let mut ws = arm.workspace();
//! let theta = Col::from_fn(3, |i| [0.5, 0.5, 3.3][i]); // rad
//! let dtheta = Col::from_fn(3, |i| [0.1, -0.2, 0.3][i]); // rad/s
//! let mut J = Mat::zeros(2, 3);
//! let mut Jdot = Mat::zeros(2, 3);
//! arm.jacobian(&mut ws, theta.as_ref(), J.as_mut())?;
//! arm.jacobian_rate(&mut ws, theta.as_ref(), dtheta.as_ref(), Jdot.as_mut())?;
//!
//! let mut redundancy = Redundancy::new(3, 2)?;
//! redundancy.update(J.as_ref(), Jdot.as_ref(), 1e-3)?; // δ = 1e-3
//!
//! // J J⁺ = I_m (eq. 6) and J (I − J⁺J) = 0_{m×n} (eq. 11).
//! let JJp = &J * redundancy.pseudo_inverse();
//! assert!((JJp - Mat::<f64>::identity(2, 2)).norm_max() < 1e-12);
//! assert!((&J * redundancy.null_space_projector()).norm_max() < 1e-12);
//! # Ok::<(), selfmotion_kinematics::KinematicsError>(())
//! ```
#![allow(non_snake_case)]

mod chain;
mod chain_geometry;
mod chain_pose;
mod error;
mod planar;
mod redundancy;
mod task_map;

pub use chain::{ChainTaskMap, ChainWorkspace};
pub use chain_pose::{ChainPoseMap, ChainPoseWorkspace};
pub use error::KinematicsError;
pub use planar::{PlanarTask, PlanarTaskMap, PlanarWorkspace};
pub use redundancy::Redundancy;
pub use task_map::TaskMap;

/// faer, whose matrix views every task map and [`Redundancy`] takes and
/// writes: a downstream crate uses it from here without a direct dependency.
pub use faer;
/// nalgebra, whose [`nalgebra::UnitQuaternion`] is a [`ChainPoseMap`]'s
/// reference orientation.
pub use nalgebra;
