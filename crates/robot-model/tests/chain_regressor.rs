//! The chain's regressors against its independent inverse dynamics and
//! against finite differences, on random chains (n = 1..8, revolute and
//! prismatic joints) and the 7-joint test arm.

mod chain_fixtures;
mod common;

use chain_fixtures::*;
use common::*;
use faer::Col;
use proptest::prelude::*;
use selfmotion_model::{ChainDynamics, Dynamics, Friction};

/// A random chain with a random state and a random (non-physical) `φ`.
fn case() -> impl Strategy<Value = (ChainDynamics, [Col<f64>; 4], Col<f64>)> {
    dynamics(1..=8, true).prop_flat_map(|model| {
        let (n, p) = (model.dof(), model.num_parameters());
        (Just(model), state(n), vector(p, 3.0))
    })
}

/// `Y(θ,θ̇,θ̈) φ = ID(θ,θ̇,θ̈; φ)` and `Y = Y_M(θ,θ̈) + Y_N(θ,θ̇)`, with `Y_M φ = M θ̈`
/// and `Y_N φ = N`, for the given `φ`.
fn check_regressor_identities(model: &ChainDynamics, s: &[Col<f64>; 4], phi: &Col<f64>) {
    let mut ws = model.workspace();
    let [th, dth, ddth, _] = s;
    let full = [th.as_ref(), dth.as_ref(), ddth.as_ref()];
    let y = regressor(model, &mut ws, full);
    let tau = inverse_dynamics(model, &mut ws, full, phi.as_ref());
    assert_close_col((&y * phi).as_ref(), tau.as_ref(), 1e-10, "Y φ = RNEA");

    let mut e = Eval::new(model.clone());
    let y_m = e.y_m(th.as_ref(), ddth.as_ref());
    let y_n = e.y_n(th.as_ref(), dth.as_ref());
    assert_close((&y_m + &y_n).as_ref(), y.as_ref(), 1e-12, "Y = Y_M + Y_N");
    let m = e.m(th.as_ref(), phi.as_ref());
    assert_close_col(
        (&y_m * phi).as_ref(),
        (&m * ddth).as_ref(),
        1e-10,
        "Y_M φ = M θ̈",
    );
    let nl = e.nl(th.as_ref(), dth.as_ref(), phi.as_ref());
    assert_close_col((&y_n * phi).as_ref(), nl.as_ref(), 1e-10, "Y_N φ = N");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn regressor_matches_inverse_dynamics_for_any_parameters((model, s, phi) in case()) {
        check_regressor_identities(&model, &s, &phi);
    }

    #[test]
    fn regressor_matches_inverse_dynamics_for_physical_parameters((model, s, _) in case()) {
        check_regressor_identities(&model, &s, &model.parameters());
    }

    /// `Y_Ṁ(θ,θ̇,v)` against the central difference of `Y_M(θ + hθ̇, v)` (error
    /// O(h²) ≈ 1e-10 relative, rounding ≈ 1e-16/h), and `Ṁ` against that of `M`.
    #[test]
    fn inertia_rate_is_the_derivative_along_the_rate((model, s, phi) in case()) {
        let [th, dth, _, v] = &s;
        let mut e = Eval::new(model);
        let h = 1e-5;
        let (plus, minus) = (shifted(th.as_ref(), h, dth.as_ref()), shifted(th.as_ref(), -h, dth.as_ref()));
        let fd = (e.y_m(plus.as_ref(), v.as_ref()) - e.y_m(minus.as_ref(), v.as_ref())) / (2.0 * h);
        let y_mdot = e.y_mdot(th.as_ref(), dth.as_ref(), v.as_ref());
        assert_close(y_mdot.as_ref(), fd.as_ref(), 1e-6, "Y_Ṁ vs finite difference");
        let fd_m = (e.m(plus.as_ref(), phi.as_ref()) - e.m(minus.as_ref(), phi.as_ref())) / (2.0 * h);
        let mdot = e.mdot(th.as_ref(), dth.as_ref(), phi.as_ref());
        assert_close(mdot.as_ref(), fd_m.as_ref(), 1e-6, "Ṁ vs finite difference");
        assert_close_col((&y_mdot * &phi).as_ref(), (&mdot * v).as_ref(), 1e-10, "Y_Ṁ φ = Ṁ v");
    }

    /// `θ̇ᵀ(Ṁ − 2C)θ̇ = 0` with `C θ̇ = N(θ,θ̇) − N(θ,0)`, without friction.
    #[test]
    fn inertia_rate_minus_twice_coriolis_is_skew((model, s, _) in case()) {
        let [th, dth, _, _] = &s;
        let phi = without_friction(&model, &model.parameters());
        let mut e = Eval::new(model);
        let mdot = e.mdot(th.as_ref(), dth.as_ref(), phi.as_ref());
        let zero = Col::<f64>::zeros(th.nrows());
        let c_dth = e.nl(th.as_ref(), dth.as_ref(), phi.as_ref()) - e.nl(th.as_ref(), zero.as_ref(), phi.as_ref());
        let quad = (dth.transpose() * &mdot * dth).abs();
        let skew = dth.transpose() * (&mdot * dth - 2.0 * &c_dth);
        prop_assert!(skew.abs() <= 1e-10 * (1.0 + quad), "θ̇ᵀ(Ṁ − 2C)θ̇ = {skew:e}, θ̇ᵀṀθ̇ = {quad:e}");
    }
}

/// The 7-joint arm with Coulomb friction: the identities hold and the
/// friction columns are `θ̇` and `tanh(θ̇ / smoothing)`.
#[test]
fn test_arm_regressor_with_coulomb_friction() {
    let smoothing = 0.05;
    let model = ChainDynamics::new(test_arm(), Friction::ViscousAndCoulomb { smoothing }).unwrap();
    let n = model.dof();
    let s = [
        col(&[0.1, -0.7, 0.3, -2.0, 0.4, 1.6, -0.5]),
        col(&[0.5, -0.3, 0.02, 1.0, -0.01, 0.3, -2.0]),
        col(&[1.0, 2.0, -1.5, 0.3, -0.7, 0.0, 4.0]),
        Col::zeros(n),
    ];
    check_regressor_identities(&model, &s, &model.parameters());
    let mut ws = model.workspace();
    let y = regressor(
        &model,
        &mut ws,
        [s[0].as_ref(), s[1].as_ref(), s[2].as_ref()],
    );
    for j in 0..n {
        for k in 0..n {
            let (viscous, coulomb) = if j == k {
                (s[1][j], (s[1][j] / smoothing).tanh())
            } else {
                (0.0, 0.0)
            };
            assert_eq!(y[(j, 10 * n + k)], viscous);
            assert_eq!(y[(j, 11 * n + k)], coulomb);
        }
    }
    // Joint j carries only the bodies it moves (i ≥ j), and each of them.
    for j in 0..n {
        for i in 0..n {
            let block = (0..10)
                .map(|c| y[(j, 10 * i + c)].abs())
                .fold(0.0, f64::max);
            assert_eq!(block == 0.0, i < j, "joint {j}, body {i}: {block}");
        }
    }
}
