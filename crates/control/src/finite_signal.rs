//! The controller's stage checks: a computed signal must be finite, or the
//! step fails with [`ControlError::NonFiniteSignal`] naming it (an overflow
//! inside the step, not a bad argument).

use crate::ControlError;
use faer::ColRef;

/// Checks that every entry of the computed signal `v` is finite.
///
/// # Errors
/// [`ControlError::NonFiniteSignal`] with `what` and the first non-finite entry.
#[inline]
pub(crate) fn finite(what: &'static str, v: ColRef<'_, f64>) -> Result<(), ControlError> {
    // `0·x` is 0 for finite x and NaN for NaN or ±∞: one branch-free pass,
    // the entry is searched for only on failure.
    let probe: f64 = match v.try_as_col_major() {
        Some(contiguous) => contiguous.as_slice().iter().map(|x| x * 0.0).sum(),
        None => v.iter().map(|x| x * 0.0).sum(),
    };
    if probe == 0.0 {
        return Ok(());
    }
    let value = v.iter().copied().find(|x| !x.is_finite()).unwrap_or(probe);
    Err(ControlError::NonFiniteSignal { what, value })
}

/// Checks that the computed scalar signal `value` is finite.
///
/// # Errors
/// [`ControlError::NonFiniteSignal`] with `what` and `value`.
#[inline]
pub(crate) fn finite_scalar(what: &'static str, value: f64) -> Result<(), ControlError> {
    if value.is_finite() {
        Ok(())
    } else {
        Err(ControlError::NonFiniteSignal { what, value })
    }
}
