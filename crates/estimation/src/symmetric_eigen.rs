//! Preallocated symmetric eigenvalues, to say how far from definite a matrix
//! is when its Cholesky factor fails ([`crate::spd_factor`]): the model
//! floor's [`selfmotion_linalg::symmetric_eigen::SymmetricEigen`] (Jacobi for
//! small blocks, faer's EVD for large ones) with this crate's errors.

use crate::EstimationError;
use faer::MatRef;
use selfmotion_linalg::LinalgError;
use selfmotion_linalg::symmetric_eigen::SymmetricEigen as Solver;

/// Eigenvalues (ascending) of a symmetric `dim`×`dim` matrix,
/// with every buffer allocated at construction.
#[derive(Debug)]
pub(crate) struct SymmetricEigen {
    solver: Solver,
}

impl SymmetricEigen {
    /// Buffers for `dim`×`dim` matrices.
    pub(crate) fn new(dim: usize) -> Self {
        Self {
            solver: Solver::new(dim, false),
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
        match self.solver.compute(a) {
            Ok(()) => Ok(()),
            Err(LinalgError::NoConvergence { .. }) => {
                Err(EstimationError::EigenNoConvergence { what })
            }
            Err(e) => Err(e.into()),
        }
    }

    /// The smallest eigenvalue of the last decomposed matrix.
    pub(crate) fn min_value(&self) -> f64 {
        self.solver.values()[0]
    }
}
