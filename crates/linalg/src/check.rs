//! Argument checks shared by every model: dimensions and finiteness.
//!
//! Public so that downstream models (and the upper layers) validate their
//! inputs the same way and report the same errors.

use crate::LinalgError;
use faer::{ColRef, MatRef};

/// Checks that `v` has `len` rows and only finite entries.
///
/// The common case, a short contiguous finite vector of the right length
/// (the joint states: dozens of checks per controller step), is decided
/// inline; anything else goes to the general check.
///
/// # Errors
/// [`LinalgError::Dimension`] or [`LinalgError::NonFinite`], naming `what`.
#[inline]
pub fn check_col(what: &'static str, v: ColRef<'_, f64>, len: usize) -> Result<(), LinalgError> {
    if v.nrows() == len && len < 8 {
        if let Some(contiguous) = v.try_as_col_major() {
            let probe: f64 = contiguous.as_slice().iter().map(|x| x * 0.0).sum();
            if probe == 0.0 {
                return Ok(());
            }
        }
    }
    check_col_general(what, v, len)
}

/// [`check_col`] for every other case, and the error reports.
#[inline(never)]
fn check_col_general(
    what: &'static str,
    v: ColRef<'_, f64>,
    len: usize,
) -> Result<(), LinalgError> {
    if v.nrows() != len {
        return Err(LinalgError::Dimension {
            what,
            expected_rows: len,
            expected_cols: 1,
            rows: v.nrows(),
            cols: 1,
        });
    }
    // Fast path: one branch-free pass (`0·x` is 0 for finite x and NaN for
    // NaN or ±∞, so the sum is 0 exactly when every entry is finite), in eight
    // independent lanes so that the adds vectorize instead of waiting on each
    // other (short contiguous vectors, the joint states, pass in
    // `check_col` itself); the index of the offending entry is searched only
    // on failure.
    let probe: f64 = match v.try_as_col_major() {
        Some(contiguous) => {
            let slice = contiguous.as_slice();
            let mut lanes = [0.0_f64; 8];
            let mut chunks = slice.chunks_exact(8);
            for chunk in &mut chunks {
                for (lane, x) in lanes.iter_mut().zip(chunk) {
                    *lane += x * 0.0;
                }
            }
            let tail: f64 = chunks.remainder().iter().map(|x| x * 0.0).sum();
            lanes.iter().sum::<f64>() + tail
        }
        None => v.iter().map(|x| x * 0.0).sum(),
    };
    let all_finite = probe == 0.0;
    if all_finite {
        return Ok(());
    }
    let index = (0..len).find(|&i| !v[i].is_finite()).unwrap_or(0);
    Err(LinalgError::NonFinite {
        what,
        index,
        value: v[index],
    })
}

/// Checks that `m` is `rows`×`cols` and holds only finite entries.
///
/// # Errors
/// [`LinalgError::Dimension`] or [`LinalgError::NonFinite`], naming `what`.
pub fn check_mat(
    what: &'static str,
    m: MatRef<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<(), LinalgError> {
    check_shape(what, m.nrows(), m.ncols(), rows, cols)?;
    for j in 0..cols {
        for i in 0..rows {
            let value = m[(i, j)];
            if !value.is_finite() {
                return Err(LinalgError::NonFinite {
                    what,
                    index: j * rows + i,
                    value,
                });
            }
        }
    }
    Ok(())
}

/// Checks that an output buffer is `rows`×`cols` (its contents are not read).
///
/// # Errors
/// [`LinalgError::Dimension`], naming `what`.
pub fn check_shape(
    what: &'static str,
    got_rows: usize,
    got_cols: usize,
    rows: usize,
    cols: usize,
) -> Result<(), LinalgError> {
    if got_rows != rows || got_cols != cols {
        return Err(LinalgError::Dimension {
            what,
            expected_rows: rows,
            expected_cols: cols,
            rows: got_rows,
            cols: got_cols,
        });
    }
    Ok(())
}
