//! The deployment API (`SampledController`): all or nothing on error, no
//! allocation per call, the reference needed at the sample only, exact
//! filters and a first-order estimate step at a held measurement.

mod controller_support;

use controller_support::{OwnedReference, col, paper_controller, paper_phi};
use faer::{Col, ColRef, Mat};
use selfmotion_control::{Gains, JointLimits, Measurement, SampledController, SampledError};
use selfmotion_kinematics::PlanarTaskMap;
use selfmotion_model::PaperArm;

type Paper = SampledController<PaperArm, PlanarTaskMap, JointLimits>;
/// A call that must fail.
type Failure = Box<dyn Fn(&mut Paper) -> Result<Col<f64>, SampledError>>;

const THETA: [f64; 3] = [0.6, 0.7, 3.0];
const DTHETA: [f64; 3] = [0.1, -0.2, 0.3];

/// The paper's controller from `φ̂ = ½φ` with `Γ(t0) = gamma0·I` at `THETA`, `DTHETA`.
fn paper(gamma0: f64) -> Paper {
    let phi = paper_phi();
    let half = Col::from_fn(9, |i| 0.5 * phi[i]);
    SampledController::new(
        paper_controller(Gains::paper()),
        col(&THETA).as_ref(),
        col(&DTHETA).as_ref(),
        half.as_ref(),
        (Mat::<f64>::identity(9, 9) * gamma0).as_ref(),
    )
    .unwrap()
}

fn reference() -> OwnedReference {
    OwnedReference::new(&[0.3, 0.6], &[0.01, 0.05], &[0.0, -0.01])
}

/// A measurement near `THETA` (moved by `shift` rad), with `applied`.
fn sample(shift: f64, applied: Option<&[f64]>) -> (Col<f64>, Col<f64>, Option<Col<f64>>) {
    (
        Col::from_fn(3, |i| THETA[i] + shift * (i as f64 + 1.0)),
        col(&DTHETA),
        applied.map(col),
    )
}

fn step(
    c: &mut Paper,
    t: f64,
    shift: f64,
    applied: Option<&[f64]>,
) -> Result<Col<f64>, SampledError> {
    let (theta, dtheta, applied) = sample(shift, applied);
    let r = reference();
    c.step(
        Measurement {
            t,
            theta: theta.as_ref(),
            dtheta: dtheta.as_ref(),
            applied_torque: applied.as_ref().map(|a| a.as_ref()),
        },
        r.as_ref(),
    )
    .map(|tau| tau.to_owned())
}

fn bits(v: ColRef<'_, f64>) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// A failed call changes nothing, and the run goes on exactly as if it had
/// not been made: the next call advances over the whole time since the last
/// good sample (here with the torque the drives report they applied).
#[test]
fn a_failed_call_keeps_the_last_good_torque_and_state() {
    let mut c = paper(1.0);
    let applied = [0.5, -0.2, 0.1];
    step(&mut c, 0.0, 0.0, None).unwrap();
    let good = step(&mut c, 1e-3, 1e-4, Some(&applied)).unwrap();
    let (tau, state) = (bits(c.torque()), c.state().to_vec());
    let z = bits(c.diagnostics().z.as_ref());
    assert_eq!(bits(good.as_ref()), tau);

    let nan = [f64::NAN, 0.0, 0.0];
    let failures: Vec<(&str, Failure)> = vec![
        (
            "time not increasing",
            Box::new(|c| step(c, 1e-3, 2e-4, None)),
        ),
        (
            "time in the past",
            Box::new(|c| step(c, 0.5e-3, 2e-4, None)),
        ),
        (
            "non-finite time",
            Box::new(|c| step(c, f64::NAN, 2e-4, None)),
        ),
        ("non-finite θ", Box::new(|c| step(c, 2e-3, f64::NAN, None))),
        (
            "non-finite applied torque",
            Box::new(move |c| step(c, 2e-3, 2e-4, Some(&nan))),
        ),
        (
            "applied torque of the wrong size",
            Box::new(|c| step(c, 2e-3, 2e-4, Some(&[1.0]))),
        ),
        // θ2 = 0 stretches the arm's first two links: J loses rank (Remark 2).
        (
            "singular J",
            Box::new(|c| {
                let r = reference();
                let theta = col(&[0.6, 0.0, 0.0]);
                let dtheta = col(&DTHETA);
                c.step(
                    Measurement {
                        t: 2e-3,
                        theta: theta.as_ref(),
                        dtheta: dtheta.as_ref(),
                        applied_torque: None,
                    },
                    r.as_ref(),
                )
                .map(|tau| tau.to_owned())
            }),
        ),
    ];
    for (what, fail) in &failures {
        let error = fail(&mut c).expect_err(what);
        eprintln!("{what}: {error}");
        assert_eq!(bits(c.torque()), tau, "{what}: torque changed");
        assert!(c.torque().iter().all(|t| t.is_finite()));
        assert_eq!(c.state(), state.as_slice(), "{what}: state changed");
        assert_eq!(c.last_sample_time(), Some(1e-3), "{what}");
        if *what != "singular J" {
            // Refused before the controller's evaluation.
            assert_eq!(
                bits(c.diagnostics().z.as_ref()),
                z,
                "{what}: diagnostics changed"
            );
        }
    }
    // The run goes on as if the failures had not happened, bit for bit.
    let after = step(&mut c, 3e-3, 3e-4, Some(&applied)).unwrap();
    let mut clean = paper(1.0);
    step(&mut clean, 0.0, 0.0, None).unwrap();
    step(&mut clean, 1e-3, 1e-4, Some(&applied)).unwrap();
    let expected = step(&mut clean, 3e-3, 3e-4, Some(&applied)).unwrap();
    assert_eq!(bits(after.as_ref()), bits(expected.as_ref()));
    assert_eq!(c.state(), clean.state());
}

#[test]
fn a_call_does_not_allocate() {
    let mut c = paper(1.0);
    let r = reference();
    let thetas: Vec<Col<f64>> = (0..20).map(|k| sample(1e-4 * k as f64, None).0).collect();
    let dtheta = col(&DTHETA);
    let applied = col(&[0.3, 0.2, 0.1]);
    let info = allocation_counter::measure(|| {
        for (k, theta) in thetas.iter().enumerate() {
            c.step(
                Measurement {
                    t: k as f64 * 1e-3,
                    theta: theta.as_ref(),
                    dtheta: dtheta.as_ref(),
                    applied_torque: (k % 2 == 0).then_some(applied.as_ref()),
                },
                r.as_ref(),
            )
            .unwrap();
        }
    });
    assert_eq!(info.count_total, 0, "a call allocated: {info:?}");
    assert_eq!(c.last_sample_time(), Some(19e-3));
}

/// The controller's state equations (31), (32), (46), (47) do not contain the
/// reference: given the applied torque, two steps with different references
/// give the same state rate, bit for bit, and different torques. So the
/// deployment API needs the reference at the sample only.
#[test]
fn the_state_rate_does_not_depend_on_the_reference() {
    let mut controller = paper_controller(Gains::paper());
    let phi = paper_phi();
    let half = Col::from_fn(9, |i| 0.5 * phi[i]);
    let mut state = vec![0.0; controller.layout().dim()];
    let (theta, dtheta) = (col(&THETA), col(&DTHETA));
    controller
        .initial_state(
            theta.as_ref(),
            dtheta.as_ref(),
            half.as_ref(),
            Mat::identity(9, 9).as_ref(),
            &mut state,
        )
        .unwrap();
    // A state with nonzero filters: one Euler step of its own rate.
    let mut rate = vec![0.0; state.len()];
    let r = reference();
    controller
        .step(
            theta.as_ref(),
            dtheta.as_ref(),
            r.as_ref(),
            &state,
            &mut rate,
        )
        .unwrap();
    for (s, d) in state.iter_mut().zip(&rate) {
        *s += 0.05 * d;
    }
    let mut rates = Vec::new();
    let mut torques = Vec::new();
    for reference in [
        reference(),
        OwnedReference::new(&[0.1, 0.9], &[-0.3, 0.2], &[1.0, 2.0]),
    ] {
        let mut d = vec![0.0; state.len()];
        controller
            .step_with_applied_torque(
                theta.as_ref(),
                dtheta.as_ref(),
                reference.as_ref(),
                &state,
                &mut d,
                col(&[0.8, -0.4, 0.2]).as_ref(),
            )
            .unwrap();
        rates.push(d.iter().map(|v| v.to_bits()).collect::<Vec<_>>());
        torques.push(bits(controller.torque()));
    }
    assert_eq!(rates[0], rates[1]);
    assert_ne!(torques[0], torques[1]);
}

/// At a held measurement and torque the filters P and τ_f are advanced
/// exactly: one period of h and two of h/2 give the same filters to
/// rounding, while the estimate φ̂, first order, differs by a local error
/// O(h²) (measured: halving h quarters it).
#[test]
fn filters_are_exact_and_the_estimate_step_is_first_order() {
    let applied = [0.8, -0.4, 0.2];
    let held = |c: &mut Paper, t: f64| step(c, t, 0.0, Some(&applied)).unwrap();
    let layout = paper(1.0).controller().layout();
    let mut local_errors = Vec::new();
    for h in [4e-3, 2e-3, 1e-3] {
        // A state with nonzero filters and a moving estimate: 50 ms at the
        // held measurement.
        let start = |c: &mut Paper| {
            for k in 0..=10 {
                held(c, k as f64 * 5e-3);
            }
        };
        let t0 = 50e-3;
        let mut one = paper(1.0);
        start(&mut one);
        held(&mut one, t0 + h);
        let mut two = paper(1.0);
        start(&mut two);
        held(&mut two, t0 + 0.5 * h);
        held(&mut two, t0 + h);
        let mut fine = paper(1.0);
        start(&mut fine);
        for k in 1..=64 {
            held(&mut fine, t0 + h * k as f64 / 64.0);
        }
        for range in [layout.filter(), layout.filtered_torque()] {
            for i in range {
                let (a, b) = (one.state()[i], two.state()[i]);
                assert!(
                    (a - b).abs() <= 1e-13 * (1.0 + a.abs()),
                    "filter entry {i}: {a} vs {b}"
                );
            }
        }
        let error = layout
            .parameters()
            .map(|i| (one.state()[i] - fine.state()[i]).abs())
            .fold(0.0, f64::max);
        local_errors.push(error);
    }
    eprintln!("local error of one step against 64 sub-steps: {local_errors:?}");
    for w in local_errors.windows(2) {
        let ratio = w[0] / w[1];
        assert!(
            (3.0..=5.0).contains(&ratio),
            "ratio {ratio} in {local_errors:?}"
        );
    }
}

/// The estimate step is unconditionally stable: from a very large `Γ(t0)`
/// and at long periods, where an explicit step of (46) would be far beyond
/// its stability bound, the estimate stays finite and admissible.
#[test]
fn the_estimate_step_is_stable_at_any_period() {
    for (gamma0, h) in [(1e6, 0.05), (1e3, 0.2)] {
        let mut c = paper(gamma0);
        for k in 0..=40 {
            step(&mut c, k as f64 * h, 0.0, Some(&[0.8, -0.4, 0.2])).unwrap();
        }
        let d = c.diagnostics();
        assert!(c.state().iter().all(|v| v.is_finite()));
        assert!(
            d.constraint >= 0.0 && d.mhat_min_eig > 0.0,
            "{gamma0}, {h}: {d:?}"
        );
    }
}

/// The period's update is written in information form: a controller whose
/// estimator keeps `Γ` or `S` is refused, naming its law.
#[test]
fn the_sampled_controller_refuses_other_gain_forms() {
    use controller_support::{admissible_set, paper_limits};
    use selfmotion_control::{Controller, EstimatorChoice};
    use selfmotion_estimation::Update;
    use selfmotion_kinematics::PlanarTask;
    for update in [
        Update::LeastSquaresCovariance,
        Update::LeastSquaresSquareRoot,
    ] {
        let controller = Controller::new(
            PaperArm,
            PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position).unwrap(),
            paper_limits(),
            Gains::paper(),
            admissible_set(PaperArm.inertia_certificate()),
            EstimatorChoice { update },
        )
        .unwrap();
        let refused = SampledController::new(
            controller,
            col(&THETA).as_ref(),
            col(&DTHETA).as_ref(),
            paper_phi().as_ref(),
            Mat::<f64>::identity(9, 9).as_ref(),
        );
        assert!(
            matches!(refused, Err(SampledError::UnsupportedGainForm { update: u }) if u == update),
            "{update:?}"
        );
    }
}
