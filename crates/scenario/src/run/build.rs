//! A resolved scenario assembled into the library's closed loop.

use crate::error::ScenarioFileError;
use crate::file::{InitialEstimate, RobotKind, UpdateLaw};
use crate::loops::{FileChainLoop, FilePlanarLoop};
use crate::resolve::{Resolved, curve_shape};
use selfmotion_estimation::Update;
use selfmotion_sim::paper::{PaperLoop, PaperOptions, paper_loop};
use selfmotion_sim::{ChainEstimate, ChainScenario, Curve, Dopri5Options, RobotSource};

/// A scenario's closed loop with its initial state at t0 = 0.
pub enum Built {
    /// The paper's arm ([`paper_loop`]).
    Paper(Box<PaperLoop>, Vec<f64>),
    /// A spatial chain, URDF or DH (with the speed limit of `[run]`).
    Chain(Box<FileChainLoop>, Vec<f64>),
    /// A planar arm (with the speed limit of `[run]`).
    Planar(Box<FilePlanarLoop>, Vec<f64>),
}

impl Resolved {
    /// The integrator's settings of `[run]` (tolerances and step budget, the
    /// rest at their defaults), for DOPRI5 or DOP853 (`run.integrator`).
    #[must_use]
    pub fn integrator(&self) -> Dopri5Options {
        let r = &self.scenario.run;
        Dopri5Options {
            rtol: r.rtol.unwrap_or_default(),
            atol: r.atol.unwrap_or_default(),
            max_steps: r.max_steps.unwrap_or_default(),
            ..Default::default()
        }
    }

    pub(crate) fn update(&self) -> Update {
        let estimator = self
            .scenario
            .controller
            .estimator
            .clone()
            .unwrap_or_default();
        match estimator.update.unwrap_or(UpdateLaw::LeastSquares) {
            UpdateLaw::LeastSquares => Update::LeastSquares,
            UpdateLaw::LeastSquaresCovariance => Update::LeastSquaresCovariance,
            UpdateLaw::LeastSquaresSquareRoot => Update::LeastSquaresSquareRoot,
            UpdateLaw::Gradient => Update::Gradient,
        }
    }

    fn estimator_values(&self) -> (f64, f64, f64) {
        let e = self
            .scenario
            .controller
            .estimator
            .clone()
            .unwrap_or_default();
        (
            e.gamma0.unwrap_or_default(),
            e.margin.unwrap_or_default(),
            e.boundary_layer.unwrap_or_default(),
        )
    }

    pub(crate) fn estimate(&self) -> InitialEstimate {
        self.scenario
            .controller
            .initial_estimate
            .clone()
            .unwrap_or(InitialEstimate::Fraction(crate::resolve::FRACTION))
    }

    /// The paper's loop options this scenario stands for (`None` unless
    /// `robot.kind = "paper"`).
    #[must_use]
    pub fn paper_options(&self) -> Option<PaperOptions> {
        if self.scenario.robot.kind != RobotKind::Paper {
            return None;
        }
        let (gamma0, margin, boundary_layer) = self.estimator_values();
        let dtheta = self.scenario.robot.dtheta0.clone().unwrap_or_default();
        Some(PaperOptions {
            gains: self.gains,
            dtheta0: [0, 1, 2].map(|i| dtheta.get(i).copied().unwrap_or(0.0)),
            initial_estimate: match self.estimate() {
                InitialEstimate::Fraction(f) => selfmotion_sim::InitialEstimate::Fraction(f),
                InitialEstimate::BodyFactors(v) | InitialEstimate::Values(v) => {
                    selfmotion_sim::InitialEstimate::Values(v)
                }
                // Refused by `resolve` on the paper's arm.
                InitialEstimate::Urdf(_) => return None,
            },
            gamma0,
            update: self.update(),
            margin,
            boundary_layer,
            speed_limit: self.scenario.run.speed_limit.unwrap_or_default(),
        })
    }

    /// The [`ChainScenario`] this scenario stands for, if it is one: a
    /// `"urdf"` robot with the position task, the normalized joint-limit
    /// sub-task, a circle or figure-eight, the URDF's own limits and an
    /// estimate given by factors or values (`None` otherwise); a fraction f
    /// becomes n body factors f.
    #[must_use]
    pub fn chain_scenario(&self) -> Option<ChainScenario> {
        let robot = &self.scenario.robot;
        let t = &self.scenario.trajectory;
        let fits = robot.kind == RobotKind::Urdf
            && self.scenario.task.kind == Some(crate::TaskKind::Position)
            && self.scenario.controller.subtask == Some(crate::Subtask::JointLimitsNormalized)
            && matches!(
                t.kind,
                Some(crate::TrajectoryKind::Circle | crate::TrajectoryKind::FigureEight)
            )
            && self.chain().ok().flatten().and_then(|c| c.limits()) == robot.limits;
        if !fits {
            return None;
        }
        let (gamma0, margin, boundary_layer) = self.estimator_values();
        Some(ChainScenario {
            robot: RobotSource::File(robot.path.clone().unwrap_or_default()),
            tool: robot.tool.clone().unwrap_or_default(),
            urdf: crate::model::urdf_options(robot.lock.as_ref()),
            theta0: robot.theta0.clone().unwrap_or_default(),
            dtheta0: robot.dtheta0.clone().unwrap_or_default(),
            gains: self.gains,
            gamma0,
            initial_estimate: match self.estimate() {
                InitialEstimate::Fraction(f) => ChainEstimate::BodyFactors(vec![f; self.dof]),
                InitialEstimate::BodyFactors(v) => ChainEstimate::BodyFactors(v),
                InitialEstimate::Values(v) => ChainEstimate::Values(v),
                InitialEstimate::Urdf(_) => return None,
            },
            margin,
            boundary_layer,
            length_scale: robot.length_scale.unwrap_or_default(),
            update: self.update(),
            curve: Curve {
                shape: curve_shape(t.kind.unwrap_or(crate::TrajectoryKind::Circle)),
                size: t.radius.unwrap_or_default(),
                period: t.period.unwrap_or_default(),
                axes: t.axes.unwrap_or_default(),
            },
        })
    }

    /// Assembles the loop once and drops it: the checks only the assembly
    /// makes (the estimate in the admissible set, `Γ(t0)`, `p` values).
    pub(crate) fn check_build(&self) -> Result<(), ScenarioFileError> {
        self.build().map(|_| ())
    }

    /// The closed loop and its initial state at t0 = 0.
    ///
    /// # Errors
    /// [`ScenarioFileError::Invalid`] for what the assembly rejects (an
    /// estimate outside the admissible set, a bad `Γ(t0)` scale, …).
    pub fn build(&self) -> Result<Built, ScenarioFileError> {
        match self.scenario.robot.kind {
            RobotKind::Paper => {
                let options = self.paper_options().ok_or_else(|| {
                    self.invalid("controller.initial_estimate", "not for the paper's arm")
                })?;
                let (closed_loop, y0) =
                    paper_loop(&options).map_err(|e| self.refused(e.to_string()))?;
                let closed_loop = self.with_plant(closed_loop, &y0)?;
                Ok(Built::Paper(Box::new(closed_loop), y0))
            }
            RobotKind::Urdf | RobotKind::Dh => {
                let (closed_loop, y0) = self.chain_loop()?;
                let closed_loop = self.with_plant(closed_loop, &y0)?;
                Ok(Built::Chain(Box::new(closed_loop), y0))
            }
            RobotKind::Planar => {
                let (closed_loop, y0) = self.planar_loop()?;
                let closed_loop = self.with_plant(closed_loop, &y0)?;
                Ok(Built::Planar(Box::new(closed_loop), y0))
            }
        }
    }
}
