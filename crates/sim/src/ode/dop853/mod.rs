//! Dormand–Prince 8(5,3): Hairer's DOP853, an explicit Runge–Kutta pair of
//! order 8 with a combined 5th/3rd-order error estimate, FSAL and a
//! 7th-order continuous extension.
//!
//! The coefficients are in `tableau`; the error estimator and the dense
//! output as in Hairer, Nørsett & Wanner's code DOP853 (*Solving Ordinary
//! Differential Equations I*, 2nd ed., sections II.5 and II.6); the
//! step loop, its step-size control and the options are shared with DOPRI5
//! (`ode/embedded.rs`, `ode/options.rs`).

mod tableau;

use super::embedded::{Embedded, Scheme, Tolerance};
use super::{
    AdaptiveOptions, Control, Integrator, OdeSystem, Outcome, Output, Stats, combine, eval_rhs,
};
use crate::SimError;
use tableau::{A, C, D, E3, E5, EXTENDED, STAGES};

/// Dormand–Prince 8(5,3) integrator (Hairer's DOP853) with its buffers for one
/// state dimension.
///
/// Each step evaluates twelve new stages: eleven for the 8th-order solution
/// `y_new = y + h Σⱼ bⱼ kⱼ` and `f(t + h, y_new)`, the next step's first (FSAL).
/// The local error is Hairer's combination of a 5th-order estimate
/// `e₅ = h Σⱼ eⱼ kⱼ` and a 3rd-order one `e₃ = h Σⱼ (bⱼ − b̂ⱼ) kⱼ`:
/// `err = ‖e₅‖² / sqrt(‖e₅‖² + 0.01 ‖e₃‖²)` in the weighted RMS norm, which
/// behaves like `O(h⁸)` as `h → 0`; the step size follows it with exponent
/// `1/8` ([`StepController`](super::StepController)).
///
/// Samples inside a step come from the 7th-order continuous extension
/// `y(t + θh) = y + θ(r₁ + θ′(r₂ + θ(r₃ + θ′(r₄ + θ(r₅ + θ′(r₆ + θ r₇))))))`,
/// `θ′ = 1 − θ`, which needs three more stages; they are evaluated only for a
/// step that has a sample strictly inside it, so a step costs 12 or 15
/// evaluations of the right-hand side.
///
/// Departure from Hairer's code: the FSAL stage `f(t + h, y_new)` is
/// evaluated as part of the trial step, before the error test, so that a
/// system error there rejects the step like any other stage's (DOPRI5's
/// behaviour here); a rejected step thus costs 12 evaluations, not 11.
#[derive(Debug, Clone)]
pub struct Dop853(Embedded<Stages>);

impl Dop853 {
    /// An integrator for states of dimension `dim` (≥ 1); allocates all its buffers.
    ///
    /// # Errors
    /// `dim == 0` or an option outside its documented range
    /// ([`AdaptiveOptions::validate`]).
    pub fn new(dim: usize, options: AdaptiveOptions) -> Result<Self, SimError> {
        Embedded::new(dim, options).map(Self)
    }

    /// The settings.
    #[must_use]
    pub fn options(&self) -> &AdaptiveOptions {
        &self.0.options
    }
}

/// The stages of DOP853 and the coefficients of its continuous extension.
#[derive(Debug, Clone)]
struct Stages {
    /// Stage input.
    stage: Vec<f64>,
    /// Stage derivatives `k₁ … k₁₆` (`k₁₃ = f(t + h, y_new)`; `k₁₄ … k₁₆` for dense output).
    k: [Vec<f64>; EXTENDED],
    /// Dense-output coefficients `r₁ … r₇` of the last prepared step.
    dense: [Vec<f64>; 7],
    /// The local error estimates `e₅`, `e₃` of the last trial step.
    error: [Vec<f64>; 2],
}

impl Stages {
    /// Writes `stage = y + h Σⱼ aₛⱼ kⱼ` (row `s`, 0-based, over its nonzero
    /// entries) and evaluates `kₛ = f(t + cₛ h, stage)`; the stage input goes
    /// to `input` when given (the step's solution), else to `self.stage`.
    fn stage<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        stats: &mut Stats,
        s: usize,
        t: f64,
        h: f64,
        y: &[f64],
        input: Option<&mut [f64]>,
    ) -> Result<(), SimError<S::Error>> {
        let (done, rest) = self.k.split_at_mut(s);
        let mut terms: [(f64, &[f64]); EXTENDED - 1] = [(0.0, &[]); EXTENDED - 1];
        let mut n = 0;
        for (a, k) in A[s].iter().zip(done.iter()) {
            if *a != 0.0 {
                terms[n] = (*a, k);
                n += 1;
            }
        }
        let input = input.unwrap_or(&mut self.stage[..]);
        combine(input, y, h, &terms[..n]);
        eval_rhs(system, stats, t + C[s] * h, input, &mut rest[0])
    }
}

impl Scheme for Stages {
    const ORDER: f64 = 8.0;
    const PI_WEIGHT: f64 = 0.2;

    fn new(dim: usize) -> Self {
        let buf = || vec![0.0; dim];
        Self {
            stage: buf(),
            k: std::array::from_fn(|_| buf()),
            dense: std::array::from_fn(|_| buf()),
            error: std::array::from_fn(|_| buf()),
        }
    }

    fn first_stage(&self) -> &[f64] {
        &self.k[0]
    }

    fn first_stage_mut(&mut self) -> &mut [f64] {
        &mut self.k[0]
    }

    /// Fills `k₂ … k₁₃`; returns Hairer's combined error
    /// `‖e₅‖² / sqrt(‖e₅‖² + 0.01 ‖e₃‖²)`.
    fn try_step<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        stats: &mut Stats,
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &mut [f64],
        tolerance: Tolerance,
    ) -> Result<f64, SimError<S::Error>> {
        for s in 1..STAGES {
            self.stage(system, stats, s, t, h, y, None)?;
        }
        self.stage(system, stats, STAGES, t, h, y, Some(y_new))?;
        let [e5, e3] = &mut self.error;
        weighted_sum(e5, h, &E5, &self.k);
        weighted_sum(e3, h, &E3, &self.k);
        let (e5, e3) = (&self.error[0], &self.error[1]);
        let err5 = tolerance.rms(|i| e5[i], y, y_new);
        let err3 = tolerance.rms(|i| e3[i], y, y_new);
        if !(err5.is_finite() && err3.is_finite()) {
            return Ok(err5 + err3);
        }
        if err5 == 0.0 {
            return Ok(0.0);
        }
        Ok(err5 * (err5 / err5.hypot(0.1 * err3)))
    }

    fn advance(&mut self) {
        self.k.swap(0, STAGES);
    }

    /// Evaluates `k₁₄, k₁₅, k₁₆` and forms Hairer's coefficients
    /// `r₁ = y₁ − y₀`, `r₂ = h k₁ − r₁`, `r₃ = r₁ − h k₁₃ − r₂`,
    /// `r₃₊ₘ = h Σⱼ d₍₃₊ₘ₎ⱼ kⱼ` (`m = 1 … 4`).
    fn prepare_dense<S: OdeSystem + ?Sized>(
        &mut self,
        system: &mut S,
        stats: &mut Stats,
        t: f64,
        h: f64,
        y: &[f64],
        y_new: &[f64],
    ) -> Result<(), SimError<S::Error>> {
        for s in STAGES + 1..EXTENDED {
            self.stage(system, stats, s, t, h, y, None)?;
        }
        let [r1, r2, r3, rest @ ..] = &mut self.dense;
        let k = &self.k;
        for i in 0..y.len() {
            let dy = y_new[i] - y[i];
            let bspl = h * k[0][i] - dy;
            r1[i] = dy;
            r2[i] = bspl;
            r3[i] = dy - h * k[STAGES][i] - bspl;
        }
        for (r, d) in rest.iter_mut().zip(&D) {
            weighted_sum(r, h, d, k);
        }
        Ok(())
    }

    fn interpolate(&self, theta: f64, y: &[f64], out: &mut [f64]) {
        let [r1, r2, r3, r4, r5, r6, r7] = &self.dense;
        let t1 = 1.0 - theta;
        for i in 0..y.len() {
            let inner = r4[i] + theta * (r5[i] + t1 * (r6[i] + theta * r7[i]));
            out[i] = y[i] + theta * (r1[i] + t1 * (r2[i] + theta * (r3[i] + t1 * inner)));
        }
    }
}

/// Writes `out = h Σⱼ wⱼ kⱼ` over the nonzero weights (a loop per stage over
/// the components, which vectorizes).
fn weighted_sum(out: &mut [f64], h: f64, weights: &[f64], k: &[Vec<f64>]) {
    out.fill(0.0);
    for (w, kj) in weights.iter().zip(k) {
        if *w != 0.0 {
            for (o, x) in out.iter_mut().zip(kj) {
                *o += w * x;
            }
        }
    }
    for o in out.iter_mut() {
        *o *= h;
    }
}

impl Integrator for Dop853 {
    fn dim(&self) -> usize {
        self.0.dim()
    }

    fn integrate<S, F>(
        &mut self,
        system: &mut S,
        t0: f64,
        y0: &[f64],
        t1: f64,
        output: Output,
        callback: F,
    ) -> Result<Outcome, SimError<S::Error>>
    where
        S: OdeSystem + ?Sized,
        F: FnMut(f64, &[f64]) -> Result<Control, S::Error>,
    {
        self.0.integrate(system, t0, y0, t1, output, callback)
    }

    fn state(&self) -> &[f64] {
        self.0.state()
    }

    fn stats(&self) -> Stats {
        self.0.stats()
    }
}
