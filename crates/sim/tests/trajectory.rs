//! Trajectories: derivatives against finite differences, the paper's printed
//! velocity and start point, spline interpolation, continuity and exactness,
//! misuse, and allocation-free evaluation.

use proptest::prelude::*;
use selfmotion_sim::{
    CubicSpline, PaperTrajectory, SimError, SineTerm, SplineEnds, SumOfSines, Trajectory,
};

/// `(x, ẋ, ẍ)` at `t`.
fn eval(traj: &dyn Trajectory, t: f64) -> (Vec<f64>, Vec<f64>, Vec<f64>) {
    let d = traj.dim();
    let (mut x, mut dx, mut ddx) = (vec![0.0; d], vec![0.0; d], vec![0.0; d]);
    traj.try_evaluate(t, &mut x, &mut dx, &mut ddx).unwrap();
    (x, dx, ddx)
}

/// Central differences of `x` and `ẋ` at `t` agree with `ẋ` and `ẍ` to `tol`.
fn assert_derivatives(traj: &dyn Trajectory, t: f64, tol: f64) {
    let h = 1e-5;
    let (_, dx, ddx) = eval(traj, t);
    let (xp, dxp, _) = eval(traj, t + h);
    let (xm, dxm, _) = eval(traj, t - h);
    for i in 0..traj.dim() {
        let fd_v = (xp[i] - xm[i]) / (2.0 * h);
        let fd_a = (dxp[i] - dxm[i]) / (2.0 * h);
        assert!(
            (fd_v - dx[i]).abs() <= tol,
            "t = {t}, velocity {i}: {fd_v} vs {}",
            dx[i]
        );
        assert!(
            (fd_a - ddx[i]).abs() <= tol,
            "t = {t}, acceleration {i}: {fd_a} vs {}",
            ddx[i]
        );
    }
}

#[test]
fn paper_trajectory_starts_at_the_given_point_with_the_printed_velocity() {
    for t0 in [0.0, 3.7, -12.0] {
        let start = [0.41, -0.27];
        let traj = PaperTrajectory::new(t0, start).unwrap();
        let (x, _, _) = eval(&traj, t0);
        assert!((x[0] - start[0]).abs() < 1e-15 && (x[1] - start[1]).abs() < 1e-15);
        for k in 0..200 {
            let t = t0 + 0.37 * k as f64;
            let (_, dx, ddx) = eval(&traj, t);
            // Section 7: ẋ_d = 0.05 [−sin(0.1t), cos(0.2t)] and its derivative.
            assert!((dx[0] + 0.05 * (0.1 * t).sin()).abs() < 1e-15);
            assert!((dx[1] - 0.05 * (0.2 * t).cos()).abs() < 1e-15);
            assert!((ddx[0] + 0.005 * (0.1 * t).cos()).abs() < 1e-15);
            assert!((ddx[1] + 0.01 * (0.2 * t).sin()).abs() < 1e-15);
            assert_derivatives(&traj, t, 1e-9);
        }
        // Period 20π: back at the start.
        let (x, _, _) = eval(&traj, t0 + 20.0 * std::f64::consts::PI);
        assert!((x[0] - start[0]).abs() < 1e-12 && (x[1] - start[1]).abs() < 1e-12);
    }
    assert!(matches!(
        PaperTrajectory::new(f64::NAN, [0.0, 0.0]),
        Err(SimError::NonFiniteInput { .. })
    ));
    assert!(matches!(
        PaperTrajectory::new(0.0, [0.0, f64::INFINITY]),
        Err(SimError::NonFiniteInput { index: 1, .. })
    ));
}

fn sine_terms() -> impl Strategy<Value = Vec<SineTerm>> {
    prop::collection::vec(
        (0_usize..3, -2.0_f64..2.0, 0.0_f64..5.0, -3.0_f64..3.0).prop_map(
            |(coordinate, amplitude, frequency, phase)| SineTerm {
                coordinate,
                amplitude,
                frequency,
                phase,
            },
        ),
        0..6,
    )
}

proptest! {
    #[test]
    fn sum_of_sines_derivatives_match_finite_differences(
        terms in sine_terms(),
        offsets in prop::collection::vec(-1.0_f64..1.0, 3),
        t in -10.0_f64..10.0,
    ) {
        let traj = SumOfSines::new(offsets.clone(), terms.clone()).unwrap();
        assert_derivatives(&traj, t, 1e-7);
        // Each coordinate is its offset plus its own terms.
        let (x, _, _) = eval(&traj, t);
        for (i, xi) in x.iter().enumerate() {
            let sum: f64 = terms
                .iter()
                .filter(|s| s.coordinate == i)
                .map(|s| s.amplitude * (s.frequency * t + s.phase).sin())
                .sum();
            prop_assert!((xi - offsets[i] - sum).abs() < 1e-12);
        }
    }
}

#[test]
fn sum_of_sines_rejects_bad_terms() {
    let term = SineTerm {
        coordinate: 2,
        amplitude: 1.0,
        frequency: 1.0,
        phase: 0.0,
    };
    assert!(matches!(
        SumOfSines::new(vec![0.0, 0.0], vec![term]),
        Err(SimError::OutOfRange {
            index: 2,
            len: 2,
            ..
        })
    ));
    let nan = SineTerm {
        coordinate: 0,
        frequency: f64::NAN,
        ..term
    };
    assert!(matches!(
        SumOfSines::new(vec![0.0], vec![nan]),
        Err(SimError::NonFiniteInput { index: 0, .. })
    ));
    assert!(matches!(
        SumOfSines::new(vec![], vec![]),
        Err(SimError::TooFew { .. })
    ));
    assert!(matches!(
        SumOfSines::new(vec![f64::NAN], vec![]),
        Err(SimError::NonFiniteInput { .. })
    ));
}

fn waypoints() -> (Vec<f64>, Vec<[f64; 2]>) {
    let times = vec![0.0, 0.7, 1.1, 2.5, 3.0, 4.2];
    let points = vec![
        [0.0, 1.0],
        [0.3, 0.8],
        [-0.2, 0.1],
        [0.5, 0.4],
        [0.5, -0.3],
        [0.1, 0.0],
    ];
    (times, points)
}

fn clamped(start: Vec<f64>, end: Vec<f64>) -> SplineEnds {
    SplineEnds::Clamped {
        start_velocity: start,
        end_velocity: end,
    }
}

#[test]
fn spline_interpolates_is_c2_and_meets_its_end_conditions() {
    let (times, points) = waypoints();
    for ends in [
        SplineEnds::Natural,
        clamped(vec![0.2, -1.0], vec![0.0, 0.5]),
    ] {
        let spline = CubicSpline::new(&times, &points, ends.clone()).unwrap();
        assert_eq!(spline.dim(), 2);
        for (t, p) in times.iter().zip(&points) {
            let (x, _, _) = eval(&spline, *t);
            assert!((x[0] - p[0]).abs() < 1e-14 && (x[1] - p[1]).abs() < 1e-14);
        }
        // At interior knots the two pieces agree in x, ẋ and ẍ (jumps would be O(1)).
        let eps = 1e-9;
        for t in &times[1..times.len() - 1] {
            let (xl, vl, al) = eval(&spline, t - eps);
            let (xr, vr, ar) = eval(&spline, t + eps);
            for i in 0..2 {
                assert!((xl[i] - xr[i]).abs() < 1e-7);
                assert!((vl[i] - vr[i]).abs() < 1e-6);
                assert!((al[i] - ar[i]).abs() < 1e-6, "ẍ jumps at t = {t}");
            }
        }
        let (_, v0, a0) = eval(&spline, times[0]);
        let (_, vn, an) = eval(&spline, *times.last().unwrap());
        match ends {
            SplineEnds::Natural => {
                assert!(a0.iter().chain(&an).all(|a| a.abs() < 1e-12));
            }
            SplineEnds::Clamped {
                start_velocity,
                end_velocity,
            } => {
                for i in 0..2 {
                    assert!((v0[i] - start_velocity[i]).abs() < 1e-12);
                    assert!((vn[i] - end_velocity[i]).abs() < 1e-12);
                }
            }
        }
        for k in 0..=100 {
            let t = -0.5 + 5.2 * k as f64 / 100.0;
            assert_derivatives(&spline, t, 1e-6);
        }
    }
}

#[test]
fn clamped_spline_reproduces_a_cubic_exactly() {
    // p(t) = 1 − 2t + 0.5t² + 0.3t³ is its own clamped cubic spline.
    let p = |t: f64| 1.0 - 2.0 * t + 0.5 * t * t + 0.3 * t * t * t;
    let dp = |t: f64| -2.0 + t + 0.9 * t * t;
    let ddp = |t: f64| 1.0 + 1.8 * t;
    let times = [-1.0, -0.2, 0.5, 0.6, 2.0];
    let points: Vec<[f64; 1]> = times.iter().map(|&t| [p(t)]).collect();
    let spline = CubicSpline::new(&times, &points, clamped(vec![dp(-1.0)], vec![dp(2.0)])).unwrap();
    for k in 0..=60 {
        let t = -1.0 + 3.0 * k as f64 / 60.0;
        let (x, v, a) = eval(&spline, t);
        assert!((x[0] - p(t)).abs() < 1e-12, "t = {t}");
        assert!((v[0] - dp(t)).abs() < 1e-11, "t = {t}");
        assert!((a[0] - ddp(t)).abs() < 1e-10, "t = {t}");
    }
    // Two waypoints, natural: the straight line.
    let line = CubicSpline::new(&[1.0, 3.0], &[[0.0], [4.0]], SplineEnds::Natural).unwrap();
    let (x, v, a) = eval(&line, 2.5);
    assert!((x[0] - 3.0).abs() < 1e-15 && (v[0] - 2.0).abs() < 1e-15 && a[0] == 0.0);
}

#[test]
fn spline_rejects_bad_waypoints() {
    let natural = SplineEnds::Natural;
    let e = CubicSpline::new(&[0.0, 1.0, 1.0], &[[0.0], [1.0], [2.0]], natural.clone());
    assert!(matches!(
        e,
        Err(SimError::NonIncreasingTimes { index: 2, .. })
    ));
    let e = CubicSpline::new(&[0.0, -1.0], &[[0.0], [1.0]], natural.clone());
    assert!(matches!(
        e,
        Err(SimError::NonIncreasingTimes { index: 1, .. })
    ));
    let e = CubicSpline::new(&[0.0], &[[0.0]], natural.clone());
    assert!(matches!(e, Err(SimError::TooFew { min: 2, got: 1, .. })));
    let e = CubicSpline::new(&[0.0, 1.0, 2.0], &[[0.0], [1.0]], natural.clone());
    assert!(matches!(
        e,
        Err(SimError::Dimension {
            expected: 2,
            got: 3,
            ..
        })
    ));
    let ragged: [&[f64]; 2] = [&[0.0, 1.0], &[1.0]];
    let e = CubicSpline::new(&[0.0, 1.0], &ragged, natural.clone());
    assert!(matches!(
        e,
        Err(SimError::Dimension {
            expected: 2,
            got: 1,
            ..
        })
    ));
    let e = CubicSpline::new(&[0.0, f64::NAN], &[[0.0], [1.0]], natural.clone());
    assert!(matches!(e, Err(SimError::NonFiniteInput { .. })));
    let e = CubicSpline::new(&[0.0, 1.0], &[[0.0], [f64::INFINITY]], natural.clone());
    assert!(matches!(e, Err(SimError::NonFiniteInput { .. })));
    let empty: [&[f64]; 2] = [&[], &[]];
    let e = CubicSpline::new(&[0.0, 1.0], &empty, natural);
    assert!(matches!(e, Err(SimError::TooFew { .. })));
    let e = CubicSpline::new(
        &[0.0, 1.0],
        &[[0.0], [1.0]],
        clamped(vec![0.0, 0.0], vec![0.0]),
    );
    assert!(matches!(
        e,
        Err(SimError::Dimension {
            expected: 1,
            got: 2,
            ..
        })
    ));
}

#[test]
fn try_evaluate_checks_lengths_and_time() {
    let traj = PaperTrajectory::new(0.0, [0.0, 0.0]).unwrap();
    let (mut a, mut b, mut c) = ([0.0; 2], [0.0; 2], [0.0; 3]);
    let e = traj.try_evaluate(0.0, &mut a, &mut b, &mut c);
    assert!(matches!(
        e,
        Err(SimError::Dimension {
            what: "ddx",
            expected: 2,
            got: 3
        })
    ));
    let mut c = [0.0; 2];
    let e = traj.try_evaluate(f64::NAN, &mut a, &mut b, &mut c);
    assert!(matches!(e, Err(SimError::NonFiniteInput { what: "t", .. })));
    // The unchecked path never panics on short slices.
    traj.evaluate(1.0, &mut [], &mut [0.0], &mut []);
}

#[test]
fn evaluation_allocates_nothing() {
    let (times, points) = waypoints();
    let spline = CubicSpline::new(&times, &points, SplineEnds::Natural).unwrap();
    let paper = PaperTrajectory::new(0.0, [0.5, 0.5]).unwrap();
    let (mut x, mut dx, mut ddx) = ([0.0; 2], [0.0; 2], [0.0; 2]);
    let mut sum = 0.0;
    let info = allocation_counter::measure(|| {
        for k in 0..1000 {
            let t = 0.005 * k as f64;
            for traj in [&spline as &dyn Trajectory, &paper] {
                traj.try_evaluate(t, &mut x, &mut dx, &mut ddx).unwrap();
                sum += x[0] + dx[1] + ddx[0];
            }
        }
    });
    assert_eq!(info.count_total, 0);
    assert!(sum.is_finite());
}
