//! Null-space law, section 5: `ė_N` (49), `p` (52) and `φ_N` (54, sign per ERRATA E4).
//!
//! As in [`task_space`](crate::task_space): each public function checks its
//! arguments (sizes of every argument, finiteness of the inputs; outputs are
//! written, never read) and runs its kernel, which the
//! [`Controller`](crate::Controller) calls directly.

use crate::{ControlError, Gains};
use faer::{ColMut, ColRef, MatRef};
use selfmotion_linalg::check::{check_col, check_mat, check_shape};

/// Null-space velocity error `ė_N = (I − J⁺J)(g − θ̇)`, eq. (49).
///
/// `g_minus_dtheta` is `g − θ̇` (n), `projector` is `I − J⁺J` (n×n).
///
/// # Errors
/// [`ControlError::Argument`] for an argument whose size does not match the
/// projector or a non-finite input.
pub fn null_space_error(
    projector: MatRef<'_, f64>,
    g_minus_dtheta: ColRef<'_, f64>,
    de_n: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let n = projector.nrows();
    check_mat("projector", projector, n, n)?;
    check_col("g_minus_dtheta", g_minus_dtheta, n)?;
    check_shape("de_n output", de_n.nrows(), 1, n, 1)?;
    kernels::null_space_error(projector, g_minus_dtheta, de_n)
}

/// Auxiliary null-space error `p = ė_N − (1/α)(I − J⁺J) z`, eq. (52); under the
/// law (54) it obeys `ṗ = −k_n (I − J⁺J) p − J⁺J̇ p` (55), so `‖p‖` decays as
/// `e^{−k_n t}` (D4–D5; ERRATA E5: for the norm, not the vector).
///
/// # Errors
/// [`ControlError::Argument`] for an argument whose size does not match the
/// projector or a non-finite input.
pub fn null_space_auxiliary_error(
    de_n: ColRef<'_, f64>,
    projector: MatRef<'_, f64>,
    z: ColRef<'_, f64>,
    gains: &Gains,
    p: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let n = projector.nrows();
    check_col("de_n", de_n, n)?;
    check_mat("projector", projector, n, n)?;
    check_col("z", z, n)?;
    check_shape("p output", p.nrows(), 1, n, 1)?;
    kernels::null_space_auxiliary_error(de_n, projector, z, gains, p)
}

/// Null-space input `φ_N = (I − J⁺J)(ġ + k_n p + z) − J_φ (g − θ̇ − z/α)`, eq. (54).
///
/// Departs from the printed paper (ERRATA E4): the paper prints `+ J_φ(…)`;
/// substituting into (53) shows only `−` yields (55). `work` is an n-vector
/// of scratch (its contents are not read).
///
/// # Errors
/// [`ControlError::Argument`] for an argument whose size does not match the
/// projector or a non-finite input.
#[allow(clippy::too_many_arguments)]
pub fn null_space_input(
    projector: MatRef<'_, f64>,
    j_phi: MatRef<'_, f64>,
    dg: ColRef<'_, f64>,
    p: ColRef<'_, f64>,
    z: ColRef<'_, f64>,
    g_minus_dtheta: ColRef<'_, f64>,
    gains: &Gains,
    work: ColMut<'_, f64>,
    phi_n: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let n = projector.nrows();
    check_mat("projector", projector, n, n)?;
    check_mat("J_phi", j_phi, n, n)?;
    check_col("dg", dg, n)?;
    check_col("p", p, n)?;
    check_col("z", z, n)?;
    check_col("g_minus_dtheta", g_minus_dtheta, n)?;
    check_shape("work", work.nrows(), 1, n, 1)?;
    check_shape("phi_n output", phi_n.nrows(), 1, n, 1)?;
    kernels::null_space_input(
        projector,
        j_phi,
        dg,
        p,
        z,
        g_minus_dtheta,
        gains,
        work,
        phi_n,
    )
}

/// The arithmetic of the public functions above, for arguments already
/// checked (see [`crate::task_space`]'s kernels).
pub(crate) mod kernels {
    use crate::{ControlError, Gains};
    use faer::reborrow::{Reborrow, ReborrowMut};
    use faer::{ColMut, ColRef, MatRef};
    use selfmotion_linalg::dense::gemv;

    /// [`super::null_space_error`], eq. (49).
    pub(crate) fn null_space_error(
        projector: MatRef<'_, f64>,
        g_minus_dtheta: ColRef<'_, f64>,
        de_n: ColMut<'_, f64>,
    ) -> Result<(), ControlError> {
        gemv(de_n, 0.0, projector, g_minus_dtheta, 1.0)?;
        Ok(())
    }

    /// [`super::null_space_auxiliary_error`], eq. (52).
    pub(crate) fn null_space_auxiliary_error(
        de_n: ColRef<'_, f64>,
        projector: MatRef<'_, f64>,
        z: ColRef<'_, f64>,
        gains: &Gains,
        mut p: ColMut<'_, f64>,
    ) -> Result<(), ControlError> {
        p.copy_from(de_n);
        gemv(p, 1.0, projector, z, -1.0 / gains.alpha())?;
        Ok(())
    }

    /// [`super::null_space_input`], eq. (54) with ERRATA E4's sign.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn null_space_input(
        projector: MatRef<'_, f64>,
        j_phi: MatRef<'_, f64>,
        dg: ColRef<'_, f64>,
        p: ColRef<'_, f64>,
        z: ColRef<'_, f64>,
        g_minus_dtheta: ColRef<'_, f64>,
        gains: &Gains,
        mut work: ColMut<'_, f64>,
        mut phi_n: ColMut<'_, f64>,
    ) -> Result<(), ControlError> {
        let (k_n, alpha) = (gains.k_n(), gains.alpha());
        for i in 0..work.nrows() {
            work[i] = dg[i] + k_n * p[i] + z[i];
        }
        gemv(phi_n.rb_mut(), 0.0, projector, work.rb(), 1.0)?;
        for i in 0..work.nrows() {
            work[i] = g_minus_dtheta[i] - z[i] / alpha;
        }
        gemv(phi_n, 1.0, j_phi, work.rb(), -1.0)?;
        Ok(())
    }
}
