//! Joint states as given (lists or a JSON file) and as checked against a model.

use faer::Col;
use serde::Deserialize;
use std::path::Path;

/// One joint state as given: `θ` and, optionally, `θ̇` and `θ̈` (zero when
/// left out). Lengths and finiteness are unchecked.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct State {
    /// Joint positions (rad or m).
    pub theta: Vec<f64>,
    /// Joint rates (rad/s or m/s).
    #[serde(default)]
    pub dtheta: Option<Vec<f64>>,
    /// Joint accelerations (rad/s² or m/s²).
    #[serde(default)]
    pub ddtheta: Option<Vec<f64>>,
}

/// A joint state checked for a model of `n` joints: `θ`, `θ̇`, `θ̈` of
/// length `n`, finite.
#[derive(Debug, Clone)]
pub struct JointState {
    /// Joint positions (rad or m).
    pub theta: Col<f64>,
    /// Joint rates (rad/s or m/s).
    pub dtheta: Col<f64>,
    /// Joint accelerations (rad/s² or m/s²).
    pub ddtheta: Col<f64>,
}

impl State {
    /// This state checked for `n` joints; `label(field)` names a field in
    /// messages (`"--theta"`, `"states.json: state 2: theta"`).
    pub fn check(&self, n: usize, label: impl Fn(&str) -> String) -> Result<JointState, String> {
        let field = |name: &str, values: Option<&[f64]>| match values {
            None => Ok(Col::zeros(n)),
            Some(values) => values_for(&label(name), values, n),
        };
        Ok(JointState {
            theta: field("theta", Some(&self.theta))?,
            dtheta: field("dtheta", self.dtheta.as_deref())?,
            ddtheta: field("ddtheta", self.ddtheta.as_deref())?,
        })
    }
}

/// `values` as a column of length `len` of finite numbers, the message
/// naming `what` otherwise.
pub fn values_for(what: &str, values: &[f64], len: usize) -> Result<Col<f64>, String> {
    if values.len() != len {
        return Err(format!(
            "{what} has {} values, the model needs {len}",
            values.len()
        ));
    }
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(format!("{what}: entry {i} is not finite ({v})"));
    }
    Ok(Col::from_fn(len, |i| values[i]))
}

/// The states of the JSON file at `path`: a non-empty array of [`State`]s.
pub fn read_file(path: &Path) -> Result<Vec<State>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read states file {}: {e}", path.display()))?;
    let states: Vec<State> = serde_json::from_str(&text).map_err(|e| {
        format!(
            "states file {}: malformed JSON (an array of {{\"theta\": [...], \"dtheta\": [...], \"ddtheta\": [...]}} expected): {e}",
            path.display()
        )
    })?;
    if states.is_empty() {
        return Err(format!("states file {}: no states", path.display()));
    }
    Ok(states)
}
