//! The interface every model implements: dynamics linear in the parameters.

use crate::ModelError;
use faer::{ColMut, ColRef, MatMut};

/// Rigid-body dynamics `M(θ)θ̈ + N(θ,θ̇) = τ` that are linear in a parameter
/// vector `φ ∈ Rᵖ` (eqs. 1 and 3 of Tatlicioglu et al. 2009).
///
/// A model is immutable; every evaluation writes into caller-owned outputs and
/// uses a [`Dynamics::Workspace`] made once by [`Dynamics::workspace`], so no
/// evaluation allocates (Pinocchio's `Model`/`Data` split).
///
/// Three regressors define the model; everything else follows from them:
/// - `Y_M(θ, v)` with `M(θ;φ) v = Y_M(θ, v) φ`,
/// - `Y_N(θ, θ̇)` with `N(θ,θ̇;φ) = Y_N(θ, θ̇) φ`,
/// - `Y_Ṁ(θ, θ̇, v)` with `Ṁ(θ,θ̇;φ) v = Y_Ṁ(θ, θ̇, v) φ`, where
///   `Ṁ = Σᵢ ∂M/∂θᵢ θ̇ᵢ`,
///
/// so that the full regressor of eq. (3) is `Y(θ,θ̇,θ̈) = Y_M(θ,θ̈) + Y_N(θ,θ̇)`
/// (the split of the paper's Appendix B, eq. B1: `B_ijᵀ θ̈` is row `i`, column
/// `j` of `Y_M(θ, θ̈)` and `A_ij` that of `Y_N`).
///
/// Units: `θ` in rad, `θ̇` in rad/s, `v` in rad/s² (or any rate, the maps are
/// linear in it), torques in N·m; `φ` in the units the model documents.
///
/// Every method checks its arguments (sizes, finiteness) and returns
/// [`ModelError`] rather than panicking.
pub trait Dynamics {
    /// Preallocated scratch memory for the evaluations.
    type Workspace;

    /// Number of joints `n`.
    fn dof(&self) -> usize;

    /// Number of parameters `p`.
    fn num_parameters(&self) -> usize;

    /// A workspace sized for this model (the only allocation).
    fn workspace(&self) -> Self::Workspace;

    /// Inertia regressor, eq. (B1)'s `B_ijᵀ v`: writes `Y_M(θ, v)` (n×p) into `out`,
    /// so that `M(θ;φ) v = Y_M(θ, v) φ`.
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    fn inertia_regressor(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError>;

    /// Nonlinear regressor, eq. (B1)'s `A_ij`: writes `Y_N(θ, θ̇)` (n×p) into
    /// `out`, so that `N(θ,θ̇;φ) = Y_N(θ, θ̇) φ` (Coriolis, centripetal, gravity,
    /// friction).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    fn nonlinear_regressor(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError>;

    /// Inertia-rate regressor: writes `Y_Ṁ(θ, θ̇, v)` (n×p) into `out`, so that
    /// `Ṁ(θ,θ̇;φ) v = Y_Ṁ(θ, θ̇, v) φ`, where `Ṁ` is the time derivative of `M`
    /// along `θ̇`. It is what the paper's Appendix B needs as `Ḃ_ijᵀ θ̇` (with
    /// `v = θ̇`).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    fn inertia_rate_regressor(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError>;

    /// Inertia matrix `M(θ;φ)` (n×n, eq. 1) for any parameter vector `φ`.
    ///
    /// `φ` need not be physical: the controller evaluates `M(θ; φ̂)` and
    /// `M(θ; φ̂̇)` with the same call.
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    fn inertia(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError>;

    /// Nonlinear terms `N(θ,θ̇;φ)` (n, eq. 1) for any parameter vector `φ`.
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    fn nonlinear(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        out: ColMut<'_, f64>,
    ) -> Result<(), ModelError>;

    /// Time derivative of the inertia matrix along `θ̇`, `Ṁ(θ,θ̇;φ)` (n×n).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    fn inertia_rate(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError>;
}

/// Checks that an output buffer named `what` is `rows × cols`, the one shape
/// check of every model's matrix outputs.
pub(crate) fn check_output(
    what: &'static str,
    out: &MatMut<'_, f64>,
    rows: usize,
    cols: usize,
) -> Result<(), ModelError> {
    Ok(selfmotion_linalg::check::check_shape(
        what,
        out.nrows(),
        out.ncols(),
        rows,
        cols,
    )?)
}
