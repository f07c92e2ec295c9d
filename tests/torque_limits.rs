//! Saturating drives (`ClosedLoop::with_torque_limits`): the plant receives the
//! controller's torque clamped to its limits, and the filtered torque (32)
//! filters the clamped torque. The estimator's identities then still hold
//! exactly: (A3) τ_f = Y_f φ, and with it z = M̂⁻¹ Y_f φ̃ and the Lyapunov
//! balance (C3) while the projection is inactive, although the task-space
//! identities (45) and (D5), which assume the law's torque is applied, do not.

// The task-space identity checks of the shared module do not apply here.
#[allow(dead_code)]
mod closed_loop_common;

use closed_loop_common as common;
use selfmotion::sim::InitialEstimate;
use selfmotion::sim::paper::{PaperOptions, paper_loop};
use selfmotion::sim::simulate;

/// Limits (N·m) below the peak torques of the run without limits (4.2, 3.6 and
/// 2.7 N·m over [0, 3] s), so the drives saturate during its transient.
const LIMITS: [f64; 3] = [2.0, 2.0, 1.5];
const T1: f64 = 3.0;
const DT: f64 = 0.002;

#[test]
fn estimator_identities_hold_with_saturating_drives() {
    let options = PaperOptions {
        initial_estimate: InitialEstimate::Fraction(0.9),
        ..PaperOptions::default()
    };
    let (closed_loop, y0) = paper_loop(&options).unwrap();
    let mut closed_loop = closed_loop.with_torque_limits(&LIMITS).unwrap();
    let run = simulate(&mut closed_loop, &y0, 0.0, T1, DT, common::options()).unwrap();
    assert!(run.completed(), "{:?}", run.failure);
    let taus = common::vectors(&run.table, "tau", 3);
    let mut saturated = 0;
    for tau in &taus {
        for i in 0..3 {
            assert!(
                tau[i].abs() <= LIMITS[i],
                "|τ{}| = {} > {}",
                i + 1,
                tau[i].abs(),
                LIMITS[i]
            );
        }
        saturated += usize::from((0..3).any(|i| tau[i].abs() == LIMITS[i]));
    }
    let share = saturated as f64 / taus.len() as f64;
    eprintln!("a drive saturated at {:.0} % of the samples", 100.0 * share);
    assert!(share > 0.1, "the limits must bind: {share}");
    common::assert_filter_identity("saturated", &run, 3);
    let longest = common::assert_lyapunov_balance("saturated", &run);
    assert!(longest > 0.1 * T1, "(C3) checked over {longest} s only");
}

#[test]
fn bad_torque_limits_are_errors() {
    let options = PaperOptions::default();
    for limits in [
        vec![1.0, 1.0],
        vec![1.0, 0.0, 1.0],
        vec![1.0, f64::NAN, 1.0],
    ] {
        let (closed_loop, _) = paper_loop(&options).unwrap();
        assert!(
            closed_loop.with_torque_limits(&limits).is_err(),
            "{limits:?}"
        );
    }
}
