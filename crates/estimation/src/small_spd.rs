//! Inverse of a small symmetric positive definite matrix by the register-held
//! kernels of `selfmotion_model::dense`.
//!
//! The admissible set inverts one certificate block (3×3 to 7×7, 4×4 per body
//! of a spatial chain) per evaluation; at these sizes faer's per-call fixed cost
//! would dominate.

use faer::MatMut;
use faer::reborrow::{Reborrow, ReborrowMut};
use selfmotion_model::{ModelError, dense};

/// Overwrites the symmetric `a` (d×d, lower triangle read) with `a⁻¹` through
/// its Cholesky factor `a = LLᵀ` (into `scratch`, d×d), solving `LLᵀX = I`
/// with the kernels of [`dense`], register-held up to 9×9. `a⁻¹` is
/// symmetric to rounding.
///
/// # Errors
/// The index of the first pivot that is not finite and positive (`a` is not
/// positive definite, or holds NaN or infinity); `a` is then left as it was.
pub(crate) fn invert_in_place(
    mut a: MatMut<'_, f64>,
    mut scratch: MatMut<'_, f64>,
) -> Result<(), usize> {
    let pivot_of = |e: ModelError| match e {
        ModelError::NotPositiveDefinite { pivot, .. } => pivot,
        _ => 0,
    };
    dense::cholesky_into(scratch.rb_mut(), a.rb()).map_err(pivot_of)?;
    let d = a.nrows();
    for j in 0..d {
        for i in 0..d {
            a[(i, j)] = if i == j { 1.0 } else { 0.0 };
        }
    }
    dense::cholesky_solve_in_place(scratch.rb(), a).map_err(pivot_of)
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
            // The admissible set's square B⁻² = B⁻ᵀB⁻¹ of the computed inverse.
            dense::gram(scratch.as_mut(), 1.0, inv.as_ref()).unwrap();
            prop_assert!((&scratch - &expected * &expected).norm_max() <= 1e-9 * (&expected * &expected).norm_max());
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
