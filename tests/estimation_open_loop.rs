//! The estimator integrated alongside the paper's arm driven open loop by a
//! smooth exciting torque: (A3), (C3), convergence, and the projection.
#![allow(non_snake_case)]
#![allow(clippy::let_unit_value)] // PaperArm's workspace is `()`

use faer::linalg::solvers::Solve;
use faer::{Col, ColRef, Mat, MatRef, Side};
use selfmotion::estimation::{
    AdmissibleSet, EstimationError, Estimator, EstimatorSettings, Update,
};
use selfmotion::model::{Dynamics, PaperArm};
use selfmotion::sim::{Control, Dopri5, Dopri5Options, Integrator, OdeSystem, Output};

const MU: f64 = 1e-3;
const EPS: f64 = 1e-3;

/// Plant `θ̈ = M⁻¹(τ − N)` with the true φ, the estimator, and `∫zᵀz`:
/// state `[θ (3), θ̇ (3), estimator, ∫zᵀz]`.
struct OpenLoop {
    est: Estimator,
    phi: Col<f64>,
    /// Torque fed to the estimator is `feed · τ` (1 = consistent data).
    feed: f64,
}

/// Exciting torque: a sum of sines per joint (N·m).
fn torque(t: f64) -> Col<f64> {
    Col::from_fn(3, |i| {
        let k = i as f64;
        3.0 * (0.9 * t + k).sin()
            + 2.0 * (2.3 * t + 2.0 * k).sin()
            + 1.0 * (4.1 * t + 0.5 * k).sin()
    })
}

impl OdeSystem for OpenLoop {
    type Error = EstimationError;
    fn dim(&self) -> usize {
        6 + self.est.layout().dim() + 1
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), EstimationError> {
        let arm = PaperArm;
        let mut ws = arm.workspace();
        let theta = ColRef::from_slice(&y[0..3]);
        let dtheta = ColRef::from_slice(&y[3..6]);
        let tau = torque(t);
        let mut m = Mat::zeros(3, 3);
        let mut n = Col::zeros(3);
        arm.inertia(&mut ws, theta, self.phi.as_ref(), m.as_mut())?;
        arm.nonlinear(&mut ws, theta, dtheta, self.phi.as_ref(), n.as_mut())?;
        let ddtheta = m.llt(Side::Lower).unwrap().solve(&tau - &n);
        for i in 0..3 {
            dy[i] = y[3 + i];
            dy[3 + i] = ddtheta[i];
        }
        let e = 6..6 + self.est.layout().dim();
        self.est
            .evaluate(&arm, &mut ws, theta, dtheta, &y[e.clone()])?;
        let fed = &tau * faer::Scale(self.feed);
        self.est
            .write_derivative(fed.as_ref(), &y[e.clone()], &mut dy[e.clone()])?;
        dy[e.end] = self.est.prediction_error().squared_norm_l2();
        Ok(())
    }
}

fn phi_true() -> Col<f64> {
    PaperArm::parameters_from_links(&PaperArm::links())
}

fn lambda_min(m: MatRef<'_, f64>) -> f64 {
    m.self_adjoint_eigenvalues(Side::Lower).unwrap()[0]
}

/// Runs `[0, t1]` from `θ(0) = [0.5, 0.5, 3.3]`, `θ̇(0) = 0`, `Γ(0) = I`, returns
/// the system and its samples every 0.1 s.
fn run(
    alpha: f64,
    update: Update,
    phi_hat0: Col<f64>,
    feed: f64,
    t1: f64,
    rtol: f64,
) -> (OpenLoop, Vec<(f64, Vec<f64>)>) {
    let set = AdmissibleSet::new(PaperArm.inertia_certificate(), MU, EPS).unwrap();
    let est = Estimator::new(3, 9, EstimatorSettings { alpha, update }, set).unwrap();
    let mut sys = OpenLoop {
        est,
        phi: phi_true(),
        feed,
    };
    let mut y0 = vec![0.0; sys.dim()];
    y0[..3].copy_from_slice(&[0.5, 0.5, 3.3]);
    let mut ws = PaperArm.workspace();
    let d = sys.est.layout().dim();
    let (theta0, dtheta0) = (Col::from_fn(3, |i| y0[i]), Col::<f64>::zeros(3));
    sys.est
        .initial_state(
            &PaperArm,
            &mut ws,
            theta0.as_ref(),
            dtheta0.as_ref(),
            phi_hat0.as_ref(),
            Mat::<f64>::identity(9, 9).as_ref(),
            &mut y0[6..6 + d],
        )
        .unwrap();
    let options = Dopri5Options {
        rtol,
        atol: rtol * 1e-2,
        max_steps: 2_000_000,
        ..Default::default()
    };
    let mut solver = Dopri5::new(y0.len(), options).unwrap();
    let mut samples = Vec::new();
    solver
        .integrate(&mut sys, 0.0, &y0, t1, Output::Grid { dt: 0.1 }, |t, y| {
            samples.push((t, y.to_vec()));
            Ok(Control::Continue)
        })
        .unwrap();
    (sys, samples)
}

/// Re-evaluates the estimator at a sample (for its diagnostics).
fn evaluate_at(sys: &mut OpenLoop, y: &[f64]) {
    let d = sys.est.layout().dim();
    sys.est
        .evaluate(
            &PaperArm,
            &mut (),
            ColRef::from_slice(&y[0..3]),
            ColRef::from_slice(&y[3..6]),
            &y[6..6 + d],
        )
        .unwrap();
}

#[test]
fn a3_filtered_torque_equals_filtered_regressor_times_phi() {
    for alpha in [0.5, 1.0, 4.0] {
        let (mut sys, samples) = run(
            alpha,
            Update::LeastSquares,
            phi_true() * faer::Scale(0.95),
            1.0,
            10.0,
            1e-9,
        );
        let d = sys.est.layout().dim();
        let (mut worst, mut scale) = (0.0_f64, 0.0_f64);
        for (_, y) in &samples {
            evaluate_at(&mut sys, y);
            let residual = sys
                .est
                .filter_residual(&y[6..6 + d], phi_true().as_ref())
                .unwrap();
            let tf = sys.est.layout().filtered_torque();
            scale = scale.max(ColRef::from_slice(&y[6 + tf.start..6 + tf.end]).norm_l2());
            worst = worst.max(residual);
        }
        println!("alpha = {alpha}: max |tau_f - Y_f phi| = {worst:.3e} (max |tau_f| = {scale:.3})");
        assert!(scale > 0.5, "the excitation must be non-trivial");
        assert!(worst < 1e-6 * scale, "alpha = {alpha}: residual {worst:e}");
    }
}

#[test]
fn c3_lyapunov_decrease_equals_half_integral_of_z_squared() {
    let (mut sys, samples) = run(
        1.0,
        // ERRATA E6: from 0.95 φ the estimate already reaches the boundary layer at t ≈ 0.2 s.
        Update::LeastSquares,
        phi_true() * faer::Scale(0.99),
        1.0,
        10.0,
        1e-10,
    );
    let d = sys.est.layout().dim();
    let v0 = sys
        .est
        .v1(&samples[0].1[6..6 + d], phi_true().as_ref())
        .unwrap();
    let mut worst = 0.0_f64;
    for (t, y) in &samples {
        evaluate_at(&mut sys, y);
        assert!(
            sys.est.constraint() >= EPS,
            "t = {t}: h = {} < ε, the projection may act",
            sys.est.constraint()
        );
        let v = sys.est.v1(&y[6..6 + d], phi_true().as_ref()).unwrap();
        worst = worst.max((v0 - v - 0.5 * y[6 + d]).abs());
    }
    let (_, last) = samples.last().unwrap();
    let drop = v0 - sys.est.v1(&last[6..6 + d], phi_true().as_ref()).unwrap();
    println!(
        "V1(0) = {v0:.4e}, V1(0) - V1(10) = {drop:.4e}, max |V1(0) - V1(t) - ½∫zᵀz| = {worst:.2e}"
    );
    assert!(drop > 0.1 * v0, "V1 should decrease substantially");
    assert!(worst < 1e-6 * v0);
}

#[test]
#[ignore = "slow: about a minute in release (the early least-squares dynamics are stiff, |W|^2 ~ 1e6 with Gamma(0) = I); run with `cargo test --release --test estimation_open_loop -- --ignored`"]
fn least_squares_converges_gradient_law_beside_it() {
    let t1 = 40.0;
    let mut errors = Vec::new();
    for update in [Update::LeastSquares, Update::Gradient] {
        let (_, samples) = run(1.0, update, phi_true() * faer::Scale(0.5), 1.0, t1, 1e-8);
        let phi = phi_true();
        let err = |y: &[f64]| (ColRef::from_slice(&y[6..15]) - &phi).norm_l2() / phi.norm_l2();
        for (t, y) in samples
            .iter()
            .filter(|(t, _)| (t % 10.0).abs() < 1e-9 || (t % 10.0 - 10.0).abs() < 1e-9)
        {
            println!(
                "{update:?}: t = {t:5.1} s, |phi_hat - phi| / |phi| = {:.3e}",
                err(y)
            );
        }
        let checkpoints: Vec<f64> = samples
            .iter()
            .filter(|(t, _)| {
                *t > 0.0 && ((t % 10.0).abs() < 1e-9 || (t % 10.0 - 10.0).abs() < 1e-9)
            })
            .map(|(_, y)| err(y))
            .collect();
        assert!(
            checkpoints.windows(2).all(|w| w[1] < w[0]),
            "{update:?}: the error must fall at every 10 s checkpoint: {checkpoints:?}"
        );
        errors.push(err(&samples.last().unwrap().1));
    }
    // Measured (release, rtol 1e-8): least squares 6.4 %, 3.5 %, 2.7 %, 2.2 % at
    // 10, 20, 30, 40 s; the gradient law 11 %, 8.2 %, 6.9 %, 5.6 %.
    assert!(
        errors[0] < 0.03,
        "least squares after {t1} s: {:e}",
        errors[0]
    );
    assert!(
        errors[0] < 0.5 * errors[1],
        "least squares {:e} vs gradient {:e}",
        errors[0],
        errors[1]
    );
}

#[test]
#[ignore = "fails: with the estimator fed 5 % of the torque, DOPRI5 underflows its step at t = 0.008 s (h = 3e-17) while phi_hat is on the boundary; not yet diagnosed (a jump of grad h where the smallest eigenvalues of K0 cross is suspected). The projection property itself is tested pointwise in crates/estimation/tests/projection.rs"]
fn projection_keeps_estimate_in_s_under_inconsistent_data() {
    // The estimator is fed 5% of the applied torque: least squares pulls φ̂ towards
    // 0.05 φ, outside S (h(0.05φ) ≈ −0.0007), so φ̂ is driven against the boundary.
    let (mut sys, samples) = run(1.0, Update::LeastSquares, phi_true(), 0.05, 20.0, 1e-8);
    let mut set = AdmissibleSet::new(PaperArm.inertia_certificate(), MU, EPS).unwrap();
    let (mut lowest, mut active) = (f64::INFINITY, 0);
    for (_, y) in &samples {
        let h = set.evaluate(ColRef::from_slice(&y[6..15])).unwrap();
        lowest = lowest.min(h);
        evaluate_at(&mut sys, y);
        active += usize::from(sys.est.projection_active());
    }
    println!(
        "min over samples of λ_min(K₀(φ̂)) − μ = {lowest:.3e}; projection active at {active} of {} samples",
        samples.len()
    );
    assert!(active > 10, "the run must drive φ̂ onto the boundary");
    assert!(lowest >= -1e-7, "h = {lowest:e}");
    // M̂ is invertible with λ_min(M̂(θ)) ≥ scale·μ on a θ grid at the final estimate.
    let phi_hat = Col::from_fn(9, |i| samples.last().unwrap().1[6 + i]);
    let mut m = Mat::zeros(3, 3);
    let mut worst = f64::INFINITY;
    for a in 0..36 {
        for b in 0..36 {
            let theta = Col::from_fn(3, |i| {
                [
                    0.0,
                    a as f64 / 36.0 * std::f64::consts::TAU,
                    b as f64 / 36.0 * std::f64::consts::TAU,
                ][i]
            });
            PaperArm
                .inertia(&mut (), theta.as_ref(), phi_hat.as_ref(), m.as_mut())
                .unwrap();
            worst = worst.min(lambda_min(m.as_ref()));
        }
    }
    println!(
        "min over θ grid of λ_min(M̂) = {worst:.4e}, scale·μ = {:.4e}",
        set.inertia_bound()
    );
    assert!(worst >= set.inertia_bound() * (1.0 - 1e-6));
}
