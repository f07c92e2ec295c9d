//! The interface every task map implements: `x(θ)`, `J(θ)`, `J̇(θ, θ̇)`.

use crate::KinematicsError;
use faer::{ColMut, ColRef, MatMut};

/// A forward-kinematic map from joint space to task space, `x = f(θ) ∈ Rᵐ`,
/// with its Jacobian `J = ∂f/∂θ` (eq. 4, `ẋ = J(θ) θ̇`) and the Jacobian's
/// time derivative `J̇ = Σᵢ ∂J/∂θᵢ θ̇ᵢ`.
///
/// Like the models of `selfmotion-model`, a task map is immutable and writes
/// into caller-owned outputs through a preallocated [`TaskMap::Workspace`];
/// evaluations never allocate. Lengths in m, angles in rad.
pub trait TaskMap {
    /// Preallocated scratch memory for the evaluations.
    type Workspace;

    /// Number of joints `n`.
    fn dof(&self) -> usize;

    /// Number of task coordinates `m`.
    fn task_dim(&self) -> usize;

    /// A workspace sized for this map (the only allocation).
    fn workspace(&self) -> Self::Workspace;

    /// Task-space position `x(θ)` (m).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    fn position(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        out: ColMut<'_, f64>,
    ) -> Result<(), KinematicsError>;

    /// Jacobian `J(θ)` (m×n), eq. (4).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    fn jacobian(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError>;

    /// Time derivative of the Jacobian along `θ̇`, `J̇(θ, θ̇)` (m×n).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    fn jacobian_rate(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError>;

    /// Second directional derivative of the Jacobian,
    /// `Σᵢⱼ ∂²J/∂θᵢ∂θⱼ uᵢ wⱼ` (m×n): the derivative of `J̇(θ, u)` along `w`.
    ///
    /// Sub-tasks that depend on `J` (manipulability) need it for their
    /// Hessian, and the null-space law needs that Hessian for `ġ`. Optional:
    /// the default returns [`KinematicsError::NotProvided`], so a task map
    /// used with other sub-tasks need not implement it.
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries;
    /// [`KinematicsError::NotProvided`] from the default.
    fn jacobian_second_rate(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        u: ColRef<'_, f64>,
        w: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        let _ = (ws, theta, u, w, out);
        Err(KinematicsError::NotProvided {
            what: "jacobian_second_rate",
        })
    }
}
