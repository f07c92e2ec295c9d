//! The Cholesky factorization `A = LLᵀ` of a small symmetric positive
//! definite matrix (in place or into another matrix), its solve and the
//! inverse through it, by plain loops over contiguous columns where the
//! storage allows, on register-held copies for 2 to 9 rows.
//!
//! faer's blocked LLT carries a fixed cost per call that dominates at the
//! sizes a controller step meets; these kernels do the same arithmetic
//! without it. Measured crossovers (`benches/dense.rs`, criterion medians
//! with 1 s measurements on the shared, loaded 2-core machine, 2026-12-17):
//! the factorization at about 16×16 (faer is ahead from 21×21 on), a
//! single-vector solve at about 128 rows. All are property-tested against
//! faer.
//!
//! ```
//! use faer::{mat, Side};
//! use selfmotion_linalg::cholesky;
//!
//! let a = mat![[4.0, 2.0], [2.0, 3.0]];
//! let l = a.llt(Side::Lower).unwrap().L().to_owned();
//! let mut x = mat![[2.0], [1.0]];
//! cholesky::solve_in_place(l.as_ref(), x.as_mut()).unwrap();
//! // A x = b
//! let residual = &a * &x - mat![[2.0], [1.0]];
//! assert!(residual.norm_max() < 1e-15);
//! ```

use crate::LinalgError;
use crate::check::check_shape;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{MatMut, MatRef};

/// Overwrites the lower triangle of the symmetric positive definite `a` (k×k,
/// only its lower triangle is read; the strict upper triangle is left as it
/// was) with its Cholesky factor `L`, `A = L Lᵀ`: column by column over
/// contiguous slices for column-major storage, else by the row-oriented
/// (Cholesky–Banachiewicz) recurrence; both do the same operations in the
/// same order, so they give the same bits. A column is scaled by the
/// reciprocal of its pivot (one division per column, not per entry).
/// Measured against faer's blocked LLT (`benches/dense.rs`, each with a copy
/// of the input; medians on the loaded shared machine, 2026-12-17): 58
/// against 159 ns at 3×3, 0.38 against 0.43 µs at 9×9, 1.07 against 0.88 µs
/// at 16×16, 2.06 against 1.82 µs at 21×21 and 3.8 against 2.2 µs at 32×32:
/// faer is ahead from about 16×16.
///
/// Every squared pivot is a diagonal entry of a Schur complement of `A`,
/// hence `≥ λ_min(A)`; a pivot that is not finite and > 0 means `A` is not
/// (numerically) positive definite.
///
/// # Errors
/// [`LinalgError::Dimension`] for a non-square `a`;
/// [`LinalgError::NotPositiveDefinite`] with the failed pivot (then `a` holds
/// a partial factor).
pub fn factor_in_place(mut a: MatMut<'_, f64>) -> Result<(), LinalgError> {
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
fn checked_pivot(j: usize, pivot: f64) -> Result<(f64, f64), LinalgError> {
    if pivot.is_finite() && pivot > 0.0 {
        let root = pivot.sqrt();
        Ok((root, root * (1.0 / pivot)))
    } else {
        Err(LinalgError::NotPositiveDefinite {
            what: "Cholesky input",
            pivot: j,
            value: pivot,
        })
    }
}

/// [`factor_in_place`] on column-major storage, column by column
/// (left-looking): column `j` of `L` is column `j` of `A` minus the axpys
/// `L[j,p] · L[j.., p]` of the finished columns `p < j`, each over contiguous
/// slices, then scaled by its pivot.
fn cholesky_columns(
    mut a: MatMut<'_, f64, usize, usize, faer::ContiguousFwd>,
) -> Result<(), LinalgError> {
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
) -> Result<(), LinalgError> {
    let mut l = load_lower::<K>(a.as_ref());
    factor_fixed(&mut l)?;
    store_lower(&l, a.rb_mut());
    Ok(())
}

/// [`cholesky_fixed`] from `a` into `out`.
fn cholesky_fixed_into<const K: usize>(
    a: MatRef<'_, f64, usize, usize, faer::ContiguousFwd>,
    out: MatMut<'_, f64, usize, usize, faer::ContiguousFwd>,
) -> Result<(), LinalgError> {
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
fn factor_fixed<const K: usize>(l: &mut [[f64; K]; K]) -> Result<(), LinalgError> {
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
/// its strict upper triangle is left as it was): [`factor_in_place`] on a
/// copy, with the same bits, without copying the whole matrix first (for
/// 2–9 rows, column-major, `a` is read straight into the registers of the
/// factorization).
///
/// # Errors
/// [`LinalgError::Dimension`] for a non-square `a` or an `l` of another shape;
/// [`LinalgError::NotPositiveDefinite`] with the failed pivot (then `l` holds
/// a partial factor, or for 2–9 rows is left as it was).
pub fn factor_into(mut l: MatMut<'_, f64>, a: MatRef<'_, f64>) -> Result<(), LinalgError> {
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
    factor_in_place(l)
}

/// The substitutions of [`solve_in_place`] on column-major storage,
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
/// paths of [`solve_in_place`] agree bit for bit at every size.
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

/// The substitutions of [`solve_in_place`] for `K` rows, with `L`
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
/// [`LinalgError::Dimension`] for a non-square `l` or `rhs` without k rows;
/// [`LinalgError::NotPositiveDefinite`] for a diagonal entry of `l` that is not
/// finite and > 0 (then `l` is no Cholesky factor); `rhs` is unchanged then.
pub fn solve_in_place(l: MatRef<'_, f64>, mut rhs: MatMut<'_, f64>) -> Result<(), LinalgError> {
    let k = l.nrows();
    check_shape("Cholesky factor", k, l.ncols(), k, k)?;
    check_shape("right-hand side", rhs.nrows(), rhs.ncols(), k, rhs.ncols())?;
    for j in 0..k {
        let pivot = l[(j, j)];
        if !(pivot.is_finite() && pivot > 0.0) {
            return Err(LinalgError::NotPositiveDefinite {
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

/// Overwrites the symmetric positive definite `a` (d×d, only its lower
/// triangle read) with `a⁻¹`, through its Cholesky factor `a = LLᵀ` written
/// into `scratch` (d×d), by solving `LLᵀX = I` with [`solve_in_place`]
/// (register-held up to 9×9). `a⁻¹` is symmetric to rounding.
///
/// # Errors
/// [`LinalgError::Dimension`] for a non-square `a` or a `scratch` of another
/// shape; [`LinalgError::NotPositiveDefinite`] with the first pivot that is
/// not finite and positive (`a` is not positive definite, or holds NaN or
/// infinity). `a` is left as it was on every error.
pub fn invert_in_place(
    mut a: MatMut<'_, f64>,
    mut scratch: MatMut<'_, f64>,
) -> Result<(), LinalgError> {
    factor_into(scratch.rb_mut(), a.rb())?;
    let d = a.nrows();
    for j in 0..d {
        for i in 0..d {
            a[(i, j)] = if i == j { 1.0 } else { 0.0 };
        }
    }
    solve_in_place(scratch.rb(), a)
}
