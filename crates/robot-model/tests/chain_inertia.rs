//! The chain's inertia matrix by three independent routes (the regressor,
//! a world-frame CRBA, the RNEA with unit accelerations), and the chain
//! against the closed-form planar arm.

mod chain_fixtures;
mod common;

use chain_fixtures::*;
use common::*;
use faer::{Col, Mat};
use nalgebra::{Isometry3, Matrix3, Vector3};
use proptest::prelude::*;
use selfmotion_model::chain::{Joint, RigidBody, SerialChain};
use selfmotion_model::{ChainDynamics, Dynamics, Friction, PlanarArm, PlanarLink, Plane};

/// The chain of parallel z axes, links along x and gravity `−g ŷ` with the
/// planar links' data (inertia `I 1`, of which only `I_zz` acts in the plane).
fn planar_chain(links: &[PlanarLink], g: f64) -> ChainDynamics {
    let joints = links
        .iter()
        .enumerate()
        .map(|(i, link)| {
            let l = if i == 0 { 0.0 } else { links[i - 1].length };
            let mut joint =
                Joint::revolute("j", Isometry3::translation(l, 0.0, 0.0), Vector3::z()).unwrap();
            joint.damping = link.friction;
            joint
        })
        .collect();
    let bodies = links
        .iter()
        .map(|link| {
            let com = Vector3::new(link.com, 0.0, 0.0);
            RigidBody::new("link", link.mass, com, Matrix3::identity() * link.inertia).unwrap()
        })
        .collect();
    let chain = SerialChain::new(joints, bodies, Vector3::new(0.0, -g, 0.0)).unwrap();
    ChainDynamics::new(chain, Friction::Viscous).unwrap()
}

/// Asserts the three routes to `M(θ)` agree and, for physical `φ`, that it is
/// symmetric positive definite.
fn check_inertia(model: &ChainDynamics, th: &Col<f64>, phi: &Col<f64>, physical: bool) {
    let n = model.dof();
    let mut e = Eval::new(model.clone());
    let m = e.m(th.as_ref(), phi.as_ref());
    let mut from_regressor = Mat::<f64>::zeros(n, n);
    let mut from_rnea = Mat::<f64>::zeros(n, n);
    let zero = Col::<f64>::zeros(n);
    let mut ws = model.workspace();
    let bias = inverse_dynamics(
        model,
        &mut ws,
        [th.as_ref(), zero.as_ref(), zero.as_ref()],
        phi.as_ref(),
    );
    for k in 0..n {
        let e_k = unit(n, k);
        let column = e.y_m(th.as_ref(), e_k.as_ref()) * phi;
        let tau = inverse_dynamics(
            model,
            &mut ws,
            [th.as_ref(), zero.as_ref(), e_k.as_ref()],
            phi.as_ref(),
        );
        for j in 0..n {
            from_regressor[(j, k)] = column[j];
            from_rnea[(j, k)] = tau[j] - bias[j];
        }
    }
    assert_close(
        m.as_ref(),
        from_regressor.as_ref(),
        1e-11,
        "M vs Y_M(θ, e_k) φ",
    );
    assert_close(
        m.as_ref(),
        from_rnea.as_ref(),
        1e-11,
        "M vs RNEA(θ, 0, e_k) − RNEA(θ, 0, 0)",
    );
    assert_close(m.as_ref(), m.transpose(), 0.0, "M symmetric");
    if physical {
        let reference = crba(model.chain(), th.as_ref());
        assert_close(
            m.as_ref(),
            reference.as_ref(),
            1e-11,
            "M vs world-frame CRBA",
        );
        assert!(
            lambda_min(m.as_ref()) > 0.0,
            "M not positive definite: {m:?}"
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn inertia_agrees_by_three_routes(
        (model, th, phi) in dynamics(1..=8, true).prop_flat_map(|model| {
            let (n, p) = (model.dof(), model.num_parameters());
            (Just(model), vector(n, 3.2), vector(p, 3.0))
        })
    ) {
        check_inertia(&model, &th, &model.parameters(), true);
        check_inertia(&model, &th, &phi, false);
    }
}

#[test]
fn test_arm_inertia_agrees_by_three_routes() {
    let model = ChainDynamics::new(test_arm(), Friction::Viscous).unwrap();
    for th in [
        Col::zeros(7),
        col(&[0.1, -0.7, 0.3, -2.0, 0.4, 1.6, -0.5]),
        col(&[2.5, 1.2, -2.0, -0.3, 2.8, 3.5, 1.0]),
    ] {
        check_inertia(&model, &th, &model.parameters(), true);
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// A chain with parallel z axes, links along x and gravity −y is the
    /// [`PlanarArm`] on [`Plane::Vertical`] with the same link data: the two
    /// derivations (Newton–Euler on 10 parameters per body, Lagrange in
    /// closed form on 3 per link) must give the same `M(θ)` and `N(θ,θ̇)`.
    #[test]
    fn planar_chain_reproduces_planar_arm(
        (links, g, th, dth) in (prop::collection::vec(link(), 2..=7), 1.0..20.0f64)
            .prop_flat_map(|(links, g)| {
                let n = links.len();
                (Just(links), Just(g), vector(n, 3.2), vector(n, 3.0))
            })
    ) {
        let arm = PlanarArm::new(&links, Plane::Vertical { gravity: g }).unwrap();
        let model = planar_chain(&links, g);
        let (phi_a, phi_c) = (arm.parameters(), model.parameters());
        let (mut a, mut c) = (Eval::new(arm), Eval::new(model));
        assert_close(
            c.m(th.as_ref(), phi_c.as_ref()).as_ref(),
            a.m(th.as_ref(), phi_a.as_ref()).as_ref(),
            1e-11,
            "M: chain vs planar arm",
        );
        assert_close_col(
            c.nl(th.as_ref(), dth.as_ref(), phi_c.as_ref()).as_ref(),
            a.nl(th.as_ref(), dth.as_ref(), phi_a.as_ref()).as_ref(),
            1e-11,
            "N: chain vs planar arm",
        );
    }
}
