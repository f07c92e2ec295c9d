//! Argument checks shared by every model: dimensions and finiteness.
//!
//! Public so that downstream models (and the upper layers) validate their
//! inputs the same way and report the same errors.

use crate::ModelError;
use faer::{ColRef, MatRef};

/// Checks that `v` has `len` rows and only finite entries.
///
/// # Errors
/// [`ModelError::Dimension`] or [`ModelError::NonFinite`], naming `what`.
pub fn check_col(what: &'static str, v: ColRef<'_, f64>, len: usize) -> Result<(), ModelError> {
    if v.nrows() != len {
        return Err(ModelError::Dimension {
            what,
            expected_rows: len,
            expected_cols: 1,
            rows: v.nrows(),
            cols: 1,
        });
    }
    for i in 0..len {
        let value = v[i];
        if !value.is_finite() {
            return Err(ModelError::NonFinite {
                what,
                index: i,
                value,
            });
        }
    }
    Ok(())
}

/// Checks that `m` is `rows`×`cols` and holds only finite entries.
///
/// # Errors
/// [`ModelError::Dimension`] or [`ModelError::NonFinite`], naming `what`.
pub fn check_mat(
    what: &'static str,
    m: MatRef<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<(), ModelError> {
    check_shape(what, m.nrows(), m.ncols(), rows, cols)?;
    for j in 0..cols {
        for i in 0..rows {
            let value = m[(i, j)];
            if !value.is_finite() {
                return Err(ModelError::NonFinite {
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
/// [`ModelError::Dimension`], naming `what`.
pub fn check_shape(
    what: &'static str,
    got_rows: usize,
    got_cols: usize,
    rows: usize,
    cols: usize,
) -> Result<(), ModelError> {
    if got_rows != rows || got_cols != cols {
        return Err(ModelError::Dimension {
            what,
            expected_rows: rows,
            expected_cols: cols,
            rows: got_rows,
            cols: got_cols,
        });
    }
    Ok(())
}
