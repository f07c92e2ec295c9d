//! The least-squares update (46)–(48) in its three forms and the gradient
//! law; documented on [`Update`]. The gain's state and its products live in
//! `gain.rs`.

use crate::EstimationError;
use faer::linalg::matmul::matmul;
use faer::linalg::matmul::triangular::{self, BlockStructure};
use faer::reborrow::ReborrowMut;
use faer::{Accum, ColMut, ColRef, MatMut, MatRef, Par};
use selfmotion_linalg::check::check_shape;
use selfmotion_linalg::dense;

/// The parameter update law, and for least squares the form in which its
/// gain is integrated.
///
/// Eq. (46) is `φ̂̇ = Γ Y_fᵀ M̂⁻ᵀ z = Γ Wᵀ z` with `W = M̂⁻¹ Y_f`; eq. (47) is
/// `d/dt Γ⁻¹ = Wᵀ W`, equivalently (48) `Γ̇ = −Γ Wᵀ W Γ`. The three
/// least-squares variants integrate the same `Γ(t)` (equal in exact
/// arithmetic; the paper's runs agree across them to the integrator's
/// tolerance, `tests/gain_forms.rs`), each with another matrix in the state
/// ([`StateLayout::gain`](crate::StateLayout::gain), [`GainForm`]):
///
/// | variant | state | rate | cost per evaluation | definiteness |
/// |---|---|---|---|---|
/// | [`Update::LeastSquares`] | `R = Γ⁻¹` | (47) `Ṙ = WᵀW` | Cholesky of `R` (p³/6) + `WᵀW` (p²n/2) + solves | guaranteed: `R` only grows by `WᵀW ⪰ 0`; checked by the factorization every evaluation |
/// | [`Update::LeastSquaresCovariance`] | `Γ` | (48) `Γ̇ = −XᵀX`, `X = WΓ` | `WΓ` (p²n) + `XᵀX` (p²n/2) + products | not by construction: an explicit step can leave the cone; checked (positive diagonal every evaluation, a Cholesky every [`COVARIANCE_CHECK_PERIOD`]-th) and refused |
/// | [`Update::LeastSquaresSquareRoot`] | `S`, `Γ = SSᵀ` | `Ṡ = −½ S A Aᵀ`, `A = SᵀWᵀ` | three p²n products | `Γ = SSᵀ ⪰ 0` for every `S` by construction (definite while `S` is nonsingular) |
///
/// (With `Γ = SSᵀ`, `Γ̇ = ṠSᵀ + SṠᵀ = −S A Aᵀ Sᵀ = −Γ WᵀW Γ`: (48).)
///
/// **Why the information form is the default.** `Ṙ = WᵀW` is positive
/// semidefinite and independent of the state, so `R` only grows from the SPD
/// `R(t0) = Γ(t0)⁻¹` and stays SPD under any integrator step with positive
/// weights; it is stored symmetric (and `Ṙ` is computed exactly symmetric,
/// so it stays so). Γ-products `Γ x = R⁻¹ x` go through a Cholesky factor of
/// `R`, recomputed every evaluation (each right-hand-side evaluation sees
/// whatever `R` the integrator's stage holds). The covariance form needs no
/// factorization, but its rate is quadratic in `Γ` and its explicit steps can
/// leave the SPD cone; the square-root form cannot lose semidefiniteness but
/// costs a third product.
///
/// **Measured** (criterion medians, 2026-12-17, on the 2-core VM while
/// another build ran, so absolute figures are about twice the quiet ones;
/// information / covariance / square root):
///
/// | | information | covariance | square root |
/// |---|---|---|---|
/// | one evaluation, paper arm, p = 9 (`benches/estimation.rs`) | 5.5 µs | 2.8 µs | 2.4 µs |
/// | one evaluation, 7-link planar arm padded to p = 77 | 53.9 µs | 32.1 µs | 46.0 µs |
/// | Panda `Controller::step`, p = 77 (`benches/panda.rs`) | 83 µs | 58 µs | 66 µs |
/// | paper arm, 100 s closed loop from 0.9φ (`benches/closed_loop.rs`, `gain_forms`) | 0.88 s | 1.19 s | 0.93 s |
///
/// The benchmarks of one evaluation nudge the gain every call, so the
/// information form factors `R` every time; the 100 s runs (77.0k–77.5k
/// evaluations each, the same to 0.6 %) let it reuse its factor where φ̂
/// sits on the admissible set's boundary, and their intervals overlap.
/// **The default stays the information form**: the only one whose
/// definiteness holds by construction *and* is checked at every evaluation,
/// and the one the sampled-data controller's period update is written in.
/// Making the default depend on `p` (the square-root form is the fastest
/// form with a guarantee at both sizes above) would change every shipped
/// chain result and waits for quiet measurements.
///
/// The sampled-data controller's discrete update is written in information
/// form (`selfmotion_control::SampledController` refuses the other two).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Update {
    /// Least squares, eqs. (46)–(47), information form: `φ̂̇ = Γ Wᵀ z`,
    /// `Ṙ = Wᵀ W` (`R = Γ⁻¹`).
    #[default]
    LeastSquares,
    /// Least squares, eqs. (46), (48), covariance form: `φ̂̇ = Γ Wᵀ z`,
    /// `Γ̇ = −Γ Wᵀ W Γ`.
    LeastSquaresCovariance,
    /// Least squares, eqs. (46), (48), square-root form: `Γ = S Sᵀ`,
    /// `φ̂̇ = S Sᵀ Wᵀ z`, `Ṡ = −½ S (SᵀWᵀ)(SᵀWᵀ)ᵀ`.
    LeastSquaresSquareRoot,
    /// Gradient law with the constant gain `Γ = Γ(t0)` (the paper's refs. 5, 9, 13):
    /// `φ̂̇ = Γ Wᵀ z`, `Ṙ = 0` (information form).
    Gradient,
}

/// The matrix the state holds for the gain `Γ` ([`Update::gain_form`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum GainForm {
    /// `R = Γ⁻¹` (p×p, symmetric).
    Information,
    /// `Γ` (p×p, symmetric).
    Covariance,
    /// `S` (p×p) with `Γ = S Sᵀ`; at `t0` the lower Cholesky factor of `Γ(t0)`.
    SquareRoot,
}

impl Update {
    /// The form of the gain in the estimator's state.
    pub fn gain_form(self) -> GainForm {
        match self {
            Self::LeastSquares | Self::Gradient => GainForm::Information,
            Self::LeastSquaresCovariance => GainForm::Covariance,
            Self::LeastSquaresSquareRoot => GainForm::SquareRoot,
        }
    }
}

/// Every how many evaluations the covariance form factors `Γ` to check that
/// it is still positive definite (every evaluation checks its diagonal). At
/// p = 77 a factorization costs about 10 µs, a sixteenth of it per
/// evaluation; a `Γ` that has left the cone is found within 16 evaluations
/// (three DOPRI5 steps) and the evaluation fails with
/// [`EstimationError::CovarianceNotPositiveDefinite`]: no repair, the run
/// stops and says so.
pub const COVARIANCE_CHECK_PERIOD: usize = 16;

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

/// `out = scale · aᵀa` (a n×p, out p×p), exactly symmetric: the information
/// rate (47) `Ṙ = (1 − c) WᵀW` with `a = W`, and the covariance rate (48)
/// `Γ̇ = −(1 − c) (WΓ)ᵀ(WΓ)` with `a = WΓ`. Up to [`GRAM_DIM`] parameters by
/// [`dense::gram`]'s column dot products (the paper arm's 3×9 `W`: 0.7k
/// against 2.6k instructions for faer's product and the mirroring); above,
/// by faer's product, full up to [`FULL_PRODUCT_DIM`] and lower-triangular
/// beyond (at p = 77 entry-by-entry dot products of length n took a fifth of
/// a controller step; p²n/2 flops, 61k instructions against 70k for the full
/// product), mirrored.
///
/// # Errors
/// `out` not p×p.
pub(crate) fn symmetric_product(
    mut out: MatMut<'_, f64>,
    scale: f64,
    a: MatRef<'_, f64>,
) -> Result<(), EstimationError> {
    let p = a.ncols();
    if p <= GRAM_DIM {
        return Ok(dense::gram(out, scale, a)?);
    }
    check_shape("symmetric product", out.nrows(), out.ncols(), p, p)?;
    if p <= FULL_PRODUCT_DIM {
        matmul(
            out.rb_mut(),
            Accum::Replace,
            a.transpose(),
            a,
            scale,
            Par::Seq,
        );
    } else {
        triangular::matmul(
            out.rb_mut(),
            BlockStructure::TriangularLower,
            Accum::Replace,
            a.transpose(),
            BlockStructure::Rectangular,
            a,
            BlockStructure::Rectangular,
            scale,
            Par::Seq,
        );
    }
    // Mirror the lower triangle: row j right of the diagonal (in the columns
    // after j) from column j below it.
    for j in 0..p {
        let (left, mut right) = out.rb_mut().split_at_col_mut(j + 1);
        let below = left.as_ref().col(j).subrows(j + 1, p - j - 1);
        for (upper, &lower) in right.rb_mut().row_mut(j).iter_mut().zip(below.iter()) {
            *upper = lower;
        }
    }
    Ok(())
}

/// Whether the gain does not move (`Ṙ = 0`, `Γ̇ = 0`, `Ṡ = 0`) for this law
/// and projection weight: the gradient law, or least squares with φ̂ on the
/// admissible set's boundary (`weight = 0`).
pub(crate) fn gain_is_frozen(update: Update, weight: f64) -> bool {
    update == Update::Gradient || weight == 0.0
}

/// Largest `p` for which [`symmetric_product`] uses [`dense::gram`] (measured
/// crossover with faer's product: p = 12 to 16 for n = 2 to 7, an earlier
/// measurement). `benches/dense.rs`, which times the 3×p case only, put the
/// crossover at about p = 24 for n = 3 (2026-12-17: 408 against 504 ns at
/// p = 20, 581 against 592 ns at 24); the bound is the one that holds for
/// every n up to 7, so it stays at 12.
const GRAM_DIM: usize = 12;

/// Largest `p` for which [`symmetric_product`] forms the full `WᵀW` by faer's
/// product; above, only its lower triangle (half the flops). faer's
/// triangular product is the slower one at p = 21 (the 7-link step: 10.3
/// against 7.5 µs).
const FULL_PRODUCT_DIM: usize = 24;
