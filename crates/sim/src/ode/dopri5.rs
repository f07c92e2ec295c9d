//! Dormand–Prince 5(4): an explicit Runge–Kutta pair with error-controlled
//! steps, FSAL and 4th-order dense output.
//!
//! Coefficients from Dormand & Prince (1980) as tabulated in Hairer, Nørsett &
//! Wanner, *Solving Ordinary Differential Equations I* (2nd ed.), table II.5.2;
//! dense output and step-size control as in their code DOPRI5 (section II.6 and
//! II.4, with the PI controller of section IV.2).

use super::sampling::Emitter;
use super::{Control, Integrator, OdeSystem, Outcome, Output, Stats, combine, eval_rhs, start};
use crate::SimError;

/// Nodes `cᵢ`.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];

/// Stage coefficients `aᵢⱼ` (row `i` uses columns `j < i`); row 6 is the 5th-order
/// solution `bⱼ`, whose derivative is the next step's first stage (FSAL).
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];

/// Error weights `eⱼ = bⱼ − b̂ⱼ` (5th minus embedded 4th order), over the seven stages.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];

/// Dense-output weights `dⱼ` of the 4th-order continuous extension (Hairer's DOPRI5).
const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];

/// How the next step size follows from the error estimate.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum StepController {
    /// Integral (classic) control: `h_new = h · safety · err^(−1/5)`.
    Integral,
    /// Proportional–integral control (Gustafsson; Hairer & Wanner IV.2):
    /// `h_new = h · safety · err^(−α) · err_prev^β`, with `α = 1/5 − 3β/4`.
    /// Smoother step sequences; `beta = 0.04` is DOPRI5's default.
    ProportionalIntegral {
        /// β, in `[0, 0.2)`; 0 gives [`StepController::Integral`]. Usual value 0.04.
        beta: f64,
    },
}

impl StepController {
    /// `β` of the controller.
    fn beta(self) -> f64 {
        match self {
            Self::Integral => 0.0,
            Self::ProportionalIntegral { beta } => beta,
        }
    }
}

/// Settings of [`Dopri5`], validated by [`Dopri5::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Options {
    /// Relative tolerance, finite and ≥ 0. Usual value 1e-6.
    pub rtol: f64,
    /// Absolute tolerance (state units), finite and > 0. Usual value 1e-9.
    ///
    /// A step is accepted when `sqrt(mean((errᵢ / skᵢ)²)) ≤ 1` with
    /// `skᵢ = atol + rtol · max(|yᵢ(t)|, |yᵢ(t + h)|)`.
    pub atol: f64,
    /// Safety factor on the predicted step, in `(0, 1]`. Usual value 0.9.
    pub safety: f64,
    /// Smallest step ratio `h_new / h`, in `(0, 1)`. Usual value 0.2.
    pub min_factor: f64,
    /// Largest step ratio `h_new / h`, finite and ≥ 1. Usual value 10.
    pub max_factor: f64,
    /// Step-size controller. Usual value PI with `beta = 0.04`.
    pub controller: StepController,
    /// First step (s), finite and > 0; `None` estimates it (Hairer's starting-step
    /// algorithm, one extra right-hand-side evaluation). Usual value `None`.
    pub initial_step: Option<f64>,
    /// Smallest step (s), finite and ≥ 0; below `max(min_step, 16 ε |t|)` the
    /// integration fails with [`SimError::StepSizeUnderflow`]. Usual value 0.
    pub min_step: f64,
    /// Largest step (s), > 0 (may be infinite). Usual value `f64::INFINITY`.
    pub max_step: f64,
    /// Budget of attempted steps (accepted + rejected) per integration, ≥ 1.
    /// Usual value 100 000.
    pub max_steps: usize,
    /// Fixed step (s), finite and > 0: every step is accepted whatever its error
    /// estimate (the last one is shortened to end on `t1`). For convergence
    /// studies; `None` (the usual value) keeps the error control.
    pub fixed_step: Option<f64>,
}

impl Default for Dopri5Options {
    fn default() -> Self {
        Self {
            rtol: 1e-6,
            atol: 1e-9,
            safety: 0.9,
            min_factor: 0.2,
            max_factor: 10.0,
            controller: StepController::ProportionalIntegral { beta: 0.04 },
            initial_step: None,
            min_step: 0.0,
            max_step: f64::INFINITY,
            max_steps: 100_000,
            fixed_step: None,
        }
    }
}

impl Dopri5Options {
    /// Checks every setting against its documented range.
    fn validate(&self) -> Result<(), SimError> {
        let bad = |name, value, why| Err(SimError::InvalidOption { name, value, why });
        if !(self.rtol.is_finite() && self.rtol >= 0.0) {
            return bad("rtol", self.rtol, "must be finite and >= 0");
        }
        if !(self.atol.is_finite() && self.atol > 0.0) {
            return bad("atol", self.atol, "must be finite and > 0");
        }
        if !(self.safety > 0.0 && self.safety <= 1.0) {
            return bad("safety", self.safety, "must be in (0, 1]");
        }
        if !(self.min_factor > 0.0 && self.min_factor < 1.0) {
            return bad("min_factor", self.min_factor, "must be in (0, 1)");
        }
        if !(self.max_factor.is_finite() && self.max_factor >= 1.0) {
            return bad("max_factor", self.max_factor, "must be finite and >= 1");
        }
        let beta = self.controller.beta();
        if !(0.0..0.2).contains(&beta) {
            return bad("beta", beta, "must be in [0, 0.2)");
        }
        for (name, step) in [
            ("initial_step", self.initial_step),
            ("fixed_step", self.fixed_step),
        ] {
            if let Some(h) = step {
                if !(h.is_finite() && h > 0.0) {
                    return bad(name, h, "must be finite and > 0");
                }
            }
        }
        if !(self.min_step.is_finite() && self.min_step >= 0.0) {
            return bad("min_step", self.min_step, "must be finite and >= 0");
        }
        if !(self.max_step > 0.0 && self.max_step >= self.min_step) {
            return bad("max_step", self.max_step, "must be > 0 and >= min_step");
        }
        if self.max_steps == 0 {
            return bad("max_steps", 0.0, "must be >= 1");
        }
        Ok(())
    }
}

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
fn weighted_rms(rtol: f64, atol: f64, v: impl Fn(usize) -> f64, a: &[f64], b: &[f64]) -> f64 {
    let sum: f64 = (0..a.len())
        .map(|i| {
            let sk = atol + rtol * a[i].abs().max(b[i].abs());
            (v(i) / sk).powi(2)
        })
        .sum();
    (sum / a.len() as f64).sqrt()
}
