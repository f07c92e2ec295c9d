//! The sampled-data loop on the Panda (the demo's scenario: p = 77, the
//! joint-limit sub-task, Γ(t0) = 0.02·I), where the estimate spends most of
//! the run on the admissible set's boundary (from t ≈ 0.13 s on): at a short
//! period the sampled loop must follow the continuous one there too, which
//! it does only if a discrete step that leaves the set is returned to the
//! boundary, so that φ̂ slides along it as the continuous projection makes
//! it do. Cutting such a step back along itself stops φ̂ on the boundary, and
//! the sampled loop then converged to another closed loop than the
//! continuous one (‖e‖ 9.5 % larger at 0.4 s at every period from 0.1 to
//! 1 ms, measured) and diverged at 0.40 s.

use selfmotion::sim::{ChainScenario, Dopri5Options, RobotSource, simulate, simulate_sampled};

const T1: f64 = 0.5;
const PERIOD: f64 = 1e-4;
/// Comparison instants (s).
const EVERY: f64 = 0.1;

fn scenario() -> ChainScenario {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/robots/panda.urdf");
    ChainScenario::panda(RobotSource::File(urdf.into()), 2.0, 0.02).unwrap()
}

fn options() -> Dopri5Options {
    Dopri5Options {
        rtol: 1e-9,
        atol: 1e-11,
        ..Default::default()
    }
}

/// `(t, ‖e‖)` at the multiples of [`EVERY`] in a recorded table.
fn tracking_error(table: &selfmotion::sim::Table) -> Vec<(f64, f64)> {
    let e = table.index("e1").unwrap();
    table
        .rows()
        .iter()
        .filter(|row| {
            let k = (row[0] / EVERY).round();
            k >= 1.0 && (row[0] - k * EVERY).abs() < 1e-9
        })
        .map(|row| {
            (
                row[0],
                (0..3).map(|i| row[e + i].powi(2)).sum::<f64>().sqrt(),
            )
        })
        .collect()
}

#[test]
fn panda_sampled_loop_follows_the_continuous_loop_on_the_boundary() {
    let (mut continuous, y0) = scenario().build().unwrap();
    let reference = simulate(&mut continuous, &y0, 0.0, T1, EVERY, options()).unwrap();
    assert!(reference.completed(), "{:?}", reference.failure);
    let reference = tracking_error(&reference.table);

    let (closed_loop, y0) = scenario().build().unwrap();
    let mut parts = closed_loop.into_sampled(0.0, &y0, options()).unwrap();
    let run = simulate_sampled(
        &mut parts.plant,
        &mut parts.controller,
        &parts.trajectory,
        T1,
        PERIOD,
        Some(parts.truth.as_ref()),
    )
    .unwrap();
    assert!(run.completed(), "{:?}", run.failure);
    let on_boundary = parts.controller.boundary_cuts();
    // The estimate meets the boundary in most periods after t ≈ 0.13 s.
    assert!(on_boundary > 1000, "{on_boundary} steps met the boundary");
    let sampled = tracking_error(&run.table);
    assert_eq!(sampled.len(), reference.len());
    for ((t, a), (_, b)) in sampled.iter().zip(&reference) {
        let relative = (a - b).abs() / b;
        eprintln!("t = {t:.1} s: ‖e‖ sampled {a:.4e}, continuous {b:.4e} ({relative:.2e})");
        // Measured: at most 1.4e-3 (0.3 s); the cut-only update gave 0.095.
        assert!(relative < 1e-2, "t = {t} s: {a} against {b}");
    }
}
