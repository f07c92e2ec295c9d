//! Preallocated Cholesky factor `A = L Lᵀ` of a symmetric positive definite matrix.

use crate::symmetric_eigen::SymmetricEigen;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt;
use faer::reborrow::ReborrowMut;
use faer::{Mat, MatMut, MatRef, Par, auto};
use selfmotion_linalg::check::check_shape;
use selfmotion_linalg::{LinalgError, cholesky};

/// Why a matrix has no Cholesky factor: the first failed pivot and the smallest
/// eigenvalue (computed only on failure, to name how far from definite it is).
#[derive(Debug, Clone, Copy)]
pub(crate) struct NotPositiveDefinite {
    pub(crate) pivot: usize,
    pub(crate) lambda_min: f64,
}

/// Largest dimension factored by [`cholesky::factor_in_place`]; faer's blocked
/// LLT above. Measured with `benches/dense.rs` (criterion medians, two runs on
/// the shared 2-core machine while other builds ran, 2026-12-17): ours ahead
/// at 3×3 (50–78 against 131–133 ns), the two within the noise from 9×9 to
/// 16×16 (0.94–1.03 against 0.70–0.93 µs at 16), faer ahead from 21×21
/// (1.67–1.97 against 1.55–1.62 µs) and clearly from 28×28 (3.4 against 2.2
/// µs). Until 2026-12-17 the bound was 24, from an earlier, unrecorded
/// measurement; no shipped run has 17 to 24 parameters (the paper's arm has
/// 9, the Panda 77).
const SMALL_DIM: usize = 16;

/// Largest dimension of a single-vector solve by [`cholesky::solve_in_place`]
/// (measured here, one vector: 0.51 against faer's 0.75 µs at 32 rows, 1.98
/// against 2.43 µs at 77, even at 100, faer ahead at 150).
const SMALL_SOLVE_DIM: usize = 96;

/// Largest dimension for which every solve, any number of right-hand sides,
/// goes through [`cholesky::solve_in_place`], whose substitutions run
/// on registers up to 9 rows (`W = M̂⁻¹ Y_f` for n ≤ 9 joints).
const FIXED_SOLVE_DIM: usize = 9;

/// faer's blocked LLT with diagonal blocks of 32 and the unblocked kernel up to
/// 32 (faer's defaults: 64 and 128). Measured here on a 77×77 matrix (the
/// Panda's information matrix), best of 15 × 2000 interleaved: 10.0 against
/// 12.7 µs; 135k against 160k instructions.
fn llt_params() -> llt::factor::LltParams {
    let mut params: llt::factor::LltParams = auto!(f64);
    params.recursion_threshold = 32;
    params.block_size = 32;
    params
}

/// The Cholesky factor of a `dim`×`dim` SPD matrix and the scratch to make and use it.
pub(crate) struct SpdFactor {
    l: Mat<f64>,
    buf: MemBuffer,
    eigen: SymmetricEigen,
}

impl core::fmt::Debug for SpdFactor {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("SpdFactor")
            .field("l", &self.l)
            .finish_non_exhaustive()
    }
}

impl SpdFactor {
    /// Buffers for `dim`×`dim` matrices.
    pub(crate) fn new(dim: usize) -> Self {
        let req = StackReq::any_of(&[llt::factor::cholesky_in_place_scratch::<f64>(
            dim,
            Par::Seq,
            llt_params().into(),
        )]);
        Self {
            l: Mat::zeros(dim, dim),
            buf: MemBuffer::new(req),
            eigen: SymmetricEigen::new(dim),
        }
    }

    /// Factors `a` (only its lower triangle is read) into the stored `L`.
    ///
    /// On failure the stored factor is invalid until the next successful call.
    pub(crate) fn factor(
        &mut self,
        a: MatRef<'_, f64>,
        what: &'static str,
    ) -> Result<(), NotPositiveDefinite> {
        let outcome = if self.l.nrows() <= SMALL_DIM {
            cholesky::factor_into(self.l.as_mut(), a).map_err(|e| match e {
                LinalgError::NotPositiveDefinite { pivot, .. } => pivot,
                _ => 0,
            })
        } else {
            self.l.copy_from(a);
            let stack = MemStack::new(&mut self.buf);
            llt::factor::cholesky_in_place(
                self.l.as_mut(),
                Default::default(),
                Par::Seq,
                stack,
                llt_params().into(),
            )
            .map(|_| ())
            .map_err(|llt::factor::LltError::NonPositivePivot { index }| index)
        };
        match outcome {
            Ok(()) => Ok(()),
            Err(index) => {
                let lambda_min = match self.eigen.compute(a, what) {
                    Ok(()) => self.eigen.min_value(),
                    Err(_) => f64::NAN,
                };
                Err(NotPositiveDefinite {
                    pivot: index,
                    lambda_min,
                })
            }
        }
    }

    /// Overwrites `rhs` (dim×k) with `A⁻¹ rhs`, using the last successful
    /// factor. Up to [`FIXED_SOLVE_DIM`] rows, and for a single column of at
    /// most [`SMALL_SOLVE_DIM`] rows, through the substitutions of [`cholesky`];
    /// anything else through faer's blocked solve. For the 7×21 right-hand side
    /// `Y_f` the general plain loops took 2.5× faer's instructions, the
    /// register-held ones of 7 rows fewer than faer's (callgrind, 7-link step:
    /// 97.9k against 96.9k instructions per step).
    ///
    /// # Errors
    /// A wrong number of rows in `rhs`; a non-finite pivot (input with
    /// infinities that the factorization let through).
    pub(crate) fn solve_in_place(&mut self, mut rhs: MatMut<'_, f64>) -> Result<(), LinalgError> {
        let dim = self.l.nrows();
        if dim <= FIXED_SOLVE_DIM || (rhs.ncols() == 1 && dim <= SMALL_SOLVE_DIM) {
            return cholesky::solve_in_place(self.l.as_ref(), rhs);
        }
        check_shape(
            "right-hand side",
            rhs.nrows(),
            rhs.ncols(),
            self.l.nrows(),
            rhs.ncols(),
        )?;
        let stack = MemStack::new(&mut self.buf);
        llt::solve::solve_in_place(self.l.as_ref(), rhs.rb_mut(), Par::Seq, stack);
        Ok(())
    }

    /// The lower-triangular factor `L` (its strict upper triangle is unspecified).
    pub(crate) fn lower(&self) -> MatRef<'_, f64> {
        self.l.as_ref()
    }
}
