//! The three forms of the least-squares gain describe one `Γ`: at the same
//! estimator state (the same `φ̂`, `P`, `τ_f` and `Γ(t0)`), the information
//! form (47), the covariance form (48) and the square-root form `Γ = SSᵀ`
//! give the same update (46) with and without the projection, rates related
//! by `Γ̇ = −Γ Ṙ Γ` and `Γ̇ = ṠSᵀ + SṠᵀ`, and the same `V₁` (C1); the
//! covariance form's definiteness check finds an indefinite `Γ` within its
//! stated period.
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::{Col, ColRef, Mat, MatRef};
use proptest::prelude::*;
use selfmotion_estimation::{
    COVARIANCE_CHECK_PERIOD, EstimationError, Estimator, GainForm, Update,
};
use selfmotion_model::{Dynamics, PaperArm};

/// The estimator for `update` and its state: the information form's
/// generic state with its gain part replaced by this form's state at the
/// same `Γ(t0)`, and `φ̂` moved to `phi_hat`.
fn state_in_form(
    update: Update,
    theta: &[f64],
    dtheta: &[f64],
    phi_hat: &Col<f64>,
    noise: &[f64],
) -> (Estimator, Vec<f64>) {
    let mut ws = PaperArm.workspace();
    let mut est = paper_estimator(1.0, update);
    let state = generic_state(&mut est, &mut ws, theta, dtheta, &phi_true(), noise);
    let mut state = state;
    for i in 0..9 {
        state[est.layout().parameters().start + i] = phi_hat[i];
    }
    (est, state)
}

fn gain_part(est: &Estimator, state: &[f64]) -> Mat<f64> {
    MatRef::from_column_major_slice(&state[est.layout().gain()], 9, 9).to_owned()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn the_three_forms_are_one_gain(
        (theta, dtheta, noise) in joint_state(),
        in_boundary_layer in any::<bool>(),
    ) {
        let mut set = paper_set();
        let phi_hat = if in_boundary_layer {
            // Inside the boundary layer (0 < h < ε), where the projection may act.
            rescale_to(&mut set, &(phi_true() * faer::Scale(0.9)), 0.4 * EPS)
        } else {
            phi_true() * faer::Scale(0.9)
        };
        let mut ws = PaperArm.workspace();
        let mut evaluated = Vec::new();
        for update in [Update::LeastSquares, Update::LeastSquaresCovariance, Update::LeastSquaresSquareRoot] {
            let (mut est, state) = state_in_form(update, &theta, &dtheta, &phi_hat, &noise);
            est.evaluate(&PaperArm, &mut ws, ColRef::from_slice(&theta), ColRef::from_slice(&dtheta), &state).unwrap();
            evaluated.push((est, state));
        }
        let [(info, info_state), (cov, cov_state), (sqrt, sqrt_state)] = &evaluated[..] else { unreachable!() };
        let r = gain_part(info, info_state);
        let gamma = gain_part(cov, cov_state);
        let s = gain_part(sqrt, sqrt_state);
        prop_assert_eq!(sqrt.settings().update.gain_form(), GainForm::SquareRoot);
        // The states: R Γ = I, S Sᵀ = Γ (S lower triangular at t0), Γ exactly symmetric.
        prop_assert!(rel((&r * &gamma).as_ref(), Mat::<f64>::identity(9, 9).as_ref()) < 1e-10);
        prop_assert!(rel((&s * s.transpose()).as_ref(), gamma.as_ref()) < 1e-14);
        for j in 0..9 {
            for i in 0..j { prop_assert_eq!(s[(i, j)], 0.0); }
            for i in 0..9 { prop_assert_eq!(gamma[(i, j)], gamma[(j, i)]); }
        }
        // The same update (46), projected alike.
        prop_assert_eq!(cov.projection_weight(), info.projection_weight());
        prop_assert_eq!(sqrt.projection_weight(), info.projection_weight());
        let scale = info.parameter_rate().norm_l2().max(1e-12);
        for other in [cov, sqrt] {
            let gap = (other.parameter_rate() - info.parameter_rate()).norm_l2() / scale;
            prop_assert!(gap < 1e-10, "phi_dot differs by {gap:e} (relative)");
        }
        // Γ̇ = −Γ Ṙ Γ (48 against 47) and ṠSᵀ + SṠᵀ = Γ̇; Γ̇ exactly symmetric.
        let r_dot = info.gain_rate().to_owned();
        let gamma_dot = cov.gain_rate().to_owned();
        let s_dot = sqrt.gain_rate().to_owned();
        let expected = -(&gamma * &r_dot * &gamma);
        let size = expected.norm_l2().max(1e-12);
        prop_assert!((&gamma_dot - &expected).norm_l2() < 1e-10 * size, "(48) against (47)");
        let from_root = &s_dot * s.transpose() + &s * s_dot.transpose();
        prop_assert!((&from_root - &gamma_dot).norm_l2() < 1e-10 * size, "square root against (48)");
        for j in 0..9 { for i in 0..9 { prop_assert_eq!(gamma_dot[(i, j)], gamma_dot[(j, i)]); } }
        // Frozen where the projection weight is 1 in every form at once.
        if info.projection_weight() == 1.0 {
            prop_assert_eq!(gamma_dot.norm_max(), 0.0);
            prop_assert_eq!(s_dot.norm_max(), 0.0);
        }
        // V₁ (C1) is the same number in every form.
        let phi = phi_true();
        let v_info = info.v1(info_state, phi.as_ref()).unwrap();
        for (other, state) in [(cov, cov_state), (sqrt, sqrt_state)] {
            let v = other.v1(state, phi.as_ref()).unwrap();
            prop_assert!((v - v_info).abs() < 1e-10 * v_info.max(1e-12), "V1 {v} against {v_info}");
        }
    }
}

/// The gradient law keeps its gain in information form.
#[test]
fn every_law_names_its_gain_form() {
    assert_eq!(Update::LeastSquares.gain_form(), GainForm::Information);
    assert_eq!(Update::Gradient.gain_form(), GainForm::Information);
    assert_eq!(
        Update::LeastSquaresCovariance.gain_form(),
        GainForm::Covariance
    );
    assert_eq!(
        Update::LeastSquaresSquareRoot.gain_form(),
        GainForm::SquareRoot
    );
}

/// A covariance `Γ` with a non-positive diagonal entry is refused at once;
/// one with a positive diagonal that is indefinite (`[[1, 2], [2, 1]]` in a
/// corner) is refused at the next periodic check: evaluation 1 (the first)
/// and evaluation 1 + COVARIANCE_CHECK_PERIOD factor `Γ`, those between do not.
#[test]
fn an_indefinite_covariance_is_refused_within_the_check_period() {
    let (theta, dtheta) = ([0.4, 1.2, -2.0], [0.3, -0.5, 0.9]);
    let noise: Vec<f64> = (0..97)
        .map(|k| ((k * 37 % 19) as f64 / 9.5) - 1.0)
        .collect();
    let phi_hat = phi_true() * faer::Scale(0.9);
    let (mut est, good) = state_in_form(
        Update::LeastSquaresCovariance,
        &theta,
        &dtheta,
        &phi_hat,
        &noise,
    );
    let gain = est.layout().gain();
    let mut ws = PaperArm.workspace();
    let mut evaluate = |est: &mut Estimator, state: &[f64]| {
        est.evaluate(
            &PaperArm,
            &mut ws,
            ColRef::from_slice(&theta),
            ColRef::from_slice(&dtheta),
            state,
        )
    };

    let mut negative = good.clone();
    negative[gain.start + 3 * 9 + 3] = -1e-3;
    assert!(matches!(
        evaluate(&mut est, &negative),
        Err(EstimationError::CovarianceNotPositiveDefinite { lambda_min }) if lambda_min < 0.0
    ));

    let mut indefinite = good.clone();
    for (i, j, value) in [(0, 0, 1.0), (1, 1, 1.0), (0, 1, 2.0), (1, 0, 2.0)] {
        indefinite[gain.start + j * 9 + i] = value;
    }
    let (mut est, _) = state_in_form(
        Update::LeastSquaresCovariance,
        &theta,
        &dtheta,
        &phi_hat,
        &noise,
    );
    // Evaluation 1 is checked, so it sees the good state.
    evaluate(&mut est, &good).unwrap();
    for k in 2..=COVARIANCE_CHECK_PERIOD {
        assert!(
            evaluate(&mut est, &indefinite).is_ok(),
            "evaluation {k} is not a checked one"
        );
    }
    let refused = evaluate(&mut est, &indefinite);
    assert!(
        matches!(
            refused,
            Err(EstimationError::CovarianceNotPositiveDefinite { lambda_min }) if lambda_min < 0.0
        ),
        "{refused:?}"
    );
    // V₁ refuses it too.
    assert!(matches!(
        est.v1(&indefinite, phi_true().as_ref()),
        Err(EstimationError::CovarianceNotPositiveDefinite { .. })
    ));
}

/// A singular `S` has no `V₁`; the square-root form says so.
#[test]
fn a_singular_square_root_has_no_lyapunov_function() {
    let (theta, dtheta) = ([0.4, 1.2, -2.0], [0.3, -0.5, 0.9]);
    let noise: Vec<f64> = (0..97)
        .map(|k| ((k * 29 % 17) as f64 / 8.5) - 1.0)
        .collect();
    let (est, mut state) = state_in_form(
        Update::LeastSquaresSquareRoot,
        &theta,
        &dtheta,
        &phi_true(),
        &noise,
    );
    let gain = est.layout().gain();
    state[gain.clone()].fill(0.0);
    state[gain.start] = 1.0;
    assert!(matches!(
        est.v1(&state, (phi_true() * faer::Scale(0.5)).as_ref()),
        Err(EstimationError::SquareRootSingular)
    ));
}
