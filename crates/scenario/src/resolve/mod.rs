//! Reading a scenario file, filling in its defaults and validating it: one
//! submodule per section ([`robot`], [`trajectory`], [`controller`], and
//! [`run`] for `[run]`; `[plant]` is in `crate::plant`).

mod controller;
mod robot;
mod run;
mod trajectory;

use crate::error::{ScenarioFileError, invalid, syntax};
use crate::file::{PlantKind, Scenario, Task, UpdateLaw};
use selfmotion_control::Gains;
use std::path::{Path, PathBuf};

pub(crate) use controller::FRACTION;
pub(crate) use trajectory::{curve_shape, task_dims};

/// A validated scenario with every default filled in: [`Resolved::scenario`]
/// has every field present (URDF path absolute), so it prints as a file
/// ([`Resolved::to_toml`]) that reads back to the same `Resolved`.
#[derive(Debug, Clone, PartialEq)]
pub struct Resolved {
    /// The file it came from (errors name it).
    pub file: PathBuf,
    /// The scenario, complete.
    pub scenario: Scenario,
    /// The gains, validated.
    pub gains: Gains,
    /// Joints n.
    pub dof: usize,
    /// What the URDF reader accepted but a user should know (a root link's
    /// inertia ignored, a massless link with an inertia, …), as text; the
    /// library does not print them (`selfmotion check` and `run` do, on
    /// stderr, and the report lists them).
    pub warnings: Vec<String>,
}

impl Scenario {
    /// Reads and parses `path` (not yet validated: [`Scenario::resolve`]).
    ///
    /// # Errors
    /// [`ScenarioFileError::Read`] or, for bad TOML, an unknown key or a wrong
    /// type, [`ScenarioFileError::Syntax`].
    pub fn read(path: &Path) -> Result<Self, ScenarioFileError> {
        let text = std::fs::read_to_string(path).map_err(|e| ScenarioFileError::Read {
            file: path.to_owned(),
            message: e.to_string(),
        })?;
        Self::parse(&text, path)
    }

    /// Parses `text`, the content of the file `path` (which errors name).
    ///
    /// # Errors
    /// [`ScenarioFileError::Syntax`] for bad TOML, an unknown key or a value
    /// of the wrong type.
    pub fn parse(text: &str, path: &Path) -> Result<Self, ScenarioFileError> {
        toml::from_str(text).map_err(|e| syntax(path.to_owned(), text, &e))
    }

    /// Validates the scenario and fills in every default; `file` is where it
    /// came from (a URDF path is relative to its folder).
    ///
    /// # Errors
    /// [`ScenarioFileError::Invalid`] naming the first field that breaks a
    /// rule: a size, a range, a missing URDF, an unknown tool frame, a
    /// choice that does not fit the robot, an estimate outside the
    /// admissible set.
    pub fn resolve(&self, file: &Path) -> Result<Resolved, ScenarioFileError> {
        let s = self;
        let (robot, warnings) = robot::resolve_robot(&s.robot, file)?;
        let n = robot.theta0.as_ref().map_or(0, Vec::len);
        let task = trajectory::resolve_task(file, &s.task, s.robot.kind)?;
        let trajectory = trajectory::resolve_trajectory(file, &s.trajectory, s.robot.kind, task)?;
        let (controller, gains) =
            controller::resolve_controller(file, &s.controller, s.robot.kind, n)?;
        let run = run::resolve_run(&s.run, &s.plant, file)?;
        let sampled = s.plant.kind.unwrap_or_default() != PlantKind::Model;
        let continuous_only = match controller.estimator.as_ref().and_then(|e| e.update) {
            Some(UpdateLaw::LeastSquaresCovariance) => Some("least_squares_covariance"),
            Some(UpdateLaw::LeastSquaresSquareRoot) => Some("least_squares_square_root"),
            _ => None,
        };
        if let (true, Some(law)) = (sampled, continuous_only) {
            return Err(invalid(
                file,
                "controller.estimator.update",
                format!(
                    "\"{law}\" integrates the gain in continuous time; on a sampled plant the controller's period update is written in information form (\"least_squares\" or \"gradient\")"
                ),
            ));
        }
        let named = |field: &str, message: String| invalid(file, field, message);
        let plant = crate::plant::resolve(&s.plant, &robot, n, file, &named)?;
        let scenario = Scenario {
            robot,
            task: Task { kind: Some(task) },
            trajectory,
            controller,
            plant,
            run,
        };
        let resolved = Resolved {
            file: file.to_owned(),
            scenario,
            gains,
            dof: n,
            warnings,
        };
        // What only the assembled loop can tell (the admissible set, Γ(t0)).
        resolved.check_build()?;
        Ok(resolved)
    }
}

impl Resolved {
    /// Reads, parses and resolves the scenario file `path`.
    ///
    /// # Errors
    /// As [`Scenario::read`] and [`Scenario::resolve`].
    pub fn read(path: &Path) -> Result<Self, ScenarioFileError> {
        Scenario::read(path)?.resolve(path)
    }

    /// The complete scenario as TOML (every field present).
    ///
    /// # Panics
    /// Never for a resolved scenario (every value is TOML-representable).
    #[must_use]
    pub fn to_toml(&self) -> String {
        toml::to_string(&self.scenario).expect("a resolved scenario serializes")
    }

    pub(crate) fn invalid(&self, field: &str, message: impl ToString) -> ScenarioFileError {
        ScenarioFileError::Invalid {
            file: self.file.clone(),
            field: field.to_owned(),
            message: message.to_string(),
        }
    }
}

/// `values` must have `n` finite entries.
pub(crate) fn finite_list(
    file: &Path,
    field: &str,
    values: &[f64],
    n: usize,
) -> Result<(), ScenarioFileError> {
    if values.len() != n {
        return Err(invalid(
            file,
            field,
            format!("{n} values expected (one per joint), got {}", values.len()),
        ));
    }
    match values.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(invalid(file, field, format!("entry {i} is not finite"))),
        None => Ok(()),
    }
}

/// `value` must be finite and > 0.
pub(crate) fn positive(file: &Path, field: &str, value: f64) -> Result<f64, ScenarioFileError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(invalid(
            file,
            field,
            format!("{value} must be finite and > 0"),
        ))
    }
}
