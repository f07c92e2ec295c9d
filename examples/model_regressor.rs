//! The model layer alone: the regressor of a URDF arm.
//!
//! Reads the Franka Panda of `robots/panda.urdf` (n = 7 joints, p = 77
//! parameters: ten standard inertial parameters per body and one viscous
//! friction per joint), evaluates the regressor `Y(θ, θ̇, θ̈) = Y_M(θ, θ̈) +
//! Y_N(θ, θ̇)` of eq. (3) and checks it against the dynamics at the URDF's
//! parameters, `Y φ = M(θ) θ̈ + N(θ, θ̇)`. Uses only `selfmotion-model` (with
//! its default `urdf` feature) and the faer it re-exports.
//!
//! Run with `cargo run --example model_regressor`.

use selfmotion_model::chain::SerialChain;
use selfmotion_model::faer::{Col, Mat};
use selfmotion_model::{ChainDynamics, Dynamics, Friction, ModelError};

fn main() -> Result<(), ModelError> {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/panda.urdf");
    let chain = SerialChain::from_urdf_file(urdf, "panda_tool")?;
    let panda = ChainDynamics::new(chain, Friction::Viscous)?;
    let (n, p) = (panda.dof(), panda.num_parameters());
    let phi = panda.parameters();
    let mut ws = panda.workspace();

    let theta = Col::from_fn(n, |i| 0.3 - 0.1 * i as f64); // rad
    let dtheta = Col::from_fn(n, |i| 0.2 * (-1.0f64).powi(i as i32)); // rad/s
    let ddtheta = Col::from_fn(n, |i| 0.5 - 0.05 * i as f64); // rad/s²

    let mut y_m = Mat::<f64>::zeros(n, p);
    let mut y_n = Mat::<f64>::zeros(n, p);
    panda.inertia_regressor(&mut ws, theta.as_ref(), ddtheta.as_ref(), y_m.as_mut())?;
    panda.nonlinear_regressor(&mut ws, theta.as_ref(), dtheta.as_ref(), y_n.as_mut())?;
    let regressor_torque = (&y_m + &y_n) * &phi;

    let mut m = Mat::<f64>::zeros(n, n);
    let mut nl = Col::<f64>::zeros(n);
    panda.inertia(&mut ws, theta.as_ref(), phi.as_ref(), m.as_mut())?;
    panda.nonlinear(
        &mut ws,
        theta.as_ref(),
        dtheta.as_ref(),
        phi.as_ref(),
        nl.as_mut(),
    )?;
    let dynamics_torque = &m * &ddtheta + &nl;

    let gap = (&regressor_torque - &dynamics_torque).norm_max();
    println!("Panda: n = {n} joints, p = {p} parameters");
    println!(
        "tau = Y phi (N m):     {:?}",
        regressor_torque.iter().collect::<Vec<_>>()
    );
    println!("max |Y phi - (M ddtheta + N)| = {gap:.2e} N m");
    assert!(
        gap <= 1e-9 * dynamics_torque.norm_max().max(1.0),
        "eq. (3) does not hold"
    );
    Ok(())
}
