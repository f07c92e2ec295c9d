//! # selfmotion-kinematics: task maps, pseudo-inverse, null-space projector
//!
//! The kinematics layer of `selfmotion`: for a redundant manipulator (`n`
//! joints, `m < n` task coordinates), `ẋ = J(θ) θ̇` (eq. 4), the right
//! pseudo-inverse `J⁺ = Jᵀ(JJᵀ)⁻¹` (eq. 5), its time derivative, the
//! null-space projector `I − J⁺J` and the auxiliary matrix `J_φ` (eq. 14) of
//! Tatlicioglu et al. (Robotica 2009).
#![allow(non_snake_case)]

mod error;
mod task_map;

pub use error::KinematicsError;
pub use task_map::TaskMap;
