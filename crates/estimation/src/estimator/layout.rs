//! Where the estimator's state lies in its flat slice, and the checked view of
//! its four parts.

use crate::EstimationError;
use core::ops::Range;
use faer::{ColRef, MatRef};
use selfmotion_linalg::check::check_col;

/// Positions of the estimator's state in its flat slice, for `n` joints and
/// `p` parameters: `[φ̂ (p), gain (p×p, column-major: R = Γ⁻¹, Γ or S), P (n×p,
/// column-major), τ_f (n)]`, `p + p² + np + n` numbers in all.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct StateLayout {
    pub(super) n: usize,
    pub(super) p: usize,
}

impl StateLayout {
    /// The layout for `n` joints and `p` parameters.
    pub fn new(n: usize, p: usize) -> Self {
        Self { n, p }
    }

    /// `φ̂`, the parameter estimate (p, the model's parameter units).
    pub fn parameters(&self) -> Range<usize> {
        0..self.p
    }

    /// The gain's state (p×p, column-major), by the update's
    /// [`GainForm`](crate::GainForm): the information matrix `R = Γ⁻¹` of
    /// eq. (47) (symmetric; least squares in information form and the
    /// gradient law), `Γ` of eq. (48) (symmetric; covariance form), or `S`
    /// with `Γ = SSᵀ` (square-root form).
    pub fn gain(&self) -> Range<usize> {
        let start = self.parameters().end;
        start..start + self.p * self.p
    }

    /// `P`, the filtered-regressor state of eq. (31) per ERRATA E2 (n×p, column-major).
    pub fn filter(&self) -> Range<usize> {
        let start = self.gain().end;
        start..start + self.n * self.p
    }

    /// `τ_f`, the filtered torque of eq. (32) (n, N·m).
    pub fn filtered_torque(&self) -> Range<usize> {
        let start = self.filter().end;
        start..start + self.n
    }

    /// Length of the whole state slice, `p + p² + np + n`.
    pub fn dim(&self) -> usize {
        self.filtered_torque().end
    }

    /// Checks a state slice's length and finiteness (the estimator's input
    /// boundary, once per evaluation) and views its four parts.
    pub(super) fn split<'a>(&self, state: &'a [f64]) -> Result<StateParts<'a>, EstimationError> {
        check_col("estimator state", ColRef::from_slice(state), self.dim())?;
        Ok(StateParts {
            phi: ColRef::from_slice(&state[self.parameters()]),
            gain: MatRef::from_column_major_slice(&state[self.gain()], self.p, self.p),
            filter: MatRef::from_column_major_slice(&state[self.filter()], self.n, self.p),
            tau_f: ColRef::from_slice(&state[self.filtered_torque()]),
        })
    }
}

/// The four parts of a checked state slice.
pub(super) struct StateParts<'a> {
    /// `φ̂` (p).
    pub(super) phi: ColRef<'a, f64>,
    /// The gain's state: `R = Γ⁻¹`, `Γ` or `S` (p×p).
    pub(super) gain: MatRef<'a, f64>,
    /// `P` (n×p).
    pub(super) filter: MatRef<'a, f64>,
    /// `τ_f` (n).
    pub(super) tau_f: ColRef<'a, f64>,
}
