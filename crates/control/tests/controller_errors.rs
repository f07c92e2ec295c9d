//! Misuse of the controller returns its error, never a panic nor a NaN
//! torque: invalid gains, a singular Jacobian (Remark 2, ERRATA E7),
//! mismatched dimensions, non-finite measurements and an initial estimate
//! outside the admissible set (ERRATA E3).

mod controller_support;

use controller_support::{
    OwnedReference, admissible_set, col, paper_controller, paper_limits, paper_phi,
};
use faer::{Col, Mat};
use selfmotion_control::{
    ControlError, Controller, EstimatorChoice, Gains, GainsBuilder, JointLimits,
};
use selfmotion_estimation::EstimationError;
use selfmotion_kinematics::{KinematicsError, PlanarTask, PlanarTaskMap};
use selfmotion_model::{ModelError, PaperArm};

/// The paper's controller with its state at θ (θ̇ = 0, φ̂ = φ, Γ = I).
fn paper_at(theta: &[f64]) -> (Controller<PaperArm, PlanarTaskMap, JointLimits>, Vec<f64>) {
    let mut ctl = paper_controller(Gains::paper());
    let mut state = vec![0.0; ctl.layout().dim()];
    ctl.initial_state(
        col(theta).as_ref(),
        Col::zeros(3).as_ref(),
        paper_phi().as_ref(),
        Mat::identity(9, 9).as_ref(),
        &mut state,
    )
    .unwrap();
    (ctl, state)
}

fn reference() -> OwnedReference {
    OwnedReference::new(&[0.3, 0.4], &[0.0, 0.05], &[0.0, 0.0])
}

#[test]
fn each_invalid_gain_is_named() {
    type Setter = fn(GainsBuilder, f64) -> GainsBuilder;
    let setters: [(&str, Setter); 7] = [
        ("alpha", GainsBuilder::alpha),
        ("sigma1", GainsBuilder::sigma1),
        ("sigma2", GainsBuilder::sigma2),
        ("k_n", GainsBuilder::k_n),
        ("k_y", GainsBuilder::k_y),
        ("k_s", GainsBuilder::k_s),
        ("delta", GainsBuilder::delta),
    ];
    for (name, set) in setters {
        let bad: &[f64] = if name == "k_s" {
            &[-1e-12, -1.0, f64::NAN, f64::INFINITY]
        } else {
            &[0.0, -1.0, f64::NAN, f64::INFINITY]
        };
        for &v in bad {
            let err = set(Gains::builder(), v).build().unwrap_err();
            assert!(
                matches!(err, ControlError::InvalidGain { name: n, .. } if n == name),
                "{name} = {v}: {err:?}"
            );
        }
        // A valid value is kept as given, and the controller takes it as is
        // (a `Gains` cannot be built without `build`: its fields are private).
        let gains = set(Gains::builder(), 0.25).build().unwrap();
        assert_eq!(paper_controller(gains).gains(), gains, "{name}");
    }
    // k_s = 0 is valid (the paper's second run).
    assert!(Gains::paper().with_k_s(0.0).is_ok());
    assert_eq!(Gains::builder().build().unwrap(), Gains::paper());
    assert_eq!(Gains::default(), Gains::paper());
}

#[test]
fn singular_jacobian_is_an_error_not_nan() {
    // Stretched (θ2 = θ3 = 0) and within δ of it.
    for theta in [[0.5, 0.0, 0.0], [0.5, 1e-5, 0.0], [0.5, 0.0, 1e-5]] {
        let (mut ctl, state) = paper_at(&[0.5, 0.5, 3.3]);
        let mut dstate = vec![f64::MAX; state.len()];
        let err = ctl
            .step(
                col(&theta).as_ref(),
                Col::zeros(3).as_ref(),
                reference().as_ref(),
                &state,
                &mut dstate,
            )
            .unwrap_err();
        match err {
            ControlError::Kinematics(KinematicsError::Singular { sigma_min, delta }) => {
                assert!(
                    sigma_min < delta && delta == Gains::paper().delta(),
                    "{theta:?}"
                );
            }
            other => panic!("{theta:?}: expected Singular, got {other:?}"),
        }
        assert!(
            dstate.iter().all(|&v| v == f64::MAX),
            "dstate written on error"
        );
    }
}

#[test]
fn mismatched_dimensions_are_rejected() {
    let (mut ctl, state) = paper_at(&[0.5, 0.5, 3.3]);
    let theta = col(&[0.6, 0.7, 2.0]);
    let zero3 = Col::zeros(3);
    let r = reference();
    let mut dstate = vec![0.0; state.len()];
    let is_dimension = |e: &ControlError| {
        matches!(
            e,
            ControlError::Argument(ModelError::Dimension { .. })
                | ControlError::Estimation(EstimationError::Model(ModelError::Dimension { .. }))
        )
    };
    let short = Col::zeros(2);
    let e = ctl
        .step(
            short.as_ref(),
            zero3.as_ref(),
            r.as_ref(),
            &state,
            &mut dstate,
        )
        .unwrap_err();
    assert!(is_dimension(&e), "theta: {e:?}");
    let e = ctl
        .step(
            theta.as_ref(),
            Col::zeros(4).as_ref(),
            r.as_ref(),
            &state,
            &mut dstate,
        )
        .unwrap_err();
    assert!(is_dimension(&e), "dtheta: {e:?}");
    let wide = OwnedReference::new(&[0.3, 0.4, 0.0], &[0.0, 0.0], &[0.0, 0.0]);
    let e = ctl
        .step(
            theta.as_ref(),
            zero3.as_ref(),
            wide.as_ref(),
            &state,
            &mut dstate,
        )
        .unwrap_err();
    assert!(is_dimension(&e), "x_d: {e:?}");
    let e = ctl
        .step(
            theta.as_ref(),
            zero3.as_ref(),
            r.as_ref(),
            &state[1..],
            &mut dstate,
        )
        .unwrap_err();
    assert!(is_dimension(&e), "state: {e:?}");
    let e = ctl
        .step(
            theta.as_ref(),
            zero3.as_ref(),
            r.as_ref(),
            &state,
            &mut dstate[1..],
        )
        .unwrap_err();
    assert!(is_dimension(&e), "dstate: {e:?}");

    // Parts of different joint counts.
    let gains = Gains::paper();
    let four = PlanarTaskMap::new(&[0.4, 0.3, 0.2, 0.1], PlanarTask::Position).unwrap();
    let e = Controller::new(
        PaperArm,
        four,
        paper_limits(),
        gains,
        admissible_set(PaperArm.inertia_certificate()),
        EstimatorChoice::default(),
    )
    .err()
    .unwrap();
    assert!(is_dimension(&e), "task map with 4 joints: {e:?}");
    let task = PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position).unwrap();
    let limits4 = JointLimits::new(&[0.1; 4], &[1.0; 4]).unwrap();
    let e = Controller::new(
        PaperArm,
        task,
        limits4,
        gains,
        admissible_set(PaperArm.inertia_certificate()),
        EstimatorChoice::default(),
    )
    .err()
    .unwrap();
    assert!(is_dimension(&e), "sub-task with 4 joints: {e:?}");
}

#[test]
fn non_finite_measurements_are_rejected() {
    let (mut ctl, state) = paper_at(&[0.5, 0.5, 3.3]);
    let mut dstate = vec![0.0; state.len()];
    let good = [0.6, 0.7, 2.0];
    for bad in [f64::NAN, f64::INFINITY] {
        for i in 0..3 {
            let mut t = good;
            t[i] = bad;
            for (theta, dtheta) in [(col(&t), Col::zeros(3)), (col(&good), col(&t))] {
                let e = ctl
                    .step(
                        theta.as_ref(),
                        dtheta.as_ref(),
                        reference().as_ref(),
                        &state,
                        &mut dstate,
                    )
                    .unwrap_err();
                assert!(
                    matches!(e, ControlError::Argument(ModelError::NonFinite { index, .. }) if index == i),
                    "{t:?}: {e:?}"
                );
            }
        }
        let r = OwnedReference::new(&[0.3, bad], &[0.0, 0.0], &[0.0, 0.0]);
        let e = ctl
            .step(
                col(&good).as_ref(),
                Col::zeros(3).as_ref(),
                r.as_ref(),
                &state,
                &mut dstate,
            )
            .unwrap_err();
        assert!(
            matches!(e, ControlError::Argument(ModelError::NonFinite { .. })),
            "x_d: {e:?}"
        );
    }
}

#[test]
fn initial_estimate_outside_the_admissible_set_is_rejected() {
    let mut ctl = paper_controller(Gains::paper());
    let mut state = vec![0.0; ctl.layout().dim()];
    let theta0 = col(&[0.5, 0.5, 3.3]);
    // The paper's φ̂(t0) = 0 (ERRATA E3) and a negative φ3.
    let mut negative = paper_phi();
    negative[2] = -0.01;
    for phi_hat0 in [Col::zeros(9), negative] {
        let e = ctl
            .initial_state(
                theta0.as_ref(),
                Col::zeros(3).as_ref(),
                phi_hat0.as_ref(),
                Mat::identity(9, 9).as_ref(),
                &mut state,
            )
            .unwrap_err();
        // Both make the certificate block K₀ indefinite, where the constraint
        // h = 1/tr(K₀⁻¹) − μ is not even defined.
        assert!(
            matches!(
                e,
                ControlError::Estimation(EstimationError::BlockNotPositiveDefinite {
                    block: 0,
                    ..
                })
            ),
            "{e:?}"
        );
    }
    // Inside the positive definite cone but below the margin: h < 0.
    let tenth = &paper_phi() * faer::Scale(0.1);
    let e = ctl
        .initial_state(
            theta0.as_ref(),
            Col::zeros(3).as_ref(),
            tenth.as_ref(),
            Mat::identity(9, 9).as_ref(),
            &mut state,
        )
        .unwrap_err();
    assert!(
        matches!(e, ControlError::Estimation(EstimationError::OutsideAdmissibleSet { h }) if h < 0.0),
        "{e:?}"
    );
}
