//! Sub-task signals of section 6: y_a (56), J_s (58), g (60) and ġ, checked
//! against finite differences along the motion, the paper's definitions, and
//! for k_s = 0, bad input and allocation-freedom.

mod sub_task_support;

use faer::Col;
use nalgebra::SVector;
use num_dual::DualNum;
use proptest::prelude::*;
use selfmotion_control::{
    ControlError, JointLimits, Objective, SubTask, SubTaskEval, SubTaskSignals, UserSubTask,
};
use sub_task_support::{assert_close, assert_col_close, eval_at};

/// A smooth objective with non-trivial Hessian coupling (user-defined route).
struct Wavy;

impl Objective<4> for Wavy {
    fn beta<D: DualNum<Primitive = f64> + Copy>(&self, t: &SVector<D, 4>) -> D {
        (t[0] * t[1]).sin()
            + (t[2] - t[3] * 0.5).cos() * t[0]
            + (t[1] * t[1] + t[3]).exp() * 0.1
            + 1.5
    }
}

/// Signals at θ for the given sub-task (test-only allocation).
fn signals_at<S: SubTask>(
    task: &S,
    theta: &[f64],
    dtheta: &[f64],
    k_y: f64,
    k_s: f64,
) -> SubTaskSignals {
    let mut ws = task.workspace();
    let eval = eval_at(task, &mut ws, theta);
    let mut signals = SubTaskSignals::new(theta.len());
    signals
        .compute(
            k_y,
            k_s,
            &eval,
            Col::from_fn(dtheta.len(), |i| dtheta[i]).as_ref(),
        )
        .unwrap();
    signals
}

/// `θ + h θ̇`.
fn along(theta: &[f64], dtheta: &[f64], h: f64) -> Vec<f64> {
    theta.iter().zip(dtheta).map(|(t, d)| t + h * d).collect()
}

/// Checks ġ against `(g(θ + hθ̇) − g(θ − hθ̇)) / 2h` and ẏ_a = J_s θ̇ against
/// the same difference of y_a, and the definitions (58), (60) from y_a and ∇β.
fn check_signals<S: SubTask>(task: &S, theta: &[f64], dtheta: &[f64], k_y: f64, k_s: f64) {
    let n = theta.len();
    let h = 1e-5;
    let at = signals_at(task, theta, dtheta, k_y, k_s);
    let plus = signals_at(task, &along(theta, dtheta, h), dtheta, k_y, k_s);
    let minus = signals_at(task, &along(theta, dtheta, -h), dtheta, k_y, k_s);
    let fd_g_rate = Col::from_fn(n, |i| (plus.g()[i] - minus.g()[i]) / (2.0 * h));
    assert_col_close(
        &at.g_rate().to_owned(),
        &fd_g_rate,
        1e-7,
        "g_rate vs FD of g along dtheta",
    );
    assert_close(
        at.y_a_rate(),
        (plus.y_a() - minus.y_a()) / (2.0 * h),
        1e-7,
        "y_a_rate vs FD",
    );

    let eval = eval_at(task, &mut task.workspace(), theta);
    assert_close(at.y_a(), (-k_y * eval.beta).exp(), 1e-15, "y_a (56)");
    let js_dot: f64 = (0..n).map(|i| at.j_s_transpose()[i] * dtheta[i]).sum();
    assert_close(at.y_a_rate(), js_dot, 1e-14, "(57): y_a_rate = J_s dtheta");
    for i in 0..n {
        assert_close(
            at.j_s_transpose()[i],
            -k_y * at.y_a() * eval.gradient[i],
            1e-14,
            "J_s (58)",
        );
        assert_close(
            at.g()[i],
            -k_s * at.j_s_transpose()[i] * at.y_a(),
            1e-14,
            "g (60)",
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn joint_limit_signals_match_finite_differences(
        s in prop::array::uniform3(0.05f64..0.95),
        dtheta in prop::array::uniform3(-1.0f64..1.0),
        k_y in 0.2f64..3.0,
        k_s in 0.1f64..5.0,
    ) {
        let (min, max) = ([0.5, 0.5, 0.1], [2.0, 2.0, 6.0]);
        let task = JointLimits::new(&min, &max).unwrap();
        let theta: Vec<f64> = (0..3).map(|i| min[i] + s[i] * (max[i] - min[i])).collect();
        check_signals(&task, &theta, &dtheta, k_y, k_s);
    }

    #[test]
    fn user_signals_match_finite_differences(
        theta in prop::array::uniform4(-1.5f64..1.5),
        dtheta in prop::array::uniform4(-1.0f64..1.0),
        k_y in 0.2f64..2.0,
        k_s in 0.1f64..5.0,
    ) {
        check_signals(&UserSubTask::new(Wavy), &theta, &dtheta, k_y, k_s);
    }
}

/// k_s = 0 switches the sub-task off: g = ġ = 0 exactly, y_a and J_s still reported.
#[test]
fn zero_k_s_gives_zero_g_and_g_rate() {
    let task = UserSubTask::new(Wavy);
    let s = signals_at(
        &task,
        &[0.3, -0.7, 1.1, 0.2],
        &[0.5, -0.2, 0.9, -1.0],
        1.0,
        0.0,
    );
    for i in 0..4 {
        assert_eq!(s.g()[i], 0.0);
        assert_eq!(s.g_rate()[i], 0.0);
    }
    assert!(s.y_a() > 0.0 && s.y_a() < 1.0);
    assert!((0..4).any(|i| s.j_s_transpose()[i] != 0.0));
}

#[test]
fn bad_gains_and_inputs_are_errors() {
    let task = UserSubTask::new(Wavy);
    let eval = eval_at(&task, &mut (), &[0.3, -0.7, 1.1, 0.2]);
    let mut s = SubTaskSignals::new(4);
    let dtheta = Col::from_fn(4, |_| 0.1);
    for (k_y, k_s, name) in [
        (0.0, 1.0, "k_y"),
        (-1.0, 1.0, "k_y"),
        (f64::NAN, 1.0, "k_y"),
        (1.0, -0.1, "k_s"),
        (1.0, f64::INFINITY, "k_s"),
    ] {
        match s.compute(k_y, k_s, &eval, dtheta.as_ref()) {
            Err(ControlError::InvalidGain { name: got, .. }) => assert_eq!(got, name),
            other => panic!("expected InvalidGain({name}), got {other:?}"),
        }
    }
    let nan_rate = Col::from_fn(4, |i| if i == 2 { f64::NAN } else { 0.0 });
    assert!(matches!(
        s.compute(1.0, 1.0, &eval, nan_rate.as_ref()),
        Err(ControlError::Argument(_))
    ));
    assert!(matches!(
        s.compute(1.0, 1.0, &eval, Col::zeros(3).as_ref()),
        Err(ControlError::Argument(_))
    ));
    assert!(matches!(
        s.compute(1.0, 1.0, &SubTaskEval::new(3), dtheta.as_ref()),
        Err(ControlError::Argument(_))
    ));
    let mut bad = eval.clone();
    bad.hessian[(1, 2)] = f64::NAN;
    assert!(matches!(
        s.compute(1.0, 1.0, &bad, dtheta.as_ref()),
        Err(ControlError::Argument(_))
    ));
    let mut very_negative = eval.clone();
    very_negative.beta = -1e4;
    assert!(matches!(
        s.compute(1.0, 1.0, &very_negative, dtheta.as_ref()),
        Err(ControlError::NonFiniteSignal { what: "y_a", .. })
    ));
}

#[test]
fn signals_do_not_allocate() {
    let task = JointLimits::new(&[0.5, 0.5, 0.1], &[2.0, 2.0, 6.0]).unwrap();
    let mut ws = task.workspace();
    let mut eval = SubTaskEval::new(3);
    let mut s = SubTaskSignals::new(3);
    let theta = Col::from_fn(3, |i| [1.0, 1.2, 3.0][i]);
    let dtheta = Col::from_fn(3, |i| [0.1, -0.3, 0.2][i]);
    let info = allocation_counter::measure(|| {
        task.evaluate(&mut ws, theta.as_ref(), &mut eval).unwrap();
        s.compute(1.0, 2.0, &eval, dtheta.as_ref()).unwrap();
    });
    assert_eq!(info.count_total, 0);
}
