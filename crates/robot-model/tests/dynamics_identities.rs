//! Identities every model must satisfy (eqs. 1 and 3), checked by routes
//! independent of the model's own derivation: finite differences of `M`,
//! Christoffel symbols, the potential energy, linearity.
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::{Col, ColRef, Mat};
use proptest::prelude::*;
use selfmotion_model::{Dynamics, PaperArm, PlanarArm, Plane};

/// A potential energy `U(θ)` (J).
type Potential<'a> = &'a dyn Fn(ColRef<'_, f64>) -> f64;

/// Central-difference step for the finite differences.
const H: f64 = 1e-5;
/// Relative tolerance of the exact identities (rounding only).
const EXACT: f64 = 1e-10;
/// Relative tolerance of the finite-difference checks (O(H²) truncation).
const FD: f64 = 1e-6;

/// `∂M/∂θ_k` by central differences.
fn dM<D: Dynamics>(
    e: &mut Eval<D>,
    th: ColRef<'_, f64>,
    phi: ColRef<'_, f64>,
    k: usize,
) -> Mat<f64> {
    let ek = unit(th.nrows(), k);
    let plus = e.m(shifted(th, H, ek.as_ref()).as_ref(), phi);
    let minus = e.m(shifted(th, -H, ek.as_ref()).as_ref(), phi);
    (plus - minus) * (0.5 / H)
}

/// The Christoffel Coriolis matrix `C_ij = Σ_k ½(∂_k M_ij + ∂_j M_ik − ∂_i M_jk) θ̇_k`.
fn christoffel<D: Dynamics>(
    e: &mut Eval<D>,
    th: ColRef<'_, f64>,
    dth: ColRef<'_, f64>,
    phi: ColRef<'_, f64>,
) -> Mat<f64> {
    let n = th.nrows();
    let d: Vec<Mat<f64>> = (0..n).map(|k| dM(e, th, phi, k)).collect();
    Mat::from_fn(n, n, |i, j| {
        (0..n)
            .map(|k| 0.5 * (d[k][(i, j)] + d[j][(i, k)] - d[i][(j, k)]) * dth[k])
            .sum()
    })
}

/// Every identity of the brief at one state, for one model and its true `φ`.
/// `potential`, if given, is the potential energy `U(θ)` (J) computed from the
/// physical data, so that `N(θ, 0) = ∇U`.
fn check_identities<D: Dynamics>(
    e: &mut Eval<D>,
    phi: ColRef<'_, f64>,
    [th, dth, ddth, v]: &[Col<f64>; 4],
    potential: Option<Potential<'_>>,
) {
    let n = e.model.dof();
    let (th, dth, ddth, v) = (th.as_ref(), dth.as_ref(), ddth.as_ref(), v.as_ref());
    let M = e.m(th, phi);
    let N = e.nl(th, dth, phi);
    let Mdot = e.mdot(th, dth, phi);

    // Eq. (3): Y φ = M θ̈ + N with Y = Y_M(θ, θ̈) + Y_N(θ, θ̇).
    let Y = e.y_m(th, ddth) + e.y_n(th, dth);
    assert_close_col(
        (&Y * phi).as_ref(),
        (&M * ddth + &N).as_ref(),
        EXACT,
        "Y phi = M ddq + N",
    );

    // inertia(φ) column k equals Y_M(θ, e_k) φ.
    let from_regressor = Mat::from_fn(n, n, |i, k| {
        let col = e.y_m(th, unit(n, k).as_ref()) * phi;
        col[i]
    });
    assert_close(
        M.as_ref(),
        from_regressor.as_ref(),
        EXACT,
        "M columns = Y_M(e_k) phi",
    );

    // M symmetric positive definite (physical φ).
    assert_close(M.as_ref(), M.transpose(), EXACT, "M symmetric");
    assert!(
        lambda_min(M.as_ref()) > 0.0,
        "M not positive definite: {:?}",
        eigenvalues(M.as_ref())
    );

    // Ṁ against a central difference of M along θ̇.
    let fd_Mdot = (e.m(shifted(th, H, dth).as_ref(), phi)
        - e.m(shifted(th, -H, dth).as_ref(), phi))
        * (0.5 / H);
    assert_close(Mdot.as_ref(), fd_Mdot.as_ref(), FD, "Mdot vs FD of M");

    // Ṁ − 2C skew-symmetric, θ̇ᵀ(Ṁ − 2C)θ̇ = 0, with C from Christoffel symbols.
    let C = christoffel(e, th, dth, phi);
    let S = &Mdot - &C * 2.0;
    assert_close(S.as_ref(), (-S.transpose()).as_ref(), FD, "Mdot - 2C skew");
    let quad = (dth.transpose() * &S * dth).abs();
    assert!(
        quad <= FD * (1.0 + max_abs(Mdot.as_ref())) * (1.0 + max_abs(dth.as_mat())).powi(2),
        "dq'(Mdot-2C)dq = {quad}"
    );

    // N − Fθ̇ − G = C θ̇, splitting N by parity in θ̇: Fθ̇ is odd, C(θ̇)θ̇ even, G = N(θ, 0).
    let N_minus = e.nl(th, (-dth.to_owned()).as_ref(), phi);
    let G = e.nl(th, Col::<f64>::zeros(n).as_ref(), phi);
    let even = (&N + &N_minus) * 0.5 - &G;
    assert_close_col(
        even.as_ref(),
        (&C * dth).as_ref(),
        FD,
        "N - F dq - G = C dq",
    );

    // Y_Ṁ against a central difference of Y_M along θ̇, at fixed v.
    let fd_YMdot = (e.y_m(shifted(th, H, dth).as_ref(), v)
        - e.y_m(shifted(th, -H, dth).as_ref(), v))
        * (0.5 / H);
    let YMdot = e.y_mdot(th, dth, v);
    assert_close(YMdot.as_ref(), fd_YMdot.as_ref(), FD, "Y_Mdot vs FD of Y_M");
    assert_close_col(
        (&YMdot * phi).as_ref(),
        (&Mdot * v).as_ref(),
        EXACT,
        "Y_Mdot phi = Mdot v",
    );

    // Linearity in v of Y_M and Y_Ṁ.
    let (a, b) = (0.7, -1.3);
    let combo = &v.to_owned() * a + ddth * b;
    assert_close(
        e.y_m(th, combo.as_ref()).as_ref(),
        (e.y_m(th, v) * a + e.y_m(th, ddth) * b).as_ref(),
        EXACT,
        "Y_M linear in v",
    );
    assert_close(
        e.y_mdot(th, dth, combo.as_ref()).as_ref(),
        (e.y_mdot(th, dth, v) * a + e.y_mdot(th, dth, ddth) * b).as_ref(),
        EXACT,
        "Y_Mdot linear in v",
    );

    // Gravity against the finite-difference gradient of the potential energy.
    if let Some(u) = potential {
        let grad = Col::from_fn(n, |k| {
            let ek = unit(n, k);
            (u(shifted(th, H, ek.as_ref()).as_ref()) - u(shifted(th, -H, ek.as_ref()).as_ref()))
                * (0.5 / H)
        });
        assert_close_col(G.as_ref(), grad.as_ref(), FD, "G = grad U");
    }
}

/// Potential energy `U = g Σ_j m_j y_cj` of a vertical arm, from its links:
/// the centre of mass of link j is at height `Σ_{i<j} l_i sin q_i + c_j sin q_j`.
fn potential_energy(arm: &PlanarArm) -> Option<impl Fn(ColRef<'_, f64>) -> f64 + '_> {
    let Plane::Vertical { gravity } = arm.plane() else {
        return None;
    };
    Some(move |th: ColRef<'_, f64>| {
        let (mut q, mut y, mut u) = (0.0, 0.0, 0.0);
        for (j, link) in arm.links().iter().enumerate() {
            q += th[j];
            u += gravity * link.mass * (y + link.com * q.sin());
            y += link.length * q.sin();
        }
        u
    })
}

fn arm_and_state() -> impl Strategy<Value = (PlanarArm, [Col<f64>; 4])> {
    planar_arm().prop_flat_map(|arm| {
        let n = arm.dof();
        (Just(arm), state(n))
    })
}

proptest! {
    #[test]
    fn planar_arm_identities((arm, s) in arm_and_state()) {
        let phi = arm.parameters();
        let u = potential_energy(&arm);
        let mut e = Eval::new(arm.clone());
        check_identities(&mut e, phi.as_ref(), &s, u.as_ref().map(|f| f as Potential<'_>));
    }

    #[test]
    fn paper_arm_identities(s in state(3)) {
        let mut e = Eval::new(PaperArm);
        check_identities(&mut e, PaperArm::printed_parameters().as_ref(), &s, None);
    }
}

/// A vertical arm really has gravity torques (so the gradient check above is not vacuous).
#[test]
fn vertical_arm_has_gravity() {
    let arm = PlanarArm::new(&PaperArm::links(), Plane::Vertical { gravity: 9.81 }).unwrap();
    let mut e = Eval::new(arm.clone());
    let g = e.nl(
        col(&[0.0, 0.0, 0.0]).as_ref(),
        col(&[0.0; 3]).as_ref(),
        arm.parameters().as_ref(),
    );
    // Stretched horizontally: joint 1 carries the whole arm's weight moment.
    let links = PaperArm::links();
    let moment: f64 = {
        let mut x = 0.0;
        let mut m = 0.0;
        for l in &links {
            m += l.mass * (x + l.com);
            x += l.length;
        }
        9.81 * m
    };
    assert!(
        (g[0] - moment).abs() < 1e-12 * moment,
        "{} vs {moment}",
        g[0]
    );
}
