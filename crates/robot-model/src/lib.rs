//! # selfmotion-model: dynamics linear in the parameters
//!
//! The robot-model layer of `selfmotion`. A serial manipulator with `n` joints obeys
//!
//! ```text
//! M(θ) θ̈ + N(θ, θ̇) = τ                                   (1)
//! M(θ) θ̈ + N(θ, θ̇) = Y(θ, θ̇, θ̈) φ,   φ ∈ Rᵖ               (3)
//! ```
//!
//! (Tatlicioglu, Braganza, Burg and Dawson, Robotica 2009). Every model here
//! implements [`Dynamics`]: three regressors `Y_M(θ, v)`, `Y_N(θ, θ̇)`,
//! `Y_Ṁ(θ, θ̇, v)` and, for any `φ`, `M(θ;φ)`, `N(θ,θ̇;φ)` and `Ṁ(θ,θ̇;φ)`.
//! Evaluations write into caller-owned outputs through a preallocated
//! workspace and never allocate.
#![allow(non_snake_case)]

mod certificate;
pub mod check;
mod dynamics;
mod error;

pub use certificate::InertiaCertificate;
pub use dynamics::Dynamics;
pub use error::ModelError;
