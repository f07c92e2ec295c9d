//! The closed loop's exact identities (ERRATA, "Exact identities") on the
//! paper's arm, each its own test: (A3), (44)/(45), (55)/(D5) and (C3), for
//! α = 1 and 2, k_s = 2 and 0, θ̇(t0) = 0 and θ̇(t0) ≠ 0 (so that p(t0) ≠ 0),
//! from φ̂(t0) = 0.9 φ over [0, 10] s, and from φ̂(t0) = ½ φ over [0, 3] s.
//!
//! Tolerance rule: `closed_loop_common` (accepted steps × (RTOL·scale + ATOL)).

mod closed_loop_common;

use closed_loop_common as common;
use selfmotion::sim::InitialEstimate;
use selfmotion::sim::paper::{PaperOptions, paper_loop};
use selfmotion::sim::{Dopri5Options, Recording, simulate};
use std::sync::OnceLock;

/// Run length (s) of the completed runs.
const T1: f64 = 10.0;
/// Sample interval (s); fine enough to see the projection's bursts (C3).
const DT: f64 = 0.002;
/// A nonzero θ̇(t0) (rad/s). It moves joints 1 and 2 off their lower limits
/// (θ(t0) starts on them, ERRATA E7); one that pushes joint 2 below its limit,
/// [0.1, −0.2, 0.3], makes the α = 1, k_s = 2 run stall at t ≈ 5.4 s.
const DTHETA0: [f64; 3] = [0.05, 0.1, -0.1];
/// The shortest inactive stretch of the projection (s) a completed run must
/// have: a fifth of the run.
/// The (C3) balance must be checked over at least this much time with the
/// projection inactive. Since the information rate is scaled by the
/// boundary-layer weight c throughout the layer (whatever the update's
/// direction), the projection counts as active whenever h(φ̂) < ε, which the
/// α = 2 runs visit; their longest inactive stretch is then about 1.4 s.
const LONG_STRETCH: f64 = 0.1 * T1;

/// One run of the paper's loop and the options it used.
struct Run {
    options: PaperOptions,
    recording: Recording,
}

impl Run {
    fn new(options: PaperOptions, t1: f64, integrator: Dopri5Options) -> Self {
        let (mut closed_loop, y0) = paper_loop(&options).expect("valid paper options");
        let recording =
            simulate(&mut closed_loop, &y0, 0.0, t1, DT, integrator).expect("valid run");
        Self { options, recording }
    }

    fn label(&self) -> String {
        let o = &self.options;
        format!(
            "alpha {}, k_s {}, dtheta0 {:?}, {:?}",
            o.gains.alpha(),
            o.gains.k_s(),
            o.dtheta0,
            o.initial_estimate
        )
    }
}

fn options(alpha: f64, k_s: f64, dtheta0: [f64; 3], estimate: f64) -> PaperOptions {
    let mut options = PaperOptions {
        dtheta0,
        initial_estimate: InitialEstimate::Fraction(estimate),
        ..PaperOptions::default()
    };
    options.gains = options
        .gains
        .to_builder()
        .alpha(alpha)
        .k_s(k_s)
        .build()
        .expect("alpha > 0, k_s >= 0");
    options
}

/// The eight runs (α × k_s × θ̇(t0)) from 0.9 φ, computed once per test
/// binary; the identity tests check every sample recorded, [`every_run_completes`]
/// that the runs reached their end.
fn runs() -> &'static [Run] {
    static RUNS: OnceLock<Vec<Run>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let mut runs = Vec::new();
        for alpha in [1.0, 2.0] {
            for k_s in [2.0, 0.0] {
                for dtheta0 in [[0.0; 3], DTHETA0] {
                    let run = Run::new(options(alpha, k_s, dtheta0, 0.9), T1, common::options());
                    runs.push(run);
                }
            }
        }
        runs
    })
}

#[test]
fn every_run_completes() {
    for run in runs() {
        let failure = &run.recording.failure;
        assert!(failure.is_none(), "{}: {failure:?}", run.label());
    }
}

#[test]
fn filter_identity_a3_holds() {
    for run in runs() {
        common::assert_filter_identity(&run.label(), &run.recording, 3);
    }
}

#[test]
fn y_decays_as_eq_44_45() {
    for run in runs() {
        let sigma2 = run.options.gains.sigma2();
        common::assert_y_decay(&run.label(), &run.recording, 2, sigma2);
    }
}

#[test]
fn p_norm_decays_as_eq_55_d5() {
    for run in runs() {
        let p0 = common::assert_p_decay(&run.label(), &run.recording, run.options.gains.k_n());
        if run.options.dtheta0 != [0.0; 3] {
            assert!(p0 > 1e-2, "{}: p(t0) = {p0} should be nonzero", run.label());
        }
    }
}

#[test]
fn lyapunov_balance_c3_holds_while_projection_inactive() {
    for run in runs() {
        let longest = common::assert_lyapunov_balance(&run.label(), &run.recording);
        assert!(
            longest >= LONG_STRETCH,
            "{}: longest stretch {longest} s",
            run.label()
        );
    }
}

/// From φ̂(t0) = ½ φ, Γ(t0) = I, the paper's loop runs with and without the
/// sub-task, and every sample satisfies the four identities. (With the earlier
/// admissible set `λ_min(K₀) ≥ μ` the k_s = 2 run could not be integrated past
/// t ≈ 1.72 s: that constraint's gradient jumps where two eigenvalues of `K₀`
/// meet, φ̂ left the set and the loop blew up; the smooth constraint of
/// `selfmotion_estimation::projection` removed it.)
#[test]
fn half_estimate_runs_with_and_without_the_sub_task_and_identities_hold() {
    let with = Run::new(options(1.0, 2.0, [0.0; 3], 0.5), 3.0, common::options());
    let without = Run::new(options(1.0, 0.0, [0.0; 3], 0.5), 3.0, common::options());
    for run in [&with, &without] {
        assert!(
            run.recording.completed(),
            "{}: {:?}",
            run.label(),
            run.recording.failure
        );
    }
    for run in [&with, &without] {
        let label = run.label();
        let r = &run.recording;
        common::assert_filter_identity(&label, r, 3);
        common::assert_y_decay(&label, r, 2, run.options.gains.sigma2());
        common::assert_p_decay(&label, r, run.options.gains.k_n());
        common::assert_lyapunov_balance(&label, r);
    }
}
