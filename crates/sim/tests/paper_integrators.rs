//! The paper's closed loop integrated by DOP853 and by DOPRI5 (`simulate_with`,
//! `simulate`): the two recordings agree to the integrator tolerance.

use selfmotion_sim::paper::{PaperOptions, paper_loop};
use selfmotion_sim::{
    AdaptiveOptions, Dop853, InitialEstimate, Recording, SimError, simulate, simulate_with,
};

/// The benchmark's loop: from φ̂(t0) = 0.9 φ (the protocol's ½ φ leaves the
/// admissible region at t ≈ 1.7 s, docs/reproduction/report.md).
fn paper() -> PaperOptions {
    PaperOptions {
        initial_estimate: InitialEstimate::Fraction(0.9),
        ..PaperOptions::default()
    }
}

fn options(rtol: f64) -> AdaptiveOptions {
    // The reproduction's setting: atol = 1e-3 rtol.
    AdaptiveOptions {
        rtol,
        atol: 1e-3 * rtol,
        ..Default::default()
    }
}

fn dop853(rtol: f64, t1: f64) -> Recording {
    let (mut cl, y0) = paper_loop(&paper()).unwrap();
    let mut solver = Dop853::new(y0.len(), options(rtol)).unwrap();
    simulate_with(&mut cl, &mut solver, &y0, 0.0, t1, 0.01).unwrap()
}

fn dopri5(rtol: f64, t1: f64) -> Recording {
    let (mut cl, y0) = paper_loop(&paper()).unwrap();
    simulate(&mut cl, &y0, 0.0, t1, 0.01, options(rtol)).unwrap()
}

/// The integrated columns of a recording: joint angles and rates, the
/// estimate and the two integrals.
const STATE: [&str; 5] = ["theta", "dtheta", "phi_hat", "int_zz", "int_projection"];

/// Largest `|a − b| / (1 + |b|)` over every sample of the [`STATE`] columns.
fn distance(a: &Recording, b: &Recording) -> f64 {
    assert_eq!(a.table.rows().len(), b.table.rows().len());
    let columns = a.table.columns();
    let state: Vec<usize> = (0..columns.len())
        .filter(|&j| {
            let base = columns[j].trim_end_matches(|c: char| c.is_ascii_digit());
            STATE.contains(&base)
        })
        .collect();
    assert_eq!(state.len(), 3 + 3 + 9 + 2);
    a.table
        .rows()
        .iter()
        .zip(b.table.rows())
        .flat_map(|(ra, rb)| {
            state
                .iter()
                .map(|&j| (ra[j] - rb[j]).abs() / (1.0 + rb[j].abs()))
        })
        .fold(0.0, f64::max)
}

/// The reproduction's bound on the global error of a stable loop,
/// `IDENTITY_FACTOR · rtol` (xtask/src/reproduce/runs.rs): each step's local
/// error is kept below the tolerance, and over a run it grows by a modest factor.
const GLOBAL_FACTOR: f64 = 1e3;

#[test]
fn dop853_and_dopri5_agree_to_the_tolerance_on_the_paper_loop() {
    let rtol = 1e-10;
    let (a, b) = (dop853(rtol, 2.0), dopri5(rtol, 2.0));
    assert!(a.completed() && b.completed());
    assert_eq!(a.table.rows().len(), 201);
    // Each within the bound of a reference a thousand times tighter.
    let reference = dop853(1e-3 * rtol, 2.0);
    for (name, d) in [
        ("DOP853 vs DOPRI5", distance(&a, &b)),
        ("DOP853 vs reference", distance(&a, &reference)),
        ("DOPRI5 vs reference", distance(&b, &reference)),
    ] {
        assert!(d <= GLOBAL_FACTOR * rtol, "{name}: {d:e} (rtol {rtol:e})");
    }
    // The 8th-order pair needs fewer evaluations at this tolerance.
    let (na, nb) = (a.stats.rhs_evaluations, b.stats.rhs_evaluations);
    assert!(na < nb, "DOP853 {na} evaluations, DOPRI5 {nb}");
}

#[test]
fn simulate_with_refuses_an_integrator_of_another_dimension() {
    let (mut cl, y0) = paper_loop(&paper()).unwrap();
    let mut solver = Dop853::new(y0.len() + 1, options(1e-8)).unwrap();
    let err = simulate_with(&mut cl, &mut solver, &y0, 0.0, 1.0, 0.01).unwrap_err();
    assert!(matches!(err, SimError::Dimension { .. }), "{err}");
}
