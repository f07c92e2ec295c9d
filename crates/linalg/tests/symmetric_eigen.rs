//! The Jacobi eigen-solver against faer's self-adjoint EVD, and its own
//! identities: `A V = V Λ`, `VᵀV = I`, ascending order, the sweep bound.

use faer::{Col, Mat, Side};
use proptest::prelude::*;
use selfmotion_linalg::LinalgError;
use selfmotion_linalg::symmetric_eigen::{JACOBI_MAX_DIM, SymmetricEigen, eigen_in_place};

/// The documented sweep bound for k ≤ 8. Measured with the per-entry threshold
/// over 400 000 matrices of each kind below: random spectra at most 7 sweeps,
/// exactly repeated eigenvalues at most 10 (12 of them needed 10).
const SWEEP_BOUND: usize = 10;

/// A random symmetric k×k matrix, k from 1 to 8, possibly indefinite.
fn symmetric() -> impl Strategy<Value = Mat<f64>> {
    (1usize..=8).prop_flat_map(|k| {
        prop::collection::vec(-3.0f64..3.0, k * k).prop_map(move |g| {
            let g = Mat::from_fn(k, k, |i, j| g[i * k + j]);
            &g + g.transpose()
        })
    })
}

/// `Q D Qᵀ` with `Q` orthogonal (faer's eigenvectors of a random symmetric
/// matrix) and `D` drawn from {−1, 0, 2}: eigenvalues repeated by construction.
fn repeated() -> impl Strategy<Value = (Mat<f64>, Vec<f64>)> {
    symmetric().prop_flat_map(|g| {
        let k = g.nrows();
        prop::collection::vec(prop::sample::select(vec![-1.0, 0.0, 2.0]), k).prop_map(move |d| {
            let q = g.self_adjoint_eigen(Side::Lower).unwrap().U().to_owned();
            let scaled = Mat::from_fn(k, k, |i, j| q[(i, j)] * d[j]);
            let a = &scaled * q.transpose();
            let mut sorted = d.clone();
            sorted.sort_by(f64::total_cmp);
            (a, sorted)
        })
    })
}

/// Eigenvalues and eigenvectors of `a` (unchanged) and the sweeps used.
fn decompose(a: &Mat<f64>) -> (Col<f64>, Mat<f64>, usize) {
    let k = a.nrows();
    let mut work = a.clone();
    let mut values = Col::<f64>::zeros(k);
    let mut vectors = Mat::<f64>::zeros(k, k);
    let sweeps = eigen_in_place(work.as_mut(), values.as_mut(), Some(vectors.as_mut())).unwrap();
    (values, vectors, sweeps)
}

/// Asserts `A V = V Λ`, `VᵀV = I` and ascending order to `tol · ‖A‖_F`.
fn assert_decomposition(
    a: &Mat<f64>,
    values: &Col<f64>,
    vectors: &Mat<f64>,
) -> Result<(), TestCaseError> {
    let k = a.nrows();
    let norm = a.norm_l2().max(f64::MIN_POSITIVE);
    for j in 1..k {
        prop_assert!(values[j - 1] <= values[j], "not ascending: {values:?}");
    }
    let residual = a * vectors - Mat::from_fn(k, k, |i, j| vectors[(i, j)] * values[j]);
    prop_assert!(
        residual.norm_l2() <= 1e-13 * norm,
        "‖AV − VΛ‖ = {:e}",
        residual.norm_l2()
    );
    let gram = vectors.transpose() * vectors - Mat::<f64>::identity(k, k);
    prop_assert!(gram.norm_l2() <= 1e-13, "‖VᵀV − I‖ = {:e}", gram.norm_l2());
    Ok(())
}

proptest! {
    /// Eigenvalues agree with faer's EVD to 1e-12 ‖A‖; `AV = VΛ`, `VᵀV = I`;
    /// the sweep bound holds.
    #[test]
    fn agrees_with_faer(a in symmetric()) {
        let (values, vectors, sweeps) = decompose(&a);
        let reference = a.self_adjoint_eigenvalues(Side::Lower).unwrap();
        let norm = a.norm_l2();
        for (i, &r) in reference.iter().enumerate() {
            prop_assert!((values[i] - r).abs() <= 1e-12 * norm,
                "λ{i}: jacobi {}, faer {r}", values[i]);
        }
        assert_decomposition(&a, &values, &vectors)?;
        prop_assert!(sweeps <= SWEEP_BOUND, "{sweeps} sweeps");
    }

    /// Repeated eigenvalues are found with their multiplicity, and the
    /// eigenvectors still form an orthonormal eigenbasis.
    #[test]
    fn repeated_eigenvalues((a, expected) in repeated()) {
        let (values, vectors, sweeps) = decompose(&a);
        for (i, &e) in expected.iter().enumerate() {
            prop_assert!((values[i] - e).abs() <= 1e-12 * a.norm_l2().max(1.0),
                "λ{i}: {} vs {e}", values[i]);
        }
        assert_decomposition(&a, &values, &vectors)?;
        prop_assert!(sweeps <= SWEEP_BOUND, "{sweeps} sweeps");
    }

    /// Diagonal input: no sweep, the sorted diagonal exactly, and the
    /// eigenvectors a permutation of the identity.
    #[test]
    fn diagonal_input(d in prop::collection::vec(-5.0f64..5.0, 1..=8)) {
        let k = d.len();
        let a = Mat::from_fn(k, k, |i, j| if i == j { d[i] } else { 0.0 });
        let (values, vectors, sweeps) = decompose(&a);
        prop_assert_eq!(sweeps, 0);
        let mut sorted = d.clone();
        sorted.sort_by(f64::total_cmp);
        for i in 0..k {
            prop_assert_eq!(values[i], sorted[i]);
        }
        assert_decomposition(&a, &values, &vectors)?;
    }

    /// Only the lower triangle is read: junk (even NaN) above the diagonal
    /// changes nothing.
    #[test]
    fn reads_lower_triangle_only(a in symmetric()) {
        let k = a.nrows();
        let mut junk = a.clone();
        for j in 1..k {
            for i in 0..j {
                junk[(i, j)] = if (i + j) % 2 == 0 { f64::NAN } else { 1e3 };
            }
        }
        let (values, vectors, _) = decompose(&a);
        let (junk_values, junk_vectors, _) = decompose(&junk);
        prop_assert_eq!(values, junk_values);
        prop_assert_eq!(vectors, junk_vectors);
    }

    /// Extreme magnitudes (scaled by 2^±600 and 1e±300) neither overflow nor
    /// underflow: the eigenvalues scale with the matrix.
    #[test]
    fn extreme_scales(a in symmetric(), scale in prop::sample::select(
        vec![2f64.powi(600), 2f64.powi(-600), 1e300, 1e-300])) {
        let (values, _, _) = decompose(&a);
        let scaled = Mat::from_fn(a.nrows(), a.ncols(), |i, j| a[(i, j)] * scale);
        let (scaled_values, scaled_vectors, _) = decompose(&scaled);
        let norm = a.norm_l2();
        for i in 0..a.nrows() {
            prop_assert!((scaled_values[i] / scale - values[i]).abs() <= 1e-12 * norm,
                "λ{i}: {} vs {}", scaled_values[i] / scale, values[i]);
        }
        let gram = scaled_vectors.transpose() * &scaled_vectors - Mat::<f64>::identity(a.nrows(), a.nrows());
        prop_assert!(gram.norm_l2() <= 1e-13);
    }
}

/// An 8×8 `Q D Qᵀ` with eigenvalues −1 (three times), 0 and 2 (four times),
/// found by the `repeated_eigenvalues` proptest in CI: under the former
/// stopping rule (`off(A)² ≤ ε²‖A‖_F²` over all entries) rounding noise inside
/// the clusters kept `off(A)` above the bound and it took 11 sweeps (over
/// 50 000 random ones of this kind, up to 30). The per-entry threshold stops it within
/// the bound, and the spectrum is still resolved to `ε ‖A‖_F`.
#[test]
fn clustered_spectrum_found_in_ci() {
    let rows: [[f64; 8]; 8] = [
        [
            1.4037238071676406,
            0.5393591604215389,
            0.3346433736625736,
            -0.4833543090466575,
            0.45390972613613306,
            0.14484977398062127,
            0.5184307760022753,
            0.4514084864918262,
        ],
        [
            0.5393591604215389,
            0.510040172681386,
            0.3155535510963036,
            0.546678331170306,
            0.23621975116973878,
            0.5084206607446445,
            -0.07812591953212154,
            -0.31321385171121396,
        ],
        [
            0.3346433736625736,
            0.3155535510963036,
            -0.04610379264441668,
            -0.2012602095313781,
            -0.6591484713380388,
            0.8206969116602177,
            -0.7093124582157124,
            0.27001036498006037,
        ],
        [
            -0.4833543090466575,
            0.546678331170306,
            -0.2012602095313781,
            1.1157034122878038,
            0.5749062692642496,
            0.6975599696923214,
            0.2381569802679229,
            -0.33724527022010214,
        ],
        [
            0.45390972613613306,
            0.23621975116973878,
            -0.6591484713380388,
            0.5749062692642496,
            1.0261593608683386,
            -0.7407214726114736,
            -0.5789615651671016,
            0.24095136893097346,
        ],
        [
            0.14484977398062127,
            0.5084206607446445,
            0.8206969116602177,
            0.6975599696923214,
            -0.7407214726114736,
            0.18391980231096705,
            -0.14736781904328355,
            -0.001966943424606926,
        ],
        [
            0.5184307760022753,
            -0.07812591953212154,
            -0.7093124582157124,
            0.2381569802679229,
            -0.5789615651671016,
            -0.14736781904328355,
            1.3532450881142382,
            -0.5692053950441294,
        ],
        [
            0.4514084864918262,
            -0.31321385171121396,
            0.27001036498006037,
            -0.33724527022010214,
            0.24095136893097346,
            -0.001966943424606926,
            -0.5692053950441294,
            -0.5466878507859644,
        ],
    ];
    let a = Mat::from_fn(8, 8, |i, j| rows[i][j]);
    let (values, vectors, sweeps) = decompose(&a);
    let expected = [-1.0, -1.0, -1.0, 0.0, 2.0, 2.0, 2.0, 2.0];
    for (i, &e) in expected.iter().enumerate() {
        assert!(
            (values[i] - e).abs() <= 1e-12 * a.norm_l2(),
            "λ{i} = {}",
            values[i]
        );
    }
    assert_decomposition(&a, &values, &vectors).unwrap();
    assert!(sweeps <= SWEEP_BOUND, "{sweeps} sweeps");
}

#[test]
fn eigenvalues_only_match_the_full_decomposition() {
    let a = Mat::from_fn(4, 4, |i, j| 1.0 / (1.0 + i as f64 + j as f64));
    let (values, _, _) = decompose(&a);
    let mut work = a.clone();
    let mut only = Col::<f64>::zeros(4);
    eigen_in_place(work.as_mut(), only.as_mut(), None).unwrap();
    assert_eq!(values, only);
}

#[test]
fn rejects_bad_shapes_and_non_finite_entries() {
    let mut values = Col::<f64>::zeros(3);
    let mut vectors = Mat::<f64>::zeros(3, 3);
    let mut wide = Mat::<f64>::zeros(3, 4);
    assert!(matches!(
        eigen_in_place(wide.as_mut(), values.as_mut(), None),
        Err(LinalgError::Dimension {
            what: "symmetric matrix",
            ..
        })
    ));
    let mut a = Mat::<f64>::identity(3, 3);
    let mut short = Col::<f64>::zeros(2);
    assert!(matches!(
        eigen_in_place(a.as_mut(), short.as_mut(), None),
        Err(LinalgError::Dimension {
            what: "eigenvalues",
            ..
        })
    ));
    let mut narrow = Mat::<f64>::zeros(3, 2);
    assert!(matches!(
        eigen_in_place(a.as_mut(), values.as_mut(), Some(narrow.as_mut())),
        Err(LinalgError::Dimension {
            what: "eigenvectors",
            ..
        })
    ));
    a[(2, 1)] = f64::INFINITY;
    assert!(matches!(
        eigen_in_place(a.as_mut(), values.as_mut(), Some(vectors.as_mut())),
        Err(LinalgError::NonFinite { index: 5, .. })
    ));
}

#[test]
fn decomposition_does_not_allocate() {
    let k = 6;
    let a = Mat::from_fn(k, k, |i, j| ((i * 7 + j * 3) % 5) as f64 + (i + j) as f64);
    let a = &a + a.transpose();
    let mut work = a.clone();
    let mut values = Col::<f64>::zeros(k);
    let mut vectors = Mat::<f64>::zeros(k, k);
    let info = allocation_counter::measure(|| {
        work.copy_from(&a);
        eigen_in_place(work.as_mut(), values.as_mut(), Some(vectors.as_mut())).unwrap();
        work.copy_from(&a);
        eigen_in_place(work.as_mut(), values.as_mut(), None).unwrap();
    });
    assert_eq!(info.count_total, 0);
}

proptest! {
    /// The owned solver gives the same decomposition on both of its paths
    /// (Jacobi up to JACOBI_MAX_DIM, faer's EVD above), and its eigenvalues
    /// match faer's dense ones (sizes 1–8 straddle JACOBI_MAX_DIM = 4).
    #[test]
    fn owned_solver_matches_faer_on_both_paths(a in symmetric()) {
        let k = a.nrows();
        let mut solver = SymmetricEigen::new(k, true);
        solver.compute(a.as_ref()).unwrap();
        let values = solver.values().to_owned();
        let vectors = solver.vectors().unwrap().to_owned();
        assert_decomposition(&a, &values, &vectors)?;
        let reference = a.self_adjoint_eigenvalues(Side::Lower).unwrap();
        for i in 0..k {
            prop_assert!((values[i] - reference[i]).abs() <= 1e-12 * a.norm_l2().max(1.0));
        }
        let mut values_only = SymmetricEigen::new(k, false);
        values_only.compute(a.as_ref()).unwrap();
        prop_assert!(values_only.vectors().is_none());
        prop_assert!((values_only.values().to_owned() - &values).norm_l2() <= 1e-12 * a.norm_l2().max(1.0));
    }
}

#[test]
fn owned_solver_does_not_allocate_on_either_path() {
    for k in [3, JACOBI_MAX_DIM + 3] {
        let a = Mat::from_fn(k, k, |i, j| {
            if i == j {
                2.0 + i as f64
            } else {
                0.1 / (1.0 + (i + j) as f64)
            }
        });
        let mut solver = SymmetricEigen::new(k, true);
        let info = allocation_counter::measure(|| solver.compute(a.as_ref()).unwrap());
        assert_eq!(info.count_total, 0, "k = {k}");
    }
}
