//! The control layer: one controller step on a planar arm.
//!
//! Builds the adaptive controller of the paper (task-space law (26)–(27),
//! least-squares estimator (46)–(47), null-space law (54) with joint-limit
//! avoidance (66)) for a 4-link horizontal planar arm tracking its tip
//! position (m = 2, two redundant degrees of freedom), evaluates one step
//! at a measured state and prints the torque, the errors and the state
//! derivative an integrator (or a sampled-data loop) would advance. The task
//! map is built from the arm's own model (`PlanarTaskMap::from_arm`), so
//! the link lengths are written once. Uses `selfmotion-control` and the
//! layers below it.
//!
//! Run with `cargo run --example control_step`.

use selfmotion_control::faer::{Col, Mat};
use selfmotion_control::{
    AdmissibleSet, Controller, EstimatorChoice, Gains, JointLimits, Reference,
};
use selfmotion_kinematics::{PlanarTask, PlanarTaskMap};
use selfmotion_model::{Dynamics, PlanarArm, PlanarLink, Plane};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let links: Vec<_> = [0.4, 0.35, 0.3, 0.25]
        .iter()
        .map(|&length| PlanarLink {
            length,             // m
            mass: 2.0 * length, // kg
            com: 0.5 * length,  // m
            inertia: 0.01,      // kg m²
            friction: 1.0,      // N m s
        })
        .collect();
    let arm = PlanarArm::new(&links, Plane::Horizontal)?;
    let task = PlanarTaskMap::from_arm(&arm, PlanarTask::Position)?;
    let limits = JointLimits::new(&[0.1; 4], &[3.0; 4])?; // rad
    let (n, p) = (arm.dof(), arm.num_parameters());
    let phi = arm.parameters();
    // μ = ε = 0.001 kg m²: the admissible set keeps M̂ positive definite.
    let set = AdmissibleSet::new(arm.inertia_certificate(), 1e-3, 1e-3)?;
    let mut controller = Controller::new(
        arm,
        task,
        limits,
        Gains::paper(),
        set,
        EstimatorChoice::default(),
    )?;

    // State at t0: φ̂ = ½φ, Γ(t0) = I.
    let theta = Col::from_fn(n, |i| [0.3, 0.6, 0.4, 0.2][i]); // rad
    let dtheta = Col::from_fn(n, |i| [0.1, -0.1, 0.05, 0.0][i]); // rad/s
    let phi_hat0 = Col::from_fn(p, |i| 0.5 * phi[i]);
    let mut state = vec![0.0; controller.layout().dim()];
    controller.initial_state(
        theta.as_ref(),
        dtheta.as_ref(),
        phi_hat0.as_ref(),
        Mat::identity(p, p).as_ref(),
        &mut state,
    )?;

    let x_d = Col::from_fn(2, |i| [0.9, 0.6][i]); // m
    let dx_d = Col::from_fn(2, |i| [0.0, 0.05][i]); // m/s
    let ddx_d = Col::<f64>::zeros(2); // m/s²
    let reference = Reference {
        position: x_d.as_ref(),
        velocity: dx_d.as_ref(),
        acceleration: ddx_d.as_ref(),
    };
    let mut dstate = vec![0.0; state.len()];
    controller.step(
        theta.as_ref(),
        dtheta.as_ref(),
        reference,
        &state,
        &mut dstate,
    )?;

    let tau = controller.torque();
    let d = controller.diagnostics();
    println!(
        "tau (N m), eq. (26):   {:?}",
        tau.iter().collect::<Vec<_>>()
    );
    println!(
        "e = x_d - x (m), (17): {:?}",
        d.e.iter().collect::<Vec<_>>()
    );
    println!(
        "lambda_min(M_hat) = {:.4} kg m^2, sigma_min(J) = {:.4} m",
        d.mhat_min_eig, d.sigma_min
    );
    println!(
        "|d/dt state| = {:.3e}",
        dstate.iter().map(|v| v * v).sum::<f64>().sqrt()
    );
    assert!(tau.iter().all(|t| t.is_finite()));
    // The tracking error is x_d − x to the bit of the subtraction.
    assert!((0..2).all(|i| d.e[i] == x_d[i] - d.x[i]));
    Ok(())
}
