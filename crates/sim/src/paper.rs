//! The paper's simulation (section 7) as a ready closed loop, with the
//! departures of the reproduction protocol made explicit and selectable.

use crate::assembly::{Adaptation, assemble};
use crate::closed_loop::{ClosedLoop, LoopError};
use crate::{InitialEstimate, PaperTrajectory, ScenarioError};
use faer::Col;
use selfmotion_control::{Gains, JointLimits};
use selfmotion_estimation::Update;
use selfmotion_kinematics::{PlanarTask, PlanarTaskMap};
use selfmotion_model::PaperArm;

/// θ(t0) of section 7 (rad); joints 1 and 2 start on their lower limits (ERRATA E7).
pub const THETA0: [f64; 3] = [0.5, 0.5, 3.3];
/// Lower joint limits of section 7 (rad).
pub const LIMITS_MIN: [f64; 3] = [0.5, 0.5, 0.1];
/// Upper joint limits of section 7 (rad).
pub const LIMITS_MAX: [f64; 3] = [2.0, 2.0, 6.0];

/// The choices of a run of the paper's simulation. [`Default`] is the
/// reproduction protocol of the project (DESIGN.md): the paper's gains,
/// `Γ(t0) = I₉`, θ̇(t0) = 0, φ̂(t0) = ½φ, least squares, projection margin
/// μ = 0.001 and boundary layer ε = 0.001.
#[derive(Debug, Clone, PartialEq)]
pub struct PaperOptions {
    /// Gains (the paper's: [`Gains::paper`]; k_s = 0 for the second run).
    pub gains: Gains,
    /// Initial joint rates θ̇(t0) (rad/s); the paper's are zero.
    pub dtheta0: [f64; 3],
    /// Initial estimate.
    pub initial_estimate: InitialEstimate,
    /// `Γ(t0) = gamma0 · I₉` (the paper: 1).
    pub gamma0: f64,
    /// Update law (the paper: least squares).
    pub update: Update,
    /// Margin μ of the admissible set (kg·m²): `1/tr(K₀(φ̂)⁻¹) ≥ μ`, so
    /// `λ_min(K₀(φ̂)) ≥ μ`.
    pub margin: f64,
    /// Boundary layer ε of the projection (kg·m²).
    pub boundary_layer: f64,
    /// Joint speed (rad/s) beyond which the run is stopped as diverged
    /// ([`ClosedLoop::with_speed_limit`]); the paper's motion stays below
    /// 1 rad/s.
    pub speed_limit: f64,
}

impl Default for PaperOptions {
    fn default() -> Self {
        Self {
            gains: Gains::paper(),
            dtheta0: [0.0; 3],
            initial_estimate: InitialEstimate::Fraction(0.5),
            gamma0: 1.0,
            update: Update::LeastSquares,
            margin: 1e-3,
            boundary_layer: 1e-3,
            speed_limit: 20.0,
        }
    }
}

/// The paper's closed loop: plant and controller model both eq. (68) with
/// ERRATA E1, the tip-position task (m = 2), joint-limit avoidance (66), the
/// trajectory of section 7 from `x_d(t0) = x(θ(t0))` (ERRATA E7).
pub type PaperLoop = ClosedLoop<PaperArm, PaperArm, PlanarTaskMap, JointLimits, PaperTrajectory>;

/// The true parameters of the paper's arm in the paper's order, built from
/// its physical data (ERRATA E1: the printed φ to its rounding).
pub fn true_parameters() -> Col<f64> {
    PaperArm::parameters_from_links(&PaperArm::links())
}

/// Builds the paper's closed loop and its initial state at t0 = 0.
///
/// # Errors
/// Invalid options (gains, an estimate outside the admissible set, a bad
/// `Γ(t0)` scale), reported by the layer that rejects them.
pub fn paper_loop(options: &PaperOptions) -> Result<(PaperLoop, Vec<f64>), ScenarioError> {
    let task = PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position)
        .map_err(|e| LoopError::Control(e.into()))?;
    let limits = JointLimits::new(&LIMITS_MIN, &LIMITS_MAX).map_err(LoopError::Control)?;
    let adaptation = Adaptation {
        gains: options.gains,
        update: options.update,
        margin: options.margin,
        boundary_layer: options.boundary_layer,
        initial_estimate: &options.initial_estimate,
        gamma0: options.gamma0,
    };
    assemble(
        PaperArm,
        true_parameters(),
        PaperArm.inertia_certificate(),
        task,
        limits,
        &adaptation,
        &THETA0,
        &options.dtheta0,
        |x0| Ok(PaperTrajectory::new(0.0, [x0[0], x0[1]])?),
    )
}
