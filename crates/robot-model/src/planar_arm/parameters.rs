//! The base parameters `φ = (a, b, f)` of a planar arm and their order.

use super::{PlanarArm, PlanarLink, Plane};
use crate::Dynamics;
use faer::Col;

impl PlanarArm {
    /// The base parameters `φ` (length `p`, order of [`PlanarArm`])
    /// of the physical links: `a_j = I_j + m_j c_j² + l_j² Σ_{i>j} m_i`,
    /// `b_j = m_j c_j + l_j Σ_{i>j} m_i`, `f_j`.
    #[must_use]
    pub fn parameters(&self) -> Col<f64> {
        let n = self.links.len();
        let mut phi = Col::<f64>::zeros(self.num_parameters());
        let mut outer_mass = 0.0; // Σ_{i>j} m_i
        for j in (0..n).rev() {
            let PlanarLink {
                length: l,
                mass: m,
                com: c,
                inertia,
                friction,
            } = self.links[j];
            phi[j] = inertia + m * c * c + l * l * outer_mass;
            if let Some(b) = self.b_index(j) {
                phi[b] = m * c + l * outer_mass;
            }
            phi[self.friction_index(j)] = friction;
            outer_mass += m;
        }
        phi
    }

    /// Column of `b_k` in `φ` (`None` for `b_1` of a horizontal arm).
    pub(super) fn b_index(&self, k: usize) -> Option<usize> {
        let n = self.links.len();
        match self.plane {
            Plane::Horizontal => (k > 0).then(|| n + k - 1),
            Plane::Vertical { .. } => Some(n + k),
        }
    }

    /// Column of `f_j` in `φ`.
    pub(super) fn friction_index(&self, j: usize) -> usize {
        self.num_parameters() - self.links.len() + j
    }

    /// `b_k` read from `φ` (0 for `b_1` of a horizontal arm, where it never enters).
    pub(super) fn b(
        &self,
        phi: &(impl std::ops::Index<usize, Output = f64> + ?Sized),
        k: usize,
    ) -> f64 {
        self.b_index(k).map_or(0.0, |i| phi[i])
    }
}
