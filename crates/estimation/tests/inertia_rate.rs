//! `Estimator::inertia_rate_z`, `(d/dt M̂) z = M(θ; φ̂̇) z + Ṁ(θ, θ̇; φ̂) z`:
//! against the regressor route `Y_M(θ, z) φ̂̇ + Y_Ṁ(θ, θ̇, z) φ̂` and against a
//! central difference of `M(θ(t); φ̂(t)) z` along `θ̇`, `φ̂̇`.

mod common;

use common::{generic_state, joint_state, paper_estimator, paper_set, perturbed, rescale_to};
use faer::{Col, ColRef, Mat};
use proptest::prelude::*;
use selfmotion_estimation::{EstimationError, Update};
use selfmotion_model::{Dynamics, PaperArm};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn inertia_rate_z_matches_the_regressors_and_a_central_difference(
        (theta, dtheta, noise) in joint_state(),
        shape in prop::collection::vec(-0.3..0.3f64, 9),
    ) {
        let arm = PaperArm;
        let mut ws = arm.workspace();
        let mut set = paper_set();
        // Inside the admissible set, h(φ̂) = 2μ (initial states must be).
        let inside = perturbed(&mut set, &shape);
        let phi_hat = rescale_to(&mut set, &inside, 2e-3);
        let mut est = paper_estimator(1.0, Update::LeastSquares);
        let state = generic_state(&mut est, &mut ws, &theta, &dtheta, &phi_hat, &noise);
        let (th, dth) = (ColRef::from_slice(&theta), ColRef::from_slice(&dtheta));
        est.evaluate(&arm, &mut ws, th, dth, &state).unwrap();
        let z = est.prediction_error().to_owned();
        let rate = est.parameter_rate().to_owned();
        let mut got = Col::zeros(3);
        est.inertia_rate_z(&arm, &mut ws, got.as_mut()).unwrap();

        // Route 2: the regressors, linear in the parameters.
        let (mut y_m, mut y_mdot) = (Mat::zeros(3, 9), Mat::zeros(3, 9));
        arm.inertia_regressor(&mut ws, th, z.as_ref(), y_m.as_mut()).unwrap();
        arm.inertia_rate_regressor(&mut ws, th, dth, z.as_ref(), y_mdot.as_mut()).unwrap();
        let want = &y_m * &rate + &y_mdot * &phi_hat;
        let scale = want.norm_max().max(1.0);
        prop_assert!((&got - &want).norm_max() <= 1e-12 * scale, "{got:?} vs {want:?}");

        // Route 3: d/dt M(θ + tθ̇; φ̂ + tφ̂̇) z at t = 0, central difference.
        let h = 1e-5;
        let inertia_at = |ws: &mut <PaperArm as Dynamics>::Workspace, t: f64| {
            let th_t = Col::from_fn(3, |i| theta[i] + t * dtheta[i]);
            let phi_t = Col::from_fn(9, |i| phi_hat[i] + t * rate[i]);
            let mut m = Mat::zeros(3, 3);
            arm.inertia(ws, th_t.as_ref(), phi_t.as_ref(), m.as_mut()).unwrap();
            m
        };
        let difference = (inertia_at(&mut ws, h) - inertia_at(&mut ws, -h)) * faer::Scale(0.5 / h);
        let fd = &difference * &z;
        prop_assert!((&got - &fd).norm_max() <= 1e-6 * scale, "{got:?} vs {fd:?}");
    }
}

#[test]
fn inertia_rate_z_needs_an_evaluation_and_an_output_of_n_rows() {
    let arm = PaperArm;
    let mut ws = arm.workspace();
    let mut est = paper_estimator(1.0, Update::LeastSquares);
    let mut out = Col::zeros(3);
    let err = est.inertia_rate_z(&arm, &mut ws, out.as_mut()).unwrap_err();
    assert_eq!(err, EstimationError::NotEvaluated);

    let (theta, dtheta) = ([0.5, 0.5, 3.3], [0.1, -0.2, 0.3]);
    let phi_hat = common::phi_true();
    let state = generic_state(
        &mut est,
        &mut ws,
        &theta,
        &dtheta,
        &phi_hat,
        &[0.2, -0.1, 0.4],
    );
    est.evaluate(
        &arm,
        &mut ws,
        ColRef::from_slice(&theta),
        ColRef::from_slice(&dtheta),
        &state,
    )
    .unwrap();
    let mut short = Col::zeros(2);
    let err = est
        .inertia_rate_z(&arm, &mut ws, short.as_mut())
        .unwrap_err();
    assert!(matches!(err, EstimationError::Model(_)), "{err:?}");
    est.inertia_rate_z(&arm, &mut ws, out.as_mut()).unwrap();
    assert!(out.norm_max() > 0.0);
}
