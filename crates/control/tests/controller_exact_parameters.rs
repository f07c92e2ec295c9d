//! With exact parameters the task-space loop is linear: if `φ̂ = φ` and
//! `z = 0` (τ_f = Y_f φ), the plant's `θ̈ = M(θ;φ)⁻¹(τ − N(θ,θ̇;φ))` under the
//! controller's `τ` gives `ë + k_v ė + k_p e = 0` (eq. 29 with `φ̃ = 0`; the
//! paper prints `k_n e` there, ERRATA E5), with `ë = ẍ_d − (J θ̈ + J̇ θ̇)`.
//! The filter state `P` is random, so `Y_f ≠ 0` and `z = 0` is not trivial.
//!
//! In floating point `z` is only zero to rounding (~1e-13 here) and that
//! rounding reaches `ë` through `u_aux` (43) and `u2` (35) amplified by `M⁻¹`
//! and the least-squares gain (up to ~1e-8 on the paper arm). The test
//! therefore checks the identity that holds for every `z` when `φ̂ = φ`:
//! `ë + k_v ė + k_p e = −(u_aux + J M⁻¹ u2)`, to rounding, with `u_aux`, `u2`
//! from the dense recomputation; and that with `τ_f = Y_f φ` the right-hand
//! side is at the rounding level of `z`. A second run with a random `τ_f`
//! (z ≠ 0) checks the same identity away from `z = 0`.
#![allow(non_snake_case)]

mod controller_support;
mod sub_task_support;

use controller_support::{
    OwnedReference, col, dense_step, filtered_regressor, max_abs, paper_controller, paper_limits,
    paper_phi, planar, planar_controller, plant_acceleration, state_with_filter, wide_limits,
};
use faer::{Col, ColRef, MatRef};
use proptest::prelude::*;
use selfmotion_control::{Controller, Gains, Manipulability, SubTask};
use selfmotion_kinematics::{PlanarTask, TaskMap};
use selfmotion_model::{Dynamics, Plane};

/// A random state, reference, filter state and gains.
#[derive(Debug, Clone)]
struct Input {
    theta: Vec<f64>,
    dtheta: Vec<f64>,
    reference: (Vec<f64>, Vec<f64>, Vec<f64>),
    gamma_diag: Vec<f64>,
    filter: Vec<f64>,
    /// `τ_f` for the run with `z ≠ 0`.
    tau_f: Vec<f64>,
    gains: (f64, f64, f64, f64, f64),
}

fn input(lo: Vec<f64>, hi: Vec<f64>, m: usize, p: usize) -> impl Strategy<Value = Input> {
    let n = lo.len();
    let theta: Vec<_> = lo.iter().zip(&hi).map(|(&a, &b)| a..b).collect();
    let v = |len: usize, a: f64| prop::collection::vec(-a..a, len);
    (
        theta,
        v(n, 1.0),
        (v(m, 0.5), v(m, 0.5), v(m, 1.0)),
        prop::collection::vec(0.2..5.0f64, p),
        v(n * p, 1.0),
        v(n, 5.0),
        (
            0.5..3.0f64,
            1.0..10.0f64,
            1.0..10.0f64,
            1.0..10.0f64,
            0.0..3.0f64,
        ),
    )
        .prop_map(
            |(theta, dtheta, reference, gamma_diag, filter, tau_f, gains)| Input {
                theta,
                dtheta,
                reference,
                gamma_diag,
                filter,
                tau_f,
                gains,
            },
        )
}

impl Input {
    fn gains(&self) -> Gains {
        let (alpha, s1, s2, k_n, k_s) = self.gains;
        Gains::builder()
            .alpha(alpha)
            .sigma1(s1)
            .sigma2(s2)
            .k_n(k_n)
            .k_y(1.0)
            .k_s(k_s)
            .delta(1e-3)
            .build()
            .unwrap()
    }
}

/// Builds `φ̂ = φ` and `τ_f = Y_f φ` (`exact_filter`, so `z = 0`) or the
/// random `τ_f` of `input`, steps the controller, drives the true plant with
/// its torque and checks eq. (29) with `φ̃ = 0` (module docs).
fn check_linear_error_dynamics<D: Dynamics, T: TaskMap, S: SubTask>(
    ctl: &mut Controller<D, T, S>,
    sub_task: &S,
    phi: ColRef<'_, f64>,
    input: &Input,
    exact_filter: bool,
) -> Result<(), TestCaseError> {
    let (n, p) = (ctl.dof(), ctl.num_parameters());
    let g = ctl.gains();
    let theta = col(&input.theta);
    let dtheta = col(&input.dtheta);
    let (x_d, dx_d, ddx_d) = &input.reference;
    let reference = OwnedReference::new(x_d, dx_d, ddx_d);
    let filter = MatRef::from_column_major_slice(&input.filter, n, p);
    let y_f = filtered_regressor(
        ctl.model(),
        g.alpha(),
        theta.as_ref(),
        dtheta.as_ref(),
        filter,
    );
    let tau_f = if exact_filter {
        &y_f * phi
    } else {
        col(&input.tau_f)
    };
    let state = state_with_filter(
        ctl,
        theta.as_ref(),
        dtheta.as_ref(),
        phi,
        &input.gamma_diag,
        filter,
        tau_f.as_ref(),
    )
    .unwrap();
    let mut dstate = vec![0.0; state.len()];
    ctl.step(
        theta.as_ref(),
        dtheta.as_ref(),
        reference.as_ref(),
        &state,
        &mut dstate,
    )
    .unwrap();
    let d = ctl.diagnostics();
    if exact_filter {
        prop_assert!(
            max_abs(d.z.as_ref()) <= 1e-11 * 1f64.max(max_abs(tau_f.as_ref())),
            "z = {:?} with tau_f = Y_f phi",
            d.z
        );
    }
    let ddtheta = plant_acceleration(
        ctl.model(),
        theta.as_ref(),
        dtheta.as_ref(),
        phi,
        ctl.torque(),
    );
    let red = ctl.redundancy();
    let task_acc = red.jacobian() * &ddtheta;
    let bias = red.jacobian_rate() * &dtheta;
    let dde = &reference.acceleration - &task_acc - &bias;
    let residual: Col<f64> = &dde + &d.de * g.k_v() + &d.e * g.k_p();
    let dense = dense_step(
        ctl.model(),
        ctl.task_map(),
        sub_task,
        g,
        theta.as_ref(),
        dtheta.as_ref(),
        reference.as_ref(),
        phi,
        ctl.estimator().parameter_rate(),
        filter,
        tau_f.as_ref(),
    );
    let u2_acc = plant_acceleration(
        ctl.model(),
        theta.as_ref(),
        dtheta.as_ref(),
        phi,
        dense.u2.as_ref(),
    ) - plant_acceleration(
        ctl.model(),
        theta.as_ref(),
        dtheta.as_ref(),
        phi,
        Col::<f64>::zeros(n).as_ref(),
    );
    let estimation_terms: Col<f64> = &dense.u_aux + red.jacobian() * &u2_acc;
    eprintln!(
        "z {:?} tau {:?} phin {:?} ddtheta {:?} mineig {}",
        d.z,
        ctl.torque(),
        d.phi_n,
        ddtheta,
        d.mhat_min_eig
    );
    let scale = [
        max_abs(reference.acceleration.as_ref()),
        g.k_v() * max_abs(d.de.as_ref()),
        g.k_p() * max_abs(d.e.as_ref()),
        max_abs(task_acc.as_ref()),
        max_abs(bias.as_ref()),
    ]
    .into_iter()
    .fold(1.0, f64::max);
    let mismatch = &residual + &estimation_terms;
    prop_assert!(
        max_abs(mismatch.as_ref()) <= 1e-9 * scale,
        "e'' + k_v e' + k_p e = {:?}, -(u_aux + J M^-1 u2) = {:?} (scale {scale})",
        residual,
        -&estimation_terms
    );
    if exact_filter {
        prop_assert!(
            max_abs(residual.as_ref()) <= 1e-6 * scale,
            "z = 0 but e'' + k_v e' + k_p e = {:?} (scale {scale})",
            residual
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn paper_arm_tracking_error_is_linear_with_exact_parameters(
        input in input(vec![0.6, 0.6, 0.3], vec![1.9, 1.9, 5.8], 2, 9)
    ) {
        let mut ctl = paper_controller(input.gains());
        for exact in [true, false] {
            check_linear_error_dynamics(&mut ctl, &paper_limits(), paper_phi().as_ref(), &input, exact)?;
        }
    }

    #[test]
    fn vertical_5_link_tracking_error_is_linear_with_exact_parameters(
        input in input(vec![-1.0, 0.3, 0.3, 0.3, 0.3], vec![1.0, 2.8, 2.8, 2.8, 2.8], 2, 15)
    ) {
        let (arm, map) = planar(5, Plane::Vertical { gravity: 9.81 }, PlanarTask::Position);
        let sub = Manipulability::new(map.clone()).unwrap();
        let mut ctl = planar_controller(&arm, &map, sub.clone(), input.gains());
        for exact in [true, false] {
            check_linear_error_dynamics(&mut ctl, &sub, arm.parameters().as_ref(), &input, exact)?;
        }
    }

    #[test]
    fn horizontal_6_link_pose_tracking_error_is_linear_with_exact_parameters(
        input in input(vec![0.15; 6], vec![1.2; 6], 3, 17)
    ) {
        let (arm, map) = planar(6, Plane::Horizontal, PlanarTask::PositionAndOrientation);
        let mut ctl = planar_controller(&arm, &map, wide_limits(6), input.gains());
        for exact in [true, false] {
            check_linear_error_dynamics(&mut ctl, &wide_limits(6), arm.parameters().as_ref(), &input, exact)?;
        }
    }
}
