//! One row of the validation tables: what a run did.

use crate::signals::Signals;
use selfmotion_sim::Table;

/// The table's header after the rung and plant columns.
pub const HEADER: &str = "t end (s) | max ‖e‖ (mm) | final ‖e‖ (mm) | inside limits | peak applied τ (N·m) | min λ(M̂) | min h(φ̂) | run";

/// The row of the table's columns after [`HEADER`]'s first two: end time,
/// largest and final tracking error, the share of rows with every joint
/// strictly inside its limits, the peak applied torque
/// ([`Signals::torque`]), the smallest eigenvalue of M̂ and the smallest
/// value of the admissible set's function h (φ̂ is admissible where h ≥ 0;
/// a continuous run's h is that to the integrator's tolerance), and how the
/// run ended.
pub fn summarize(table: &Table, signals: &Signals, failure: Option<String>) -> String {
    let col = |name: &str| table.index(name).expect("a recorded column");
    let (eig, con) = (col("mhat_min_eig"), col("constraint"));
    let rows = table.rows();
    let max_e = signals.error.iter().copied().fold(0.0, f64::max);
    let final_e = signals.error.last().copied().unwrap_or(f64::NAN);
    let inside =
        signals.margin.iter().filter(|&&m| m > 0.0).count() as f64 / rows.len().max(1) as f64;
    let peak = signals.torque.iter().copied().fold(0.0, f64::max);
    let smallest = |k: usize| rows.iter().map(|r| r[k]).fold(f64::INFINITY, f64::min);
    let t_end = rows.last().map_or(0.0, |r| r[0]);
    format!(
        "{:.2} | {:.2} | {:.2} | {:.1} % | {:.1} | {:.2e} | {:.1e} | {}",
        t_end,
        1e3 * max_e,
        1e3 * final_e,
        100.0 * inside,
        peak,
        smallest(eig),
        smallest(con),
        failure.unwrap_or_else(|| "completed".into())
    )
}
