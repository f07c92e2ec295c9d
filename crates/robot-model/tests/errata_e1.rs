//! ERRATA E1: the printed φ are the base parameters of point masses at
//! mid-link; the printed m13, m23 make M indefinite, the corrected ones do not.
#![allow(non_snake_case)]

mod common;

use common::*;
use faer::Mat;
use selfmotion_model::{Dynamics, PaperArm};

/// Printed values and their number of decimals.
const PRINTED: [(f64, i32); 9] = [
    (1.2746, 4),
    (0.39464, 5),
    (0.0512, 4),
    (0.4752, 4),
    (0.128, 3),
    (0.1152, 4),
    (8.0, 0),
    (8.0, 0),
    (8.0, 0),
];

#[test]
fn parameters_from_links_match_printed_rounding() {
    let phi = PaperArm::parameters_from_links(&PaperArm::links());
    let printed = PaperArm::printed_parameters();
    for (i, (value, decimals)) in PRINTED.iter().enumerate() {
        assert_eq!(printed[i], *value);
        let half_unit = 0.5 * 10f64.powi(-decimals);
        assert!(
            (phi[i] - value).abs() <= half_unit + 1e-15,
            "phi{} = {} vs printed {value}",
            i + 1,
            phi[i]
        );
    }
    // φ1 is the one the paper rounds: exact 1.27464.
    assert!((phi[0] - 1.27464).abs() < 1e-12);
}

/// eq. (68)'s M exactly as printed (m13 = φ2 + φ5c23 + φ6c3, m23 = φ2 + φ6c3).
fn printed_uncorrected_inertia(phi: &[f64], t2: f64, t3: f64) -> Mat<f64> {
    let (c2, c3, c23) = (t2.cos(), t3.cos(), (t2 + t3).cos());
    let m11 = phi[0] + 2.0 * phi[3] * c2 + 2.0 * phi[4] * c23 + 2.0 * phi[5] * c3;
    let m12 = phi[1] + phi[3] * c2 + phi[4] * c23 + 2.0 * phi[5] * c3;
    let m13 = phi[1] + phi[4] * c23 + phi[5] * c3;
    let m22 = phi[1] + 2.0 * phi[5] * c3;
    let m23 = phi[1] + phi[5] * c3;
    let m33 = phi[2];
    let m = [[m11, m12, m13], [m12, m22, m23], [m13, m23, m33]];
    Mat::from_fn(3, 3, |i, j| m[i][j])
}

/// Grid over (θ2, θ3) ∈ [−π, π]² (θ1 does not enter M).
fn grid() -> impl Iterator<Item = (f64, f64)> {
    let k = 90;
    let step = 2.0 * std::f64::consts::PI / k as f64;
    (0..=k).flat_map(move |i| {
        (0..=k).map(move |j| {
            (
                -std::f64::consts::PI + i as f64 * step,
                -std::f64::consts::PI + j as f64 * step,
            )
        })
    })
}

#[test]
fn printed_inertia_is_indefinite() {
    let phi: Vec<f64> = PaperArm::printed_parameters().iter().copied().collect();
    let min = grid()
        .map(|(t2, t3)| lambda_min(printed_uncorrected_inertia(&phi, t2, t3).as_ref()))
        .fold(f64::INFINITY, f64::min);
    assert!(
        (min + 0.42).abs() < 0.01,
        "min eigenvalue of the printed M: {min}"
    );
}

#[test]
fn corrected_inertia_is_positive_definite_on_grid() {
    let phi = PaperArm::printed_parameters();
    let mut e = Eval::new(PaperArm);
    let min = grid()
        .map(|(t2, t3)| lambda_min(e.m(col(&[0.3, t2, t3]).as_ref(), phi.as_ref()).as_ref()))
        .fold(f64::INFINITY, f64::min);
    // ERRATA E1: about 0.0027, at the stretched arm.
    assert!(
        min > 0.002 && min < 0.0035,
        "min eigenvalue of the corrected M: {min}"
    );
    assert_eq!(e.model.dof(), 3);
}
