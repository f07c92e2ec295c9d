//! The map `T` from relative joint angles to absolute link angles of a planar
//! chain, `q = T θ` with `T` lower-triangular ones, applied without forming `T`.
//!
//! `T v` is a prefix sum, `Tᵀ w` a suffix sum (`(Tᵀ w)_i = Σ_{j≥i} w_j`), and
//! the congruence `Tᵀ X T` a suffix sum along both axes, all O(n²) or less and
//! allocation-free.

use faer::reborrow::ReborrowMut;
use faer::{ColMut, ColRef, MatMut};

/// Writes `T v` into `out`: `out_j = v_0 + … + v_j` (absolute angles or rates).
pub(crate) fn prefix_sum(v: ColRef<'_, f64>, out: &mut [f64]) {
    let mut acc = 0.0;
    for (j, o) in out.iter_mut().enumerate() {
        acc += v[j];
        *o = acc;
    }
}

/// Replaces `w` by `Tᵀ w`: `w_i ← Σ_{j≥i} w_j`.
pub(crate) fn suffix_sum(mut w: ColMut<'_, f64>) {
    for i in (0..w.nrows().saturating_sub(1)).rev() {
        w[i] += w[i + 1];
    }
}

/// Replaces columns `cols` of `x` (n rows) by `Tᵀ x`, column by column.
pub(crate) fn suffix_sum_columns(mut x: MatMut<'_, f64>, cols: std::ops::Range<usize>) {
    for c in cols {
        suffix_sum(x.rb_mut().col_mut(c));
    }
}

/// Replaces the square `x` by the congruence `Tᵀ x T`:
/// `x_ij ← Σ_{k≥i, l≥j} x_kl`.
pub(crate) fn congruence(mut x: MatMut<'_, f64>) {
    let n = x.ncols();
    suffix_sum_columns(x.rb_mut(), 0..n);
    suffix_sum_columns(x.transpose_mut(), 0..n);
}

/// The squared smallest singular value of the n×n lower-triangular ones matrix
/// `T`: `σ_min(T)² = λ_min(TᵀT) = 1 / (4 cos²(π / (2n + 1)))`.
///
/// `T⁻¹` is bidiagonal (1 on the diagonal, −1 below), `T⁻¹T⁻ᵀ` the tridiagonal
/// matrix with diagonal (1, 2, …, 2) and off-diagonal −1, whose eigenvalues
/// are `4 sin²((2k − 1)π / (2(2n + 1)))`, k = 1…n; the largest (k = n) is
/// `4 cos²(π / (2n + 1))`. n = 3 gives 0.3080; n = 2 gives (3 − √5)/2.
/// The tests check it against faer's eigenvalues of `TᵀT`.
pub(crate) fn min_singular_value_squared(n: usize) -> f64 {
    let c = (std::f64::consts::PI / (2 * n + 1) as f64).cos();
    1.0 / (4.0 * c * c)
}
