//! Eq. (33): `z = M̂⁻¹(τ_f − Y_f φ̂)` and `W = M̂⁻¹Y_f`, against faer's dense inverse.
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::linalg::solvers::DenseSolveCore;
use faer::{Col, ColRef, Mat};
use proptest::prelude::*;
use selfmotion_estimation::Update;
use selfmotion_model::{Dynamics, PaperArm};

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn prediction_error_matches_dense_inverse(
        (theta, dtheta, noise) in joint_state(),
        shrink in 0.3..1.5f64,
    ) {
        let mut est = paper_estimator(1.0, Update::LeastSquares);
        let mut ws = PaperArm.workspace();
        let phi_hat = phi_true() * faer::Scale(shrink);
        let state = generic_state(&mut est, &mut ws, &theta, &dtheta, &phi_hat, &noise);
        est.evaluate(&PaperArm, &mut ws, ColRef::from_slice(&theta), ColRef::from_slice(&dtheta), &state).unwrap();

        let mut m_hat = Mat::zeros(3, 3);
        PaperArm.inertia(&mut ws, ColRef::from_slice(&theta), phi_hat.as_ref(), m_hat.as_mut()).unwrap();
        prop_assert!(rel(est.estimated_inertia(), m_hat.as_ref()) == 0.0);
        let inverse = m_hat.partial_piv_lu().inverse();
        let tau_f = Col::from_fn(3, |i| state[est.layout().filtered_torque().start + i]);
        let y_f = est.filtered_regressor().to_owned();
        let z = &inverse * (&tau_f - &y_f * &phi_hat);
        let w = &inverse * &y_f;
        let z_err = (&z - est.prediction_error()).norm_l2() / z.norm_l2().max(1.0);
        prop_assert!(z_err < 1e-9, "z: {z_err:e}");
        prop_assert!(rel(est.weighted_regressor(), w.as_ref()) < 1e-9);
        // The stored factor reproduces M̂ and solves with it.
        let l = Mat::from_fn(3, 3, |i, j| if i >= j { est.inertia_factor()[(i, j)] } else { 0.0 });
        prop_assert!(rel((&l * l.transpose()).as_ref(), m_hat.as_ref()) < 1e-13);
        let mut x = Mat::from_fn(3, 2, |i, j| noise[i + 3 * j]);
        let expected = &inverse * &x;
        est.solve_inertia_in_place(x.as_mut()).unwrap();
        prop_assert!(rel(x.as_ref(), expected.as_ref()) < 1e-9);
    }
}
