//! The admissible set and the smooth projection (Remark 4, ERRATA E6).
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::linalg::solvers::Solve;
use faer::{Col, ColRef, Mat, MatRef};
use proptest::prelude::*;
use selfmotion_estimation::Update;
use selfmotion_model::{Dynamics, PaperArm};

#[test]
fn paper_arm_constraint_values() {
    let mut set = paper_set();
    let phi = phi_true();
    let h_true = set.evaluate(phi.as_ref()).unwrap();
    let k = k0(phi.as_ref());
    let lam = lambda_min(k.as_ref());
    // h = 1/tr(K₀⁻¹) − μ, computed here by faer's dense inverse.
    let inverse = k
        .llt(faer::Side::Lower)
        .unwrap()
        .solve(Mat::<f64>::identity(3, 3));
    let trace: f64 = (0..3).map(|i| inverse[(i, i)]).sum();
    assert!((h_true - (1.0 / trace - MU)).abs() < 1e-14);
    assert!((lam - 0.0061).abs() < 5e-5, "λ_min(K₀(φ)) = {lam}");
    // H = h + μ lies between λ_min/3 and λ_min (3 eigenvalues).
    assert!(h_true + MU <= lam && h_true + MU >= lam / 3.0);
    // H is positively homogeneous of degree 1.
    let half = &phi * faer::Scale(0.5);
    assert!((set.evaluate(half.as_ref()).unwrap() + MU - 0.5 * (h_true + MU)).abs() < 1e-14);
    // The true φ lies in {h ≥ ε}, as the Lyapunov argument needs.
    assert!(h_true >= EPS);
    assert_eq!(set.boundary_weight(2.0 * EPS), 0.0);
    assert_eq!(set.boundary_weight(-EPS), 1.0);
    assert!((set.boundary_weight(0.25 * EPS) - 0.75).abs() < 1e-15);
}

/// The constraint is smooth where the two smallest eigenvalues of `K₀` meet
/// (where `λ_min` has a kink and its eigenvector jumps): the gradient is
/// continuous across the crossing, and a second difference of `h` along a
/// path through the crossing is as small as smoothness predicts.
#[test]
fn constraint_is_smooth_where_eigenvalues_cross() {
    let mut set = paper_set();
    // K₀ = [[a1−a2, b1, b2], [b1, a2−a3, b3], [b2, b3, a3]]: with b = 0 the
    // eigenvalues are the diagonal, and t moves a3 so that a2−a3 crosses a3.
    let at = |t: f64| {
        let a3 = 0.01 + t;
        Col::from_fn(9, |i| [1.0, 0.03, a3, 0.0, 0.0, 0.0, 8.0, 8.0, 8.0][i])
    };
    // At t = 0.005 the diagonal is [0.97, 0.015, 0.015]: the crossing.
    let step = 1e-5;
    let mut gradients = Vec::new();
    let mut values = Vec::new();
    for j in -2..=2 {
        values.push(set.evaluate(at(0.005 + j as f64 * step).as_ref()).unwrap());
        gradients.push(set.gradient().to_owned());
    }
    let jump = (&gradients[3] - &gradients[1]).norm_l2() / gradients[2].norm_l2();
    assert!(
        jump < 1e-2,
        "relative gradient change across the crossing {jump}"
    );
    let second = (values[3] - 2.0 * values[2] + values[1]) / (step * step);
    let lam = |t: f64| {
        let p = at(t);
        lambda_min(k0(p.as_ref()).as_ref())
    };
    let kink = (lam(0.005 + step) - 2.0 * lam(0.005) + lam(0.005 - step)) / (step * step);
    // λ_min has a kink there (second difference ~ 1/step); h does not: its
    // second derivative is that of 1/f, f = 1/0.97 + 1/(0.03 − a3) + 1/a3, at
    // a3 = 0.015 where f' = 0, i.e. −f''/f².
    assert!(kink.abs() > 1e4, "λ_min second difference {kink}");
    let (x, f) = (0.015_f64, 1.0 / 0.97 + 2.0 / 0.015);
    let expected = -(2.0 / x.powi(3) + 2.0 / (0.03 - x).powi(3)) / (f * f);
    assert!(
        (second - expected).abs() < 1e-3 * expected.abs(),
        "h second difference {second} vs {expected}"
    );
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `∇h` against a central finite difference of `h`, at random φ.
    #[test]
    fn constraint_gradient_matches_finite_difference(noise in prop::collection::vec(-0.5..0.5f64, 9)) {
        let mut set = paper_set();
        let phi = perturbed(&mut set, &noise);
        set.evaluate(phi.as_ref()).unwrap();
        let grad = set.gradient().to_owned();
        let step = 1e-7;
        for i in 0..9 {
            let mut plus = phi.clone();
            let mut minus = phi.clone();
            plus[i] += step;
            minus[i] -= step;
            let fd = (set.evaluate(plus.as_ref()).unwrap() - set.evaluate(minus.as_ref()).unwrap()) / (2.0 * step);
            prop_assert!((fd - grad[i]).abs() < 1e-6, "i = {i}: fd {fd} vs {}", grad[i]);
        }
    }

    /// Near the boundary (`h ∈ [−ε/2, 2ε]`) with random data: the projected
    /// rate never points out of S where `h ≤ 0` (`∇hᵀφ̂̇ ≥ 0`); it equals the raw
    /// update when `h ≥ ε`; it has the closed form of the module docs with
    /// `Ṙ = (1 − c)WᵀW`; and for any true φ in `{h ≥ ε}` the Lyapunov
    /// correction `φ̃ᵀR(φ̂̇ − d)` is ≥ 0.
    #[test]
    fn projection_properties(
        (theta, dtheta, noise) in joint_state(),
        shape in prop::collection::vec(-0.4..0.4f64, 9),
        target in -0.5..2.0f64,
        truth in prop::collection::vec(-0.3..0.3f64, 9),
    ) {
        let mut set = paper_set();
        let base = perturbed(&mut set, &shape);
        let phi_hat = rescale_to(&mut set, &base, target * EPS);
        let mut est = paper_estimator(1.0, Update::LeastSquares);
        let mut ws = PaperArm.workspace();
        // initial_state refuses estimates outside S; build the state at a point inside, then move φ̂.
        let mut state = generic_state(&mut est, &mut ws, &theta, &dtheta, &phi_true(), &noise);
        for i in 0..9 { state[i] = phi_hat[i]; }
        est.evaluate(&PaperArm, &mut ws, ColRef::from_slice(&theta), ColRef::from_slice(&dtheta), &state).unwrap();

        let h = est.constraint();
        prop_assert!((h - target * EPS).abs() < 1e-12);
        set.evaluate(phi_hat.as_ref()).unwrap();
        let grad = set.gradient().to_owned();
        let d = est.raw_update().to_owned();
        let rate = est.parameter_rate().to_owned();
        let r = MatRef::from_column_major_slice(&state[est.layout().gain()], 9, 9).to_owned();
        let w = est.weighted_regressor().to_owned();
        let outward = (grad.transpose() * &d) < 0.0;
        let c = set.boundary_weight(h);

        // The weight is c throughout the boundary layer (it scales Ṙ there
        // whatever the direction of d, so that Ṙ is continuous in the state);
        // only an outward d is corrected.
        prop_assert!((est.projection_weight() - c).abs() < 1e-15);
        prop_assert_eq!(est.projection_active(), h < EPS);
        if h >= EPS || !outward {
            prop_assert_eq!(&rate, &d);
        } else {
            // Closed form with Γ∇h from a dense solve.
            let gamma_grad: Col<f64> = faer::linalg::solvers::Solve::solve(&r.partial_piv_lu(), &grad);
            let expected = &d - &gamma_grad * faer::Scale(c * (grad.transpose() * &d) / (grad.transpose() * &gamma_grad));
            prop_assert!((&expected - &rate).norm_l2() <= 1e-9 * d.norm_l2().max(1e-9));
        }
        if h <= 0.0 {
            let inward = grad.transpose() * &rate;
            prop_assert!(inward >= -1e-10 * grad.norm_l2() * d.norm_l2(), "∇hᵀφ̂̇ = {inward}");
        }
        let weight = 1.0 - est.projection_weight();
        let expected_r_dot = w.transpose() * &w * faer::Scale(weight);
        prop_assert!(rel(est.gain_rate(), expected_r_dot.as_ref()) < 1e-13);

        // Lyapunov correction at a random true φ in {h ≥ ε}.
        let candidate = perturbed(&mut set, &truth);
        let h_candidate = set.evaluate(candidate.as_ref()).unwrap();
        let phi = if h_candidate >= EPS { candidate } else { rescale_to(&mut set, &candidate, EPS * (1.0 + truth[0].abs())) };
        let tilde = &phi - &phi_hat;
        let correction = tilde.transpose() * &r * (&rate - &d);
        prop_assert!(correction >= -1e-10 * (tilde.norm_l2() * r.norm_l2() * d.norm_l2()).max(1e-300), "φ̃ᵀR(φ̂̇ − d) = {correction}");
    }
}

/// On S, `M(θ;φ̂) ⪰ scale·μ·I` for every θ: check on a θ grid at boundary points.
#[test]
fn inertia_bound_holds_on_the_boundary() {
    let mut set = paper_set();
    let bound = set.inertia_bound();
    let mut ws = PaperArm.workspace();
    let mut m = Mat::zeros(3, 3);
    let mut worst = f64::INFINITY;
    for k in 0..20 {
        let shape: Vec<f64> = (0..9)
            .map(|i| 0.4 * (((k * 7 + i * 13) % 17) as f64 / 8.5 - 1.0))
            .collect();
        let base = perturbed(&mut set, &shape);
        let phi = rescale_to(&mut set, &base, 0.0);
        for a in 0..24 {
            for b in 0..24 {
                let t2 = a as f64 * std::f64::consts::TAU / 24.0;
                let t3 = b as f64 * std::f64::consts::TAU / 24.0;
                let theta = Col::from_fn(3, |i| [0.3, t2, t3][i]);
                PaperArm
                    .inertia(&mut ws, theta.as_ref(), phi.as_ref(), m.as_mut())
                    .unwrap();
                worst = worst.min(lambda_min(m.as_ref()) / bound);
            }
        }
    }
    assert!(worst >= 1.0 - 1e-9, "min λ_min(M)/(scale μ) = {worst}");
}
