//! Shared by the benchmarks.

use faer::{Col, ColRef};

/// Two joint vectors 1e-9 rad apart, handed out in turn. The model and
/// task-map workspaces keep the trigonometric terms (or body poses) of the
/// last `θ`, and a controller meets a new `θ` at every step: a benchmark that
/// passed the same `θ` every iteration would measure the cache, not a step.
pub struct Alternating {
    values: [Col<f64>; 2],
    next: usize,
}

impl Alternating {
    /// Alternates between `theta` and `theta + 1e-9`.
    pub fn new(theta: ColRef<'_, f64>) -> Self {
        let nudged = Col::from_fn(theta.nrows(), |i| theta[i] + 1e-9);
        Self {
            values: [theta.to_owned(), nudged],
            next: 0,
        }
    }

    /// The other joint vector than last time.
    pub fn next(&mut self) -> ColRef<'_, f64> {
        self.next ^= 1;
        self.values[self.next].as_ref()
    }
}
