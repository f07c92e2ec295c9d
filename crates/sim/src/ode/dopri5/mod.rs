//! Dormand–Prince 5(4): an explicit Runge–Kutta pair with error-controlled
//! steps, FSAL and 4th-order dense output.
//!
//! The method's coefficients are in `tableau`; dense output as in Hairer,
//! Nørsett & Wanner's code DOPRI5 (*Solving Ordinary Differential Equations
//! I*, 2nd ed., section II.6); the step loop, its step-size control and the
//! options are shared with DOP853 (`ode/embedded.rs`, `ode/options.rs`).

mod tableau;

use super::embedded::{Embedded, Scheme, Tolerance};
use super::{
    AdaptiveOptions, Control, Integrator, OdeSystem, Outcome, Output, Stats, combine, eval_rhs,
};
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
pub struct Dopri5(Embedded<Stages>);

impl Dopri5 {
    /// An integrator for states of dimension `dim` (≥ 1); allocates all its buffers.
    ///
    /// # Errors
    /// `dim == 0` or an option outside its documented range.
    pub fn new(dim: usize, options: AdaptiveOptions) -> Result<Self, SimError> {
        Embedded::new(dim, options).map(Self)
    }

    /// The settings.
    #[must_use]
    pub fn options(&self) -> &AdaptiveOptions {
        &self.0.options
    }
}

/// The stages of DOPRI5 and the coefficients of its continuous extension.
#[derive(Debug, Clone)]
struct Stages {
    /// Stage input for stages 2–6.
    stage: Vec<f64>,
    /// Stage derivatives `k₁ … k₇`.
    k: [Vec<f64>; 7],
    /// Dense-output coefficients `r₁ … r₄` of the last accepted step.
    dense: [Vec<f64>; 4],
}

impl Scheme for Stages {
    const ORDER: f64 = 5.0;
    const PI_WEIGHT: f64 = 0.75;

    fn new(dim: usize) -> Self {
        let buf = || vec![0.0; dim];
        Self {
            stage: buf(),
            k: std::array::from_fn(|_| buf()),
            dense: std::array::from_fn(|_| buf()),
        }
    }

    fn first_stage(&self) -> &[f64] {
        &self.k[0]
    }

    fn first_stage_mut(&mut self) -> &mut [f64] {
        &mut self.k[0]
    }

    /// Fills `k₂ … k₇` (`k₇ = f(t + h, y_new)`); the error estimate is
    /// `h Σ eⱼ kⱼ`, 5th minus embedded 4th order.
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
        for s in 1..7 {
            let (done, rest) = self.k.split_at_mut(s);
            let mut terms: [(f64, &[f64]); 6] = [(0.0, &[]); 6];
            for (term, (a, k)) in terms.iter_mut().zip(A[s].iter().zip(done.iter())) {
                *term = (*a, k);
            }
            let input = if s == 6 { &mut *y_new } else { &mut self.stage };
            combine(input, y, h, &terms[..s]);
            eval_rhs(system, stats, t + C[s] * h, input, &mut rest[0])?;
        }
        let k = &self.k;
        let local_error = |i: usize| h * E.iter().zip(k).map(|(e, kj)| e * kj[i]).sum::<f64>();
        Ok(tolerance.rms(local_error, y, y_new))
    }

    fn advance(&mut self) {
        self.k.swap(0, 6);
    }

    /// Dense-output coefficients (Hairer's DOPRI5): `r₁ = y₁ − y₀`,
    /// `r₂ = h k₁ − r₁`, `r₃ = r₁ − h k₇ − r₂`, `r₄ = h Σ dⱼ kⱼ`.
    fn prepare_dense<S: OdeSystem + ?Sized>(
        &mut self,
        _system: &mut S,
        _stats: &mut Stats,
        _t: f64,
        h: f64,
        y: &[f64],
        y_new: &[f64],
    ) -> Result<(), SimError<S::Error>> {
        let [r1, r2, r3, r4] = &mut self.dense;
        let k = &self.k;
        for i in 0..y.len() {
            let dy = y_new[i] - y[i];
            let bspl = h * k[0][i] - dy;
            r1[i] = dy;
            r2[i] = bspl;
            r3[i] = dy - h * k[6][i] - bspl;
            r4[i] = h * D.iter().zip(k).map(|(d, kj)| d * kj[i]).sum::<f64>();
        }
        Ok(())
    }

    fn interpolate(&self, theta: f64, y: &[f64], out: &mut [f64]) {
        let [r1, r2, r3, r4] = &self.dense;
        let theta1 = 1.0 - theta;
        for i in 0..y.len() {
            out[i] = y[i] + theta * (r1[i] + theta1 * (r2[i] + theta * (r3[i] + theta1 * r4[i])));
        }
    }
}

impl Integrator for Dopri5 {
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
