//! Small dense kernels for per-step hot paths: copying a matrix, a
//! matrix-vector product, a Gram matrix `AᵀA`, and a Cholesky factorization
//! (in place or into another matrix) and its solve, by plain loops over
//! contiguous columns where the storage allows, on register-held copies for
//! 2 to 9 rows.
//!
//! faer's general routines carry a fixed cost per call (shape dispatch, SIMD
//! set-up, stack scratch) of some tens of nanoseconds, which dominates at the
//! sizes a controller step meets (n ≤ 7 joints, p ≤ ~80 parameters, measured
//! in the benches of `benches/controller.rs`). These kernels do the same
//! arithmetic without that cost; faer remains the tool for larger
//! factorizations and products (measured crossovers: the factorization at
//! about 24×24, the Gram matrix at about 12 columns, a single-vector solve
//! at about 100 rows). All are property-tested against faer.
//!
//! ```
//! use faer::{mat, Mat, Side};
//! use selfmotion_model::dense;
//!
//! let a = mat![[4.0, 2.0], [2.0, 3.0]];
//! let l = a.llt(Side::Lower).unwrap().L().to_owned();
//! let mut x = mat![[2.0], [1.0]];
//! dense::cholesky_solve_in_place(l.as_ref(), x.as_mut()).unwrap();
//! // A x = b
//! let residual = &a * &x - mat![[2.0], [1.0]];
//! assert!(residual.norm_max() < 1e-15);
//!
//! let mut copy = Mat::<f64>::zeros(2, 2);
//! dense::copy(copy.as_mut(), a.as_ref()).unwrap();
//! assert_eq!(copy, a);
//! ```

use crate::ModelError;
use crate::check::check_shape;
use faer::reborrow::ReborrowMut;
use faer::{ColMut, ColRef, MatMut, MatRef};

/// `Some(f::<k>(args))` for the sizes `k` = 2 to 9 that have a register-held
/// kernel, `None` for the others.
macro_rules! fixed_size {
    ($k:expr, $f:ident($($arg:expr),*)) => {
        match $k {
            2 => Some($f::<2>($($arg),*)),
            3 => Some($f::<3>($($arg),*)),
            4 => Some($f::<4>($($arg),*)),
            5 => Some($f::<5>($($arg),*)),
            6 => Some($f::<6>($($arg),*)),
            7 => Some($f::<7>($($arg),*)),
            8 => Some($f::<8>($($arg),*)),
            9 => Some($f::<9>($($arg),*)),
            _ => None,
        }
    };
}

/// Overwrites `dst` with `src` (same shape, any strides); columns are copied as
/// slices when both are column-major.
///
/// # Errors
/// [`ModelError::Dimension`] if the shapes differ.
pub fn copy(mut dst: MatMut<'_, f64>, src: MatRef<'_, f64>) -> Result<(), ModelError> {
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

/// Overwrites the lower triangle of the symmetric positive definite `a` (k×k,
/// only its lower triangle is read; the strict upper triangle is left as it
/// was) with its Cholesky factor `L`, `A = L Lᵀ`: column by column over
/// contiguous slices for column-major storage, else by the row-oriented
/// (Cholesky–Banachiewicz) recurrence; both do the same operations in the
/// same order, so they give the same bits. A column is scaled by the
/// reciprocal of its pivot (one division per column, not per entry). Measured here against faer's
/// blocked LLT: 38 against 64 ns at 3×3, 0.87–1.19 against 1.06–1.17 µs at
/// 21×21; faer is ahead from about 32×32.
///
/// Every squared pivot is a diagonal entry of a Schur complement of `A`,
/// hence `≥ λ_min(A)`; a pivot that is not finite and > 0 means `A` is not
/// (numerically) positive definite.
///
/// # Errors
/// [`ModelError::Dimension`] for a non-square `a`;
/// [`ModelError::NotPositiveDefinite`] with the failed pivot (then `a` holds
/// a partial factor).
pub fn cholesky_in_place(mut a: MatMut<'_, f64>) -> Result<(), ModelError> {
    let k = a.nrows();
    check_shape("Cholesky input", k, a.ncols(), k, k)?;
    if let Some(a) = a.rb_mut().try_as_col_major_mut() {
        return cholesky_columns(a);
    }
    for j in 0..k {
        let mut pivot = a[(j, j)];
        for p in 0..j {
            pivot -= a[(j, p)] * a[(j, p)];
        }
        let (pivot, inverse) = checked_pivot(j, pivot)?;
        a[(j, j)] = pivot;
        for i in j + 1..k {
            let mut s = a[(i, j)];
            for p in 0..j {
                s -= a[(i, p)] * a[(j, p)];
            }
            a[(i, j)] = s * inverse;
        }
    }
    Ok(())
}

/// The square root `√d` of a Cholesky pivot `d` (a Schur-complement diagonal
/// entry) and its reciprocal, or the error naming it unless `d` is finite and
/// positive. The reciprocal is `√d · (1/d)`: the square root and the division run
/// side by side, so the factorization's dependency chain (each column waits
/// on the previous one's scaled entries) carries one of them and a
/// multiplication instead of both in turn (at most 1.5 ulp against 1 ulp
/// for `1/√d`).
fn checked_pivot(j: usize, pivot: f64) -> Result<(f64, f64), ModelError> {
    if pivot.is_finite() && pivot > 0.0 {
        let root = pivot.sqrt();
        Ok((root, root * (1.0 / pivot)))
    } else {
        Err(ModelError::NotPositiveDefinite {
            what: "Cholesky input",
            pivot: j,
            value: pivot,
        })
    }
}

/// [`cholesky_in_place`] on column-major storage, column by column
/// (left-looking): column `j` of `L` is column `j` of `A` minus the axpys
/// `L[j,p] · L[j.., p]` of the finished columns `p < j`, each over contiguous
/// slices, then scaled by its pivot.
fn cholesky_columns(
    mut a: MatMut<'_, f64, usize, usize, faer::ContiguousFwd>,
) -> Result<(), ModelError> {
    let k = a.nrows();
    if let Some(outcome) = fixed_size!(k, cholesky_fixed(a.rb_mut())) {
        return outcome;
    }
    for j in 0..k {
        let (done, mut rest) = a.rb_mut().split_at_col_mut(j);
        let column = &mut rest.rb_mut().col_mut(0).as_slice_mut()[j..];
        for p in 0..j {
            let finished = &done.as_ref().col(p).as_slice()[j..];
            let ljp = finished[0];
            for (c, l) in column.iter_mut().zip(finished) {
                *c -= ljp * l;
            }
        }
        let (pivot, inverse) = checked_pivot(j, column[0])?;
        column[0] = pivot;
        for c in &mut column[1..] {
            *c *= inverse;
        }
    }
    Ok(())
}

/// [`cholesky_columns`] for `K ≤ 9` rows on a copy of the lower triangle in
/// registers (the same operations in the same order, hence the same bits):
/// at these sizes (the joints of an arm, the paper arm's 9 parameters) the
/// general loops' set-up per column cost more than the arithmetic.
fn cholesky_fixed<const K: usize>(
    mut a: MatMut<'_, f64, usize, usize, faer::ContiguousFwd>,
) -> Result<(), ModelError> {
    let mut l = load_lower::<K>(a.as_ref());
    factor_fixed(&mut l)?;
    store_lower(&l, a.rb_mut());
    Ok(())
}

/// [`cholesky_fixed`] from `a` into `out`.
fn cholesky_fixed_into<const K: usize>(
    a: MatRef<'_, f64, usize, usize, faer::ContiguousFwd>,
    out: MatMut<'_, f64, usize, usize, faer::ContiguousFwd>,
) -> Result<(), ModelError> {
    let mut l = load_lower::<K>(a);
    factor_fixed(&mut l)?;
    store_lower(&l, out);
    Ok(())
}

/// The lower triangle of a column-major `K`×`K` matrix, by columns (the
/// strict upper triangle of the array is zero).
fn load_lower<const K: usize>(
    a: MatRef<'_, f64, usize, usize, faer::ContiguousFwd>,
) -> [[f64; K]; K] {
    let mut l = [[0.0_f64; K]; K];
    for (j, column) in l.iter_mut().enumerate() {
        column[j..].copy_from_slice(&a.col(j).as_slice()[j..K]);
    }
    l
}

/// Writes the lower triangle of `l` (by columns) into `a`'s.
fn store_lower<const K: usize>(
    l: &[[f64; K]; K],
    mut a: MatMut<'_, f64, usize, usize, faer::ContiguousFwd>,
) {
    for (j, column) in l.iter().enumerate() {
        a.rb_mut().col_mut(j).as_slice_mut()[j..K].copy_from_slice(&column[j..]);
    }
}

/// The left-looking recurrence of [`cholesky_columns`] on an array of
/// columns.
fn factor_fixed<const K: usize>(l: &mut [[f64; K]; K]) -> Result<(), ModelError> {
    for j in 0..K {
        for p in 0..j {
            let ljp = l[p][j];
            for i in j..K {
                l[j][i] -= ljp * l[p][i];
            }
        }
        let (pivot, inverse) = checked_pivot(j, l[j][j])?;
        l[j][j] = pivot;
        for i in j + 1..K {
            l[j][i] *= inverse;
        }
    }
    Ok(())
}

/// Writes the Cholesky factor `L` of the symmetric positive definite `a`
/// (k×k, only its lower triangle read) into the lower triangle of `l` (k×k;
/// its strict upper triangle is left as it was): [`cholesky_in_place`] on a
/// copy, with the same bits, without copying the whole matrix first (for
/// 2–9 rows, column-major, `a` is read straight into the registers of the
/// factorization).
///
/// # Errors
/// [`ModelError::Dimension`] for a non-square `a` or an `l` of another shape;
/// [`ModelError::NotPositiveDefinite`] with the failed pivot (then `l` holds
/// a partial factor, or for 2–9 rows is left as it was).
pub fn cholesky_into(mut l: MatMut<'_, f64>, a: MatRef<'_, f64>) -> Result<(), ModelError> {
    let k = a.nrows();
    check_shape("Cholesky input", k, a.ncols(), k, k)?;
    check_shape("Cholesky factor", l.nrows(), l.ncols(), k, k)?;
    if let (Some(a), Some(mut out)) = (a.try_as_col_major(), l.rb_mut().try_as_col_major_mut()) {
        if let Some(outcome) = fixed_size!(k, cholesky_fixed_into(a, out.rb_mut())) {
            return outcome;
        }
    }
    for j in 0..k {
        for i in j..k {
            l[(i, j)] = a[(i, j)];
        }
    }
    cholesky_in_place(l)
}

/// The substitutions of [`cholesky_solve_in_place`] on column-major storage,
/// over contiguous slices.
fn solve_columns(
    l: MatRef<'_, f64, usize, usize, faer::ContiguousFwd>,
    mut b: MatMut<'_, f64, usize, usize, faer::ContiguousFwd>,
) {
    let k = l.nrows();
    for c in 0..b.ncols() {
        let b = b.rb_mut().col_mut(c).as_slice_mut();
        for j in 0..k {
            let column = &l.col(j).as_slice()[j..];
            b[j] *= 1.0 / column[0];
            let bj = b[j];
            for (bi, lij) in b[j + 1..].iter_mut().zip(&column[1..]) {
                *bi -= lij * bj;
            }
        }
        for j in (0..k).rev() {
            let column = &l.col(j).as_slice()[j..];
            let (below, solved) = (&column[1..], &b[j + 1..]);
            let s = b[j] - four_way_sum(k - j - 1, |t| below[t] * solved[t]);
            b[j] = s * (1.0 / column[0]);
        }
    }
}

/// Largest dimension with register-held kernels (`fixed_size!`).
const FIXED_ROWS: usize = 9;

/// `Σ_{t<len} term(t)`, summed in four interleaved partial sums (`t mod 4`)
/// combined as `(s0 + s1) + (s2 + s3)`: above [`FIXED_ROWS`] rows the back
/// substitution's dot products run on four independent addition chains
/// instead of one (one chain made it latency-bound: one 77-row solve took
/// 3.3 µs, 2.0 µs now, faer 2.4 µs). Up to [`FIXED_ROWS`] rows, where the
/// chains are short, every path subtracts in sequence instead, so that all
/// paths of [`cholesky_solve_in_place`] agree bit for bit at every size.
#[inline(always)]
fn four_way_sum(len: usize, term: impl Fn(usize) -> f64) -> f64 {
    let mut partial = [0.0_f64; 4];
    let whole = len - len % 4;
    for t in (0..whole).step_by(4) {
        for (lane, slot) in partial.iter_mut().enumerate() {
            *slot += term(t + lane);
        }
    }
    for (slot, t) in (whole..len).enumerate() {
        partial[slot] += term(t);
    }
    (partial[0] + partial[1]) + (partial[2] + partial[3])
}

/// The substitutions of [`cholesky_solve_in_place`] for `K` rows, with `L`
/// and each right-hand side in registers (the same operations in the same
/// order, hence the same bits).
fn solve_fixed<const K: usize>(
    l: MatRef<'_, f64, usize, usize, faer::ContiguousFwd>,
    mut b: MatMut<'_, f64, usize, usize, faer::ContiguousFwd>,
) {
    let lc = load_lower::<K>(l);
    for c in 0..b.ncols() {
        let slot = &mut b.rb_mut().col_mut(c).as_slice_mut()[..K];
        let mut x = [0.0_f64; K];
        x.copy_from_slice(slot);
        for j in 0..K {
            x[j] *= 1.0 / lc[j][j];
            let xj = x[j];
            for i in j + 1..K {
                x[i] -= lc[j][i] * xj;
            }
        }
        for j in (0..K).rev() {
            let mut s = x[j];
            for i in j + 1..K {
                s -= lc[j][i] * x[i];
            }
            x[j] = s * (1.0 / lc[j][j]);
        }
        slot.copy_from_slice(&x);
    }
}

/// Overwrites `rhs` (k×r) with `A⁻¹ rhs`, where `A = L Lᵀ` and `L` (k×k) is the
/// lower Cholesky factor of `A`: forward substitution `L Y = B`, then back
/// substitution `Lᵀ X = Y`, column by column. Only the lower triangle of `l`
/// is read. Accuracy: that of a backward-stable triangular solve. Each
/// division by a pivot is a product with its reciprocal, which does not
/// depend on the right-hand side: out-of-order execution forms it ahead,
/// and the substitution's dependency chain carries a multiplication
/// instead of a division (about a tenth of the paper arm's step was spent
/// waiting on those divisions).
///
/// # Errors
/// [`ModelError::Dimension`] for a non-square `l` or `rhs` without k rows;
/// [`ModelError::NotPositiveDefinite`] for a diagonal entry of `l` that is not
/// finite and > 0 (then `l` is no Cholesky factor); `rhs` is unchanged then.
pub fn cholesky_solve_in_place(
    l: MatRef<'_, f64>,
    mut rhs: MatMut<'_, f64>,
) -> Result<(), ModelError> {
    let k = l.nrows();
    check_shape("Cholesky factor", k, l.ncols(), k, k)?;
    check_shape("right-hand side", rhs.nrows(), rhs.ncols(), k, rhs.ncols())?;
    for j in 0..k {
        let pivot = l[(j, j)];
        if !(pivot.is_finite() && pivot > 0.0) {
            return Err(ModelError::NotPositiveDefinite {
                what: "Cholesky factor",
                pivot: j,
                value: pivot,
            });
        }
    }
    if let (Some(l), Some(mut b)) = (l.try_as_col_major(), rhs.rb_mut().try_as_col_major_mut()) {
        if fixed_size!(k, solve_fixed(l, b.rb_mut())).is_none() {
            solve_columns(l, b);
        }
        return Ok(());
    }
    for c in 0..rhs.ncols() {
        let mut b = rhs.rb_mut().col_mut(c);
        for j in 0..k {
            b[j] *= 1.0 / l[(j, j)];
            let bj = b[j];
            for i in j + 1..k {
                b[i] -= l[(i, j)] * bj;
            }
        }
        for j in (0..k).rev() {
            let s = if k <= FIXED_ROWS {
                let mut s = b[j];
                for i in j + 1..k {
                    s -= l[(i, j)] * b[i];
                }
                s
            } else {
                b[j] - four_way_sum(k - j - 1, |t| l[(j + 1 + t, j)] * b[j + 1 + t])
            };
            b[j] = s * (1.0 / l[(j, j)]);
        }
    }
    Ok(())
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
/// its mirroring); faer's triangular product is the tool for large `p`.
///
/// # Errors
/// [`ModelError::Dimension`] if `out` is not p×p.
pub fn gram(mut out: MatMut<'_, f64>, alpha: f64, a: MatRef<'_, f64>) -> Result<(), ModelError> {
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
/// [`ModelError::Dimension`] if `x` or `out` does not match `A`.
pub fn gemv(
    mut out: ColMut<'_, f64>,
    beta: f64,
    a: MatRef<'_, f64>,
    x: ColRef<'_, f64>,
    alpha: f64,
) -> Result<(), ModelError> {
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
