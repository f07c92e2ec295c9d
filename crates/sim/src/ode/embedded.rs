//! What the embedded Runge–Kutta pairs share: the error-controlled step loop,
//! the starting step, the sample emission from dense output and the weighted
//! error norm (Hairer, Nørsett & Wanner, *Solving Ordinary Differential
//! Equations I*, 2nd ed., sections II.4 and II.6, with the PI controller of
//! section IV.2, as in their codes DOPRI5 and DOP853).
//!
//! A pair ([`Scheme`]) holds its stages and knows how to take one trial step,
//! its error estimate and its continuous extension; [`Embedded`] holds the
//! state, the options and the counters, and drives the pair.

use super::sampling::Emitter;
use super::{
    AdaptiveOptions, Control, OdeSystem, Outcome, Output, Stats, combine, eval_rhs, start,
};
use crate::SimError;

/// An explicit embedded Runge–Kutta pair with FSAL and dense output, with its
/// stage buffers for one state dimension.
pub(super) trait Scheme {
    /// `p` of the step-size rule `h_new = h · safety · err^(−1/p)` and of the
    /// starting step `(0.01 / ‖f′‖)^(1/p)`: 5 for DOPRI5, 8 for DOP853.
    const ORDER: f64;
    /// `w` of the PI controller's exponent `α = 1/p − w β` (Hairer's codes:
    /// 3/4 for DOPRI5, 1/5 for DOP853).
    const PI_WEIGHT: f64;

    /// The stage buffers for states of dimension `dim`.
    fn new(dim: usize) -> Self;

    /// `f(t, y)` at the start of the current step.
    fn first_stage(&self) -> &[f64];

    /// Where `f(t0, y0)` is written before the first step.
    fn first_stage_mut(&mut self) -> &mut [f64];

    /// One trial step of size `h` from `(t, y)` with [`Scheme::first_stage`]
    /// `= f(t, y)`: writes the propagated solution to `y_new`, evaluates the
    /// last stage `f(t + h, y_new)` (the next step's first, FSAL) and returns
    /// the weighted RMS of the local error estimate (≤ 1: accept).
    fn try_step<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        stats: &mut Stats,
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &mut [f64],
        tolerance: Tolerance,
    ) -> Result<f64, SimError<S::Error>>;

    /// After an accepted step: its last stage becomes the next step's first.
    fn advance(&mut self);

    /// Prepares the continuous extension of the accepted step `(t, y) → (t + h, y_new)`
    /// (may evaluate further stages).
    fn prepare_dense<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        stats: &mut Stats,
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &[f64],
    ) -> Result<(), SimError<S::Error>>;

    /// Writes the continuous extension at `θ ∈ [0, 1]` of the prepared step
    /// (which started at `y`) to `out`.
    fn interpolate(&self, theta: f64, y: &[f64], out: &mut [f64]);
}

/// The tolerances of the weighted norm: `skᵢ = atol + rtol · max(|yᵢ|, |y_newᵢ|)`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Tolerance {
    pub(super) rtol: f64,
    pub(super) atol: f64,
}

impl Tolerance {
    /// [`weighted_rms`] of `v` against the scales of `a` and `b`.
    pub(super) fn rms(self, v: impl Fn(usize) -> f64, a: &[f64], b: &[f64]) -> f64 {
        weighted_rms(self.rtol, self.atol, v, a, b)
    }
}

/// An embedded pair `M` with its state, settings and counters.
#[derive(Debug, Clone)]
pub(super) struct Embedded<M> {
    pub(super) options: AdaptiveOptions,
    /// Time of `y` (s).
    t: f64,
    /// State at the start of the current step.
    y: Vec<f64>,
    /// Candidate state at the end of the current step.
    y_new: Vec<f64>,
    /// Dense-output sample (and the starting step's Euler stage).
    sample: Vec<f64>,
    method: M,
    stats: Stats,
}

impl<M: Scheme> Embedded<M> {
    /// The integrator for states of dimension `dim` (≥ 1); allocates all its buffers.
    pub(super) fn new(dim: usize, options: AdaptiveOptions) -> Result<Self, SimError> {
        if dim == 0 {
            return Err(SimError::TooFew {
                what: "state dimension",
                min: 1,
                got: 0,
            });
        }
        options.validate()?;
        Ok(Self {
            options,
            t: f64::NAN,
            y: vec![0.0; dim],
            y_new: vec![0.0; dim],
            sample: vec![0.0; dim],
            method: M::new(dim),
            stats: Stats::default(),
        })
    }

    pub(super) fn dim(&self) -> usize {
        self.y.len()
    }

    pub(super) fn state(&self) -> &[f64] {
        &self.y
    }

    pub(super) fn stats(&self) -> Stats {
        self.stats
    }

    fn tolerance(&self) -> Tolerance {
        Tolerance {
            rtol: self.options.rtol,
            atol: self.options.atol,
        }
    }

    /// Starting step (Hairer, Nørsett & Wanner II.4): from `‖y₀‖`, `‖f₀‖` and a
    /// difference estimate of `‖f′‖` after one explicit Euler step; the first
    /// stage holds `f₀`, `y_new` receives `f` after the Euler step.
    fn starting_step<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        t0: f64,
    ) -> Result<f64, SimError<S::Error>> {
        let tol = self.tolerance();
        let y = &self.y;
        let f0 = self.method.first_stage();
        let d0 = tol.rms(|i| y[i], y, y);
        let d1 = tol.rms(|i| f0[i], y, y);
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
        combine(&mut self.sample, &self.y, h0, &[(1.0, f0)]);
        eval_rhs(
            system,
            &mut self.stats,
            t0 + h0,
            &self.sample,
            &mut self.y_new,
        )?;
        let (f0, f1) = (self.method.first_stage(), &self.y_new);
        let d2 = tol.rms(|i| (f1[i] - f0[i]) / h0, &self.y, &self.y);
        if !d2.is_finite() {
            return Err(SimError::NonFiniteState { t: t0, h: h0 });
        }
        let d12 = d1.max(d2);
        let h1 = if d12 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d12).powf(1.0 / M::ORDER)
        };
        Ok((100.0 * h0).min(h1).min(self.options.max_step))
    }

    /// Emits the samples due in `(t, t_new]` after an accepted step; returns
    /// whether the callback stopped, in which case `(self.t, y)` is that sample.
    fn emit_step<S, F>(
        &mut self,
        system: &mut S,
        t: f64,
        t_new: f64,
        emitter: &mut Emitter,
        callback: &mut F,
    ) -> Result<bool, SimError<S::Error>>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(f64, &[f64]) -> Result<Control, S::Error>,
    {
        let mut dense_ready = false;
        while let Some(ts) = emitter.next_due(t_new) {
            let at_end = ts == t_new;
            let control = if at_end {
                emitter.emit(ts, &self.y_new, callback)?
            } else {
                if !dense_ready {
                    self.method.prepare_dense(
                        system,
                        &mut self.stats,
                        t,
                        t_new - t,
                        &self.y,
                        &self.y_new,
                    )?;
                    dense_ready = true;
                }
                self.method
                    .interpolate((ts - t) / (t_new - t), &self.y, &mut self.sample);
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

    /// [`Integrator::integrate`](super::Integrator::integrate) with the pair `M`.
    pub(super) fn integrate<S, F>(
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
        eval_rhs(
            system,
            &mut self.stats,
            t0,
            &self.y,
            self.method.first_stage_mut(),
        )?;
        if let Some(ts) = emitter.next_due(t0) {
            if emitter.emit(ts, &self.y, &mut callback)? == Control::Stop {
                return Ok(self.outcome(true));
            }
        }

        let o = self.options;
        let tol = self.tolerance();
        let beta = o.controller.beta();
        let alpha = 1.0 / M::ORDER - M::PI_WEIGHT * beta;
        let mut h = match (o.fixed_step, o.initial_step) {
            (Some(h), _) => h,
            (None, Some(h)) => h.min(o.max_step),
            (None, None) => self.starting_step(system, t0)?,
        };
        // Previous accepted error (PI controller); Hairer's codes start it at 1e-4.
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
            // Stretch or shorten the step by up to 1 % to land on t1 (Hairer's rule).
            let last = t + 1.01 * h >= t1;
            let h_try = if last { t1 - t } else { h };
            // A system error at a trial stage (not at an accepted state) is a
            // rejection: the stage states of an explicit Runge–Kutta step can
            // leave the system's domain (for example a matrix that must stay
            // positive definite) while the solution does not. The step is
            // retried 4× shorter, up to `MAX_STAGE_RETRIES` times in a row.
            let trial = self.method.try_step(
                system,
                &mut self.stats,
                t,
                h_try,
                &self.y,
                &mut self.y_new,
                tol,
            );
            let err = match trial {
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
                if self.emit_step(system, t, t_new, &mut emitter, &mut callback)? {
                    return Ok(self.outcome(true));
                }
                std::mem::swap(&mut self.y, &mut self.y_new);
                self.method.advance();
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
