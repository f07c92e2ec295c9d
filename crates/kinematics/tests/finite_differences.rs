//! Analytic derivatives against fourth-order central differences
//! (`common::derivative`): `J` of `x`, `J̇` of `J`, the second rate of `J̇`,
//! `d/dt J⁺` of `J⁺` and `d/dt(J⁺J)` (eq. 13) of `J⁺J`, all along `θ + t u`.
//!
//! Steps and tolerances: along a direction with rate scale `ω = 1 + Σ|uᵢ|`
//! the k-th t-derivative of a link term is bounded by `lₖ ωᵏ`, so the step is
//! `h = 10⁻² / ω` and the truncation error `≈ (hω)⁴/30 ≈ 3·10⁻¹⁰` relative to
//! the derivative's scale. `J⁺` varies on the faster scale `ω(1 + κ)` (κ as
//! in `common::kappa`), so its step is divided by `(1 + κ)` too. The
//! tolerance is `10⁻⁷` times the derivative's scale.
#![allow(non_snake_case)]

mod common;

use common::{
    Case, DELTA, along, case, close, derivative, jacobian, jacobian_rate, omega, position, resolve,
    resolved,
};
use faer::Mat;
use proptest::prelude::*;
use selfmotion_kinematics::TaskMap;

/// Total link length `Σ lₖ` (m): the scale of `x` and of every derivative of `J`.
fn reach(case: &Case) -> f64 {
    case.map.lengths().iter().sum()
}

/// `(J⁺(θ + t θ̇), J(θ + t θ̇))` with a looser bound, so that the stencil's
/// points near `θ` are never refused.
fn pseudo_inverse_along(case: &Case, t: f64) -> Result<(Mat<f64>, Mat<f64>), TestCaseError> {
    let theta = along(&case.theta, &case.dtheta, t);
    let r = resolve(&case.map, &theta, &case.dtheta, DELTA / 2.0)?;
    Ok((r.pseudo_inverse().to_owned(), r.jacobian().to_owned()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Each column of `J(θ)` is the derivative of `x(θ)` along that joint, eq. (4).
    #[test]
    fn jacobian_is_derivative_of_position(case in case()) {
        let J = jacobian(&case.map, &case.theta);
        let n = case.map.dof();
        for j in 0..n {
            let e = faer::Col::from_fn(n, |i| if i == j { 1.0 } else { 0.0 });
            let h = 1e-2 / omega(&e);
            let fd = derivative(h, |t| position(&case.map, &along(&case.theta, &e, t)));
            close("J column vs FD of x", J.col(j).as_mat(), fd.as_ref(), 1e-7 * (1.0 + reach(&case)))?;
        }
    }

    /// `J̇(θ, θ̇)` is the derivative of `J(θ + t θ̇)` at `t = 0`.
    #[test]
    fn jacobian_rate_is_derivative_of_jacobian(case in case()) {
        let w = omega(&case.dtheta);
        let fd = derivative(1e-2 / w, |t| jacobian(&case.map, &along(&case.theta, &case.dtheta, t)));
        let Jdot = jacobian_rate(&case.map, &case.theta, &case.dtheta);
        close("Jdot vs FD of J", Jdot.as_ref(), fd.as_ref(), 1e-7 * reach(&case) * w)?;
    }

    /// `Σ ∂²J/∂θᵢ∂θⱼ uᵢwⱼ` is the derivative of `J̇(θ + t w, u)` at `t = 0`.
    #[test]
    fn second_rate_is_derivative_of_jacobian_rate(case in case()) {
        let (u, w) = (&case.dtheta, &case.w);
        let scale = omega(u) * omega(w);
        let fd = derivative(1e-2 / omega(w), |t| jacobian_rate(&case.map, &along(&case.theta, w, t), u));
        let mut ws = case.map.workspace();
        let mut second = Mat::zeros(case.map.task_dim(), case.map.dof());
        case.map
            .jacobian_second_rate(&mut ws, case.theta.as_ref(), u.as_ref(), w.as_ref(), second.as_mut())
            .unwrap();
        close("second rate vs FD of Jdot", second.as_ref(), fd.as_ref(), 1e-7 * reach(&case) * scale)?;
    }

    /// `d/dt J⁺` is the derivative of `J⁺(θ + t θ̇)` at `t = 0`.
    #[test]
    fn pseudo_inverse_rate_is_derivative_of_pseudo_inverse(case in case()) {
        let r = resolved(&case)?;
        let (w, kappa) = (omega(&case.dtheta), common::kappa(&r));
        let h = 1e-2 / (w * (1.0 + kappa));
        let mut failure = None;
        let fd = derivative(h, |t| match pseudo_inverse_along(&case, t) {
            Ok((Jp, _)) => Jp,
            Err(e) => { failure = Some(e); Mat::zeros(case.map.dof(), case.map.task_dim()) }
        });
        if let Some(e) = failure { return Err(e); }
        let scale = r.pseudo_inverse().norm_l2() * w * (1.0 + kappa);
        close("d/dt J+ vs FD of J+", r.pseudo_inverse_rate().unwrap(), fd.as_ref(), 1e-7 * scale)?;
    }

    /// Eq. (13): `d/dt(J⁺J)` is the derivative of `J⁺J(θ + t θ̇)` at `t = 0`.
    #[test]
    fn eq13_projection_rate_is_derivative_of_projection(case in case()) {
        let r = resolved(&case)?;
        let (w, kappa) = (omega(&case.dtheta), common::kappa(&r));
        let h = 1e-2 / (w * (1.0 + kappa));
        let mut failure = None;
        let fd = derivative(h, |t| match pseudo_inverse_along(&case, t) {
            Ok((Jp, J)) => Jp * J,
            Err(e) => { failure = Some(e); Mat::zeros(case.map.dof(), case.map.dof()) }
        });
        if let Some(e) = failure { return Err(e); }
        close("d/dt(J+J) vs FD of J+J", r.projection_rate().unwrap(), fd.as_ref(), 1e-7 * w * (1.0 + kappa))?;
    }
}
