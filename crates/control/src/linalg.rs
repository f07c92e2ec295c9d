//! Small dense kernels on faer views for the control step.
//!
//! At the sizes of a control step (n ≤ ~10, m ≤ 6) faer's per-call fixed
//! cost dominates a matrix–vector product, so these are plain loops; they are
//! checked against faer's products in the unit tests below.

use faer::reborrow::ReborrowMut;
use faer::{ColMut, ColRef, MatRef};

/// `out = beta · out + alpha · A x` (A is r×c, x has c rows, out r rows).
/// With `beta = 0`, `out` is not read.
pub(crate) fn gemv(
    mut out: ColMut<'_, f64>,
    beta: f64,
    a: MatRef<'_, f64>,
    x: ColRef<'_, f64>,
    alpha: f64,
) {
    debug_assert_eq!(a.nrows(), out.nrows());
    debug_assert_eq!(a.ncols(), x.nrows());
    for i in 0..out.nrows() {
        out[i] = if beta == 0.0 { 0.0 } else { beta * out[i] };
    }
    for j in 0..a.ncols() {
        let xj = alpha * x[j];
        if xj != 0.0 {
            for (o, a_ij) in out.rb_mut().iter_mut().zip(a.col(j).iter()) {
                *o += a_ij * xj;
            }
        }
    }
}

/// Euclidean dot product of two columns of equal length.
pub(crate) fn dot(a: ColRef<'_, f64>, b: ColRef<'_, f64>) -> f64 {
    debug_assert_eq!(a.nrows(), b.nrows());
    (0..a.nrows()).map(|i| a[i] * b[i]).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Col, Mat};

    #[test]
    fn gemv_matches_faer_product() {
        let a = Mat::from_fn(4, 3, |i, j| {
            (i as f64 + 1.0) * 0.3 - (j as f64) * 0.7 + (i * j) as f64
        });
        let x = Col::from_fn(3, |i| 1.0 - 0.5 * i as f64);
        let mut out = Col::from_fn(4, |i| i as f64);
        let expected = Col::from_fn(4, |i| 2.0 * i as f64) + (&a * &x) * (-1.5);
        gemv(out.as_mut(), 2.0, a.as_ref(), x.as_ref(), -1.5);
        for i in 0..4 {
            assert!(
                (out[i] - expected[i]).abs() < 1e-12,
                "{i}: {} vs {}",
                out[i],
                expected[i]
            );
        }
        let mut fresh = Col::from_fn(4, |_| f64::NAN);
        gemv(fresh.as_mut(), 0.0, a.as_ref(), x.as_ref(), 1.0);
        let product = &a * &x;
        for i in 0..4 {
            assert!((fresh[i] - product[i]).abs() < 1e-12);
        }
        let y = Col::from_fn(3, |i| i as f64 + 0.25);
        let expected_dot: f64 = x.transpose() * &y;
        assert!((dot(x.as_ref(), y.as_ref()) - expected_dot).abs() < 1e-14);
    }
}
