//! Feasibility of a planar 3-link tip position within joint limits.
//!
//! The paper (section 7) asks the tip of a planar 3-link arm to follow
//! x_d(t) while a sub-task keeps every joint inside its limits. Both are
//! possible only if some configuration within the limits puts the tip at
//! x_d(t); the paper does not check this (ERRATA E7). This module measures it.
//!
//! # Definitions
//! - Forward kinematics (section 7): x(θ) = [l₁c₁ + l₂c₁₂ + l₃c₁₂₃, l₁s₁ + l₂s₁₂ + l₃s₁₂₃] (m).
//! - Joint margin of θᵢ (rad): mᵢ(θᵢ) = min(θᵢ − θᵢ^min, θᵢ^max − θᵢ), positive
//!   strictly inside the limits, zero on a limit, negative outside.
//! - Margin of a configuration: m(θ) = minᵢ mᵢ(θᵢ).
//! - Feasibility margin of a tip position x:
//!   margin(x) = max over θ with x(θ) = x of m(θ). It is ≥ 0 exactly when a
//!   configuration within the limits (limits included) reaches x.
//!
//! Joint angles are not wrapped: the limits are plain intervals of the real
//! line (the paper's θ₃ ∈ [0.1, 6.0] spans almost a turn). Every θᵢ + 2πk puts
//! the tip at the same place, so each angle is replaced by its representative
//! nearest the centre of its interval, which maximises mᵢ.
//!
//! # Method
//! The configurations reaching x form the self-motion manifold, parametrised
//! here by the tip orientation ψ = θ₁ + θ₂ + θ₃. For each ψ the wrist point is
//! w = x − l₃[cos ψ, sin ψ]; the closed-form 2-link inverse kinematics of
//! (l₁, l₂) to w gives two elbow branches (θ₁, θ₂) and θ₃ = ψ − θ₁ − θ₂.
//! margin(x) is the maximum of m over ψ ∈ [0, 2π) and both branches: a uniform
//! grid over ψ, then a golden-section search on the bracket of two cells around
//! every local maximum of the grid (cyclically) of each branch. The grid
//! spacing bounds what the search can miss: a maximum whose basin holds no
//! local maximum of the grid within one cell may be found only to within the
//! grid's resolution.

use std::f64::consts::{PI, TAU};

use thiserror::Error;

/// Errors from building or querying a [`ThreeLinkFeasibility`].
#[derive(Debug, Error, Clone, PartialEq)]
#[non_exhaustive]
pub enum FeasibilityError {
    /// A link length is not finite and positive (m).
    #[error("link length l{index} = {value} must be finite and positive")]
    BadLength {
        /// Link index, 1-based as in the paper.
        index: usize,
        /// The offending length (m).
        value: f64,
    },
    /// A joint limit is not finite, or min ≥ max (rad).
    #[error("joint {index} limits [{min}, {max}] must be finite with min < max")]
    BadLimits {
        /// Joint index, 1-based as in the paper.
        index: usize,
        /// Lower limit (rad).
        min: f64,
        /// Upper limit (rad).
        max: f64,
    },
    /// The ψ grid needs at least 8 points.
    #[error("orientation grid of {0} points is too coarse (need at least 8)")]
    BadGrid(usize),
    /// A target position is not finite (m).
    #[error("target position {0:?} is not finite")]
    NonFiniteTarget([f64; 2]),
    /// A time interval is not finite or not increasing, or the step is not positive (s).
    #[error("scan interval [{t0}, {t1}] with step {dt} must be finite, t0 < t1, dt > 0")]
    BadInterval {
        /// Start time (s).
        t0: f64,
        /// End time (s).
        t1: f64,
        /// Sampling step (s).
        dt: f64,
    },
}

/// Configuration of the best joint-limit margin found for one tip position.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BestConfiguration {
    /// margin(x) = minᵢ min(θᵢ − θᵢ^min, θᵢ^max − θᵢ) at `theta` (rad); negative
    /// if no configuration within the limits reaches x.
    pub margin: f64,
    /// The maximising configuration θ (rad), each angle the representative
    /// (mod 2π) nearest the centre of its limits; x(θ) = x.
    pub theta: [f64; 3],
}

/// A time window in which the desired tip position is not feasible.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InfeasibleWindow {
    /// First time (s) at which margin(x_d(t)) < 0, located to the scan's time tolerance.
    pub start: f64,
    /// Last time (s) at which margin(x_d(t)) < 0, located to the scan's time tolerance.
    pub end: f64,
    /// Smallest margin seen at the samples in the window (rad);
    /// −∞ if x_d left the arm's reach there.
    pub worst_margin: f64,
    /// Sample time (s) of `worst_margin`.
    pub worst_time: f64,
}

/// Joint-limit feasibility of tip positions of a planar 3-link arm
/// (section 7's kinematics); see the [module docs](self) for the definitions.
#[derive(Debug, Clone)]
pub struct ThreeLinkFeasibility {
    lengths: [f64; 3],
    centre: [f64; 3],
    half_width: [f64; 3],
    grid: usize,
}

/// Default number of ψ grid points over [0, 2π) (spacing ≈ 6.1 mrad).
pub const DEFAULT_GRID: usize = 1024;

/// Golden-section iterations on a bracket of two grid cells (shrinks it by 0.618⁶⁰ ≈ 3e-13).
const GOLDEN_ITERATIONS: usize = 60;

/// Bisection iterations locating a window edge in time.
const BISECTION_ITERATIONS: usize = 60;

/// Slack (relative) on |cos θ₂| ≤ 1 so that boundary targets (arm stretched or folded) stay reachable.
const COS_SLACK: f64 = 1e-12;

impl ThreeLinkFeasibility {
    /// Builds the analysis for link lengths l (m) and joint limits [min, max] (rad),
    /// with the default ψ grid ([`DEFAULT_GRID`]).
    ///
    /// Errors: a length not finite and positive, a limit not finite, or min ≥ max.
    pub fn new(lengths: [f64; 3], min: [f64; 3], max: [f64; 3]) -> Result<Self, FeasibilityError> {
        for (i, &l) in lengths.iter().enumerate() {
            if !(l.is_finite() && l > 0.0) {
                return Err(FeasibilityError::BadLength {
                    index: i + 1,
                    value: l,
                });
            }
        }
        let mut centre = [0.0; 3];
        let mut half_width = [0.0; 3];
        for i in 0..3 {
            if !(min[i].is_finite() && max[i].is_finite() && min[i] < max[i]) {
                return Err(FeasibilityError::BadLimits {
                    index: i + 1,
                    min: min[i],
                    max: max[i],
                });
            }
            centre[i] = 0.5 * (min[i] + max[i]);
            half_width[i] = 0.5 * (max[i] - min[i]);
        }
        Ok(Self {
            lengths,
            centre,
            half_width,
            grid: DEFAULT_GRID,
        })
    }

    /// Returns the analysis with `points` ψ grid points over [0, 2π) (at least 8).
    pub fn with_grid(mut self, points: usize) -> Result<Self, FeasibilityError> {
        if points < 8 {
            return Err(FeasibilityError::BadGrid(points));
        }
        self.grid = points;
        Ok(self)
    }

    /// Tip position x(θ) (m) of section 7's forward kinematics, for θ in rad.
    #[must_use]
    pub fn tip(&self, theta: [f64; 3]) -> [f64; 2] {
        let [l1, l2, l3] = self.lengths;
        let (a1, a12, a123) = (
            theta[0],
            theta[0] + theta[1],
            theta[0] + theta[1] + theta[2],
        );
        [
            l1 * a1.cos() + l2 * a12.cos() + l3 * a123.cos(),
            l1 * a1.sin() + l2 * a12.sin() + l3 * a123.sin(),
        ]
    }

    /// Margin m(θ) = minᵢ min(θᵢ − θᵢ^min, θᵢ^max − θᵢ) (rad) of a configuration as given (no 2π shift).
    #[must_use]
    pub fn configuration_margin(&self, theta: [f64; 3]) -> f64 {
        (0..3)
            .map(|i| self.half_width[i] - (theta[i] - self.centre[i]).abs())
            .fold(f64::INFINITY, f64::min)
    }

    /// Radii (m) of the annulus r_min ≤ ‖x‖ ≤ r_max the arm reaches ignoring limits:
    /// r_max = l₁ + l₂ + l₃, r_min = max(0, 2 maxᵢ lᵢ − Σ lᵢ).
    #[must_use]
    pub fn reach(&self) -> (f64, f64) {
        let sum: f64 = self.lengths.iter().sum();
        let longest = self.lengths.iter().copied().fold(0.0, f64::max);
        ((2.0 * longest - sum).max(0.0), sum)
    }

    /// Largest joint-limit margin over all configurations reaching x (m), with its
    /// configuration: margin(x) = max over θ with x(θ) = x of minᵢ mᵢ(θᵢ) (rad).
    ///
    /// `Ok(None)` when no configuration of the arm reaches x at all (x outside the
    /// annulus of [`reach`](Self::reach)). A negative margin means x is reachable,
    /// but only with some joint outside its limits. Allocation-free.
    /// Errors: x not finite.
    pub fn margin(&self, x: [f64; 2]) -> Result<Option<BestConfiguration>, FeasibilityError> {
        if !(x[0].is_finite() && x[1].is_finite()) {
            return Err(FeasibilityError::NonFiniteTarget(x));
        }
        let (r_min, r_max) = self.reach();
        let r = x[0].hypot(x[1]);
        let slack = COS_SLACK * r_max;
        if r > r_max + slack || r < r_min - slack {
            return Ok(None);
        }
        let step = TAU / self.grid as f64;
        let mut best: Option<BestConfiguration> = None;
        let mut consider = |config: Option<BestConfiguration>| {
            if let Some(config) = config {
                if best.is_none_or(|b| config.margin > b.margin) {
                    best = Some(config);
                }
            }
        };
        for elbow in [1.0, -1.0] {
            let value = |k: usize| self.branch_margin(x, (k % self.grid) as f64 * step, elbow);
            // Every local maximum of the cyclic grid is refined, not only the
            // best one: the margin is a minimum of joint margins, with sharp
            // peaks where two of them cross, and a peak between two samples
            // can beat the best sample of another basin (found by the
            // brute-force test: 3e-4 rad lost with the best sample alone).
            let (first, second) = (value(0), value(1));
            let (mut previous, mut current) = (value(self.grid - 1), first);
            for k in 0..self.grid {
                let next = match k + 1 {
                    1 => second,
                    j if j == self.grid => first,
                    j => value(j),
                };
                if current.is_finite() && current > previous && current >= next {
                    let psi0 = k as f64 * step;
                    let psi = self.golden_section(x, elbow, psi0 - step, psi0 + step, psi0);
                    consider(self.branch_configuration(x, psi, elbow));
                    consider(self.branch_configuration(x, psi0, elbow));
                }
                (previous, current) = (current, next);
            }
            // The stretched and folded orientations atan2(x) and atan2(x) + π:
            // at the annulus boundary they are the only reachable ones.
            let direction = x[1].atan2(x[0]);
            for psi in [direction, direction + PI] {
                consider(self.branch_configuration(x, psi, elbow));
            }
        }
        Ok(best)
    }

    /// Scans x_d(t) for t ∈ [t0, t1] sampled every ≤ dt (s) and returns the windows
    /// where margin(x_d(t)) < 0, i.e. where no configuration within the limits puts
    /// the tip at x_d(t) (positions out of the arm's reach count as margin −∞).
    ///
    /// Each window edge between a feasible and an infeasible sample is located by
    /// bisection in time. A window that starts at t0 or ends at t1 is cut there. A
    /// dip below zero shorter than dt between two feasible samples can be missed.
    /// Errors: a bad interval, or x_d(t) not finite.
    pub fn infeasible_windows(
        &self,
        mut desired: impl FnMut(f64) -> [f64; 2],
        t0: f64,
        t1: f64,
        dt: f64,
    ) -> Result<Vec<InfeasibleWindow>, FeasibilityError> {
        if !(t0.is_finite() && t1.is_finite() && dt.is_finite() && t0 < t1 && dt > 0.0) {
            return Err(FeasibilityError::BadInterval { t0, t1, dt });
        }
        let samples = ((t1 - t0) / dt).ceil() as usize;
        let mut value_at = |t: f64| -> Result<f64, FeasibilityError> {
            Ok(self
                .margin(desired(t))?
                .map_or(f64::NEG_INFINITY, |b| b.margin))
        };
        let mut windows = Vec::new();
        let mut open: Option<InfeasibleWindow> = None;
        let mut previous = (t0, value_at(t0)?);
        if previous.1 < 0.0 {
            open = Some(InfeasibleWindow {
                start: t0,
                end: t0,
                worst_margin: previous.1,
                worst_time: t0,
            });
        }
        for k in 1..=samples {
            let t = t0 + (t1 - t0) * k as f64 / samples as f64;
            let value = value_at(t)?;
            match open.as_mut() {
                None if value < 0.0 => {
                    let start = bisect(&mut value_at, previous.0, t)?.1;
                    open = Some(InfeasibleWindow {
                        start,
                        end: t,
                        worst_margin: value,
                        worst_time: t,
                    });
                }
                Some(window) if value >= 0.0 => {
                    window.end = bisect(&mut value_at, previous.0, t)?.0;
                    windows.push(*window);
                    open = None;
                }
                Some(window) => {
                    window.end = t;
                    if value < window.worst_margin {
                        window.worst_margin = value;
                        window.worst_time = t;
                    }
                }
                None => {}
            }
            previous = (t, value);
        }
        windows.extend(open);
        Ok(windows)
    }

    /// Margin of one elbow branch at orientation ψ, −∞ where the wrist is out of reach.
    fn branch_margin(&self, x: [f64; 2], psi: f64, elbow: f64) -> f64 {
        self.branch_configuration(x, psi, elbow)
            .map_or(f64::NEG_INFINITY, |c| c.margin)
    }

    /// Closed-form configuration of one elbow branch (elbow = ±1) at orientation ψ,
    /// each angle shifted by 2πk nearest the centre of its limits; `None` where the
    /// wrist w = x − l₃[cos ψ, sin ψ] is outside the (l₁, l₂) annulus.
    fn branch_configuration(&self, x: [f64; 2], psi: f64, elbow: f64) -> Option<BestConfiguration> {
        let [l1, l2, l3] = self.lengths;
        let w = [x[0] - l3 * psi.cos(), x[1] - l3 * psi.sin()];
        let cos2 = (w[0] * w[0] + w[1] * w[1] - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        if cos2.abs() > 1.0 + COS_SLACK {
            return None;
        }
        let theta2 = elbow * cos2.clamp(-1.0, 1.0).acos();
        let theta1 = w[1].atan2(w[0]) - (l2 * theta2.sin()).atan2(l1 + l2 * theta2.cos());
        let raw = [theta1, theta2, psi - theta1 - theta2];
        let theta = std::array::from_fn(|i| self.nearest_centre(i, raw[i]));
        Some(BestConfiguration {
            margin: self.configuration_margin(theta),
            theta,
        })
    }

    /// θ + 2πk for the integer k that brings θ nearest the centre of joint i's limits.
    fn nearest_centre(&self, i: usize, theta: f64) -> f64 {
        theta + TAU * ((self.centre[i] - theta) / TAU).round()
    }

    /// Golden-section search for the maximum of one branch's margin over ψ ∈ [a, b];
    /// returns the best ψ seen, never worse than `start`.
    fn golden_section(&self, x: [f64; 2], elbow: f64, mut a: f64, mut b: f64, start: f64) -> f64 {
        const INV_PHI: f64 = 0.618_033_988_749_894_8;
        let f = |psi: f64| self.branch_margin(x, psi, elbow);
        let mut best = (start, f(start));
        let mut c = b - INV_PHI * (b - a);
        let mut d = a + INV_PHI * (b - a);
        let (mut fc, mut fd) = (f(c), f(d));
        for _ in 0..GOLDEN_ITERATIONS {
            if fc >= fd {
                b = d;
                d = c;
                fd = fc;
                c = b - INV_PHI * (b - a);
                fc = f(c);
            } else {
                a = c;
                c = d;
                fc = fd;
                d = a + INV_PHI * (b - a);
                fd = f(d);
            }
            for (p, v) in [(c, fc), (d, fd)] {
                if v > best.1 {
                    best = (p, v);
                }
            }
        }
        best.0
    }
}

/// Bisects [a, b], with value(a) ≥ 0 > value(b) or value(a) < 0 ≤ value(b), down to
/// the last bracket (a', b') whose ends keep the signs of a and b.
fn bisect(
    value: &mut impl FnMut(f64) -> Result<f64, FeasibilityError>,
    mut a: f64,
    mut b: f64,
) -> Result<(f64, f64), FeasibilityError> {
    let a_infeasible = value(a)? < 0.0;
    for _ in 0..BISECTION_ITERATIONS {
        let mid = 0.5 * (a + b);
        if mid <= a || mid >= b {
            break;
        }
        if (value(mid)? < 0.0) == a_infeasible {
            a = mid;
        } else {
            b = mid;
        }
    }
    Ok((a, b))
}
