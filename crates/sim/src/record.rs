//! Recording a closed-loop run: every sample of the state and of the
//! controller's diagnostics, as a table with named columns and as CSV.

use crate::closed_loop::{ClosedLoop, LoopError};
use crate::ode::grid_intervals;
use crate::{OdeSystem, SimError, Trajectory};
use faer::ColRef;
use selfmotion_control::SubTask;
use selfmotion_kinematics::TaskMap;
use selfmotion_model::Dynamics;
use std::io::{self, Write};

/// The most `f64` values one recording may hold: 2²⁷, 1 GiB. [`simulate`]
/// (which keeps each sample's state and its row) checks it with
/// [`recording_samples`] before it allocates anything; a sampled-data run can
/// do the same with the values it keeps per period.
///
/// At this limit the paper's loop (167 values per sample: its state and 39
/// columns) records up to about 804 000 samples, 8 000 s at the
/// reproduction's 0.01 s; a loop on the Panda (p = 77, whose state holds the
/// 77×77 information matrix) about 20 000, 200 s at 0.01 s.
///
/// [`simulate`]: crate::simulate
pub const MAX_RECORDED_VALUES: usize = 1 << 27;

/// The number of samples of the grid `t0 + k·dt ≤ t1` (s), each of
/// `values_per_sample` values, checked against [`MAX_RECORDED_VALUES`]
/// before anything is allocated.
///
/// # Errors
/// [`SimError::InvalidTimeSpan`] unless `t0 < t1`, both finite;
/// [`SimError::InvalidSampleInterval`] unless `dt` is finite and `> 0`;
/// [`SimError::TooManySamples`] when the samples would hold more than
/// [`MAX_RECORDED_VALUES`] values.
pub fn recording_samples(
    t0: f64,
    t1: f64,
    dt: f64,
    values_per_sample: usize,
) -> Result<usize, SimError> {
    if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
        return Err(SimError::InvalidTimeSpan { t0, t1 });
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(SimError::InvalidSampleInterval {
            dt,
            why: "must be finite and > 0",
        });
    }
    let samples = grid_intervals(t0, t1, dt) + 1.0;
    let limit = MAX_RECORDED_VALUES / values_per_sample.max(1);
    if samples > limit as f64 {
        return Err(SimError::TooManySamples {
            samples,
            values_per_sample,
            limit,
        });
    }
    // In range: `samples` is a whole number at most `limit`.
    Ok(samples as usize)
}

/// A table of samples: one row per sample time, one named column per signal.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table {
    columns: Vec<String>,
    rows: Vec<Vec<f64>>,
}

impl Table {
    /// An empty table with these column names.
    pub fn new(columns: Vec<String>) -> Self {
        Self {
            columns,
            rows: Vec::new(),
        }
    }

    /// The column names, in order.
    pub fn columns(&self) -> &[String] {
        &self.columns
    }

    /// The rows, each as long as [`Table::columns`].
    pub fn rows(&self) -> &[Vec<f64>] {
        &self.rows
    }

    /// Appends a row; `None` (and nothing appended) if its length is wrong.
    pub fn push(&mut self, row: Vec<f64>) -> Option<()> {
        (row.len() == self.columns.len()).then(|| self.rows.push(row))
    }

    /// The index of the column called `name`.
    pub fn index(&self, name: &str) -> Option<usize> {
        self.columns.iter().position(|c| c == name)
    }

    /// The values of the column called `name`, or `None` if there is none.
    pub fn column(&self, name: &str) -> Option<Vec<f64>> {
        let j = self.index(name)?;
        Some(self.rows.iter().map(|r| r[j]).collect())
    }

    /// Writes the table as CSV with a header line (values in Rust's shortest
    /// round-trip form, so a reader recovers them exactly), then flushes
    /// `out`, so that a buffered writer's last write is not lost on drop.
    ///
    /// # Errors
    /// I/O errors of `out`, those of the final flush included.
    pub fn write_csv<W: Write>(&self, mut out: W) -> io::Result<()> {
        writeln!(out, "{}", self.columns.join(","))?;
        for row in &self.rows {
            let mut first = true;
            for v in row {
                if !first {
                    out.write_all(b",")?;
                }
                first = false;
                write!(out, "{v:?}")?;
            }
            out.write_all(b"\n")?;
        }
        out.flush()
    }
}

/// The column names of a recording of a loop with `n` joints, `m` task
/// coordinates and `p` parameters:
/// `t, theta1..n, dtheta1..n, x1..m, xd1..m, e1..m, beta, ya, phi_hat1..p,
/// z_norm, y1..m, p_norm, filter_identity, tau1..n, v1, int_zz, mhat_min_eig,
/// sigma_min, constraint, projection_weight, int_projection`.
///
/// `filter_identity = ‖τ_f − Y_f φ‖` with the true `φ` (A3);
/// `v1 = ½ φ̃ᵀ Γ⁻¹ φ̃` (C1); `int_zz = ∫ zᵀz`; `constraint = h(φ̂)`;
/// `projection_weight ∈ [0, 1]` (0 when the projection is inactive);
/// `int_projection = ∫ c dt` (constant exactly while the projection is inactive).
pub fn column_names(n: usize, m: usize, p: usize) -> Vec<String> {
    let mut c = vec!["t".to_string()];
    let numbered = |c: &mut Vec<String>, name: &str, k: usize| {
        c.extend((1..=k).map(|i| format!("{name}{i}")));
    };
    numbered(&mut c, "theta", n);
    numbered(&mut c, "dtheta", n);
    numbered(&mut c, "x", m);
    numbered(&mut c, "xd", m);
    numbered(&mut c, "e", m);
    c.extend(["beta", "ya"].map(String::from));
    numbered(&mut c, "phi_hat", p);
    c.push("z_norm".into());
    numbered(&mut c, "y", m);
    c.extend(["p_norm", "filter_identity"].map(String::from));
    numbered(&mut c, "tau", n);
    c.extend(
        [
            "v1",
            "int_zz",
            "mhat_min_eig",
            "sigma_min",
            "constraint",
            "projection_weight",
            "int_projection",
        ]
        .map(String::from),
    );
    c
}

impl<P: Dynamics, D: Dynamics, T: TaskMap, S: SubTask, R: Trajectory> ClosedLoop<P, D, T, S, R> {
    /// Evaluates the loop at a sample `(t, y)` and returns its row of
    /// [`column_names`]. `scratch` is a buffer of the state's length.
    ///
    /// # Errors
    /// Whatever the right-hand side returns at that state.
    pub fn sample_row(
        &mut self,
        t: f64,
        y: &[f64],
        scratch: &mut [f64],
    ) -> Result<Vec<f64>, LoopError> {
        self.rhs(t, y, scratch)?;
        let l = self.layout();
        let c = self.controller();
        let d = c.diagnostics();
        let (n, m, p) = (c.dof(), c.task_dim(), c.num_parameters());
        let cstate = &y[l.controller()];
        let est = c.estimator();
        let phi = self.true_parameters();
        let norm = |v: ColRef<'_, f64>| (0..v.nrows()).map(|i| v[i] * v[i]).sum::<f64>().sqrt();
        let mut row = Vec::with_capacity(column_names(n, m, p).len());
        row.push(t);
        row.extend_from_slice(&y[l.theta()]);
        row.extend_from_slice(&y[l.dtheta()]);
        row.extend((0..m).map(|i| d.x[i]));
        row.extend_from_slice(self.desired_position());
        row.extend((0..m).map(|i| d.e[i]));
        row.push(d.beta);
        row.push(d.y_a);
        row.extend_from_slice(&cstate[est.layout().parameters()]);
        row.push(norm(d.z.as_ref()));
        row.extend((0..m).map(|i| d.y[i]));
        row.push(norm(d.p.as_ref()));
        row.push(
            est.filter_residual(cstate, phi)
                .map_err(selfmotion_control::ControlError::from)?,
        );
        let tau = c.torque();
        row.extend((0..n).map(|i| tau[i]));
        row.push(
            est.v1(cstate, phi)
                .map_err(selfmotion_control::ControlError::from)?,
        );
        row.push(y[l.int_zz()]);
        row.push(d.mhat_min_eig);
        row.push(d.sigma_min);
        row.push(d.constraint);
        row.push(d.projection_weight);
        row.push(y[l.int_projection()]);
        Ok(row)
    }
}
