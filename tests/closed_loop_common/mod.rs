//! Residuals of the closed loop's exact identities (ERRATA, "Exact
//! identities") measured on a [`Recording`], shared by the
//! `closed_loop_identities_*` tests.
//!
//! # Tolerance rule
//! The runs use Dormand–Prince 5(4) with `RTOL`, `ATOL`: each accepted step's
//! local error is kept below `RTOL·|y| + ATOL` per state entry. The
//! identities are conservation and decay laws the integrator does not see, so
//! their residuals are global errors, bounded by the sum of the local errors
//! of the steps taken when the flow does not amplify them. A residual of a
//! signal of scale `S` (the largest magnitude, over the run, of the terms it
//! is made of) is therefore accepted up to `N · (RTOL·S + ATOL)`, with `N`
//! the run's number of accepted steps ([`tolerance`]). Measured residuals lie
//! 3–5 orders below that bound; a wrong derivative gives residuals of the
//! signal's own size.

use selfmotion::sim::{Dopri5Options, Recording, Table};

/// Relative tolerance of every identity run.
pub const RTOL: f64 = 1e-9;
/// Absolute tolerance of every identity run.
pub const ATOL: f64 = 1e-11;

/// The integrator options of every identity run.
pub fn options() -> Dopri5Options {
    Dopri5Options {
        rtol: RTOL,
        atol: ATOL,
        ..Default::default()
    }
}

/// The accepted residual of a signal of scale `scale` in `recording` (module
/// docs): accepted steps × (RTOL · scale + ATOL).
pub fn tolerance(recording: &Recording, scale: f64) -> f64 {
    recording.stats.accepted_steps as f64 * (RTOL * scale + ATOL)
}

/// A column of the table (panics with its name if missing: a test bug).
pub fn column(table: &Table, name: &str) -> Vec<f64> {
    table
        .column(name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// Columns `{name}1 … {name}k`, one vector per sample.
pub fn vectors(table: &Table, name: &str, k: usize) -> Vec<Vec<f64>> {
    let cols: Vec<Vec<f64>> = (1..=k)
        .map(|i| column(table, &format!("{name}{i}")))
        .collect();
    (0..table.rows().len())
        .map(|s| cols.iter().map(|c| c[s]).collect())
        .collect()
}

fn max_abs(values: impl IntoIterator<Item = f64>) -> f64 {
    values.into_iter().fold(0.0, |a, v| a.max(v.abs()))
}

/// Prints a residual with its bound and asserts it.
fn check(label: &str, identity: &str, recording: &Recording, residual: f64, scale: f64) {
    let bound = tolerance(recording, scale);
    eprintln!(
        "{identity} [{label}]: residual {residual:.2e}, scale {scale:.2e}, bound {bound:.2e}"
    );
    assert!(
        residual <= bound,
        "{identity} [{label}]: residual {residual:e} > bound {bound:e}"
    );
}

/// (A3) `τ_f = Y_f φ`: `max_t ‖τ_f − Y_f φ‖` (the `filter_identity` column),
/// scale `max_t |τᵢ|` (n joints).
pub fn assert_filter_identity(label: &str, recording: &Recording, n: usize) {
    let table = &recording.table;
    let residual = max_abs(column(table, "filter_identity"));
    let scale = max_abs(vectors(table, "tau", n).into_iter().flatten());
    check(label, "(A3) tau_f = Y_f phi", recording, residual, scale);
}

/// (44)/(45) `y(t) = y(t0) e^{−σ2 (t−t0)}`: `max_t ‖y(t) − y(t0) e^{−σ2 (t−t0)}‖`
/// (m task coordinates), scale `max(‖y(t0)‖, max_t ‖z‖)` (z enters `y`).
pub fn assert_y_decay(label: &str, recording: &Recording, m: usize, sigma2: f64) {
    let table = &recording.table;
    let t = column(table, "t");
    let y = vectors(table, "y", m);
    let residual = max_abs(t.iter().zip(&y).map(|(&ts, ys)| {
        let decay = (-sigma2 * (ts - t[0])).exp();
        ys.iter()
            .zip(&y[0])
            .map(|(a, b)| (a - b * decay).powi(2))
            .sum::<f64>()
            .sqrt()
    }));
    let y0 = y[0].iter().map(|v| v * v).sum::<f64>().sqrt();
    let scale = y0.max(max_abs(column(table, "z_norm")));
    check(label, "(44)/(45) y decay", recording, residual, scale);
}

/// (55)/(D5) `‖p(t)‖ = ‖p(t0)‖ e^{−k_n (t−t0)}`: `max_t |‖p(t)‖ − ‖p(t0)‖ e^{−k_n (t−t0)}|`,
/// scale `max(‖p(t0)‖, max_t ‖z‖)`. Returns `‖p(t0)‖`.
pub fn assert_p_decay(label: &str, recording: &Recording, k_n: f64) -> f64 {
    let table = &recording.table;
    let t = column(table, "t");
    let p = column(table, "p_norm");
    let residual = max_abs(
        t.iter()
            .zip(&p)
            .map(|(&ts, &ps)| ps - p[0] * (-k_n * (ts - t[0])).exp()),
    );
    let scale = p[0].max(max_abs(column(table, "z_norm")));
    check(label, "(55)/(D5) |p| decay", recording, residual, scale);
    p[0]
}

/// (C3) `V1(a) − V1(t) = ½ (∫zᵀz(t) − ∫zᵀz(a))` on each maximal stretch of
/// samples over which the projection never acted (`a` its first sample), scale
/// `max(V1(t0), ½ ∫zᵀz(end))`. Returns the longest stretch (s).
///
/// A stretch is read off `int_projection = ∫ c dt`, which is integrated with
/// the loop: it is unchanged from `a` to `t` exactly when the boundary-layer
/// weight `c` was zero throughout, between samples included (on the paper's
/// arm the projection acts in bursts of a few ms that the samples miss).
pub fn assert_lyapunov_balance(label: &str, recording: &Recording) -> f64 {
    let table = &recording.table;
    let t = column(table, "t");
    let v1 = column(table, "v1");
    let int = column(table, "int_zz");
    let acted = column(table, "int_projection");
    let (mut residual, mut longest) = (0.0_f64, 0.0_f64);
    let mut start: Option<usize> = None;
    for s in 0..t.len() {
        let a = *start.get_or_insert(s);
        if acted[s] != acted[a] {
            start = Some(s);
            continue;
        }
        let r = v1[a] - v1[s] - 0.5 * (int[s] - int[a]);
        residual = residual.max(r.abs());
        longest = longest.max(t[s] - t[a]);
    }
    let scale = v1[0].max(0.5 * int[int.len() - 1]);
    eprintln!("(C3) [{label}]: longest inactive stretch {longest:.3} s");
    check(label, "(C3) V1 balance", recording, residual, scale);
    longest
}
