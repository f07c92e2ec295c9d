//! Null-space law, section 5: `ė_N` (49), `p` (52) and `φ_N` (54, sign per ERRATA E4).

use crate::ControlError;
use faer::reborrow::{Reborrow, ReborrowMut};
use faer::{ColMut, ColRef, MatRef};
use selfmotion_linalg::check::check_col;
use selfmotion_linalg::dense::gemv;

/// Null-space velocity error `ė_N = (I − J⁺J)(g − θ̇)`, eq. (49).
///
/// `g_minus_dtheta` is `g − θ̇` (n), `projector` is `I − J⁺J` (n×n).
///
/// # Errors
/// [`ControlError::Argument`] for a vector or matrix whose size does not
/// match the others.
pub fn null_space_error(
    projector: MatRef<'_, f64>,
    g_minus_dtheta: ColRef<'_, f64>,
    de_n: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    gemv(de_n, 0.0, projector, g_minus_dtheta, 1.0)?;
    Ok(())
}

/// Auxiliary null-space error `p = ė_N − (1/α)(I − J⁺J) z`, eq. (52); under the
/// law (54) it obeys `ṗ = −k_n (I − J⁺J) p − J⁺J̇ p` (55), so `‖p‖` decays as
/// `e^{−k_n t}` (D4–D5; ERRATA E5: for the norm, not the vector).
///
/// # Errors
/// [`ControlError::Argument`] for a vector or matrix whose size does not
/// match the others.
pub fn null_space_auxiliary_error(
    de_n: ColRef<'_, f64>,
    projector: MatRef<'_, f64>,
    z: ColRef<'_, f64>,
    alpha: f64,
    mut p: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    check_col("de_n", de_n, p.nrows())?;
    p.copy_from(de_n);
    gemv(p, 1.0, projector, z, -1.0 / alpha)?;
    Ok(())
}

/// Null-space input `φ_N = (I − J⁺J)(ġ + k_n p + z) − J_φ (g − θ̇ − z/α)`, eq. (54).
///
/// Departs from the printed paper (ERRATA E4): the paper prints `+ J_φ(…)`;
/// substituting into (53) shows only `−` yields (55). `work` is an n-vector
/// of scratch.
///
/// # Errors
/// [`ControlError::Argument`] for a vector or matrix whose size does not
/// match the others.
pub fn null_space_input(
    projector: MatRef<'_, f64>,
    j_phi: MatRef<'_, f64>,
    dg: ColRef<'_, f64>,
    p: ColRef<'_, f64>,
    z: ColRef<'_, f64>,
    g_minus_dtheta: ColRef<'_, f64>,
    k_n: f64,
    alpha: f64,
    mut work: ColMut<'_, f64>,
    mut phi_n: ColMut<'_, f64>,
) -> Result<(), ControlError> {
    let n = work.nrows();
    check_col("dg", dg, n)?;
    check_col("p", p, n)?;
    check_col("z", z, n)?;
    check_col("g_minus_dtheta", g_minus_dtheta, n)?;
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
