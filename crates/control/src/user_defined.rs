//! User-defined sub-tasks: write β once, get ∇β and ∇²β by automatic
//! differentiation.
//!
//! The user implements [`Objective`] with β written for any dual-number type
//! `D`; [`UserSubTask`] evaluates it with num-dual's second-order vector dual
//! numbers `Dual2SVec64<N>` (value, gradient and Hessian in one forward pass,
//! exact to rounding). For a fixed joint count `N` everything lives on the
//! stack: an evaluation does not allocate. The cost per arithmetic operation
//! is O(N²), fine for the joint counts of an arm.
//!
//! ```
//! use selfmotion_control::nalgebra::SVector;
//! use selfmotion_control::num_dual::DualNum;
//! use selfmotion_control::{Objective, SubTask, SubTaskEval, UserSubTask};
//!
//! /// β = Σ cos θᵢ: prefers joints near 0.
//! struct CosineSum;
//! impl Objective<2> for CosineSum {
//!     fn beta<D: DualNum<Primitive = f64> + Copy>(&self, theta: &SVector<D, 2>) -> D {
//!         theta[0].cos() + theta[1].cos()
//!     }
//! }
//!
//! let task = UserSubTask::new(CosineSum);
//! let mut eval = SubTaskEval::new(2);
//! let theta = faer::col![0.3, -1.2];
//! task.evaluate(&mut task.workspace(), theta.as_ref(), &mut eval).unwrap();
//! assert!((eval.gradient[0] + 0.3f64.sin()).abs() < 1e-15);
//! assert!((eval.hessian[(1, 1)] + 1.2f64.cos()).abs() < 1e-15);
//! ```

use crate::ControlError;
use crate::sub_task::{SubTask, SubTaskEval};
use faer::ColRef;
use nalgebra::SVector;
use num_dual::{Dual2SVec64, DualNum, hessian};
use selfmotion_linalg::check::check_col;

/// A sub-task function `β(θ)` of `N` joint angles (rad), written once for
/// every dual-number type so that its derivatives come from automatic
/// differentiation.
pub trait Objective<const N: usize> {
    /// `β(θ)`; θ has `N` entries. Use only `D`'s arithmetic and functions
    /// (`sin`, `exp`, `powi`, ...; `D::from(c)` for constants) so that the
    /// derivatives are exact.
    fn beta<D: DualNum<Primitive = f64> + Copy>(&self, theta: &SVector<D, N>) -> D;
}

/// A [`SubTask`] whose β is a user's [`Objective`] and whose gradient and
/// Hessian come from num-dual's `hessian` with `Dual2SVec64<N>` (no allocation).
#[derive(Debug, Clone, PartialEq)]
pub struct UserSubTask<const N: usize, O> {
    objective: O,
}

impl<const N: usize, O: Objective<N>> UserSubTask<N, O> {
    /// Wraps an objective of `N` joints.
    #[must_use]
    pub fn new(objective: O) -> Self {
        Self { objective }
    }

    /// The wrapped objective.
    #[must_use]
    pub fn objective(&self) -> &O {
        &self.objective
    }
}

impl<const N: usize, O: Objective<N>> SubTask for UserSubTask<N, O> {
    type Workspace = ();

    fn dof(&self) -> usize {
        N
    }

    fn workspace(&self) {}

    /// β, ∇β, ∇²β in one second-order forward pass (num-dual `hessian`).
    ///
    /// # Errors
    /// Wrong sizes or non-finite θ; [`ControlError::NonFiniteSignal`] if the
    /// objective returns a non-finite value or derivative.
    fn evaluate(
        &self,
        _ws: &mut (),
        theta: ColRef<'_, f64>,
        out: &mut SubTaskEval,
    ) -> Result<(), ControlError> {
        check_col("theta", theta, N)?;
        out.check_dof(N)?;
        let x = SVector::<f64, N>::from_fn(|i, _| theta[i]);
        let (beta, gradient, hess) =
            hessian(|t: SVector<Dual2SVec64<N>, N>| self.objective.beta(&t), &x);
        if !beta.is_finite() {
            return Err(ControlError::NonFiniteSignal {
                what: "user beta",
                value: beta,
            });
        }
        out.beta = beta;
        for i in 0..N {
            out.gradient[i] = gradient[i];
            for j in 0..N {
                out.hessian[(i, j)] = hess[(i, j)];
            }
        }
        if let Some(&value) = gradient.iter().chain(hess.iter()).find(|v| !v.is_finite()) {
            return Err(ControlError::NonFiniteSignal {
                what: "user beta derivative",
                value,
            });
        }
        Ok(())
    }
}
