//! The chain's inertia certificate: `λ_min(M(θ;φ)) ≥ scale · min_k λ_min(B_k(φ))`
//! at random configurations and physical parameters, tight on a chain built
//! to attain it, and not vacuous on the test arm.

mod chain_fixtures;
mod common;

use chain_fixtures::*;
use common::*;
use faer::{Col, ColRef, Mat};
use nalgebra::{Isometry3, Matrix3, Vector3};
use proptest::prelude::*;
use selfmotion_model::chain::{Joint, RigidBody, SerialChain};
use selfmotion_model::{ChainDynamics, Dynamics, Friction, InertiaCertificate};

/// `min_k λ_min(Σ_i φ_i A_{k,i})`.
fn certificate_margin(cert: &InertiaCertificate, phi: ColRef<'_, f64>) -> f64 {
    cert.blocks
        .iter()
        .map(|block| {
            let mut b = Mat::<f64>::zeros(4, 4);
            for (i, a) in block.iter().enumerate() {
                b += phi[i] * a;
            }
            lambda_min(b.as_ref())
        })
        .fold(f64::INFINITY, f64::min)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn certificate_bounds_the_inertia(
        (model, th, scale) in dynamics(1..=8, false).prop_flat_map(|model| {
            let n = model.dof();
            (Just(model), vector(n, 3.2), 0.02..1.0f64)
        })
    ) {
        let cert = model.inertia_certificate(scale).unwrap();
        let phi = model.parameters();
        let mu = certificate_margin(&cert, phi.as_ref());
        prop_assert!(mu > 0.0, "physical random bodies give J ≻ 0: μ = {mu:e}");
        let m = Eval::new(model).m(th.as_ref(), phi.as_ref());
        let bound = cert.scale * mu;
        prop_assert!(lambda_min(m.as_ref()) >= bound * (1.0 - 1e-12), "λ_min(M) = {} < {bound}", lambda_min(m.as_ref()));
    }
}

/// All joints at one point with parallel axes and bodies with `J = μ D`
/// (mass μ, centre of mass at the origin, second moments μℓ²) attain the
/// bound: the bodies do not translate and `M = 2μℓ² TᵀT`, whose smallest
/// eigenvalue is `2μℓ² σ_min(T)² = scale · μ`. So the bound's constant is
/// exact, for every n.
#[test]
fn certificate_bound_is_attained() {
    let (mu, ell) = (0.7, 0.3);
    for n in 1..=8 {
        let joints = (0..n)
            .map(|_| Joint::revolute("j", Isometry3::identity(), Vector3::z()).unwrap())
            .collect();
        let bodies = (0..n)
            .map(|_| {
                let inertia = Matrix3::identity() * (2.0 * mu * ell * ell);
                RigidBody::new("b", mu, Vector3::zeros(), inertia).unwrap()
            })
            .collect();
        let chain = SerialChain::new(joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap();
        let model = ChainDynamics::new(chain, Friction::Viscous).unwrap();
        let cert = model.inertia_certificate(ell).unwrap();
        let phi = model.parameters();
        let margin = certificate_margin(&cert, phi.as_ref());
        assert!((margin - mu).abs() < 1e-12, "n = {n}: μ = {margin}");
        let m = Eval::new(model).m(Col::from_fn(n, |i| 0.3 * i as f64).as_ref(), phi.as_ref());
        let (lowest, bound) = (lambda_min(m.as_ref()), cert.scale * margin);
        assert!(
            (lowest - bound).abs() < 1e-12 * bound.max(1.0),
            "n = {n}: λ_min(M) = {lowest}, bound {bound}"
        );
    }
}

/// At the test arm's true parameters the certificate gives a positive lower
/// bound on `M`, and friction parameters have zero coefficients.
#[test]
fn certificate_is_not_vacuous_on_the_test_arm() {
    let model =
        ChainDynamics::new(test_arm(), Friction::ViscousAndCoulomb { smoothing: 0.1 }).unwrap();
    let cert = model.inertia_certificate(0.1).unwrap();
    assert_eq!(cert.blocks.len(), 7);
    let phi = model.parameters();
    let mu = certificate_margin(&cert, phi.as_ref());
    assert!(
        mu > 0.0 && cert.scale * mu > 1e-4,
        "μ = {mu}, scale {}",
        cert.scale
    );
    for block in &cert.blocks {
        assert_eq!(block.len(), model.num_parameters());
        for a in &block[70..] {
            assert_eq!(max_abs(a.as_ref()), 0.0);
        }
    }
    let mut e = Eval::new(model);
    for th in [Col::zeros(7), col(&[0.1, -0.7, 0.3, -2.0, 0.4, 1.6, -0.5])] {
        assert!(lambda_min(e.m(th.as_ref(), phi.as_ref()).as_ref()) >= cert.scale * mu);
    }
}
