//! Planar serial arms with revolute joints: tip position (m = 2) or tip
//! position and orientation (m = 3), in closed form over cumulative angles.

use crate::{KinematicsError, TaskMap};
use faer::{ColMut, ColRef, MatMut};
use selfmotion_linalg::LinalgError;
use selfmotion_linalg::check::{check_col, check_shape};
use selfmotion_model::JointKey;
use selfmotion_model::PlanarArm;

/// Which task coordinates a [`PlanarTaskMap`] returns.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PlanarTask {
    /// Tip position `x = [x₁, x₂]` (m), m = 2; the task of the paper's section 7.
    Position,
    /// Tip position and orientation `x = [x₁, x₂, ψ]` (m, m, rad), m = 3, with
    /// `ψ = θ₁ + … + θₙ` the angle of the last link from the base x axis.
    PositionAndOrientation,
}

impl PlanarTask {
    /// Number of task coordinates `m` (2 or 3).
    #[must_use]
    pub fn dim(self) -> usize {
        match self {
            Self::Position => 2,
            Self::PositionAndOrientation => 3,
        }
    }
}

/// Forward kinematics of a planar arm of `n` revolute joints with link
/// lengths `l₁…lₙ` (m), joint angles relative to the previous link (rad).
///
/// With cumulative angles `αₖ = θ₁ + … + θₖ` the tip is
/// `x₁ = Σₖ lₖ cos αₖ`, `x₂ = Σₖ lₖ sin αₖ` (the paper's section 7 for n = 3),
/// and joint `j` moves every link `k ≥ j`, so column `j` of `J` is
/// `[−Σ_{k≥j} lₖ sin αₖ, Σ_{k≥j} lₖ cos αₖ (, 1)]`. All evaluations are O(n)
/// by suffix sums.
#[derive(Debug, Clone, PartialEq)]
pub struct PlanarTaskMap {
    lengths: Vec<f64>,
    task: PlanarTask,
}

/// Scratch memory of a [`PlanarTaskMap`]: cosines, sines and cumulative
/// direction sums per link. The cosines and sines of the last `θ` are reused
/// while the same `θ` (bit for bit) comes back: a controller step evaluates
/// `x`, `J` and `J̇` at one `θ`.
#[derive(Debug, Clone)]
pub struct PlanarWorkspace {
    /// The `θ` of `cos` and `sin`.
    key: JointKey,
    cos: Vec<f64>,
    sin: Vec<f64>,
    u_sum: Vec<f64>,
    w_sum: Vec<f64>,
}

impl PlanarTaskMap {
    /// A planar arm with the given link lengths (m) and task coordinates.
    ///
    /// # Errors
    /// [`KinematicsError::NotRedundant`] unless `n = lengths.len() > m`;
    /// [`KinematicsError::InvalidLength`] for a length that is not finite
    /// and > 0.
    pub fn new(lengths: &[f64], task: PlanarTask) -> Result<Self, KinematicsError> {
        let (n, m) = (lengths.len(), task.dim());
        if n <= m {
            return Err(KinematicsError::NotRedundant { n, m });
        }
        if let Some((link, &value)) = lengths
            .iter()
            .enumerate()
            .find(|(_, l)| !(l.is_finite() && **l > 0.0))
        {
            return Err(KinematicsError::InvalidLength { link, value });
        }
        Ok(Self {
            lengths: lengths.to_vec(),
            task,
        })
    }

    /// The task map of the dynamics model `arm`, with its link lengths, so
    /// that they are written once: the same relative joint angles and the
    /// same base x axis as [`PlanarArm`].
    ///
    /// # Errors
    /// [`KinematicsError::NotRedundant`] unless the arm has more joints than
    /// `task` has coordinates.
    pub fn from_arm(arm: &PlanarArm, task: PlanarTask) -> Result<Self, KinematicsError> {
        Self::new(arm.lengths(), task)
    }

    /// Checks that this map describes the arm whose model has the link
    /// lengths `model_lengths` (m; for example [`PlanarArm::lengths`] or
    /// `PaperArm::LINK_LENGTHS`), bit for bit: where a model and a task map
    /// are built separately, a typo in one would otherwise go unnoticed.
    ///
    /// # Errors
    /// [`KinematicsError::Dimension`] for another number of links;
    /// [`KinematicsError::LengthMismatch`] naming the first link that differs.
    pub fn check_lengths(&self, model_lengths: &[f64]) -> Result<(), KinematicsError> {
        let n = self.lengths.len();
        check_shape("model lengths", model_lengths.len(), 1, n, 1)?;
        match self
            .lengths
            .iter()
            .zip(model_lengths)
            .position(|(a, b)| a.to_bits() != b.to_bits())
        {
            None => Ok(()),
            Some(link) => Err(KinematicsError::LengthMismatch {
                link,
                map: self.lengths[link],
                model: model_lengths[link],
            }),
        }
    }

    /// The link lengths `l₁…lₙ` (m).
    #[must_use]
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// The task coordinates.
    #[must_use]
    pub fn task(&self) -> PlanarTask {
        self.task
    }

    /// Fills `ws.cos`, `ws.sin` with `cos αₖ`, `sin αₖ` of the cumulative
    /// angles, unless they hold those of this `θ` already.
    fn cumulative_angles(&self, ws: &mut PlanarWorkspace, theta: ColRef<'_, f64>) {
        if ws.key.same_as_last(theta) {
            return;
        }
        let mut alpha = 0.0;
        for k in 0..self.lengths.len() {
            alpha += theta[k];
            (ws.sin[k], ws.cos[k]) = alpha.sin_cos();
        }
    }

    /// Writes `out[k] = u₁ + … + u_{k+1}`: the rate of `αₖ` along `u`.
    fn cumulative_sums(u: ColRef<'_, f64>, out: &mut [f64]) {
        let mut sum = 0.0;
        for (k, o) in out.iter_mut().enumerate() {
            sum += u[k];
            *o = sum;
        }
    }

    /// Writes the m×n matrix whose column `j` is `Σ_{k≥j} lₖ [a_k, b_k]`
    /// (rows 0, 1), with row 2 (if m = 3) set to `orientation`.
    fn suffix_columns(
        &self,
        mut out: MatMut<'_, f64>,
        orientation: f64,
        entry: impl Fn(usize) -> (f64, f64),
    ) {
        let (mut a, mut b) = (0.0, 0.0);
        for j in (0..self.lengths.len()).rev() {
            let (ak, bk) = entry(j);
            a += self.lengths[j] * ak;
            b += self.lengths[j] * bk;
            out[(0, j)] = a;
            out[(1, j)] = b;
            if self.task == PlanarTask::PositionAndOrientation {
                out[(2, j)] = orientation;
            }
        }
    }

    /// Checks `theta` and that `ws` was made by a map with this `n`.
    fn check_theta(&self, ws: &PlanarWorkspace, theta: ColRef<'_, f64>) -> Result<(), LinalgError> {
        let n = self.lengths.len();
        check_shape("workspace", ws.cos.len(), 1, n, 1)?;
        check_col("theta", theta, n)
    }

    fn check_out(&self, what: &'static str, out: &MatMut<'_, f64>) -> Result<(), LinalgError> {
        check_shape(
            what,
            out.nrows(),
            out.ncols(),
            self.task.dim(),
            self.lengths.len(),
        )
    }
}

impl TaskMap for PlanarTaskMap {
    type Workspace = PlanarWorkspace;

    fn dof(&self) -> usize {
        self.lengths.len()
    }

    fn task_dim(&self) -> usize {
        self.task.dim()
    }

    fn workspace(&self) -> PlanarWorkspace {
        let n = self.lengths.len();
        PlanarWorkspace {
            key: JointKey::new(n),
            cos: vec![0.0; n],
            sin: vec![0.0; n],
            u_sum: vec![0.0; n],
            w_sum: vec![0.0; n],
        }
    }

    /// Tip position `x(θ) = [Σ lₖ cos αₖ, Σ lₖ sin αₖ (, αₙ)]` (m, m, rad);
    /// `theta` n (rad), `out` m.
    fn position(
        &self,
        ws: &mut PlanarWorkspace,
        theta: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.check_theta(ws, theta)?;
        check_shape("x output", out.nrows(), 1, self.task.dim(), 1)?;
        self.cumulative_angles(ws, theta);
        let (mut x1, mut x2, mut alpha) = (0.0, 0.0, 0.0);
        for k in 0..self.lengths.len() {
            x1 += self.lengths[k] * ws.cos[k];
            x2 += self.lengths[k] * ws.sin[k];
            alpha += theta[k];
        }
        out[0] = x1;
        out[1] = x2;
        if self.task == PlanarTask::PositionAndOrientation {
            out[2] = alpha;
        }
        Ok(())
    }

    /// Jacobian, eq. (4): column `j` is `[−Σ_{k≥j} lₖ sin αₖ, Σ_{k≥j} lₖ cos αₖ (, 1)]`
    /// (m×n; m/rad, and 1 in the orientation row).
    fn jacobian(
        &self,
        ws: &mut PlanarWorkspace,
        theta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.check_theta(ws, theta)?;
        self.check_out("J output", &out)?;
        self.cumulative_angles(ws, theta);
        self.suffix_columns(out, 1.0, |k| (-ws.sin[k], ws.cos[k]));
        Ok(())
    }

    /// `J̇(θ, θ̇)`: column `j` is `[−Σ_{k≥j} lₖ cos αₖ α̇ₖ, −Σ_{k≥j} lₖ sin αₖ α̇ₖ (, 0)]`
    /// with `α̇ₖ = θ̇₁ + … + θ̇ₖ` (m×n; m/s per rad, `dtheta` in rad/s).
    fn jacobian_rate(
        &self,
        ws: &mut PlanarWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.check_theta(ws, theta)?;
        check_col("dtheta", dtheta, self.lengths.len())?;
        self.check_out("Jdot output", &out)?;
        self.cumulative_angles(ws, theta);
        Self::cumulative_sums(dtheta, &mut ws.u_sum);
        self.suffix_columns(out, 0.0, |k| {
            (-ws.cos[k] * ws.u_sum[k], -ws.sin[k] * ws.u_sum[k])
        });
        Ok(())
    }

    /// `Σᵢⱼ ∂²J/∂θᵢ∂θⱼ uᵢwⱼ`: column `j` is
    /// `[Σ_{k≥j} lₖ sin αₖ ūₖ w̄ₖ, −Σ_{k≥j} lₖ cos αₖ ūₖ w̄ₖ (, 0)]` with
    /// `ūₖ = u₁ + … + uₖ`, `w̄ₖ = w₁ + … + wₖ` (m×n).
    fn jacobian_second_rate(
        &self,
        ws: &mut PlanarWorkspace,
        theta: ColRef<'_, f64>,
        u: ColRef<'_, f64>,
        w: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.check_theta(ws, theta)?;
        check_col("u", u, self.lengths.len())?;
        check_col("w", w, self.lengths.len())?;
        self.check_out("second-rate output", &out)?;
        self.cumulative_angles(ws, theta);
        Self::cumulative_sums(u, &mut ws.u_sum);
        Self::cumulative_sums(w, &mut ws.w_sum);
        self.suffix_columns(out, 0.0, |k| {
            let uw = ws.u_sum[k] * ws.w_sum[k];
            (ws.sin[k] * uw, -ws.cos[k] * uw)
        });
        Ok(())
    }
}
