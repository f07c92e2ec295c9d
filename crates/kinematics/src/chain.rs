//! Spatial serial chains of revolute and prismatic joints: the world position
//! of the tool frame's origin (m = 3), with analytic `J`, `J̇` and the second
//! directional derivative of `J`.

use crate::chain_geometry::{ChainGeometry, Frames, Real};
use crate::{KinematicsError, TaskMap};
use faer::{ColMut, ColRef, MatMut};
use nalgebra::Vector3;
use num_dual::Dual64;
use selfmotion_linalg::check::{check_col, check_shape};
use selfmotion_model::JointKey;
use selfmotion_model::chain::SerialChain;

/// Number of task coordinates of a [`ChainTaskMap`]: the tool position.
const TASK_DIM: usize = 3;

/// Task map of a spatial serial chain: `x(θ) ∈ R³` is the world position (m)
/// of the tool frame's origin, for any chain of revolute and prismatic joints
/// in the conventions of [`SerialChain`].
///
/// With `z_j` the world unit axis of joint `j`, `p_j` the world origin of its
/// joint frame (a point on a revolute axis) and `p = x(θ)`, the Jacobian of
/// eq. (4) has columns
/// `J_j = z_j × (p − p_j)` (revolute, m/rad) or `J_j = z_j` (prismatic, m/m),
/// in the world frame. It keeps only the chain's joint kinds, origins, axes,
/// base pose and tool pose, so it is cheap to clone. The controller needs
/// redundancy, so the chain must have `n > 3` joints.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainTaskMap {
    geometry: ChainGeometry,
}

/// Scratch memory of a [`ChainTaskMap`]: the world axes and joint origins,
/// in `f64` and in dual numbers (for the second rate).
///
/// The `f64` axes, origins and tool position are kept for the last `θ`
/// (compared bit for bit, [`JointKey`]): a controller step asks for `x`, `J`
/// and `J̇` at one `θ`, and the forward pass is most of each.
#[derive(Debug, Clone)]
pub struct ChainWorkspace {
    real: Frames<f64>,
    dual: Frames<Dual64>,
    key: JointKey,
    tip: Vector3<f64>,
}

impl ChainTaskMap {
    /// The tool-position task map (m = 3) of `chain`, for any number of
    /// joints: `x(θ)`, `J` and `J̇` exist for a chain of three or fewer joints
    /// too (`selfmotion inspect` prints them). The redundancy `n > m` is the
    /// controller's requirement, checked where it is needed
    /// ([`crate::Redundancy::new`]).
    ///
    /// # Errors
    /// None today; the `Result` keeps the constructor's signature.
    pub fn new(chain: &SerialChain) -> Result<Self, KinematicsError> {
        Ok(Self {
            geometry: ChainGeometry::new(chain),
        })
    }

    /// The world tool position at `theta` (checked), with `ws.real` holding
    /// the axes and joint origins there: computed by the forward pass unless
    /// `theta` is the last one seen.
    fn place_real(&self, ws: &mut ChainWorkspace, theta: ColRef<'_, f64>) -> Vector3<f64> {
        if !ws.key.same_as_last(theta) {
            ws.tip = self.geometry.place(|j| theta[j], &mut ws.real);
        }
        ws.tip
    }

    /// Columns of `J̇(θ, u)` after `ChainGeometry::place`, passed to `sink`.
    ///
    /// With `ω_{j−1} = Σ_{k<j, revolute} z_k u_k` the angular velocity of
    /// joint `j`'s parent body, `ż_j = ω_{j−1} × z_j` and
    /// `ṗ − ṗ_j = ω_{j−1} × (p − p_j) + Σ_{k≥j} J_k u_k`, so column `j` is
    /// `ż_j × (p − p_j) + z_j × (ṗ − ṗ_j)` (revolute) or `ż_j` (prismatic).
    fn rate_columns<T: Real>(
        &self,
        frames: &mut Frames<T>,
        tip: &Vector3<T>,
        u: ColRef<'_, f64>,
        mut sink: impl FnMut(usize, Vector3<T>),
    ) {
        let mut omega = Vector3::from_element(T::from(0.0));
        for j in 0..self.geometry.dof() {
            frames.omega[j] = omega;
            if self.geometry.is_revolute(j) {
                omega += frames.axis[j] * T::from(u[j]);
            }
        }
        let mut suffix = Vector3::from_element(T::from(0.0));
        for j in (0..self.geometry.dof()).rev() {
            suffix += self.geometry.column(frames, tip, j) * T::from(u[j]);
            let (z, w) = (&frames.axis[j], &frames.omega[j]);
            let z_rate = w.cross(z);
            sink(
                j,
                if self.geometry.is_revolute(j) {
                    let r = tip - frames.point[j];
                    z_rate.cross(&r) + z.cross(&(w.cross(&r) + suffix))
                } else {
                    z_rate
                },
            );
        }
    }
}

/// Writes the 3-vector `v` (through `part`) into column `j` of `out`.
fn write_column<T>(out: &mut MatMut<'_, f64>, j: usize, v: &Vector3<T>, part: impl Fn(&T) -> f64) {
    for r in 0..TASK_DIM {
        out[(r, j)] = part(&v[r]);
    }
}

impl TaskMap for ChainTaskMap {
    type Workspace = ChainWorkspace;

    fn dof(&self) -> usize {
        self.geometry.dof()
    }

    /// Always 3: the tool position.
    fn task_dim(&self) -> usize {
        TASK_DIM
    }

    fn workspace(&self) -> ChainWorkspace {
        let n = self.geometry.dof();
        ChainWorkspace {
            real: Frames::new(n),
            dual: Frames::new(n),
            key: JointKey::new(n),
            tip: Vector3::zeros(),
        }
    }

    /// World position of the tool frame's origin `x(θ) = p` (m); `theta` n
    /// (rad for revolute, m for prismatic joints), `out` 3.
    fn position(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.geometry.check_theta(&ws.real, theta)?;
        check_shape("x output", out.nrows(), 1, TASK_DIM, 1)?;
        let tip = self.place_real(ws, theta);
        for r in 0..TASK_DIM {
            out[r] = tip[r];
        }
        Ok(())
    }

    /// Jacobian, eq. (4), world frame (3×n): column `j` is `z_j × (p − p_j)`
    /// for a revolute joint (m/rad) and `z_j` for a prismatic one (m/m).
    fn jacobian(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.geometry.check_theta(&ws.real, theta)?;
        self.geometry.check_out("J output", &out, TASK_DIM)?;
        let tip = self.place_real(ws, theta);
        for j in 0..self.geometry.dof() {
            write_column(&mut out, j, &self.geometry.column(&ws.real, &tip, j), |v| {
                *v
            });
        }
        Ok(())
    }

    /// `J̇(θ, θ̇)` (3×n): with `ω_{j−1} = Σ_{k<j, revolute} z_k θ̇_k`,
    /// `ż_j = ω_{j−1} × z_j` and `ṗ − ṗ_j = ω_{j−1} × (p − p_j) + Σ_{k≥j} J_k θ̇_k`,
    /// column `j` is `ż_j × (p − p_j) + z_j × (ṗ − ṗ_j)` (revolute) or `ż_j`
    /// (prismatic); `dtheta` n (rad/s or m/s).
    fn jacobian_rate(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.geometry.check_theta(&ws.real, theta)?;
        check_col("dtheta", dtheta, self.geometry.dof())?;
        self.geometry.check_out("Jdot output", &out, TASK_DIM)?;
        let tip = self.place_real(ws, theta);
        self.rate_columns(&mut ws.real, &tip, dtheta, |j, v| {
            write_column(&mut out, j, &v, |v| *v);
        });
        Ok(())
    }

    /// `Σ_kl ∂²J/∂θ_k∂θ_l u_k w_l` (3×n): the derivative of `J̇(θ + s w, u)` at
    /// `s = 0`, computed exactly by evaluating [`TaskMap::jacobian_rate`]'s
    /// recursion in dual numbers at `θ + ε w` and keeping the `ε` part.
    fn jacobian_second_rate(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        u: ColRef<'_, f64>,
        w: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.geometry.check_theta(&ws.real, theta)?;
        check_col("u", u, self.geometry.dof())?;
        check_col("w", w, self.geometry.dof())?;
        self.geometry
            .check_out("second-rate output", &out, TASK_DIM)?;
        let tip = self
            .geometry
            .place(|j| Dual64::new(theta[j], w[j]), &mut ws.dual);
        self.rate_columns(&mut ws.dual, &tip, u, |j, v| {
            write_column(&mut out, j, &v, |v| v.eps);
        });
        Ok(())
    }
}
