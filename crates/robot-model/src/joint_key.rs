//! The key of a per-`θ` cache in a workspace: the bits of the last joint vector.
//!
//! Model and task-map workspaces keep the terms that depend on `θ` alone
//! (sines and cosines, body poses) for the last `θ`, because a controller
//! step evaluates them several times at one `θ`. The key compares bit for
//! bit, so a reused workspace gives exactly what a fresh one gives.
//!
//! ```
//! use faer::col;
//! use selfmotion_model::JointKey;
//!
//! let mut key = JointKey::new(2);
//! let theta = col![0.1, 0.2];
//! assert!(!key.same_as_last(theta.as_ref())); // first call: compute, remembered
//! assert!(key.same_as_last(theta.as_ref())); // same θ: reuse
//! assert!(!key.same_as_last(col![0.1, -0.2].as_ref()));
//! assert!(!key.same_as_last(col![0.1].as_ref())); // another length: never matches
//! ```

use faer::ColRef;

/// The bits of the last joint vector seen (none before the first call).
#[derive(Debug, Clone)]
pub struct JointKey {
    bits: Vec<u64>,
    set: bool,
}

impl JointKey {
    /// A key for joint vectors of length `n` (the only allocation).
    pub fn new(n: usize) -> Self {
        Self {
            bits: vec![0; n],
            set: false,
        }
    }

    /// Whether `theta` is, bit for bit, the joint vector of the last call; if
    /// not, it becomes the remembered one. A vector of another length never
    /// matches and is not remembered.
    pub fn same_as_last(&mut self, theta: ColRef<'_, f64>) -> bool {
        if theta.nrows() != self.bits.len() {
            self.set = false;
            return false;
        }
        if self.set
            && self
                .bits
                .iter()
                .zip(theta.iter())
                .all(|(b, t)| *b == t.to_bits())
        {
            return true;
        }
        for (b, t) in self.bits.iter_mut().zip(theta.iter()) {
            *b = t.to_bits();
        }
        self.set = true;
        false
    }
}
