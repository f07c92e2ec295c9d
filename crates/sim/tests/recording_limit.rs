//! Regression (issue 12, "Bounded resources"): `simulate` with a sample
//! interval of 1e-300 s allocated until the machine killed it. The number of
//! samples is now checked against `MAX_RECORDED_VALUES` before anything is
//! allocated.

use selfmotion_sim::paper::{PaperOptions, paper_loop};
use selfmotion_sim::{
    Dopri5Options, MAX_RECORDED_VALUES, SimError, column_names, recording_samples, simulate,
};

#[test]
fn the_sample_count_is_checked_against_the_limit_at_its_boundary() {
    let per_sample = MAX_RECORDED_VALUES / 10;
    // t = 0, 1, …, 9: ten samples fit exactly, eleven do not.
    assert_eq!(recording_samples(0.0, 9.0, 1.0, per_sample), Ok(10));
    assert_eq!(
        recording_samples(0.0, 10.0, 1.0, per_sample),
        Err(SimError::TooManySamples {
            samples: 11.0,
            values_per_sample: per_sample,
            limit: 10,
        })
    );
    // The grid's own rule: a last time within 1e-12 of t1 counts.
    assert_eq!(recording_samples(0.0, 1.0, 0.1, 1), Ok(11));
    assert!(matches!(
        recording_samples(0.0, 1.0, 1e-300, 1),
        Err(SimError::TooManySamples { samples, .. }) if samples > 1e299
    ));
    assert!(matches!(
        recording_samples(0.0, 1.0, 0.0, 1),
        Err(SimError::InvalidSampleInterval { .. })
    ));
    assert!(matches!(
        recording_samples(1.0, 1.0, 0.1, 1),
        Err(SimError::InvalidTimeSpan { .. })
    ));
}

#[test]
fn simulate_refuses_a_tiny_sample_interval_before_allocating() {
    let (mut closed_loop, y0) = paper_loop(&PaperOptions::default()).unwrap();
    let c = closed_loop.controller();
    let per_sample =
        closed_loop.layout().dim() + column_names(c.dof(), c.task_dim(), c.num_parameters()).len();
    let options = Dopri5Options::default();
    let start = std::time::Instant::now();
    let err = simulate(&mut closed_loop, &y0, 0.0, 1.0, 1e-300, options).unwrap_err();
    assert!(start.elapsed().as_secs_f64() < 5.0);
    match err {
        SimError::TooManySamples {
            samples,
            values_per_sample,
            limit,
        } => {
            assert!(samples > 1e299);
            assert_eq!(values_per_sample, per_sample);
            assert_eq!(limit, MAX_RECORDED_VALUES / per_sample);
        }
        other => panic!("expected TooManySamples, got {other}"),
    }
    // Just past the limit is refused too, and the message says what to change.
    let dt = 1.0 / (MAX_RECORDED_VALUES / per_sample) as f64;
    let err = simulate(&mut closed_loop, &y0, 0.0, 1.0, dt, options).unwrap_err();
    assert!(matches!(err, SimError::TooManySamples { .. }), "{err}");
    assert!(
        err.to_string().contains("exceed the recording limit"),
        "{err}"
    );
    println!("paper loop: {per_sample} values per sample");
}
