//! # selfmotion-estimation: filtered least squares with projection
//!
//! The estimation layer of `selfmotion` (Tatlicioglu, Braganza, Burg and
//! Dawson, Robotica 2009). For a model `M(θ)θ̈ + N(θ,θ̇) = Y(θ,θ̇,θ̈)φ` (eq. 3)
//! it estimates `φ ∈ Rᵖ` from measured `θ`, `θ̇` and the applied torque `τ`,
//! without `θ̈`:
//!
//! ```text
//! Ẏ_f = −αY_f + αY,   Y_f(t0) = 0             (31)  filtered regressor (ERRATA E2 form)
//! τ̇_f = −ατ_f + ατ,   τ_f(t0) = 0             (32)  filtered torque
//! z   = M̂⁻¹(τ_f − Y_f φ̂) = M̂⁻¹Y_f φ̃           (33), (34)  prediction error, M̂ = M(θ;φ̂)
//! φ̂̇   = Γ Y_fᵀ M̂⁻ᵀ z                           (46)  least-squares update
//! d/dt Γ⁻¹ = Y_fᵀ M̂⁻ᵀ M̂⁻¹ Y_f                  (47)  (⇔ Γ̇ = −Γ Y_fᵀM̂⁻ᵀM̂⁻¹Y_f Γ, (48))
//! ```
//!
//! so that `τ_f = Y_f φ` (A3) and `V₁ = ½φ̃ᵀΓ⁻¹φ̃` (C1) obeys
//! `V₁(t0) − V₁(t) = ½∫zᵀz` (C3). Departures from the printed paper, each
//! documented where it happens:
//! - the regressor filter is the α-consistent form of ERRATA E2
//!   ([`Estimator`]), not Appendix B's;
//! - by default the state holds the information matrix `R = Γ⁻¹`
//!   integrated with (47), not `Γ` with (48); the covariance form (48) and a
//!   square-root form `Γ = SSᵀ` are choices beside it ([`Update`]);
//! - the update is projected onto an admissible set built from the model's
//!   inertia certificate, which keeps `M̂` positive definite (Remark 4,
//!   ERRATA E3, E6; [`AdmissibleSet`]); the paper's `φ̂(t0) = 0` is outside it
//!   and rejected ([`AdmissibleSet`]).
//!
//! [`Estimator`] assembles it all on one flat state `[φ̂, R, P, τ_f]` (`Γ` or `S` in place of `R` in the other forms)
//! ([`StateLayout`]) for an integrator; it allocates only at construction.
//! It factors `R` whenever `R` has changed, and reuses the factor while `R`
//! keeps its bits (`Ṙ = 0`: the gradient law, or φ̂ on the admissible set's
//! boundary), with the same results to the bit.
//!
//! Every public item has one path, the crate root; the modules are private.
//!
//! ```
//! use faer::{Col, ColRef, Mat};
//! use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings};
//! use selfmotion_model::{Dynamics, PaperArm};
//!
//! let arm = PaperArm;
//! let phi = PaperArm::parameters_from_links(&PaperArm::links());
//! // μ = ε = 0.001: the true φ and ½φ both lie in S.
//! let set = AdmissibleSet::new(arm.inertia_certificate(), 1e-3, 1e-3)?;
//! let mut est = Estimator::new(3, 9, EstimatorSettings::default(), set)?;
//! let mut ws = arm.workspace();
//!
//! let theta = Col::from_fn(3, |i| [0.5, 0.5, 3.3][i]);
//! let dtheta = Col::from_fn(3, |i| [0.1, -0.2, 0.3][i]);
//! let phi_hat0 = &phi * faer::Scale(0.5);
//! let mut state = vec![0.0; est.layout().dim()];
//! est.initial_state(&arm, &mut ws, theta.as_ref(), dtheta.as_ref(), phi_hat0.as_ref(),
//!                   Mat::<f64>::identity(9, 9).as_ref(), &mut state)?;
//!
//! // One right-hand-side evaluation: z, φ̂̇, M̂ for the control law, then the derivative.
//! est.evaluate(&arm, &mut ws, theta.as_ref(), dtheta.as_ref(), &state)?;
//! assert_eq!(est.prediction_error().norm_max(), 0.0); // Y_f(t0) = 0, τ_f(t0) = 0
//! assert!(est.constraint() >= 0.0);                    // φ̂ ∈ S, so M̂ ⪰ scale·μ·I
//! let tau = Col::from_fn(3, |i| [1.0, 0.5, 0.2][i]);
//! let mut dstate = vec![0.0; state.len()];
//! est.write_derivative(tau.as_ref(), &state, &mut dstate)?;
//! let tf = est.layout().filtered_torque();
//! assert_eq!(&dstate[tf], &[1.0, 0.5, 0.2]); // τ̇_f = α(τ − τ_f), α = 1
//! # Ok::<(), selfmotion_estimation::EstimationError>(())
//! ```
#![allow(non_snake_case)]

mod error;
mod estimator;
mod filtered_regressor;
mod filtered_torque;
mod gain;
mod least_squares;
mod prediction_error;
mod projection;
mod spd_factor;
mod symmetric_eigen;

pub use error::EstimationError;
pub use estimator::{Estimator, EstimatorSettings, StateLayout};
pub use least_squares::{COVARIANCE_CHECK_PERIOD, GainForm, Update};
pub use projection::AdmissibleSet;

/// faer, whose matrix views the estimator takes and writes: a downstream
/// crate uses it from here without a direct dependency.
pub use faer;
