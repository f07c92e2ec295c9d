//! Shared fixtures for the kinematics tests: random planar arms (and the
//! paper's), configurations away from singularities, finite differences and
//! tolerance scales.
#![allow(dead_code, non_snake_case)]

use faer::{Col, Mat};
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;
use selfmotion_kinematics::{PlanarTask, PlanarTaskMap, Redundancy, TaskMap};

/// Link lengths of the paper's section-7 arm (m).
pub const PAPER_LENGTHS: [f64; 3] = [0.40, 0.36, 0.32];

/// Singularity bound of the property tests: configurations with
/// `σ_min(J) < DELTA` are rejected.
pub const DELTA: f64 = 0.02;

/// An arm and a state: `θ` (rad), `θ̇` (rad/s), and a second direction `w`.
#[derive(Debug, Clone)]
pub struct Case {
    pub map: PlanarTaskMap,
    pub theta: Col<f64>,
    pub dtheta: Col<f64>,
    pub w: Col<f64>,
}

/// The paper arm (m = 2) or a random arm, n from 3 to 7 with n > m, link
/// lengths in [0.1, 1] m, for m = 2 and m = 3.
pub fn arm() -> impl Strategy<Value = PlanarTaskMap> {
    let task = prop_oneof![
        Just(PlanarTask::Position),
        Just(PlanarTask::PositionAndOrientation)
    ];
    let random = task.prop_flat_map(|task| {
        (task.dim() + 1..=7usize)
            .prop_flat_map(|n| prop::collection::vec(0.1f64..1.0, n))
            .prop_map(move |lengths| PlanarTaskMap::new(&lengths, task).unwrap())
    });
    prop_oneof![
        1 => Just(PlanarTaskMap::new(&PAPER_LENGTHS, PlanarTask::Position).unwrap()),
        3 => random,
    ]
}

fn col(n: usize, range: std::ops::Range<f64>) -> impl Strategy<Value = Col<f64>> {
    prop::collection::vec(range, n).prop_map(|v| Col::from_fn(v.len(), |i| v[i]))
}

/// A random arm with `θ ∈ [−π, π]ⁿ`, `θ̇, w ∈ [−1, 1]ⁿ`.
pub fn case() -> impl Strategy<Value = Case> {
    arm().prop_flat_map(|map| {
        let n = map.dof();
        (
            Just(map),
            col(n, -std::f64::consts::PI..std::f64::consts::PI),
            col(n, -1.0..1.0),
            col(n, -1.0..1.0),
        )
            .prop_map(|(map, theta, dtheta, w)| Case {
                map,
                theta,
                dtheta,
                w,
            })
    })
}

/// `x(θ)`.
pub fn position(map: &PlanarTaskMap, theta: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut x = Col::zeros(map.task_dim());
    map.position(&mut ws, theta.as_ref(), x.as_mut()).unwrap();
    Mat::from_fn(map.task_dim(), 1, |i, _| x[i])
}

/// `J(θ)`.
pub fn jacobian(map: &PlanarTaskMap, theta: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut J = Mat::zeros(map.task_dim(), map.dof());
    map.jacobian(&mut ws, theta.as_ref(), J.as_mut()).unwrap();
    J
}

/// `J̇(θ, θ̇)`.
pub fn jacobian_rate(map: &PlanarTaskMap, theta: &Col<f64>, dtheta: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut Jdot = Mat::zeros(map.task_dim(), map.dof());
    map.jacobian_rate(&mut ws, theta.as_ref(), dtheta.as_ref(), Jdot.as_mut())
        .unwrap();
    Jdot
}

/// `Redundancy` at `(θ, θ̇)` with bound `delta`, or a proptest rejection when
/// `σ_min(J) < delta`.
pub fn resolve(
    map: &PlanarTaskMap,
    theta: &Col<f64>,
    dtheta: &Col<f64>,
    delta: f64,
) -> Result<Redundancy, TestCaseError> {
    let mut r = Redundancy::new(map.dof(), map.task_dim()).unwrap();
    let J = jacobian(map, theta);
    let Jdot = jacobian_rate(map, theta, dtheta);
    match r.update(J.as_ref(), Jdot.as_ref(), delta) {
        Ok(()) => Ok(r),
        Err(selfmotion_kinematics::KinematicsError::Singular { .. }) => {
            Err(TestCaseError::reject("sigma_min(J) < delta"))
        }
        Err(e) => Err(TestCaseError::fail(format!("unexpected error {e}"))),
    }
}

/// The case's `Redundancy` at bound [`DELTA`].
pub fn resolved(case: &Case) -> Result<Redundancy, TestCaseError> {
    resolve(&case.map, &case.theta, &case.dtheta, DELTA)
}

/// Condition scale `κ = ‖J‖_F ‖J⁺‖_F ≥ cond₂(J)`: rounding in `J⁺` grows
/// like `ε κ`, in products such as `J⁺J` like `ε κ²`.
pub fn kappa(r: &Redundancy) -> f64 {
    r.jacobian().norm_l2() * r.pseudo_inverse().norm_l2()
}

/// Tolerance of the algebraic identities that involve `J` and `J⁺` only:
/// `1e-13 (1 + κ)²`.
pub fn static_tol(r: &Redundancy) -> f64 {
    1e-13 * (1.0 + kappa(r)).powi(2)
}

/// Tolerance of identities that also involve `J̇` (rates, 1/s):
/// `1e-13 (1 + κ)³ (1 + ‖J̇‖_F ‖J⁺‖_F)`.
pub fn rate_tol(r: &Redundancy) -> f64 {
    let rate = r.jacobian_rate().norm_l2() * r.pseudo_inverse().norm_l2();
    1e-13 * (1.0 + kappa(r)).powi(3) * (1.0 + rate)
}

/// Fourth-order central difference `f'(0) ≈ [f(−2h) − 8f(−h) + 8f(h) − f(2h)] / 12h`,
/// truncation error `h⁴ f⁽⁵⁾ / 30`.
pub fn derivative(h: f64, mut f: impl FnMut(f64) -> Mat<f64>) -> Mat<f64> {
    let (m2, m1, p1, p2) = (f(-2.0 * h), f(-h), f(h), f(2.0 * h));
    (&m2 - &p2 + (&p1 - &m1) * 8.0) * (1.0 / (12.0 * h))
}

/// `θ + t u`.
pub fn along(theta: &Col<f64>, u: &Col<f64>, t: f64) -> Col<f64> {
    theta + u * t
}

/// Angular-rate scale of a direction `u`: `1 + Σ|uᵢ|` bounds every
/// cumulative rate `|u₁ + … + uₖ|`, so the k-th derivative of a link term
/// along `u` is at most `lₖ` times its k-th power.
pub fn omega(u: &Col<f64>) -> f64 {
    1.0 + (0..u.nrows()).map(|i| u[i].abs()).sum::<f64>()
}

/// Largest absolute entry of `a − b`.
pub fn max_diff(a: faer::MatRef<'_, f64>, b: faer::MatRef<'_, f64>) -> f64 {
    assert_eq!(
        (a.nrows(), a.ncols()),
        (b.nrows(), b.ncols()),
        "shapes differ"
    );
    (a - b).norm_max()
}

/// Fails the case unless `max |a − b| ≤ tol`, naming the identity.
pub fn close(
    what: &str,
    a: faer::MatRef<'_, f64>,
    b: faer::MatRef<'_, f64>,
    tol: f64,
) -> Result<(), TestCaseError> {
    let err = max_diff(a, b);
    if err <= tol {
        Ok(())
    } else {
        Err(TestCaseError::fail(format!(
            "{what}: max error {err:e} > tol {tol:e}"
        )))
    }
}
