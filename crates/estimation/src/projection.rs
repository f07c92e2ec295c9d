//! The admissible set of Remark 4 (ERRATA E3, E6); documented on [`AdmissibleSet`].

use crate::EstimationError;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{Col, ColMut, ColRef, Mat};
use selfmotion_linalg::check::check_col;
use selfmotion_linalg::{LinalgError, cholesky, dense};
use selfmotion_model::InertiaCertificate;

/// Relative tolerance of the symmetry check on the certificate's matrices.
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// One block `B_k(φ) = Σᵢ φᵢ A_{k,i}` with its evaluation buffers.
#[derive(Debug, Clone)]
struct Block {
    /// The nonzero entries of the coefficient matrices, `(i, r, c, (A_{k,i})_rc)`,
    /// both triangles: a block depends on few parameters (one body's ten for a
    /// spatial chain) and each `A_{k,i}` has few nonzeros (a planar arm's have
    /// one or two), so assembling `B_k` and its gradient costs what the
    /// nonzeros cost.
    entries: Vec<Entry>,
    /// `B_k(φ)`, then its inverse.
    value: Mat<f64>,
    /// The Cholesky factor of `B_k(φ)`, then `B_k(φ)⁻²`.
    work: Mat<f64>,
}

/// One nonzero entry `(A_{k,i})_{row,col} = value` of a block's coefficients.
#[derive(Debug, Clone, Copy)]
struct Entry {
    parameter: usize,
    row: usize,
    col: usize,
    value: f64,
}

/// The admissible set `S = {φ : B_k(φ) ≻ 0 ∀k, (Σ_k tr B_k(φ)⁻¹)⁻¹ ≥ μ}` of an
/// inertia certificate, with margin `μ` and boundary layer `ε`, and the
/// constraint `h(φ) = (Σ_k tr B_k(φ)⁻¹)⁻¹ − μ ≤ min_k λ_min(B_k(φ)) − μ` with
/// its gradient.
///
/// # The set and the smooth projection of the update (Remark 4; ERRATA E3, E6)
///
/// Without a projection `M̂ = M(θ; φ̂)` loses definiteness within about 0.35 s
/// on the paper's arm (ERRATA E6), and eq. (33) has no `M̂⁻¹`. The set is built
/// from the model's [`InertiaCertificate`]: blocks `B_k(φ) = Σᵢ φᵢ A_{k,i}`
/// with `M(θ;φ) ⪰ scale · min_k λ_min(B_k(φ)) · I` for every `θ`. With a margin
/// `μ > 0` and `H(φ) = (Σ_k tr B_k(φ)⁻¹)⁻¹` (the harmonic mean of all the
/// blocks' eigenvalues, divided by their number),
///
/// ```text
/// S    = {φ : every B_k(φ) ≻ 0 and H(φ) ≥ μ}                 (convex)
/// h(φ) = H(φ) − μ                                            (S = {h ≥ 0})
/// ∇h   = (Σ_k tr(B_k⁻¹ A_{k,i} B_k⁻¹))_i / (Σ_k tr B_k⁻¹)²
/// ```
///
/// **Why this `h` and not `min_k λ_min(B_k) − μ`.** Every eigenvalue `λ` of
/// every block satisfies `1/λ ≤ Σ tr B_k⁻¹`, so `H ≤ min_k λ_min(B_k)`
/// (and `H ≥ min_k λ_min(B_k) / Σ_k dim B_k`): on `S`, `M(θ;φ̂) ⪰ scale · μ · I`
/// for every `θ`, the same guarantee. `X ↦ (tr X⁻¹)⁻¹` is concave on positive
/// definite matrices, so `h` is concave and `S` convex, as Ioannou and Sun's
/// projection needs. Unlike `λ_min`, `H` is analytic on the positive definite
/// cone: its gradient does not jump where two small eigenvalues cross. With
/// `λ_min` the projection protected one eigenvalue at a time; when the two
/// smallest eigenvalues of the paper arm's `K₀` met on the boundary (as they do
/// when φ̂ is driven towards a scaled-down φ) the gradient switched between
/// their eigenvectors at every step, `φ̂` slipped out of `S` (`h ≈ −1.6e-4`) and
/// DOPRI5 stalled with steps of 3e-11 s. The price is a smaller set: for the
/// paper's arm `H(φ) = 0.00568` against `λ_min(K₀(φ)) = 0.00611`. `H` is
/// positively homogeneous of degree 1, so `∇Hᵀφ = H(φ) = h + μ > 0` on `S`
/// and `∇h ≠ 0` there.
///
/// **The projection** (least squares with projection in the manner of Ioannou
/// and Sun, the paper's ref. 17), made Lipschitz with a boundary layer of width
/// `ε > 0` so that adaptive integrators see no discontinuity. With the raw
/// update `d = Γ Wᵀ z` and `c = clamp(1 − h/ε, 0, 1)`:
///
/// ```text
/// φ̂̇ = d − c · Γ∇h min(∇hᵀd, 0) / (∇hᵀΓ∇h)     (the outward part of d, scaled by c)
/// Ṙ  = (1 − c) · WᵀW                           (eq. 47 for c = 0)
/// ```
///
/// Both are continuous in the state: the correction vanishes as `∇hᵀd → 0⁻`
/// and as `h → ε`, and `Ṙ`'s factor depends on `h` only (scaling it only when
/// `d` points outward, as the unsmoothed projection does, makes `Ṙ` jump where
/// `∇hᵀd` changes sign, which stalled DOPRI5 on the boundary). Along the
/// correction `ḣ = (1 − c) ∇hᵀd` for outward `d`, which is zero at `h = 0`: the
/// outward part is removed entirely there and `S` is invariant. The
/// information matrix stops growing in proportion to `c` (`Γ` stops shrinking
/// in the boundary layer).
///
/// **What survives of the Lyapunov argument (C2).** With `φ̃ = φ − φ̂` and
/// `z = W φ̃` (34), `V̇₁ = −½|z|² − ½c|z|² − φ̃ᵀR(φ̂̇ − d)`, and
/// `φ̃ᵀR(φ̂̇ − d) = −c (∇hᵀφ̃)(∇hᵀd)/(∇hᵀΓ∇h)`. By concavity
/// `∇hᵀφ̃ ≥ h(φ) − h(φ̂)`, which is positive when `c > 0` (so `h(φ̂) < ε`) if the
/// **true `φ` lies in `{h ≥ ε}`**. That is the requirement on the set: the true
/// parameters must satisfy `H(φ) ≥ μ + ε`; then `V̇₁ ≤ −½|z|²`
/// still holds and (C3) becomes an inequality while the projection acts. For the
/// paper's arm `H(φ) ≈ 0.00568` and `H(½φ) ≈ 0.00284`, so `μ = ε = 0.001`
/// admits both the true and the halved estimate.
///
/// Every buffer is allocated by [`AdmissibleSet::new`]; evaluations allocate
/// nothing. A clone has its own buffers (a sampled-data controller keeps one
/// to cut its discrete steps back to the set).
#[derive(Debug, Clone)]
pub struct AdmissibleSet {
    blocks: Vec<Block>,
    scale: f64,
    margin: f64,
    boundary_layer: f64,
    gradient: Col<f64>,
}

impl AdmissibleSet {
    /// The set of `certificate` with margin `μ = margin > 0` and boundary layer
    /// `ε = boundary_layer > 0` (both in the units of `B_k`, for the planar arms
    /// kg·m²). For the paper's arm `μ = ε = 0.001` are sensible.
    ///
    /// # Errors
    /// [`EstimationError::InvalidSetting`] for `μ` or `ε` not finite and `> 0`;
    /// [`EstimationError::InvalidCertificate`] for a certificate with no block,
    /// no parameter, blocks of different parameter counts, non-square,
    /// non-symmetric or non-finite matrices, or a scale not finite and `> 0`.
    pub fn new(
        certificate: InertiaCertificate,
        margin: f64,
        boundary_layer: f64,
    ) -> Result<Self, EstimationError> {
        positive("margin", margin)?;
        positive("boundary_layer", boundary_layer)?;
        let InertiaCertificate { blocks, scale } = certificate;
        let invalid = |block, why| Err(EstimationError::InvalidCertificate { block, why });
        if !(scale.is_finite() && scale > 0.0) {
            return invalid(0, "scale must be finite and > 0");
        }
        let Some(first) = blocks.first() else {
            return invalid(0, "no block");
        };
        let p = first.len();
        if p == 0 {
            return invalid(0, "no parameter");
        }
        let mut checked = Vec::with_capacity(blocks.len());
        for (k, coefficients) in blocks.into_iter().enumerate() {
            if coefficients.len() != p {
                return invalid(k, "parameter count differs from block 0");
            }
            let dim = coefficients[0].nrows();
            for a in &coefficients {
                if a.nrows() != dim || a.ncols() != dim || dim == 0 {
                    return invalid(
                        k,
                        "coefficient matrices must be square, non-empty, one size",
                    );
                }
                let mut largest = 0.0_f64;
                for j in 0..dim {
                    for i in 0..dim {
                        if !a[(i, j)].is_finite() {
                            return invalid(k, "non-finite coefficient");
                        }
                        largest = largest.max(a[(i, j)].abs());
                    }
                }
                for j in 0..dim {
                    for i in j + 1..dim {
                        if (a[(i, j)] - a[(j, i)]).abs() > SYMMETRY_TOLERANCE * largest {
                            return invalid(k, "non-symmetric coefficient");
                        }
                    }
                }
            }
            let mut entries = Vec::new();
            for (parameter, a) in coefficients.iter().enumerate() {
                for col in 0..dim {
                    for row in 0..dim {
                        let value = a[(row, col)];
                        if value != 0.0 {
                            entries.push(Entry {
                                parameter,
                                row,
                                col,
                                value,
                            });
                        }
                    }
                }
            }
            checked.push(Block {
                entries,
                value: Mat::zeros(dim, dim),
                work: Mat::zeros(dim, dim),
            });
        }
        Ok(Self {
            blocks: checked,
            scale,
            margin,
            boundary_layer,
            gradient: Col::zeros(p),
        })
    }

    /// Number of parameters `p` the set is defined on.
    pub fn num_parameters(&self) -> usize {
        self.gradient.nrows()
    }

    /// The margin `μ > 0`: `S = {(Σ_k tr B_k(φ)⁻¹)⁻¹ ≥ μ}`.
    pub fn margin(&self) -> f64 {
        self.margin
    }

    /// The boundary-layer width `ε > 0` of the smooth projection.
    pub fn boundary_layer(&self) -> f64 {
        self.boundary_layer
    }

    /// The certificate's scale: `M(θ;φ) ⪰ scale · min_k λ_min(B_k(φ)) · I`.
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The guaranteed lower bound on `M(θ; φ̂)` over `S`, for every `θ`: `scale · μ`.
    pub fn inertia_bound(&self) -> f64 {
        self.scale * self.margin
    }

    /// Constraint value `h(φ) = (Σ_k tr B_k(φ)⁻¹)⁻¹ − μ` (φ: p), which is at
    /// most `min_k λ_min(B_k(φ)) − μ`; also stores
    /// `∇h = (Σ_k tr(B_k⁻¹ A_{k,i} B_k⁻¹))_i / (Σ_k tr B_k⁻¹)²`, read with
    /// [`AdmissibleSet::gradient`].
    ///
    /// # Errors
    /// [`EstimationError::Model`] for a wrong size or non-finite `φ`;
    /// [`EstimationError::BlockNotPositiveDefinite`] where `h` is undefined
    /// (`φ` far outside `S`).
    pub fn evaluate(&mut self, phi: ColRef<'_, f64>) -> Result<f64, EstimationError> {
        check_col("phi", phi, self.num_parameters())?;
        let mut trace = 0.0;
        for (k, block) in self.blocks.iter_mut().enumerate() {
            block.value.fill(0.0);
            for e in &block.entries {
                block.value[(e.row, e.col)] += phi[e.parameter] * e.value;
            }
            cholesky::invert_in_place(block.value.as_mut(), block.work.as_mut()).map_err(|e| {
                match e {
                    LinalgError::NotPositiveDefinite { pivot, .. } => {
                        EstimationError::BlockNotPositiveDefinite { block: k, pivot }
                    }
                    e => e.into(),
                }
            })?;
            // B⁻² = B⁻ᵀB⁻¹, exactly symmetric.
            dense::gram(block.work.as_mut(), 1.0, block.value.as_ref())?;
            trace += (0..block.value.nrows())
                .map(|i| block.value[(i, i)])
                .sum::<f64>();
        }
        self.gradient.fill(0.0);
        let weight = 1.0 / (trace * trace);
        for block in &self.blocks {
            // tr(B⁻¹ A B⁻¹) = ⟨A, B⁻²⟩ for symmetric A.
            for e in &block.entries {
                self.gradient[e.parameter] += weight * e.value * block.work[(e.row, e.col)];
            }
        }
        Ok(1.0 / trace - self.margin)
    }

    /// `∇h` (p) at the `φ` of the last [`AdmissibleSet::evaluate`].
    pub fn gradient(&self) -> ColRef<'_, f64> {
        self.gradient.as_ref()
    }

    /// Boundary-layer weight `c = clamp(1 − h/ε, 0, 1)`: `0` for `h ≥ ε`, `1` for `h ≤ 0`.
    pub fn boundary_weight(&self, h: f64) -> f64 {
        (1.0 - h / self.boundary_layer).clamp(0.0, 1.0)
    }

    /// Smooth projection of the raw update `d` (p) at constraint value `h`, with
    /// the gradient of the last [`AdmissibleSet::evaluate`] ([module docs](self)):
    /// `d ← d − c · Γ∇h (∇hᵀd)/(∇hᵀΓ∇h)` when `c > 0` and `∇hᵀd < 0`.
    /// `apply_gain` must overwrite its argument `x` with `Γ x`; `gamma_gradient`
    /// (p) is scratch for `Γ∇h`. Returns the boundary-layer weight `c`, by
    /// which the information matrix's growth is scaled (`Ṙ = (1 − c)WᵀW`)
    /// throughout the layer, whether or not `d` pointed outward: scaling it only
    /// for outward updates would make `Ṙ` jump where `∇hᵀd` changes sign, a
    /// discontinuity that stalls adaptive integrators on the boundary. Freezing
    /// `R` also for inward updates only strengthens `V̇1 ≤ −½zᵀz`.
    ///
    /// # Errors
    /// [`EstimationError::OutsideAdmissibleSet`] if `∇hᵀΓ∇h` is not positive
    /// (impossible for `h > −μ`, so `φ̂` is far outside `S`).
    pub(crate) fn project(
        &self,
        h: f64,
        mut d: ColMut<'_, f64>,
        mut gamma_gradient: ColMut<'_, f64>,
        apply_gain: impl FnOnce(ColMut<'_, f64>) -> Result<(), EstimationError>,
    ) -> Result<f64, EstimationError> {
        let c = self.boundary_weight(h);
        let grad = self.gradient.as_ref();
        let outward = dot(grad, d.rb());
        if c == 0.0 {
            return Ok(0.0);
        }
        if outward >= 0.0 {
            return Ok(c);
        }
        gamma_gradient.copy_from(grad);
        apply_gain(gamma_gradient.rb_mut())?;
        let curvature = dot(grad, gamma_gradient.rb());
        if curvature.is_nan() || curvature <= 0.0 {
            return Err(EstimationError::OutsideAdmissibleSet { h });
        }
        let step = c * outward / curvature;
        for i in 0..d.nrows() {
            d[i] -= step * gamma_gradient[i];
        }
        Ok(c)
    }
}

/// Checks that a setting is finite and `> 0`.
pub(crate) fn positive(what: &'static str, value: f64) -> Result<(), EstimationError> {
    if value.is_finite() && value > 0.0 {
        Ok(())
    } else {
        Err(EstimationError::InvalidSetting {
            what,
            value,
            why: "must be finite and > 0",
        })
    }
}

/// `aᵀ b` by a plain loop (p is small; faer's fixed per-call cost would dominate).
fn dot(a: ColRef<'_, f64>, b: ColRef<'_, f64>) -> f64 {
    (0..a.nrows()).map(|i| a[i] * b[i]).sum()
}
