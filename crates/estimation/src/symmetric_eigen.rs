//! Preallocated symmetric eigen-decomposition: the Jacobi routine of
//! [`selfmotion_model::symmetric_eigen`] with its buffers owned.

use crate::EstimationError;
use faer::{Col, ColRef, Mat, MatRef};
use selfmotion_model::ModelError;
use selfmotion_model::check::check_shape;
use selfmotion_model::symmetric_eigen::eigen_in_place;

/// Eigenvalues (ascending) and eigenvectors of a symmetric `dim`×`dim` matrix,
/// with every buffer allocated at construction.
///
/// Jacobi at every size. Measured (benches/symmetric_eigen.rs, with vectors):
/// 0.35 µs against faer's 1.1 µs at n = 3 (the paper's arm), but 6.5 against
/// 4.1 µs at n = 8 and 48 against 8.6 µs at n = 16, so for arms of more than
/// a few joints faer's EVD is the faster choice (not yet switched).
#[derive(Debug)]
pub(crate) struct SymmetricEigen {
    work: Mat<f64>,
    values: Col<f64>,
    vectors: Mat<f64>,
}

impl SymmetricEigen {
    /// Buffers for `dim`×`dim` matrices.
    pub(crate) fn new(dim: usize) -> Self {
        Self {
            work: Mat::zeros(dim, dim),
            values: Col::zeros(dim),
            vectors: Mat::zeros(dim, dim),
        }
    }

    /// Decomposes `a` (only its lower triangle is read); `what` names it in errors.
    ///
    /// # Errors
    /// [`EstimationError::EigenNoConvergence`] naming `what`;
    /// [`EstimationError::Model`] for a wrong size or non-finite entry.
    pub(crate) fn compute(
        &mut self,
        a: MatRef<'_, f64>,
        what: &'static str,
    ) -> Result<(), EstimationError> {
        check_shape(
            what,
            a.nrows(),
            a.ncols(),
            self.work.nrows(),
            self.work.ncols(),
        )?;
        self.work.copy_from(a);
        match eigen_in_place(
            self.work.as_mut(),
            self.values.as_mut(),
            Some(self.vectors.as_mut()),
        ) {
            Ok(_) => Ok(()),
            Err(ModelError::NoConvergence { .. }) => {
                Err(EstimationError::EigenNoConvergence { what })
            }
            Err(e) => Err(e.into()),
        }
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
