//! Shared fixtures of the controller tests: the robots, a state with a chosen
//! filter, an independent dense recomputation of one step (faer operator
//! forms, every equation written out again), and the plant's acceleration.
#![allow(dead_code, non_snake_case)]

use faer::linalg::solvers::{DenseSolveCore, Solve};
use faer::{Col, ColRef, Mat, MatRef, Side};
use selfmotion_control::{
    ControlError, Controller, EstimatorChoice, Gains, JointLimits, Reference, SubTask, SubTaskEval,
    SubTaskSignals,
};
use selfmotion_estimation::AdmissibleSet;
use selfmotion_kinematics::{PlanarTask, PlanarTaskMap, TaskMap};
use selfmotion_model::{Dynamics, InertiaCertificate, PaperArm, PlanarArm, PlanarLink, Plane};

/// A column from a slice.
pub fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

/// The admissible set of the brief: margin 1e-3, boundary layer 1e-3.
pub fn admissible_set(certificate: InertiaCertificate) -> AdmissibleSet {
    AdmissibleSet::new(certificate, 1e-3, 1e-3).expect("valid certificate")
}

/// The paper's limits of section 7 (rad).
pub fn paper_limits() -> JointLimits {
    JointLimits::new(&[0.5, 0.5, 0.1], &[2.0, 2.0, 6.0]).unwrap()
}

/// The paper's controller: eq. (68) with E1, tip position, joint limits (66).
pub fn paper_controller(gains: Gains) -> Controller<PaperArm, PlanarTaskMap, JointLimits> {
    let task = PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position).unwrap();
    Controller::new(
        PaperArm,
        task,
        paper_limits(),
        gains,
        admissible_set(PaperArm.inertia_certificate()),
        EstimatorChoice::default(),
    )
    .unwrap()
}

/// The true φ of the paper's arm, from its physical links (E1).
pub fn paper_phi() -> Col<f64> {
    PaperArm::parameters_from_links(&PaperArm::links())
}

/// `n` physical links, shrinking towards the tip, with some link inertia
/// and friction (so every parameter class enters).
pub fn links(n: usize) -> Vec<PlanarLink> {
    (0..n)
        .map(|i| {
            let length = 0.4 - 0.04 * i as f64;
            PlanarLink {
                length,
                mass: 3.0 - 0.3 * i as f64,
                com: 0.45 * length,
                inertia: 0.01 + 0.002 * i as f64,
                friction: 2.0 + 0.5 * i as f64,
            }
        })
        .collect()
}

/// A planar arm of `n` links in `plane` with its task map.
pub fn planar(n: usize, plane: Plane, task: PlanarTask) -> (PlanarArm, PlanarTaskMap) {
    let links = links(n);
    let arm = PlanarArm::new(&links, plane).unwrap();
    let map = PlanarTaskMap::from_arm(&arm, task).unwrap();
    (arm, map)
}

/// Joint limits `[0.1, 3.0]` rad on every joint.
pub fn wide_limits(n: usize) -> JointLimits {
    JointLimits::new(&vec![0.1; n], &vec![3.0; n]).unwrap()
}

/// A controller on a planar arm with the given sub-task.
pub fn planar_controller<S: SubTask>(
    arm: &PlanarArm,
    map: &PlanarTaskMap,
    sub_task: S,
    gains: Gains,
) -> Controller<PlanarArm, PlanarTaskMap, S> {
    Controller::new(
        arm.clone(),
        map.clone(),
        sub_task,
        gains,
        admissible_set(arm.inertia_certificate()),
        EstimatorChoice::default(),
    )
    .unwrap()
}

/// Owned reference values `x_d`, `ẋ_d`, `ẍ_d`.
pub struct OwnedReference {
    /// `x_d`.
    pub position: Col<f64>,
    /// `ẋ_d`.
    pub velocity: Col<f64>,
    /// `ẍ_d`.
    pub acceleration: Col<f64>,
}

impl OwnedReference {
    /// From three slices.
    pub fn new(x: &[f64], dx: &[f64], ddx: &[f64]) -> Self {
        Self {
            position: col(x),
            velocity: col(dx),
            acceleration: col(ddx),
        }
    }

    /// The borrowed form the controller takes.
    pub fn as_ref(&self) -> Reference<'_> {
        Reference {
            position: self.position.as_ref(),
            velocity: self.velocity.as_ref(),
            acceleration: self.acceleration.as_ref(),
        }
    }
}

/// Builds a controller state: `initial_state` at (θ, θ̇) with `φ̂0` and
/// `Γ0 = diag(gamma_diag)`, then the filter state overwritten with `P`
/// (n×p) and `τ_f` with `tau_f` (n).
///
/// # Errors
/// Those of [`Controller::initial_state`] (for example `φ̂0` outside the set).
pub fn state_with_filter<D: Dynamics, T: TaskMap, S: SubTask>(
    ctl: &mut Controller<D, T, S>,
    theta: ColRef<'_, f64>,
    dtheta: ColRef<'_, f64>,
    phi_hat: ColRef<'_, f64>,
    gamma_diag: &[f64],
    filter: MatRef<'_, f64>,
    tau_f: ColRef<'_, f64>,
) -> Result<Vec<f64>, ControlError> {
    let layout = ctl.layout();
    let p = ctl.num_parameters();
    let gamma0 = Mat::from_fn(p, p, |i, j| if i == j { gamma_diag[i] } else { 0.0 });
    let mut state = vec![0.0; layout.dim()];
    ctl.initial_state(theta, dtheta, phi_hat, gamma0.as_ref(), &mut state)?;
    let n = ctl.dof();
    let f = layout.filter().start;
    for j in 0..p {
        for i in 0..n {
            state[f + j * n + i] = filter[(i, j)];
        }
    }
    let t = layout.filtered_torque().start;
    for i in 0..n {
        state[t + i] = tau_f[i];
    }
    Ok(state)
}

/// `Y_f = α (P + Y_M(θ, θ̇))`, eq. (31) with ERRATA E2 (dense, test-only).
pub fn filtered_regressor<D: Dynamics>(
    model: &D,
    alpha: f64,
    theta: ColRef<'_, f64>,
    dtheta: ColRef<'_, f64>,
    filter: MatRef<'_, f64>,
) -> Mat<f64> {
    let mut ws = model.workspace();
    let mut y_m = Mat::zeros(model.dof(), model.num_parameters());
    model
        .inertia_regressor(&mut ws, theta, dtheta, y_m.as_mut())
        .unwrap();
    (filter + &y_m) * alpha
}

/// The plant's acceleration `θ̈ = M(θ;φ)⁻¹ (τ − N(θ,θ̇;φ))`, eq. (1).
pub fn plant_acceleration<D: Dynamics>(
    model: &D,
    theta: ColRef<'_, f64>,
    dtheta: ColRef<'_, f64>,
    phi: ColRef<'_, f64>,
    tau: ColRef<'_, f64>,
) -> Col<f64> {
    let n = model.dof();
    let mut ws = model.workspace();
    let mut m = Mat::zeros(n, n);
    let mut nl = Col::zeros(n);
    model.inertia(&mut ws, theta, phi, m.as_mut()).unwrap();
    model
        .nonlinear(&mut ws, theta, dtheta, phi, nl.as_mut())
        .unwrap();
    m.llt(Side::Lower).unwrap().solve(tau - &nl)
}

/// Every quantity of one step, recomputed densely from the equations.
pub struct DenseStep {
    /// `J⁺ = Jᵀ(JJᵀ)⁻¹` (5).
    pub pseudo_inverse: Mat<f64>,
    /// `I − J⁺J`.
    pub projector: Mat<f64>,
    /// `J_φ = (d/dt J⁺) J + J⁺ J̇ J⁺ J` (14).
    pub j_phi: Mat<f64>,
    /// `J`.
    pub jacobian: Mat<f64>,
    /// `e` (17).
    pub e: Col<f64>,
    /// `ė`.
    pub de: Col<f64>,
    /// `r` (37).
    pub r: Col<f64>,
    /// `y` (41).
    pub y: Col<f64>,
    /// `z` (33).
    pub z: Col<f64>,
    /// `u_aux` (43).
    pub u_aux: Col<f64>,
    /// `u1` (27).
    pub u1: Col<f64>,
    /// `u2` (35).
    pub u2: Col<f64>,
    /// `g` (60).
    pub g: Col<f64>,
    /// `ė_N` (49).
    pub de_n: Col<f64>,
    /// `p` (52).
    pub p: Col<f64>,
    /// `φ_N` (54, E4).
    pub phi_n: Col<f64>,
    /// `τ` (26).
    pub tau: Col<f64>,
}

/// Recomputes one step densely. `phi_hat_rate` is `φ̂̇` (the estimator's
/// output; the controller only consumes it).
#[allow(clippy::too_many_arguments)]
pub fn dense_step<D: Dynamics, T: TaskMap, S: SubTask>(
    model: &D,
    map: &T,
    sub_task: &S,
    gains: Gains,
    theta: ColRef<'_, f64>,
    dtheta: ColRef<'_, f64>,
    reference: Reference<'_>,
    phi_hat: ColRef<'_, f64>,
    phi_hat_rate: ColRef<'_, f64>,
    filter: MatRef<'_, f64>,
    tau_f: ColRef<'_, f64>,
) -> DenseStep {
    let (n, m, p) = (model.dof(), map.task_dim(), model.num_parameters());
    let alpha = gains.alpha();
    // Kinematics (4)–(16).
    let mut tws = map.workspace();
    let mut x = Col::zeros(m);
    let mut J = Mat::zeros(m, n);
    let mut Jdot = Mat::zeros(m, n);
    map.position(&mut tws, theta, x.as_mut()).unwrap();
    map.jacobian(&mut tws, theta, J.as_mut()).unwrap();
    map.jacobian_rate(&mut tws, theta, dtheta, Jdot.as_mut())
        .unwrap();
    let a_inv = (&J * J.transpose()).partial_piv_lu().inverse();
    let Jp = J.transpose() * &a_inv;
    let a_rate = &Jdot * J.transpose() + &J * Jdot.transpose();
    let Jp_rate = Jdot.transpose() * &a_inv - J.transpose() * &a_inv * &a_rate * &a_inv;
    let projector = Mat::<f64>::identity(n, n) - &Jp * &J;
    let j_phi = &Jp_rate * &J + &Jp * &Jdot * &Jp * &J;

    // Model and estimator (31)–(33).
    let mut mws = model.workspace();
    let mut m_hat = Mat::zeros(n, n);
    let mut n_hat = Col::zeros(n);
    model
        .inertia(&mut mws, theta, phi_hat, m_hat.as_mut())
        .unwrap();
    model
        .nonlinear(&mut mws, theta, dtheta, phi_hat, n_hat.as_mut())
        .unwrap();
    let y_f = filtered_regressor(model, alpha, theta, dtheta, filter);
    let z = m_hat
        .llt(Side::Lower)
        .unwrap()
        .solve(tau_f.to_owned() - &y_f * phi_hat);

    // Task space (17), (37), (41), (43), (27).
    let e = reference.position.to_owned() - &x;
    let de = reference.velocity.to_owned() - &J * dtheta;
    let r = &de + &e * gains.sigma1();
    let y = &r - (&J * &z) * (1.0 / alpha);
    let u_aux = (&J * &z) * (1.0 - gains.sigma2() / alpha) - (&Jdot * &z) * (1.0 / alpha);
    let u1 = reference.acceleration.to_owned() + &de * gains.k_v() + &e * gains.k_p()
        - &Jdot * dtheta
        + &u_aux;

    // (d/dt M̂) z = M(θ; φ̂̇) z + Ṁ(θ, θ̇; φ̂) z through the regressors:
    // Y_M(θ, z) φ̂̇ + Y_Ṁ(θ, θ̇, z) φ̂; then u2 (35).
    let mut y_m_z = Mat::zeros(n, p);
    let mut y_mdot_z = Mat::zeros(n, p);
    model
        .inertia_regressor(&mut mws, theta, z.as_ref(), y_m_z.as_mut())
        .unwrap();
    model
        .inertia_rate_regressor(&mut mws, theta, dtheta, z.as_ref(), y_mdot_z.as_mut())
        .unwrap();
    let mhat_rate_z = &y_m_z * phi_hat_rate + &y_mdot_z * phi_hat;
    let u2 = (&y_f * phi_hat_rate + &mhat_rate_z) * (1.0 / alpha);

    // Sub-task (56)–(60) and null space (49), (52), (54) with E4's sign.
    let mut sws = sub_task.workspace();
    let mut eval = SubTaskEval::new(n);
    sub_task.evaluate(&mut sws, theta, &mut eval).unwrap();
    let mut signals = SubTaskSignals::new(n);
    signals
        .compute(gains.k_y(), gains.k_s(), &eval, dtheta)
        .unwrap();
    let g = signals.g().to_owned();
    let g_rate = signals.g_rate().to_owned();
    let g_minus_dtheta = &g - dtheta;
    let de_n = &projector * &g_minus_dtheta;
    let p_err = &de_n - (&projector * &z) * (1.0 / alpha);
    let phi_n = &projector * (&g_rate + &p_err * gains.k_n() + &z)
        - &j_phi * (&g_minus_dtheta - &z * (1.0 / alpha));

    // Torque (26).
    let tau = &m_hat * (&Jp * &u1 + &phi_n) + &n_hat + &u2;
    DenseStep {
        pseudo_inverse: Jp,
        projector,
        j_phi,
        jacobian: J,
        e,
        de,
        r,
        y,
        z,
        u_aux,
        u1,
        u2,
        g,
        de_n,
        p: p_err,
        phi_n,
        tau,
    }
}

/// `max_i |v_i|`.
pub fn max_abs(v: ColRef<'_, f64>) -> f64 {
    (0..v.nrows()).fold(0.0, |acc, i| acc.max(v[i].abs()))
}
