//! Misuse of a `ChainDynamics` returns the right `ModelError`, and no
//! evaluation allocates after `workspace()`.

mod chain_fixtures;

use chain_fixtures::*;
use faer::{Col, Mat};
use nalgebra::Vector3;
use selfmotion_model::chain::{Joint, SerialChain};
use selfmotion_model::{ChainDynamics, Dynamics, Friction, ModelError};

fn arm() -> ChainDynamics {
    ChainDynamics::new(test_arm(), Friction::ViscousAndCoulomb { smoothing: 0.05 }).unwrap()
}

#[test]
fn bad_smoothing_and_length_scale() {
    for smoothing in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let err =
            ChainDynamics::new(test_arm(), Friction::ViscousAndCoulomb { smoothing }).unwrap_err();
        assert!(
            matches!(
                err,
                ModelError::NonPhysical {
                    what: "Coulomb friction smoothing",
                    ..
                }
            ),
            "{smoothing}: {err:?}"
        );
    }
    for scale in [0.0, -0.1, f64::NAN, f64::INFINITY] {
        let err = arm().inertia_certificate(scale).unwrap_err();
        assert!(
            matches!(
                err,
                ModelError::NonPhysical {
                    what: "certificate length scale",
                    ..
                }
            ),
            "{scale}: {err:?}"
        );
    }
}

#[test]
fn certificate_rejects_prismatic_joints() {
    let arm = test_arm();
    let mut joints = arm.joints().to_vec();
    joints[3] = Joint::prismatic("slide", joints[3].origin, Vector3::x()).unwrap();
    let chain = SerialChain::new(joints, arm.bodies().to_vec(), *arm.gravity()).unwrap();
    let model = ChainDynamics::new(chain, Friction::Viscous).unwrap();
    assert_eq!(
        model.inertia_certificate(0.1).unwrap_err(),
        ModelError::RevoluteOnly {
            operation: "chain inertia certificate",
            joint: 4
        }
    );
}

/// Every evaluation with one argument of the wrong length, or with a NaN in
/// it, or with an output of the wrong shape, returns the matching error.
#[test]
fn wrong_sizes_and_non_finite_inputs() {
    let model = arm();
    let (n, p) = (model.dof(), model.num_parameters());
    let mut ws = model.workspace();
    let good = Col::<f64>::zeros(n);
    let short = Col::<f64>::zeros(n - 1);
    let mut nan = Col::<f64>::zeros(n);
    nan[2] = f64::NAN;
    let phi = model.parameters();
    let mut phi_nan = phi.clone();
    phi_nan[5] = f64::NAN;
    let phi_short = Col::<f64>::zeros(p - 1);
    let (mut y, mut m, mut tau) = (
        Mat::<f64>::zeros(n, p),
        Mat::<f64>::zeros(n, n),
        Col::<f64>::zeros(n),
    );
    let (mut y_bad, mut m_bad, mut tau_bad) = (
        Mat::<f64>::zeros(n, p + 1),
        Mat::<f64>::zeros(n, n - 1),
        Col::<f64>::zeros(n + 1),
    );

    // (argument spoiled, result) for each method and argument.
    let dim = |r: Result<(), ModelError>| matches!(r, Err(ModelError::Dimension { .. }));
    let non_finite =
        |r: Result<(), ModelError>| matches!(r, Err(ModelError::NonFinite { index: 2 | 5, .. }));
    let g = good.as_ref();
    for (bad, check) in [
        (short.as_ref(), dim as fn(_) -> bool),
        (nan.as_ref(), non_finite),
    ] {
        assert!(check(model.regressor(&mut ws, bad, g, g, y.as_mut())));
        assert!(check(model.regressor(&mut ws, g, bad, g, y.as_mut())));
        assert!(check(model.regressor(&mut ws, g, g, bad, y.as_mut())));
        assert!(check(model.inverse_dynamics(
            &mut ws,
            bad,
            g,
            g,
            phi.as_ref(),
            tau.as_mut()
        )));
        assert!(check(model.inverse_dynamics(
            &mut ws,
            g,
            bad,
            g,
            phi.as_ref(),
            tau.as_mut()
        )));
        assert!(check(model.inverse_dynamics(
            &mut ws,
            g,
            g,
            bad,
            phi.as_ref(),
            tau.as_mut()
        )));
        assert!(check(model.inertia_regressor(&mut ws, bad, g, y.as_mut())));
        assert!(check(model.inertia_regressor(&mut ws, g, bad, y.as_mut())));
        assert!(check(model.nonlinear_regressor(
            &mut ws,
            bad,
            g,
            y.as_mut()
        )));
        assert!(check(model.nonlinear_regressor(
            &mut ws,
            g,
            bad,
            y.as_mut()
        )));
        assert!(check(model.inertia_rate_regressor(
            &mut ws,
            bad,
            g,
            g,
            y.as_mut()
        )));
        assert!(check(model.inertia_rate_regressor(
            &mut ws,
            g,
            bad,
            g,
            y.as_mut()
        )));
        assert!(check(model.inertia_rate_regressor(
            &mut ws,
            g,
            g,
            bad,
            y.as_mut()
        )));
        assert!(check(model.inertia(&mut ws, bad, phi.as_ref(), m.as_mut())));
        assert!(check(model.nonlinear(
            &mut ws,
            bad,
            g,
            phi.as_ref(),
            tau.as_mut()
        )));
        assert!(check(model.nonlinear(
            &mut ws,
            g,
            bad,
            phi.as_ref(),
            tau.as_mut()
        )));
        assert!(check(model.inertia_rate(
            &mut ws,
            bad,
            g,
            phi.as_ref(),
            m.as_mut()
        )));
        assert!(check(model.inertia_rate(
            &mut ws,
            g,
            bad,
            phi.as_ref(),
            m.as_mut()
        )));
    }
    for (bad, check) in [
        (phi_short.as_ref(), dim as fn(_) -> bool),
        (phi_nan.as_ref(), non_finite),
    ] {
        assert!(check(model.inverse_dynamics(
            &mut ws,
            g,
            g,
            g,
            bad,
            tau.as_mut()
        )));
        assert!(check(model.inertia(&mut ws, g, bad, m.as_mut())));
        assert!(check(model.nonlinear(&mut ws, g, g, bad, tau.as_mut())));
        assert!(check(model.inertia_rate(&mut ws, g, g, bad, m.as_mut())));
    }
    let phi = phi.as_ref();
    assert!(dim(model.regressor(&mut ws, g, g, g, y_bad.as_mut())));
    assert!(dim(model.inverse_dynamics(
        &mut ws,
        g,
        g,
        g,
        phi,
        tau_bad.as_mut()
    )));
    assert!(dim(model.inertia_regressor(&mut ws, g, g, y_bad.as_mut())));
    assert!(dim(model.nonlinear_regressor(
        &mut ws,
        g,
        g,
        y_bad.as_mut()
    )));
    assert!(dim(model.inertia_rate_regressor(
        &mut ws,
        g,
        g,
        g,
        y_bad.as_mut()
    )));
    assert!(dim(model.inertia(&mut ws, g, phi, m_bad.as_mut())));
    assert!(dim(model.nonlinear(&mut ws, g, g, phi, tau_bad.as_mut())));
    assert!(dim(model.inertia_rate(&mut ws, g, g, phi, m_bad.as_mut())));
}

/// After `workspace()`, none of the eight evaluations allocates.
#[test]
fn evaluations_do_not_allocate() {
    let model = arm();
    let (n, p) = (model.dof(), model.num_parameters());
    let mut ws = model.workspace();
    let th = Col::<f64>::from_fn(n, |i| 0.3 + 0.2 * i as f64);
    let dth = Col::<f64>::from_fn(n, |i| 0.5 - 0.1 * i as f64);
    let v = Col::<f64>::from_fn(n, |i| 1.0 + i as f64);
    let phi = model.parameters();
    let (th, dth, v, phi_ref) = (th.as_ref(), dth.as_ref(), v.as_ref(), phi.as_ref());
    let mut y = Mat::<f64>::zeros(n, p);
    let mut m = Mat::<f64>::zeros(n, n);
    let mut tau = Col::<f64>::zeros(n);
    let mut sum = 0.0;
    let info = allocation_counter::measure(|| {
        model.regressor(&mut ws, th, dth, v, y.as_mut()).unwrap();
        sum += y[(0, 0)];
        model
            .inverse_dynamics(&mut ws, th, dth, v, phi_ref, tau.as_mut())
            .unwrap();
        sum += tau[0];
        model.inertia_regressor(&mut ws, th, v, y.as_mut()).unwrap();
        sum += y[(0, 0)];
        model
            .nonlinear_regressor(&mut ws, th, dth, y.as_mut())
            .unwrap();
        sum += y[(0, 0)];
        model
            .inertia_rate_regressor(&mut ws, th, dth, v, y.as_mut())
            .unwrap();
        sum += y[(0, 1)];
        model.inertia(&mut ws, th, phi_ref, m.as_mut()).unwrap();
        sum += m[(0, 0)];
        model
            .nonlinear(&mut ws, th, dth, phi_ref, tau.as_mut())
            .unwrap();
        sum += tau[0];
        model
            .inertia_rate(&mut ws, th, dth, phi_ref, m.as_mut())
            .unwrap();
        sum += m[(0, 1)];
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    assert!(sum.is_finite() && sum != 0.0);
}
