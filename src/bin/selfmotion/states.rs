//! Joint states as given (lists or a JSON file) and as checked against a model.

use faer::Col;
use serde::Deserialize;
use std::io::Read;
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
        let count = |k: usize| {
            if k == 1 {
                "1 value".to_owned()
            } else {
                format!("{k} values")
            }
        };
        return Err(format!(
            "{what} has {}, the model needs {len}",
            count(values.len())
        ));
    }
    if let Some((i, v)) = values.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(format!("{what}: entry {i} is not finite ({v})"));
    }
    Ok(Col::from_fn(len, |i| values[i]))
}

/// Largest states file read (bytes): 16 MiB.
pub const MAX_STATES_BYTES: usize = 16 << 20;

/// Most states in one file.
pub const MAX_STATES: usize = 10_000;

/// The states of the JSON file at `path`: a non-empty array of at most
/// [`MAX_STATES`] [`State`]s, from at most [`MAX_STATES_BYTES`] bytes (no
/// more are read).
pub fn read_file(path: &Path) -> Result<Vec<State>, String> {
    let unreadable = |e: std::io::Error| format!("cannot read states file {}: {e}", path.display());
    let mut bytes = Vec::new();
    std::fs::File::open(path)
        .and_then(|file| {
            file.take(MAX_STATES_BYTES as u64 + 1)
                .read_to_end(&mut bytes)
        })
        .map_err(unreadable)?;
    if bytes.len() > MAX_STATES_BYTES {
        return Err(format!(
            "states file {}: more than the limit of {MAX_STATES_BYTES} bytes",
            path.display()
        ));
    }
    let text = String::from_utf8(bytes)
        .map_err(|e| format!("states file {}: not UTF-8 text ({e})", path.display()))?;
    parse(&text).map_err(|e| format!("states file {}: {e}", path.display()))
}

/// The states of the JSON text `text` (the states file's contents).
pub fn parse(text: &str) -> Result<Vec<State>, String> {
    let states: Vec<State> = serde_json::from_str(text).map_err(|e| {
        format!(
            "malformed JSON (an array of {{\"theta\": [...], \"dtheta\": [...], \"ddtheta\": [...]}} expected): {e}"
        )
    })?;
    if states.is_empty() {
        return Err("no states".into());
    }
    if states.len() > MAX_STATES {
        return Err(format!(
            "{} states, more than the limit of {MAX_STATES}",
            states.len()
        ));
    }
    Ok(states)
}
