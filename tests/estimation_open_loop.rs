//! The estimator integrated alongside the paper's arm driven open loop by a
//! smooth exciting torque: (A3), (C3), convergence, and the projection.
#![allow(non_snake_case)]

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
            &mut PaperArm.workspace(),
            ColRef::from_slice(&y[0..3]),
            ColRef::from_slice(&y[3..6]),
            &y[6..6 + d],
        )
        .unwrap();
}

/// `R φ̃` at a sample (`R = Γ⁻¹`, `φ̃ = φ − φ̂`).
fn information_times_error(sys: &OpenLoop, y: &[f64]) -> Col<f64> {
    let layout = sys.est.layout();
    let (parameters, information) = (layout.parameters(), layout.gain());
    let r = MatRef::from_column_major_slice(&y[6 + information.start..6 + information.end], 9, 9);
    let phi_hat = ColRef::from_slice(&y[6 + parameters.start..6 + parameters.end]);
    r * (&sys.phi - phi_hat)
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

/// (C3) on a run in which the projection never acts, and with it the least-
/// squares identity `R(t) φ̃(t) = R(0) φ̃(0)`: `d/dt(Rφ̃) = Ṙφ̃ − Rφ̂̇ =
/// WᵀWφ̃ − WᵀWφ̃ = 0` by eqs. (46)–(47) with `z = Wφ̃` (34).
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
    let initial = information_times_error(&sys, &samples[0].1);
    let (mut worst, mut drift) = (0.0_f64, 0.0_f64);
    for (t, y) in &samples {
        evaluate_at(&mut sys, y);
        assert!(
            sys.est.constraint() >= EPS,
            "t = {t}: h = {} < ε, the projection may act",
            sys.est.constraint()
        );
        let v = sys.est.v1(&y[6..6 + d], phi_true().as_ref()).unwrap();
        worst = worst.max((v0 - v - 0.5 * y[6 + d]).abs());
        let change = (information_times_error(&sys, y) - &initial).norm_l2() / initial.norm_l2();
        drift = drift.max(change);
    }
    println!("max over samples of |R φ̃ − R(0) φ̃(0)| / |R(0) φ̃(0)| = {drift:.2e}");
    assert!(drift < 1e-6, "R φ̃ drifted by {drift:e}");
    let (_, last) = samples.last().unwrap();
    let drop = v0 - sys.est.v1(&last[6..6 + d], phi_true().as_ref()).unwrap();
    println!(
        "V1(0) = {v0:.4e}, V1(0) - V1(10) = {drop:.4e}, max |V1(0) - V1(t) - ½∫zᵀz| = {worst:.2e}"
    );
    assert!(drop > 0.1 * v0, "V1 should decrease substantially");
    assert!(worst < 1e-6 * v0);
}

/// Least squares from ½φ on consistent data: the error falls at every 10 s
/// checkpoint and ends below 3 % after 40 s; the gradient law (constant
/// `Γ = Γ(0) = I`) on the same data is printed beside it and must end at least
/// twice as far off. The projection acts during the early transient (the
/// estimate overshoots into the boundary layer), which is reported.
#[test]
fn least_squares_converges_gradient_law_beside_it() {
    let t1 = 40.0;
    let phi = phi_true();
    let err = |y: &[f64]| (ColRef::from_slice(&y[6..15]) - &phi).norm_l2() / phi.norm_l2();
    let mut errors = Vec::new();
    for update in [Update::LeastSquares, Update::Gradient] {
        let (mut sys, samples) = run(1.0, update, &phi * faer::Scale(0.5), 1.0, t1, 1e-8);
        let mut checkpoints = Vec::new();
        let mut active = 0;
        for (t, y) in &samples {
            evaluate_at(&mut sys, y);
            active += usize::from(sys.est.projection_active());
            let on_checkpoint = (t % 10.0).abs() < 1e-9 || (t % 10.0 - 10.0).abs() < 1e-9;
            if on_checkpoint {
                println!(
                    "{update:?}: t = {t:5.1} s, |phi_hat - phi| / |phi| = {:.3e}",
                    err(y)
                );
                if *t > 0.0 {
                    checkpoints.push(err(y));
                }
            }
        }
        println!(
            "{update:?}: projection active at {active} of {} samples",
            samples.len()
        );
        assert!(
            checkpoints.windows(2).all(|w| w[1] < w[0]),
            "{update:?}: the error must fall at every 10 s checkpoint: {checkpoints:?}"
        );
        errors.push(err(&samples.last().unwrap().1));
    }
    // Measured (rtol 1e-8): least squares 6.5 %, 3.5 %, 2.7 %, 2.2 % at 10, 20,
    // 30, 40 s; the gradient law 11 %, 8.2 %, 6.9 %, 5.6 %.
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

/// The projection under inconsistent data: the estimator is fed 5 % of the
/// applied torque, so least squares pulls φ̂ towards 0.05 φ, outside S
/// (`h(0.05φ) < 0`), and φ̂ is driven against the boundary for 20 s. At every
/// sample φ̂ stays in S (to integration tolerance), `λ_min(K₀(φ̂)) ≥ h + μ`, and
/// `M̂ = M(θ;φ̂)` is positive definite with `λ_min(M̂(θ)) ≥ scale·λ_min(K₀(φ̂))
/// ≥ scale·μ` on a grid of configurations: M̂ stays invertible for every θ,
/// not only along the path.
#[test]
fn projection_keeps_estimate_in_s_under_inconsistent_data() {
    let (mut sys, samples) = run(1.0, Update::LeastSquares, phi_true(), 0.05, 20.0, 1e-8);
    let mut set = AdmissibleSet::new(PaperArm.inertia_certificate(), MU, EPS).unwrap();
    let certificate = PaperArm.inertia_certificate();
    let scale = set.scale();
    let (mut lowest, mut active, mut worst_ratio) = (f64::INFINITY, 0, f64::INFINITY);
    let mut m = Mat::zeros(3, 3);
    let grid = 12;
    for (_, y) in &samples {
        let phi_hat = ColRef::from_slice(&y[6..15]);
        let h = set.evaluate(phi_hat).unwrap();
        lowest = lowest.min(h);
        let mut k0 = Mat::<f64>::zeros(3, 3);
        for (i, a) in certificate.blocks[0].iter().enumerate() {
            k0 += a * faer::Scale(phi_hat[i]);
        }
        let lam_k0 = lambda_min(k0.as_ref());
        assert!(
            lam_k0 >= h + MU - 1e-15,
            "λ_min(K₀) = {lam_k0} < h + μ = {}",
            h + MU
        );
        evaluate_at(&mut sys, y);
        if !sys.est.projection_active() {
            continue;
        }
        active += 1;
        for a in 0..grid {
            for b in 0..grid {
                let angle = |k: usize| k as f64 / grid as f64 * std::f64::consts::TAU;
                let theta = Col::from_fn(3, |i| [0.0, angle(a), angle(b)][i]);
                PaperArm
                    .inertia(
                        &mut PaperArm.workspace(),
                        theta.as_ref(),
                        phi_hat,
                        m.as_mut(),
                    )
                    .unwrap();
                worst_ratio = worst_ratio.min(lambda_min(m.as_ref()) / (scale * lam_k0));
            }
        }
    }
    println!(
        "min over samples of h(φ̂) = {lowest:.3e}; projection active at {active} of {} samples; \
         min over active samples and a {grid}x{grid} θ grid of λ_min(M̂)/(scale·λ_min(K₀(φ̂))) = {worst_ratio:.4}",
        samples.len()
    );
    assert!(
        active > samples.len() / 2,
        "the run must drive φ̂ onto the boundary"
    );
    // DOPRI5 at rtol 1e-8 on |φ̂| ~ 10 leaves h within 1e-7 of S.
    assert!(lowest >= -1e-7, "h = {lowest:e}");
    assert!(
        worst_ratio >= 1.0 - 1e-9,
        "certificate violated: {worst_ratio}"
    );
}
