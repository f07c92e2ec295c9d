//! Eqs. (46)–(47): `φ̂̇ = Γ Wᵀz` with `Γ = R⁻¹`, `Ṙ = WᵀW`; the gradient law; `R(t0) = Γ(t0)⁻¹`.
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::linalg::solvers::DenseSolveCore;
use faer::{Col, ColRef, Mat, MatRef};
use proptest::prelude::*;
use selfmotion_estimation::Update;
use selfmotion_model::{Dynamics, PaperArm};

fn information(est: &selfmotion_estimation::Estimator, state: &[f64]) -> Mat<f64> {
    MatRef::from_column_major_slice(&state[est.layout().gain()], 9, 9).to_owned()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Deep inside S (true φ, h ≥ ε): φ̂̇ = R⁻¹Wᵀz by a dense solve, Ṙ = WᵀW
    /// (exactly symmetric) for least squares, Ṙ = 0 for the gradient law with
    /// the same φ̂̇ formula; R(t0) Γ(t0) = I.
    #[test]
    fn update_laws_match_dense_solves((theta, dtheta, noise) in joint_state(), gradient in any::<bool>()) {
        let update = if gradient { Update::Gradient } else { Update::LeastSquares };
        let mut est = paper_estimator(1.0, update);
        let mut ws = PaperArm.workspace();
        let state = generic_state(&mut est, &mut ws, &theta, &dtheta, &phi_true(), &noise);
        est.evaluate(&PaperArm, &mut ws, ColRef::from_slice(&theta), ColRef::from_slice(&dtheta), &state).unwrap();
        prop_assert!(!est.projection_active());
        prop_assert!(est.constraint() >= EPS);

        let r = information(&est, &state);
        let p = 9;
        let b = Mat::from_fn(p, p, |i, j| 0.3 * noise[(i * p + j) % noise.len()]);
        let gamma0 = Mat::<f64>::identity(p, p) + &b * b.transpose();
        prop_assert!(rel((&r * &gamma0).as_ref(), Mat::<f64>::identity(p, p).as_ref()) < 1e-10);
        for j in 0..p { for i in 0..p { prop_assert_eq!(r[(i, j)], r[(j, i)]); } }

        let w = est.weighted_regressor().to_owned();
        let z = est.prediction_error().to_owned();
        let expected: Col<f64> = r.partial_piv_lu().inverse() * (w.transpose() * &z);
        let err = (&expected - est.parameter_rate()).norm_l2() / expected.norm_l2().max(1e-12);
        prop_assert!(err < 1e-8, "phi_dot: {err:e}");
        prop_assert_eq!(est.raw_update().to_owned(), est.parameter_rate().to_owned());

        let r_dot = est.gain_rate().to_owned();
        if gradient {
            prop_assert_eq!(r_dot.norm_max(), 0.0);
        } else {
            prop_assert!(rel(r_dot.as_ref(), (w.transpose() * &w).as_ref()) < 1e-13);
        }
        for j in 0..p { for i in 0..p { prop_assert_eq!(r_dot[(i, j)], r_dot[(j, i)]); } }

        // write_derivative copies those rates into the flat layout.
        let tau = Col::from_fn(3, |i| noise[i]);
        let mut dstate = vec![0.0; est.layout().dim()];
        est.write_derivative(tau.as_ref(), &state, &mut dstate).unwrap();
        let layout = est.layout();
        let phi_dot_flat = ColRef::from_slice(&dstate[layout.parameters()]);
        prop_assert_eq!(phi_dot_flat.to_owned(), est.parameter_rate().to_owned());
        prop_assert_eq!(MatRef::from_column_major_slice(&dstate[layout.gain()], p, p).to_owned(), r_dot);
        prop_assert_eq!(MatRef::from_column_major_slice(&dstate[layout.filter()], 3, p).to_owned(), est.filter_state_rate().to_owned());
        for i in 0..3 {
            let tau_f = state[layout.filtered_torque().start + i];
            prop_assert!((dstate[layout.filtered_torque().start + i] - (tau[i] - tau_f)).abs() < 1e-14);
        }
    }
}

/// (C2) without projection: `V̇₁ = ½φ̃ᵀṘφ̃ − φ̃ᵀRφ̂̇ = −½zᵀz` when `τ_f = Y_fφ` (A3).
#[test]
fn lyapunov_rate_is_minus_half_z_squared_when_a3_holds() {
    let mut est = paper_estimator(1.0, Update::LeastSquares);
    let mut ws = PaperArm.workspace();
    let (theta, dtheta) = ([0.4, 1.2, -2.0], [0.3, -0.5, 0.9]);
    let noise: Vec<f64> = (0..97)
        .map(|k| ((k * 37 % 19) as f64 / 9.5) - 1.0)
        .collect();
    let phi = phi_true();
    let phi_hat = &phi * faer::Scale(0.9);
    let mut state = generic_state(&mut est, &mut ws, &theta, &dtheta, &phi_hat, &noise);
    est.evaluate(
        &PaperArm,
        &mut ws,
        ColRef::from_slice(&theta),
        ColRef::from_slice(&dtheta),
        &state,
    )
    .unwrap();
    // Impose (A3): τ_f = Y_f φ, then re-evaluate.
    let tau_f = est.filtered_regressor() * &phi;
    for i in 0..3 {
        state[est.layout().filtered_torque().start + i] = tau_f[i];
    }
    est.evaluate(
        &PaperArm,
        &mut ws,
        ColRef::from_slice(&theta),
        ColRef::from_slice(&dtheta),
        &state,
    )
    .unwrap();
    assert!(!est.projection_active());
    let tilde = &phi - &phi_hat;
    let r = information(&est, &state);
    let v1_rate = 0.5 * (tilde.transpose() * est.gain_rate() * &tilde)
        - tilde.transpose() * &r * est.parameter_rate();
    let z = est.prediction_error();
    let half_zz = 0.5 * z.squared_norm_l2();
    assert!(half_zz > 1e-3, "a non-trivial check needs z ≠ 0");
    assert!(
        (v1_rate + half_zz).abs() < 1e-9 * half_zz.max(1.0),
        "{v1_rate} vs {}",
        -half_zz
    );
    assert!(est.filter_residual(&state, phi.as_ref()).unwrap() < 1e-12);
    let v1 = est.v1(&state, phi.as_ref()).unwrap();
    assert!((v1 - 0.5 * tilde.transpose() * &r * &tilde).abs() < 1e-14);
}

/// Above 24 parameters `Ṙ` comes from the lower triangle of the product
/// alone: on the Panda (p = 77) it is still `WᵀW` to rounding and exactly
/// symmetric.
#[test]
fn information_rate_of_a_large_model_is_the_symmetric_gram_matrix() {
    use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings};
    use selfmotion_model::chain::SerialChain;
    use selfmotion_model::{ChainDynamics, Friction};
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/panda.urdf");
    let chain = SerialChain::from_urdf_file(urdf, "panda_tool").unwrap();
    let model = ChainDynamics::new(chain, Friction::Viscous).unwrap();
    let (n, p) = (model.dof(), model.num_parameters());
    let set = AdmissibleSet::new(model.inertia_certificate(0.1).unwrap(), 1e-9, 1e-9).unwrap();
    let mut est = Estimator::new(n, p, EstimatorSettings::default(), set).unwrap();
    let mut ws = model.workspace();
    let theta = Col::from_fn(n, |i| 0.3 - 0.2 * i as f64);
    let dtheta = Col::from_fn(n, |i| 0.4 * (i as f64).cos());
    let phi_hat0 = model.parameters();
    let mut state = vec![0.0; est.layout().dim()];
    est.initial_state(
        &model,
        &mut ws,
        theta.as_ref(),
        dtheta.as_ref(),
        phi_hat0.as_ref(),
        Mat::<f64>::identity(p, p).as_ref(),
        &mut state,
    )
    .unwrap();
    // A nonzero filter state, so that Y_f and W are not zero.
    let filter = est.layout().filter();
    for (k, x) in state[filter].iter_mut().enumerate() {
        *x += 0.01 * (k as f64).sin();
    }
    est.evaluate(&model, &mut ws, theta.as_ref(), dtheta.as_ref(), &state)
        .unwrap();
    assert!(!est.projection_active());
    let w = est.weighted_regressor().to_owned();
    let r_dot = est.gain_rate().to_owned();
    let expected = w.transpose() * &w;
    assert!(expected.norm_max() > 0.0);
    assert!(rel(r_dot.as_ref(), expected.as_ref()) < 1e-13);
    for j in 0..p {
        for i in 0..p {
            assert_eq!(r_dot[(i, j)], r_dot[(j, i)]);
        }
    }
}

/// The outputs of one evaluation that depend on `R`: the raw and projected
/// updates, compared by bits.
fn outputs(est: &selfmotion_estimation::Estimator) -> Vec<u64> {
    est.raw_update()
        .iter()
        .chain(est.parameter_rate().iter())
        .map(|x| x.to_bits())
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// The factor of `R` is reused only while `R` keeps its bits: one
    /// estimator evaluated at a state (twice), at the state with `R` changed
    /// in one entry (a diagonal one, so that `R` stays SPD), and at the first
    /// state again gives, bit for bit, what a fresh estimator gives at each;
    /// at another joint state, likewise. Under the gradient law, and under
    /// least squares with φ̂ past the boundary (`h = −μ/2`, `R` frozen), the factor
    /// is kept for reuse; inside the set it is not.
    #[test]
    fn factor_of_r_is_reused_only_for_the_same_r((theta, dtheta, noise) in joint_state(),
                                               entry in 0usize..9, gradient in any::<bool>(),
                                               on_boundary in any::<bool>()) {
        let update = if gradient { Update::Gradient } else { Update::LeastSquares };
        let mut ws = PaperArm.workspace();
        let mut est = paper_estimator(1.0, update);
        let mut state = generic_state(&mut est, &mut ws, &theta, &dtheta, &phi_true(), &noise);
        if on_boundary {
            // φ̂ placed past the boundary in the state (initial_state refuses it).
            let phi_hat = rescale_to(&mut paper_set(), &phi_true(), -0.5 * MU);
            for (slot, i) in state[est.layout().parameters()].iter_mut().zip(0..9) {
                *slot = phi_hat[i];
            }
        }
        let mut changed = state.clone();
        changed[est.layout().gain().start + entry * 10] *= 1.0 + 1e-9;
        let (th, dth) = (ColRef::from_slice(&theta), ColRef::from_slice(&dtheta));
        let fresh = |state: &[f64], th: ColRef<'_, f64>| {
            let mut other = paper_estimator(1.0, update);
            let mut ws = PaperArm.workspace();
            other.evaluate(&PaperArm, &mut ws, th, dth, state).unwrap();
            outputs(&other)
        };
        for s in [&state, &state, &changed, &state] {
            est.evaluate(&PaperArm, &mut ws, th, dth, s).unwrap();
            prop_assert_eq!(outputs(&est), fresh(s, th));
            prop_assert_eq!(est.projection_weight() == 1.0, on_boundary);
        }
        prop_assert_ne!(fresh(&changed, th), fresh(&state, th));
        let moved: Vec<f64> = theta.iter().map(|t| t + 0.1).collect();
        let moved = ColRef::from_slice(&moved);
        est.evaluate(&PaperArm, &mut ws, moved, dth, &state).unwrap();
        prop_assert_eq!(outputs(&est), fresh(&state, moved));
    }
}
