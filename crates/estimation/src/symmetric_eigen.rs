//! Preallocated symmetric eigenvalue decomposition (faer's self-adjoint EVD).

use crate::EstimationError;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Col, ColRef, Mat, MatRef, Par};

/// Eigenvalues (ascending) and eigenvectors of a symmetric `dim`×`dim` matrix,
/// with every buffer allocated at construction.
pub(crate) struct SymmetricEigen {
    values: Col<f64>,
    vectors: Mat<f64>,
    buf: MemBuffer,
}

impl core::fmt::Debug for SymmetricEigen {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("SymmetricEigen")
            .field("values", &self.values)
            .finish_non_exhaustive()
    }
}

impl SymmetricEigen {
    /// Buffers for `dim`×`dim` matrices.
    pub(crate) fn new(dim: usize) -> Self {
        let req = evd::self_adjoint_evd_scratch::<f64>(
            dim,
            ComputeEigenvectors::Yes,
            Par::Seq,
            Default::default(),
        );
        Self {
            values: Col::zeros(dim),
            vectors: Mat::zeros(dim, dim),
            buf: MemBuffer::new(req),
        }
    }

    /// Decomposes `a` (only its lower triangle is read); `what` names it in errors.
    pub(crate) fn compute(
        &mut self,
        a: MatRef<'_, f64>,
        what: &'static str,
    ) -> Result<(), EstimationError> {
        let stack = MemStack::new(&mut self.buf);
        evd::self_adjoint_evd(
            a,
            self.values.as_diagonal_mut(),
            Some(self.vectors.as_mut()),
            Par::Seq,
            stack,
            Default::default(),
        )
        .map_err(|_| EstimationError::EigenNoConvergence { what })
    }

    /// The smallest eigenvalue of the last decomposed matrix.
    pub(crate) fn min_value(&self) -> f64 {
        self.values[0]
    }

    /// A unit eigenvector of the smallest eigenvalue of the last decomposed matrix.
    pub(crate) fn min_vector(&self) -> ColRef<'_, f64> {
        self.vectors.col(0)
    }
}
