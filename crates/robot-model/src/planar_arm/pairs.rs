//! The pair terms `X_jk = D_jk A_jk`, `X_kj = D_jk B_jk` (`D_jk = l_j b_k`,
//! j < k) shared by `K`, `K̇` and the Coriolis matrix of a planar arm, and
//! their regressors.

use super::PlanarArm;
use faer::MatMut;

impl PlanarArm {
    /// Writes the off-diagonal entries `X_jk = D_jk A_jk`, `X_kj = D_jk B_jk`
    /// (j < k, `D_jk = l_j b_k`) of a matrix for parameters `φ`; leaves the diagonal.
    pub(super) fn fill_pairs(
        &self,
        phi: &(impl std::ops::Index<usize, Output = f64> + ?Sized),
        coefficients: impl Fn(usize, usize) -> (f64, f64),
        mut x: MatMut<'_, f64>,
    ) {
        for k in 1..self.links.len() {
            let b = self.b(phi, k);
            for j in 0..k {
                let (a_jk, b_jk) = coefficients(j, k);
                let d = self.lengths[j] * b;
                x[(j, k)] = d * a_jk;
                x[(k, j)] = d * b_jk;
            }
        }
    }

    /// Adds `∂(X u)/∂b_k` to column `b_k` of `out` for each `k ≥ 1`, where `X`
    /// is the pair matrix of [`Self::fill_pairs`]: row j < k gets
    /// `l_j A_jk u_k`, row k gets `Σ_{j<k} l_j B_jk u_j`.
    pub(super) fn add_pair_regressor(
        &self,
        coefficients: impl Fn(usize, usize) -> (f64, f64),
        u: &[f64],
        mut out: MatMut<'_, f64>,
    ) {
        for k in 1..self.links.len() {
            let Some(col) = self.b_index(k) else { continue };
            let mut row_k = 0.0;
            for j in 0..k {
                let (a_jk, b_jk) = coefficients(j, k);
                let l = self.lengths[j];
                out[(j, col)] += l * a_jk * u[k];
                row_k += l * b_jk * u[j];
            }
            out[(k, col)] += row_k;
        }
    }
}

/// `(cos(q_k − q_j), same)`: the pair coefficients of `K`.
pub(super) fn inertia_pairs<'a>(
    c: &'a [f64],
    s: &'a [f64],
) -> impl Fn(usize, usize) -> (f64, f64) + 'a {
    move |j, k| {
        let cjk = c[k] * c[j] + s[k] * s[j];
        (cjk, cjk)
    }
}

/// `(−sin(q_k − q_j)(ω_k − ω_j), same)`: the pair coefficients of `K̇`.
pub(super) fn inertia_rate_pairs<'a>(
    c: &'a [f64],
    s: &'a [f64],
    w: &'a [f64],
) -> impl Fn(usize, usize) -> (f64, f64) + 'a {
    move |j, k| {
        let r = -(s[k] * c[j] - c[k] * s[j]) * (w[k] - w[j]);
        (r, r)
    }
}

/// `(−sin(q_k − q_j), +sin(q_k − q_j))`: the pair coefficients of the matrix
/// `E` with `c = E ω²` (centripetal and Coriolis forces in `q`).
pub(super) fn coriolis_pairs<'a>(
    c: &'a [f64],
    s: &'a [f64],
) -> impl Fn(usize, usize) -> (f64, f64) + 'a {
    move |j, k| {
        let sjk = s[k] * c[j] - c[k] * s[j];
        (-sjk, sjk)
    }
}
