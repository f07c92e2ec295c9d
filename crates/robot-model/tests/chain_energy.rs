//! Energy conservation: with `τ = 0`, no friction and gravity on, the chain's
//! `θ̈ = −M⁻¹N` conserves kinetic plus potential energy, the potential from the
//! body poses and masses (not from the model).

mod chain_fixtures;
mod common;

use chain_fixtures::*;
use common::*;
use faer::linalg::solvers::Solve;
use faer::{Col, Side};
use selfmotion_model::{ChainDynamics, Friction};

/// Integrates `(θ, θ̇)` for `steps` RK4 steps of `h` s and returns the largest
/// deviation of `½θ̇ᵀMθ̇ + U(θ)` from its initial value, and that value.
fn energy_drift(
    model: &ChainDynamics,
    th0: &Col<f64>,
    dth0: &Col<f64>,
    h: f64,
    steps: usize,
) -> (f64, f64) {
    let phi = without_friction(model, &model.parameters());
    let mut e = Eval::new(model.clone());
    let mut rate = |th: &Col<f64>, dth: &Col<f64>| -> (Col<f64>, Col<f64>) {
        let m = e.m(th.as_ref(), phi.as_ref());
        let nl = e.nl(th.as_ref(), dth.as_ref(), phi.as_ref());
        let ddth = m.llt(Side::Lower).unwrap().solve(-&nl);
        (dth.clone(), ddth)
    };
    let energy = |th: &Col<f64>, dth: &Col<f64>, e: &mut Eval<ChainDynamics>| {
        let m = e.m(th.as_ref(), phi.as_ref());
        0.5 * (dth.transpose() * &m * dth) + potential_energy(model.chain(), th.as_ref())
    };
    let (mut th, mut dth) = (th0.clone(), dth0.clone());
    let mut e2 = Eval::new(model.clone());
    let e0 = energy(&th, &dth, &mut e2);
    let mut drift = 0.0f64;
    for _ in 0..steps {
        let (k1, l1) = rate(&th, &dth);
        let (k2, l2) = rate(&(&th + 0.5 * h * &k1), &(&dth + 0.5 * h * &l1));
        let (k3, l3) = rate(&(&th + 0.5 * h * &k2), &(&dth + 0.5 * h * &l2));
        let (k4, l4) = rate(&(&th + h * &k3), &(&dth + h * &l3));
        th += h / 6.0 * (&k1 + 2.0 * &k2 + 2.0 * &k3 + &k4);
        dth += h / 6.0 * (&l1 + 2.0 * &l2 + 2.0 * &l3 + &l4);
        drift = drift.max((energy(&th, &dth, &mut e2) - e0).abs());
    }
    (drift, e0)
}

/// The 7-joint arm falls from a bent pose with some initial rates for 2 s
/// (joint rates reach several rad/s). RK4's energy error is O(h⁴): halving `h`
/// must cut the drift by about 16 (at least 8 asserted), which a modelling
/// error (an N inconsistent with M or U) would not do, and at h = 1 ms the
/// drift must be below 1e-7 of the energy swing scale `m g L`.
#[test]
fn test_arm_conserves_energy() {
    let model = ChainDynamics::new(test_arm(), Friction::Viscous).unwrap();
    let th0 = col(&[0.3, 0.9, -0.4, -1.2, 0.7, 1.9, -0.2]);
    let dth0 = col(&[0.5, -0.4, 1.0, 0.3, -1.5, 0.8, 2.0]);
    let (coarse, _) = energy_drift(&model, &th0, &dth0, 4e-3, 500);
    let (fine, e0) = energy_drift(&model, &th0, &dth0, 2e-3, 1000);
    let (finest, _) = energy_drift(&model, &th0, &dth0, 1e-3, 2000);
    // m g L with L = 1 m, about the arm's reach.
    let scale: f64 = model.chain().bodies().iter().map(|b| b.mass).sum::<f64>() * 9.81;
    println!("energy {e0:.6} J, drift {coarse:e} / {fine:e} / {finest:e} J");
    assert!(
        coarse / fine >= 8.0 && fine / finest >= 8.0,
        "drift does not fall as h⁴: {coarse:e}, {fine:e}, {finest:e}"
    );
    assert!(finest <= 1e-7 * scale, "drift {finest:e} J");
}
