//! The inertia certificate of a planar arm (the paper's Remark 4).

use super::PlanarArm;
use crate::absolute_angles::min_singular_value_squared;
use crate::{Dynamics, InertiaCertificate};
use faer::reborrow::ReborrowMut;

impl PlanarArm {
    /// Certificate that `M(θ;φ) ⪰ σ_min(T)² λ_min(K₀(φ)) I` for every `θ`
    /// whenever `λ_min(K₀(φ)) ≥ 0`, with `K₀ = K` at all relative angles zero
    /// (`K₀_jj = a_j`, `K₀_jk = D_jk`), linear in `φ`.
    ///
    /// Proof: with `U = diag(e^{i q_j})` (unitary), `K(q) = Re(U* K₀ U)`, so for
    /// real `ω`, `ωᵀ K ω = (Uω)* K₀ (Uω) ≥ λ_min(K₀) |Uω|² = λ_min(K₀) |ω|²`.
    /// With `ω = Tθ̇` and `|Tθ̇|² ≥ σ_min(T)² |θ̇|²`, `θ̇ᵀ M θ̇ ≥ σ_min(T)² λ_min(K₀) |θ̇|²`
    /// when `λ_min(K₀) ≥ 0`. The bound on `K` is tight (`K = K₀` at θ = 0), and
    /// since `M(0) = Tᵀ K₀ T` is congruent to `K₀`, `K₀ ≻ 0` is also necessary
    /// for `M(θ) ≻ 0` at every `θ`. `scale = σ_min(T)² = 1/(4 cos²(π/(2n+1)))`.
    #[must_use]
    pub fn inertia_certificate(&self) -> InertiaCertificate {
        let n = self.dof();
        InertiaCertificate::single_block(
            n,
            self.num_parameters(),
            min_singular_value_squared(n),
            |phi, mut k0| {
                self.fill_pairs(phi, |_, _| (1.0, 1.0), k0.rb_mut());
                for j in 0..n {
                    k0[(j, j)] = phi[j];
                }
            },
        )
    }
}
