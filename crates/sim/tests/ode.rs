//! Integrators against ODEs with known solutions: accuracy, convergence order,
//! dense output, the sample grid, statistics, error paths and allocation.

use std::convert::Infallible;

use proptest::prelude::*;
use selfmotion_sim::{
    Control, Dopri5, Dopri5Options, Integrator, OdeSystem, Output, Rk4, SimError, StepController,
};

mod common;

use common::*;

#[test]
fn dopri5_matches_known_solutions_on_the_sample_grid() {
    let grid = Output::Grid { dt: 0.1 };
    let mut solver = Dopri5::new(3, tight()).unwrap();
    let lambdas = vec![0.5, 2.0, 7.0];
    let (s, r) = run(
        &mut solver,
        &mut Decay(lambdas.clone()),
        0.0,
        &[1.0, -2.0, 3.0],
        5.0,
        grid,
    );
    r.unwrap();
    let exact = |t: f64| {
        let y0 = [1.0, -2.0, 3.0];
        (0..3).map(|i| y0[i] * (-lambdas[i] * t).exp()).collect()
    };
    assert!(max_error(&s, exact) < 1e-9);

    let mut solver = Dopri5::new(2, tight()).unwrap();
    let (s, r) = run(
        &mut solver,
        &mut Oscillator(3.0),
        0.0,
        &[1.0, 0.0],
        10.0,
        grid,
    );
    r.unwrap();
    assert!(max_error(&s, |t| oscillator_exact(3.0, t).to_vec()) < 1e-8);

    let mut solver = Dopri5::new(1, tight()).unwrap();
    let (s, r) = run(&mut solver, &mut Riccati, 0.0, &[1.0], 10.0, grid);
    r.unwrap();
    assert!(max_error(&s, |t| vec![1.0 / (1.0 + t * t)]) < 1e-9);

    let (s, r) = run(&mut solver, &mut Logistic(2.0), 0.0, &[0.01], 10.0, grid);
    r.unwrap();
    assert!(max_error(&s, |t| vec![logistic_exact(2.0, 0.01, t)]) < 1e-9);
}

#[test]
fn dopri5_global_error_decreases_with_tolerance() {
    let mut errors = Vec::new();
    for tol in [1e-3, 1e-5, 1e-7, 1e-9, 1e-11] {
        let options = Dopri5Options {
            rtol: tol,
            atol: tol,
            ..Default::default()
        };
        let mut solver = Dopri5::new(2, options).unwrap();
        let (s, r) = run(
            &mut solver,
            &mut Oscillator(1.0),
            0.0,
            &[1.0, 0.0],
            20.0,
            Output::Steps,
        );
        r.unwrap();
        errors.push(max_error(&s, |t| oscillator_exact(1.0, t).to_vec()));
    }
    // Two decades of tolerance buy at least one decade of accuracy.
    for w in errors.windows(2) {
        assert!(w[1] < w[0] / 10.0, "errors {errors:?}");
    }
}

#[test]
fn both_step_controllers_meet_the_tolerance() {
    for controller in [
        StepController::Integral,
        StepController::ProportionalIntegral { beta: 0.04 },
        StepController::ProportionalIntegral { beta: 0.1 },
    ] {
        let options = Dopri5Options {
            rtol: 1e-8,
            atol: 1e-8,
            controller,
            ..Default::default()
        };
        let mut solver = Dopri5::new(1, options).unwrap();
        let (s, r) = run(
            &mut solver,
            &mut Logistic(5.0),
            0.0,
            &[1e-3],
            8.0,
            Output::Steps,
        );
        r.unwrap();
        assert!(max_error(&s, |t| vec![logistic_exact(5.0, 1e-3, t)]) < 1e-6);
    }
}

/// Errors at `t1` and at interior dense-output samples for fixed steps `T/N`.
fn fixed_step_errors<I: Integrator>(
    make: impl Fn(f64) -> I,
    dense_dt: Option<f64>,
) -> (Vec<f64>, Vec<f64>) {
    let (t1, omega) = (4.0, 1.5);
    let mut hs = Vec::new();
    let mut errors = Vec::new();
    for n in [20, 40, 80, 160] {
        let h = t1 / n as f64;
        let mut solver = make(h);
        let output = dense_dt.map_or(Output::Steps, |dt| Output::Grid { dt });
        let (s, r) = run(
            &mut solver,
            &mut Oscillator(omega),
            0.0,
            &[1.0, 0.0],
            t1,
            output,
        );
        r.unwrap();
        // Skip t0, where every method is exact.
        let interior: Samples = s.into_iter().skip(1).collect();
        hs.push(h);
        errors.push(max_error(&interior, |t| {
            oscillator_exact(omega, t).to_vec()
        }));
    }
    (hs, errors)
}

fn fixed_dopri5(h: f64) -> Dopri5 {
    let options = Dopri5Options {
        fixed_step: Some(h),
        ..Default::default()
    };
    Dopri5::new(2, options).unwrap()
}

#[test]
fn dopri5_with_fixed_steps_converges_with_order_5() {
    let (h, e) = fixed_step_errors(fixed_dopri5, None);
    let order = fitted_order(&h, &e);
    assert!((order - 5.0).abs() < 0.25, "order {order}, errors {e:?}");
}

#[test]
fn dopri5_dense_output_converges_between_the_steps() {
    // Samples every 0.37 s fall at varying fractions θ of the steps (h = 0.2 … 0.025).
    let (h, e) = fixed_step_errors(fixed_dopri5, Some(0.37));
    let order = fitted_order(&h, &e);
    // The 4th-order continuous extension has local error O(h⁵), not accumulated:
    // the samples converge like the steps themselves, at least as fast as h^4.5.
    assert!(order > 4.5, "order {order}, errors {e:?}");
}

#[test]
fn rk4_converges_with_order_4() {
    let (h, e) = fixed_step_errors(|h| Rk4::new(2, h).unwrap(), None);
    let order = fitted_order(&h, &e);
    assert!((order - 4.0).abs() < 0.2, "order {order}, errors {e:?}");
}

#[test]
fn dense_samples_are_as_accurate_as_the_steps() {
    let options = Dopri5Options {
        rtol: 1e-7,
        atol: 1e-7,
        ..Default::default()
    };
    let exact = |t: f64| vec![1.0 / (1.0 + t * t)];
    let mut solver = Dopri5::new(1, options).unwrap();
    let (steps, r) = run(&mut solver, &mut Riccati, 0.0, &[1.0], 20.0, Output::Steps);
    r.unwrap();
    let (dense, r) = run(
        &mut solver,
        &mut Riccati,
        0.0,
        &[1.0],
        20.0,
        Output::Grid { dt: 0.01 },
    );
    r.unwrap();
    // Many samples per step: the samples come from the dense output, not from steps.
    assert!(dense.len() > 10 * steps.len());
    let (e_steps, e_dense) = (max_error(&steps, exact), max_error(&dense, exact));
    assert!(
        e_dense < 5.0 * e_steps + 1e-12,
        "dense {e_dense}, steps {e_steps}"
    );
}

#[test]
fn sample_times_are_exactly_on_the_grid() {
    let (t0, dt, t1) = (0.3, 0.1, 1.3);
    let mut dopri = Dopri5::new(2, Dopri5Options::default()).unwrap();
    let mut rk4 = Rk4::new(2, 0.025).unwrap();
    let (a, ra) = run(
        &mut dopri,
        &mut Oscillator(1.0),
        t0,
        &[1.0, 0.0],
        t1,
        Output::Grid { dt },
    );
    let (b, rb) = run(
        &mut rk4,
        &mut Oscillator(1.0),
        t0,
        &[1.0, 0.0],
        t1,
        Output::Grid { dt },
    );
    assert_eq!((ra.unwrap().t, rb.unwrap().t), (t1, t1));
    for s in [&a, &b] {
        // 0.3 + 10·0.1 rounds above 1.3: the last sample is t1 itself.
        assert_eq!(s.len(), 11);
        for (k, (t, _)) in s.iter().enumerate().take(10) {
            assert_eq!(*t, t0 + k as f64 * dt);
        }
        assert_eq!(s[10].0, t1);
    }
    // An end between grid points: no sample at t1, but the state reaches it.
    let (c, r) = run(
        &mut dopri,
        &mut Oscillator(1.0),
        0.0,
        &[1.0, 0.0],
        1.25,
        Output::Grid { dt },
    );
    assert_eq!(r.unwrap().t, 1.25);
    assert_eq!(c.len(), 13);
    assert_eq!(c.last().unwrap().0, 12.0 * dt);
    let exact = oscillator_exact(1.0, 1.25 - 0.0);
    assert!((dopri.state()[0] - exact[0]).abs() < 1e-5);
}

#[test]
fn steps_output_emits_t0_and_every_accepted_step() {
    let mut solver = Dopri5::new(2, Dopri5Options::default()).unwrap();
    let (s, r) = run(
        &mut solver,
        &mut Oscillator(2.0),
        0.0,
        &[1.0, 0.0],
        3.0,
        Output::Steps,
    );
    let outcome = r.unwrap();
    assert_eq!(s.len(), outcome.stats.accepted_steps + 1);
    assert_eq!(s[0].0, 0.0);
    assert_eq!(s.last().unwrap().0, 3.0);
    assert!(s.windows(2).all(|w| w[1].0 > w[0].0));
    assert_eq!(s.last().unwrap().1, solver.state());

    let mut rk4 = Rk4::new(2, 0.1).unwrap();
    let (s, r) = run(
        &mut rk4,
        &mut Oscillator(2.0),
        0.0,
        &[1.0, 0.0],
        3.05,
        Output::Steps,
    );
    assert_eq!(r.unwrap().stats.accepted_steps, 31);
    for (k, (t, _)) in s.iter().enumerate().take(31) {
        assert_eq!(*t, k as f64 * 0.1);
    }
    assert_eq!(s[31].0, 3.05);
}

#[test]
fn dopri5_reuses_the_last_stage_fsal() {
    // Six evaluations per attempted step, plus f(t0) and the starting-step probe.
    let mut solver = Dopri5::new(1, Dopri5Options::default()).unwrap();
    let (_, r) = run(
        &mut solver,
        &mut Logistic(5.0),
        0.0,
        &[1e-3],
        8.0,
        Output::Steps,
    );
    let st = r.unwrap().stats;
    assert!(st.rejected_steps > 0, "the test wants rejections: {st:?}");
    assert_eq!(
        st.rhs_evaluations,
        6 * (st.accepted_steps + st.rejected_steps) + 2
    );
    // With a given first step there is no probe.
    let options = Dopri5Options {
        initial_step: Some(1e-3),
        ..Default::default()
    };
    let mut solver = Dopri5::new(1, options).unwrap();
    let (_, r) = run(
        &mut solver,
        &mut Logistic(5.0),
        0.0,
        &[1e-3],
        8.0,
        Output::Steps,
    );
    let st = r.unwrap().stats;
    assert_eq!(
        st.rhs_evaluations,
        6 * (st.accepted_steps + st.rejected_steps) + 1
    );
    // RK4: four per step.
    let mut rk4 = Rk4::new(1, 0.5).unwrap();
    let (_, r) = run(
        &mut rk4,
        &mut Logistic(1.0),
        0.0,
        &[0.5],
        8.0,
        Output::Steps,
    );
    let st = r.unwrap().stats;
    assert_eq!((st.accepted_steps, st.rhs_evaluations), (16, 64));
}

#[test]
fn system_error_stops_with_its_time_after_the_earlier_samples() {
    let t_bad = 0.55;
    let mut dopri = Dopri5::new(2, Dopri5Options::default()).unwrap();
    let mut rk4 = Rk4::new(2, 0.05).unwrap();
    let grid = Output::Grid { dt: 0.1 };
    let mut sys = Faulty { t_bad, nan: false };
    let (a, ra) = run(&mut dopri, &mut sys, 0.0, &[1.0, 0.0], 2.0, grid);
    let (b, rb) = run(&mut rk4, &mut sys, 0.0, &[1.0, 0.0], 2.0, grid);
    for (s, r) in [(a, ra), (b, rb)] {
        match r {
            Err(SimError::System { t, source }) => {
                assert_eq!(source, Broke(t));
                assert!(t >= t_bad && t < t_bad + 0.2, "t = {t}");
            }
            other => panic!("expected a system error, got {other:?}"),
        }
        // Every sample before the failure was delivered, none after it.
        assert!(s.len() >= 5);
        for (k, (t, y)) in s.iter().enumerate() {
            assert_eq!(*t, k as f64 * 0.1);
            assert!(*t < t_bad);
            assert!((y[0] - t.cos()).abs() < 1e-4);
        }
    }
}

#[test]
fn non_finite_state_stops_the_integration() {
    let t_bad = 0.55;
    let mut dopri = Dopri5::new(2, Dopri5Options::default()).unwrap();
    let mut rk4 = Rk4::new(2, 0.05).unwrap();
    let mut sys = Faulty { t_bad, nan: true };
    let (a, ra) = run(&mut dopri, &mut sys, 0.0, &[1.0, 0.0], 2.0, Output::Steps);
    let (b, rb) = run(&mut rk4, &mut sys, 0.0, &[1.0, 0.0], 2.0, Output::Steps);
    for (s, r, solver_state) in [
        (a, ra, dopri.state().to_vec()),
        (b, rb, rk4.state().to_vec()),
    ] {
        match r {
            Err(SimError::NonFiniteState { t, h }) => {
                assert!(t < t_bad && t + h >= t_bad, "t = {t}, h = {h}");
            }
            other => panic!("expected a non-finite state, got {other:?}"),
        }
        assert!(s.iter().all(|(_, y)| y.iter().all(|v| v.is_finite())));
        // The state is the last accepted one, which was emitted.
        assert_eq!(s.last().unwrap().1, solver_state);
    }
    // A NaN at t0 is caught in the first step.
    let mut sys = Faulty {
        t_bad: 0.0,
        nan: true,
    };
    let (s, r) = run(&mut dopri, &mut sys, 0.0, &[1.0, 0.0], 2.0, Output::Steps);
    assert!(matches!(r, Err(SimError::NonFiniteState { t: 0.0, .. })));
    assert_eq!(s.len(), 1);
}

#[test]
fn callback_can_stop_or_fail() {
    let mut dopri = Dopri5::new(2, tight()).unwrap();
    let mut rk4 = Rk4::new(2, 0.01).unwrap();
    let grid = Output::Grid { dt: 0.1 };
    let stop_at_half = |t: f64, _: &[f64]| {
        Ok::<_, Infallible>(if t >= 0.5 {
            Control::Stop
        } else {
            Control::Continue
        })
    };
    let out = dopri
        .integrate(
            &mut Oscillator(1.0),
            0.0,
            &[1.0, 0.0],
            2.0,
            grid,
            stop_at_half,
        )
        .unwrap();
    assert!(out.stopped);
    assert_eq!(out.t, 0.5);
    assert!((dopri.state()[0] - 0.5_f64.cos()).abs() < 1e-9);
    let out = rk4
        .integrate(
            &mut Oscillator(1.0),
            0.0,
            &[1.0, 0.0],
            2.0,
            grid,
            stop_at_half,
        )
        .unwrap();
    assert!(out.stopped);
    assert_eq!(out.t, 0.5);
    assert!((rk4.state()[0] - 0.5_f64.cos()).abs() < 1e-9);

    let mut sys = Faulty {
        t_bad: 10.0,
        nan: false,
    };
    let fail_at_03 = |t: f64, _: &[f64]| {
        if t > 0.25 {
            Err(Broke(t))
        } else {
            Ok(Control::Continue)
        }
    };
    let r = dopri.integrate(&mut sys, 0.0, &[1.0, 0.0], 2.0, grid, fail_at_03);
    let t = 3.0 * 0.1;
    assert_eq!(
        r.unwrap_err(),
        SimError::Callback {
            t,
            source: Broke(t)
        }
    );
}

#[test]
fn blow_up_ends_in_step_size_underflow() {
    let mut solver = Dopri5::new(1, Dopri5Options::default()).unwrap();
    let (s, r) = run(&mut solver, &mut BlowUp, 0.0, &[1.0], 2.0, Output::Steps);
    match r {
        Err(SimError::StepSizeUnderflow { t, h, h_min }) => {
            // The numerical solution's pole is the true one up to the global error.
            assert!((t - 1.0).abs() < 1e-5, "t = {t}");
            assert!(h < h_min);
        }
        other => panic!("expected underflow, got {other:?}"),
    }
    // The solution was tracked up to near the singularity.
    let near: Samples = s.into_iter().filter(|(t, _)| *t < 0.999).collect();
    assert!(near.last().unwrap().0 > 0.99);
    for (t, y) in near {
        assert!((y[0] * (1.0 - t) - 1.0).abs() < 1e-3, "t = {t}");
    }
}

#[test]
fn the_step_budget_is_enforced() {
    let options = Dopri5Options {
        max_steps: 10,
        ..Default::default()
    };
    let mut solver = Dopri5::new(2, options).unwrap();
    let (_, r) = run(
        &mut solver,
        &mut Oscillator(1.0),
        0.0,
        &[1.0, 0.0],
        100.0,
        Output::Steps,
    );
    assert!(matches!(
        r,
        Err(SimError::TooManySteps { max_steps: 10, .. })
    ));
    assert_eq!(
        solver.stats().accepted_steps + solver.stats().rejected_steps,
        10
    );
}

#[test]
fn the_largest_step_is_respected() {
    let options = Dopri5Options {
        max_step: 0.01,
        ..Default::default()
    };
    let mut solver = Dopri5::new(1, options).unwrap();
    let (s, r) = run(
        &mut solver,
        &mut Decay(vec![0.1]),
        0.0,
        &[1.0],
        1.0,
        Output::Steps,
    );
    r.unwrap();
    assert!(
        s.windows(2)
            .all(|w| w[1].0 - w[0].0 <= 0.01 * (1.0 + 1e-12))
    );
    assert!(s.len() >= 101);
}

#[test]
fn invalid_settings_and_inputs_are_rejected() {
    let d = Dopri5Options::default();
    let bad = [
        Dopri5Options { rtol: -1.0, ..d },
        Dopri5Options { atol: 0.0, ..d },
        Dopri5Options {
            atol: f64::NAN,
            ..d
        },
        Dopri5Options { safety: 1.5, ..d },
        Dopri5Options {
            min_factor: 1.0,
            ..d
        },
        Dopri5Options {
            max_factor: 0.5,
            ..d
        },
        Dopri5Options {
            controller: StepController::ProportionalIntegral { beta: 0.3 },
            ..d
        },
        Dopri5Options {
            initial_step: Some(-1.0),
            ..d
        },
        Dopri5Options {
            fixed_step: Some(f64::INFINITY),
            ..d
        },
        Dopri5Options {
            min_step: 1.0,
            max_step: 0.5,
            ..d
        },
        Dopri5Options { max_steps: 0, ..d },
    ];
    for options in bad {
        assert!(
            matches!(Dopri5::new(2, options), Err(SimError::InvalidOption { .. })),
            "{options:?} accepted"
        );
    }
    assert!(matches!(Dopri5::new(0, d), Err(SimError::TooFew { .. })));
    assert!(matches!(
        Rk4::new(2, 0.0),
        Err(SimError::InvalidOption { .. })
    ));
    assert!(matches!(Rk4::new(0, 0.1), Err(SimError::TooFew { .. })));

    let mut solver = Dopri5::new(2, d).unwrap();
    let mut rk4 = Rk4::new(2, 0.03).unwrap();
    let grid = Output::Grid { dt: 0.1 };
    let mut osc = Oscillator(1.0);
    let (s, r) = run(&mut solver, &mut osc, 0.0, &[1.0], 1.0, grid);
    assert!(matches!(
        r,
        Err(SimError::Dimension {
            expected: 2,
            got: 1,
            ..
        })
    ));
    assert!(s.is_empty());
    let (_, r) = run(&mut solver, &mut Riccati, 0.0, &[1.0, 0.0], 1.0, grid);
    assert!(matches!(
        r,
        Err(SimError::Dimension {
            expected: 2,
            got: 1,
            ..
        })
    ));
    let (_, r) = run(&mut solver, &mut osc, 0.0, &[1.0, f64::NAN], 1.0, grid);
    assert!(matches!(r, Err(SimError::NonFiniteInput { index: 1, .. })));
    for (t0, t1) in [
        (1.0, 1.0),
        (1.0, 0.0),
        (0.0, f64::INFINITY),
        (f64::NAN, 1.0),
    ] {
        let (_, r) = run(&mut solver, &mut osc, t0, &[1.0, 0.0], t1, grid);
        assert!(
            matches!(r, Err(SimError::InvalidTimeSpan { .. })),
            "[{t0}, {t1}]"
        );
    }
    for dt in [0.0, -0.1, f64::NAN] {
        let (_, r) = run(
            &mut solver,
            &mut osc,
            0.0,
            &[1.0, 0.0],
            1.0,
            Output::Grid { dt },
        );
        assert!(
            matches!(r, Err(SimError::InvalidSampleInterval { .. })),
            "dt = {dt}"
        );
    }
    // 0.1 is not a multiple of 0.03; 0.01 is smaller than the step.
    for dt in [0.1, 0.01] {
        let (s, r) = run(
            &mut rk4,
            &mut osc,
            0.0,
            &[1.0, 0.0],
            1.0,
            Output::Grid { dt },
        );
        assert!(
            matches!(r, Err(SimError::InvalidSampleInterval { .. })),
            "dt = {dt}"
        );
        assert!(s.is_empty());
    }
}

/// `ẏ = A y` with a fixed 3×3 `A` (damped rotation plus decay).
struct Linear;

impl OdeSystem for Linear {
    type Error = Infallible;
    fn dim(&self) -> usize {
        3
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = -0.1 * y[0] + 2.0 * y[1];
        dy[1] = -2.0 * y[0] - 0.1 * y[1] + 0.5 * y[2];
        dy[2] = -y[2];
        Ok(())
    }
}

#[test]
fn integration_allocates_nothing() {
    let mut dopri = Dopri5::new(3, Dopri5Options::default()).unwrap();
    let mut rk4 = Rk4::new(3, 0.01).unwrap();
    let mut last = [0.0; 3];
    let mut count = 0_usize;
    let y0 = [1.0, 0.0, 1.0];
    let info = allocation_counter::measure(|| {
        for output in [Output::Grid { dt: 0.05 }, Output::Steps] {
            let mut keep = |_t: f64, y: &[f64]| {
                last.copy_from_slice(y);
                count += 1;
                Ok(Control::Continue)
            };
            dopri
                .integrate(&mut Linear, 0.0, &y0, 20.0, output, &mut keep)
                .unwrap();
            rk4.integrate(&mut Linear, 0.0, &y0, 20.0, output, &mut keep)
                .unwrap();
        }
    });
    assert_eq!(info.count_total, 0);
    // Grid: 401 samples from each; steps: t0 and every step (2000 for RK4).
    assert_eq!(count, 2 * 401 + 2001 + dopri.stats().accepted_steps + 1);
    assert_eq!(last, rk4.state());
}

proptest! {
    #[test]
    fn logistic_solutions_are_tracked(r in 0.1_f64..5.0, y0 in 0.01_f64..2.0, t1 in 0.5_f64..10.0) {
        let mut solver = Dopri5::new(1, tight()).unwrap();
        let (s, res) = run(&mut solver, &mut Logistic(r), 0.0, &[y0], t1, Output::Grid { dt: 0.25 });
        prop_assert_eq!(res.unwrap().t, t1);
        prop_assert!(max_error(&s, |t| vec![logistic_exact(r, y0, t)]) < 1e-8);
        prop_assert!((solver.state()[0] - logistic_exact(r, y0, t1)).abs() < 1e-8);
    }
}

#[test]
fn stage_outside_the_domain_rejects_the_step_instead_of_ending_the_run() {
    let mut solver = Dopri5::new(1, common::first_step_too_long()).unwrap();
    common::stage_outside_the_domain_rejects_the_step(&mut solver);
}
