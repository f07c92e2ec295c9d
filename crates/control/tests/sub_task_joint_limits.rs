//! Joint-limit sub-task, eq. (66): analytic derivatives against automatic
//! differentiation and finite differences, its sign on and inside the limits,
//! ERRATA E7's two-violation case, errors and allocation-freedom.

mod sub_task_support;

use faer::Col;
use nalgebra::SVector;
use num_dual::DualNum;
use proptest::prelude::*;
use selfmotion_control::{ControlError, JointLimits, Objective, SubTask, SubTaskEval, UserSubTask};
use selfmotion_model::ModelError;
use sub_task_support::{
    assert_col_close, assert_eval_close, assert_mat_close, eval_at, fd_gradient, fd_hessian,
};

/// The paper's limits (section 7), rad.
const PAPER_MIN: [f64; 3] = [0.5, 0.5, 0.1];
const PAPER_MAX: [f64; 3] = [2.0, 2.0, 6.0];

/// Eq. (66) written once for dual numbers: the automatic-differentiation route.
struct LimitProduct<const N: usize> {
    min: [f64; N],
    max: [f64; N],
}

impl<const N: usize> Objective<N> for LimitProduct<N> {
    fn beta<D: DualNum<Primitive = f64> + Copy>(&self, theta: &SVector<D, N>) -> D {
        (0..N).fold(D::from(1.0), |acc, i| {
            acc * ((D::from(1.0) - theta[i] / self.max[i]) * (theta[i] / self.min[i] - 1.0))
        })
    }
}

/// Limits `[lo, lo + width]`, positive or (with `negative`) mirrored below 0.
fn limits<const N: usize>(lo: [f64; N], width: [f64; N], negative: bool) -> ([f64; N], [f64; N]) {
    let mut min = [0.0; N];
    let mut max = [0.0; N];
    for i in 0..N {
        if negative {
            (min[i], max[i]) = (-(lo[i] + width[i]), -lo[i]);
        } else {
            (min[i], max[i]) = (lo[i], lo[i] + width[i]);
        }
    }
    (min, max)
}

/// A joint state at fractions `s` of each range (0 = min, 1 = max; outside [0, 1] is past a limit).
fn at_fractions<const N: usize>(min: &[f64; N], max: &[f64; N], s: [f64; N]) -> [f64; N] {
    std::array::from_fn(|i| min[i] + s[i] * (max[i] - min[i]))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// Analytic β, ∇β, ∇²β equal num-dual's, inside and outside the limits,
    /// for positive and for negative limits.
    #[test]
    fn derivatives_match_automatic_differentiation(
        lo in prop::array::uniform4(0.05f64..2.0),
        width in prop::array::uniform4(0.1f64..4.0),
        s in prop::array::uniform4(-0.5f64..1.5),
        negative in any::<bool>(),
    ) {
        let (min, max) = limits(lo, width, negative);
        let analytic = JointLimits::new(&min, &max).unwrap();
        let automatic = UserSubTask::new(LimitProduct { min, max });
        let theta = at_fractions(&min, &max, s);
        let a = eval_at(&analytic, &mut analytic.workspace(), &theta);
        let b = eval_at(&automatic, &mut (), &theta);
        assert_eval_close(&a, &b, 1e-12, "analytic vs num-dual");
    }

    /// ∇β and ∇²β equal central finite differences of β and of ∇β.
    #[test]
    fn derivatives_match_finite_differences(s in prop::array::uniform3(-0.3f64..1.3)) {
        let task = JointLimits::new(&PAPER_MIN, &PAPER_MAX).unwrap();
        let mut ws = task.workspace();
        let theta = at_fractions(&PAPER_MIN, &PAPER_MAX, s);
        let exact = eval_at(&task, &mut ws, &theta);
        let h = 1e-5;
        assert_col_close(&exact.gradient, &fd_gradient(&task, &mut ws, &theta, h), 1e-7, "gradient vs FD");
        assert_mat_close(&exact.hessian, &fd_hessian(&task, &mut ws, &theta, h), 1e-7, "hessian vs FD");
    }

    /// Strictly inside every limit, β > 0 and every margin > 0, for either sign of the limits.
    #[test]
    fn beta_is_positive_strictly_inside(
        lo in prop::array::uniform3(0.05f64..2.0),
        width in prop::array::uniform3(0.1f64..4.0),
        s in prop::array::uniform3(0.01f64..0.99),
        negative in any::<bool>(),
    ) {
        let (min, max) = limits(lo, width, negative);
        let task = JointLimits::new(&min, &max).unwrap();
        let theta = at_fractions(&min, &max, s);
        prop_assert!(eval_at(&task, &mut task.workspace(), &theta).beta > 0.0);
        let col = Col::from_fn(3, |i| theta[i]);
        prop_assert!(task.within(col.as_ref()).unwrap());
        let mut margins = Col::zeros(3);
        task.margins(col.as_ref(), margins.as_mut()).unwrap();
        for i in 0..3 {
            prop_assert!(margins[i] > 0.0);
        }
    }

    /// One joint exactly on a limit makes β = 0 whatever the others do; past
    /// exactly one limit (the others inside), β < 0.
    #[test]
    fn beta_vanishes_on_a_limit_and_is_negative_past_one(
        s in prop::array::uniform3(0.01f64..0.99),
        joint in 0usize..3,
        upper in any::<bool>(),
        past in 0.01f64..0.5,
    ) {
        let task = JointLimits::new(&PAPER_MIN, &PAPER_MAX).unwrap();
        let mut ws = task.workspace();
        let mut theta = at_fractions(&PAPER_MIN, &PAPER_MAX, s);
        theta[joint] = if upper { PAPER_MAX[joint] } else { PAPER_MIN[joint] };
        prop_assert_eq!(eval_at(&task, &mut ws, &theta).beta, 0.0);
        prop_assert!(task.within(Col::from_fn(3, |i| theta[i]).as_ref()).unwrap());
        theta[joint] += if upper { past } else { -past };
        prop_assert!(eval_at(&task, &mut ws, &theta).beta < 0.0);
        prop_assert!(!task.within(Col::from_fn(3, |i| theta[i]).as_ref()).unwrap());
    }
}

/// The normalized form written once for dual numbers, from its definition.
struct NormalizedProduct<const N: usize> {
    min: [f64; N],
    max: [f64; N],
}

impl<const N: usize> Objective<N> for NormalizedProduct<N> {
    fn beta<D: DualNum<Primitive = f64> + Copy>(&self, theta: &SVector<D, N>) -> D {
        (0..N).fold(D::from(1.0), |acc, i| {
            let half = 0.5 * (self.max[i] - self.min[i]);
            acc * ((theta[i] - self.min[i]) * (-theta[i] + self.max[i]) / (half * half))
        })
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// `JointLimits::normalized` for limits of any sign (min anywhere in
    /// [−3, 1], the range 0.1–4 wide): derivatives equal num-dual's, β = 1 with
    /// every joint mid-range, β > 0 strictly inside and 0 on a limit.
    #[test]
    fn normalized_limits_of_any_sign(
        lo in prop::array::uniform4(-3.0f64..1.0),
        width in prop::array::uniform4(0.1f64..4.0),
        s in prop::array::uniform4(-0.5f64..1.5),
        inside in prop::array::uniform4(0.01f64..0.99),
        joint in 0usize..4,
    ) {
        let (min, max) = limits(lo, width, false);
        let analytic = JointLimits::normalized(&min, &max).unwrap();
        let automatic = UserSubTask::new(NormalizedProduct { min, max });
        let mut ws = analytic.workspace();
        let theta = at_fractions(&min, &max, s);
        let a = eval_at(&analytic, &mut ws, &theta);
        let b = eval_at(&automatic, &mut (), &theta);
        assert_eval_close(&a, &b, 1e-12, "normalized vs num-dual");
        let middle = eval_at(&analytic, &mut ws, &at_fractions(&min, &max, [0.5; 4])).beta;
        prop_assert!((middle - 1.0).abs() < 1e-14);
        let mut theta = at_fractions(&min, &max, inside);
        prop_assert!(eval_at(&analytic, &mut ws, &theta).beta > 0.0);
        theta[joint] = max[joint];
        prop_assert!(eval_at(&analytic, &mut ws, &theta).beta.abs() < 1e-15);
    }

    /// Where eq. (66) applies (limits of one sign), the normalized β is eq.
    /// (66)'s times the constant `Πᵢ θᵢᵐⁱⁿθᵢᵐᵃˣ / ((θᵢᵐᵃˣ − θᵢᵐⁱⁿ)/2)²`, and so
    /// are its gradient and Hessian.
    #[test]
    fn normalized_is_a_constant_multiple_of_eq_66(
        lo in prop::array::uniform3(0.05f64..2.0),
        width in prop::array::uniform3(0.1f64..4.0),
        s in prop::array::uniform3(-0.5f64..1.5),
        negative in any::<bool>(),
    ) {
        let (min, max) = limits(lo, width, negative);
        let paper = JointLimits::new(&min, &max).unwrap();
        let normalized = JointLimits::normalized(&min, &max).unwrap();
        let factor: f64 = (0..3)
            .map(|i| min[i] * max[i] / (0.5 * (max[i] - min[i])).powi(2))
            .product();
        let theta = at_fractions(&min, &max, s);
        let mut a = eval_at(&paper, &mut paper.workspace(), &theta);
        let b = eval_at(&normalized, &mut normalized.workspace(), &theta);
        a.beta *= factor;
        a.gradient *= faer::Scale(factor);
        a.hessian *= faer::Scale(factor);
        assert_eval_close(&a, &b, 1e-12, "scaled (66) vs normalized");
    }
}

/// ERRATA E7: with two joints past a limit β is positive again, so β > 0 does
/// not prove the limits hold; `within` and `margins` see the violations.
#[test]
fn two_violations_make_beta_positive_but_within_false() {
    let task = JointLimits::new(&PAPER_MIN, &PAPER_MAX).unwrap();
    let theta = [0.3, 2.4, 3.0]; // joint 1 below 0.5, joint 2 above 2.0, joint 3 inside
    let beta = eval_at(&task, &mut task.workspace(), &theta).beta;
    assert!(beta > 0.0, "beta = {beta}");
    let col = Col::from_fn(3, |i| theta[i]);
    assert!(!task.within(col.as_ref()).unwrap());
    let mut margins = Col::zeros(3);
    task.margins(col.as_ref(), margins.as_mut()).unwrap();
    assert!(
        margins[0] < 0.0 && margins[1] < 0.0 && margins[2] > 0.0,
        "{margins:?}"
    );
    assert!((margins[0] - (0.3 - 0.5)).abs() < 1e-15 && (margins[1] - (2.0 - 2.4)).abs() < 1e-15);
}

/// ERRATA E7: the paper's θ(t0) = [0.5, 0.5, 3.3] puts joints 1 and 2 on their
/// lower limits, so β and ∇β vanish there (two zero factors), while the
/// Hessian does not (∂²β/∂θ₁∂θ₂ = f₁' f₂' f₃ ≠ 0).
#[test]
fn paper_initial_state_has_zero_beta_and_gradient() {
    let task = JointLimits::new(&PAPER_MIN, &PAPER_MAX).unwrap();
    let theta = [0.5, 0.5, 3.3];
    let eval = eval_at(&task, &mut task.workspace(), &theta);
    assert_eq!(eval.beta, 0.0);
    for i in 0..3 {
        assert_eq!(eval.gradient[i], 0.0);
    }
    let automatic = eval_at(
        &UserSubTask::new(LimitProduct {
            min: PAPER_MIN,
            max: PAPER_MAX,
        }),
        &mut (),
        &theta,
    );
    assert_eval_close(&eval, &automatic, 1e-12, "at θ(t0)");
    assert!(eval.hessian[(0, 1)].abs() > 0.1);
    assert!(task.within(Col::from_fn(3, |i| theta[i]).as_ref()).unwrap());
}

fn rejected(min: &[f64], max: &[f64]) -> ControlError {
    JointLimits::new(min, max).expect_err("limits must be rejected")
}

#[test]
fn bad_limits_are_errors() {
    assert!(matches!(
        rejected(&[1.0], &[1.0]),
        ControlError::InvalidJointLimits { joint: 0, .. }
    ));
    assert!(matches!(
        rejected(&[0.5, 2.0], &[1.0, 1.5]),
        ControlError::InvalidJointLimits { joint: 1, .. }
    ));
    assert!(matches!(
        rejected(&[0.0], &[1.0]),
        ControlError::InvalidJointLimits { .. }
    ));
    assert!(matches!(
        rejected(&[-1.0], &[0.0]),
        ControlError::InvalidJointLimits { .. }
    ));
    // Limits on either side of 0: the factor of (66) would be positive outside them.
    assert!(matches!(
        rejected(&[-1.0], &[1.0]),
        ControlError::InvalidJointLimits { .. }
    ));
    assert!(matches!(
        rejected(&[f64::NAN], &[1.0]),
        ControlError::Argument(ModelError::NonFinite { .. })
    ));
    assert!(matches!(
        rejected(&[0.5], &[f64::INFINITY]),
        ControlError::Argument(ModelError::NonFinite { .. })
    ));
    assert!(matches!(
        rejected(&[0.5, 0.5], &[1.0]),
        ControlError::Argument(ModelError::Dimension { .. })
    ));
    assert!(matches!(
        rejected(&[], &[]),
        ControlError::Argument(ModelError::Dimension { .. })
    ));
    // The normalized form takes limits of any sign but still checks them.
    assert!(JointLimits::normalized(&[-1.0, 0.0], &[1.0, 2.0]).is_ok());
    for (min, max) in [
        (vec![1.0], vec![1.0]),
        (vec![f64::NAN], vec![1.0]),
        (vec![0.5, 0.5], vec![1.0]),
        (vec![], vec![]),
    ] {
        assert!(
            JointLimits::normalized(&min, &max).is_err(),
            "{min:?} {max:?}"
        );
    }
}

#[test]
fn bad_states_are_errors() {
    let task = JointLimits::new(&PAPER_MIN, &PAPER_MAX).unwrap();
    let mut ws = task.workspace();
    let mut out = SubTaskEval::new(3);
    let short = Col::from_fn(2, |_| 1.0);
    let nan = Col::from_fn(3, |i| if i == 1 { f64::NAN } else { 1.0 });
    let good = Col::from_fn(3, |_| 1.0);
    for theta in [short.as_ref(), nan.as_ref()] {
        assert!(matches!(
            task.evaluate(&mut ws, theta, &mut out),
            Err(ControlError::Argument(_))
        ));
        assert!(task.within(theta).is_err());
        assert!(task.margins(theta, Col::zeros(3).as_mut()).is_err());
    }
    let mut wrong = SubTaskEval::new(4);
    assert!(matches!(
        task.evaluate(&mut ws, good.as_ref(), &mut wrong),
        Err(ControlError::Argument(_))
    ));
    assert!(task.margins(good.as_ref(), Col::zeros(2).as_mut()).is_err());
}

#[test]
fn evaluation_and_checks_do_not_allocate() {
    let task = JointLimits::new(&PAPER_MIN, &PAPER_MAX).unwrap();
    let mut ws = task.workspace();
    let mut out = SubTaskEval::new(3);
    let theta = Col::from_fn(3, |i| [1.0, 1.2, 3.0][i]);
    let mut margins = Col::zeros(3);
    let info = allocation_counter::measure(|| {
        task.evaluate(&mut ws, theta.as_ref(), &mut out).unwrap();
        task.margins(theta.as_ref(), margins.as_mut()).unwrap();
        assert!(task.within(theta.as_ref()).unwrap());
    });
    assert_eq!(info.count_total, 0);
    let automatic = UserSubTask::new(LimitProduct {
        min: PAPER_MIN,
        max: PAPER_MAX,
    });
    let info = allocation_counter::measure(|| {
        automatic
            .evaluate(&mut (), theta.as_ref(), &mut out)
            .unwrap()
    });
    assert_eq!(info.count_total, 0);
}
