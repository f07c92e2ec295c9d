//! Shared helpers of the sub-task tests: evaluation at a point and central
//! finite differences of β and ∇β.
#![allow(dead_code)]

use faer::{Col, Mat};
use selfmotion_control::{SubTask, SubTaskEval};

/// Evaluates `task` at `theta` into a fresh `SubTaskEval` (test-only allocation).
pub fn eval_at<S: SubTask>(task: &S, ws: &mut S::Workspace, theta: &[f64]) -> SubTaskEval {
    let mut out = SubTaskEval::new(task.dof());
    task.evaluate(
        ws,
        Col::from_fn(theta.len(), |i| theta[i]).as_ref(),
        &mut out,
    )
    .expect("evaluation at a valid state");
    out
}

/// `theta + h · e_i`.
fn shifted(theta: &[f64], i: usize, h: f64) -> Vec<f64> {
    let mut t = theta.to_vec();
    t[i] += h;
    t
}

/// Central finite difference of β: `(β(θ + h eᵢ) − β(θ − h eᵢ)) / 2h`.
pub fn fd_gradient<S: SubTask>(task: &S, ws: &mut S::Workspace, theta: &[f64], h: f64) -> Col<f64> {
    Col::from_fn(theta.len(), |i| {
        let plus = eval_at(task, ws, &shifted(theta, i, h)).beta;
        let minus = eval_at(task, ws, &shifted(theta, i, -h)).beta;
        (plus - minus) / (2.0 * h)
    })
}

/// Central finite difference of the analytic gradient: column `j` is
/// `(∇β(θ + h eⱼ) − ∇β(θ − h eⱼ)) / 2h`.
pub fn fd_hessian<S: SubTask>(task: &S, ws: &mut S::Workspace, theta: &[f64], h: f64) -> Mat<f64> {
    let n = theta.len();
    let mut out = Mat::zeros(n, n);
    for j in 0..n {
        let plus = eval_at(task, ws, &shifted(theta, j, h));
        let minus = eval_at(task, ws, &shifted(theta, j, -h));
        for i in 0..n {
            out[(i, j)] = (plus.gradient[i] - minus.gradient[i]) / (2.0 * h);
        }
    }
    out
}

/// Asserts `|a − b| ≤ tol · max(1, |a|, |b|)`.
pub fn assert_close(a: f64, b: f64, tol: f64, what: &str) {
    let scale = 1f64.max(a.abs()).max(b.abs());
    assert!(
        (a - b).abs() <= tol * scale,
        "{what}: {a} vs {b} (tol {tol})"
    );
}

/// Asserts two column vectors agree entrywise, relative to the larger norm.
pub fn assert_col_close(a: &Col<f64>, b: &Col<f64>, tol: f64, what: &str) {
    assert_eq!(a.nrows(), b.nrows(), "{what}: sizes");
    let scale = 1f64.max(a.norm_max()).max(b.norm_max());
    for i in 0..a.nrows() {
        assert!(
            (a[i] - b[i]).abs() <= tol * scale,
            "{what}[{i}]: {} vs {} (tol {tol}·{scale})",
            a[i],
            b[i]
        );
    }
}

/// Asserts two matrices agree entrywise, relative to the larger max-norm.
pub fn assert_mat_close(a: &Mat<f64>, b: &Mat<f64>, tol: f64, what: &str) {
    assert_eq!(
        (a.nrows(), a.ncols()),
        (b.nrows(), b.ncols()),
        "{what}: shapes"
    );
    let scale = 1f64.max(a.norm_max()).max(b.norm_max());
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            assert!(
                (a[(i, j)] - b[(i, j)]).abs() <= tol * scale,
                "{what}[({i}, {j})]: {} vs {} (tol {tol}·{scale})",
                a[(i, j)],
                b[(i, j)]
            );
        }
    }
}

/// Asserts that two evaluations (two independent routes) agree.
pub fn assert_eval_close(a: &SubTaskEval, b: &SubTaskEval, tol: f64, what: &str) {
    assert_close(a.beta, b.beta, tol, &format!("{what}: beta"));
    assert_col_close(&a.gradient, &b.gradient, tol, &format!("{what}: gradient"));
    assert_mat_close(&a.hessian, &b.hessian, tol, &format!("{what}: hessian"));
}
