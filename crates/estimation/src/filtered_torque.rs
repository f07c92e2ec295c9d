//! Filtered control torque, eq. (32): `τ̇_f = −α τ_f + α τ`, `τ_f(t0) = 0`.

use faer::ColRef;

/// Filtered torque rate, eq. (32): writes `τ̇_f = α (τ − τ_f)` (n, N·m/s) into `rate`,
/// from the filter state `τ_f` (n, N·m) and the applied torque `τ` (n, N·m).
pub(crate) fn filtered_torque_rate(
    alpha: f64,
    tau_f: &[f64],
    tau: ColRef<'_, f64>,
    rate: &mut [f64],
) {
    for (i, (r, tf)) in rate.iter_mut().zip(tau_f).enumerate() {
        *r = alpha * (tau[i] - tf);
    }
}
