//! Dormand–Prince 5(4): an explicit Runge–Kutta pair with error-controlled
//! steps, FSAL and 4th-order dense output.
//!
//! The method's coefficients are in `tableau`, its settings in `options`;
//! dense output and step-size control as in Hairer, Nørsett & Wanner's code
//! DOPRI5 (*Solving Ordinary Differential Equations I*, 2nd ed., sections
//! II.6 and II.4, with the PI controller of section IV.2).

mod options;
mod tableau;

pub use options::{Dopri5Options, MIN_RTOL, StepController};

use super::sampling::Emitter;
use super::{Control, Integrator, OdeSystem, Outcome, Output, Stats, combine, eval_rhs, start};
use crate::SimError;
use tableau::{A, C, D, E};

/// Dormand–Prince 5(4) integrator with its buffers for one state dimension.
///
/// Each step evaluates six new stages (the seventh is the next step's first,
/// FSAL), propagates the 5th-order solution and estimates the local error with
/// the embedded 4th-order one. Samples inside a step come from the 4th-order
/// continuous extension `y(t + θh) = y + θ(r₁ + (1−θ)(r₂ + θ(r₃ + (1−θ) r₄)))`,
/// so the steps are never shortened to hit the sample grid.
#[derive(Debug, Clone)]
pub struct Dopri5 {
    options: Dopri5Options,
    /// Time of `y` (s).
    t: f64,
    /// State at the start of the current step.
    y: Vec<f64>,
    /// Candidate state at the end of the current step.
    y_new: Vec<f64>,
    /// Stage input for stages 2–6.
    stage: Vec<f64>,
    /// Stage derivatives `k₁ … k₇`.
    k: [Vec<f64>; 7],
    /// Dense-output coefficients `r₁ … r₄` of the last accepted step.
    dense: [Vec<f64>; 4],
    /// Dense-output sample.
    sample: Vec<f64>,
    stats: Stats,
}

impl Dopri5 {
    /// An integrator for states of dimension `dim` (≥ 1); allocates all its buffers.
    ///
    /// # Errors
    /// `dim == 0` or an option outside its documented range.
    pub fn new(dim: usize, options: Dopri5Options) -> Result<Self, SimError> {
        if dim == 0 {
            return Err(SimError::TooFew {
                what: "state dimension",
                min: 1,
                got: 0,
            });
        }
        options.validate()?;
        let buf = || vec![0.0; dim];
        Ok(Self {
            options,
            t: f64::NAN,
            y: buf(),
            y_new: buf(),
            stage: buf(),
            k: std::array::from_fn(|_| buf()),
            dense: std::array::from_fn(|_| buf()),
            sample: buf(),
            stats: Stats::default(),
        })
    }

    /// The settings.
    #[must_use]
    pub fn options(&self) -> &Dopri5Options {
        &self.options
    }

    /// Starting step (Hairer, Nørsett & Wanner II.4): from `‖y₀‖`, `‖f₀‖` and a
    /// difference estimate of `‖f′‖` after one explicit Euler step; `k₁` holds `f₀`.
    fn starting_step<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t0: f64,
    ) -> Result<f64, SimError<S::Error>> {
        let Dopri5Options { rtol, atol, .. } = self.options;
        let y = &self.y;
        let d0 = weighted_rms(rtol, atol, |i| y[i], y, y);
        let d1 = weighted_rms(rtol, atol, |i| self.k[0][i], y, y);
        // A non-finite derivative at or next to y₀ leaves no step size (the
        // estimate would be NaN, and NaN.min(max_step) = max_step): report it
        // at t0, with h = 0 for the derivative at y₀ itself.
        if !d1.is_finite() {
            return Err(SimError::NonFiniteState { t: t0, h: 0.0 });
        }
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        let h0 = h0.min(self.options.max_step);
        combine(&mut self.stage, &self.y, h0, &[(1.0, &self.k[0])]);
        let (k0, rest) = self.k.split_at_mut(1);
        eval_rhs(system, &mut self.stats, t0 + h0, &self.stage, &mut rest[0])?;
        let (k0, k1) = (&k0[0], &rest[0]);
        let d2 = weighted_rms(rtol, atol, |i| (k1[i] - k0[i]) / h0, &self.y, &self.y);
        if !d2.is_finite() {
            return Err(SimError::NonFiniteState { t: t0, h: h0 });
        }
        let d12 = d1.max(d2);
        let h1 = if d12 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d12).powf(1.0 / 5.0)
        };
        Ok((100.0 * h0).min(h1).min(self.options.max_step))
    }

    /// One trial step of size `h` from `(t, y)` with `k₁ = f(t, y)`: fills `k₂ … k₇`
    /// and `y_new`, and returns the weighted RMS of the local error estimate.
    fn try_step<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t: f64,
        h: f64,
    ) -> Result<f64, SimError<S::Error>> {
        for s in 1..7 {
            let (done, rest) = self.k.split_at_mut(s);
            let mut terms: [(f64, &[f64]); 6] = [(0.0, &[]); 6];
            for (term, (a, k)) in terms.iter_mut().zip(A[s].iter().zip(done.iter())) {
                *term = (*a, k);
            }
            let input = if s == 6 {
                &mut self.y_new
            } else {
                &mut self.stage
            };
            combine(input, &self.y, h, &terms[..s]);
            eval_rhs(system, &mut self.stats, t + C[s] * h, input, &mut rest[0])?;
        }
        let k = &self.k;
        let local_error = |i: usize| h * E.iter().zip(k).map(|(e, kj)| e * kj[i]).sum::<f64>();
        let Dopri5Options { rtol, atol, .. } = self.options;
        Ok(weighted_rms(rtol, atol, local_error, &self.y, &self.y_new))
    }

    /// Dense-output coefficients of the accepted step of size `h` (Hairer's DOPRI5):
    /// `r₁ = y₁ − y₀`, `r₂ = h k₁ − r₁`, `r₃ = r₁ − h k₇ − r₂`, `r₄ = h Σ dⱼ kⱼ`.
    fn prepare_dense(&mut self, h: f64) {
        let [r1, r2, r3, r4] = &mut self.dense;
        let k = &self.k;
        for i in 0..self.y.len() {
            let dy = self.y_new[i] - self.y[i];
            let bspl = h * k[0][i] - dy;
            r1[i] = dy;
            r2[i] = bspl;
            r3[i] = dy - h * k[6][i] - bspl;
            r4[i] = h * D.iter().zip(k).map(|(d, kj)| d * kj[i]).sum::<f64>();
        }
    }

    /// Writes the continuous extension at `θ ∈ [0, 1]` of the last accepted step to `sample`.
    fn interpolate(&mut self, theta: f64) {
        let [r1, r2, r3, r4] = &self.dense;
        let theta1 = 1.0 - theta;
        for i in 0..self.y.len() {
            self.sample[i] =
                self.y[i] + theta * (r1[i] + theta1 * (r2[i] + theta * (r3[i] + theta1 * r4[i])));
        }
    }

    /// Emits the samples due in `(t, t_new]` after an accepted step; returns
    /// whether the callback stopped, in which case `(self.t, y)` is that sample.
    fn emit_step<E, F>(
        &mut self,
        t: f64,
        t_new: f64,
        emitter: &mut Emitter,
        callback: &mut F,
    ) -> Result<bool, SimError<E>>
    where
        F: FnMut(f64, &[f64]) -> Result<Control, E>,
    {
        let mut dense_ready = false;
        while let Some(ts) = emitter.next_due(t_new) {
            let at_end = ts == t_new;
            let control = if at_end {
                emitter.emit(ts, &self.y_new, callback)?
            } else {
                if !dense_ready {
                    self.prepare_dense(t_new - t);
                    dense_ready = true;
                }
                self.interpolate((ts - t) / (t_new - t));
                emitter.emit(ts, &self.sample, callback)?
            };
            if control == Control::Stop {
                if at_end {
                    std::mem::swap(&mut self.y, &mut self.y_new);
                } else {
                    self.y.copy_from_slice(&self.sample);
                }
                self.t = ts;
                return Ok(true);
            }
        }
        Ok(false)
    }

    /// The outcome at the current time.
    fn outcome(&self, stopped: bool) -> Outcome {
        Outcome {
            t: self.t,
            stopped,
            stats: self.stats,
        }
    }
}

impl Integrator for Dopri5 {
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
        self.y.copy_from_slice(y0);
        self.t = t0;
        eval_rhs(system, &mut self.stats, t0, &self.y, &mut self.k[0])?;
        if let Some(ts) = emitter.next_due(t0) {
            if emitter.emit(ts, &self.y, &mut callback)? == Control::Stop {
                return Ok(self.outcome(true));
            }
        }

        let o = self.options;
        let beta = o.controller.beta();
        let alpha = 0.2 - 0.75 * beta;
        let mut h = match (o.fixed_step, o.initial_step) {
            (Some(h), _) => h,
            (None, Some(h)) => h.min(o.max_step),
            (None, None) => self.starting_step(system, t0)?,
        };
        // Previous accepted error (PI controller); DOPRI5 starts it at 1e-4.
        let mut err_prev: f64 = 1e-4;
        let mut rejected_last = false;
        let mut stage_failures = 0;
        let mut stage_error = None;

        while self.t < t1 {
            let t = self.t;
            if self.stats.accepted_steps + self.stats.rejected_steps >= o.max_steps {
                return Err(SimError::TooManySteps {
                    t,
                    max_steps: o.max_steps,
                });
            }
            let h_min = o.min_step.max(16.0 * f64::EPSILON * t.abs());
            if h < h_min {
                // Steps that keep running into a system error shrink towards the
                // time it starts at; report that error, not the underflow.
                return Err(stage_error.take().unwrap_or(SimError::StepSizeUnderflow {
                    t,
                    h,
                    h_min,
                }));
            }
            // Stretch or shorten the step by up to 1 % to land on t1 (DOPRI5's rule).
            let last = t + 1.01 * h >= t1;
            let h_try = if last { t1 - t } else { h };
            // A system error at a trial stage (not at an accepted state) is a
            // rejection: the stage states of an explicit Runge–Kutta step can
            // leave the system's domain (for example a matrix that must stay
            // positive definite) while the solution does not. The step is
            // retried 4× shorter, up to `MAX_STAGE_RETRIES` times in a row.
            let err = match self.try_step(system, t, h_try) {
                Ok(err) => {
                    stage_failures = 0;
                    err
                }
                Err(e @ SimError::System { .. })
                    if o.fixed_step.is_none() && stage_failures < MAX_STAGE_RETRIES =>
                {
                    stage_error = Some(e);
                    stage_failures += 1;
                    self.stats.rejected_steps += 1;
                    h = h_try * 0.25;
                    rejected_last = true;
                    continue;
                }
                Err(e) => return Err(e),
            };
            if !err.is_finite() {
                return Err(SimError::NonFiniteState { t, h: h_try });
            }

            if o.fixed_step.is_some() || err <= 1.0 {
                self.stats.accepted_steps += 1;
                let t_new = if last { t1 } else { t + h_try };
                if self.emit_step(t, t_new, &mut emitter, &mut callback)? {
                    return Ok(self.outcome(true));
                }
                std::mem::swap(&mut self.y, &mut self.y_new);
                self.k.swap(0, 6);
                self.t = t_new;
                if o.fixed_step.is_none() {
                    let mut factor = (o.safety * err.powf(-alpha) * err_prev.powf(beta))
                        .clamp(o.min_factor, o.max_factor);
                    if rejected_last {
                        factor = factor.min(1.0);
                    }
                    h = (h_try * factor).min(o.max_step);
                    err_prev = err.max(1e-4);
                    rejected_last = false;
                }
            } else {
                stage_error = None;
                self.stats.rejected_steps += 1;
                h = h_try * (o.safety * err.powf(-alpha)).max(o.min_factor);
                rejected_last = true;
            }
        }
        Ok(self.outcome(false))
    }

    fn state(&self) -> &[f64] {
        &self.y
    }

    fn stats(&self) -> Stats {
        self.stats
    }
}

/// Consecutive trial steps whose stages the system refused before the
/// integration gives up with that error (each retry is 4× shorter, so the
/// last trial stage lies within `4⁻⁸ h` of the accepted state).
const MAX_STAGE_RETRIES: usize = 8;

/// Weighted RMS norm `sqrt(mean((vᵢ / skᵢ)²))` with `skᵢ = atol + rtol · max(|aᵢ|, |bᵢ|)`.
///
/// When the plain sum of squares overflows (a ratio above about 1e154) it is
/// recomputed scaled by the largest ratio, so that a finite norm is never
/// reported as infinite; the plain sum, and so every number of a run that
/// does not overflow, is unchanged.
fn weighted_rms(rtol: f64, atol: f64, v: impl Fn(usize) -> f64, a: &[f64], b: &[f64]) -> f64 {
    let ratio = |i: usize| v(i) / (atol + rtol * a[i].abs().max(b[i].abs()));
    let n = a.len() as f64;
    let sum: f64 = (0..a.len()).map(|i| ratio(i).powi(2)).sum();
    if sum.is_finite() {
        return (sum / n).sqrt();
    }
    let largest = (0..a.len()).map(|i| ratio(i).abs()).fold(0.0, f64::max);
    if !largest.is_finite() {
        return largest;
    }
    let scaled: f64 = (0..a.len()).map(|i| (ratio(i) / largest).powi(2)).sum();
    largest * (scaled / n).sqrt()
}
