//! A small dense Cholesky factorization `A = L Lᵀ` for the m×m Gram matrix
//! `JJᵀ` (m ≤ 6 in practice, where faer's per-call fixed cost would
//! dominate); its solve is `selfmotion_model::dense::cholesky_solve_in_place`.

use faer::MatMut;

/// Overwrites the lower triangle of the symmetric positive definite `a`
/// (k×k, only its lower triangle is read) with `L`, `A = L Lᵀ`.
///
/// The caller guarantees `λ_min(A) > 0`: every squared pivot is a diagonal
/// entry of a Schur complement of `A`, hence `≥ λ_min(A)`, so no division by
/// a pivot smaller than `sqrt(λ_min(A))` happens. The strict upper triangle
/// is left as it was.
pub(crate) fn factor_in_place(mut a: MatMut<'_, f64>) {
    let k = a.nrows();
    for j in 0..k {
        let mut pivot = a[(j, j)];
        for p in 0..j {
            pivot -= a[(j, p)] * a[(j, p)];
        }
        let pivot = pivot.sqrt();
        a[(j, j)] = pivot;
        for i in j + 1..k {
            let mut s = a[(i, j)];
            for p in 0..j {
                s -= a[(i, p)] * a[(j, p)];
            }
            a[(i, j)] = s / pivot;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Mat, Side};
    use proptest::prelude::*;

    /// A random symmetric positive definite k×k matrix `G Gᵀ + I/10` and a k×r right-hand side.
    fn spd_and_rhs() -> impl Strategy<Value = (Mat<f64>, Mat<f64>)> {
        (1usize..=6, 1usize..=8).prop_flat_map(|(k, r)| {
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
        /// The hand-written factor and solve agree with faer's LLT.
        #[test]
        fn agrees_with_faer((a, b) in spd_and_rhs()) {
            let mut l = a.clone();
            factor_in_place(l.as_mut());
            let reference = a.llt(Side::Lower).unwrap();
            let k = a.nrows();
            for j in 0..k {
                for i in j..k {
                    prop_assert!((l[(i, j)] - reference.L()[(i, j)]).abs() <= 1e-12 * (1.0 + a.norm_max()));
                }
            }
            let mut y = b.clone();
            selfmotion_model::dense::cholesky_solve_in_place(l.as_ref(), y.as_mut()).unwrap();
            let residual = &a * &y - &b;
            prop_assert!(residual.norm_max() <= 1e-11 * (1.0 + b.norm_max()) * (1.0 + a.norm_max()) / 0.1);
        }
    }
}
