//! Certificates that the inertia matrix is positive definite for every θ.

use faer::Mat;

/// An affine matrix inequality that bounds `M(θ;φ)` below for every
/// configuration: if every block `B_k(φ) = Σᵢ φᵢ A_{k,i}` satisfies
/// `B_k(φ) ⪰ μ I`, then `M(θ;φ) ⪰ scale · μ · I` for all `θ`.
///
/// The blocks are linear in `φ`, so `{φ : λ_min(B_k(φ)) ≥ μ ∀k}` is convex
/// (an intersection of linear matrix inequalities); the estimation layer
/// projects its estimates onto such a set (the paper's Remark 4).
#[derive(Debug, Clone)]
pub struct InertiaCertificate {
    /// `blocks[k][i]` is `A_{k,i}`, the (symmetric, square) coefficient of `φᵢ`
    /// in block `k`; every block has one matrix per parameter (`p` of them),
    /// zero where the parameter does not enter.
    pub blocks: Vec<Vec<Mat<f64>>>,
    /// The factor `scale > 0` in `M(θ;φ) ⪰ scale · min_k λ_min(B_k(φ)) · I`.
    pub scale: f64,
}

impl InertiaCertificate {
    /// A one-block certificate `B(φ) = K₀(φ)` (n×n, linear in `φ ∈ Rᵖ`) from a
    /// function that writes `K₀(φ)` into a zeroed matrix; the coefficient of
    /// `φᵢ` is `K₀(eᵢ)`.
    pub(crate) fn single_block(
        n: usize,
        p: usize,
        scale: f64,
        mut k0: impl FnMut(&[f64], faer::MatMut<'_, f64>),
    ) -> Self {
        let mut unit = vec![0.0; p];
        let block = (0..p)
            .map(|i| {
                unit[i] = 1.0;
                let mut a = Mat::<f64>::zeros(n, n);
                k0(&unit, a.as_mut());
                unit[i] = 0.0;
                a
            })
            .collect();
        Self {
            blocks: vec![block],
            scale,
        }
    }
}
