//! Tests of the joint-limit feasibility analysis of a planar 3-link arm.

use std::f64::consts::{PI, TAU};

use proptest::prelude::*;
use selfmotion_sim::feasibility::{FeasibilityError, ThreeLinkFeasibility};

const PAPER_LENGTHS: [f64; 3] = [0.40, 0.36, 0.32];
const PAPER_MIN: [f64; 3] = [0.5, 0.5, 0.1];
const PAPER_MAX: [f64; 3] = [2.0, 2.0, 6.0];
const PAPER_THETA0: [f64; 3] = [0.5, 0.5, 3.3];

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// Joint margin after the best 2πk shift, computed independently of the crate:
/// the largest min(θ + 2πk − min, max − θ − 2πk) over k in a wide range.
fn shifted_joint_margin(theta: f64, min: f64, max: f64) -> f64 {
    (-6..=6)
        .map(|k| {
            let t = theta + TAU * f64::from(k);
            (t - min).min(max - t)
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

fn shifted_margin(theta: [f64; 3], min: [f64; 3], max: [f64; 3]) -> f64 {
    (0..3)
        .map(|i| shifted_joint_margin(theta[i], min[i], max[i]))
        .fold(f64::INFINITY, f64::min)
}

/// Brute force over the self-motion manifold parametrised by θ₁ instead of ψ:
/// a grid over θ₁, then the closed-form 2-link (l₂, l₃) inverse kinematics from
/// the first joint's end to x, both branches.
fn brute_force_theta1(
    lengths: [f64; 3],
    min: [f64; 3],
    max: [f64; 3],
    x: [f64; 2],
    points: usize,
) -> f64 {
    let [l1, l2, l3] = lengths;
    let mut best = f64::NEG_INFINITY;
    for k in 0..points {
        let theta1 = TAU * k as f64 / points as f64;
        let d = [x[0] - l1 * theta1.cos(), x[1] - l1 * theta1.sin()];
        let cos3 = (d[0] * d[0] + d[1] * d[1] - l2 * l2 - l3 * l3) / (2.0 * l2 * l3);
        if cos3.abs() > 1.0 {
            continue;
        }
        for sign in [1.0, -1.0] {
            let theta3 = sign * cos3.acos();
            let theta12 = d[1].atan2(d[0]) - (l3 * theta3.sin()).atan2(l2 + l3 * theta3.cos());
            let theta = [theta1, theta12 - theta1, theta3];
            best = best.max(shifted_margin(theta, min, max));
        }
    }
    best
}

/// The returned configuration reaches x and has the stated margin, each angle
/// being its best representative mod 2π.
fn assert_consistent(f: &ThreeLinkFeasibility, min: [f64; 3], max: [f64; 3], x: [f64; 2]) -> f64 {
    let best = f.margin(x).unwrap().expect("reachable target");
    assert!(
        distance(f.tip(best.theta), x) < 1e-9,
        "tip {:?} misses {x:?}",
        f.tip(best.theta)
    );
    assert!((f.configuration_margin(best.theta) - best.margin).abs() < 1e-12);
    assert!((shifted_margin(best.theta, min, max) - best.margin).abs() < 1e-12);
    best.margin
}

#[test]
fn centre_of_the_limits_gives_at_least_the_centre_margin() {
    let centre: [f64; 3] = std::array::from_fn(|i| 0.5 * (PAPER_MIN[i] + PAPER_MAX[i]));
    let centre_margin = (0..3)
        .map(|i| 0.5 * (PAPER_MAX[i] - PAPER_MIN[i]))
        .fold(f64::INFINITY, f64::min);
    let f = ThreeLinkFeasibility::new(PAPER_LENGTHS, PAPER_MIN, PAPER_MAX).unwrap();
    let x = f.tip(centre);
    let margin = assert_consistent(&f, PAPER_MIN, PAPER_MAX, x);
    assert!(
        margin >= centre_margin - 1e-12,
        "{margin} < {centre_margin}"
    );
}

#[test]
fn far_target_with_tight_limits_is_infeasible_by_a_lipschitz_bound() {
    // Limits θ* ± h. A configuration reaching x must move some joint by at least
    // ‖x − x(θ*)‖ / Σ levers, levers = (l1+l2+l3, l2+l3, l3), so margin ≤ h − that.
    let star = [0.7, 1.1, 2.0];
    let h = 0.05;
    let min = star.map(|t| t - h);
    let max = star.map(|t| t + h);
    let f = ThreeLinkFeasibility::new(PAPER_LENGTHS, min, max).unwrap();
    let x = f.tip([star[0] + 2.0, star[1] - 1.0, star[2] + 0.5]);
    let d = distance(x, f.tip(star));
    let levers = 1.08 + 0.68 + 0.32;
    let margin = assert_consistent(&f, min, max, x);
    assert!(d / levers > h, "test target not far enough");
    assert!(margin < 0.0);
    assert!(
        margin <= h - d / levers + 1e-12,
        "{margin} > {}",
        h - d / levers
    );
}

#[test]
fn stretched_arm_has_a_unique_configuration() {
    // ‖x‖ = l1 + l2 + l3: only θ = (0, 0, 0) mod 2π reaches (3, 0).
    let min = [-0.5, -0.2, -1.0];
    let max = [1.0, 0.3, 2.0];
    let f = ThreeLinkFeasibility::new([1.0; 3], min, max).unwrap();
    let margin = assert_consistent(&f, min, max, [3.0, 0.0]);
    assert!((margin - 0.2).abs() < 1e-9, "{margin}");
}

#[test]
fn folded_arm_has_a_unique_configuration() {
    // l = (2, 0.5, 0.5), x = (1, 0) = inner radius 2 − 0.5 − 0.5: only θ = (0, π, 0).
    let min = [-1.0, 2.0, -0.3];
    let max = [1.0, 4.0, 0.5];
    let f = ThreeLinkFeasibility::new([2.0, 0.5, 0.5], min, max).unwrap();
    let margin = assert_consistent(&f, min, max, [1.0, 0.0]);
    assert!((margin - 0.3).abs() < 1e-9, "{margin}");
    let f = ThreeLinkFeasibility::new([2.0, 0.5, 0.5], [-1.0, 2.0, -3.0], [1.0, 4.0, 2.0]).unwrap();
    let margin = f.margin([1.0, 0.0]).unwrap().unwrap().margin;
    assert!((margin - (4.0 - PI)).abs() < 1e-9, "{margin}");
}

#[test]
fn equilateral_target_at_the_origin_frees_the_first_joint() {
    // l = (1, 1, 1), x = 0: θ₂ = θ₃ = ±2π/3 with θ₁ free. With θ₁ ∈ [0, 1],
    // θ₂ ∈ [1.5, 3], θ₃ ∈ [2, 2.5] the answer is min(0.5, 3 − 2π/3, 2π/3 − 2).
    let min = [0.0, 1.5, 2.0];
    let max = [1.0, 3.0, 2.5];
    let f = ThreeLinkFeasibility::new([1.0; 3], min, max).unwrap();
    let margin = assert_consistent(&f, min, max, [0.0, 0.0]);
    let expected = 0.5f64.min(3.0 - 2.0 * PI / 3.0).min(2.0 * PI / 3.0 - 2.0);
    assert!((margin - expected).abs() < 1e-9, "{margin} vs {expected}");
}

#[test]
fn targets_out_of_reach_give_none() {
    let f = ThreeLinkFeasibility::new(PAPER_LENGTHS, PAPER_MIN, PAPER_MAX).unwrap();
    assert_eq!(f.reach(), (0.0, 1.08));
    assert!(f.margin([1.0, 0.5]).unwrap().is_none());
    let f = ThreeLinkFeasibility::new([1.0, 0.3, 0.2], PAPER_MIN, PAPER_MAX).unwrap();
    let (inner, outer) = f.reach();
    assert!((inner - 0.5).abs() < 1e-15 && (outer - 1.5).abs() < 1e-15);
    assert!(f.margin([0.3, 0.2]).unwrap().is_none());
    assert!(f.margin([0.0, 0.51]).unwrap().is_some());
}

#[test]
fn sweep_beats_a_brute_force_grid_on_the_paper_arm() {
    let f = ThreeLinkFeasibility::new(PAPER_LENGTHS, PAPER_MIN, PAPER_MAX).unwrap();
    for theta in [
        [0.5, 0.5, 3.3],
        [1.2, 0.9, 1.0],
        [1.9, 1.9, 5.0],
        [0.0, 2.5, 0.5],
    ] {
        let x = f.tip(theta);
        let sweep = assert_consistent(&f, PAPER_MIN, PAPER_MAX, x);
        let brute = brute_force_theta1(PAPER_LENGTHS, PAPER_MIN, PAPER_MAX, x, 100_000);
        assert!(
            sweep >= brute - 1e-9,
            "sweep {sweep} < brute {brute} at {x:?}"
        );
        assert!(
            sweep <= brute + 1e-3,
            "sweep {sweep} ≫ brute {brute} at {x:?}"
        );
    }
}

#[test]
fn bad_inputs_are_errors() {
    let bad_length = ThreeLinkFeasibility::new([0.4, -1.0, 0.3], PAPER_MIN, PAPER_MAX);
    assert!(matches!(
        bad_length,
        Err(FeasibilityError::BadLength { index: 2, .. })
    ));
    let bad_limits = ThreeLinkFeasibility::new(PAPER_LENGTHS, PAPER_MIN, [2.0, 2.0, 0.1]);
    assert!(matches!(
        bad_limits,
        Err(FeasibilityError::BadLimits { index: 3, .. })
    ));
    let nan_limits = ThreeLinkFeasibility::new(PAPER_LENGTHS, [f64::NAN, 0.5, 0.1], PAPER_MAX);
    assert!(matches!(
        nan_limits,
        Err(FeasibilityError::BadLimits { index: 1, .. })
    ));
    let f = ThreeLinkFeasibility::new(PAPER_LENGTHS, PAPER_MIN, PAPER_MAX).unwrap();
    assert!(matches!(
        f.clone().with_grid(3),
        Err(FeasibilityError::BadGrid(3))
    ));
    assert!(matches!(
        f.margin([f64::NAN, 0.0]),
        Err(FeasibilityError::NonFiniteTarget(_))
    ));
    let scan = f.infeasible_windows(|_| [0.5, 0.5], 1.0, 0.0, 0.1);
    assert!(matches!(scan, Err(FeasibilityError::BadInterval { .. })));
    let scan = f.infeasible_windows(|t| [t.ln(), 0.5], -1.0, 1.0, 0.1);
    assert!(matches!(scan, Err(FeasibilityError::NonFiniteTarget(_))));
}

#[test]
fn margin_does_not_allocate() {
    let f = ThreeLinkFeasibility::new(PAPER_LENGTHS, PAPER_MIN, PAPER_MAX).unwrap();
    let x = f.tip(PAPER_THETA0);
    let info = allocation_counter::measure(|| {
        std::hint::black_box(f.margin(std::hint::black_box(x)).unwrap());
    });
    assert_eq!(info.count_total, 0);
}

#[test]
fn windows_of_a_ray_leaving_the_annulus_are_its_radii() {
    // Limits wider than 2π on every joint: every reachable x is feasible, so
    // x(t) = (t, 0) is infeasible exactly where t < r_min = 0.5 or t > r_max = 1.5.
    let wide_min = [-10.0; 3];
    let wide_max = [10.0; 3];
    let f = ThreeLinkFeasibility::new([1.0, 0.3, 0.2], wide_min, wide_max).unwrap();
    let windows = f.infeasible_windows(|t| [t, 0.0], 0.0, 2.0, 0.07).unwrap();
    assert_eq!(windows.len(), 2, "{windows:?}");
    assert_eq!(windows[0].start, 0.0);
    assert!((windows[0].end - 0.5).abs() < 1e-9, "{windows:?}");
    assert!((windows[1].start - 1.5).abs() < 1e-9, "{windows:?}");
    assert_eq!(windows[1].end, 2.0);
    assert!(windows.iter().all(|w| w.worst_margin == f64::NEG_INFINITY));
}

/// Checks the windows against a dense independent scan: every dense sample with a
/// negative margin lies in a window, every sample inside a window (away from its
/// edges by `edge`) is negative, and the margin is near zero just outside each edge.
fn assert_windows_match_dense_scan(
    f: &ThreeLinkFeasibility,
    desired: impl Fn(f64) -> [f64; 2],
    t0: f64,
    t1: f64,
    dt: f64,
) -> Vec<selfmotion_sim::feasibility::InfeasibleWindow> {
    let windows = f.infeasible_windows(&desired, t0, t1, dt).unwrap();
    let margin = |t: f64| {
        f.margin(desired(t))
            .unwrap()
            .map_or(f64::NEG_INFINITY, |b| b.margin)
    };
    let dense = 5 * ((t1 - t0) / dt).ceil() as usize;
    let edge = 1e-6;
    for k in 0..=dense {
        let t = t0 + (t1 - t0) * k as f64 / dense as f64;
        let m = margin(t);
        let inside = windows
            .iter()
            .any(|w| w.start - edge <= t && t <= w.end + edge);
        let deep_inside = windows
            .iter()
            .any(|w| w.start + edge <= t && t <= w.end - edge);
        assert!(
            m >= 0.0 || inside,
            "t = {t}: margin {m} < 0 outside every window"
        );
        assert!(
            m < 0.0 || !deep_inside,
            "t = {t}: margin {m} ≥ 0 inside a window"
        );
    }
    for w in &windows {
        assert!(w.start <= w.end && w.worst_margin < 0.0);
        assert!((margin(w.worst_time) - w.worst_margin).abs() < 1e-12);
        for (inner, outer) in [(w.start, w.start - edge), (w.end, w.end + edge)] {
            if outer > t0 && outer < t1 {
                assert!(
                    margin(inner) < 0.0 && margin(outer) >= 0.0,
                    "edge {inner} of {w:?}"
                );
                assert!(
                    margin(outer) < 1e-4,
                    "margin {} just outside {w:?}",
                    margin(outer)
                );
            }
        }
    }
    windows
}

#[test]
fn windows_of_a_path_leaving_tight_limits_match_a_dense_scan() {
    let star = [0.7, 1.1, 2.0];
    let min = star.map(|t| t - 0.1);
    let max = star.map(|t| t + 0.1);
    let f = ThreeLinkFeasibility::new(PAPER_LENGTHS, min, max).unwrap();
    // Out and back along a joint-space line through θ*: feasible, then not, then again.
    let desired = |t: f64| {
        let s = 0.3 * (t * 0.5).sin();
        f.tip([star[0] + s, star[1] - s, star[2] + 2.0 * s])
    };
    let windows = assert_windows_match_dense_scan(&f, desired, 0.0, 10.0, 0.05);
    assert!(windows.len() >= 2, "{windows:?}");
}

/// Section 7's desired path in closed form: x_d(0) = x(θ(0)),
/// x_d1 = x01 + 0.5 (cos 0.1t − 1), x_d2 = x02 + 0.25 sin 0.2t.
fn paper_desired(f: &ThreeLinkFeasibility) -> impl Fn(f64) -> [f64; 2] + '_ {
    let x0 = f.tip(PAPER_THETA0);
    move |t| {
        [
            x0[0] + 0.5 * ((0.1 * t).cos() - 1.0),
            x0[1] + 0.25 * (0.2 * t).sin(),
        ]
    }
}

#[test]
fn paper_trajectory_windows() {
    let f = ThreeLinkFeasibility::new(PAPER_LENGTHS, PAPER_MIN, PAPER_MAX).unwrap();
    let desired = paper_desired(&f);
    // θ(t0) lies on the lower limits of joints 1 and 2: x_d(0) is feasible with margin ≥ 0.
    assert!(f.margin(desired(0.0)).unwrap().unwrap().margin >= 0.0);
    let windows = assert_windows_match_dense_scan(&f, &desired, 0.0, 100.0, 0.05);
    for w in &windows {
        eprintln!(
            "infeasible [{:.4}, {:.4}] s, worst margin {:.4} rad at t = {:.2} s",
            w.start, w.end, w.worst_margin, w.worst_time
        );
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn sweep_is_consistent_and_beats_brute_force(
        lengths in prop::array::uniform3(0.2f64..1.0),
        low in prop::array::uniform3(-3.0f64..3.0),
        width in prop::array::uniform3(0.2f64..6.0),
        theta in prop::array::uniform3(-PI..PI),
    ) {
        let max: [f64; 3] = std::array::from_fn(|i| low[i] + width[i]);
        let f = ThreeLinkFeasibility::new(lengths, low, max).unwrap();
        let x = f.tip(theta);
        let sweep = assert_consistent(&f, low, max, x);
        // θ itself reaches x, so the maximum is at least its (shifted) margin.
        prop_assert!(sweep >= shifted_margin(theta, low, max) - 1e-9);
        let brute = brute_force_theta1(lengths, low, max, x, 4000);
        prop_assert!(sweep >= brute - 1e-9, "sweep {} < brute {}", sweep, brute);
    }
}
