//! The JSON object printed for one state.

use crate::robot::{Evaluation, Robot};
use crate::states::JointState;
use faer::{ColRef, MatRef};
use serde::Serialize;

/// One state's report: the model, `φ` and its names, the state, and every
/// evaluated quantity (matrices as arrays of rows).
#[derive(Debug, Serialize)]
pub struct Report<'a> {
    model: &'a str,
    #[serde(skip_serializing_if = "Option::is_none")]
    tool: Option<&'a str>,
    n: usize,
    p: usize,
    phi: Vec<f64>,
    parameters: &'a [String],
    theta: Vec<f64>,
    dtheta: Vec<f64>,
    ddtheta: Vec<f64>,
    #[serde(rename = "M")]
    inertia: Vec<Vec<f64>>,
    #[serde(rename = "N")]
    nonlinear: Vec<f64>,
    #[serde(rename = "Y")]
    regressor: Vec<Vec<f64>>,
    #[serde(rename = "Y_M")]
    inertia_regressor: Vec<Vec<f64>>,
    #[serde(rename = "Y_N")]
    nonlinear_regressor: Vec<Vec<f64>>,
    tau: Vec<f64>,
    x: Vec<f64>,
    #[serde(rename = "J")]
    jacobian: Vec<Vec<f64>>,
    #[serde(rename = "Jdot")]
    jacobian_rate: Vec<Vec<f64>>,
}

impl<'a> Report<'a> {
    /// The report of `evaluation`, or a message naming the first non-finite
    /// result (an overflow: JSON has no infinities, and a silent `null` would
    /// mislead).
    pub fn new(
        robot: &'a Robot,
        names: &'a [String],
        phi: ColRef<'_, f64>,
        state: &JointState,
        evaluation: &Evaluation,
    ) -> Result<Self, String> {
        let e = evaluation;
        Ok(Self {
            model: robot.name(),
            tool: robot.tool(),
            n: robot.dof(),
            p: phi.nrows(),
            phi: column(phi),
            parameters: names,
            theta: column(state.theta.as_ref()),
            dtheta: column(state.dtheta.as_ref()),
            ddtheta: column(state.ddtheta.as_ref()),
            inertia: rows("M", e.M.as_ref())?,
            nonlinear: finite("N", e.N.as_ref())?,
            regressor: rows("Y", e.Y.as_ref())?,
            inertia_regressor: rows("Y_M", e.Y_M.as_ref())?,
            nonlinear_regressor: rows("Y_N", e.Y_N.as_ref())?,
            tau: finite("tau", e.tau.as_ref())?,
            x: finite("x", e.x.as_ref())?,
            jacobian: rows("J", e.J.as_ref())?,
            jacobian_rate: rows("Jdot", e.Jdot.as_ref())?,
        })
    }
}

/// The entries of `v`.
fn column(v: ColRef<'_, f64>) -> Vec<f64> {
    v.iter().copied().collect()
}

/// The entries of the result `what`, if all are finite.
fn finite(what: &str, v: ColRef<'_, f64>) -> Result<Vec<f64>, String> {
    (0..v.nrows())
        .map(|i| entry(v[i], || format!("{what}[{i}]")))
        .collect()
}

/// The rows of the result `what`, if all its entries are finite.
fn rows(what: &str, m: MatRef<'_, f64>) -> Result<Vec<Vec<f64>>, String> {
    (0..m.nrows())
        .map(|i| {
            (0..m.ncols())
                .map(|j| entry(m[(i, j)], || format!("{what}[{i}][{j}]")))
                .collect()
        })
        .collect()
}

/// `x` if it is finite, else a message naming the entry.
fn entry(x: f64, name: impl FnOnce() -> String) -> Result<f64, String> {
    if x.is_finite() {
        Ok(x)
    } else {
        Err(format!(
            "the result is not finite: {} = {x} (the state's values are too large)",
            name()
        ))
    }
}
