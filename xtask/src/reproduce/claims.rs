//! The claims of the paper's section 7, measured on a pair of runs.

use super::runs::Run;
use selfmotion::sim::paper::{LIMITS_MAX, LIMITS_MIN};

/// Threshold for "the tracking error goes to zero": max |e| over the last 10 %
/// of the window below 1 mm, and below a tenth of its maximum over the window.
pub const TRACKING_THRESHOLD: f64 = 1e-3;

/// One row of the claims table.
pub struct Claim {
    /// What the paper says.
    pub paper: String,
    /// What the run measured.
    pub measured: String,
    /// Reproduced or not.
    pub reproduced: bool,
}

fn window(run: &Run, t_end: f64) -> Vec<usize> {
    let t = run.col("t");
    (0..t.len()).filter(|&k| t[k] <= t_end + 1e-9).collect()
}

/// Smallest joint-limit margin min_i min(θᵢ − θᵢ^min, θᵢ^max − θᵢ) over the samples `ks`,
/// with the joint and time where it occurs.
pub fn worst_margin(run: &Run, ks: &[usize]) -> (f64, usize, f64) {
    let t = run.col("t");
    let th: Vec<Vec<f64>> = (1..=3).map(|i| run.col(&format!("theta{i}"))).collect();
    let mut worst = (f64::INFINITY, 0, 0.0);
    for &k in ks {
        for j in 0..3 {
            let m = (th[j][k] - LIMITS_MIN[j]).min(LIMITS_MAX[j] - th[j][k]);
            if m < worst.0 {
                worst = (m, j, t[k]);
            }
        }
    }
    worst
}

/// The section-7 claims on the run with the sub-task (`with`) and without (`without`)
/// over [0, `t_end`].
pub fn claims(with: &Run, without: &Run, t_end: f64) -> Vec<Claim> {
    let mut rows = Vec::new();
    let reached = |r: &Run| r.t_end() >= t_end - 1e-9;
    let note = |r: &Run| {
        if reached(r) {
            String::new()
        } else {
            format!(" (run stopped at t = {:.3} s)", r.t_end())
        }
    };

    // Tracking.
    let ks = window(with, t_end);
    let t = with.col("t");
    let (e1, e2) = (with.col("e1"), with.col("e2"));
    let norm = |k: usize| e1[k].hypot(e2[k]);
    let tail_start = 0.9 * t_end;
    let tail_samples: Vec<f64> = ks
        .iter()
        .filter(|&&k| t[k] >= tail_start)
        .map(|&k| norm(k))
        .collect();
    let tail = tail_samples.iter().copied().fold(0.0, f64::max);
    let overall = ks.iter().map(|&k| norm(k)).fold(0.0, f64::max);
    rows.push(Claim {
        paper: "the tracking error goes to zero (Fig. 3)".into(),
        measured: if tail_samples.is_empty() {
            format!("no samples in [{tail_start:.0}, {t_end:.0}] s; max ‖e‖ before = {overall:.3e} m{}", note(with))
        } else {
            format!("max ‖e‖ over [{tail_start:.0}, {t_end:.0}] s = {tail:.3e} m; over the window {overall:.3e} m{}", note(with))
        },
        reproduced: reached(with) && tail < TRACKING_THRESHOLD && tail < 0.1 * overall.max(1e-300),
    });

    // β positive with the sub-task (β(t0) = 0 by construction, ERRATA E7).
    let beta = with.col("beta");
    let later: Vec<usize> = ks.iter().copied().filter(|&k| t[k] > 0.0).collect();
    let (bmin, tmin) = later
        .iter()
        .map(|&k| (beta[k], t[k]))
        .fold((f64::INFINITY, 0.0), |a, b| if b.0 < a.0 { b } else { a });
    rows.push(Claim {
        paper: "β(θ) > 0 with the sub-task, k_s = 2 (Fig. 2)".into(),
        measured: format!("min β over (0, {t_end:.0}] s = {bmin:.3e} at t = {tmin:.2} s (β(0) = 0: θ(t0) is on two limits){}", note(with)),
        reproduced: reached(with) && bmin > 0.0,
    });

    // Joints within limits with the sub-task, checked joint by joint.
    let (m, j, tm) = worst_margin(with, &later);
    rows.push(Claim {
        paper: "every joint stays within its limits with the sub-task".into(),
        measured: format!("smallest margin to a limit over (0, {t_end:.0}] s = {m:.3e} rad (joint {}, t = {tm:.2} s){}", j + 1, note(with)),
        reproduced: reached(with) && m >= 0.0,
    });

    // Without the sub-task: joint 1 below its minimum, joint 2 above its maximum.
    let kw = window(without, t_end);
    let tw = without.col("t");
    let (th1, th2) = (without.col("theta1"), without.col("theta2"));
    let first = |pred: &dyn Fn(usize) -> bool| {
        kw.iter()
            .copied()
            .find(|&k| tw[k] > 0.0 && pred(k))
            .map(|k| tw[k])
    };
    let below = first(&|k| th1[k] < LIMITS_MIN[0]);
    let above = first(&|k| th2[k] > LIMITS_MAX[1]);
    let fmt = |o: Option<f64>| o.map_or("never".to_string(), |t| format!("from t = {t:.2} s"));
    rows.push(Claim {
        paper: "without the sub-task (k_s = 0) joint 1 falls below its minimum and joint 2 rises above its maximum (Fig. 5)".into(),
        measured: format!("θ1 < θ1min {}; θ2 > θ2max {}{}", fmt(below), fmt(above), note(without)),
        reproduced: below.is_some() && above.is_some(),
    });
    let beta0 = without.col("beta");
    let bneg = kw
        .iter()
        .copied()
        .find(|&k| tw[k] > 0.0 && beta0[k] < 0.0)
        .map(|k| tw[k]);
    rows.push(Claim {
        paper: "without the sub-task β becomes negative (Fig. 6)".into(),
        measured: format!("β < 0 {}{}", fmt(bneg), note(without)),
        reproduced: bneg.is_some(),
    });
    rows
}
