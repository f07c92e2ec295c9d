//! Manipulability sub-task β = det(J Jᵀ) on planar arms: derivatives against
//! automatic differentiation of the same β and finite differences, at random
//! and at singular states; ascent along ∇β; errors; no allocation.

mod sub_task_support;

use faer::{Col, ColMut, ColRef, Mat, MatMut};
use nalgebra::{SMatrix, SVector};
use num_dual::DualNum;
use proptest::prelude::*;
use selfmotion_control::{
    ControlError, Manipulability, Objective, SubTask, SubTaskEval, UserSubTask,
};
use selfmotion_kinematics::{KinematicsError, PlanarTask, PlanarTaskMap, TaskMap};
use sub_task_support::{
    assert_close, assert_col_close, assert_eval_close, assert_mat_close, eval_at, fd_gradient,
    fd_hessian,
};

/// det(JJᵀ) of a planar arm written for dual numbers, J in closed form
/// (column j: [−Σ_{k≥j} lₖ sin αₖ, Σ_{k≥j} lₖ cos αₖ (, 1)]): the AD route.
struct PlanarGramDet<const N: usize> {
    lengths: [f64; N],
    orientation: bool,
}

impl<const N: usize> Objective<N> for PlanarGramDet<N> {
    fn beta<D: DualNum<Primitive = f64> + Copy>(&self, theta: &SVector<D, N>) -> D {
        let mut alpha = [D::from(0.0); N];
        let mut acc = D::from(0.0);
        for k in 0..N {
            acc += theta[k];
            alpha[k] = acc;
        }
        let mut jac = SMatrix::<D, 3, N>::from_element(D::from(0.0));
        for j in 0..N {
            for k in j..N {
                jac[(0, j)] -= alpha[k].sin() * self.lengths[k];
                jac[(1, j)] += alpha[k].cos() * self.lengths[k];
            }
            jac[(2, j)] = D::from(1.0);
        }
        let a =
            |r: usize, c: usize| (0..N).fold(D::from(0.0), |s, j| s + jac[(r, j)] * jac[(c, j)]);
        if self.orientation {
            let m = |r, c| a(r, c);
            m(0, 0) * (m(1, 1) * m(2, 2) - m(1, 2) * m(2, 1))
                - m(0, 1) * (m(1, 0) * m(2, 2) - m(1, 2) * m(2, 0))
                + m(0, 2) * (m(1, 0) * m(2, 1) - m(1, 1) * m(2, 0))
        } else {
            a(0, 0) * a(1, 1) - a(0, 1) * a(1, 0)
        }
    }
}

fn task_of(lengths: &[f64], orientation: bool) -> Manipulability<PlanarTaskMap> {
    let kind = if orientation {
        PlanarTask::PositionAndOrientation
    } else {
        PlanarTask::Position
    };
    Manipulability::new(PlanarTaskMap::new(lengths, kind).unwrap()).unwrap()
}

/// The paper's link lengths (m).
const PAPER_LENGTHS: [f64; 3] = [0.40, 0.36, 0.32];

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn paper_arm_matches_automatic_differentiation_and_finite_differences(
        theta in prop::array::uniform3(-3.2f64..3.2),
    ) {
        let task = task_of(&PAPER_LENGTHS, false);
        let mut ws = task.workspace();
        let exact = eval_at(&task, &mut ws, &theta);
        let automatic = eval_at(&UserSubTask::new(PlanarGramDet { lengths: PAPER_LENGTHS, orientation: false }), &mut (), &theta);
        assert_eval_close(&exact, &automatic, 1e-12, "analytic vs num-dual");
        let h = 1e-5;
        assert_col_close(&exact.gradient, &fd_gradient(&task, &mut ws, &theta, h), 1e-8, "gradient vs FD");
        assert_mat_close(&exact.hessian, &fd_hessian(&task, &mut ws, &theta, h), 1e-8, "hessian vs FD");
    }

    /// m = 3 (position and orientation) exercises non-trivial second-order cofactors.
    #[test]
    fn position_and_orientation_matches_automatic_differentiation(
        theta in prop::array::uniform5(-3.2f64..3.2),
        lengths in prop::array::uniform5(0.1f64..1.0),
    ) {
        let task = task_of(&lengths, true);
        let exact = eval_at(&task, &mut task.workspace(), &theta);
        let automatic = eval_at(&UserSubTask::new(PlanarGramDet { lengths, orientation: true }), &mut (), &theta);
        assert_eval_close(&exact, &automatic, 1e-11, "m = 3: analytic vs num-dual");
    }

    /// β equals det(JJᵀ) formed with faer from the task map's J, and a small
    /// step along ∇β increases it.
    #[test]
    fn beta_is_gram_determinant_and_gradient_ascends(theta in prop::array::uniform4(-3.0f64..3.0)) {
        let lengths = [0.5, 0.4, 0.3, 0.2];
        let task = task_of(&lengths, false);
        let mut ws = task.workspace();
        let eval = eval_at(&task, &mut ws, &theta);
        let map = task.task_map();
        let mut jac = Mat::zeros(2, 4);
        map.jacobian(&mut map.workspace(), Col::from_fn(4, |i| theta[i]).as_ref(), jac.as_mut()).unwrap();
        let gram = &jac * jac.transpose();
        let det = gram[(0, 0)] * gram[(1, 1)] - gram[(0, 1)] * gram[(1, 0)];
        assert_close(eval.beta, det, 1e-13, "beta = det(J J^T)");
        let norm2: f64 = (0..4).map(|i| eval.gradient[i] * eval.gradient[i]).sum();
        prop_assume!(norm2 > 1e-8);
        let eps = 1e-4 / norm2.sqrt();
        let stepped: Vec<f64> = (0..4).map(|i| theta[i] + eps * eval.gradient[i]).collect();
        prop_assert!(eval_at(&task, &mut ws, &stepped).beta > eval.beta);
    }
}

/// At a singularity (stretched arm, θ₂ = θ₃ = 0) β = 0 is a minimum: ∇β = 0,
/// and the Hessian (which Jacobi's A⁻¹ form cannot give there) matches AD and
/// is positive semidefinite.
#[test]
fn singular_configuration_is_handled_exactly() {
    let task = task_of(&PAPER_LENGTHS, false);
    let theta = [0.7, 0.0, 0.0];
    let exact = eval_at(&task, &mut task.workspace(), &theta);
    let automatic = eval_at(
        &UserSubTask::new(PlanarGramDet {
            lengths: PAPER_LENGTHS,
            orientation: false,
        }),
        &mut (),
        &theta,
    );
    assert_eval_close(&exact, &automatic, 1e-12, "at a singularity");
    assert!(exact.beta.abs() < 1e-15);
    assert!(exact.gradient.norm_max() < 1e-14);
    let evd = exact.hessian.self_adjoint_eigen(faer::Side::Lower).unwrap();
    let s = evd.S();
    assert!((0..3).all(|i| s[i] > -1e-12), "Hessian eigenvalues {:?}", s);
    assert!((0..3).any(|i| s[i] > 1e-3));
}

/// A stub task map with a configurable task dimension, for the construction check.
struct WideTask(usize);

impl TaskMap for WideTask {
    type Workspace = ();
    fn dof(&self) -> usize {
        self.0 + 1
    }
    fn task_dim(&self) -> usize {
        self.0
    }
    fn workspace(&self) {}
    fn position(
        &self,
        _: &mut (),
        _: ColRef<'_, f64>,
        _: ColMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        Ok(())
    }
    fn jacobian(
        &self,
        _: &mut (),
        _: ColRef<'_, f64>,
        _: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        Ok(())
    }
    fn jacobian_rate(
        &self,
        _: &mut (),
        _: ColRef<'_, f64>,
        _: ColRef<'_, f64>,
        _: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        Ok(())
    }
    fn jacobian_second_rate(
        &self,
        _: &mut (),
        _: ColRef<'_, f64>,
        _: ColRef<'_, f64>,
        _: ColRef<'_, f64>,
        _: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        Ok(())
    }
}

#[test]
fn unsupported_dimensions_and_bad_states_are_errors() {
    for m in [0, 7] {
        assert!(matches!(
            Manipulability::new(WideTask(m)),
            Err(ControlError::UnsupportedTaskDimension { m: got, max: 6, .. }) if got == m
        ));
    }
    assert!(Manipulability::new(WideTask(6)).is_ok());
    let task = task_of(&PAPER_LENGTHS, false);
    let mut ws = task.workspace();
    let mut out = SubTaskEval::new(3);
    assert!(matches!(
        task.evaluate(&mut ws, Col::zeros(2).as_ref(), &mut out),
        Err(ControlError::Argument(_))
    ));
    let nan = Col::from_fn(3, |i| if i == 0 { f64::NAN } else { 0.1 });
    assert!(task.evaluate(&mut ws, nan.as_ref(), &mut out).is_err());
    assert!(
        task.evaluate(&mut ws, Col::zeros(3).as_ref(), &mut SubTaskEval::new(2))
            .is_err()
    );
}

#[test]
fn evaluation_does_not_allocate() {
    let task = task_of(&[0.5, 0.4, 0.3, 0.2, 0.1], true);
    let mut ws = task.workspace();
    let mut out = SubTaskEval::new(5);
    let theta = Col::from_fn(5, |i| 0.3 * i as f64 - 0.4);
    let info =
        allocation_counter::measure(|| task.evaluate(&mut ws, theta.as_ref(), &mut out).unwrap());
    assert_eq!(info.count_total, 0);
}
