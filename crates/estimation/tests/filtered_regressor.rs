//! Eq. (31) in ERRATA E2's form: `Y_f(t0) = 0` and `Ẏ_f = −αY_f + αY(θ,θ̇,θ̈)`.
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::{ColRef, Mat};
use proptest::prelude::*;
use selfmotion_estimation::Update;
use selfmotion_model::{Dynamics, PaperArm};

#[test]
fn initial_filter_state_gives_zero_filtered_regressor() {
    let mut est = paper_estimator(2.5, Update::LeastSquares);
    let mut ws = PaperArm.workspace();
    let (theta, dtheta) = ([0.5, 0.5, 3.3], [0.7, -1.1, 0.4]);
    let mut state = vec![0.0; est.layout().dim()];
    let gamma0 = Mat::<f64>::identity(9, 9);
    est.initial_state(
        &PaperArm,
        &mut ws,
        ColRef::from_slice(&theta),
        ColRef::from_slice(&dtheta),
        phi_true().as_ref(),
        gamma0.as_ref(),
        &mut state,
    )
    .unwrap();
    est.evaluate(
        &PaperArm,
        &mut ws,
        ColRef::from_slice(&theta),
        ColRef::from_slice(&dtheta),
        &state,
    )
    .unwrap();
    assert!(est.filtered_regressor().norm_max() == 0.0);
    assert!(
        est.inertia_regressor().norm_max() > 0.1,
        "θ̇ ≠ 0 makes Y_M(θ0, θ̇0) non-trivial"
    );
    // τ_f(t0) = 0 as well, so z(t0) = 0 and (A3) holds at t0.
    assert_eq!(est.prediction_error().norm_max(), 0.0);
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// For any θ̈: `Ẏ_f = α(Ṗ + d/dt Y_M(θ,θ̇))` equals `−αY_f + αY(θ,θ̇,θ̈)`, with
    /// `d/dt Y_M` both by the chain rule `Y_Ṁ(θ,θ̇,θ̇) + Y_M(θ,θ̈)` and by a central
    /// finite difference of `Y_M` along the trajectory (independent of `Y_Ṁ`).
    #[test]
    fn filtered_regressor_obeys_eq_31(
        (theta, dtheta, noise) in joint_state(),
        ddtheta in prop::collection::vec(-5.0..5.0f64, 3),
        which in 0usize..3,
    ) {
        let alpha = [0.5, 1.0, 4.0][which];
        let mut est = paper_estimator(alpha, Update::LeastSquares);
        let mut ws = PaperArm.workspace();
        let state = generic_state(&mut est, &mut ws, &theta, &dtheta, &phi_true(), &noise);
        est.evaluate(&PaperArm, &mut ws, ColRef::from_slice(&theta), ColRef::from_slice(&dtheta), &state).unwrap();

        let mut y = Mat::zeros(3, 9);
        let mut y_n = Mat::zeros(3, 9);
        PaperArm.inertia_regressor(&mut ws, ColRef::from_slice(&theta), ColRef::from_slice(&ddtheta), y.as_mut()).unwrap();
        PaperArm.nonlinear_regressor(&mut ws, ColRef::from_slice(&theta), ColRef::from_slice(&dtheta), y_n.as_mut()).unwrap();
        y += &y_n;
        let expected = (&y - est.filtered_regressor()) * faer::Scale(alpha);

        let y_m_ddtheta = &y - &y_n;
        let chain = (est.filter_state_rate() + est.inertia_rate_regressor() + &y_m_ddtheta) * faer::Scale(alpha);
        prop_assert!(rel(chain.as_ref(), expected.as_ref()) < 1e-12, "chain rule: {}", rel(chain.as_ref(), expected.as_ref()));

        // Independent route: central difference of the estimator's own Y_f along
        // θ(t) = θ + θ̇t + ½θ̈t², θ̇(t) = θ̇ + θ̈t, P(t) = P + Ṗt.
        let dt = 1e-5;
        let p_dot = est.filter_state_rate().to_owned();
        let mut y_f_at = |t: f64| {
            let q: Vec<f64> = (0..3).map(|i| theta[i] + dtheta[i] * t + 0.5 * ddtheta[i] * t * t).collect();
            let v: Vec<f64> = (0..3).map(|i| dtheta[i] + ddtheta[i] * t).collect();
            let mut shifted = state.clone();
            for (k, i) in est.layout().filter().enumerate() {
                shifted[i] += t * p_dot[(k % 3, k / 3)];
            }
            est.evaluate(&PaperArm, &mut ws, ColRef::from_slice(&q), ColRef::from_slice(&v), &shifted).unwrap();
            est.filtered_regressor().to_owned()
        };
        let fd = (y_f_at(dt) - y_f_at(-dt)) * faer::Scale(0.5 / dt);
        prop_assert!(rel(fd.as_ref(), expected.as_ref()) < 1e-7, "finite difference: {}", rel(fd.as_ref(), expected.as_ref()));
    }
}
