//! The admissible set of a certificate with several blocks whose coefficient
//! matrices are mostly zero (the shape of a spatial chain's: each block depends
//! on a few parameters only): `h` against a dense evaluation by faer, `∇h`
//! against a central finite difference and the homogeneity `∇hᵀφ = h + μ`.

use faer::linalg::solvers::Solve;
use faer::{Col, Mat, Side};
use proptest::prelude::*;
use selfmotion_estimation::AdmissibleSet;
use selfmotion_model::InertiaCertificate;

/// Blocks, block size and parameters per block.
const BLOCKS: usize = 3;
const DIM: usize = 4;
const PER_BLOCK: usize = 4;
const P: usize = BLOCKS * PER_BLOCK + 1;
const MU: f64 = 1e-3;

/// Block `k` depends on parameters `k·PER_BLOCK …`: the first adds
/// `I`, the others random symmetric matrices; the last parameter enters no block.
fn certificate(entries: &[f64]) -> InertiaCertificate {
    let mut next = entries.iter().copied().cycle();
    let blocks = (0..BLOCKS)
        .map(|k| {
            (0..P)
                .map(|i| {
                    let local = i.wrapping_sub(k * PER_BLOCK);
                    if local >= PER_BLOCK {
                        Mat::zeros(DIM, DIM)
                    } else if local == 0 {
                        Mat::identity(DIM, DIM)
                    } else {
                        let g = Mat::from_fn(DIM, DIM, |_, _| next.next().unwrap());
                        &g + g.transpose()
                    }
                })
                .collect()
        })
        .collect();
    InertiaCertificate { blocks, scale: 1.0 }
}

/// `(Σ_k tr B_k⁻¹)⁻¹ − μ`, `B_k = Σᵢ φᵢ A_{k,i}`, by dense sums and faer's
/// LLT inverse.
fn dense_h(certificate: &InertiaCertificate, phi: &Col<f64>) -> f64 {
    let trace: f64 = certificate
        .blocks
        .iter()
        .map(|block| {
            let mut b = Mat::<f64>::zeros(DIM, DIM);
            for (i, a) in block.iter().enumerate() {
                b += a * faer::Scale(phi[i]);
            }
            let inverse = b
                .llt(Side::Lower)
                .unwrap()
                .solve(Mat::<f64>::identity(DIM, DIM));
            (0..DIM).map(|i| inverse[(i, i)]).sum::<f64>()
        })
        .sum();
    1.0 / trace - MU
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn sparse_blocks_match_dense_evaluation(
        entries in prop::collection::vec(-0.1..0.1f64, DIM * DIM),
        phi in prop::collection::vec(-1.0..1.0f64, P),
    ) {
        let cert = certificate(&entries);
        // The identity's weight (2 + …) keeps every block definite enough to be in S.
        let phi = Col::from_fn(P, |i| if i % PER_BLOCK == 0 { 2.0 + phi[i] } else { phi[i] });
        let mut set = AdmissibleSet::new(cert.clone(), MU, MU).unwrap();
        let h = set.evaluate(phi.as_ref()).unwrap();
        prop_assert!((h - dense_h(&cert, &phi)).abs() < 1e-13, "h {h} vs {}", dense_h(&cert, &phi));
        let grad = set.gradient().to_owned();
        let homogeneity: f64 = (0..P).map(|i| grad[i] * phi[i]).sum();
        prop_assert!((homogeneity - (h + MU)).abs() < 1e-12, "∇hᵀφ = {homogeneity}, h + μ = {}", h + MU);
        prop_assert_eq!(grad[P - 1], 0.0);
        let step = 1e-6;
        for i in 0..P {
            let mut plus = phi.clone();
            let mut minus = phi.clone();
            plus[i] += step;
            minus[i] -= step;
            let fd = (dense_h(&cert, &plus) - dense_h(&cert, &minus)) / (2.0 * step);
            prop_assert!((fd - grad[i]).abs() < 1e-6, "i = {i}: fd {fd} vs {}", grad[i]);
        }
    }
}
