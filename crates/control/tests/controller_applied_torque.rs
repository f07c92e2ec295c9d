//! `Controller::step_with_applied_torque`: the loop applied a torque other
//! than the law's own (a zero-order hold, saturation). Only the filtered
//! torque's rate changes, by `α (τ_applied − τ)` (eq. 32); with the law's own
//! torque it is `step` exactly.

mod controller_support;

use controller_support::{OwnedReference, col, paper_controller, paper_phi};
use faer::Mat;
use selfmotion_control::{ControlError, Gains};
use selfmotion_model::ModelError;

#[test]
fn only_the_filtered_torque_rate_changes_by_alpha_times_the_difference() {
    let gains = Gains::paper();
    let mut ctl = paper_controller(gains);
    let mut state = vec![0.0; ctl.layout().dim()];
    let (theta, dtheta) = (col(&[0.7, 0.8, 3.0]), col(&[0.1, -0.2, 0.3]));
    let phi_hat = &paper_phi() * faer::Scale(0.9);
    ctl.initial_state(
        theta.as_ref(),
        dtheta.as_ref(),
        phi_hat.as_ref(),
        Mat::identity(9, 9).as_ref(),
        &mut state,
    )
    .unwrap();
    let reference = OwnedReference::new(&[0.3, 0.5], &[0.01, -0.02], &[0.0, 0.001]);
    let mut own = vec![0.0; state.len()];
    ctl.step(
        theta.as_ref(),
        dtheta.as_ref(),
        reference.as_ref(),
        &state,
        &mut own,
    )
    .unwrap();
    let tau = ctl.torque().to_owned();

    let mut same = vec![0.0; state.len()];
    ctl.step_with_applied_torque(
        theta.as_ref(),
        dtheta.as_ref(),
        reference.as_ref(),
        &state,
        &mut same,
        tau.as_ref(),
    )
    .unwrap();
    assert_eq!(own, same);

    let applied = col(&[tau[0] + 1.0, tau[1] - 0.5, tau[2] + 0.25]);
    let mut held = vec![0.0; state.len()];
    ctl.step_with_applied_torque(
        theta.as_ref(),
        dtheta.as_ref(),
        reference.as_ref(),
        &state,
        &mut held,
        applied.as_ref(),
    )
    .unwrap();
    // The law's torque is unchanged; so is every rate but τ̇_f's.
    assert_eq!(ctl.torque().to_owned(), tau);
    let filtered = ctl.estimator().layout().filtered_torque();
    for i in 0..state.len() {
        if filtered.contains(&i) {
            let k = i - filtered.start;
            let expected = own[i] + gains.alpha() * (applied[k] - tau[k]);
            assert!((held[i] - expected).abs() <= 1e-12 * expected.abs().max(1.0));
        } else {
            assert_eq!(held[i], own[i], "entry {i}");
        }
    }

    let nan = col(&[f64::NAN, 0.0, 0.0]);
    let e = ctl
        .step_with_applied_torque(
            theta.as_ref(),
            dtheta.as_ref(),
            reference.as_ref(),
            &state,
            &mut held,
            nan.as_ref(),
        )
        .unwrap_err();
    assert!(
        matches!(e, ControlError::Argument(ModelError::NonFinite { .. })),
        "{e:?}"
    );
}
