//! Explicit Runge–Kutta integration of `ẏ = f(t, y)` on a flat `&[f64]` state.
//!
//! Three integrators share one interface, [`Integrator`]:
//! - [`Dopri5`], Dormand–Prince 5(4) with an error-controlled step and the
//!   4th-order continuous extension (dense output), for accuracy;
//! - [`Dop853`], Hairer's Dormand–Prince 8(5,3) with the same step control and
//!   options ([`AdaptiveOptions`]) and a 7th-order continuous extension, for
//!   tight tolerances;
//! - [`Rk4`], the classic fixed-step 4th-order Runge–Kutta method, for
//!   reproducible sampled-data runs and cheap experiments.
//!
//! Both report the solution through a callback `FnMut(t, &[f64]) -> Result<Control, E>`
//! either on a fixed sample grid `t0, t0 + Δ, t0 + 2Δ, …` ([`Output::Grid`]) or at
//! every accepted step ([`Output::Steps`]). All buffers are allocated when the
//! integrator is built; a call to [`Integrator::integrate`] does not allocate.
//!
//! The integrators are hand-written rather than taken from a crate because
//! the closed loop's right-hand side needs what the Rust ODE crates' system
//! traits do not give: `differential-equations` 0.7 (the best fit, DESIGN.md)
//! declares `fn diff(&self, t, y, dydt)`, so the right-hand side can neither
//! write into the controller's and model's preallocated workspaces (`&mut
//! self`, without interior mutability in the hot path) nor fail (a singular
//! `J`, a non-invertible `M̂`: [`OdeSystem::rhs`] returns a `Result` and a
//! failed trial stage is a rejected step, not a panic or a silent NaN).

mod dop853;
mod dopri5;
mod embedded;
mod options;
mod rk4;
mod sampling;

pub(crate) use sampling::grid_intervals;

pub use dop853::Dop853;
pub use dopri5::Dopri5;
pub use options::{AdaptiveOptions, Dopri5Options, MIN_RTOL, StepController};
pub use rk4::Rk4;

use crate::SimError;
use crate::error::{check_finite, check_len};
use sampling::Emitter;

/// A first-order system `ẏ = f(t, y)` with a state of fixed dimension.
pub trait OdeSystem {
    /// The error the right-hand side can return (for example a controller's
    /// error); the integrators wrap it as [`SimError::System`] with the time.
    type Error;

    /// Dimension of the state `y`.
    fn dim(&self) -> usize;

    /// Right-hand side: writes `dy = f(t, y)`; `t` in s, `y` and `dy` of length [`OdeSystem::dim`].
    ///
    /// # Errors
    /// Whatever the system cannot evaluate; integration stops with
    /// [`SimError::System`] at this `t`.
    fn rhs(&mut self, t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error>;
}

/// What the output callback asks of the integrator after a sample.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Control {
    /// Go on integrating.
    Continue,
    /// Stop now; the integrator's state is the sample just emitted.
    Stop,
}

/// When the integrator calls the output callback.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Output {
    /// At `t0 + kΔ` for `k = 0, 1, …` while `t0 + kΔ ≤ t1` (Δ = `dt`, s).
    ///
    /// The sample times are computed as `t0 + k·dt`, never accumulated; a last
    /// grid time within a relative 1e-12 of `t1` is taken as `t1` itself.
    /// [`Dopri5`] and [`Dop853`] fill samples that fall inside a step from their dense output,
    /// without shortening the step; [`Rk4`] needs `dt` to be an integer multiple
    /// of its step and lands its steps on the grid.
    Grid {
        /// Sample interval Δ (s), finite and > 0.
        dt: f64,
    },
    /// At `t0` and at the end of every accepted step (including `t1`).
    Steps,
}

/// Work counters of one integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Stats {
    /// Steps accepted.
    pub accepted_steps: usize,
    /// Steps rejected by the error control (always 0 for fixed steps).
    pub rejected_steps: usize,
    /// Calls of [`OdeSystem::rhs`].
    pub rhs_evaluations: usize,
}

/// How an integration that did not fail ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome {
    /// Time reached (s): `t1`, or the sample time at which the callback stopped.
    pub t: f64,
    /// Whether the callback returned [`Control::Stop`].
    pub stopped: bool,
    /// Work done.
    pub stats: Stats,
}

/// A one-step integrator that writes the solution of an [`OdeSystem`] to a callback.
pub trait Integrator {
    /// Dimension of the state the integrator was built for.
    fn dim(&self) -> usize;

    /// Integrates `ẏ = f(t, y)` from `y(t0) = y0` to `t1` (s), passing each
    /// sample `(t, y(t))` chosen by `output` to `callback`.
    ///
    /// The callback's error type is the system's, so that a closed loop can
    /// report both through one type. Allocates nothing.
    ///
    /// # Errors
    /// Wrong dimensions, a non-finite `y0`, a bad time span or sample interval,
    /// step-size underflow, too many steps, a non-finite state, or an error of the
    /// system ([`SimError::System`]) or of the callback ([`SimError::Callback`]),
    /// each with the time at which it happened. Samples emitted before the
    /// error have already gone to the callback; [`Integrator::state`] then holds
    /// the last accepted state.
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
        F: FnMut(f64, &[f64]) -> Result<Control, S::Error>;

    /// The state at the time the last integration reached (its end, its stop
    /// sample, or its last accepted step before an error).
    fn state(&self) -> &[f64];

    /// Work counters of the last integration.
    fn stats(&self) -> Stats;
}

/// Validates the arguments common to every integration and builds the sample emitter.
fn start<S: OdeSystem + ?Sized>(
    dim: usize,
    system: &S,
    t0: f64,
    y0: &[f64],
    t1: f64,
    output: Output,
) -> Result<Emitter, SimError<S::Error>> {
    let check = || -> Result<Emitter, SimError> {
        if system.dim() != dim {
            return Err(SimError::Dimension {
                what: "system state (OdeSystem::dim)",
                expected: dim,
                got: system.dim(),
            });
        }
        check_len("y0", y0, dim)?;
        check_finite("y0", y0)?;
        if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
            return Err(SimError::InvalidTimeSpan { t0, t1 });
        }
        Emitter::new(t0, t1, output)
    };
    check().map_err(SimError::widen)
}

/// Evaluates the right-hand side, counts it and tags a failure with its time.
fn eval_rhs<S: OdeSystem + ?Sized>(
    system: &mut S,
    stats: &mut Stats,
    t: f64,
    y: &[f64],
    dy: &mut [f64],
) -> Result<(), SimError<S::Error>> {
    stats.rhs_evaluations += 1;
    system
        .rhs(t, y, dy)
        .map_err(|source| SimError::System { t, source })
}

/// Writes `out = y + h Σⱼ cⱼ kⱼ`, the Runge–Kutta stage and update formula.
///
/// The sum runs over the terms in their order for each component, as a loop
/// per term over the components (which vectorizes).
fn combine(out: &mut [f64], y: &[f64], h: f64, terms: &[(f64, &[f64])]) {
    out.fill(0.0);
    for (c, k) in terms {
        for (o, ki) in out.iter_mut().zip(k.iter()) {
            *o += c * ki;
        }
    }
    for (o, yi) in out.iter_mut().zip(y) {
        *o = yi + h * *o;
    }
}
