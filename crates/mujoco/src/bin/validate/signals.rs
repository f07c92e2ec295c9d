//! What the validation tables and figures show of a run, row by row: the
//! tracking error, the smallest joint margin, β, the largest applied torque
//! and the parameter error.

use selfmotion_scenario::tracking_error;
use selfmotion_sim::Table;

/// One value per recorded row of a run's table.
pub struct Signals {
    /// Time (s).
    pub t: Vec<f64>,
    /// Tracking error ‖e‖ (m).
    pub error: Vec<f64>,
    /// The smallest distance to a joint limit, min over joints of
    /// min(θᵢ − θᵢᵐⁱⁿ, θᵢᵐᵃˣ − θᵢ) (rad; negative outside the limits).
    pub margin: Vec<f64>,
    /// The sub-task's β (the recorded `beta`).
    pub beta: Vec<f64>,
    /// The largest |τᵢ| the plant applied (N·m): a sampled run's
    /// `applied_tau`, a continuous run's `tau`. A sampled run's last row is
    /// NaN: it holds the command of the last sample, which no period follows.
    pub torque: Vec<f64>,
    /// ‖φ̂ − φ‖ / ‖φ‖ against the plant's φ.
    pub parameter_error: Vec<f64>,
}

/// Number of consecutive columns `name1`, `name2`, … of `table`.
fn count(table: &Table, name: &str) -> usize {
    (1..)
        .take_while(|i| table.index(&format!("{name}{i}")).is_some())
        .count()
}

/// The index of the column `name` of `table`.
fn column(table: &Table, name: &str) -> Result<usize, String> {
    table
        .index(name)
        .ok_or_else(|| format!("the run's table has no column {name}"))
}

impl Signals {
    /// The rows at t ≤ `t1`.
    pub fn until(&self, t1: f64) -> Self {
        let k = self.t.partition_point(|&t| t <= t1);
        let cut = |v: &[f64]| v[..k.min(v.len())].to_vec();
        Self {
            t: cut(&self.t),
            error: cut(&self.error),
            margin: cut(&self.margin),
            beta: cut(&self.beta),
            torque: cut(&self.torque),
            parameter_error: cut(&self.parameter_error),
        }
    }

    /// The signals of `table` for a robot with joint `limits` (n) and plant
    /// parameters `truth` (p).
    ///
    /// # Errors
    /// A table without θ, β, φ̂ or torque columns, or with other numbers of
    /// them than `limits` and `truth` have.
    pub fn of(table: &Table, limits: &[[f64; 2]], truth: &[f64]) -> Result<Self, String> {
        let (n, p) = (count(table, "theta"), count(table, "phi_hat"));
        if n != limits.len() || p != truth.len() {
            return Err(format!(
                "the run's table has {n} joints and {p} parameters, expected {} and {}",
                limits.len(),
                truth.len()
            ));
        }
        let (th, beta, phi) = (
            column(table, "theta1")?,
            column(table, "beta")?,
            column(table, "phi_hat1")?,
        );
        let (tau, sampled) = match table.index("applied_tau1") {
            Some(k) => (k, true),
            None => (column(table, "tau1")?, false),
        };
        let rows = table.rows();
        let scale = truth.iter().map(|v| v * v).sum::<f64>().sqrt();
        let mut torque: Vec<f64> = rows
            .iter()
            .map(|r| r[tau..tau + n].iter().map(|v| v.abs()).fold(0.0, f64::max))
            .collect();
        if sampled && let Some(last) = torque.last_mut() {
            *last = f64::NAN;
        }
        Ok(Self {
            t: rows.iter().map(|r| r[0]).collect(),
            error: tracking_error(table),
            margin: rows
                .iter()
                .map(|r| {
                    let theta = &r[th..th + n];
                    if theta.iter().any(|v| v.is_nan()) {
                        return f64::NAN;
                    }
                    theta
                        .iter()
                        .zip(limits)
                        .map(|(v, [lo, hi])| (v - lo).min(hi - v))
                        .fold(f64::INFINITY, f64::min)
                })
                .collect(),
            beta: rows.iter().map(|r| r[beta]).collect(),
            torque,
            parameter_error: rows
                .iter()
                .map(|r| {
                    let d2: f64 = (0..p).map(|k| (r[phi + k] - truth[k]).powi(2)).sum();
                    d2.sqrt() / scale
                })
                .collect(),
        })
    }
}
