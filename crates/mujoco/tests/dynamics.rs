//! MuJoCo's dynamics of the Panda against selfmotion's own model, which the
//! controller uses: the same inertia `M(θ)` and bias forces `N(θ, θ̇)` to
//! 1e-12 relative on random states (two independent implementations:
//! MuJoCo's composite-rigid-body and recursive Newton–Euler in C, and
//! selfmotion's regressors), and MuJoCo's forward dynamics solving
//! `M θ̈ = τ − N`.

mod common;

use common::{model_dynamics, panda_chain, panda_model, panda_plant};
use faer::Col;
use proptest::prelude::*;
use selfmotion_mujoco::PlantSettings;

/// Random joint states: angles over ±3 rad (limits off, so any angle is a
/// valid state), rates over ±2 rad/s, torques over ±40 N·m.
fn state() -> impl Strategy<Value = (Vec<f64>, Vec<f64>, Vec<f64>)> {
    (
        prop::collection::vec(-3.0..3.0f64, 7),
        prop::collection::vec(-2.0..2.0f64, 7),
        prop::collection::vec(-40.0..40.0f64, 7),
    )
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn inertia_and_bias_agree_with_the_model((theta, dtheta, tau) in state()) {
        let model = panda_model();
        let mut plant = panda_plant(PlantSettings::exact(&panda_chain()));
        let forward = plant.forward(&theta, &dtheta, &tau).unwrap();
        let (m, n) = model_dynamics(&model, &theta, &dtheta);
        let dm = (&forward.inertia - &m).norm_l2() / m.norm_l2();
        let dn = (&forward.bias - &n).norm_l2() / n.norm_l2();
        prop_assert!(dm <= 1e-12, "M differs by {dm:e} relative");
        prop_assert!(dn <= 1e-12, "N differs by {dn:e} relative");
    }

    #[test]
    fn forward_dynamics_solve_the_model((theta, dtheta, tau) in state()) {
        let model = panda_model();
        let mut plant = panda_plant(PlantSettings::exact(&panda_chain()));
        let forward = plant.forward(&theta, &dtheta, &tau).unwrap();
        let (m, n) = model_dynamics(&model, &theta, &dtheta);
        let tau = Col::from_fn(7, |i| tau[i]);
        // The residual of selfmotion's M θ̈ + N = τ at MuJoCo's θ̈, relative
        // to the generalized force, is free of M's conditioning.
        let rhs = &tau - &n;
        let residual = (&m * &forward.acceleration - &rhs).norm_l2() / rhs.norm_l2();
        prop_assert!(residual <= 1e-12, "M qacc + N - tau = {residual:e} relative");
        prop_assert_eq!(forward.actuator, tau);
        prop_assert_eq!(forward.active_limits + forward.active_friction, 0);
    }
}
