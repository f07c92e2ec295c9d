//! The classic 4th-order Runge–Kutta method with a fixed step.

use super::{Control, Integrator, OdeSystem, Outcome, Output, Stats, combine, eval_rhs, start};
use crate::SimError;

/// Nodes `cᵢ`.
const C: [f64; 4] = [0.0, 0.5, 0.5, 1.0];

/// Stage coefficients `aᵢⱼ` (row `i` uses columns `j < i`).
const A: [[f64; 3]; 4] = [[0.0; 3], [0.5, 0.0, 0.0], [0.0, 0.5, 0.0], [0.0, 0.0, 1.0]];

/// Weights `bⱼ`.
const B: [f64; 4] = [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0];

/// Relative slack within which a sample interval counts as a multiple of the step.
const MULTIPLE_SLACK: f64 = 1e-9;

/// Fixed-step classic Runge–Kutta integrator with its buffers for one state dimension:
/// `y_{n+1} = y_n + h (k₁ + 2k₂ + 2k₃ + k₄) / 6`, four right-hand-side calls per step.
///
/// With [`Output::Grid`] the sample interval `Δ` must be an integer multiple `m`
/// of the step (within a relative 1e-9); the step is then taken as exactly `Δ/m`
/// and the steps end on the sample times `t0 + kΔ` themselves. The last step is
/// shortened to end on `t1`.
#[derive(Debug, Clone)]
pub struct Rk4 {
    step: f64,
    /// Time of `y` (s).
    t: f64,
    y: Vec<f64>,
    y_new: Vec<f64>,
    stage: Vec<f64>,
    k: [Vec<f64>; 4],
    stats: Stats,
}

impl Rk4 {
    /// An integrator for states of dimension `dim` (≥ 1) with step `step` (s,
    /// finite and > 0); allocates all its buffers.
    ///
    /// # Errors
    /// `dim == 0` or a step that is not finite and positive.
    pub fn new(dim: usize, step: f64) -> Result<Self, SimError> {
        if dim == 0 {
            return Err(SimError::TooFew {
                what: "state dimension",
                min: 1,
                got: 0,
            });
        }
        if !(step.is_finite() && step > 0.0) {
            return Err(SimError::InvalidOption {
                name: "step",
                value: step,
                why: "must be finite and > 0",
            });
        }
        let buf = || vec![0.0; dim];
        Ok(Self {
            step,
            t: f64::NAN,
            y: buf(),
            y_new: buf(),
            stage: buf(),
            k: std::array::from_fn(|_| buf()),
            stats: Stats::default(),
        })
    }

    /// The step (s).
    #[must_use]
    pub fn step(&self) -> f64 {
        self.step
    }

    /// One step of size `h` from `(t, y)` into `y_new`.
    fn take_step<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
    ) -> Result<(), SimError<S::Error>> {
        for s in 0..4 {
            let (done, rest) = self.k.split_at_mut(s);
            let input = if s == 0 {
                &self.y
            } else {
                let mut terms: [(f64, &[f64]); 3] = [(0.0, &[]); 3];
                for (term, (a, k)) in terms.iter_mut().zip(A[s].iter().zip(done.iter())) {
                    *term = (*a, k);
                }
                combine(&mut self.stage, &self.y, h, &terms[..s]);
                &self.stage
            };
            eval_rhs(system, &mut self.stats, t + C[s] * h, input, &mut rest[0])?;
        }
        let [k1, k2, k3, k4] = &self.k;
        let terms = [(B[0], &k1[..]), (B[1], k2), (B[2], k3), (B[3], k4)];
        combine(&mut self.y_new, &self.y, h, &terms);
        Ok(())
    }
}

impl Integrator for Rk4 {
    fn dim(&self) -> usize {
        self.y.len()
    }

    fn integrate<S, F>(
        &mut self,
        system: &mut S,
        t0: f64,
        y0: &[f64],
        t1: f64,
        output: Output,
        mut callback: F,
    ) -> Result<Outcome, SimError<S::Error>>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(f64, &[f64]) -> Result<Control, S::Error>,
    {
        self.stats = Stats::default();
        let mut emitter = start(self.dim(), system, t0, y0, t1, output)?;
        // Steps are laid out per interval [t0 + kL, t0 + (k+1)L], m steps each.
        let (interval, per_interval) = match output {
            Output::Steps => (self.step, 1),
            Output::Grid { dt } => {
                let m = (dt / self.step).round();
                if !(m >= 1.0 && (m * self.step - dt).abs() <= MULTIPLE_SLACK * dt) {
                    return Err(SimError::InvalidSampleInterval {
                        dt,
                        why: "must be an integer multiple of the RK4 step",
                    });
                }
                (dt, m as u64)
            }
        };
        let h = interval / per_interval as f64;
        let outcome = |s: &Self, stopped| Outcome {
            t: s.t,
            stopped,
            stats: s.stats,
        };

        self.y.copy_from_slice(y0);
        self.t = t0;
        if let Some(ts) = emitter.next_due(t0) {
            if emitter.emit(ts, &self.y, &mut callback)? == Control::Stop {
                return Ok(outcome(self, true));
            }
        }
        let (mut k, mut j) = (0_u64, 0_u64);
        while self.t < t1 {
            let t = self.t;
            j += 1;
            if j == per_interval {
                k += 1;
                j = 0;
            }
            // Same formula as the sample grid, so that steps end on its times exactly.
            let t_next = (t0 + k as f64 * interval + j as f64 * h).min(t1);
            if t_next <= t {
                return Err(SimError::StepSizeUnderflow {
                    t,
                    h: t_next - t,
                    h_min: 16.0 * f64::EPSILON * t.abs(),
                });
            }
            self.take_step(system, t, t_next - t)?;
            if self.y_new.iter().any(|v| !v.is_finite()) {
                return Err(SimError::NonFiniteState { t, h: t_next - t });
            }
            self.stats.accepted_steps += 1;
            std::mem::swap(&mut self.y, &mut self.y_new);
            self.t = t_next;
            while let Some(ts) = emitter.next_due(t_next) {
                // By the step layout every due sample time is t_next itself.
                if emitter.emit(ts, &self.y, &mut callback)? == Control::Stop {
                    return Ok(outcome(self, true));
                }
            }
        }
        Ok(outcome(self, false))
    }

    fn state(&self) -> &[f64] {
        &self.y
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}
