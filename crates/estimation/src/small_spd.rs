//! Inverse of a small symmetric positive definite matrix by plain loops.
//!
//! The admissible set inverts one certificate block (3×3 to 7×7, 4×4 per body
//! of a spatial chain) per evaluation; at these sizes faer's per-call fixed cost
//! would dominate.

use faer::reborrow::Reborrow;
use faer::{MatMut, MatRef};

/// Overwrites the symmetric `a` (d×d, lower triangle read) with `a⁻¹` through
/// its Cholesky factor `a = LLᵀ`, `a⁻¹ = L⁻ᵀL⁻¹`; `scratch` is d×d.
///
/// # Errors
/// The index of the first pivot that is not positive (`a` is not positive
/// definite, or is NaN); `a` is then left partly overwritten.
pub(crate) fn invert_in_place(
    mut a: MatMut<'_, f64>,
    mut scratch: MatMut<'_, f64>,
) -> Result<(), usize> {
    let d = a.nrows();
    let l = &mut scratch;
    for j in 0..d {
        let mut pivot = a[(j, j)];
        for k in 0..j {
            pivot -= l[(j, k)] * l[(j, k)];
        }
        // Also refuses a NaN pivot.
        if pivot.is_nan() || pivot <= 0.0 {
            return Err(j);
        }
        let diagonal = pivot.sqrt();
        l[(j, j)] = diagonal;
        for i in j + 1..d {
            let mut entry = a[(i, j)];
            for k in 0..j {
                entry -= l[(i, k)] * l[(j, k)];
            }
            l[(i, j)] = entry / diagonal;
        }
    }
    // L⁻¹ (lower) into `a` by forward substitution, column by column.
    for j in 0..d {
        a[(j, j)] = 1.0 / l[(j, j)];
        for i in j + 1..d {
            let mut sum = 0.0;
            for k in j..i {
                sum += l[(i, k)] * a[(k, j)];
            }
            a[(i, j)] = -sum / l[(i, i)];
        }
    }
    // a⁻¹ = L⁻ᵀ L⁻¹ into `scratch`, then back into `a`.
    for c in 0..d {
        for r in c..d {
            let mut sum = 0.0;
            for k in r..d {
                sum += a[(k, r)] * a[(k, c)];
            }
            scratch[(r, c)] = sum;
            scratch[(c, r)] = sum;
        }
    }
    a.copy_from(scratch.rb());
    Ok(())
}

/// Writes `s · s` (d×d) into `out` for a symmetric `s`: entry `(r, c)` is
/// `Σ_k s_rk s_kc = Σ_k s_kr s_kc`, a dot product of two columns, taken over
/// contiguous slices when `s` is column-major (1.9k against 2.7k instructions
/// at 7×7 for the entry-by-entry loop below, which serves other layouts).
pub(crate) fn square_in_place(s: MatRef<'_, f64>, mut out: MatMut<'_, f64>) {
    let d = s.nrows();
    if let Some(columns) = s.try_as_col_major() {
        for c in 0..d {
            let column_c = columns.col(c).as_slice();
            for r in c..d {
                let column_r = columns.col(r).as_slice();
                let sum: f64 = column_r.iter().zip(column_c).map(|(x, y)| x * y).sum();
                out[(r, c)] = sum;
                out[(c, r)] = sum;
            }
        }
        return;
    }
    for c in 0..d {
        for r in c..d {
            let sum: f64 = (0..d).map(|k| s[(r, k)] * s[(k, c)]).sum();
            out[(r, c)] = sum;
            out[(c, r)] = sum;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;
    use faer::linalg::solvers::Solve;
    use proptest::prelude::*;

    proptest! {
        /// Against faer's LLT inverse, on random SPD matrices of size 1..8.
        #[test]
        fn inverse_matches_faer(d in 1usize..8, entries in prop::collection::vec(-1.0..1.0f64, 64)) {
            let g = Mat::from_fn(d, d, |i, j| entries[i * 8 + j]);
            let a = &g * g.transpose() + Mat::<f64>::identity(d, d) * faer::Scale(0.1);
            let expected = a.llt(faer::Side::Lower).unwrap().solve(Mat::<f64>::identity(d, d));
            let mut inv = a.clone();
            let mut scratch = Mat::zeros(d, d);
            invert_in_place(inv.as_mut(), scratch.as_mut()).unwrap();
            prop_assert!((&inv - &expected).norm_max() <= 1e-10 * expected.norm_max());
            square_in_place(inv.as_ref(), scratch.as_mut());
            prop_assert!((&scratch - &expected * &expected).norm_max() <= 1e-9 * (&expected * &expected).norm_max());
            // The entry-by-entry path (a row-major view of the same symmetric
            // matrix) agrees with the column path to rounding.
            let mut strided = Mat::zeros(d, d);
            let inv_t = inv.transpose().to_owned();
            square_in_place(inv_t.transpose(), strided.as_mut());
            prop_assert!((&strided - &scratch).norm_max() <= 1e-13 * scratch.norm_max());
        }
    }

    #[test]
    fn indefinite_and_nan_are_refused() {
        let mut scratch = Mat::zeros(2, 2);
        let mut a = Mat::from_fn(2, 2, |i, j| [[1.0, 2.0], [2.0, 1.0]][i][j]);
        assert_eq!(invert_in_place(a.as_mut(), scratch.as_mut()), Err(1));
        let mut nan = Mat::from_fn(2, 2, |i, j| if i == j { f64::NAN } else { 0.0 });
        assert_eq!(invert_in_place(nan.as_mut(), scratch.as_mut()), Err(0));
    }
}
