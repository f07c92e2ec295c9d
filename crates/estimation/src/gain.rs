//! The gain `Γ` of the update (46) in the state's form ([`GainForm`]): its
//! state at `t0`, its products `Γ x`, its rate (47) or (48), and the checks
//! that keep it positive definite.

use crate::EstimationError;
use crate::least_squares::{
    COVARIANCE_CHECK_PERIOD, GainForm, Update, gain_is_frozen, symmetric_product,
};
use crate::spd_factor::SpdFactor;
use faer::linalg::matmul::matmul;
use faer::reborrow::ReborrowMut;
use faer::{Accum, Col, ColMut, Mat, MatMut, MatRef, Par};
use selfmotion_linalg::check::check_shape;
use selfmotion_linalg::dense;

/// Relative tolerance of the symmetry check on `Γ(t0)`.
const SYMMETRY_TOLERANCE: f64 = 1e-12;

/// The gain's buffers for one form: a Cholesky factor (of `R` in the
/// information form, of `Γ` for the covariance form's checks, of `Γ(t0)`
/// for the square-root form's `S(t0)`) and the products' scratch.
///
/// **Information form: the factor is reused while `R` keeps its bits.**
/// `Ṙ = 0` under the gradient law, and under least squares wherever the
/// projection freezes `R` (φ̂ on the admissible set's boundary: most
/// evaluations of the Panda demo); every integrator stage then hands back
/// the same `R`, bit for bit, and its factorization (about 10 µs at p = 77)
/// would be repeated for nothing. So an evaluation that ends with `Ṙ = 0`
/// keeps a copy of its `R` ([`Gain::keep_for_reuse`]), and the next one
/// compares its `R` with it (a changed `R` usually differs in its first
/// entries, so the comparison ends at once). Evaluations with `Ṙ ≠ 0`
/// neither copy nor compare: keeping the copy at every evaluation cost the
/// Panda's step 6 %.
#[derive(Debug)]
pub(crate) struct Gain {
    form: GainForm,
    factor: SpdFactor,
    /// `R` (p×p, column-major) whose factor is held, valid if `reusable`.
    factored: Vec<f64>,
    reusable: bool,
    /// Evaluations of the covariance form since `t0`, for its periodic check.
    evaluations: usize,
    /// `Γ x` or `Sᵀ x` (p).
    product: Col<f64>,
    /// `WΓ` (covariance form) or `WS` (square-root form), n×p.
    left: Mat<f64>,
    /// `WSSᵀ = WΓ` (square-root form), n×p.
    right: Mat<f64>,
}

impl Gain {
    /// Buffers for `n` joints, `p` parameters and the gain's `form`.
    pub(crate) fn new(n: usize, p: usize, form: GainForm) -> Self {
        let products = if form == GainForm::Information { 0 } else { n };
        Self {
            form,
            factor: SpdFactor::new(p),
            factored: vec![
                0.0;
                if form == GainForm::Information {
                    p * p
                } else {
                    0
                }
            ],
            reusable: false,
            evaluations: 0,
            product: Col::zeros(p),
            left: Mat::zeros(products, p),
            right: Mat::zeros(if form == GainForm::SquareRoot { n } else { 0 }, p),
        }
    }

    /// The gain's state at `t0`: checks that `Γ(t0)` (p×p) is symmetric and
    /// positive definite and writes into `out` (p×p) `R(t0) = Γ(t0)⁻¹`
    /// (symmetric), `Γ(t0)` (symmetrized) or `S(t0) = L` with
    /// `Γ(t0) = LLᵀ` (lower triangular), as the form asks.
    ///
    /// # Errors
    /// [`EstimationError::GainNotSymmetric`], [`EstimationError::GainNotPositiveDefinite`].
    pub(crate) fn initial_state(
        &mut self,
        gamma0: MatRef<'_, f64>,
        mut out: MatMut<'_, f64>,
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
        self.evaluations = 0;
        self.factor.factor(gamma0, "Gamma(t0)").map_err(|e| {
            EstimationError::GainNotPositiveDefinite {
                lambda_min: e.lambda_min,
            }
        })?;
        match self.form {
            GainForm::Information => {
                for j in 0..p {
                    for i in 0..p {
                        out[(i, j)] = if i == j { 1.0 } else { 0.0 };
                    }
                }
                self.factor.solve_in_place(out.rb_mut())?;
            }
            GainForm::Covariance => out.copy_from(gamma0),
            GainForm::SquareRoot => {
                let lower = self.factor.lower();
                for j in 0..p {
                    for i in 0..p {
                        out[(i, j)] = if i >= j { lower[(i, j)] } else { 0.0 };
                    }
                }
                return Ok(());
            }
        }
        for j in 0..p {
            for i in j + 1..p {
                let mean = 0.5 * (out[(i, j)] + out[(j, i)]);
                out[(i, j)] = mean;
                out[(j, i)] = mean;
            }
        }
        Ok(())
    }

    /// Prepares the products with the gain held in `g` (p×p, the state's
    /// gain part): the information form factors `R` (or reuses the factor);
    /// the covariance form checks that `Γ`'s diagonal is positive and, every
    /// [`COVARIANCE_CHECK_PERIOD`]-th call from the first, that `Γ` has a
    /// Cholesky factor; the square-root form needs nothing.
    ///
    /// # Errors
    /// [`EstimationError::InformationNotPositiveDefinite`],
    /// [`EstimationError::CovarianceNotPositiveDefinite`]; `g` not p×p.
    pub(crate) fn prepare(&mut self, g: MatRef<'_, f64>) -> Result<(), EstimationError> {
        let p = self.product.nrows();
        check_shape("gain state", g.nrows(), g.ncols(), p, p)?;
        match self.form {
            GainForm::Information => {
                if self.reusable && same_bits(g, &self.factored) {
                    return Ok(());
                }
                self.reusable = false;
                self.factor.factor(g, "information matrix").map_err(|e| {
                    EstimationError::InformationNotPositiveDefinite {
                        lambda_min: e.lambda_min,
                    }
                })
            }
            GainForm::Covariance => {
                let check = self.evaluations % COVARIANCE_CHECK_PERIOD == 0;
                self.evaluations = self.evaluations.wrapping_add(1);
                if check || (0..p).any(|i| g[(i, i)] <= 0.0) {
                    self.factor.factor(g, "covariance").map_err(|e| {
                        EstimationError::CovarianceNotPositiveDefinite {
                            lambda_min: e.lambda_min,
                        }
                    })?;
                }
                Ok(())
            }
            GainForm::SquareRoot => Ok(()),
        }
    }

    /// Keeps a copy of `r`, which must be the `R` of the last successful
    /// [`Gain::prepare`], so that the next call with the same bits reuses
    /// the factor (a no-op if that call already did, and in the forms that
    /// factor nothing per evaluation).
    pub(crate) fn keep_for_reuse(&mut self, r: MatRef<'_, f64>) {
        if self.reusable || self.form != GainForm::Information {
            return;
        }
        let p = self.product.nrows();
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

    /// Overwrites `x` (p) with `Γ x`: `R⁻¹ x` through the last factor of
    /// `R`, `Γ x`, or `S (Sᵀ x)`, with `g` the state's gain part given to the
    /// last [`Gain::prepare`].
    ///
    /// # Errors
    /// `x` or `g` of the wrong size.
    pub(crate) fn apply_gain(
        &mut self,
        g: MatRef<'_, f64>,
        mut x: ColMut<'_, f64>,
    ) -> Result<(), EstimationError> {
        match self.form {
            GainForm::Information => Ok(self.factor.solve_in_place(x.as_mat_mut())?),
            GainForm::Covariance => {
                dense::gemv(self.product.as_mut(), 0.0, g, x.as_ref(), 1.0)?;
                x.copy_from(&self.product);
                Ok(())
            }
            GainForm::SquareRoot => {
                dense::gemv(self.product.as_mut(), 0.0, g.transpose(), x.as_ref(), 1.0)?;
                Ok(dense::gemv(x, 0.0, g, self.product.as_ref(), 1.0)?)
            }
        }
    }

    /// The gain's rate into `out` (p×p), scaled by `weight = 1 − c ∈ [0, 1]`
    /// (the projection's share): information form (47)
    /// `Ṙ = weight · WᵀW`; covariance form (48) `Γ̇ = −weight · (WΓ)ᵀ(WΓ)`;
    /// square-root form `Ṡ = −½ weight · S A Aᵀ` with `A = SᵀWᵀ`, computed
    /// as `−½ weight (WSSᵀ)ᵀ(WS)`; `0` for the gradient law and for
    /// `weight = 0`, without a product. The first two are exactly symmetric.
    ///
    /// # Errors
    /// Sizes that do not match.
    pub(crate) fn rate(
        &mut self,
        update: Update,
        g: MatRef<'_, f64>,
        w: MatRef<'_, f64>,
        weight: f64,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), EstimationError> {
        let p = w.ncols();
        check_shape("gain rate", out.nrows(), out.ncols(), p, p)?;
        if gain_is_frozen(update, weight) {
            out.fill(0.0);
            return Ok(());
        }
        match self.form {
            GainForm::Information => symmetric_product(out, weight, w),
            GainForm::Covariance => {
                check_shape("gain state", g.nrows(), g.ncols(), p, p)?;
                matmul(self.left.as_mut(), Accum::Replace, w, g, 1.0, Par::Seq);
                symmetric_product(out, -weight, self.left.as_ref())
            }
            GainForm::SquareRoot => {
                check_shape("gain state", g.nrows(), g.ncols(), p, p)?;
                matmul(self.left.as_mut(), Accum::Replace, w, g, 1.0, Par::Seq);
                matmul(
                    self.right.as_mut(),
                    Accum::Replace,
                    self.left.as_ref(),
                    g.transpose(),
                    1.0,
                    Par::Seq,
                );
                matmul(
                    out.rb_mut(),
                    Accum::Replace,
                    self.right.transpose(),
                    self.left.as_ref(),
                    -0.5 * weight,
                    Par::Seq,
                );
                Ok(())
            }
        }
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
