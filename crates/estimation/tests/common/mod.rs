//! Fixtures shared by the estimation tests: the paper's arm, its admissible
//! set and generic estimator states.
#![allow(dead_code, non_snake_case)]

use faer::{Col, ColRef, Mat, MatRef, Side};
use proptest::prelude::*;
use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings, Update};
use selfmotion_model::{Dynamics, PaperArm};

/// Margin `μ` and boundary layer `ε` used on the paper arm (kg·m²).
pub const MU: f64 = 1e-3;
/// Boundary-layer width.
pub const EPS: f64 = 1e-3;

/// The paper arm's true parameters (ERRATA E1 physical links).
pub fn phi_true() -> Col<f64> {
    PaperArm::parameters_from_links(&PaperArm::links())
}

/// The paper arm's admissible set with `μ = ε = 1e-3`.
pub fn paper_set() -> AdmissibleSet {
    AdmissibleSet::new(PaperArm.inertia_certificate(), MU, EPS).unwrap()
}

/// An estimator for the paper arm.
pub fn paper_estimator(alpha: f64, update: Update) -> Estimator {
    Estimator::new(3, 9, EstimatorSettings { alpha, update }, paper_set()).unwrap()
}

/// `K₀(φ) = Σᵢ φᵢ A_i` of the paper arm's certificate, built from its blocks.
pub fn k0(phi: ColRef<'_, f64>) -> Mat<f64> {
    let cert = PaperArm.inertia_certificate();
    let mut k = Mat::zeros(3, 3);
    for (i, a) in cert.blocks[0].iter().enumerate() {
        k += a * faer::Scale(phi[i]);
    }
    k
}

/// Smallest eigenvalue of a symmetric matrix (faer's dense solver).
pub fn lambda_min(m: MatRef<'_, f64>) -> f64 {
    m.self_adjoint_eigenvalues(Side::Lower).unwrap()[0]
}

/// `φ` rescaled so that `h(φ) = target` exactly (`h + μ` is positively
/// homogeneous of degree 1); `φ` must have `λ_min(K₀(φ)) > 0`.
pub fn rescale_to(set: &mut AdmissibleSet, phi: &Col<f64>, target: f64) -> Col<f64> {
    let h = set.evaluate(phi.as_ref()).unwrap();
    assert!(h + set.margin() > 0.0, "rescale_to needs K₀(φ) ≻ 0");
    let s = (target + set.margin()) / (h + set.margin());
    phi * faer::Scale(s)
}

/// A generic estimator state at `(θ, θ̇)`: the initial state with `φ̂`, an SPD
/// `Γ0 = I + BBᵀ`, then `P` and `τ_f` perturbed by `noise` (values in [-1, 1]).
pub fn generic_state(
    est: &mut Estimator,
    ws: &mut <PaperArm as Dynamics>::Workspace,
    theta: &[f64],
    dtheta: &[f64],
    phi_hat: &Col<f64>,
    noise: &[f64],
) -> Vec<f64> {
    let p = 9;
    let b = Mat::from_fn(p, p, |i, j| 0.3 * noise[(i * p + j) % noise.len()]);
    let gamma0 = Mat::<f64>::identity(p, p) + &b * b.transpose();
    let mut state = vec![0.0; est.layout().dim()];
    est.initial_state(
        &PaperArm,
        ws,
        ColRef::from_slice(theta),
        ColRef::from_slice(dtheta),
        phi_hat.as_ref(),
        gamma0.as_ref(),
        &mut state,
    )
    .unwrap();
    let layout = est.layout();
    for (k, i) in layout.filter().chain(layout.filtered_torque()).enumerate() {
        state[i] += 5.0 * noise[k % noise.len()];
    }
    state
}

/// Joint angles (rad), rates (rad/s) and a noise vector.
pub fn joint_state() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (
        prop::collection::vec(-3.2..3.2f64, 3),
        prop::collection::vec(-2.0..2.0f64, 3),
        prop::collection::vec(-1.0..1.0f64, 97),
    )
}

/// Relative distance `‖a − b‖ / max(1, ‖b‖)` (Frobenius).
pub fn rel(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
    (a - b).norm_l2() / b.norm_l2().max(1.0)
}

/// `φ_true ⊙ (1 + shape)`, with the perturbation of the inertia parameters halved
/// until `K₀` is positive definite, where `h` is defined (the friction
/// parameters do not enter it).
pub fn perturbed(set: &mut AdmissibleSet, shape: &[f64]) -> Col<f64> {
    let phi = phi_true();
    let mut t = 1.0;
    loop {
        let candidate = Col::from_fn(9, |i| phi[i] * (1.0 + t * shape[i]));
        if set
            .evaluate(candidate.as_ref())
            .is_ok_and(|h| h + set.margin() > 0.0)
        {
            return candidate;
        }
        t *= 0.5;
    }
}
