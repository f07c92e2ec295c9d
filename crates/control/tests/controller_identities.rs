//! One controller step at random states: the null-space facts of section 5
//! (J φ_N = 0, J ė_N = 0, J p = 0), every diagnostic and the torque against
//! an independent dense recomputation of eqs. (17)–(60), k_s = 0, and the
//! inputs u_aux (43), u2 (35), φ_N (54) of the public law functions against
//! their equations. Robots: the paper's arm (m = 2, joint limits), a 5-link
//! vertical arm (m = 2, manipulability) and a 6-link horizontal arm with tip
//! pose (m = 3, joint limits).
#![allow(non_snake_case)]

mod controller_support;
mod sub_task_support;

use controller_support::{
    OwnedReference, col, dense_step, paper_controller, paper_limits, paper_phi, planar,
    planar_controller, state_with_filter, wide_limits,
};
use faer::linalg::solvers::Solve;
use faer::{Col, ColRef, Mat, MatRef, Side};
use proptest::prelude::*;
use selfmotion_control::null_space::null_space_input;
use selfmotion_control::task_space::{auxiliary_input, estimation_input};
use selfmotion_control::{ControlError, Controller, Gains, Manipulability, SubTask};
use selfmotion_estimation::EstimationError;
use selfmotion_kinematics::{PlanarTask, TaskMap};
use selfmotion_model::{Dynamics, Plane};
use sub_task_support::{assert_col_close, assert_mat_close};

/// Relative tolerance of two routes to the same number (rounding only).
const TOL: f64 = 1e-9;

/// A random state, reference, estimate and gains for one step.
#[derive(Debug, Clone)]
struct Input {
    theta: Vec<f64>,
    dtheta: Vec<f64>,
    x_d: Vec<f64>,
    dx_d: Vec<f64>,
    ddx_d: Vec<f64>,
    /// `φ̂ = φ ⊙ (1 + phi_offset)`.
    phi_offset: Vec<f64>,
    gamma_diag: Vec<f64>,
    /// `P` column-major (n×p).
    filter: Vec<f64>,
    tau_f: Vec<f64>,
    gains: Gains,
}

fn gains() -> impl Strategy<Value = Gains> {
    (
        0.5..3.0f64,
        1.0..10.0f64,
        1.0..10.0f64,
        1.0..10.0f64,
        0.5..2.0f64,
        0.0..3.0f64,
    )
        .prop_map(|(alpha, s1, s2, k_n, k_y, k_s)| {
            Gains::builder()
                .alpha(alpha)
                .sigma1(s1)
                .sigma2(s2)
                .k_n(k_n)
                .k_y(k_y)
                .k_s(k_s)
                .delta(1e-3)
                .build()
                .unwrap()
        })
}

/// θ in `[lo_i, hi_i]`, everything else in fixed boxes.
fn input(lo: Vec<f64>, hi: Vec<f64>, m: usize, p: usize) -> impl Strategy<Value = Input> {
    let n = lo.len();
    let theta: Vec<_> = lo.iter().zip(&hi).map(|(&a, &b)| a..b).collect();
    let v = |len: usize, a: f64| prop::collection::vec(-a..a, len);
    (
        theta,
        v(n, 1.0),
        (v(m, 0.5), v(m, 0.5), v(m, 1.0)),
        v(p, 0.05),
        prop::collection::vec(0.2..5.0f64, p),
        v(n * p, 1.0),
        v(n, 5.0),
        gains(),
    )
        .prop_map(
            |(theta, dtheta, (x_d, dx_d, ddx_d), phi_offset, gamma_diag, filter, tau_f, gains)| {
                Input {
                    theta,
                    dtheta,
                    x_d,
                    dx_d,
                    ddx_d,
                    phi_offset,
                    gamma_diag,
                    filter,
                    tau_f,
                    gains,
                }
            },
        )
}

/// Steps `ctl` at `input` and checks every identity and the dense
/// recomputation; skips estimates outside the admissible set.
fn check_step<D: Dynamics, T: TaskMap, S: SubTask>(
    ctl: &mut Controller<D, T, S>,
    sub_task: &S,
    phi: ColRef<'_, f64>,
    input: &Input,
) -> Result<(), TestCaseError> {
    let (n, p) = (ctl.dof(), ctl.num_parameters());
    let theta = col(&input.theta);
    let dtheta = col(&input.dtheta);
    let reference = OwnedReference::new(&input.x_d, &input.dx_d, &input.ddx_d);
    let phi_hat = Col::from_fn(p, |i| phi[i] * (1.0 + input.phi_offset[i]));
    let filter = MatRef::from_column_major_slice(&input.filter, n, p);
    let tau_f = col(&input.tau_f);
    let state = match state_with_filter(
        ctl,
        theta.as_ref(),
        dtheta.as_ref(),
        phi_hat.as_ref(),
        &input.gamma_diag,
        filter,
        tau_f.as_ref(),
    ) {
        Err(ControlError::Estimation(
            EstimationError::OutsideAdmissibleSet { .. }
            | EstimationError::BlockNotPositiveDefinite { .. },
        )) => {
            return Err(TestCaseError::reject("estimate outside the admissible set"));
        }
        other => other.unwrap(),
    };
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
    let red = ctl.redundancy();
    let J = red.jacobian();

    // Section 5: φ_N, ė_N and p lie in the null space of J.
    for (what, v) in [("phi_N", &d.phi_n), ("de_N", &d.de_n), ("p", &d.p)] {
        let jv = J * v;
        let scale = 1f64.max(v.norm_max()) * 1f64.max(J.norm_max());
        prop_assert!(jv.norm_max() <= TOL * scale, "J {what} = {:?} is not 0", jv);
    }

    // An independent dense recomputation of the whole step.
    let est = ctl.estimator();
    let phi_rate = est.parameter_rate().to_owned();
    let dense = dense_step(
        ctl.model(),
        ctl.task_map(),
        sub_task,
        input.gains,
        theta.as_ref(),
        dtheta.as_ref(),
        reference.as_ref(),
        phi_hat.as_ref(),
        phi_rate.as_ref(),
        filter,
        tau_f.as_ref(),
    );
    assert_mat_close(
        &red.pseudo_inverse().to_owned(),
        &dense.pseudo_inverse,
        TOL,
        "J+",
    );
    assert_mat_close(
        &red.null_space_projector().to_owned(),
        &dense.projector,
        TOL,
        "I - J+J",
    );
    assert_mat_close(&red.j_phi().to_owned(), &dense.j_phi, TOL, "J_phi");
    for (what, got, want) in [
        ("e", &d.e, &dense.e),
        ("de", &d.de, &dense.de),
        ("r", &d.r, &dense.r),
        ("y", &d.y, &dense.y),
        ("z", &d.z, &dense.z),
        ("de_N", &d.de_n, &dense.de_n),
        ("p", &d.p, &dense.p),
        ("phi_N", &d.phi_n, &dense.phi_n),
    ] {
        assert_col_close(got, want, TOL, what);
    }
    assert_col_close(&ctl.torque().to_owned(), &dense.tau, TOL, "tau (26)");

    // φ̂̇ is the least-squares update Γ Wᵀ z (46) wherever the projection rests.
    if est.projection_weight() == 0.0 {
        let w = est
            .estimated_inertia()
            .llt(Side::Lower)
            .unwrap()
            .solve(est.filtered_regressor());
        let info = MatRef::from_column_major_slice(&state[ctl.layout().gain()], p, p);
        let update = info
            .llt(Side::Lower)
            .unwrap()
            .solve(w.transpose() * &dense.z);
        assert_col_close(&phi_rate, &update, TOL, "phi_hat_rate (46)");
    }
    // The state derivative carries φ̂̇ and τ̇_f = α(τ − τ_f) (32).
    let layout = ctl.layout();
    assert_col_close(
        &col(&dstate[layout.parameters()]),
        &phi_rate,
        0.0,
        "dstate phi",
    );
    let tau_f_rate = (&dense.tau - &tau_f) * input.gains.alpha();
    assert_col_close(
        &col(&dstate[layout.filtered_torque()]),
        &tau_f_rate,
        TOL,
        "dstate tau_f (32)",
    );
    Ok(())
}

/// With k_s = 0 the sub-task is off: g = ġ = 0, so ė_N = −(I − J⁺J) θ̇ and
/// φ_N = (I − J⁺J)(k_n p + z) + J_φ (θ̇ + z/α) (54 without its g-terms).
fn check_sub_task_off<D: Dynamics, T: TaskMap, S: SubTask>(
    ctl: &mut Controller<D, T, S>,
    phi: ColRef<'_, f64>,
    input: &Input,
) -> Result<(), TestCaseError> {
    let (n, p) = (ctl.dof(), ctl.num_parameters());
    prop_assert_eq!(ctl.gains().k_s(), 0.0);
    let theta = col(&input.theta);
    let dtheta = col(&input.dtheta);
    let reference = OwnedReference::new(&input.x_d, &input.dx_d, &input.ddx_d);
    let filter = MatRef::from_column_major_slice(&input.filter, n, p);
    let state = state_with_filter(
        ctl,
        theta.as_ref(),
        dtheta.as_ref(),
        phi,
        &input.gamma_diag,
        filter,
        col(&input.tau_f).as_ref(),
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
    let (d, red, g) = (ctl.diagnostics(), ctl.redundancy(), ctl.gains());
    let proj = red.null_space_projector();
    let de_n = -(proj * &dtheta);
    let phi_n = proj * (&d.p * g.k_n() + &d.z) + red.j_phi() * (&dtheta + &d.z * (1.0 / g.alpha()));
    assert_col_close(&d.de_n, &de_n, TOL, "de_N with k_s = 0");
    assert_col_close(&d.phi_n, &phi_n, TOL, "phi_N with k_s = 0");
    Ok(())
}

const PAPER_LO: [f64; 3] = [0.6, 0.6, 0.3];
const PAPER_HI: [f64; 3] = [1.9, 1.9, 5.8];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn paper_arm_step_matches_dense_recomputation(
        input in input(PAPER_LO.to_vec(), PAPER_HI.to_vec(), 2, 9)
    ) {
        let mut ctl = paper_controller(input.gains);
        check_step(&mut ctl, &paper_limits(), paper_phi().as_ref(), &input)?;
    }

    #[test]
    fn vertical_5_link_manipulability_step_matches_dense_recomputation(
        input in input(vec![-1.0, 0.3, 0.3, 0.3, 0.3], vec![1.0, 2.8, 2.8, 2.8, 2.8], 2, 15)
    ) {
        let (arm, map) = planar(5, Plane::Vertical { gravity: 9.81 }, PlanarTask::Position);
        let sub = Manipulability::new(map.clone()).unwrap();
        let mut ctl = planar_controller(&arm, &map, sub.clone(), input.gains);
        check_step(&mut ctl, &sub, arm.parameters().as_ref(), &input)?;
    }

    #[test]
    fn horizontal_6_link_pose_step_matches_dense_recomputation(
        input in input(vec![0.15; 6], vec![1.2; 6], 3, 17)
    ) {
        let (arm, map) = planar(6, Plane::Horizontal, PlanarTask::PositionAndOrientation);
        let mut ctl = planar_controller(&arm, &map, wide_limits(6), input.gains);
        check_step(&mut ctl, &wide_limits(6), arm.parameters().as_ref(), &input)?;
    }

    #[test]
    fn sub_task_off_removes_the_g_terms(
        input in input(PAPER_LO.to_vec(), PAPER_HI.to_vec(), 2, 9),
        pose in input(vec![0.15; 6], vec![1.2; 6], 3, 17),
    ) {
        let mut ctl = paper_controller(input.gains.with_k_s(0.0).unwrap());
        check_sub_task_off(&mut ctl, paper_phi().as_ref(), &input)?;
        let (arm, map) = planar(6, Plane::Horizontal, PlanarTask::PositionAndOrientation);
        let mut ctl = planar_controller(&arm, &map, wide_limits(6), pose.gains.with_k_s(0.0).unwrap());
        check_sub_task_off(&mut ctl, arm.parameters().as_ref(), &pose)?;
    }

    /// u_aux (43), u2 (35) and φ_N (54, E4) of the public law functions on
    /// arbitrary matrices, against the equations in faer's operator forms.
    #[test]
    fn law_functions_match_their_equations(
        (n, m, p) in (3usize..8, 1usize..3, 1usize..12),
        seed in prop::collection::vec(-1.0..1.0f64, 256),
        alpha in 0.3..3.0f64,
        sigma2 in 0.5..10.0f64,
        k_n in 0.5..10.0f64,
    ) {
        let mut it = seed.iter().cycle().enumerate().map(|(k, v)| v + 0.01 * (k as f64).sin());
        let mut mat = |r: usize, c: usize| Mat::from_fn(r, c, |_, _| it.next().unwrap());
        let (J, Jdot, y_f) = (mat(m, n), mat(m, n), mat(n, p));
        let (proj, j_phi) = (mat(n, n), mat(n, n));
        let (z, rate, mz) = (mat(n, 1), mat(p, 1), mat(n, 1));
        let (dg, pe, gmd) = (mat(n, 1), mat(n, 1), mat(n, 1));
        let c = |a: &Mat<f64>| a.col(0).to_owned();
        let (z, rate, mz, dg, pe, gmd) = (c(&z), c(&rate), c(&mz), c(&dg), c(&pe), c(&gmd));

        let gains = Gains::builder().alpha(alpha).sigma2(sigma2).k_n(k_n).build().unwrap();
        let mut u_aux = Col::zeros(m);
        auxiliary_input(J.as_ref(), Jdot.as_ref(), z.as_ref(), &gains, u_aux.as_mut()).unwrap();
        let want = &J * &z * (1.0 - sigma2 / alpha) - &Jdot * &z * (1.0 / alpha);
        assert_col_close(&u_aux, &want, TOL, "u_aux (43)");

        let mut u2 = Col::zeros(n);
        estimation_input(y_f.as_ref(), rate.as_ref(), mz.as_ref(), &gains, u2.as_mut()).unwrap();
        let want = (&y_f * &rate + &mz) * (1.0 / alpha);
        assert_col_close(&u2, &want, TOL, "u2 (35)");

        let (mut work, mut phi_n) = (Col::zeros(n), Col::zeros(n));
        null_space_input(
            proj.as_ref(), j_phi.as_ref(), dg.as_ref(), pe.as_ref(), z.as_ref(),
            gmd.as_ref(), &gains, work.as_mut(), phi_n.as_mut(),
        ).unwrap();
        let want = &proj * (&dg + &pe * k_n + &z) - &j_phi * (&gmd - &z * (1.0 / alpha));
        assert_col_close(&phi_n, &want, TOL, "phi_N (54, E4)");
    }
}
