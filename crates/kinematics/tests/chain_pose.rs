//! The position-and-orientation task map (m = 6) of spatial chains against
//! independent derivations, on random chains (n = 7..8, one joint in four
//! prismatic) and the shipped Panda (robots/panda.urdf):
//! - `x`'s position rows against `ChainTaskMap`, its rotation vector against
//!   `SerialChain::body_poses` (`R(θ) = R_ref exp([r]ₓ)`) and against the
//!   offset the reference was built with;
//! - `J` against central differences of `x`, `J̇` of `J`, the second rate of
//!   `J̇`, and `ẋ = J θ̇` integrated along a curved path;
//! - `Redundancy` on the 6×n Jacobian (a 1-dimensional null space for n = 7);
//! - errors (n ≤ 6, sizes, NaN, the `‖r‖ = π` singularity) and no allocation.
//!
//! The reference is `R_ref = R(θ) exp([s]ₓ)` with a random offset `s`
//! (`‖s‖ ∈ [0, 0.1)`, which exercises the series branches of `log` and
//! `J_l⁻¹` near `r = 0`, or `[0, π − 0.5)`), so `r(θ) = −s` and every state
//! is at least `0.4` rad inside the accepted range `‖r‖ < π − 0.1`; the path
//! tests move `r` by less than that.
//!
//! Steps and tolerances: along a direction with rate scale `ω = 1 + Σ|uᵢ|`
//! the k-th derivatives of `p` are of order `reach · ωᵏ` (as in
//! chain_derivatives.rs). Those of `r = log(R_refᵀ R)` are of order `ωᵏ`
//! (`ṙ = J_l⁻¹ R_refᵀ ω`, `‖J_l⁻¹‖ = (φ/2) / sin(φ/2) ≤ π/2`) times a factor
//! that grows toward the singularity `‖r‖ = π`, where `r(θ)` stops being
//! analytic; we take `1 / cos(‖r‖/2)` (1 at `r = 0`, unbounded at `π`), so
//! the scale is `reach + 1 / cos(‖r‖/2)`, at most `reach + 4` here. With
//! the fourth-order differences of step `h = 10⁻² / ω` the truncation error
//! is `≈ (hω)⁴/30 ≈ 3·10⁻¹⁰` of that scale and rounding below `10⁻¹¹`; the
//! tolerance is `10⁻⁹ · scale`, three times the truncation bound.
#![allow(non_snake_case)]

mod chain_fixtures;
mod common;

use chain_fixtures::{ChainCase, body, chain, reach};
use common::{along, close, derivative, omega};
use faer::{Col, Mat};
use nalgebra::{Isometry3, Rotation3, UnitQuaternion, Vector3};
use proptest::prelude::*;
use selfmotion_kinematics::{ChainPoseMap, ChainTaskMap, KinematicsError, Redundancy, TaskMap};
use selfmotion_model::chain::{Joint, SerialChain};
use std::f64::consts::PI;

/// Relative tolerance of the finite-difference checks (see the module doc).
const TOL: f64 = 1e-9;

/// A chain case (θ, θ̇, w, θ̈ and the position map) with its pose map and
/// the offset `s` of its reference, `R_ref = R(θ) exp([s]ₓ)`.
#[derive(Debug, Clone)]
struct PoseCase {
    base: ChainCase,
    map: ChainPoseMap,
    offset: Vector3<f64>,
}

/// The shipped Panda with its tool frame.
fn panda() -> SerialChain {
    SerialChain::from_urdf_str(include_str!("../../../robots/panda.urdf"), "panda_tool").unwrap()
}

fn col(n: usize, range: f64) -> impl Strategy<Value = Col<f64>> {
    prop::collection::vec(-range..range, n).prop_map(|v| Col::from_fn(v.len(), |i| v[i]))
}

/// A rotation vector with a random axis and angle in `[0, 0.1)` or `[0, π − 0.5)`.
fn offset() -> impl Strategy<Value = Vector3<f64>> {
    let axis = prop::array::uniform3(-1.0..1.0f64)
        .prop_map(Vector3::from)
        .prop_filter("axis norm", |a| a.norm() > 0.1);
    let angle = prop_oneof![0.0..0.1, 0.0..PI - 0.5];
    (axis, angle).prop_map(|(a, phi)| a.normalize() * phi)
}

/// The Panda (one case in four) or a random chain of 7 or 8 joints, with
/// `θ ∈ [−π, π]ⁿ`, `θ̇, w, θ̈ ∈ [−1, 1]ⁿ` and a random reference offset.
fn pose_case() -> impl Strategy<Value = PoseCase> {
    let chains = prop_oneof![
        1 => Just(panda()),
        3 => chain().prop_filter("n > 6", |c| c.dof() > 6),
    ];
    chains.prop_flat_map(|chain| {
        let n = chain.dof();
        (
            Just(chain),
            col(n, PI),
            col(n, 1.0),
            col(n, 1.0),
            col(n, 1.0),
            offset(),
        )
            .prop_map(|(chain, theta, dtheta, w, ddtheta, offset)| {
                let reference = ChainPoseMap::tool_orientation(&chain, theta.as_ref()).unwrap()
                    * UnitQuaternion::from_scaled_axis(offset);
                PoseCase {
                    map: ChainPoseMap::new(&chain, reference).unwrap(),
                    base: ChainCase {
                        map: ChainTaskMap::new(&chain).unwrap(),
                        chain,
                        theta,
                        dtheta,
                        w,
                        ddtheta,
                    },
                    offset,
                }
            })
    })
}

/// Derivative scale of `x` (see the module doc): `reach + 1 / cos(‖r‖/2)`.
fn scale(case: &PoseCase) -> f64 {
    reach(&case.base) + 1.0 / (0.5 * case.offset.norm()).cos()
}

/// `x(θ)` as a 6×1 matrix.
fn position(map: &ChainPoseMap, theta: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut x = Col::zeros(6);
    map.position(&mut ws, theta.as_ref(), x.as_mut()).unwrap();
    Mat::from_fn(6, 1, |i, _| x[i])
}

/// `J(θ)`.
fn jacobian(map: &ChainPoseMap, theta: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut J = Mat::zeros(6, map.dof());
    map.jacobian(&mut ws, theta.as_ref(), J.as_mut()).unwrap();
    J
}

/// `J̇(θ, θ̇)`.
fn jacobian_rate(map: &ChainPoseMap, theta: &Col<f64>, dtheta: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut Jdot = Mat::zeros(6, map.dof());
    map.jacobian_rate(&mut ws, theta.as_ref(), dtheta.as_ref(), Jdot.as_mut())
        .unwrap();
    Jdot
}

/// `Σ ∂²J/∂θ_k∂θ_l u_k w_l`.
fn second_rate(map: &ChainPoseMap, theta: &Col<f64>, u: &Col<f64>, w: &Col<f64>) -> Mat<f64> {
    let mut ws = map.workspace();
    let mut out = Mat::zeros(6, map.dof());
    map.jacobian_second_rate(
        &mut ws,
        theta.as_ref(),
        u.as_ref(),
        w.as_ref(),
        out.as_mut(),
    )
    .unwrap();
    out
}

fn unit(n: usize, j: usize) -> Col<f64> {
    Col::from_fn(n, |i| if i == j { 1.0 } else { 0.0 })
}

/// A 3-vector as a 3×1 matrix.
fn mat3(v: &Vector3<f64>) -> Mat<f64> {
    Mat::from_fn(3, 1, |i, _| v[i])
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    /// Rows 0..3 of `x` are `ChainTaskMap`'s `x`; rows 3..6 are `r` with
    /// `R_ref exp([r]ₓ)` the tool rotation of `SerialChain::body_poses`,
    /// and `r = −s` for `R_ref = R(θ) exp([s]ₓ)`. Both routes round once per
    /// joint: tolerance `10⁻¹³ · n · reach` (position), `10⁻¹³ · n · 30`
    /// (rotation: `log` amplifies rounding by at most `φ / sin φ ≤ 30`).
    #[test]
    fn pose_matches_forward_kinematics(case in pose_case()) {
        let ChainCase { chain, theta, .. } = &case.base;
        let n = chain.dof();
        let x = position(&case.map, theta);
        let p = chain_fixtures::position(&case.base.map, theta);
        close("p vs ChainTaskMap", x.subrows(0, 3), p.as_ref(), 1e-13 * n as f64 * reach(&case.base))?;
        let r = Vector3::new(x[(3, 0)], x[(4, 0)], x[(5, 0)]);
        let mut poses = vec![Isometry3::identity(); n];
        let q: Vec<f64> = (0..n).map(|i| theta[i]).collect();
        chain.body_poses(&q, &mut poses).unwrap();
        let tool = (poses[n - 1] * chain.tool()).rotation.to_rotation_matrix();
        let rebuilt = case.map.reference().to_rotation_matrix() * Rotation3::new(r);
        let tol = 1e-13 * n as f64 * 30.0;
        let [a, b] = [tool, rebuilt].map(|m| Mat::from_fn(3, 3, |i, j| m[(i, j)]));
        close("R_ref exp([r]) vs body_poses", a.as_ref(), b.as_ref(), tol)?;
        close("r vs -s", mat3(&r).as_ref(), mat3(&-case.offset).as_ref(), tol)?;
    }

    /// Each column of `J(θ)` is the derivative of `x(θ)` along that joint, eq. (4).
    #[test]
    fn jacobian_is_derivative_of_pose(case in pose_case()) {
        let theta = &case.base.theta;
        let J = jacobian(&case.map, theta);
        let n = case.map.dof();
        for j in 0..n {
            let e = unit(n, j);
            let w = omega(&e);
            let fd = derivative(1e-2 / w, |t| position(&case.map, &along(theta, &e, t)));
            close("J column vs FD of x", J.col(j).as_mat(), fd.as_ref(), TOL * scale(&case) * w)?;
        }
    }

    /// `J̇(θ, θ̇)` is the derivative of `J(θ + t θ̇)` at `t = 0`.
    #[test]
    fn jacobian_rate_is_derivative_of_jacobian(case in pose_case()) {
        let ChainCase { theta, dtheta, .. } = &case.base;
        let w = omega(dtheta);
        let fd = derivative(1e-2 / w, |t| jacobian(&case.map, &along(theta, dtheta, t)));
        let Jdot = jacobian_rate(&case.map, theta, dtheta);
        close("Jdot vs FD of J", Jdot.as_ref(), fd.as_ref(), TOL * scale(&case) * 2.0 * w)?;
    }

    /// `Σ ∂²J/∂θ_k∂θ_l u_k w_l` is the derivative of `J̇(θ + t w, u)` at `t = 0`.
    #[test]
    fn second_rate_is_derivative_of_jacobian_rate(case in pose_case()) {
        let ChainCase { theta, dtheta: u, w, .. } = &case.base;
        let s = 2.0 * omega(u) * omega(w);
        let fd = derivative(1e-2 / omega(w), |t| jacobian_rate(&case.map, &along(theta, w, t), u));
        let second = second_rate(&case.map, theta, u, w);
        close("second rate vs FD of Jdot", second.as_ref(), fd.as_ref(), TOL * scale(&case) * s)?;
    }

    /// Along `θ(t) = θ + t θ̇ + t²/2 θ̈`, `t ∈ [0, T]`, `T = 0.1 / ω`, the
    /// integral of `ẋ = J(θ(t)) θ̇(t)` (composite Simpson, 16 intervals of
    /// `Δ = T/16`) is `x(θ(T)) − x(θ(0))`. Simpson's error is
    /// `T Δ⁴ max|x⁽⁵⁾| / 180 ≤ (ωΔ)⁴ (ωT) scale / 180 ≈ 10⁻¹² scale`;
    /// tolerance `10⁻¹¹ · scale`, ten times that plus rounding.
    #[test]
    fn integrated_rate_is_pose_change(case in pose_case()) {
        let ChainCase { theta, dtheta, ddtheta, .. } = &case.base;
        let w = omega(dtheta) + (0..ddtheta.nrows()).map(|i| ddtheta[i].abs()).sum::<f64>();
        let (T, intervals) = (0.1 / w, 16);
        let rate = |t: f64| {
            let path = theta + dtheta * t + ddtheta * (0.5 * t * t);
            let velocity = dtheta + ddtheta * t;
            jacobian(&case.map, &path) * velocity
        };
        let step = T / intervals as f64;
        let mut integral = rate(0.0) + rate(T);
        for k in 1..intervals {
            integral += rate(k as f64 * step) * if k % 2 == 1 { 4.0 } else { 2.0 };
        }
        let integral = integral * (step / 3.0);
        let end = theta + dtheta * T + ddtheta * (0.5 * T * T);
        let change = position(&case.map, &end) - position(&case.map, theta);
        close("integral of J thetadot vs x change", integral.as_mat(), change.as_ref(), 1e-11 * scale(&case))?;
    }

    /// `Redundancy` accepts the 6×n Jacobian (away from its singularities):
    /// `J J⁺ = I₆` (eq. 6), `J (I − J⁺J) = 0` (eq. 11), and the projector has
    /// trace (= rank) `n − 6`, one self-motion direction for the Panda.
    #[test]
    fn redundancy_resolves_pose_jacobian(case in pose_case()) {
        let ChainCase { theta, dtheta, .. } = &case.base;
        let n = case.map.dof();
        let (J, Jdot) = (jacobian(&case.map, theta), jacobian_rate(&case.map, theta, dtheta));
        let mut r = Redundancy::new(n, 6).unwrap();
        match r.update(J.as_ref(), Jdot.as_ref(), common::DELTA) {
            Err(KinematicsError::Singular { .. }) => return Err(TestCaseError::reject("sigma_min(J) < delta")),
            other => other.unwrap(),
        }
        let tol = common::static_tol(&r);
        close("J J+", (&J * r.pseudo_inverse()).as_ref(), Mat::<f64>::identity(6, 6).as_ref(), tol)?;
        let P = r.null_space_projector();
        close("J (I - J+J)", (&J * P).as_ref(), Mat::<f64>::zeros(6, n).as_ref(), tol * J.norm_l2())?;
        let trace = Mat::from_fn(1, 1, |_, _| (0..n).map(|i| P[(i, i)]).sum::<f64>());
        let rank = Mat::from_fn(1, 1, |_, _| (n - 6) as f64);
        close("trace(I - J+J)", trace.as_ref(), rank.as_ref(), tol * n as f64)?;
    }
}

/// A 7-joint Panda pose map with `R_ref = R(θ) exp([s]ₓ)`, `‖s‖ = angle`,
/// and that `θ`.
fn panda_at(angle: f64) -> (ChainPoseMap, Col<f64>) {
    let chain = panda();
    let theta = Col::from_fn(7, |i| 0.3 + 0.2 * i as f64);
    let reference = ChainPoseMap::tool_orientation(&chain, theta.as_ref()).unwrap()
        * UnitQuaternion::from_scaled_axis(Vector3::new(0.6, -0.48, 0.64) * angle);
    (ChainPoseMap::new(&chain, reference).unwrap(), theta)
}

#[test]
fn orientation_singularity_is_refused() {
    let limit = PI - ChainPoseMap::ANGLE_MARGIN;
    for (angle, refused) in [(limit - 0.01, false), (limit + 0.01, true), (PI, true)] {
        let (map, theta) = panda_at(angle);
        let mut ws = map.workspace();
        let (mut x, mut J) = (Col::zeros(6), Mat::zeros(6, 7));
        let results = [
            map.position(&mut ws, theta.as_ref(), x.as_mut()),
            map.jacobian(&mut ws, theta.as_ref(), J.as_mut()),
            map.jacobian_rate(&mut ws, theta.as_ref(), theta.as_ref(), J.as_mut()),
            map.jacobian_second_rate(
                &mut ws,
                theta.as_ref(),
                theta.as_ref(),
                theta.as_ref(),
                J.as_mut(),
            ),
        ];
        for result in results {
            if refused {
                assert!(
                    matches!(result, Err(KinematicsError::OrientationSingular { angle: a, limit: l })
                        if (a - angle.min(PI)).abs() < 1e-9 && l == limit),
                    "{angle}: {result:?}"
                );
            } else {
                assert_eq!(result, Ok(()), "{angle}");
            }
        }
    }
}

/// An n-joint arm of revolute joints with alternating z / y axes.
fn arm(n: usize) -> SerialChain {
    let joints = (0..n)
        .map(|i| {
            let axis = if i % 2 == 0 {
                Vector3::z()
            } else {
                Vector3::y()
            };
            Joint::revolute(
                format!("joint{i}"),
                Isometry3::translation(0.0, 0.0, 0.3),
                axis,
            )
            .unwrap()
        })
        .collect();
    let bodies = (0..n).map(body).collect();
    SerialChain::new(joints, bodies, Vector3::new(0.0, 0.0, -9.81)).unwrap()
}

#[test]
fn chains_of_six_or_fewer_joints_are_refused() {
    for n in 1..=6 {
        assert_eq!(
            ChainPoseMap::new(&arm(n), UnitQuaternion::identity()),
            Err(KinematicsError::NotRedundant { n, m: 6 })
        );
    }
    assert!(ChainPoseMap::new(&arm(7), UnitQuaternion::identity()).is_ok());
}

fn is_dimension(r: Result<(), KinematicsError>, name: &str) -> bool {
    matches!(r, Err(KinematicsError::Dimension { what, .. }) if what == name)
}

fn is_non_finite<T: std::fmt::Debug>(r: Result<T, KinematicsError>, name: &str, at: usize) -> bool {
    matches!(r, Err(KinematicsError::NonFinite { what, index, .. }) if what == name && index == at)
}

#[test]
fn wrong_sizes_are_refused() {
    let (map, good) = panda_at(0.5);
    let mut ws = map.workspace();
    let short = Col::<f64>::zeros(6);
    let (mut x, mut x_bad) = (Col::zeros(6), Col::zeros(3));
    let (mut J, mut J_bad) = (Mat::zeros(6, 7), Mat::zeros(3, 7));
    assert!(is_dimension(
        map.position(&mut ws, short.as_ref(), x.as_mut()),
        "theta"
    ));
    assert!(is_dimension(
        map.position(&mut ws, good.as_ref(), x_bad.as_mut()),
        "x output"
    ));
    assert!(is_dimension(
        map.jacobian(&mut ws, good.as_ref(), J_bad.as_mut()),
        "J output"
    ));
    assert!(is_dimension(
        map.jacobian_rate(&mut ws, good.as_ref(), short.as_ref(), J.as_mut()),
        "dtheta"
    ));
    assert!(is_dimension(
        map.jacobian_rate(&mut ws, good.as_ref(), good.as_ref(), J_bad.as_mut()),
        "Jdot output"
    ));
    for (u, w, name) in [(&short, &good, "u"), (&good, &short, "w")] {
        assert!(is_dimension(
            map.jacobian_second_rate(&mut ws, good.as_ref(), u.as_ref(), w.as_ref(), J.as_mut()),
            name
        ));
    }
    assert!(is_dimension(
        map.jacobian_second_rate(
            &mut ws,
            good.as_ref(),
            good.as_ref(),
            good.as_ref(),
            J_bad.as_mut()
        ),
        "second-rate output"
    ));
    let mut other_ws = ChainPoseMap::new(&arm(8), UnitQuaternion::identity())
        .unwrap()
        .workspace();
    assert!(is_dimension(
        map.position(&mut other_ws, good.as_ref(), x.as_mut()),
        "workspace"
    ));
    assert!(matches!(
        ChainPoseMap::tool_orientation(&panda(), short.as_ref()),
        Err(KinematicsError::Dimension { what: "theta0", .. })
    ));
}

#[test]
fn non_finite_entries_are_refused() {
    let (map, good) = panda_at(0.5);
    let mut ws = map.workspace();
    let nan = Col::from_fn(7, |i| if i == 3 { f64::NAN } else { 0.0 });
    let (mut x, mut J) = (Col::zeros(6), Mat::zeros(6, 7));
    assert!(is_non_finite(
        map.position(&mut ws, nan.as_ref(), x.as_mut()),
        "theta",
        3
    ));
    assert!(is_non_finite(
        map.jacobian(&mut ws, nan.as_ref(), J.as_mut()),
        "theta",
        3
    ));
    assert!(is_non_finite(
        map.jacobian_rate(&mut ws, good.as_ref(), nan.as_ref(), J.as_mut()),
        "dtheta",
        3
    ));
    for (u, w, name) in [(&nan, &good, "u"), (&good, &nan, "w")] {
        assert!(is_non_finite(
            map.jacobian_second_rate(&mut ws, good.as_ref(), u.as_ref(), w.as_ref(), J.as_mut()),
            name,
            3
        ));
    }
    assert!(is_non_finite(
        ChainPoseMap::tool_orientation(&panda(), nan.as_ref()),
        "theta0",
        3
    ));
    let bad = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(f64::NAN, 0.0, 0.0, 0.0));
    assert!(is_non_finite(
        ChainPoseMap::new(&panda(), bad),
        "reference",
        0
    ));
    let zero = UnitQuaternion::new_unchecked(nalgebra::Quaternion::new(0.0, 0.0, 0.0, 0.0));
    assert!(is_non_finite(
        ChainPoseMap::new(&panda(), zero),
        "reference",
        0
    ));
}

#[test]
fn panda_evaluations_do_not_allocate() {
    let (map, theta) = panda_at(0.5);
    let mut ws = map.workspace();
    let dtheta = Col::from_fn(7, |i| 0.1 - 0.05 * i as f64);
    let mut x = Col::zeros(6);
    let [mut J, mut Jdot, mut second] = [0; 3].map(|_| Mat::zeros(6, 7));
    let mut results = Vec::with_capacity(4);
    let info = allocation_counter::measure(|| {
        results.push(map.position(&mut ws, theta.as_ref(), x.as_mut()));
        results.push(map.jacobian(&mut ws, theta.as_ref(), J.as_mut()));
        results.push(map.jacobian_rate(&mut ws, theta.as_ref(), dtheta.as_ref(), Jdot.as_mut()));
        results.push(map.jacobian_second_rate(
            &mut ws,
            theta.as_ref(),
            dtheta.as_ref(),
            theta.as_ref(),
            second.as_mut(),
        ));
    });
    assert_eq!(info.count_total, 0, "{} allocations", info.count_total);
    assert!(results.iter().all(Result::is_ok), "{results:?}");
    assert!(second.norm_max() > 0.0 && Jdot.norm_max() > 0.0 && x.norm_max() > 0.0);
}
