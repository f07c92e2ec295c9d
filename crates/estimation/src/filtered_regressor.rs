//! Filtered regression matrix, eq. (31), in the α-consistent form of ERRATA E2 (documented on [`crate::Estimator`]).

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
    if let (Some(p), Some(y_m), Some(mut y_f)) = (
        p.try_as_col_major(),
        y_m.try_as_col_major(),
        y_f.rb_mut().try_as_col_major_mut(),
    ) {
        for j in 0..p.ncols() {
            let (p, y) = (p.col(j).as_slice(), y_m.col(j).as_slice());
            for (o, (p_ij, y_ij)) in y_f
                .rb_mut()
                .col_mut(j)
                .as_slice_mut()
                .iter_mut()
                .zip(p.iter().zip(y))
            {
                *o = alpha * (p_ij + y_ij);
            }
        }
        return;
    }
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
    if let (Some(y_f), Some(y_mdot), Some(y_n), Some(mut p_dot)) = (
        y_f.try_as_col_major(),
        y_mdot.try_as_col_major(),
        y_n.try_as_col_major(),
        p_dot.rb_mut().try_as_col_major_mut(),
    ) {
        for j in 0..y_f.ncols() {
            let terms = y_f.col(j).as_slice().iter().zip(y_mdot.col(j).as_slice());
            let out = p_dot.rb_mut().col_mut(j).as_slice_mut();
            for (o, ((f, d), n)) in out.iter_mut().zip(terms.zip(y_n.col(j).as_slice())) {
                *o = -f - d + n;
            }
        }
        return;
    }
    for j in 0..y_f.ncols() {
        let out = p_dot.rb_mut().col_mut(j).iter_mut();
        let terms = y_f.col(j).iter().zip(y_mdot.col(j).iter());
        for (o, ((f, d), n)) in out.zip(terms.zip(y_n.col(j).iter())) {
            *o = -f - d + n;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::Mat;

    /// The slice path (column-major views) and the general one (the same
    /// matrices held transposed) give the same bits, and the formulas of
    /// eq. (31) entry by entry.
    #[test]
    fn slice_and_strided_paths_agree() {
        let (n, p) = (3, 5);
        let entry = |seed: f64| {
            Mat::from_fn(n, p, move |i, j| {
                (seed + i as f64 * 0.7 - j as f64 * 0.3).sin()
            })
        };
        let (state, y_m, y_mdot, y_n) = (entry(0.1), entry(1.3), entry(2.9), entry(-0.4));
        let alpha = 1.7;
        let mut y_f = Mat::zeros(n, p);
        filtered_regressor(alpha, state.as_ref(), y_m.as_ref(), y_f.as_mut());
        let mut p_dot = Mat::zeros(n, p);
        filter_state_rate(y_f.as_ref(), y_mdot.as_ref(), y_n.as_ref(), p_dot.as_mut());

        let t = |m: &Mat<f64>| m.transpose().to_owned();
        let (state_t, y_m_t, y_mdot_t, y_n_t) = (t(&state), t(&y_m), t(&y_mdot), t(&y_n));
        let mut y_f_t = Mat::zeros(p, n);
        filtered_regressor(
            alpha,
            state_t.transpose(),
            y_m_t.transpose(),
            y_f_t.as_mut().transpose_mut(),
        );
        let mut p_dot_t = Mat::zeros(p, n);
        filter_state_rate(
            y_f_t.transpose(),
            y_mdot_t.transpose(),
            y_n_t.transpose(),
            p_dot_t.as_mut().transpose_mut(),
        );
        assert_eq!(y_f_t.transpose().to_owned(), y_f);
        assert_eq!(p_dot_t.transpose().to_owned(), p_dot);
        for j in 0..p {
            for i in 0..n {
                assert_eq!(y_f[(i, j)], alpha * (state[(i, j)] + y_m[(i, j)]));
                assert_eq!(p_dot[(i, j)], -y_f[(i, j)] - y_mdot[(i, j)] + y_n[(i, j)]);
            }
        }
    }
}
