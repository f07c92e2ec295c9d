//! DOP853 against ODEs with known solutions: convergence order of the steps
//! and of the dense output, the tolerance met, agreement with DOPRI5, bad
//! options, and no allocation.

use std::convert::Infallible;

use selfmotion_sim::{
    AdaptiveOptions, Control, Dop853, Dopri5, Integrator, OdeSystem, Output, SimError,
    StepController,
};

mod common;

use common::*;

/// Errors of fixed steps `h = t1 / n`: at `t1` alone (`dense_dt = None`) or
/// the largest at the interior grid samples `k · dense_dt` (dense output).
fn fixed_step_errors<S: OdeSystem<Error = Infallible>>(
    system: &mut S,
    y0: &[f64],
    t1: f64,
    exact: impl Fn(f64) -> Vec<f64> + Copy,
    ns: &[usize],
    dense_dt: Option<f64>,
) -> (Vec<f64>, Vec<f64>) {
    let mut hs = Vec::new();
    let mut errors = Vec::new();
    for &n in ns {
        let h = t1 / n as f64;
        let options = AdaptiveOptions {
            fixed_step: Some(h),
            ..Default::default()
        };
        let mut solver = Dop853::new(y0.len(), options).unwrap();
        let output = dense_dt.map_or(Output::Steps, |dt| Output::Grid { dt });
        let (s, r) = run(&mut solver, system, 0.0, y0, t1, output);
        r.unwrap();
        let measured: Samples = match dense_dt {
            None => s.into_iter().last().into_iter().collect(),
            // Off-step samples only: skip t0 and t1.
            Some(_) => s.into_iter().skip(1).filter(|(t, _)| *t < t1).collect(),
        };
        hs.push(h);
        errors.push(max_error(&measured, exact));
    }
    (hs, errors)
}

fn decay_exact(t: f64) -> Vec<f64> {
    vec![(-t).exp()]
}

fn oscillator(t: f64) -> Vec<f64> {
    oscillator_exact(1.0, t).to_vec()
}

/// `y' = y²`, `y(0) = 1`: `y = 1/(1 − t)`, on `[0, 0.5]`.
fn blow_up_exact(t: f64) -> Vec<f64> {
    vec![1.0 / (1.0 - t)]
}

fn assert_order_8(name: &str, (h, e): (Vec<f64>, Vec<f64>)) {
    let order = fitted_order(&h, &e);
    assert!(
        (7.5..=8.5).contains(&order),
        "{name}: order {order}, h {h:?}, errors {e:?}"
    );
}

// Step counts: the largest step is in the asymptotic range, the smallest
// leaves the error well above rounding.

#[test]
fn fixed_steps_converge_with_order_8() {
    let decay = fixed_step_errors(
        &mut Decay(vec![1.0]),
        &[1.0],
        10.0,
        decay_exact,
        &[8, 12, 16, 24, 32],
        None,
    );
    assert_order_8("y' = -y", decay);
    let osc = fixed_step_errors(
        &mut Oscillator(1.0),
        &[1.0, 0.0],
        10.0,
        oscillator,
        &[8, 11, 16, 22, 32],
        None,
    );
    assert_order_8("oscillator", osc);
    let blow = fixed_step_errors(
        &mut BlowUp,
        &[1.0],
        0.5,
        blow_up_exact,
        &[4, 6, 8, 12],
        None,
    );
    assert_order_8("y' = y²", blow);
}

#[test]
fn dense_output_converges_with_the_steps() {
    // Samples every 0.37 s (0.037 s) fall at varying fractions θ of the steps.
    // The continuous extension is of order 7: its local error is O(h⁸), so the
    // samples converge like the steps, with order 8.
    let osc = fixed_step_errors(
        &mut Oscillator(1.0),
        &[1.0, 0.0],
        10.0,
        oscillator,
        &[8, 11, 16, 22, 32],
        Some(0.37),
    );
    assert_order_8("oscillator, dense", osc);
    let blow = fixed_step_errors(
        &mut BlowUp,
        &[1.0],
        0.5,
        blow_up_exact,
        &[4, 6, 8, 12, 16],
        Some(0.037),
    );
    assert_order_8("y' = y², dense", blow);
}

fn tolerance(tol: f64) -> AdaptiveOptions {
    AdaptiveOptions {
        rtol: tol,
        atol: tol,
        ..Default::default()
    }
}

#[test]
fn adaptive_runs_meet_the_tolerance() {
    // The error control bounds each step's local error by the tolerance; on
    // these stable problems the global error stays within a small multiple.
    let grid = Output::Grid { dt: 0.1 };
    for tol in [1e-6, 1e-8, 1e-10, 1e-12] {
        let mut two = Dop853::new(2, tolerance(tol)).unwrap();
        let mut one = Dop853::new(1, tolerance(tol)).unwrap();
        let (s, r) = run(&mut two, &mut Oscillator(1.0), 0.0, &[1.0, 0.0], 20.0, grid);
        r.unwrap();
        let errors = [
            max_error(&s, oscillator),
            {
                let (s, r) = run(&mut one, &mut Riccati, 0.0, &[1.0], 10.0, grid);
                r.unwrap();
                max_error(&s, |t| vec![1.0 / (1.0 + t * t)])
            },
            {
                let (s, r) = run(&mut one, &mut Logistic(2.0), 0.0, &[0.01], 10.0, grid);
                r.unwrap();
                max_error(&s, |t| vec![logistic_exact(2.0, 0.01, t)])
            },
        ];
        for (problem, e) in ["oscillator", "Riccati", "logistic"].iter().zip(errors) {
            assert!(e <= 10.0 * tol, "{problem}, tol {tol:e}: error {e:e}");
        }
    }
}

#[test]
fn each_step_costs_twelve_evaluations_and_dense_output_three_more() {
    let mut solver = Dop853::new(2, tolerance(1e-10)).unwrap();
    let (steps_out, r) = run(
        &mut solver,
        &mut Oscillator(1.0),
        0.0,
        &[1.0, 0.0],
        20.0,
        Output::Steps,
    );
    let stats = r.unwrap().stats;
    // f(t0, y0), the starting step's Euler stage, then 12 per trial step (FSAL).
    let steps = stats.accepted_steps + stats.rejected_steps;
    assert_eq!(stats.rhs_evaluations, 2 + 12 * steps);
    // The same steps with samples every 0.05 s (samples never shorten a
    // step): 3 more for each step with a sample strictly inside it.
    let (s, r) = run(
        &mut solver,
        &mut Oscillator(1.0),
        0.0,
        &[1.0, 0.0],
        20.0,
        Output::Grid { dt: 0.05 },
    );
    let dense = r.unwrap().stats;
    assert_eq!(s.len(), 401);
    assert_eq!(
        (dense.accepted_steps, dense.rejected_steps),
        (stats.accepted_steps, stats.rejected_steps)
    );
    let with_inner_sample = steps_out
        .windows(2)
        .filter(|w| s.iter().any(|(t, _)| w[0].0 < *t && *t < w[1].0))
        .count();
    assert!(with_inner_sample > 0);
    assert_eq!(
        dense.rhs_evaluations,
        2 + 12 * steps + 3 * with_inner_sample
    );
}

#[test]
fn fewer_evaluations_than_dopri5_at_a_tight_tolerance() {
    let options = tolerance(1e-10);
    let mut dop853 = Dop853::new(2, options).unwrap();
    let mut dopri5 = Dopri5::new(2, options).unwrap();
    let grid = Output::Grid { dt: 0.1 };
    let (a, ra) = run(
        &mut dop853,
        &mut Oscillator(1.0),
        0.0,
        &[1.0, 0.0],
        20.0,
        grid,
    );
    let (b, rb) = run(
        &mut dopri5,
        &mut Oscillator(1.0),
        0.0,
        &[1.0, 0.0],
        20.0,
        grid,
    );
    let (ea, eb) = (max_error(&a, oscillator), max_error(&b, oscillator));
    let (na, nb) = (
        ra.unwrap().stats.rhs_evaluations,
        rb.unwrap().stats.rhs_evaluations,
    );
    assert!(ea <= eb, "DOP853 error {ea:e}, DOPRI5 {eb:e}");
    assert!(2 * na < nb, "DOP853 {na} evaluations, DOPRI5 {nb}");
}

#[test]
fn bad_options_are_refused_as_dopri5_refuses_them() {
    let d = AdaptiveOptions::default();
    let bad = [
        AdaptiveOptions { rtol: -1.0, ..d },
        AdaptiveOptions { rtol: 1e-300, ..d },
        AdaptiveOptions { atol: 0.0, ..d },
        AdaptiveOptions { safety: 0.0, ..d },
        AdaptiveOptions {
            min_factor: 1.0,
            ..d
        },
        AdaptiveOptions {
            max_factor: 0.5,
            ..d
        },
        AdaptiveOptions {
            controller: StepController::ProportionalIntegral { beta: 0.2 },
            ..d
        },
        AdaptiveOptions {
            initial_step: Some(0.0),
            ..d
        },
        AdaptiveOptions {
            fixed_step: Some(-0.1),
            ..d
        },
        AdaptiveOptions {
            min_step: 1.0,
            max_step: 0.5,
            ..d
        },
        AdaptiveOptions { max_steps: 0, ..d },
    ];
    for options in bad {
        let err = Dop853::new(2, options).unwrap_err();
        assert!(
            matches!(err, SimError::InvalidOption { .. }),
            "{options:?}: {err}"
        );
        assert_eq!(Some(err), options.validate().err());
        assert_eq!(Dop853::new(2, options).err(), Dopri5::new(2, options).err());
    }
    assert!(matches!(Dop853::new(0, d), Err(SimError::TooFew { .. })));
    assert_eq!(Dop853::new(2, d).unwrap().options(), &d);
}

#[test]
fn integration_allocates_nothing() {
    let mut solver = Dop853::new(2, tolerance(1e-10)).unwrap();
    let mut count = 0_usize;
    let info = allocation_counter::measure(|| {
        for output in [Output::Grid { dt: 0.05 }, Output::Steps] {
            solver
                .integrate(
                    &mut Oscillator(1.0),
                    0.0,
                    &[1.0, 0.0],
                    20.0,
                    output,
                    |_, _| {
                        count += 1;
                        Ok(Control::Continue)
                    },
                )
                .unwrap();
        }
    });
    assert_eq!(info.count_total, 0);
    assert_eq!(count, 401 + 1 + solver.stats().accepted_steps);
}

#[test]
fn stage_outside_the_domain_rejects_the_step_instead_of_ending_the_run() {
    let mut solver = Dop853::new(1, common::first_step_too_long()).unwrap();
    common::stage_outside_the_domain_rejects_the_step(&mut solver);
}

#[test]
fn a_stop_at_a_dense_sample_leaves_that_sample_as_the_state() {
    let mut solver = Dop853::new(2, tolerance(1e-10)).unwrap();
    let mut last = (0.0, vec![]);
    let outcome = solver
        .integrate(
            &mut Oscillator(1.0),
            0.0,
            &[1.0, 0.0],
            20.0,
            Output::Grid { dt: 0.01 },
            |t, y| {
                last = (t, y.to_vec());
                Ok(if t >= 3.0 {
                    Control::Stop
                } else {
                    Control::Continue
                })
            },
        )
        .unwrap();
    assert!(outcome.stopped);
    assert_eq!(outcome.t, last.0);
    assert_eq!(solver.state(), &last.1[..]);
    assert!(max_error(&vec![last], oscillator) < 1e-9);
}
