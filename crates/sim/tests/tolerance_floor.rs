//! Regression (issue 12, "Runs that fail must not look successful"): a
//! relative tolerance below what `f64` resolves (`rtol = 1e-250` overflowed
//! the starting step, and the run "failed at t = inf s") is refused by the
//! options themselves, and tolerances the options accept never produce an
//! infinite time or step in an error.

use std::convert::Infallible;

use selfmotion_sim::{
    Control, Dopri5, Dopri5Options, Integrator, MIN_RTOL, OdeSystem, Output, SimError,
};

/// `q̈ = −q`, `y = [q, q̇]`.
struct Oscillator;

impl OdeSystem for Oscillator {
    type Error = Infallible;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = y[1];
        dy[1] = -y[0];
        Ok(())
    }
}

#[test]
fn tolerances_below_what_f64_resolves_are_refused_by_name() {
    let d = Dopri5Options::default();
    for (rtol, atol, name) in [
        (1e-250, 1e-253, "rtol"),
        (1e-300, 1e-3, "rtol"),
        (0.5 * MIN_RTOL, 1e-9, "rtol"),
        (1e-9, 1e-310, "atol"),
        (0.0, 0.5 * f64::MIN_POSITIVE, "atol"),
    ] {
        let options = Dopri5Options { rtol, atol, ..d };
        match options.validate() {
            Err(SimError::InvalidOption {
                name: got, value, ..
            }) => {
                assert_eq!(got, name, "rtol = {rtol:e}, atol = {atol:e}");
                assert_eq!(value, if name == "rtol" { rtol } else { atol });
            }
            other => panic!("rtol = {rtol:e}, atol = {atol:e} gave {other:?}"),
        }
        assert_eq!(Dopri5::new(2, options).err(), options.validate().err());
    }
    for (rtol, atol) in [(MIN_RTOL, 1e-9), (0.0, f64::MIN_POSITIVE), (1e-9, 1e-12)] {
        assert_eq!(Dopri5Options { rtol, atol, ..d }.validate(), Ok(()));
    }
}

#[test]
fn the_smallest_accepted_tolerances_fail_at_a_finite_time() {
    // rtol = 0 with the smallest normal atol: the plain weighted norms of the
    // starting step overflow (|y|/atol ≈ 4.5e307, squared); the run must
    // still end with a step-size or budget error at a finite time, never with
    // a time or step of inf or NaN.
    let options = Dopri5Options {
        rtol: 0.0,
        atol: f64::MIN_POSITIVE,
        max_steps: 2_000,
        ..Default::default()
    };
    let mut solver = Dopri5::new(2, options).unwrap();
    let mut samples = 0;
    let result = solver.integrate(
        &mut Oscillator,
        0.0,
        &[1.0, 0.0],
        1.0,
        Output::Grid { dt: 0.1 },
        |_, y| {
            assert!(y.iter().all(|v| v.is_finite()));
            samples += 1;
            Ok(Control::Continue)
        },
    );
    match result {
        Err(SimError::StepSizeUnderflow { t, h, h_min }) => {
            assert!(t.is_finite() && h.is_finite() && h_min.is_finite());
        }
        Err(SimError::TooManySteps { t, .. }) => assert!(t.is_finite() && t < 1.0),
        other => panic!("expected a step-size or budget error, got {other:?}"),
    }
    assert_eq!(samples, 1, "only the sample at t0");
}

#[test]
fn a_non_finite_derivative_at_t0_is_reported_at_t0_with_a_finite_step() {
    struct NanAtStart;
    impl OdeSystem for NanAtStart {
        type Error = Infallible;
        fn dim(&self) -> usize {
            1
        }
        fn rhs(&mut self, _t: f64, _y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
            dy[0] = f64::NAN;
            Ok(())
        }
    }
    let mut solver = Dopri5::new(1, Dopri5Options::default()).unwrap();
    let result = solver.integrate(&mut NanAtStart, 0.0, &[1.0], 1.0, Output::Steps, |_, _| {
        Ok(Control::Continue)
    });
    match result {
        Err(SimError::NonFiniteState { t, h }) => {
            assert_eq!(t, 0.0);
            assert_eq!(h, 0.0, "the derivative at y(t0) itself is not finite");
        }
        other => panic!("expected a non-finite state at t0, got {other:?}"),
    }
}
