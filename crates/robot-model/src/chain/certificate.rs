//! The inertia certificate of an all-revolute chain: one 4×4 linear matrix
//! inequality per body, on its scaled pseudo-inertia.

use super::regressor::BODY_PARAMETERS;
use super::{ChainDynamics, JointKind, RigidBody};
use crate::{Dynamics, InertiaCertificate, ModelError};
use faer::Mat;

impl ChainDynamics {
    /// Certificate that `M(θ;φ) ⪰ scale · μ · I` for every `θ` whenever every
    /// block `B_i(φ) = D^{−1/2} J(π_i) D^{−1/2} ⪰ μ I` with `μ ≥ 0`, for an
    /// all-revolute chain; `J` is the pseudo-inertia
    /// ([`RigidBody::pseudo_inertia`], linear in `π_i`),
    /// `D = diag(ℓ², ℓ², ℓ², 1)` with `ℓ = length_scale` (m), and
    /// `scale = ℓ² / (2 cos²(π / (2n + 1)))` (m² times the block's kg).
    ///
    /// One block per body (`blocks[i]`, 4×4, one coefficient matrix per entry
    /// of `φ`); the friction parameters and the other bodies' parameters have
    /// zero coefficients. `ℓ` trades the bound on the rotational against the
    /// translational mass distribution: a value near the bodies' radius of
    /// gyration gives the largest `μ`.
    ///
    /// Proof. Body `i` moving with angular velocity `ω_i` and origin velocity
    /// `v_i` (in body axes; `r` the body-frame position of a mass element) has
    /// kinetic energy `½∫|ω_i × r + v_i|² dm = ½ tr(A_i J_i A_iᵀ)` with
    /// `A_i = [[ω_i]ₓ, v_i]` (3×4), which is monotone in `J_i`. If
    /// `J_i ⪰ μ D` with `μ ≥ 0`, then `tr(A_i J_i A_iᵀ) ≥ μ tr(A_i D A_iᵀ) =
    /// μ(2ℓ²‖ω_i‖² + ‖v_i‖²) ≥ 2μℓ²‖ω_i‖²`. In an all-revolute chain
    /// `ω_i = s_i = Σ_{j≤i} z_j θ̇_j` (world axes; norms do not depend on the
    /// axes) with unit joint axes `z_j`, so
    /// `|θ̇_i| = ‖s_i − s_{i−1}‖ ≤ ‖s_i‖ + ‖s_{i−1}‖`: the vector `|θ̇|` is
    /// below `(I + S)` times the vector of `‖s_i‖` entrywise (`S` the
    /// down-shift), hence `‖θ̇‖² ≤ ‖I + S‖² Σ_i ‖s_i‖²` with
    /// `‖I + S‖ = 2 cos(π / (2n + 1))` (the largest eigenvalue of the
    /// tridiagonal `(I + S)(I + S)ᵀ`). Summing over bodies,
    /// `½ θ̇ᵀ M θ̇ ≥ μ ℓ² Σ_i ‖s_i‖² ≥ μ ℓ² ‖θ̇‖² / (4 cos²(π / (2n + 1)))`, so
    /// `M(θ;φ) ⪰ μ ℓ² / (2 cos²(π / (2n + 1))) · I` for every `θ`.
    ///
    /// # Errors
    /// [`ModelError::RevoluteOnly`] for a chain with a prismatic joint (its
    /// `ω_i` does not determine `θ̇`), [`ModelError::NonPhysical`] for a
    /// length scale that is not finite and `> 0`.
    pub fn inertia_certificate(&self, length_scale: f64) -> Result<InertiaCertificate, ModelError> {
        if let Some(j) = self
            .chain()
            .joints()
            .iter()
            .position(|joint| joint.kind == JointKind::Prismatic)
        {
            return Err(ModelError::RevoluteOnly {
                operation: "chain inertia certificate",
                joint: j + 1,
            });
        }
        if !(length_scale.is_finite() && length_scale > 0.0) {
            return Err(ModelError::NonPhysical {
                link: 0,
                what: "certificate length scale",
                value: length_scale,
                why: "must be finite and > 0",
            });
        }
        let (n, p) = (self.dof(), self.num_parameters());
        // D^{-1/2} = diag(1/ℓ, 1/ℓ, 1/ℓ, 1).
        let d = [
            1.0 / length_scale,
            1.0 / length_scale,
            1.0 / length_scale,
            1.0,
        ];
        let coefficient = |c: usize| {
            let mut unit = [0.0; BODY_PARAMETERS];
            unit[c] = 1.0;
            let j = RigidBody::pseudo_inertia(&unit);
            Mat::from_fn(4, 4, |r, s| d[r] * j[(r, s)] * d[s])
        };
        let blocks = (0..n)
            .map(|body| {
                (0..p)
                    .map(|k| match k.checked_sub(BODY_PARAMETERS * body) {
                        Some(c) if c < BODY_PARAMETERS => coefficient(c),
                        _ => Mat::zeros(4, 4),
                    })
                    .collect()
            })
            .collect();
        let c = (std::f64::consts::PI / (2 * n + 1) as f64).cos();
        Ok(InertiaCertificate {
            blocks,
            scale: length_scale * length_scale / (2.0 * c * c),
        })
    }
}
