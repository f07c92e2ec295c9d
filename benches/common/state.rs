//! Shared by the benchmarks that evaluate an estimator's state.

/// Two estimator (or controller) states that differ in the first entry of
/// the information matrix `R` (by a relative 1e-12, so `R` stays SPD),
/// handed out in turn. The estimator reuses the factor of `R` while `R`
/// keeps its bits, and a least-squares controller off the admissible set's
/// boundary meets a new `R` at every step: a benchmark that passed the same
/// state every iteration would skip the factorization.
pub struct AlternatingState {
    values: [Vec<f64>; 2],
    next: usize,
}

impl AlternatingState {
    /// Alternates between `state` and `state` with the entry at
    /// `gain_start` (the first of the gain's state: `R`, `Γ` or `S`) scaled
    /// by `1 + 1e-12`.
    pub fn new(state: &[f64], gain_start: usize) -> Self {
        let mut nudged = state.to_vec();
        nudged[gain_start] *= 1.0 + 1e-12;
        Self {
            values: [state.to_vec(), nudged],
            next: 0,
        }
    }

    /// The other state than last time.
    pub fn next(&mut self) -> &[f64] {
        self.next ^= 1;
        &self.values[self.next]
    }
}
