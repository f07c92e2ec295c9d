//! Preallocated Cholesky factor `A = L Lᵀ` of a symmetric positive definite matrix.

use crate::symmetric_eigen::SymmetricEigen;
use faer::dyn_stack::{MemBuffer, MemStack, StackReq};
use faer::linalg::cholesky::llt;
use faer::{Mat, MatMut, MatRef, Par};

/// Why a matrix has no Cholesky factor: the first failed pivot and the smallest
/// eigenvalue (computed only on failure, to name how far from definite it is).
#[derive(Debug, Clone, Copy)]
pub(crate) struct NotPositiveDefinite {
    pub(crate) pivot: usize,
    pub(crate) lambda_min: f64,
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
        let req = StackReq::any_of(&[
            llt::factor::cholesky_in_place_scratch::<f64>(dim, Par::Seq, Default::default()),
            llt::solve::solve_in_place_scratch::<f64>(dim, dim, Par::Seq),
        ]);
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
        self.l.copy_from(a);
        let stack = MemStack::new(&mut self.buf);
        match llt::factor::cholesky_in_place(
            self.l.as_mut(),
            Default::default(),
            Par::Seq,
            stack,
            Default::default(),
        ) {
            Ok(_) => Ok(()),
            Err(llt::factor::LltError::NonPositivePivot { index }) => {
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

    /// Overwrites `rhs` (dim×k) with `A⁻¹ rhs`, using the last successful factor.
    pub(crate) fn solve_in_place(&mut self, rhs: MatMut<'_, f64>) {
        let stack = MemStack::new(&mut self.buf);
        llt::solve::solve_in_place(self.l.as_ref(), rhs, Par::Seq, stack);
    }

    /// The lower-triangular factor `L` (its strict upper triangle is unspecified).
    pub(crate) fn lower(&self) -> MatRef<'_, f64> {
        self.l.as_ref()
    }
}
