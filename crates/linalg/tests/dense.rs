//! The dense kernels against faer: copies, products and Gram matrices on every stride
//! pattern, Cholesky factors, solves and inverses on column-major and strided
//! views, and their errors.

use faer::{Col, Mat, Side};
use proptest::prelude::*;
use selfmotion_linalg::LinalgError;
use selfmotion_linalg::cholesky;
use selfmotion_linalg::dense::{copy, gemv, gram};

/// A random SPD k×k matrix (k from 1 to 24) and a k×r right-hand side.
fn spd_and_rhs() -> impl Strategy<Value = (Mat<f64>, Mat<f64>)> {
    (1usize..=24, 1usize..=8).prop_flat_map(|(k, r)| {
        (
            prop::collection::vec(-2.0f64..2.0, k * k),
            prop::collection::vec(-2.0f64..2.0, k * r),
        )
            .prop_map(move |(g, b)| {
                let g = Mat::from_fn(k, k, |i, j| g[i * k + j]);
                let a = &g * g.transpose() + Mat::<f64>::identity(k, k) * 0.1;
                (a, Mat::from_fn(k, r, |i, j| b[i * r + j]))
            })
    })
}

proptest! {
    /// `L Lᵀ X = B` to a backward-error bound, and the same bits as faer's
    /// solve would give up to rounding; the strided path (transposed views)
    /// gives the column-major path's result.
    #[test]
    fn cholesky_solve_matches_faer((a, b) in spd_and_rhs()) {
        let llt = a.llt(Side::Lower).unwrap();
        let l = llt.L().to_owned();
        let mut x = b.clone();
        cholesky::solve_in_place(l.as_ref(), x.as_mut()).unwrap();
        let reference = faer::linalg::solvers::Solve::solve(&llt, &b);
        let scale = reference.norm_max().max(1.0);
        prop_assert!((&x - &reference).norm_max() <= 1e-10 * scale,
            "differs from faer by {:e}", (&x - &reference).norm_max());
        let residual = (&a * &x - &b).norm_max();
        prop_assert!(residual <= 1e-12 * a.norm_max() * scale * a.nrows() as f64,
            "residual {residual:e}");

        // Strided storage: L and the right-hand side held transposed.
        let l_t = l.transpose().to_owned();
        let mut x_t = b.transpose().to_owned();
        cholesky::solve_in_place(l_t.transpose(), x_t.as_mut().transpose_mut()).unwrap();
        prop_assert_eq!(x_t.transpose().to_owned(), x);
    }

    /// The factor agrees with faer's LLT entry by entry, and factor + solve
    /// solve `A X = B`; the strict upper triangle is left alone. The strided
    /// path (`A` held transposed: the row-oriented recurrence) gives the
    /// column path's bits: both subtract the same products in the same order.
    #[test]
    fn cholesky_matches_faer((a, b) in spd_and_rhs()) {
        let mut l = a.clone();
        cholesky::factor_in_place(l.as_mut()).unwrap();
        let reference = a.llt(Side::Lower).unwrap().L().to_owned();
        let k = a.nrows();
        for j in 0..k {
            for i in 0..k {
                if i >= j {
                    prop_assert!((l[(i, j)] - reference[(i, j)]).abs() <= 1e-12 * (1.0 + a.norm_max()));
                } else {
                    prop_assert_eq!(l[(i, j)], a[(i, j)]);
                }
            }
        }
        let mut x = b.clone();
        cholesky::solve_in_place(l.as_ref(), x.as_mut()).unwrap();
        let residual = (&a * &x - &b).norm_max();
        prop_assert!(residual <= 1e-11 * (1.0 + b.norm_max()) * (1.0 + a.norm_max()) / 0.1);

        let mut l_t = a.transpose().to_owned();
        cholesky::factor_in_place(l_t.as_mut().transpose_mut()).unwrap();
        prop_assert_eq!(l_t.transpose().to_owned(), l.clone());

        // Into a separate matrix: the same bits in the lower triangle, from
        // column-major and transposed input into column-major and transposed
        // output; the strict upper triangle of the output is not written.
        let a_t = a.transpose().to_owned();
        for (k_in, input) in [a.as_ref(), a_t.transpose()].into_iter().enumerate() {
            let mut out = Mat::from_fn(k, k, |_, _| -7.0);
            cholesky::factor_into(out.as_mut(), input).unwrap();
            let mut out_t = Mat::from_fn(k, k, |_, _| -7.0);
            cholesky::factor_into(out_t.as_mut().transpose_mut(), input).unwrap();
            for j in 0..k {
                for i in 0..k {
                    let expected = if i >= j { l[(i, j)] } else { -7.0 };
                    prop_assert_eq!(out[(i, j)], expected, "input {}", k_in);
                    prop_assert_eq!(out_t[(j, i)], expected, "input {}, transposed output", k_in);
                }
            }
        }
    }

    /// The upper triangle of the factor is never read.
    #[test]
    fn cholesky_solve_reads_the_lower_triangle_only((a, b) in spd_and_rhs()) {
        let l = a.llt(Side::Lower).unwrap().L().to_owned();
        let mut junk = l.clone();
        for j in 1..junk.ncols() {
            for i in 0..j {
                junk[(i, j)] = f64::NAN;
            }
        }
        let (mut x, mut y) = (b.clone(), b.clone());
        cholesky::solve_in_place(l.as_ref(), x.as_mut()).unwrap();
        cholesky::solve_in_place(junk.as_ref(), y.as_mut()).unwrap();
        prop_assert_eq!(x, y);
    }

    /// `copy` reproduces the source exactly on contiguous and strided views.
    #[test]
    fn copy_is_exact(rows in 1usize..9, cols in 1usize..9, seed in any::<u64>()) {
        let src = Mat::from_fn(rows, cols, |i, j| (seed as f64).sin() + (i * 31 + j * 7) as f64);
        let mut dst = Mat::<f64>::zeros(rows, cols);
        copy(dst.as_mut(), src.as_ref()).unwrap();
        prop_assert_eq!(&dst, &src);
        let mut dst_t = Mat::<f64>::zeros(cols, rows);
        copy(dst_t.as_mut(), src.transpose()).unwrap();
        prop_assert_eq!(dst_t.transpose().to_owned(), src.clone());
        let mut strided = Mat::<f64>::zeros(cols, rows);
        copy(strided.as_mut().transpose_mut(), src.as_ref()).unwrap();
        prop_assert_eq!(strided.transpose().to_owned(), src);
    }
}

/// A random m×n matrix, an n-vector and an m-vector, entries in [−2, 2].
fn product_operands() -> impl Strategy<Value = (Mat<f64>, Col<f64>, Col<f64>)> {
    (1usize..=9, 1usize..=9).prop_flat_map(|(m, n)| {
        (
            prop::collection::vec(-2.0f64..2.0, m * n),
            prop::collection::vec(-2.0f64..2.0, n),
            prop::collection::vec(-2.0f64..2.0, m),
        )
            .prop_map(move |(a, x, y)| {
                (
                    Mat::from_fn(m, n, |i, j| a[i * n + j]),
                    Col::from_fn(n, |j| x[j]),
                    Col::from_fn(m, |i| y[i]),
                )
            })
    })
}

proptest! {
    /// `β out + α A x` against faer's product, for A column-major, row-major
    /// (a transpose) and with a negative row stride, contiguous and strided
    /// output, and β ∈ {0, 1, other}; with β = 0 a NaN in `out` is not read.
    #[test]
    fn gemv_matches_faer((a, x, y) in product_operands(),
                         beta in prop::sample::select(vec![0.0, 1.0, -0.7]),
                         alpha in -2.0f64..2.0) {
        let expected = &y * beta + (&a * &x) * alpha;
        let tol = 1e-13 * (1.0 + a.norm_max()) * (1.0 + x.norm_max()) * a.ncols() as f64;
        let a_t = a.transpose().to_owned();
        let a_rev = a.as_ref().reverse_rows().to_owned();
        let views = [a.as_ref(), a_t.transpose(), a_rev.as_ref().reverse_rows()];
        for (k, view) in views.into_iter().enumerate() {
            let mut out = if beta == 0.0 { Col::from_fn(y.nrows(), |_| f64::NAN) } else { y.clone() };
            gemv(out.as_mut(), beta, view, x.as_ref(), alpha).unwrap();
            prop_assert!((&out - &expected).norm_max() <= tol, "view {k}: {:e}", (&out - &expected).norm_max());
            let mut wide = Mat::<f64>::zeros(2, y.nrows());
            for i in 0..y.nrows() {
                wide[(1, i)] = if beta == 0.0 { f64::NAN } else { y[i] };
            }
            gemv(wide.as_mut().row_mut(1).transpose_mut(), beta, view, x.as_ref(), alpha).unwrap();
            for i in 0..y.nrows() {
                prop_assert!((wide[(1, i)] - expected[i]).abs() <= tol, "view {k}, strided out");
            }
        }
    }
}

proptest! {
    /// `α AᵀA` against faer's product for A column-major (the unrolled dot
    /// products of 2, 3, 6 and 7 rows and the general one), row-major and
    /// with a negative row stride, into contiguous and transposed output;
    /// exactly symmetric, every entry of `out` overwritten (NaN before).
    #[test]
    fn gram_matches_faer((a, _, _) in product_operands(), alpha in -2.0f64..2.0) {
        let p = a.ncols();
        let expected = a.transpose() * &a * alpha;
        let tol = 1e-14 * (1.0 + a.norm_max() * a.norm_max()) * a.nrows() as f64;
        let a_t = a.transpose().to_owned();
        let a_rev = a.as_ref().reverse_rows().to_owned();
        let views = [a.as_ref(), a_t.transpose(), a_rev.as_ref().reverse_rows()];
        for (k, view) in views.into_iter().enumerate() {
            let mut out = Mat::from_fn(p, p, |_, _| f64::NAN);
            gram(out.as_mut(), alpha, view).unwrap();
            prop_assert!((&out - &expected).norm_max() <= tol, "view {k}: {:e}", (&out - &expected).norm_max());
            prop_assert_eq!(&out, &out.transpose().to_owned(), "view {}: not symmetric", k);
            let mut out_t = Mat::from_fn(p, p, |_, _| f64::NAN);
            gram(out_t.as_mut().transpose_mut(), alpha, view).unwrap();
            prop_assert_eq!(&out_t, &out, "view {}: transposed output", k);
        }
    }
}

#[test]
fn errors_name_the_argument() {
    let l = Mat::<f64>::identity(3, 3);
    let mut wide = Mat::<f64>::zeros(2, 1);
    assert!(matches!(
        cholesky::solve_in_place(l.as_ref(), wide.as_mut()),
        Err(LinalgError::Dimension {
            what: "right-hand side",
            ..
        })
    ));
    let rect = Mat::<f64>::zeros(3, 2);
    let mut b = Mat::<f64>::zeros(3, 1);
    assert!(matches!(
        cholesky::solve_in_place(rect.as_ref(), b.as_mut()),
        Err(LinalgError::Dimension {
            what: "Cholesky factor",
            ..
        })
    ));
    for bad in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        let mut l = Mat::<f64>::identity(3, 3);
        l[(1, 1)] = bad;
        let mut b = Mat::from_fn(3, 1, |i, _| i as f64);
        let before = b.clone();
        let err = cholesky::solve_in_place(l.as_ref(), b.as_mut()).unwrap_err();
        assert!(
            matches!(err, LinalgError::NotPositiveDefinite { pivot: 1, .. }),
            "{bad}: {err}"
        );
        assert_eq!(b, before, "rhs unchanged on error");
    }
    let mut indefinite = Mat::<f64>::identity(3, 3);
    indefinite[(2, 2)] = -1.0;
    assert!(matches!(
        cholesky::factor_in_place(indefinite.as_mut()),
        Err(LinalgError::NotPositiveDefinite { pivot: 2, .. })
    ));
    let mut nan = Mat::<f64>::identity(2, 2);
    nan[(1, 0)] = f64::NAN;
    assert!(matches!(
        cholesky::factor_in_place(nan.as_mut()),
        Err(LinalgError::NotPositiveDefinite { pivot: 1, .. })
    ));
    assert!(matches!(
        cholesky::factor_in_place(Mat::<f64>::zeros(2, 3).as_mut()),
        Err(LinalgError::Dimension { .. })
    ));
    for k in [2, 3, 12] {
        let mut indefinite = Mat::<f64>::identity(k, k);
        indefinite[(1, 1)] = -1.0;
        let mut out = Mat::<f64>::zeros(k, k);
        assert!(matches!(
            cholesky::factor_into(out.as_mut(), indefinite.as_ref()),
            Err(LinalgError::NotPositiveDefinite { pivot: 1, .. })
        ));
        assert!(matches!(
            cholesky::factor_into(Mat::<f64>::zeros(k + 1, k).as_mut(), indefinite.as_ref()),
            Err(LinalgError::Dimension {
                what: "Cholesky factor",
                ..
            })
        ));
    }
    assert!(matches!(
        cholesky::factor_into(
            Mat::<f64>::zeros(2, 2).as_mut(),
            Mat::<f64>::zeros(2, 3).as_ref()
        ),
        Err(LinalgError::Dimension {
            what: "Cholesky input",
            ..
        })
    ));
    let a = Mat::<f64>::zeros(2, 3);
    let mut out = Col::<f64>::zeros(2);
    assert!(matches!(
        gemv(
            out.as_mut(),
            0.0,
            a.as_ref(),
            Col::<f64>::zeros(2).as_ref(),
            1.0
        ),
        Err(LinalgError::Dimension { what: "gemv x", .. })
    ));
    let mut short = Col::<f64>::zeros(3);
    assert!(matches!(
        gemv(
            short.as_mut(),
            0.0,
            a.as_ref(),
            Col::<f64>::zeros(3).as_ref(),
            1.0
        ),
        Err(LinalgError::Dimension {
            what: "gemv out",
            ..
        })
    ));
    let mut square = Mat::<f64>::zeros(2, 2);
    assert!(matches!(
        gram(square.as_mut(), 1.0, a.as_ref()),
        Err(LinalgError::Dimension {
            what: "gram out",
            ..
        })
    ));
    let mut dst = Mat::<f64>::zeros(2, 3);
    assert!(matches!(
        copy(dst.as_mut(), Mat::<f64>::zeros(3, 2).as_ref()),
        Err(LinalgError::Dimension {
            what: "copy destination",
            ..
        })
    ));
}

#[test]
fn kernels_do_not_allocate() {
    let a = Mat::from_fn(9, 9, |i, j| if i == j { 3.0 } else { 0.1 });
    let l = a.llt(Side::Lower).unwrap().L().to_owned();
    let mut b = Mat::from_fn(9, 4, |i, j| (i + j) as f64);
    let mut dst = Mat::<f64>::zeros(9, 9);
    let (mut out, x) = (Col::<f64>::zeros(9), Col::<f64>::from_fn(9, |i| i as f64));
    let info = allocation_counter::measure(|| {
        cholesky::solve_in_place(l.as_ref(), b.as_mut()).unwrap();
        copy(dst.as_mut(), a.as_ref()).unwrap();
        cholesky::factor_in_place(dst.as_mut()).unwrap();
        cholesky::factor_into(dst.as_mut(), a.as_ref()).unwrap();
        copy(dst.as_mut().transpose_mut(), a.as_ref()).unwrap();
        gemv(out.as_mut(), 0.5, a.as_ref(), x.as_ref(), 2.0).unwrap();
        gram(dst.as_mut(), 0.5, b.as_ref()).unwrap_err();
        gram(dst.as_mut().submatrix_mut(0, 0, 4, 4), 0.5, b.as_ref()).unwrap();
        cholesky::invert_in_place(dst.as_mut(), b.as_mut().submatrix_mut(0, 0, 4, 4)).unwrap_err();
    });
    assert_eq!(info.count_total, 0);
}

proptest! {
    /// The inverse against faer's LLT inverse, on random SPD matrices of size
    /// 1..8, and the admissible set's square `B⁻² = B⁻ᵀB⁻¹` of it.
    #[test]
    fn inverse_matches_faer(d in 1usize..8, entries in prop::collection::vec(-1.0..1.0f64, 64)) {
        use faer::linalg::solvers::Solve;
        let g = Mat::from_fn(d, d, |i, j| entries[i * 8 + j]);
        let a = &g * g.transpose() + Mat::<f64>::identity(d, d) * faer::Scale(0.1);
        let expected = a.llt(Side::Lower).unwrap().solve(Mat::<f64>::identity(d, d));
        let mut inv = a.clone();
        let mut scratch = Mat::zeros(d, d);
        cholesky::invert_in_place(inv.as_mut(), scratch.as_mut()).unwrap();
        prop_assert!((&inv - &expected).norm_max() <= 1e-10 * expected.norm_max());
        gram(scratch.as_mut(), 1.0, inv.as_ref()).unwrap();
        prop_assert!((&scratch - &expected * &expected).norm_max() <= 1e-9 * (&expected * &expected).norm_max());
    }
}

#[test]
fn indefinite_and_nan_are_not_inverted() {
    let mut scratch = Mat::zeros(2, 2);
    let original = Mat::from_fn(2, 2, |i, j| [[1.0, 2.0], [2.0, 1.0]][i][j]);
    let mut a = original.clone();
    assert!(matches!(
        cholesky::invert_in_place(a.as_mut(), scratch.as_mut()),
        Err(LinalgError::NotPositiveDefinite { pivot: 1, .. })
    ));
    assert_eq!(a, original);
    let mut nan = Mat::from_fn(2, 2, |i, j| if i == j { f64::NAN } else { 0.0 });
    assert!(matches!(
        cholesky::invert_in_place(nan.as_mut(), scratch.as_mut()),
        Err(LinalgError::NotPositiveDefinite { pivot: 0, .. })
    ));
    assert!(matches!(
        cholesky::invert_in_place(a.as_mut(), Mat::<f64>::zeros(3, 3).as_mut()),
        Err(LinalgError::Dimension {
            what: "Cholesky factor",
            ..
        })
    ));
}
