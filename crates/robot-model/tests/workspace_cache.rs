//! Models that cache per-`θ` terms in their workspace give, with one
//! workspace reused across changing states, the bits of a fresh workspace
//! per call: the cache is keyed on the bits of `θ` and nothing else.

use faer::{Col, Mat};
use proptest::prelude::*;
use selfmotion_model::chain::SerialChain;
use selfmotion_model::{ChainDynamics, Dynamics, Friction, PaperArm, PlanarArm, PlanarLink, Plane};

/// Every output of `model` at `(θ, θ̇, v, φ)` with the workspace `ws`.
fn outputs<D: Dynamics>(
    model: &D,
    ws: &mut D::Workspace,
    theta: &Col<f64>,
    dtheta: &Col<f64>,
    v: &Col<f64>,
    phi: &Col<f64>,
) -> Vec<Mat<f64>> {
    let (n, p) = (model.dof(), model.num_parameters());
    let mut out = vec![Mat::zeros(n, p), Mat::zeros(n, p), Mat::zeros(n, p)];
    model
        .inertia_regressor(ws, theta.as_ref(), v.as_ref(), out[0].as_mut())
        .unwrap();
    model
        .nonlinear_regressor(ws, theta.as_ref(), dtheta.as_ref(), out[1].as_mut())
        .unwrap();
    model
        .inertia_rate_regressor(
            ws,
            theta.as_ref(),
            dtheta.as_ref(),
            v.as_ref(),
            out[2].as_mut(),
        )
        .unwrap();
    let mut m = Mat::zeros(n, n);
    model
        .inertia(ws, theta.as_ref(), phi.as_ref(), m.as_mut())
        .unwrap();
    let mut mdot = Mat::zeros(n, n);
    model
        .inertia_rate(
            ws,
            theta.as_ref(),
            dtheta.as_ref(),
            phi.as_ref(),
            mdot.as_mut(),
        )
        .unwrap();
    let mut nl = Col::zeros(n);
    model
        .nonlinear(
            ws,
            theta.as_ref(),
            dtheta.as_ref(),
            phi.as_ref(),
            nl.as_mut(),
        )
        .unwrap();
    out.extend([m, mdot, nl.as_mat().to_owned()]);
    out
}

proptest! {
    /// A sequence of states (with repeats, and `+0.0` against `−0.0`) through
    /// one paper-arm workspace matches fresh workspaces bit for bit.
    #[test]
    fn paper_arm_cache_is_exact(
        states in prop::collection::vec(
            (prop::array::uniform3(-4.0f64..4.0), prop::array::uniform3(-3.0f64..3.0), 0usize..3),
            1..8,
        )
    ) {
        let arm = PaperArm;
        let phi = PaperArm::printed_parameters();
        let mut shared = arm.workspace();
        for (k, (theta, dtheta, repeat)) in states.iter().enumerate() {
            let mut theta = Col::from_fn(3, |i| theta[i]);
            if k % 3 == 2 {
                theta[1] = if k % 2 == 0 { 0.0 } else { -0.0 };
            }
            let dtheta = Col::from_fn(3, |i| dtheta[i]);
            let v = Col::from_fn(3, |i| dtheta[(i + 1) % 3] - 0.5);
            for _ in 0..=*repeat {
                let reused = outputs(&arm, &mut shared, &theta, &dtheta, &v, &phi);
                let fresh = outputs(&arm, &mut arm.workspace(), &theta, &dtheta, &v, &phi);
                for (a, b) in reused.iter().zip(&fresh) {
                    prop_assert_eq!(a, b);
                }
            }
        }
    }
}

proptest! {
    /// The same for a 7-link planar arm, horizontal and vertical, with each
    /// state followed by the first one again.
    #[test]
    fn planar_arm_cache_is_exact(
        vertical in any::<bool>(),
        states in prop::collection::vec(
            (prop::array::uniform7(-4.0f64..4.0), prop::array::uniform7(-3.0f64..3.0), 0usize..3),
            1..6,
        )
    ) {
        let links: Vec<PlanarLink> = (0..7)
            .map(|k| PlanarLink {
                length: 0.4 - 0.03 * k as f64,
                mass: 2.0 - 0.2 * k as f64,
                com: 0.15,
                inertia: 0.05,
                friction: 0.1,
            })
            .collect();
        let plane = if vertical { Plane::Vertical { gravity: 9.81 } } else { Plane::Horizontal };
        let arm = PlanarArm::new(&links, plane).unwrap();
        let phi = arm.parameters();
        let mut shared = arm.workspace();
        let first = (states[0].0, states[0].1);
        for (theta, dtheta, repeat) in &states {
            for ((theta, dtheta), repeat) in [((theta, dtheta), *repeat), ((&first.0, &first.1), 0)] {
                let theta = Col::from_fn(7, |i| theta[i]);
                let dtheta = Col::from_fn(7, |i| dtheta[i]);
                let v = Col::from_fn(7, |i| dtheta[(i + 2) % 7] - 0.5);
                for _ in 0..=repeat {
                    let reused = outputs(&arm, &mut shared, &theta, &dtheta, &v, &phi);
                    let fresh = outputs(&arm, &mut arm.workspace(), &theta, &dtheta, &v, &phi);
                    prop_assert_eq!(&reused, &fresh);
                }
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(32))]

    /// The same for the shipped Panda (spatial chain: poses cached in both
    /// the `f64` and the dual-number frames, the latter keyed on `θ` and `θ̇`).
    /// Each state is followed by the same `θ` with another `θ̇`, then by the
    /// first state again.
    #[test]
    fn chain_cache_is_exact(
        states in prop::collection::vec(
            (prop::array::uniform7(-2.5f64..2.5), prop::array::uniform7(-2.0f64..2.0), 0usize..2),
            1..4,
        )
    ) {
        let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/panda.urdf");
        let chain = SerialChain::from_urdf_file(urdf, "panda_tool").unwrap();
        let model = ChainDynamics::new(chain, Friction::Viscous).unwrap();
        let phi = model.parameters();
        let mut shared = model.workspace();
        let first = (states[0].0, states[0].1);
        for (theta, dtheta, repeat) in &states {
            let other_rate = dtheta.map(|w| 0.5 - w);
            for ((theta, dtheta), repeat) in [
                ((theta, dtheta), *repeat),
                ((theta, &other_rate), 0),
                ((&first.0, &first.1), 0),
            ] {
                let theta = Col::from_fn(7, |i| theta[i]);
                let dtheta = Col::from_fn(7, |i| dtheta[i]);
                let v = Col::from_fn(7, |i| dtheta[(i + 3) % 7] + 0.25);
                for _ in 0..=repeat {
                    let reused = outputs(&model, &mut shared, &theta, &dtheta, &v, &phi);
                    let fresh = outputs(&model, &mut model.workspace(), &theta, &dtheta, &v, &phi);
                    prop_assert_eq!(&reused, &fresh);
                }
            }
        }
    }
}
