//! The paper's closed loop with the least-squares gain in each of its three
//! forms (information (47), covariance (48), square root `Γ = SSᵀ`;
//! `selfmotion_estimation::Update`): the same run from φ̂(t0) = ½φ,
//! Γ(t0) = I over [0, 3] s (through the stiff phase of the reproduction at
//! t ≈ 1.7 s), every identity holding in every form, and the three runs
//! agreeing to the integrator's tolerance.
//!
//! Tolerance rule: `closed_loop_common` (accepted steps × (RTOL·scale + ATOL)).

mod closed_loop_common;

use closed_loop_common as common;
use selfmotion::estimation::Update;
use selfmotion::sim::paper::{PaperOptions, paper_loop};
use selfmotion::sim::{Recording, simulate};

/// Run length (s).
const T1: f64 = 3.0;
/// Sample interval (s).
const DT: f64 = 0.002;

fn run(update: Update) -> Recording {
    let options = PaperOptions {
        update,
        ..PaperOptions::default()
    };
    let (mut closed_loop, y0) = paper_loop(&options).expect("valid paper options");
    let recording = simulate(&mut closed_loop, &y0, 0.0, T1, DT, common::options()).expect("run");
    assert!(recording.completed(), "{update:?}: {:?}", recording.failure);
    recording
}

/// Largest difference between two runs' columns `{name}1..{name}k` over
/// their common samples, and the largest magnitude of the first.
fn gap(a: &Recording, b: &Recording, name: &str, k: usize) -> (f64, f64) {
    let (va, vb) = (
        common::vectors(&a.table, name, k),
        common::vectors(&b.table, name, k),
    );
    assert_eq!(va.len(), vb.len(), "{name}: the runs sample the same times");
    let mut largest = (0.0_f64, 0.0_f64);
    for (x, y) in va.iter().zip(&vb) {
        for (xi, yi) in x.iter().zip(y) {
            largest.0 = largest.0.max((xi - yi).abs());
            largest.1 = largest.1.max(xi.abs());
        }
    }
    largest
}

#[test]
fn the_three_gain_forms_run_the_same_loop_and_keep_the_identities() {
    let information = run(Update::LeastSquares);
    for update in [
        Update::LeastSquaresCovariance,
        Update::LeastSquaresSquareRoot,
    ] {
        let other = run(update);
        let label = format!("{update:?}");
        common::assert_filter_identity(&label, &other, 3);
        common::assert_y_decay(&label, &other, 2, PaperOptions::default().gains.sigma2());
        common::assert_p_decay(&label, &other, PaperOptions::default().gains.k_n());
        common::assert_lyapunov_balance(&label, &other);
        // The two runs are two integrations of one ODE (in other
        // coordinates for the gain): they agree to the tolerance of the
        // longer one.
        let steps = information
            .stats
            .accepted_steps
            .max(other.stats.accepted_steps) as f64;
        for (name, k) in [("theta", 3), ("phi_hat", 9)] {
            let (difference, scale) = gap(&information, &other, name, k);
            let bound = steps * (common::RTOL * scale + common::ATOL);
            eprintln!(
                "{label}: {name} differs from the information form's by {difference:.2e} (bound {bound:.2e}; {} against {} steps)",
                other.stats.accepted_steps, information.stats.accepted_steps
            );
            assert!(
                difference <= bound,
                "{label}: {name} {difference:e} > {bound:e}"
            );
        }
    }
}
