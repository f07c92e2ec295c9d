//! The pseudo-inverse and projector identities of the paper's section 3,
//! eqs. (6)–(16), as matrix identities on the outputs of `Redundancy`, on the
//! paper arm and random planar arms (m = 2, 3) away from singularities.
//!
//! Tolerances: `1e-13 (1 + κ)²` for identities in `J`, `J⁺` only and
//! `1e-13 (1 + κ)³ (1 + ‖J̇‖‖J⁺‖)` for those with rates, `κ = ‖J‖_F ‖J⁺‖_F`
//! (see `common::static_tol`, `common::rate_tol`).
#![allow(non_snake_case)]

mod common;

use common::{DELTA, case, close, rate_tol, resolved, static_tol};
use faer::linalg::solvers::Solve;
use faer::{Mat, Side};
use proptest::prelude::*;

fn identity(k: usize) -> Mat<f64> {
    Mat::identity(k, k)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// Eq. (6): `J J⁺ = I_m`.
    #[test]
    fn eq06_right_inverse(case in case()) {
        let r = resolved(&case)?;
        let JJp = r.jacobian() * r.pseudo_inverse();
        close("J J+ = I", JJp.as_ref(), identity(r.task_dim()).as_ref(), static_tol(&r))?;
    }

    /// Eq. (7), first: `J J⁺ J = J`.
    #[test]
    fn eq07_jacobian_reproduced(case in case()) {
        let r = resolved(&case)?;
        let JJpJ = r.jacobian() * r.pseudo_inverse() * r.jacobian();
        close("J J+ J = J", JJpJ.as_ref(), r.jacobian(), static_tol(&r))?;
    }

    /// Eq. (7), second: `J⁺ J J⁺ = J⁺`.
    #[test]
    fn eq07_pseudo_inverse_reproduced(case in case()) {
        let r = resolved(&case)?;
        let Jp = r.pseudo_inverse();
        let JpJJp = Jp * r.jacobian() * Jp;
        close("J+ J J+ = J+", JpJJp.as_ref(), Jp, static_tol(&r) * Jp.norm_l2())?;
    }

    /// Eq. (8), first: `(J⁺J)ᵀ = J⁺J`.
    #[test]
    fn eq08_row_projection_symmetric(case in case()) {
        let r = resolved(&case)?;
        let JpJ = r.pseudo_inverse() * r.jacobian();
        close("(J+ J)^T = J+ J", JpJ.transpose(), JpJ.as_ref(), static_tol(&r))?;
    }

    /// Eq. (8), second: `(JJ⁺)ᵀ = JJ⁺`.
    #[test]
    fn eq08_task_projection_symmetric(case in case()) {
        let r = resolved(&case)?;
        let JJp = r.jacobian() * r.pseudo_inverse();
        close("(J J+)^T = J J+", JJp.transpose(), JJp.as_ref(), static_tol(&r))?;
    }

    /// Eq. (9): `(I − J⁺J)(I − J⁺J) = I − J⁺J`.
    #[test]
    fn eq09_projector_idempotent(case in case()) {
        let r = resolved(&case)?;
        let P = r.null_space_projector();
        close("P P = P", (P * P).as_ref(), P, static_tol(&r))?;
    }

    /// Eq. (10): `(I − J⁺J)ᵀ = I − J⁺J`.
    #[test]
    fn eq10_projector_symmetric(case in case()) {
        let r = resolved(&case)?;
        let P = r.null_space_projector();
        close("P^T = P", P.transpose(), P, static_tol(&r))?;
    }

    /// Eq. (11), with the size of ERRATA E7: `J (I − J⁺J) = 0_{m×n}`.
    #[test]
    fn eq11_projector_in_null_space(case in case()) {
        let r = resolved(&case)?;
        let JP = r.jacobian() * r.null_space_projector();
        let zero = Mat::<f64>::zeros(r.task_dim(), r.dof());
        close("J P = 0", JP.as_ref(), zero.as_ref(), static_tol(&r))?;
    }

    /// Eq. (12), with the size of ERRATA E7: `(I − J⁺J) J⁺ = 0_{n×m}`.
    #[test]
    fn eq12_projector_annihilates_pseudo_inverse(case in case()) {
        let r = resolved(&case)?;
        let PJp = r.null_space_projector() * r.pseudo_inverse();
        let zero = Mat::<f64>::zeros(r.dof(), r.task_dim());
        close("P J+ = 0", PJp.as_ref(), zero.as_ref(), static_tol(&r) * r.pseudo_inverse().norm_l2())?;
    }

    /// Eq. (13) as an identity: `d/dt(J⁺J) = J_φ + J⁺J̇(I − J⁺J)`, its
    /// printed form from the other outputs.
    #[test]
    fn eq13_projection_rate_printed_form(case in case()) {
        let r = resolved(&case)?;
        let printed = r.j_phi() + r.pseudo_inverse() * r.jacobian_rate() * r.null_space_projector();
        close("d/dt(J+J) = J_phi + J+ Jdot P", r.projection_rate().unwrap(), printed.as_ref(), rate_tol(&r))?;
    }

    /// Eq. (14) as an identity: `J_φ = J̇⁺ J + J⁺ J̇ J⁺ J`, the definition
    /// evaluated from the other outputs.
    #[test]
    fn eq14_j_phi_definition(case in case()) {
        let r = resolved(&case)?;
        let (J, Jp) = (r.jacobian(), r.pseudo_inverse());
        let definition = r.pseudo_inverse_rate().unwrap() * J + Jp * r.jacobian_rate() * Jp * J;
        close("J_phi definition", r.j_phi(), definition.as_ref(), rate_tol(&r))?;
    }

    /// Eq. (15), with the size of ERRATA E7: `J J_φ = 0_{m×n}`.
    #[test]
    fn eq15_j_phi_in_null_space(case in case()) {
        let r = resolved(&case)?;
        let JJphi = r.jacobian() * r.j_phi();
        let zero = Mat::<f64>::zeros(r.task_dim(), r.dof());
        close("J J_phi = 0", JJphi.as_ref(), zero.as_ref(), rate_tol(&r))?;
    }

    /// Eq. (16): `(I − J⁺J) J_φ = J_φ`.
    #[test]
    fn eq16_projector_keeps_j_phi(case in case()) {
        let r = resolved(&case)?;
        let PJphi = r.null_space_projector() * r.j_phi();
        close("P J_phi = J_phi", PJphi.as_ref(), r.j_phi(), rate_tol(&r))?;
    }

    /// Eq. (5) by an independent route: `J⁺` equals `Jᵀ(JJᵀ)⁻¹` solved with
    /// faer's LLT, `I − J⁺J` is formed from it, and `σ_min` equals the
    /// smallest singular value of faer's SVD.
    #[test]
    fn eq05_matches_faer(case in case()) {
        let r = resolved(&case)?;
        let J = r.jacobian();
        let gram = J * J.transpose();
        let reference = gram.llt(Side::Lower).unwrap().solve(J).transpose().to_owned();
        let tol = static_tol(&r);
        close("J+ vs faer", r.pseudo_inverse(), reference.as_ref(), tol * reference.norm_l2())?;
        let projector = identity(r.dof()) - &reference * J;
        close("I - J+J vs faer", r.null_space_projector(), projector.as_ref(), tol)?;
        let sigma = *J.singular_values().unwrap().last().unwrap();
        prop_assert!(r.sigma_min() >= DELTA);
        prop_assert!((r.sigma_min() - sigma).abs() <= 1e-13 * (1.0 + J.norm_l2()) * (1.0 + common::kappa(&r)),
            "sigma_min {} vs svd {sigma}", r.sigma_min());
    }

    /// The documented closed form `d/dt J⁺ = (I − J⁺J) J̇ᵀ (JJᵀ)⁻¹ − J⁺ J̇ J⁺`,
    /// evaluated with faer's LLT.
    #[test]
    fn pseudo_inverse_rate_closed_form(case in case()) {
        let r = resolved(&case)?;
        let (J, Jdot) = (r.jacobian(), r.jacobian_rate());
        let llt = (J * J.transpose()).llt(Side::Lower).unwrap();
        let Jp = llt.solve(J).transpose().to_owned();
        let P = identity(r.dof()) - &Jp * J;
        let first = (&P * llt.solve(Jdot).transpose()).to_owned();
        let closed = first - &Jp * Jdot * &Jp;
        close("d/dt J+ closed form", r.pseudo_inverse_rate().unwrap(), closed.as_ref(), rate_tol(&r) * Jp.norm_l2())?;
    }
}
