//! Task-space law, section 4: errors (17), (37), (41) and inputs (27), (35), (43), (26).
//!
//! Free functions on faer views that write into caller-owned outputs; the
//! [`Controller`](crate::Controller) calls them in order each step.

use crate::ControlError;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{ColMut, ColRef, MatRef};
use selfmotion_linalg::check::check_col;
use selfmotion_linalg::dense::gemv;

/// Task-space errors: `e = x_d − x` (17) and `ė = ẋ_d − J θ̇` (its derivative, by eq. 4).
///
/// # Errors
/// [`ControlError::Argument`] for a vector or matrix whose size does not
/// match the others.
pub fn tracking_errors(
    x_d: ColRef<'_, f64>,
    dx_d: ColRef<'_, f64>,
    x: ColRef<'_, f64>,
    jacobian: MatRef<'_, f64>,
    dtheta: ColRef<'_, f64>,
    mut e: ColMut<'_, f64>,
    mut de: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let m = jacobian.nrows();
    check_col("x_d", x_d, m)?;
    check_col("dx_d", dx_d, m)?;
    check_col("x", x, m)?;
    check_col("e", e.rb(), m)?;
    gemv(de.rb_mut(), 0.0, jacobian, dtheta, -1.0)?;
    for i in 0..e.nrows() {
        e[i] = x_d[i] - x[i];
        de[i] += dx_d[i];
    }
    Ok(())
}

/// Filtered tracking error `r = ė + σ1 e`, eq. (37).
///
/// # Errors
/// [`ControlError::Argument`] for a vector or matrix whose size does not
/// match the others.
pub fn filtered_error(
    e: ColRef<'_, f64>,
    de: ColRef<'_, f64>,
    sigma1: f64,
    mut r: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let m = r.nrows();
    check_col("e", e, m)?;
    check_col("de", de, m)?;
    for i in 0..r.nrows() {
        r[i] = de[i] + sigma1 * e[i];
    }
    Ok(())
}

/// Auxiliary error `y = r − (1/α) J z`, eq. (41); it obeys `ẏ = −σ2 y` (44).
///
/// # Errors
/// [`ControlError::Argument`] for a vector or matrix whose size does not
/// match the others.
pub fn auxiliary_error(
    r: ColRef<'_, f64>,
    jacobian: MatRef<'_, f64>,
    z: ColRef<'_, f64>,
    alpha: f64,
    mut y: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    check_col("r", r, y.nrows())?;
    y.copy_from(r);
    gemv(y, 1.0, jacobian, z, -1.0 / alpha)?;
    Ok(())
}

/// Auxiliary input `u_aux = (1 − σ2/α) J z − (1/α) J̇ z`, eq. (43).
///
/// # Errors
/// [`ControlError::Argument`] for a vector or matrix whose size does not
/// match the others.
pub fn auxiliary_input(
    jacobian: MatRef<'_, f64>,
    jacobian_rate: MatRef<'_, f64>,
    z: ColRef<'_, f64>,
    alpha: f64,
    sigma2: f64,
    mut u_aux: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    gemv(u_aux.rb_mut(), 0.0, jacobian, z, 1.0 - sigma2 / alpha)?;
    gemv(u_aux, 1.0, jacobian_rate, z, -1.0 / alpha)?;
    Ok(())
}

/// Task-space input `u1 = ẍ_d + k_v ė + k_p e − J̇ θ̇ + u_aux`, eq. (27), with
/// k_v, k_p of eq. (38).
///
/// # Errors
/// [`ControlError::Argument`] for a vector or matrix whose size does not
/// match the others.
pub fn task_input(
    ddx_d: ColRef<'_, f64>,
    e: ColRef<'_, f64>,
    de: ColRef<'_, f64>,
    jacobian_rate: MatRef<'_, f64>,
    dtheta: ColRef<'_, f64>,
    u_aux: ColRef<'_, f64>,
    k_v: f64,
    k_p: f64,
    mut u1: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let m = u1.nrows();
    check_col("ddx_d", ddx_d, m)?;
    check_col("e", e, m)?;
    check_col("de", de, m)?;
    check_col("u_aux", u_aux, m)?;
    gemv(u1.rb_mut(), 0.0, jacobian_rate, dtheta, -1.0)?;
    for i in 0..u1.nrows() {
        u1[i] += ddx_d[i] + k_v * de[i] + k_p * e[i] + u_aux[i];
    }
    Ok(())
}

/// Estimation-compensating input `u2 = (1/α) Y_f φ̂̇ + (1/α) (d/dt M̂) z`,
/// eq. (35), given `mhat_rate_z = (d/dt M̂) z = M(θ; φ̂̇) z + Ṁ(θ, θ̇; φ̂) z`.
///
/// # Errors
/// [`ControlError::Argument`] for a vector or matrix whose size does not
/// match the others.
pub fn estimation_input(
    filtered_regressor: MatRef<'_, f64>,
    phi_hat_rate: ColRef<'_, f64>,
    mhat_rate_z: ColRef<'_, f64>,
    alpha: f64,
    mut u2: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    check_col("mhat_rate_z", mhat_rate_z, u2.nrows())?;
    for i in 0..u2.nrows() {
        u2[i] = mhat_rate_z[i] / alpha;
    }
    gemv(u2, 1.0, filtered_regressor, phi_hat_rate, 1.0 / alpha)?;
    Ok(())
}
