//! Task-space law, section 4: errors (17), (37), (41) and inputs (27), (35), (43), (26).
//!
//! Free functions on faer views that write into caller-owned outputs. Each
//! checks its arguments (sizes of every argument, finiteness of the inputs;
//! outputs are written, never read) and then runs its kernel; the
//! [`Controller`](crate::Controller), whose inputs were checked once at the
//! step's boundary, calls the kernels directly.

use crate::{ControlError, Gains};
use faer::{ColMut, ColRef, MatRef};
use selfmotion_linalg::check::{check_col, check_mat, check_shape};

/// Task-space errors: `e = x_d − x` (17) and `ė = ẋ_d − J θ̇` (its derivative, by eq. 4).
///
/// # Errors
/// [`ControlError::Argument`] for an argument whose size does not match `J`
/// (m×n) or an input that is not finite.
pub fn tracking_errors(
    x_d: ColRef<'_, f64>,
    dx_d: ColRef<'_, f64>,
    x: ColRef<'_, f64>,
    jacobian: MatRef<'_, f64>,
    dtheta: ColRef<'_, f64>,
    e: ColMut<'_, f64>,
    de: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let (m, n) = (jacobian.nrows(), jacobian.ncols());
    check_col("x_d", x_d, m)?;
    check_col("dx_d", dx_d, m)?;
    check_col("x", x, m)?;
    check_mat("J", jacobian, m, n)?;
    check_col("dtheta", dtheta, n)?;
    check_shape("e output", e.nrows(), 1, m, 1)?;
    check_shape("de output", de.nrows(), 1, m, 1)?;
    kernels::tracking_errors(x_d, dx_d, x, jacobian, dtheta, e, de)
}

/// Filtered tracking error `r = ė + σ1 e`, eq. (37).
///
/// # Errors
/// [`ControlError::Argument`] for vectors of different lengths or a
/// non-finite input.
pub fn filtered_error(
    e: ColRef<'_, f64>,
    de: ColRef<'_, f64>,
    gains: &Gains,
    r: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let m = r.nrows();
    check_col("e", e, m)?;
    check_col("de", de, m)?;
    kernels::filtered_error(e, de, gains, r);
    Ok(())
}

/// Auxiliary error `y = r − (1/α) J z`, eq. (41); it obeys `ẏ = −σ2 y` (44).
///
/// # Errors
/// [`ControlError::Argument`] for an argument whose size does not match `J`
/// (m×n) or a non-finite input.
pub fn auxiliary_error(
    r: ColRef<'_, f64>,
    jacobian: MatRef<'_, f64>,
    z: ColRef<'_, f64>,
    gains: &Gains,
    y: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let (m, n) = (jacobian.nrows(), jacobian.ncols());
    check_col("r", r, m)?;
    check_mat("J", jacobian, m, n)?;
    check_col("z", z, n)?;
    check_shape("y output", y.nrows(), 1, m, 1)?;
    kernels::auxiliary_error(r, jacobian, z, gains, y)
}

/// Auxiliary input `u_aux = (1 − σ2/α) J z − (1/α) J̇ z`, eq. (43).
///
/// # Errors
/// [`ControlError::Argument`] for an argument whose size does not match `J`
/// (m×n) or a non-finite input.
pub fn auxiliary_input(
    jacobian: MatRef<'_, f64>,
    jacobian_rate: MatRef<'_, f64>,
    z: ColRef<'_, f64>,
    gains: &Gains,
    u_aux: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let (m, n) = (jacobian.nrows(), jacobian.ncols());
    check_mat("J", jacobian, m, n)?;
    check_mat("Jdot", jacobian_rate, m, n)?;
    check_col("z", z, n)?;
    check_shape("u_aux output", u_aux.nrows(), 1, m, 1)?;
    kernels::auxiliary_input(jacobian, jacobian_rate, z, gains, u_aux)
}

/// Task-space input `u1 = ẍ_d + k_v ė + k_p e − J̇ θ̇ + u_aux`, eq. (27), with
/// k_v, k_p of eq. (38).
///
/// # Errors
/// [`ControlError::Argument`] for an argument whose size does not match `J̇`
/// (m×n) or a non-finite input.
#[allow(clippy::too_many_arguments)]
pub fn task_input(
    ddx_d: ColRef<'_, f64>,
    e: ColRef<'_, f64>,
    de: ColRef<'_, f64>,
    jacobian_rate: MatRef<'_, f64>,
    dtheta: ColRef<'_, f64>,
    u_aux: ColRef<'_, f64>,
    gains: &Gains,
    u1: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let (m, n) = (jacobian_rate.nrows(), jacobian_rate.ncols());
    check_col("ddx_d", ddx_d, m)?;
    check_col("e", e, m)?;
    check_col("de", de, m)?;
    check_mat("Jdot", jacobian_rate, m, n)?;
    check_col("dtheta", dtheta, n)?;
    check_col("u_aux", u_aux, m)?;
    check_shape("u1 output", u1.nrows(), 1, m, 1)?;
    kernels::task_input(ddx_d, e, de, jacobian_rate, dtheta, u_aux, gains, u1)
}

/// Estimation-compensating input `u2 = (1/α) Y_f φ̂̇ + (1/α) (d/dt M̂) z`,
/// eq. (35), given `mhat_rate_z = (d/dt M̂) z = M(θ; φ̂̇) z + Ṁ(θ, θ̇; φ̂) z`
/// ([`selfmotion_estimation::Estimator::inertia_rate_z`]).
///
/// # Errors
/// [`ControlError::Argument`] for an argument whose size does not match `Y_f`
/// (n×p) or a non-finite input.
pub fn estimation_input(
    filtered_regressor: MatRef<'_, f64>,
    phi_hat_rate: ColRef<'_, f64>,
    mhat_rate_z: ColRef<'_, f64>,
    gains: &Gains,
    u2: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let (n, p) = (filtered_regressor.nrows(), filtered_regressor.ncols());
    check_mat("Y_f", filtered_regressor, n, p)?;
    check_col("phi_hat_rate", phi_hat_rate, p)?;
    check_col("mhat_rate_z", mhat_rate_z, n)?;
    check_shape("u2 output", u2.nrows(), 1, n, 1)?;
    kernels::estimation_input(filtered_regressor, phi_hat_rate, mhat_rate_z, gains, u2)
}

/// The arithmetic of the public functions above, for arguments already
/// checked (sizes that match; the controller checks its inputs once at the
/// step's boundary and the finiteness of each stage's outputs after it).
/// The only errors left are the dense kernels' own size checks.
pub(crate) mod kernels {
    use crate::{ControlError, Gains};
    use faer::reborrow::ReborrowMut;
    use faer::{ColMut, ColRef, MatRef};
    use selfmotion_linalg::dense::gemv;

    /// [`super::tracking_errors`], eq. (17).
    pub(crate) fn tracking_errors(
        x_d: ColRef<'_, f64>,
        dx_d: ColRef<'_, f64>,
        x: ColRef<'_, f64>,
        jacobian: MatRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        mut e: ColMut<'_, f64>,
        mut de: ColMut<'_, f64>,
    ) -> Result<(), ControlError> {
        gemv(de.rb_mut(), 0.0, jacobian, dtheta, -1.0)?;
        for i in 0..e.nrows() {
            e[i] = x_d[i] - x[i];
            de[i] += dx_d[i];
        }
        Ok(())
    }

    /// [`super::filtered_error`], eq. (37).
    pub(crate) fn filtered_error(
        e: ColRef<'_, f64>,
        de: ColRef<'_, f64>,
        gains: &Gains,
        mut r: ColMut<'_, f64>,
    ) {
        let sigma1 = gains.sigma1();
        for i in 0..r.nrows() {
            r[i] = de[i] + sigma1 * e[i];
        }
    }

    /// [`super::auxiliary_error`], eq. (41).
    pub(crate) fn auxiliary_error(
        r: ColRef<'_, f64>,
        jacobian: MatRef<'_, f64>,
        z: ColRef<'_, f64>,
        gains: &Gains,
        mut y: ColMut<'_, f64>,
    ) -> Result<(), ControlError> {
        y.copy_from(r);
        gemv(y, 1.0, jacobian, z, -1.0 / gains.alpha())?;
        Ok(())
    }

    /// [`super::auxiliary_input`], eq. (43).
    pub(crate) fn auxiliary_input(
        jacobian: MatRef<'_, f64>,
        jacobian_rate: MatRef<'_, f64>,
        z: ColRef<'_, f64>,
        gains: &Gains,
        mut u_aux: ColMut<'_, f64>,
    ) -> Result<(), ControlError> {
        let alpha = gains.alpha();
        gemv(
            u_aux.rb_mut(),
            0.0,
            jacobian,
            z,
            1.0 - gains.sigma2() / alpha,
        )?;
        gemv(u_aux, 1.0, jacobian_rate, z, -1.0 / alpha)?;
        Ok(())
    }

    /// [`super::task_input`], eq. (27).
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn task_input(
        ddx_d: ColRef<'_, f64>,
        e: ColRef<'_, f64>,
        de: ColRef<'_, f64>,
        jacobian_rate: MatRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        u_aux: ColRef<'_, f64>,
        gains: &Gains,
        mut u1: ColMut<'_, f64>,
    ) -> Result<(), ControlError> {
        let (k_v, k_p) = (gains.k_v(), gains.k_p());
        gemv(u1.rb_mut(), 0.0, jacobian_rate, dtheta, -1.0)?;
        for i in 0..u1.nrows() {
            u1[i] += ddx_d[i] + k_v * de[i] + k_p * e[i] + u_aux[i];
        }
        Ok(())
    }

    /// [`super::estimation_input`], eq. (35).
    pub(crate) fn estimation_input(
        filtered_regressor: MatRef<'_, f64>,
        phi_hat_rate: ColRef<'_, f64>,
        mhat_rate_z: ColRef<'_, f64>,
        gains: &Gains,
        mut u2: ColMut<'_, f64>,
    ) -> Result<(), ControlError> {
        let alpha = gains.alpha();
        for i in 0..u2.nrows() {
            u2[i] = mhat_rate_z[i] / alpha;
        }
        gemv(u2, 1.0, filtered_regressor, phi_hat_rate, 1.0 / alpha)?;
        Ok(())
    }
}
