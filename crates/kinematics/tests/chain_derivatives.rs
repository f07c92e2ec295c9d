//! The spatial chain's analytic derivatives against fourth-order central
//! differences on random chains (n = 4..8, random axes, origins, base and
//! tool, one joint in four prismatic): `J` of `x`, `J̇` of `J`, the second
//! rate of `J̇`, and `J̇θ̇ + Jθ̈` against the second derivative of `x` along
//! a curved path.
//!
//! Steps and tolerances: along a direction with rate scale `ω = 1 + Σ|uᵢ|`
//! (`common::omega`) every product of joint motions has k-th derivative of
//! order `reach · ωᵏ` (`chain_fixtures::reach`), so the step `h = 10⁻² / ω`
//! gives a truncation error `≈ (hω)⁴/30 ≈ 3·10⁻¹⁰` (first derivative) or
//! `(hω)⁴/90` (second) relative to that scale, and rounding `≈ ε / (hω)` or
//! `ε / (hω)²` (below `10⁻¹¹`). The tolerance is `10⁻⁹` times the scale,
//! three times the truncation bound.
#![allow(non_snake_case)]

mod chain_fixtures;
mod common;

use chain_fixtures::{ChainCase, case, jacobian, jacobian_rate, position, reach, second_rate};
use common::{along, close, derivative, omega};
use faer::{Col, Mat};
use proptest::prelude::*;
use selfmotion_kinematics::TaskMap;

/// Relative tolerance of the finite-difference checks (see the module doc).
const TOL: f64 = 1e-9;

/// Fourth-order central second difference
/// `f''(0) ≈ [−f(2h) + 16f(h) − 30f(0) + 16f(−h) − f(−2h)] / 12h²`,
/// truncation error `h⁴ f⁽⁶⁾ / 90`.
fn second_derivative(h: f64, mut f: impl FnMut(f64) -> Mat<f64>) -> Mat<f64> {
    let (m2, m1, z, p1, p2) = (f(-2.0 * h), f(-h), f(0.0), f(h), f(2.0 * h));
    ((&m1 + &p1) * 16.0 - (&m2 + &p2) - z * 30.0) * (1.0 / (12.0 * h * h))
}

fn unit(n: usize, j: usize) -> Col<f64> {
    Col::from_fn(n, |i| if i == j { 1.0 } else { 0.0 })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Each column of `J(θ)` is the derivative of `x(θ)` along that joint, eq. (4).
    #[test]
    fn jacobian_is_derivative_of_position(case in case()) {
        let J = jacobian(&case.map, &case.theta);
        let n = case.map.dof();
        for j in 0..n {
            let e = unit(n, j);
            let w = omega(&e);
            let fd = derivative(1e-2 / w, |t| position(&case.map, &along(&case.theta, &e, t)));
            close("J column vs FD of x", J.col(j).as_mat(), fd.as_ref(), TOL * reach(&case) * w)?;
        }
    }

    /// `J̇(θ, θ̇)` is the derivative of `J(θ + t θ̇)` at `t = 0`.
    #[test]
    fn jacobian_rate_is_derivative_of_jacobian(case in case()) {
        let w = omega(&case.dtheta);
        let fd = derivative(1e-2 / w, |t| jacobian(&case.map, &along(&case.theta, &case.dtheta, t)));
        let Jdot = jacobian_rate(&case.map, &case.theta, &case.dtheta);
        close("Jdot vs FD of J", Jdot.as_ref(), fd.as_ref(), TOL * reach(&case) * 2.0 * w)?;
    }

    /// `Σ ∂²J/∂θ_k∂θ_l u_k w_l` is the derivative of `J̇(θ + t w, u)` at `t = 0`.
    #[test]
    fn second_rate_is_derivative_of_jacobian_rate(case in case()) {
        let (u, w) = (&case.dtheta, &case.w);
        let scale = 2.0 * omega(u) * omega(w);
        let fd = derivative(1e-2 / omega(w), |t| jacobian_rate(&case.map, &along(&case.theta, w, t), u));
        let second = second_rate(&case.map, &case.theta, u, w);
        close("second rate vs FD of Jdot", second.as_ref(), fd.as_ref(), TOL * reach(&case) * scale)?;
    }

    /// Along `θ(t) = θ + t θ̇ + t²/2 θ̈`, `ẍ = J̇(θ, θ̇) θ̇ + J(θ) θ̈`.
    #[test]
    fn acceleration_is_second_derivative_of_position(case in case()) {
        let ChainCase { map, theta, dtheta, ddtheta, .. } = &case;
        let w = omega(dtheta) + (0..ddtheta.nrows()).map(|i| ddtheta[i].abs()).sum::<f64>();
        let path = |t: f64| theta + dtheta * t + ddtheta * (0.5 * t * t);
        let fd = second_derivative(1e-2 / w, |t| position(map, &path(t)));
        let analytic = jacobian_rate(map, theta, dtheta) * dtheta + jacobian(map, theta) * ddtheta;
        close("Jdot thetadot + J thetaddot vs FD of x", analytic.as_mat(), fd.as_ref(), TOL * reach(&case) * w * w)?;
    }
}
