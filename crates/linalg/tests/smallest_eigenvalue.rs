//! `SmallestEigenvalue` against faer's self-adjoint EVD on random, clustered,
//! diagonal, decoupled, nearly singular and extremely scaled matrices, and its
//! errors and allocation.

use faer::{Mat, Side};
use proptest::prelude::*;
use selfmotion_linalg::LinalgError;
use selfmotion_linalg::smallest_eigenvalue::SmallestEigenvalue;

/// A random symmetric k×k matrix, k from 1 to 12, possibly indefinite.
fn symmetric() -> impl Strategy<Value = Mat<f64>> {
    (1usize..=12).prop_flat_map(|k| {
        prop::collection::vec(-3.0f64..3.0, k * k).prop_map(move |g| {
            let g = Mat::from_fn(k, k, |i, j| g[i * k + j]);
            &g + g.transpose()
        })
    })
}

/// `Q D Qᵀ` with `Q` orthogonal and `D` drawn from `values`.
fn with_spectrum(g: &Mat<f64>, d: &[f64]) -> Mat<f64> {
    let q = g.self_adjoint_eigen(Side::Lower).unwrap().U().to_owned();
    let k = g.nrows();
    let scaled = Mat::from_fn(k, k, |i, j| q[(i, j)] * d[j]);
    &scaled * q.transpose()
}

fn reference(a: &Mat<f64>) -> f64 {
    a.self_adjoint_eigenvalues(Side::Lower).unwrap()[0]
}

fn smallest(a: &Mat<f64>) -> f64 {
    SmallestEigenvalue::new(a.nrows())
        .compute(a.as_ref())
        .unwrap()
}

proptest! {
    /// Agrees with faer's smallest eigenvalue to 1e-12 ‖A‖_F.
    #[test]
    fn agrees_with_faer(a in symmetric()) {
        let (got, want) = (smallest(&a), reference(&a));
        prop_assert!((got - want).abs() <= 1e-12 * a.norm_l2().max(f64::MIN_POSITIVE),
            "got {got}, faer {want}");
    }

    /// Exactly repeated eigenvalues (including the smallest): the cluster is
    /// found, not a neighbour.
    #[test]
    fn clustered_spectra(g in symmetric(), picks in prop::collection::vec(0usize..3, 12)) {
        let k = g.nrows();
        let d: Vec<f64> = (0..k).map(|i| [-1.0, 0.0, 2.0][picks[i]]).collect();
        let a = with_spectrum(&g, &d);
        let want = d.iter().copied().fold(f64::INFINITY, f64::min);
        let got = smallest(&a);
        prop_assert!((got - want).abs() <= 1e-12 * a.norm_l2().max(1.0), "got {got}, want {want}");
    }

    /// SPD matrices with a tiny smallest eigenvalue (condition up to 1e12),
    /// like an estimated inertia near the admissible set's boundary: absolute
    /// accuracy 1e-12 ‖A‖.
    #[test]
    fn nearly_singular_spd(g in symmetric(), exponent in 0.0f64..12.0) {
        let k = g.nrows();
        let d: Vec<f64> = (0..k).map(|i| if i == 0 { 10f64.powf(-exponent) } else { 1.0 + i as f64 }).collect();
        let a = with_spectrum(&g, &d);
        let got = smallest(&a);
        prop_assert!((got - d[0]).abs() <= 1e-12 * a.norm_l2(), "got {got:e}, want {:e}", d[0]);
    }

    /// Dimensions 2 and 3, where the iteration starts from the closed-form
    /// root: random, clustered (a triple eigenvalue included), and nearly
    /// singular spectra, to 1e-12 ‖A‖_F (absolute, as everywhere).
    #[test]
    fn closed_form_start_in_dimensions_two_and_three(
        k in 2usize..=3,
        entries in prop::collection::vec(-3.0f64..3.0, 9),
        spectrum in prop::array::uniform3(-4.0f64..4.0),
        kind in 0usize..4,
        exponent in 0.0f64..12.0,
    ) {
        let g = Mat::from_fn(k, k, |i, j| entries[i * 3 + j] + entries[j * 3 + i]);
        let d: Vec<f64> = match kind {
            0 => spectrum[..k].to_vec(),
            1 => vec![spectrum[0]; k],
            2 => (0..k).map(|i| if i == 0 { spectrum[0] } else { spectrum[1] }).collect(),
            _ => (0..k).map(|i| if i == 0 { 10f64.powf(-exponent) } else { 1.0 + i as f64 }).collect(),
        };
        let a = with_spectrum(&g, &d);
        let want = d.iter().copied().fold(f64::INFINITY, f64::min);
        let got = smallest(&a);
        prop_assert!((got - want).abs() <= 1e-12 * a.norm_l2().max(f64::MIN_POSITIVE),
            "k = {k}, spectrum {d:?}: got {got:e}, want {want:e}");
    }

    /// Decoupled blocks (zero off-diagonal couplings after reduction) and
    /// diagonal input: the minimum of the diagonal exactly.
    #[test]
    fn diagonal_and_block_diagonal(d in prop::collection::vec(-5.0f64..5.0, 1..=10), b in -2.0f64..2.0) {
        let k = d.len();
        let diagonal = Mat::from_fn(k, k, |i, j| if i == j { d[i] } else { 0.0 });
        let min = d.iter().copied().fold(f64::INFINITY, f64::min);
        prop_assert_eq!(smallest(&diagonal), min);
        // One 2×2 coupled block in the corner, the rest diagonal.
        let mut blocks = diagonal.clone();
        if k >= 2 {
            blocks[(1, 0)] = b;
            blocks[(0, 1)] = b;
        }
        let (got, want) = (smallest(&blocks), reference(&blocks));
        prop_assert!((got - want).abs() <= 1e-13 * blocks.norm_l2().max(1.0), "got {got}, faer {want}");
    }

    /// Scaled by 2^±600 and 1e±300 the result scales with the matrix.
    #[test]
    fn extreme_scales(a in symmetric(), scale in prop::sample::select(
        vec![2f64.powi(600), 2f64.powi(-600), 1e300, 1e-300])) {
        let base = smallest(&a);
        let scaled = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * scale);
        let got = smallest(&scaled) / scale;
        prop_assert!((got - base).abs() <= 1e-12 * a.norm_l2().max(f64::MIN_POSITIVE), "got {got}, base {base}");
    }

    /// Only the lower triangle is read.
    #[test]
    fn reads_lower_triangle_only(a in symmetric()) {
        let mut junk = a.clone();
        for j in 1..a.ncols() {
            for i in 0..j {
                junk[(i, j)] = f64::NAN;
            }
        }
        prop_assert_eq!(smallest(&a), smallest(&junk));
    }
}

/// A multiple smallest eigenvalue in larger dimensions, where Laguerre alone
/// converges only linearly: in a scan of such matrices up to 80×80 it needed
/// up to 125 iterations without the bisection fallback (more than the former
/// bound of 100), and at most 52 with it. The iteration ends, to full
/// accuracy.
#[test]
fn highly_multiple_smallest_eigenvalue_in_larger_dimensions() {
    for (k, multiplicity) in [(16, 9), (30, 15), (40, 39), (40, 2), (80, 40)] {
        let g = Mat::from_fn(k, k, |i, j| ((i * 7 + j * 11 + 3) % 13) as f64 / 13.0 - 0.5);
        let g = &g + g.transpose();
        let d: Vec<f64> = (0..k)
            .map(|i| {
                if i < multiplicity {
                    0.5
                } else {
                    1.0 + i as f64
                }
            })
            .collect();
        let a = with_spectrum(&g, &d);
        let got = smallest(&a);
        assert!(
            (got - 0.5).abs() <= 1e-12 * a.norm_l2(),
            "k = {k}, multiplicity {multiplicity}: {got}"
        );
    }
}

#[test]
fn known_spectrum_of_the_second_difference_matrix() {
    // Eigenvalues of tridiag(−1, 2, −1) of size k: 2 − 2 cos(jπ/(k+1)).
    for k in 1..=12 {
        let a = Mat::from_fn(k, k, |i, j| match i.abs_diff(j) {
            0 => 2.0,
            1 => -1.0,
            _ => 0.0,
        });
        let want = 2.0 - 2.0 * (std::f64::consts::PI / (k as f64 + 1.0)).cos();
        let got = smallest(&a);
        assert!((got - want).abs() < 1e-14, "k = {k}: {got} vs {want}");
    }
}

#[test]
fn errors() {
    let mut solver = SmallestEigenvalue::new(3);
    assert!(matches!(
        solver.compute(Mat::<f64>::zeros(3, 2).as_ref()),
        Err(LinalgError::Dimension { .. })
    ));
    let mut a = Mat::<f64>::identity(3, 3);
    a[(2, 0)] = f64::NAN;
    assert!(matches!(
        solver.compute(a.as_ref()),
        Err(LinalgError::NonFinite { index: 2, .. })
    ));
    assert!(matches!(
        SmallestEigenvalue::new(0).compute(Mat::<f64>::zeros(0, 0).as_ref()),
        Err(LinalgError::Dimension { .. })
    ));
    assert_eq!(solver.compute(Mat::<f64>::zeros(3, 3).as_ref()), Ok(0.0));
}

#[test]
fn does_not_allocate() {
    let a = Mat::from_fn(7, 7, |i, j| {
        if i == j {
            3.0 + i as f64
        } else {
            0.3 / (1.0 + (i + j) as f64)
        }
    });
    let mut solver = SmallestEigenvalue::new(7);
    let info = allocation_counter::measure(|| {
        solver.compute(a.as_ref()).unwrap();
    });
    assert_eq!(info.count_total, 0);
}
