//! Which sample is due next, and passing it to the output callback.

use super::{Control, Output};
use crate::SimError;

/// Relative slack under which the last grid time counts as `t1` (rounding of `t0 + k·dt`).
const GRID_END_SLACK: f64 = 1e-12;

/// The number of whole sample intervals `dt` in `[t0, t1]`, the last one
/// allowed to end up to a relative `GRID_END_SLACK` after `t1`: the grid
/// `t0 + k·dt` has `grid_intervals + 1` samples (`floor`, as an `f64`).
pub(crate) fn grid_intervals(t0: f64, t1: f64, dt: f64) -> f64 {
    ((t1 - t0) / dt * (1.0 + GRID_END_SLACK)).floor()
}

/// The sample schedule of one integration.
#[derive(Debug, Clone, Copy)]
pub(super) enum Emitter {
    /// Samples at `t0 + k·dt` for `k = next, …, last`, the last one snapped to `t1`
    /// when it lies within `GRID_END_SLACK·(t1 − t0)` of it.
    Grid {
        t0: f64,
        dt: f64,
        t1: f64,
        next: u64,
        last: u64,
    },
    /// A sample at every time later than the previous one.
    Steps { previous: f64 },
}

impl Emitter {
    /// The schedule for `output` on `[t0, t1]` (`t0 < t1`, both finite).
    pub(super) fn new(t0: f64, t1: f64, output: Output) -> Result<Self, SimError> {
        match output {
            Output::Steps => Ok(Self::Steps {
                previous: f64::NEG_INFINITY,
            }),
            Output::Grid { dt } => {
                if !(dt.is_finite() && dt > 0.0) {
                    return Err(SimError::InvalidSampleInterval {
                        dt,
                        why: "must be finite and > 0",
                    });
                }
                Ok(Self::Grid {
                    t0,
                    dt,
                    t1,
                    next: 0,
                    // Saturating conversion: a grid of 2^64 samples is never exhausted anyway.
                    last: grid_intervals(t0, t1, dt) as u64,
                })
            }
        }
    }

    /// The next sample time not later than `t` (s), if one is due.
    pub(super) fn next_due(&self, t: f64) -> Option<f64> {
        match *self {
            Self::Grid {
                t0,
                dt,
                t1,
                next,
                last,
            } => {
                let ts = t0 + next as f64 * dt;
                let ts = if next == last && (ts - t1).abs() <= GRID_END_SLACK * (t1 - t0) {
                    t1
                } else {
                    ts
                };
                (next <= last && ts <= t).then_some(ts)
            }
            Self::Steps { previous } => (t > previous).then_some(t),
        }
    }

    /// Passes the sample `(t, y)` to `callback` and moves past it.
    pub(super) fn emit<E, F>(
        &mut self,
        t: f64,
        y: &[f64],
        callback: &mut F,
    ) -> Result<Control, SimError<E>>
    where
        F: FnMut(f64, &[f64]) -> Result<Control, E>,
    {
        match self {
            Self::Grid { next, .. } => *next += 1,
            Self::Steps { previous } => *previous = t,
        }
        callback(t, y).map_err(|source| SimError::Callback { t, source })
    }
}
