//! The closed loop's exact identities (ERRATA, "Exact identities") on a
//! 5-link planar arm in the vertical plane (gravity) with the 2-D tip task,
//! built by `PlanarScenario`, each its own test: (A3), (44)/(45), (55)/(D5)
//! and (C3), for α = 1 and 2 and k_s = 2 and 0, from θ̇(t0) ≠ 0 and
//! φ̂(t0) = 0.9 φ over [0, 6] s; plus the scenario's start conditions.
//!
//! Tolerance rule: `closed_loop_common` (accepted steps × (RTOL·scale + ATOL)).

mod closed_loop_common;

use closed_loop_common as common;
use selfmotion::control::Gains;
use selfmotion::estimation::Update;
use selfmotion::kinematics::PlanarTask;
use selfmotion::model::{PlanarLink, Plane};
use selfmotion::sim::InitialEstimate;
use selfmotion::sim::{PlanarScenario, Recording, SineTerm, Trajectory, simulate};
use std::sync::OnceLock;

/// Run length (s) and sample interval (s, fine enough for (C3)'s stretches).
const T1: f64 = 6.0;
const DT: f64 = 0.002;
/// The shortest inactive stretch of the projection (s) each run must have, so
/// that (C3) is checked over a fifth of the run. With the smooth admissible set
/// (`H = 1/tr(K₀⁻¹)`, smaller than `λ_min(K₀)`) the α = 2, k_s = 0 run's
/// longest stretch is 1.39 s (measured), the others 4.3–5.9 s.
const LONG_STRETCH: f64 = 0.2 * T1;

/// Five uniform-density links (m, kg), centre of mass mid-link,
/// `I = m l²/12`, viscous friction 0.1 N·m·s/rad; the vertical plane, g = 9.81
/// m/s²; joints inside limits [0.2, 1.2] rad where β of (66) is O(1), so the
/// sub-task is felt; a reference of two sines around the start tip.
fn scenario(alpha: f64, k_s: f64) -> PlanarScenario {
    let lengths = [0.4, 0.35, 0.3, 0.25, 0.2];
    let masses = [2.0, 1.6, 1.2, 0.8, 0.5];
    let links = lengths
        .iter()
        .zip(masses)
        .map(|(&length, mass)| PlanarLink {
            length,
            mass,
            com: 0.5 * length,
            inertia: mass * length * length / 12.0,
            friction: 0.1,
        })
        .collect();
    let gains = Gains::builder()
        .alpha(alpha)
        .k_s(k_s)
        .build()
        .expect("valid gains");
    let sine = |coordinate, amplitude, frequency, phase| SineTerm {
        coordinate,
        amplitude,
        frequency,
        phase,
    };
    PlanarScenario {
        links,
        plane: Plane::Vertical { gravity: 9.81 },
        task: PlanarTask::Position,
        theta0: vec![0.6, 0.5, 0.5, 0.5, 0.5],
        dtheta0: vec![0.1, -0.1, 0.1, -0.1, 0.1],
        limits_min: vec![0.2; 5],
        limits_max: vec![1.2; 5],
        gains,
        gamma0: 1.0,
        initial_estimate: InitialEstimate::Fraction(0.9),
        // H(φ) = 1/tr(K₀(φ)⁻¹) = 0.00215 for this arm (λ_min(K₀) = 0.00287), so
        // with μ = ε = 5e-4 both φ and 0.9 φ (H = 0.00194) lie in {h ≥ ε}.
        margin: 5e-4,
        boundary_layer: 5e-4,
        update: Update::LeastSquares,
        trajectory: vec![sine(0, 0.05, 0.5, 0.0), sine(1, 0.05, 0.7, 1.0)],
    }
}

/// One run and its gains.
struct Run {
    gains: Gains,
    recording: Recording,
}

impl Run {
    fn label(&self) -> String {
        format!(
            "5-link vertical, alpha {}, k_s {}",
            self.gains.alpha(),
            self.gains.k_s()
        )
    }
}

/// The four runs (α × k_s), computed once per test binary; the identity
/// tests check every sample recorded, [`every_run_completes`] that the runs
/// reached their end.
fn runs() -> &'static [Run] {
    static RUNS: OnceLock<Vec<Run>> = OnceLock::new();
    RUNS.get_or_init(|| {
        let mut runs = Vec::new();
        for alpha in [1.0, 2.0] {
            for k_s in [2.0, 0.0] {
                let s = scenario(alpha, k_s);
                let (mut closed_loop, y0) = s.build().expect("valid scenario");
                let recording = simulate(&mut closed_loop, &y0, 0.0, T1, DT, common::options())
                    .expect("valid run");
                let run = Run {
                    gains: s.gains,
                    recording,
                };
                runs.push(run);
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
        common::assert_filter_identity(&run.label(), &run.recording, 5);
    }
}

#[test]
fn y_decays_as_eq_44_45() {
    for run in runs() {
        common::assert_y_decay(&run.label(), &run.recording, 2, run.gains.sigma2());
    }
}

#[test]
fn p_norm_decays_as_eq_55_d5() {
    for run in runs() {
        let p0 = common::assert_p_decay(&run.label(), &run.recording, run.gains.k_n());
        assert!(p0 > 1e-2, "{}: p(t0) = {p0} should be nonzero", run.label());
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

/// The sub-task is on with k_s = 2: the runs with k_s = 2 and 0 differ (β of
/// (66) is O(1) inside these limits, so g = k_s k_y y_a² ∇β is not negligible).
#[test]
fn sub_task_changes_the_motion() {
    let runs = runs();
    let theta = |run: &Run| common::vectors(&run.recording.table, "theta", 5);
    let (on, off) = (theta(&runs[0]), theta(&runs[1]));
    let gap = on
        .iter()
        .zip(&off)
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max);
    assert!(gap > 1e-2, "joint paths differ by only {gap} rad");
}

/// The built loop starts where the scenario says: θ(t0), θ̇(t0), the reference
/// on the tip (`x_d(t0) = x(θ(t0))`, ERRATA E7, so e(t0) = 0), `∫zᵀz = 0`, and
/// the reference's terms keep their amplitudes and frequencies.
#[test]
fn scenario_starts_on_the_tip() {
    let s = scenario(1.0, 2.0);
    let (closed_loop, y0) = s.build().expect("valid scenario");
    let l = closed_loop.layout();
    assert_eq!(&y0[l.theta()], s.theta0.as_slice());
    assert_eq!(&y0[l.dtheta()], s.dtheta0.as_slice());
    assert_eq!(y0[l.int_zz()], 0.0);
    let row = &runs()[0].recording.table;
    let e = common::vectors(row, "e", 2);
    assert!(e[0].iter().all(|v| v.abs() < 1e-14), "e(t0) = {:?}", e[0]);
    let trajectory = closed_loop.trajectory();
    assert_eq!(trajectory.terms(), s.trajectory.as_slice());
    let (mut x, mut dx, mut ddx) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    trajectory.evaluate(0.0, &mut x, &mut dx, &mut ddx);
    let xd0 = common::vectors(row, "xd", 2);
    let x0 = common::vectors(row, "x", 2);
    for i in 0..2 {
        assert!((x[i] - x0[0][i]).abs() < 1e-14 && (xd0[0][i] - x0[0][i]).abs() < 1e-14);
    }
}

/// Bad inputs come back as errors, never panics.
#[test]
fn scenario_rejects_bad_inputs() {
    let mut s = scenario(1.0, 2.0);
    s.theta0.pop();
    assert!(s.build().is_err(), "short theta0");
    let mut s = scenario(1.0, 2.0);
    s.trajectory[0].coordinate = 2;
    assert!(s.build().is_err(), "sine on a missing coordinate");
    let mut s = scenario(1.0, 2.0);
    s.trajectory[1].amplitude = f64::NAN;
    assert!(s.build().is_err(), "NaN amplitude");
    let mut s = scenario(1.0, 2.0);
    s.initial_estimate = InitialEstimate::Values(vec![1.0; 3]);
    assert!(s.build().is_err(), "estimate of the wrong length");
    let mut s = scenario(1.0, 2.0);
    s.links[2].mass = -1.0;
    assert!(s.build().is_err(), "negative mass");
    let mut s = scenario(1.0, 2.0);
    s.limits_min[0] = -0.2;
    assert!(s.build().is_err(), "limits across zero");
    let mut s = scenario(1.0, 2.0);
    s.gamma0 = f64::NAN;
    assert!(s.build().is_err(), "NaN gamma0");
}
