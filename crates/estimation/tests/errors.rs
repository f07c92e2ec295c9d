//! Misuse and failure cases return `EstimationError`, never panic.
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::{Col, ColRef, Mat};
use selfmotion_estimation::{AdmissibleSet, EstimationError, Estimator, EstimatorSettings, Update};
use selfmotion_model::{Dynamics, InertiaCertificate, ModelError, PaperArm, PlanarArm, Plane};

fn init(
    est: &mut Estimator,
    phi_hat: &Col<f64>,
    gamma0: &Mat<f64>,
) -> Result<Vec<f64>, EstimationError> {
    let mut ws = PaperArm.workspace();
    let mut state = vec![0.0; est.layout().dim()];
    let q = [0.5, 0.5, 3.3];
    est.initial_state(
        &PaperArm,
        &mut ws,
        ColRef::from_slice(&q),
        ColRef::from_slice(&q),
        phi_hat.as_ref(),
        gamma0.as_ref(),
        &mut state,
    )?;
    Ok(state)
}

#[test]
fn settings_are_validated() {
    for alpha in [0.0, -1.0, f64::NAN] {
        let err = Estimator::new(
            3,
            9,
            EstimatorSettings {
                alpha,
                update: Update::LeastSquares,
            },
            paper_set(),
        )
        .unwrap_err();
        assert!(
            matches!(err, EstimationError::InvalidSetting { what: "alpha", .. }),
            "{err}"
        );
    }
    for (mu, eps, what) in [
        (0.0, 1e-3, "margin"),
        (1e-3, -1.0, "boundary_layer"),
        (f64::INFINITY, 1e-3, "margin"),
    ] {
        let err = AdmissibleSet::new(PaperArm.inertia_certificate(), mu, eps).unwrap_err();
        assert!(
            matches!(err, EstimationError::InvalidSetting { what: w, .. } if w == what),
            "{err}"
        );
    }
    let err = Estimator::new(3, 8, EstimatorSettings::default(), paper_set()).unwrap_err();
    assert!(matches!(err, EstimationError::InvalidCertificate { .. }));
    let err = AdmissibleSet::new(
        InertiaCertificate {
            blocks: vec![],
            scale: 1.0,
        },
        1e-3,
        1e-3,
    )
    .unwrap_err();
    assert!(matches!(
        err,
        EstimationError::InvalidCertificate {
            why: "no block",
            ..
        }
    ));
    let mut cert = PaperArm.inertia_certificate();
    cert.blocks[0][3][(0, 1)] += 0.5;
    assert!(matches!(
        AdmissibleSet::new(cert, 1e-3, 1e-3),
        Err(EstimationError::InvalidCertificate {
            why: "non-symmetric coefficient",
            ..
        })
    ));
}

#[test]
fn initial_state_rejects_bad_gain_and_estimates_outside_s() {
    let mut est = paper_estimator(1.0, Update::LeastSquares);
    let id = Mat::<f64>::identity(9, 9);
    let mut indefinite = id.clone();
    indefinite[(4, 4)] = -2.0;
    assert!(
        matches!(init(&mut est, &phi_true(), &indefinite), Err(EstimationError::GainNotPositiveDefinite { lambda_min }) if (lambda_min + 2.0).abs() < 1e-12)
    );
    let mut skew = id.clone();
    skew[(2, 5)] = 0.1;
    assert!(matches!(
        init(&mut est, &phi_true(), &skew),
        Err(EstimationError::GainNotSymmetric { row: 5, col: 2, .. })
    ));
    // φ̂(t0) = 0 (the paper's choice, ERRATA E3) lies outside S, where the
    // certificate block K₀(0) = 0 is not even definite: an error, not a clamp.
    let zero = Col::<f64>::zeros(9);
    assert!(matches!(
        init(&mut est, &zero, &id),
        Err(EstimationError::BlockNotPositiveDefinite { block: 0, pivot: 0 })
    ));
    // 0.1 φ has K₀ ≻ 0 but h(0.1 φ) = 0.1 (h(φ) + μ) − μ < 0.
    let mut set = paper_set();
    let h_true = set.evaluate(phi_true().as_ref()).unwrap();
    let tenth = &phi_true() * faer::Scale(0.1);
    assert!(
        matches!(init(&mut est, &tenth, &id), Err(EstimationError::OutsideAdmissibleSet { h }) if (h - (0.1 * (h_true + MU) - MU)).abs() < 1e-15)
    );
    let mut nan = phi_true();
    nan[1] = f64::NAN;
    assert!(matches!(
        init(&mut est, &nan, &id),
        Err(EstimationError::Model(ModelError::NonFinite { .. }))
    ));
    let short = Col::<f64>::zeros(8);
    assert!(matches!(
        init(&mut est, &short, &id),
        Err(EstimationError::Model(ModelError::Dimension { .. }))
    ));
}

#[test]
fn evaluation_errors() {
    let mut est = paper_estimator(1.0, Update::LeastSquares);
    let id = Mat::<f64>::identity(9, 9);
    let mut state = init(&mut est, &phi_true(), &id).unwrap();
    let mut ws = PaperArm.workspace();
    let q = ColRef::from_slice(&[0.5, 0.5, 3.3]);
    let tau = Col::<f64>::zeros(3);
    let mut dstate = vec![0.0; state.len()];
    // Before any evaluation.
    assert_eq!(
        est.write_derivative(tau.as_ref(), &state, &mut dstate),
        Err(EstimationError::NotEvaluated)
    );
    // φ̂ = 0 makes M̂ = 0 (ERRATA E3): no factor, λ_min named.
    let saved = state.clone();
    state[..9].fill(0.0);
    let err = est.evaluate(&PaperArm, &mut ws, q, q, &state).unwrap_err();
    assert!(
        matches!(err, EstimationError::InertiaNotPositiveDefinite { pivot: 0, lambda_min } if lambda_min.abs() < 1e-15),
        "{err}"
    );
    assert_eq!(
        est.write_derivative(tau.as_ref(), &state, &mut dstate),
        Err(EstimationError::NotEvaluated)
    );
    // A corrupted information matrix.
    state.copy_from_slice(&saved);
    let r0 = est.layout().gain().start;
    state[r0] = -1.0;
    assert!(matches!(
        est.evaluate(&PaperArm, &mut ws, q, q, &state),
        Err(EstimationError::InformationNotPositiveDefinite { .. })
    ));
    state.copy_from_slice(&saved);
    state[5] = f64::INFINITY;
    assert!(matches!(
        est.evaluate(&PaperArm, &mut ws, q, q, &state),
        Err(EstimationError::Model(ModelError::NonFinite {
            index: 5,
            ..
        }))
    ));
    assert!(matches!(
        est.evaluate(&PaperArm, &mut ws, q, q, &saved[1..]),
        Err(EstimationError::Model(ModelError::Dimension { .. }))
    ));
    let bad_q = ColRef::from_slice(&[0.5, f64::NAN, 3.3]);
    assert!(matches!(
        est.evaluate(&PaperArm, &mut ws, bad_q, q, &saved),
        Err(EstimationError::Model(_))
    ));
    // A model of other dimensions.
    let arm = PlanarArm::new(&PaperArm::links(), Plane::Horizontal).unwrap();
    let mut arm_ws = arm.workspace();
    assert!(matches!(
        est.evaluate(&arm, &mut arm_ws, q, q, &saved),
        Err(EstimationError::ModelMismatch {
            model_parameters: 8,
            ..
        })
    ));
    // Good evaluation, then bad torque / output sizes.
    est.evaluate(&PaperArm, &mut ws, q, q, &saved).unwrap();
    let long_tau = Col::<f64>::zeros(4);
    assert!(
        est.write_derivative(long_tau.as_ref(), &saved, &mut dstate)
            .is_err()
    );
    assert!(
        est.write_derivative(tau.as_ref(), &saved, &mut dstate[1..])
            .is_err()
    );
    let mut rhs = Mat::<f64>::zeros(2, 1);
    assert!(est.solve_inertia_in_place(rhs.as_mut()).is_err());
    assert!(est.v1(&saved, Col::<f64>::zeros(3).as_ref()).is_err());
}
