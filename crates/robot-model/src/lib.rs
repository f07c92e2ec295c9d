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
//!
//! Models:
//! - [`PaperArm`]: the paper's 3-link arm, eq. (68) as printed with ERRATA E1
//!   corrected, 9 parameters in the paper's order;
//! - [`PlanarArm`]: any planar arm of `n ≥ 2` revolute joints from physical
//!   [`PlanarLink`]s, horizontal or vertical, in closed form with minimal
//!   parameters;
//! - [`ChainDynamics`]: any spatial [`chain::SerialChain`] of revolute and
//!   prismatic joints, 10 standard inertial parameters per body plus joint
//!   friction, by Newton–Euler recursions (regressor and inverse dynamics).
//!
//! Each gives an [`InertiaCertificate`] (a chain if all its joints are
//! revolute): a linear matrix inequality in `φ` that keeps `M(θ;φ)` positive
//! definite for every `θ` (the paper's Remark 4).
//!
//! The shared numerics (argument checks, small dense kernels, symmetric
//! eigen-solvers) are in the floor crate `selfmotion-linalg`, whose
//! [`LinalgError`](selfmotion_linalg::LinalgError) converts into
//! [`ModelError`] variant for variant. [`JointKey`] is the key of the
//! workspaces' per-`θ` caches.
//!
//! One path per public item: the crate root, except the description of a
//! spatial serial chain ([`chain::SerialChain`], its joints and bodies,
//! Denavit–Hartenberg links, URDF import), which is the concept of the public
//! module [`chain`]; the chain's dynamics, [`ChainDynamics`], is at the root
//! beside the other models.
//!
//! # Example
//! Build the paper's arm, evaluate `M` and the regressor, and check eq. (3),
//! `Y(θ,θ̇,θ̈) φ = M(θ) θ̈ + N(θ,θ̇)`:
//!
//! ```
//! use faer::{Col, Mat};
//! use selfmotion_model::{Dynamics, PaperArm};
//!
//! let arm = PaperArm;
//! let mut ws = arm.workspace();
//! let (n, p) = (arm.dof(), arm.num_parameters());
//! let phi = PaperArm::printed_parameters();
//! let theta = Col::from_fn(n, |i| [0.5, 0.5, 3.3][i]);
//! let dtheta = Col::from_fn(n, |i| [0.1, -0.2, 0.3][i]);
//! let ddtheta = Col::from_fn(n, |i| [1.0, 0.5, -2.0][i]);
//!
//! let mut m = Mat::<f64>::zeros(n, n);
//! let mut nl = Col::<f64>::zeros(n);
//! arm.inertia(&mut ws, theta.as_ref(), phi.as_ref(), m.as_mut())?;
//! arm.nonlinear(&mut ws, theta.as_ref(), dtheta.as_ref(), phi.as_ref(), nl.as_mut())?;
//!
//! // Y = Y_M(θ, θ̈) + Y_N(θ, θ̇)
//! let mut y_m = Mat::<f64>::zeros(n, p);
//! let mut y_n = Mat::<f64>::zeros(n, p);
//! arm.inertia_regressor(&mut ws, theta.as_ref(), ddtheta.as_ref(), y_m.as_mut())?;
//! arm.nonlinear_regressor(&mut ws, theta.as_ref(), dtheta.as_ref(), y_n.as_mut())?;
//!
//! let lhs = (&y_m + &y_n) * &phi;
//! let rhs = &m * &ddtheta + &nl;
//! for i in 0..n {
//!     assert!((lhs[i] - rhs[i]).abs() < 1e-12);
//! }
//! # Ok::<(), selfmotion_model::ModelError>(())
//! ```
#![allow(non_snake_case)]

mod absolute_angles;
mod certificate;
pub mod chain;
mod dynamics;
mod error;
mod joint_key;
mod paper_arm;
mod planar_arm;

pub use certificate::InertiaCertificate;
pub use chain::dynamics::{ChainDynamics, ChainWorkspace, Friction};
pub use dynamics::Dynamics;
pub use error::ModelError;
pub use joint_key::JointKey;
pub use paper_arm::{PaperArm, PaperArmWorkspace};
pub use planar_arm::{PlanarArm, PlanarArmWorkspace, PlanarLink, Plane};

/// faer, whose matrix views ([`faer::MatRef`], [`faer::ColRef`], …) every
/// evaluation takes and writes: a downstream crate uses it from here, at the
/// version this crate was built with, without a direct dependency.
pub use faer;
/// nalgebra, whose fixed-size geometry ([`nalgebra::Vector3`],
/// [`nalgebra::Matrix3`], [`nalgebra::Isometry3`]) describes a
/// [`chain::SerialChain`]'s joints and bodies.
pub use nalgebra;
