//! Filtered regression matrix, eq. (31), in the α-consistent form of ERRATA E2.
//!
//! Eq. (31) defines `Y_f` (n×p) by `Ẏ_f = −α Y_f + α Y(θ, θ̇, θ̈)`, `Y_f(t0) = 0`,
//! which needs the unmeasured `θ̈`. With `Y(θ,θ̇,θ̈) = Y_M(θ,θ̈) + Y_N(θ,θ̇)` and
//! `d/dt Y_M(θ, θ̇) = Y_Ṁ(θ,θ̇,θ̇) + Y_M(θ,θ̈)`, the filter is realised with a state
//! `P` (n×p) as
//!
//! ```text
//! Y_f   = α (P + Y_M(θ, θ̇))
//! Ṗ     = −Y_f − Y_Ṁ(θ, θ̇, θ̇) + Y_N(θ, θ̇)
//! P(t0) = −Y_M(θ(t0), θ̇(t0))                      so Y_f(t0) = 0,
//! ```
//!
//! since then `Ẏ_f = α(Ṗ + Y_Ṁ(θ,θ̇,θ̇) + Y_M(θ,θ̈)) = −α Y_f + α Y`.
//!
//! **Departure from the printed paper (ERRATA E2).** Appendix B, eqs. (B2)–(B4),
//! sets `Y_f = P + B θ̇` and `Ṗ = −α Y_f − Ḃ θ̇ + A`, which gives
//! `Ẏ_f = −α Y_f + Y`: eq. (31) only for `α = 1`. For any other `α` the filtered
//! torque (32), which carries the `α`, no longer equals `Y_f φ` (A3) and the
//! prediction error (34) is wrong. The form above is right for every `α > 0` and
//! agrees with Appendix B at `α = 1` (the paper's run).

use faer::reborrow::ReborrowMut;
use faer::{MatMut, MatRef};

/// Initial filter state, from eq. (31)'s `Y_f(t0) = 0` (ERRATA E2):
/// `P(t0) = −Y_M(θ(t0), θ̇(t0))`, all n×p.
pub(crate) fn initial_filter_state(y_m0: MatRef<'_, f64>, mut p0: MatMut<'_, f64>) {
    for j in 0..y_m0.ncols() {
        for i in 0..y_m0.nrows() {
            p0[(i, j)] = -y_m0[(i, j)];
        }
    }
}

/// Filtered regressor, eq. (31) (ERRATA E2): `Y_f = α (P + Y_M(θ, θ̇))`, n×p.
pub(crate) fn filtered_regressor(
    alpha: f64,
    p: MatRef<'_, f64>,
    y_m: MatRef<'_, f64>,
    mut y_f: MatMut<'_, f64>,
) {
    for j in 0..p.ncols() {
        let out = y_f.rb_mut().col_mut(j).iter_mut();
        for (o, (p_ij, y_ij)) in out.zip(p.col(j).iter().zip(y_m.col(j).iter())) {
            *o = alpha * (p_ij + y_ij);
        }
    }
}

/// Filter state rate, eq. (31) (ERRATA E2): `Ṗ = −Y_f − Y_Ṁ(θ,θ̇,θ̇) + Y_N(θ,θ̇)`, n×p, per second.
pub(crate) fn filter_state_rate(
    y_f: MatRef<'_, f64>,
    y_mdot: MatRef<'_, f64>,
    y_n: MatRef<'_, f64>,
    mut p_dot: MatMut<'_, f64>,
) {
    for j in 0..y_f.ncols() {
        let out = p_dot.rb_mut().col_mut(j).iter_mut();
        let terms = y_f.col(j).iter().zip(y_mdot.col(j).iter());
        for (o, ((f, d), n)) in out.zip(terms.zip(y_n.col(j).iter())) {
            *o = -f - d + n;
        }
    }
}
