//! Test problems with known solutions and helpers shared by the integrator
//! tests (`ode.rs`, `dop853.rs`).

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

use std::convert::Infallible;

use selfmotion_sim::{AdaptiveOptions, Control, Integrator, OdeSystem, Outcome, Output, SimError};

/// `ẏᵢ = −λᵢ yᵢ`: `yᵢ = yᵢ(0) e^{−λᵢ t}`.
pub struct Decay(pub Vec<f64>);

impl OdeSystem for Decay {
    type Error = Infallible;
    fn dim(&self) -> usize {
        self.0.len()
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        for ((d, y), l) in dy.iter_mut().zip(y).zip(&self.0) {
            *d = -l * y;
        }
        Ok(())
    }
}

/// `q̈ = −ω² q`, `y = [q, q̇]`: from `[1, 0]`, `q = cos ωt`, `q̇ = −ω sin ωt`.
pub struct Oscillator(pub f64);

impl OdeSystem for Oscillator {
    type Error = Infallible;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = y[1];
        dy[1] = -self.0 * self.0 * y[0];
        Ok(())
    }
}

pub fn oscillator_exact(omega: f64, t: f64) -> [f64; 2] {
    [(omega * t).cos(), -omega * (omega * t).sin()]
}

/// `ẏ = −2t y²`: from `y(0) = 1`, `y = 1/(1 + t²)`.
pub struct Riccati;

impl OdeSystem for Riccati {
    type Error = Infallible;
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = -2.0 * t * y[0] * y[0];
        Ok(())
    }
}

/// `ẏ = r y (1 − y)`: `y = 1/(1 + (1/y₀ − 1) e^{−rt})`.
pub struct Logistic(pub f64);

impl OdeSystem for Logistic {
    type Error = Infallible;
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = self.0 * y[0] * (1.0 - y[0]);
        Ok(())
    }
}

pub fn logistic_exact(r: f64, y0: f64, t: f64) -> f64 {
    1.0 / (1.0 + (1.0 / y0 - 1.0) * (-r * t).exp())
}

/// `ẏ = y²`: from `y(0) = 1`, `y = 1/(1 − t)`, singular at `t = 1`.
pub struct BlowUp;

impl OdeSystem for BlowUp {
    type Error = Infallible;
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Infallible> {
        dy[0] = y[0] * y[0];
        Ok(())
    }
}

#[derive(Debug, Clone, PartialEq)]
pub struct Broke(pub f64);

/// An oscillator whose right-hand side fails (`Err`) or returns NaN from `t_bad` on.
pub struct Faulty {
    pub t_bad: f64,
    pub nan: bool,
}

impl OdeSystem for Faulty {
    type Error = Broke;
    fn dim(&self) -> usize {
        2
    }
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Broke> {
        if t >= self.t_bad {
            if !self.nan {
                return Err(Broke(t));
            }
            dy[0] = f64::NAN;
        } else {
            dy[0] = y[1];
        }
        dy[1] = -y[0];
        Ok(())
    }
}

/// Decay `y' = −50 y` whose right-hand side refuses negative states, as a
/// closed loop refuses an indefinite information matrix: the solution stays
/// positive, but an explicit stage from a too-long step does not.
pub struct PositiveDecay;

impl OdeSystem for PositiveDecay {
    type Error = f64;
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), f64> {
        if y[0] < 0.0 {
            return Err(y[0]);
        }
        dy[0] = -50.0 * y[0];
        Ok(())
    }
}

pub fn tight() -> AdaptiveOptions {
    AdaptiveOptions {
        rtol: 1e-10,
        atol: 1e-12,
        ..Default::default()
    }
}

pub type Samples = Vec<(f64, Vec<f64>)>;

/// Integrates and collects every sample.
pub fn run<I: Integrator, S: OdeSystem + ?Sized>(
    solver: &mut I,
    system: &mut S,
    t0: f64,
    y0: &[f64],
    t1: f64,
    output: Output,
) -> (Samples, Result<Outcome, SimError<S::Error>>) {
    let mut samples = Vec::new();
    let result = solver.integrate(system, t0, y0, t1, output, |t, y| {
        samples.push((t, y.to_vec()));
        Ok(Control::Continue)
    });
    (samples, result)
}

/// Least-squares slope of `ln e` against `ln h`.
pub fn fitted_order(h: &[f64], e: &[f64]) -> f64 {
    let x: Vec<f64> = h.iter().map(|v| v.ln()).collect();
    let y: Vec<f64> = e.iter().map(|v| v.ln()).collect();
    let n = x.len() as f64;
    let (mx, my) = (x.iter().sum::<f64>() / n, y.iter().sum::<f64>() / n);
    let sxy: f64 = x.iter().zip(&y).map(|(a, b)| (a - mx) * (b - my)).sum();
    let sxx: f64 = x.iter().map(|a| (a - mx).powi(2)).sum();
    sxy / sxx
}

/// Largest deviation of the samples from `exact`.
pub fn max_error(samples: &Samples, exact: impl Fn(f64) -> Vec<f64>) -> f64 {
    samples
        .iter()
        .flat_map(|(t, y)| {
            let e = exact(*t);
            y.iter()
                .zip(e)
                .map(|(a, b)| (a - b).abs())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

/// Options that start with a step of 1 s, long enough for a trial stage of
/// [`PositiveDecay`] from y = 1 to leave its domain.
pub fn first_step_too_long() -> AdaptiveOptions {
    AdaptiveOptions {
        rtol: 1e-8,
        atol: 1e-12,
        initial_step: Some(1.0),
        ..Default::default()
    }
}

/// A trial stage outside the system's domain rejects the step and the run
/// goes on to `e^{−25}` at t = 0.5 (`solver` made with
/// [`first_step_too_long`]), instead of ending with the system's error.
pub fn stage_outside_the_domain_rejects_the_step(solver: &mut impl Integrator) {
    let outcome = solver
        .integrate(
            &mut PositiveDecay,
            0.0,
            &[1.0],
            0.5,
            Output::Steps,
            |_, _| Ok(Control::Continue),
        )
        .expect("the solution never leaves the domain");
    assert!(outcome.stats.rejected_steps >= 1);
    assert!((solver.state()[0] - (-25.0_f64).exp()).abs() < 1e-12);
}
