//! The inertia certificate: `M(θ;φ) ⪰ σ_min(T)² λ_min(K₀(φ)) I` for all θ.
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::{Col, ColRef, Mat, Side};
use proptest::prelude::*;
use selfmotion_model::{Dynamics, InertiaCertificate, PaperArm, PlanarArm};

/// Rounding allowance in the eigenvalue comparisons.
const TINY: f64 = 1e-10;

/// Checks the certificate of `model` at `(θ, φ)`:
/// - `K₀(φ)` from the certificate equals `T⁻ᵀ M(0;φ) T⁻¹` (the absolute-rate
///   kinetic-energy matrix of the stretched arm);
/// - if `λ_min(K₀) ≥ 0`, `λ_min(M(θ;φ)) ≥ scale λ_min(K₀)`;
/// - if `λ_min(K₀) < 0`, `M(0;φ)` is not positive definite (the condition is necessary).
fn check_certificate<D: Dynamics>(
    e: &mut Eval<D>,
    cert: &InertiaCertificate,
    th: ColRef<'_, f64>,
    phi: ColRef<'_, f64>,
) {
    let n = e.model.dof();
    let k0 = certificate_block(cert, phi);
    let zero = Col::<f64>::zeros(n);
    let stretched = e.m(zero.as_ref(), phi);
    assert_close(
        k0.as_ref(),
        absolute_rate_inertia(stretched.as_ref()).as_ref(),
        1e-12,
        "K0 = K(0)",
    );
    let mu = lambda_min(k0.as_ref());
    let m = e.m(th, phi);
    if mu >= 0.0 {
        let bound = cert.scale * mu;
        let lm = lambda_min(m.as_ref());
        assert!(
            lm >= bound - TINY * (1.0 + max_abs(m.as_ref())),
            "lambda_min(M) = {lm} < {bound}"
        );
    } else {
        assert!(
            lambda_min(stretched.as_ref()) < TINY,
            "K0 indefinite but M(0) positive definite"
        );
    }
}

/// The scale is `λ_min(TᵀT)` (faer's eigenvalues) and the bound is attained:
/// `φ` with `K₀ = I` gives `M(0) = TᵀT`.
fn check_scale<D: Dynamics>(
    e: &mut Eval<D>,
    cert: &InertiaCertificate,
    phi_identity: ColRef<'_, f64>,
) {
    let n = e.model.dof();
    let t = Mat::from_fn(n, n, |i, j| if i >= j { 1.0 } else { 0.0 });
    let tt = t.transpose() * &t;
    let lambda: f64 = tt.self_adjoint_eigenvalues(Side::Lower).unwrap()[0];
    assert!(
        (cert.scale - lambda).abs() < 1e-12,
        "scale {} vs {lambda}",
        cert.scale
    );
    let k0 = certificate_block(cert, phi_identity);
    assert_close(
        k0.as_ref(),
        Mat::<f64>::identity(n, n).as_ref(),
        0.0,
        "K0 = I",
    );
    let m = e.m(Col::<f64>::zeros(n).as_ref(), phi_identity);
    assert!((lambda_min(m.as_ref()) - cert.scale).abs() < 1e-12);
}

/// Random parameters: physical ones perturbed by a random relative amount
/// (`spread` 0 keeps them, larger values make many non-physical).
fn perturbed(phi: &Col<f64>, factors: &[f64]) -> Col<f64> {
    Col::from_fn(phi.nrows(), |i| phi[i] * factors[i])
}

fn factors(p: usize) -> impl Strategy<Value = Vec<f64>> {
    prop_oneof![
        prop::collection::vec(Just(1.0), p),
        prop::collection::vec(0.5..1.5f64, p),
        prop::collection::vec(-1.0..2.0f64, p),
    ]
}

proptest! {
    #[test]
    fn planar_certificate_bounds_inertia(
        (arm, th, f) in planar_arm().prop_flat_map(|arm| {
            let (n, p) = (arm.dof(), arm.num_parameters());
            (Just(arm), vector(n, 3.2), factors(p))
        })
    ) {
        let cert = arm.inertia_certificate();
        let phi = perturbed(&arm.parameters(), &f);
        let mut e = Eval::new(arm);
        check_certificate(&mut e, &cert, th.as_ref(), phi.as_ref());
    }

    #[test]
    fn paper_certificate_bounds_inertia(th in vector(3, 3.2), f in factors(9)) {
        let cert = PaperArm.inertia_certificate();
        let phi = perturbed(&PaperArm::printed_parameters(), &f);
        let mut e = Eval::new(PaperArm);
        check_certificate(&mut e, &cert, th.as_ref(), phi.as_ref());
    }

    #[test]
    fn planar_scale_is_tight(arm in planar_arm()) {
        let (n, p) = (arm.dof(), arm.num_parameters());
        let cert = arm.inertia_certificate();
        let phi = Col::from_fn(p, |i| if i < n { 1.0 } else { 0.0 });
        check_scale(&mut Eval::new(arm), &cert, phi.as_ref());
    }
}

#[test]
fn paper_scale_is_tight() {
    let phi = col(&[3.0, 2.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
    check_scale(
        &mut Eval::new(PaperArm),
        &PaperArm.inertia_certificate(),
        phi.as_ref(),
    );
}

/// At the true φ the minimum over θ of `λ_min(K(θ))` is `λ_min(K₀)` ≈ 0.0061,
/// with `K(θ) = T⁻ᵀ M(θ) T⁻¹` computed from eq. (68)'s M.
#[test]
fn paper_bound_is_attained_at_stretched_arm() {
    let phi = PaperArm::printed_parameters();
    let cert = PaperArm.inertia_certificate();
    let mu = lambda_min(certificate_block(&cert, phi.as_ref()).as_ref());
    assert!((mu - 0.0061).abs() < 5e-5, "lambda_min(K0) = {mu}");
    let mut e = Eval::new(PaperArm);
    let k = 72;
    let step = 2.0 * std::f64::consts::PI / k as f64;
    let mut min = f64::INFINITY;
    for i in 0..k {
        for j in 0..k {
            let th = col(&[0.0, i as f64 * step, j as f64 * step]);
            let kk = absolute_rate_inertia(e.m(th.as_ref(), phi.as_ref()).as_ref());
            let l = lambda_min(kk.as_ref());
            assert!(l >= mu - 1e-12, "K(theta) below K0 bound: {l} < {mu}");
            min = min.min(l);
        }
    }
    // The grid contains θ = 0, where K = K₀.
    assert!((min - mu).abs() < 1e-12, "grid min {min} vs {mu}");
}

/// Certificates have one coefficient matrix per parameter, all n×n symmetric.
#[test]
fn certificate_shapes() {
    let arm: PlanarArm = PaperArm.to_planar_arm();
    for (cert, n, p) in [
        (arm.inertia_certificate(), 3, 8),
        (PaperArm.inertia_certificate(), 3, 9),
    ] {
        assert_eq!(cert.blocks.len(), 1);
        assert_eq!(cert.blocks[0].len(), p);
        for a in &cert.blocks[0] {
            assert_eq!((a.nrows(), a.ncols()), (n, n));
            assert_close(a.as_ref(), a.transpose(), 0.0, "symmetric");
        }
    }
}
