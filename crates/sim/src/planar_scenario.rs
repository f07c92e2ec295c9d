//! A general planar scenario: any planar arm (horizontal or vertical plane),
//! a planar task, joint-limit avoidance (66) and a sum-of-sines reference that
//! starts at the arm's tip, built into a ready closed loop.

use crate::assembly::{Adaptation, assemble, starting_sines};
use crate::closed_loop::{ClosedLoop, LoopError};
use crate::{InitialEstimate, ScenarioError, SineTerm, SumOfSines};
use selfmotion_control::{Gains, JointLimits};
use selfmotion_estimation::Update;
use selfmotion_kinematics::{PlanarTask, PlanarTaskMap};
use selfmotion_model::{PlanarArm, PlanarLink, Plane};

/// A closed loop built by [`PlanarScenario::build`]: plant and controller
/// model both the general planar arm, a planar task, joint limits (66) and a
/// sum-of-sines reference.
pub type PlanarLoop = ClosedLoop<PlanarArm, PlanarArm, PlanarTaskMap, JointLimits, SumOfSines>;

/// Every choice of a planar closed-loop run; [`PlanarScenario::build`] turns
/// it into a [`PlanarLoop`] and its initial state at t0 = 0.
///
/// The reference is `x_d(t) = x(θ0) + Σₖ aₖ (sin(ωₖ t + ψₖ) − sin ψₖ)` per
/// task coordinate, the terms being [`PlanarScenario::trajectory`]: it starts
/// at the tip, `x_d(t0) = x(θ(t0))` (ERRATA E7), so `e(t0) = 0`.
///
/// # Example
/// A 3-link arm in the vertical plane tracking a circle of radius 5 cm
/// around its start tip (integrate it with [`crate::simulate`]).
/// ```
/// use selfmotion_control::Gains;
/// use selfmotion_estimation::Update;
/// use selfmotion_kinematics::PlanarTask;
/// use selfmotion_model::{PlanarLink, Plane};
/// use selfmotion_sim::{InitialEstimate, PlanarScenario, SineTerm, Trajectory};
///
/// let link = |length: f64, mass: f64| PlanarLink {
///     length,
///     mass,
///     com: 0.5 * length,
///     inertia: mass * length * length / 12.0,
///     friction: 0.1,
/// };
/// let sine = |coordinate, phase| SineTerm { coordinate, amplitude: 0.05, frequency: 1.0, phase };
/// let scenario = PlanarScenario {
///     links: vec![link(0.4, 2.0), link(0.35, 1.6), link(0.3, 1.2)],
///     plane: Plane::Vertical { gravity: 9.81 },
///     task: PlanarTask::Position,
///     theta0: vec![0.6, 0.5, 0.5],
///     dtheta0: vec![0.0; 3],
///     limits_min: vec![0.2; 3],
///     limits_max: vec![1.2; 3],
///     gains: Gains::paper(),
///     gamma0: 1.0,
///     initial_estimate: InitialEstimate::Fraction(0.9),
///     margin: 1e-3,
///     boundary_layer: 1e-3,
///     update: Update::LeastSquares,
///     trajectory: vec![sine(0, std::f64::consts::FRAC_PI_2), sine(1, 0.0)],
/// };
/// let (closed_loop, y0) = scenario.build()?;
/// let layout = closed_loop.layout();
/// assert_eq!(y0.len(), layout.dim());
/// assert_eq!(&y0[layout.theta()], &[0.6, 0.5, 0.5]);
/// // The reference starts on the tip: x_d(0) = x(θ0).
/// let (mut x, mut dx, mut ddx) = ([0.0; 2], [0.0; 2], [0.0; 2]);
/// closed_loop.trajectory().evaluate(0.0, &mut x, &mut dx, &mut ddx);
/// let (mut q, mut tip) = (0.0, [0.0; 2]);
/// for (l, th) in [0.4, 0.35, 0.3].iter().zip(&y0[layout.theta()]) {
///     q += th;
///     tip[0] += l * q.cos();
///     tip[1] += l * q.sin();
/// }
/// assert!((x[0] - tip[0]).abs() < 1e-15 && (x[1] - tip[1]).abs() < 1e-15);
/// # Ok::<(), selfmotion_sim::ScenarioError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarScenario {
    /// The links, base first (n ≥ 2 of them; n > m for redundancy).
    pub links: Vec<PlanarLink>,
    /// The plane of motion (gravity along −y in [`Plane::Vertical`]).
    pub plane: Plane,
    /// The task coordinates (m = 2 or 3).
    pub task: PlanarTask,
    /// θ(t0) (rad, n values).
    pub theta0: Vec<f64>,
    /// θ̇(t0) (rad/s, n values); nonzero makes `p(t0) ≠ 0` in general.
    pub dtheta0: Vec<f64>,
    /// Lower joint limits of (66) (rad, n values, same sign as the upper ones).
    pub limits_min: Vec<f64>,
    /// Upper joint limits of (66) (rad, n values).
    pub limits_max: Vec<f64>,
    /// Controller gains.
    pub gains: Gains,
    /// `Γ(t0) = gamma0 · I_p` (p = 3n in the vertical plane, 3n − 1 in the horizontal one).
    pub gamma0: f64,
    /// φ̂(t0), as a fraction of the true `φ` or explicit values (order of [`PlanarArm`]).
    pub initial_estimate: InitialEstimate,
    /// Margin μ of the admissible set (kg·m²): `1/tr(K₀(φ̂)⁻¹) ≥ μ`, so
    /// `λ_min(K₀(φ̂)) ≥ μ`.
    pub margin: f64,
    /// Boundary layer ε of the projection (kg·m²).
    pub boundary_layer: f64,
    /// Update law.
    pub update: Update,
    /// Sine terms `aₖ sin(ωₖ t + ψₖ)` of the reference, each on one task
    /// coordinate (units of that coordinate: m or rad); shifted so that
    /// `x_d(t0) = x(θ(t0))`.
    pub trajectory: Vec<SineTerm>,
}

impl PlanarScenario {
    /// Builds the closed loop and its initial state at t0 = 0: plant and
    /// controller model `PlanarArm::new(links, plane)` with the true base
    /// parameters [`PlanarArm::parameters`], the reference shifted to start at
    /// `x(θ(t0))`.
    ///
    /// # Errors
    /// Non-physical links, bad limits or gains, lengths that do not match
    /// the number of links, a sine term on a missing coordinate or with a
    /// non-finite number, an estimate outside the admissible set or of the
    /// wrong length, a bad `Γ(t0)` scale; each reported by the layer that
    /// rejects it.
    pub fn build(&self) -> Result<(PlanarLoop, Vec<f64>), ScenarioError> {
        let arm = PlanarArm::new(&self.links, self.plane).map_err(LoopError::Plant)?;
        let task =
            PlanarTaskMap::from_arm(&arm, self.task).map_err(|e| LoopError::Control(e.into()))?;
        let limits =
            JointLimits::new(&self.limits_min, &self.limits_max).map_err(LoopError::Control)?;
        let phi = arm.parameters();
        let certificate = arm.inertia_certificate();
        let adaptation = Adaptation {
            gains: self.gains,
            update: self.update,
            margin: self.margin,
            boundary_layer: self.boundary_layer,
            initial_estimate: &self.initial_estimate,
            gamma0: self.gamma0,
        };
        assemble(
            arm,
            phi,
            certificate,
            task,
            limits,
            &adaptation,
            &self.theta0,
            &self.dtheta0,
            |x0| starting_sines(x0, &self.trajectory),
        )
    }
}
