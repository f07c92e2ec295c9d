//! # selfmotion-linalg: the numerics floor of `selfmotion`
//!
//! Small dense numerics that every layer of `selfmotion` shares and that are
//! not dynamics, on faer's matrix views, without heap allocation after
//! construction:
//! - [`check`]: the argument checks (dimensions, finiteness) with which every
//!   layer, and a user's own model or task map, validates its inputs;
//! - [`dense`]: copy, matrix-vector product and Gram matrix `AᵀA` without
//!   faer's per-call cost at the sizes of a controller step;
//! - [`cholesky`]: the Cholesky factorization, its solve and the inverse
//!   through it, register-held up to 9×9;
//! - [`symmetric_eigen`]: small symmetric eigen-decompositions (cyclic
//!   Jacobi, faer's EVD above [`symmetric_eigen::JACOBI_MAX_DIM`]);
//! - [`smallest_eigenvalue`]: `λ_min` alone (the controller's `λ_min(M̂)`
//!   diagnostic, the singularity test of the kinematics).
//!
//! Every failure is a [`LinalgError`]; each layer above converts it into its
//! own error type.
//!
//! # Example
//! Check an argument, factor a symmetric positive definite matrix, solve with
//! it and compare its smallest eigenvalue with the eigen-decomposition's:
//!
//! ```
//! use faer::{mat, Mat};
//! use selfmotion_linalg::smallest_eigenvalue::SmallestEigenvalue;
//! use selfmotion_linalg::symmetric_eigen::SymmetricEigen;
//! use selfmotion_linalg::{LinalgError, check, cholesky};
//!
//! let a = mat![[4.0, 2.0, 0.0], [2.0, 3.0, 1.0], [0.0, 1.0, 2.0]];
//! check::check_mat("a", a.as_ref(), 3, 3)?;
//! assert!(matches!(
//!     check::check_mat("a", a.as_ref(), 2, 3),
//!     Err(LinalgError::Dimension { what: "a", .. })
//! ));
//!
//! let mut l = Mat::<f64>::zeros(3, 3);
//! cholesky::factor_into(l.as_mut(), a.as_ref())?;
//! let mut x = mat![[1.0], [2.0], [3.0]];
//! cholesky::solve_in_place(l.as_ref(), x.as_mut())?;
//! assert!((&a * &x - mat![[1.0], [2.0], [3.0]]).norm_max() < 1e-14);
//!
//! let mut eigen = SymmetricEigen::new(3, false);
//! eigen.compute(a.as_ref())?;
//! let lambda_min = SmallestEigenvalue::new(3).compute(a.as_ref())?;
//! assert!((eigen.values()[0] - lambda_min).abs() < 1e-14);
//! # Ok::<(), LinalgError>(())
//! ```

/// `Some(f::<k>(args))` for the sizes `k` = 2 to 9 that have a register-held
/// kernel, `None` for the others.
macro_rules! fixed_size {
    ($k:expr, $f:ident($($arg:expr),*)) => {
        match $k {
            2 => Some($f::<2>($($arg),*)),
            3 => Some($f::<3>($($arg),*)),
            4 => Some($f::<4>($($arg),*)),
            5 => Some($f::<5>($($arg),*)),
            6 => Some($f::<6>($($arg),*)),
            7 => Some($f::<7>($($arg),*)),
            8 => Some($f::<8>($($arg),*)),
            9 => Some($f::<9>($($arg),*)),
            _ => None,
        }
    };
}

pub mod check;
pub mod cholesky;
pub mod dense;
mod error;
pub mod smallest_eigenvalue;
pub mod symmetric_eigen;

pub use error::LinalgError;

/// faer, whose matrix views ([`faer::MatRef`], [`faer::ColRef`], …) this
/// crate's API takes: a downstream crate uses it from here, at the version
/// the kernels were built with, without a direct dependency.
pub use faer;
