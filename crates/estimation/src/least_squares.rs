//! The least-squares update (46)–(48) and the gradient law; documented on [`Update`].

use crate::EstimationError;
use crate::spd_factor::SpdFactor;
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::reborrow::ReborrowMut;
use faer::{Accum, ColMut, ColRef, MatMut, MatRef, Par};
use selfmotion_linalg::check::check_shape;
use selfmotion_linalg::dense;

/// The parameter update law.
///
/// Least-squares update with its information matrix, eqs. (46)–(48), and the
/// constant-gain gradient law of the earlier works.
///
/// Eq. (46) is `φ̂̇ = Γ Y_fᵀ M̂⁻ᵀ z = Γ Wᵀ z` with `W = M̂⁻¹ Y_f`; eq. (47) is
/// `d/dt Γ⁻¹ = Wᵀ W`, equivalently (48) `Γ̇ = −Γ Wᵀ W Γ`.
///
/// **Choice of state: the information matrix `R = Γ⁻¹`, integrated with (47).**
/// `Ṙ = WᵀW` is positive semidefinite and linear in nothing but the data, so `R`
/// only grows from the SPD `R(t0) = Γ(t0)⁻¹` and stays SPD under any integrator
/// step with positive weights; it is stored symmetric (and `Ṙ` is computed
/// exactly symmetric, so it stays so). Γ-products `Γ x = R⁻¹ x` go through a
/// Cholesky factor of `R`. Integrating (48) instead is stiff where `M̂⁻¹` is
/// large (its rate is quadratic in `Γ`, with the `M̂⁻²` weight of `WᵀW`, and
/// its explicit steps can leave the SPD cone), while (47) is the same
/// equation with a right-hand side independent of the state. Both describe the
/// same `Γ(t)` in exact arithmetic.
///
/// **The factor of `R` is recomputed every evaluation** (about p³/6 flops: at
/// p = 77, faer's LLT takes about 10 µs of the Panda's 28 µs evaluation,
/// `benches/panda.rs`). It cannot be kept between evaluations: each
/// right-hand-side evaluation sees whatever `R` the integrator's stage holds,
/// not an update of the last one. Integrating the factor `L` itself instead of
/// `R` would avoid it, but `L̇` is not linear in the data and explicit steps no
/// longer keep `R = LLᵀ` exactly the integral of `WᵀW ⪰ 0` (nor `L`
/// nonsingular), which is what makes `R` stay SPD here; so `R` stays the state.
///
/// **What the choice costs at large p.** Integrating `Γ` with (48) would need
/// no factorization: `X = ΓWᵀ` and `Γ̇ = −XXᵀ` are two products. Measured here
/// on 77×77 with faer, best of 15: 5.6 µs for `ΓWᵀ`, the lower triangle of
/// `XXᵀ` and one `Γ`-product, against 18.2 µs for the LLT of `R`, the lower
/// triangle of `WᵀW` and two solves. That form loses the property above (an
/// explicit step can leave the SPD cone, and a `Γ` that did could not be
/// detected without the factorization it saves).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Update {
    /// Least squares, eqs. (46)–(47): `φ̂̇ = Γ Wᵀ z`, `Ṙ = Wᵀ W` (`R = Γ⁻¹`).
    #[default]
    LeastSquares,
    /// Gradient law with the constant gain `Γ = Γ(t0)` (the paper's refs. 5, 9, 13):
    /// `φ̂̇ = Γ Wᵀ z`, `Ṙ = 0`.
    Gradient,
}

/// Relative tolerance of the symmetry check on `Γ(t0)`.
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// The Cholesky factor of the information matrix `R = Γ⁻¹` (p×p), and the
/// `R` it was made from.
///
/// **The factor is reused while `R` keeps its bits.** `Ṙ = 0` under the
/// gradient law, and under least squares wherever the projection freezes `R`
/// (φ̂ on the admissible set's boundary: most evaluations of the Panda
/// demo); every integrator stage then hands back the same `R`, bit for bit,
/// and its factorization (about 10 µs at p = 77) would be repeated for
/// nothing. So an evaluation that ends with `Ṙ = 0` keeps a copy of its `R`
/// ([`Gain::keep_for_reuse`]), and the next one compares its `R` with it
/// (a changed `R` usually differs in its first entries, so the comparison
/// ends at once). Evaluations with `Ṙ ≠ 0` neither copy nor compare: keeping
/// the copy at every evaluation cost the Panda's step 6 %.
#[derive(Debug)]
pub(crate) struct Gain {
    factor: SpdFactor,
    /// `R` (p×p, column-major) whose factor is held, valid if `reusable`.
    factored: Vec<f64>,
    reusable: bool,
}

impl Gain {
    /// Buffers for `p` parameters.
    pub(crate) fn new(p: usize) -> Self {
        Self {
            factor: SpdFactor::new(p),
            factored: vec![0.0; p * p],
            reusable: false,
        }
    }

    /// Information matrix at `t0`: checks that `Γ(t0)` (p×p) is symmetric and
    /// positive definite and writes `R(t0) = Γ(t0)⁻¹` (symmetric) into `r0`.
    ///
    /// # Errors
    /// [`EstimationError::GainNotSymmetric`], [`EstimationError::GainNotPositiveDefinite`].
    pub(crate) fn initial_information(
        &mut self,
        gamma0: MatRef<'_, f64>,
        mut r0: MatMut<'_, f64>,
    ) -> Result<(), EstimationError> {
        let p = gamma0.nrows();
        let mut largest = 0.0_f64;
        for j in 0..p {
            for i in 0..p {
                largest = largest.max(gamma0[(i, j)].abs());
            }
        }
        for j in 0..p {
            for i in j + 1..p {
                let (value, mirror) = (gamma0[(i, j)], gamma0[(j, i)]);
                if (value - mirror).abs() > SYMMETRY_TOLERANCE * largest {
                    return Err(EstimationError::GainNotSymmetric {
                        row: i,
                        col: j,
                        value,
                        mirror,
                    });
                }
            }
        }
        self.reusable = false;
        self.factor.factor(gamma0, "Gamma(t0)").map_err(|e| {
            EstimationError::GainNotPositiveDefinite {
                lambda_min: e.lambda_min,
            }
        })?;
        for j in 0..p {
            for i in 0..p {
                r0[(i, j)] = if i == j { 1.0 } else { 0.0 };
            }
        }
        self.factor.solve_in_place(r0.rb_mut())?;
        for j in 0..p {
            for i in j + 1..p {
                let mean = 0.5 * (r0[(i, j)] + r0[(j, i)]);
                r0[(i, j)] = mean;
                r0[(j, i)] = mean;
            }
        }
        Ok(())
    }

    /// Factors the information matrix `R` (p×p, lower triangle read).
    ///
    /// # Errors
    /// [`EstimationError::InformationNotPositiveDefinite`].
    pub(crate) fn factor_information(&mut self, r: MatRef<'_, f64>) -> Result<(), EstimationError> {
        let p = self.factor.lower().nrows();
        check_shape("information matrix", r.nrows(), r.ncols(), p, p)?;
        if self.reusable && same_bits(r, &self.factored) {
            return Ok(());
        }
        self.reusable = false;
        self.factor.factor(r, "information matrix").map_err(|e| {
            EstimationError::InformationNotPositiveDefinite {
                lambda_min: e.lambda_min,
            }
        })
    }

    /// Keeps a copy of `r`, which must be the `R` of the last successful
    /// [`Gain::factor_information`], so that the next call with the same bits
    /// reuses the factor (a no-op if that call already did).
    pub(crate) fn keep_for_reuse(&mut self, r: MatRef<'_, f64>) {
        if self.reusable {
            return;
        }
        let p = self.factor.lower().nrows();
        for (j, column) in self.factored.chunks_exact_mut(p.max(1)).enumerate() {
            match r.col(j).try_as_col_major() {
                Some(contiguous) => column.copy_from_slice(contiguous.as_slice()),
                None => column
                    .iter_mut()
                    .zip(r.col(j).iter())
                    .for_each(|(slot, &value)| *slot = value),
            }
        }
        self.reusable = true;
    }

    /// Overwrites `x` (p) with `Γ x = R⁻¹ x`, using the last factor of `R`.
    ///
    /// # Errors
    /// `x` without p rows.
    pub(crate) fn apply_gain(&mut self, x: ColMut<'_, f64>) -> Result<(), EstimationError> {
        Ok(self.factor.solve_in_place(x.as_mat_mut())?)
    }
}

/// Whether `a` (p×p) holds the bits of the column-major `stored`, column by
/// column, stopping at the first difference.
fn same_bits(a: MatRef<'_, f64>, stored: &[f64]) -> bool {
    stored
        .chunks_exact(a.nrows().max(1))
        .enumerate()
        .all(|(j, column)| {
            let same = |(x, y): (&f64, &f64)| x.to_bits() == y.to_bits();
            match a.col(j).try_as_col_major() {
                Some(contiguous) => contiguous.as_slice().iter().zip(column).all(same),
                None => a.col(j).iter().zip(column).all(same),
            }
        })
}

/// Raw update, eq. (46) before projection: writes `Wᵀ z` (p) into `d`; follow
/// with [`Gain::apply_gain`] for `d = Γ Wᵀ z`.
///
/// # Errors
/// Sizes that do not match.
pub(crate) fn regressor_times_error(
    w: MatRef<'_, f64>,
    z: ColRef<'_, f64>,
    d: ColMut<'_, f64>,
) -> Result<(), EstimationError> {
    Ok(dense::gemv(d, 0.0, w.transpose(), z, 1.0)?)
}

/// Information rate, eq. (47), scaled by `weight ∈ [0, 1]` (the projection's
/// share, `1` when it does not act): `Ṙ = weight · Wᵀ W` for least squares, `0`
/// for the gradient law, exactly symmetric. Up to [`GRAM_DIM`] parameters by
/// [`dense::gram`]'s column dot products (the paper arm's 3×9 `W`: 0.7k
/// against 2.6k instructions for faer's product and the mirroring); above,
/// by faer's product, full up to [`FULL_PRODUCT_DIM`] and lower-triangular
/// beyond (at p = 77 entry-by-entry dot products of length n took a fifth of
/// a controller step; p²n/2 flops, 61k instructions against 70k for the full
/// product), mirrored. With
/// `weight = 0` (φ̂ on the admissible set's boundary, `h ≤ 0`) `Ṙ = 0` is
/// written without the product: in the Panda demo that is most
/// right-hand-side evaluations, 2.2 µs each.
///
/// # Errors
/// `r_dot` not p×p.
pub(crate) fn information_rate(
    update: Update,
    w: MatRef<'_, f64>,
    weight: f64,
    mut r_dot: MatMut<'_, f64>,
) -> Result<(), EstimationError> {
    if information_is_frozen(update, weight) {
        r_dot.fill(0.0);
        return Ok(());
    }
    let p = w.ncols();
    if p <= GRAM_DIM {
        return Ok(dense::gram(r_dot, weight, w)?);
    }
    check_shape("information rate", r_dot.nrows(), r_dot.ncols(), p, p)?;
    if p <= FULL_PRODUCT_DIM {
        matmul(
            r_dot.rb_mut(),
            Accum::Replace,
            w.transpose(),
            w,
            weight,
            Par::Seq,
        );
    } else {
        triangular::matmul(
            r_dot.rb_mut(),
            BlockStructure::TriangularLower,
            Accum::Replace,
            w.transpose(),
            BlockStructure::Rectangular,
            w,
            BlockStructure::Rectangular,
            weight,
            Par::Seq,
        );
    }
    // Mirror the lower triangle: row j right of the diagonal (in the columns
    // after j) from column j below it.
    for j in 0..p {
        let (left, mut right) = r_dot.rb_mut().split_at_col_mut(j + 1);
        let below = left.as_ref().col(j).subrows(j + 1, p - j - 1);
        for (upper, &lower) in right.rb_mut().row_mut(j).iter_mut().zip(below.iter()) {
            *upper = lower;
        }
    }
    Ok(())
}

/// Whether [`information_rate`] is `Ṙ = 0` for this law and projection
/// weight: the gradient law, or least squares with φ̂ on the admissible
/// set's boundary (`weight = 0`).
pub(crate) fn information_is_frozen(update: Update, weight: f64) -> bool {
    update == Update::Gradient || weight == 0.0
}

/// Largest `p` for which [`information_rate`] uses [`dense::gram`] (measured
/// crossover with faer's product: p = 12 to 16 for n = 2 to 7, an earlier
/// measurement). `benches/dense.rs`, which times the 3×p case only, put the
/// crossover at about p = 24 for n = 3 (2026-12-17: 408 against 504 ns at
/// p = 20, 581 against 592 ns at 24); the bound is the one that holds for
/// every n up to 7, so it stays at 12.
const GRAM_DIM: usize = 12;

/// Largest `p` for which [`information_rate`] forms the full `WᵀW` by faer's
/// product; above, only its lower triangle (half the flops). faer's
/// triangular product is the slower one at p = 21 (the 7-link step: 10.3
/// against 7.5 µs).
const FULL_PRODUCT_DIM: usize = 24;
