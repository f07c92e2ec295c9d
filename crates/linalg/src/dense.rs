//! Small dense products for per-step hot paths: copying a matrix, a
//! matrix-vector product and a Gram matrix `AᵀA`, by plain loops over
//! contiguous columns where the storage allows, on register-held copies for
//! the row counts a controller step meets.
//!
//! faer's general routines carry a fixed cost per call (shape dispatch, SIMD
//! set-up, stack scratch) of some tens of nanoseconds, which dominates at the
//! sizes a controller step meets (n ≤ 7 joints, p ≤ ~80 parameters, measured
//! in the benches of `benches/controller.rs`). These kernels do the same
//! arithmetic without that cost; faer remains the tool for larger products
//! (measured crossover: the Gram matrix of a 3×p matrix at about p = 24;
//! see [`gram`]). The Cholesky
//! kernels are in [`cholesky`](crate::cholesky). All are property-tested
//! against faer.
//!
//! ```
//! use faer::{mat, Mat};
//! use selfmotion_linalg::dense;
//!
//! let a = mat![[4.0, 2.0], [2.0, 3.0]];
//! let mut copy = Mat::<f64>::zeros(2, 2);
//! dense::copy(copy.as_mut(), a.as_ref()).unwrap();
//! assert_eq!(copy, a);
//!
//! // y = A x
//! let x = faer::col![1.0, -1.0];
//! let mut y = faer::Col::<f64>::zeros(2);
//! dense::gemv(y.as_mut(), 0.0, a.as_ref(), x.as_ref(), 1.0).unwrap();
//! assert_eq!(y, faer::col![2.0, -1.0]);
//! ```

use crate::LinalgError;
use crate::check::check_shape;
use faer::reborrow::ReborrowMut;
use faer::{ColMut, ColRef, MatMut, MatRef};

/// Overwrites `dst` with `src` (same shape, any strides); columns are copied as
/// slices when both are column-major.
///
/// # Errors
/// [`LinalgError::Dimension`] if the shapes differ.
pub fn copy(mut dst: MatMut<'_, f64>, src: MatRef<'_, f64>) -> Result<(), LinalgError> {
    check_shape(
        "copy destination",
        dst.nrows(),
        dst.ncols(),
        src.nrows(),
        src.ncols(),
    )?;
    if let (Some(mut d), Some(s)) = (dst.rb_mut().try_as_col_major_mut(), src.try_as_col_major()) {
        if fixed_size!(s.nrows(), copy_columns(d.rb_mut(), s)).is_none() {
            for j in 0..s.ncols() {
                d.rb_mut()
                    .col_mut(j)
                    .as_slice_mut()
                    .copy_from_slice(s.col(j).as_slice());
            }
        }
        return Ok(());
    }
    for j in 0..src.ncols() {
        for i in 0..src.nrows() {
            dst[(i, j)] = src[(i, j)];
        }
    }
    Ok(())
}

/// [`copy`] of column-major matrices with `K` rows: a copy of a length known
/// at compile time is a few moves, where one of a run-time length is a call
/// to `memcpy` per column (a fifth of `Redundancy::update`'s instructions on
/// the paper arm went to copying 2×3 matrices).
fn copy_columns<const K: usize>(
    mut dst: MatMut<'_, f64, usize, usize, faer::ContiguousFwd>,
    src: MatRef<'_, f64, usize, usize, faer::ContiguousFwd>,
) {
    for j in 0..src.ncols() {
        dst.rb_mut().col_mut(j).as_slice_mut()[..K].copy_from_slice(&src.col(j).as_slice()[..K]);
    }
}
/// `o += A (α x)` for a column-major `A` with `M` rows, column by column
/// like the general loop (the same operations in the same order, hence the
/// same bits) but with the `M` sums held in registers: at the controller's
/// sizes (2–7 rows) the general loop's per-column set-up cost more than
/// its arithmetic.
fn axpy_columns<const M: usize>(
    o: &mut [f64],
    a: MatRef<'_, f64, usize, usize, faer::ContiguousFwd>,
    xs: &[f64],
    alpha: f64,
) {
    let mut sums: [f64; M] = core::array::from_fn(|i| o[i]);
    for (column, &xj) in a.col_iter().zip(xs) {
        let xj = alpha * xj;
        let column = &column.as_slice()[..M];
        for i in 0..M {
            sums[i] += column[i] * xj;
        }
    }
    o[..M].copy_from_slice(&sums);
}

/// `Σ a_i b_i` over the first `N` entries, summed from 0 in order (the bits
/// of the general iterator sum), unrolled.
fn dot_fixed<const N: usize>(a: &[f64], b: &[f64]) -> f64 {
    let (a, b) = (&a[..N], &b[..N]);
    let mut s = 0.0;
    for i in 0..N {
        s += a[i] * b[i];
    }
    s
}

/// `Σ a_i b_i` over the common length, summed from 0 in order.
fn dot_general(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(a, b)| a * b).sum()
}

/// Evaluates `$body` with `$dot` bound to the dot product of slices of
/// length `$n`: [`dot_fixed`] where unrolled, [`dot_general`] otherwise (the
/// same bits). A function item, not a pointer, so that each expansion
/// inlines its dot products.
macro_rules! with_dot {
    ($n:expr, $dot:ident => $body:expr) => {
        match $n {
            2 => {
                let $dot = dot_fixed::<2>;
                $body
            }
            3 => {
                let $dot = dot_fixed::<3>;
                $body
            }
            6 => {
                let $dot = dot_fixed::<6>;
                $body
            }
            7 => {
                let $dot = dot_fixed::<7>;
                $body
            }
            _ => {
                let $dot = dot_general;
                $body
            }
        }
    };
}

/// The Gram matrix `out ← α AᵀA` (A n×p, out p×p), exactly symmetric: each
/// entry of the lower triangle is `α` times the dot product of two columns
/// of `A` (summed from the first row, in order) and is written to both
/// triangles. The information rate `Ṙ = WᵀW` of the paper's eq. (47) is
/// this product.
///
/// Meant for the sizes of a controller step's small products (the paper
/// arm's 3×9 `W`: a fifth of the instructions of faer's general product and
/// its mirroring). Measured for a 3×p `A` (`benches/dense.rs`, criterion
/// medians with 1 s measurements on the shared, loaded 2-core machine,
/// 2026-12-17): 113 ns against faer's general product's 333 ns (and its
/// lower-triangular product's 588 ns) at p = 9, 203 against 366 ns at
/// p = 12, 473 against 601 ns at p = 20, and 660 against 726 ns at p = 24,
/// where the two meet; faer's products are the tool for larger `p`.
///
/// # Errors
/// [`LinalgError::Dimension`] if `out` is not p×p.
pub fn gram(mut out: MatMut<'_, f64>, alpha: f64, a: MatRef<'_, f64>) -> Result<(), LinalgError> {
    let (n, p) = (a.nrows(), a.ncols());
    check_shape("gram out", out.nrows(), out.ncols(), p, p)?;
    if let Some(a) = a.try_as_col_major() {
        with_dot!(n, dot => {
            for j in 0..p {
                let cj = a.col(j).as_slice();
                for i in j..p {
                    let s = alpha * dot(a.col(i).as_slice(), cj);
                    out[(i, j)] = s;
                    out[(j, i)] = s;
                }
            }
        });
        return Ok(());
    }
    for j in 0..p {
        for i in j..p {
            let mut s = 0.0;
            for k in 0..n {
                s += a[(k, i)] * a[(k, j)];
            }
            out[(i, j)] = alpha * s;
            out[(j, i)] = alpha * s;
        }
    }
    Ok(())
}

/// `out ← β out + α A x` (A m×n, x n, out m). With `β = 0` the old `out` is
/// not read (it may hold NaN). A column-major `A` is traversed by columns
/// (axpy), a row-major one (the transpose of a column-major matrix, such as
/// `Wᵀ`) by rows (dot products), anything else entry by entry; contiguous
/// vectors are used as slices.
///
/// # Errors
/// [`LinalgError::Dimension`] if `x` or `out` does not match `A`.
pub fn gemv(
    mut out: ColMut<'_, f64>,
    beta: f64,
    a: MatRef<'_, f64>,
    x: ColRef<'_, f64>,
    alpha: f64,
) -> Result<(), LinalgError> {
    let (m, n) = (a.nrows(), a.ncols());
    check_shape("gemv x", x.nrows(), 1, n, 1)?;
    check_shape("gemv out", out.nrows(), 1, m, 1)?;
    let blend = |old: f64, s: f64| {
        if beta == 0.0 {
            alpha * s
        } else {
            beta * old + alpha * s
        }
    };
    if let (Some(mut o), Some(xs)) = (out.rb_mut().try_as_col_major_mut(), x.try_as_col_major()) {
        let (o, xs) = (o.rb_mut().as_slice_mut(), xs.as_slice());
        if let Some(a) = a.try_as_col_major() {
            if beta == 0.0 {
                o.fill(0.0);
            } else if beta != 1.0 {
                o.iter_mut().for_each(|v| *v *= beta);
            }
            match m {
                1 => axpy_columns::<1>(o, a, xs, alpha),
                2 => axpy_columns::<2>(o, a, xs, alpha),
                3 => axpy_columns::<3>(o, a, xs, alpha),
                4 => axpy_columns::<4>(o, a, xs, alpha),
                6 => axpy_columns::<6>(o, a, xs, alpha),
                7 => axpy_columns::<7>(o, a, xs, alpha),
                _ => {
                    for (column, &xj) in a.col_iter().zip(xs) {
                        let xj = alpha * xj;
                        for (v, &aij) in o.iter_mut().zip(column.as_slice()) {
                            *v += aij * xj;
                        }
                    }
                }
            }
            return Ok(());
        }
        if let Some(at) = a.transpose().try_as_col_major() {
            with_dot!(n, dot => {
                for (v, row) in o.iter_mut().zip(at.col_iter()) {
                    *v = blend(*v, dot(row.as_slice(), xs));
                }
            });
            return Ok(());
        }
    }
    for i in 0..m {
        let mut s = 0.0;
        for j in 0..n {
            s += a[(i, j)] * x[j];
        }
        out[i] = blend(out[i], s);
    }
    Ok(())
}
