//! Spatial serial chains: position and orientation of the tool frame (m = 6),
//! the orientation in exponential coordinates relative to a reference, with
//! `J` analytic and `J̇`, the second rate exact by dual numbers.

use crate::chain_geometry::{ChainGeometry, Frames, Real, ToolPose, lift};
use crate::{KinematicsError, TaskMap};
use faer::{ColMut, ColRef, MatMut};
use nalgebra::{Matrix3, Rotation3, UnitQuaternion, Vector3};
use num_dual::{Dual64, HyperDual64};
use selfmotion_linalg::check::{check_col, check_shape};
use selfmotion_model::JointKey;
use selfmotion_model::chain::SerialChain;
use std::f64::consts::PI;

/// Number of task coordinates of a [`ChainPoseMap`]: position and rotation vector.
const TASK_DIM: usize = 6;

/// Below this `sin²φ`, `φ / sin φ` is its series in `sin²φ` (truncation
/// `≈ 0.02 · sin¹⁰φ < 10⁻¹⁶`).
const LOG_SERIES_BOUND: f64 = 1e-3;

/// Below this `φ²`, the coefficient of `[r]ₓ²` in `J_l⁻¹` is its series in
/// `φ²` (truncation `≈ φ¹⁰ / 2·10⁹ < 10⁻¹⁹`).
const JACOBIAN_SERIES_BOUND: f64 = 1e-2;

/// Task map of a spatial serial chain: the tool frame's world position and
/// its orientation relative to a reference, `x = [p; r] ∈ R⁶`.
///
/// - `p` (m, rows 0..3): world position of the tool frame's origin, as in
///   [`crate::ChainTaskMap`];
/// - `r` (rad, rows 3..6): the rotation vector (exponential coordinates)
///   `r = log(R_refᵀ R(θ))ᵛ` of the tool's world rotation `R(θ)` relative to
///   the world reference rotation `R_ref`, so that `R(θ) = R_ref exp([r]ₓ)`
///   with `‖r‖ ∈ [0, π)` the rotation angle.
///
/// Rates: with `ω = Σ_{revolute j} z_j θ̇_j` the tool's world angular
/// velocity, `Q = R_refᵀ R` has `Q̇ Qᵀ = [R_refᵀ ω]ₓ`, and for `Q = exp([r]ₓ)`,
/// `Q̇ Qᵀ = [J_l(r) ṙ]ₓ` with `J_l` the left Jacobian of SO(3), so
///
/// ```text
/// ṙ = J_l(r)⁻¹ R_refᵀ ω,
/// J_l(r)⁻¹ = I − ½[r]ₓ + (1 − (φ/2) cot(φ/2)) / φ² · [r]ₓ²,   φ = ‖r‖.
/// ```
///
/// The Jacobian of eq. (4) (6×n, world frame) has column `j`
/// `[z_j × (p − p_j); J_l(r)⁻¹ R_refᵀ z_j]` for a revolute joint (m/rad,
/// rad/rad) and `[z_j; 0]` for a prismatic one (m/m, rad/m).
///
/// Singularities of the coordinates: `r` is smooth (analytic) for
/// `‖r‖ < π` and ambiguous at `‖r‖ = π` (`±r` give the same rotation), where
/// `log` jumps and its evaluation from `R` loses all precision. Every
/// evaluation therefore refuses a configuration with
/// `‖r‖ ≥ π − `[`ChainPoseMap::ANGLE_MARGIN`] with
/// [`KinematicsError::OrientationSingular`]; choose `R_ref` near the
/// orientations of the task (for example [`ChainPoseMap::tool_orientation`]
/// at a start configuration). Near `r = 0`, `log` and `J_l⁻¹` use series
/// expansions, so nothing divides by zero.
///
/// With `m = 6` the controller needs `n > 6` joints; a 7-joint arm (the
/// Panda) has one degree of self-motion.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainPoseMap {
    geometry: ChainGeometry,
    /// `R_refᵀ`.
    reference_inverse: Matrix3<f64>,
}

/// Scratch memory of a [`ChainPoseMap`]: the world axes and joint origins in
/// `f64`, `Dual64` (for `J̇`) and `HyperDual64` (for the second rate).
///
/// The `f64` axes, origins and tool pose are kept for the last `θ` (compared
/// bit for bit, [`JointKey`]), which `x` and `J` of one controller step share.
#[derive(Debug, Clone)]
pub struct ChainPoseWorkspace {
    real: Frames<f64>,
    dual: Frames<Dual64>,
    hyper: Frames<HyperDual64>,
    key: JointKey,
    tool: ToolPose<f64>,
}

/// `Σ c_k xᵏ` with the coefficients `c` from the highest power down (Horner).
fn polynomial<T: Real>(coefficients: &[f64], x: T) -> T {
    coefficients
        .iter()
        .fold(T::from(0.0), |acc, &c| acc * x + T::from(c))
}

/// `v = (Q − Qᵀ)ᵛ / 2 = sin φ · a` and `cos φ = (tr Q − 1) / 2` of a
/// rotation `Q` by `φ` about the unit axis `a`.
fn sine_and_cosine<T: Real>(q: &Matrix3<T>) -> (Vector3<T>, T) {
    let half = T::from(0.5);
    let v = Vector3::new(
        q[(2, 1)] - q[(1, 2)],
        q[(0, 2)] - q[(2, 0)],
        q[(1, 0)] - q[(0, 1)],
    ) * half;
    (v, (q[(0, 0)] + q[(1, 1)] + q[(2, 2)] - T::from(1.0)) * half)
}

/// The rotation vector `r = log(Q)ᵛ = φ / sin φ · v` of a rotation `Q` with
/// angle `φ = atan2(‖v‖, cos φ) < π` ([`sine_and_cosine`]); for small `φ`,
/// `φ / sin φ` is the series of `asin(s)/s` in `s² = sin²φ`,
/// `1 + s²/6 + 3s⁴/40 + 5s⁶/112 + 35s⁸/1152`.
fn log<T: Real>(q: &Matrix3<T>) -> Vector3<T> {
    let (v, cosine) = sine_and_cosine(q);
    let s2 = v.dot(&v);
    let k = if cosine.re() > 0.0 && s2.re() < LOG_SERIES_BOUND {
        polynomial(
            &[35.0 / 1152.0, 5.0 / 112.0, 3.0 / 40.0, 1.0 / 6.0, 1.0],
            s2,
        )
    } else {
        let s = s2.sqrt();
        s.atan2(cosine) / s
    };
    v * k
}

/// The rotation angle `φ = ‖log(Q)ᵛ‖ ∈ [0, π]` of `Q` (rad).
fn angle(q: &Matrix3<f64>) -> f64 {
    let (v, cosine) = sine_and_cosine(q);
    v.norm().atan2(cosine)
}

/// `J_l(r)⁻¹ = I − ½[r]ₓ + c(φ²)[r]ₓ²`, `c = (1 − (φ/2) cot(φ/2)) / φ²`,
/// with the series `c = 1/12 + φ²/720 + φ⁴/30240 + φ⁶/1209600 + φ⁸/47900160`
/// for small `φ`.
fn left_jacobian_inverse<T: Real>(r: &Vector3<T>) -> Matrix3<T> {
    let t = r.dot(r);
    let c = if t.re() < JACOBIAN_SERIES_BOUND {
        polynomial(
            &[
                1.0 / 47_900_160.0,
                1.0 / 1_209_600.0,
                1.0 / 30_240.0,
                1.0 / 720.0,
                1.0 / 12.0,
            ],
            t,
        )
    } else {
        let half = t.sqrt() * T::from(0.5);
        let (s, co) = half.sin_cos();
        (T::from(1.0) - half * co / s) / t
    };
    let zero = T::from(0.0);
    #[rustfmt::skip]
    let k = Matrix3::new(
        zero, -r[2], r[1],
        r[2], zero, -r[0],
        -r[1], r[0], zero,
    );
    Matrix3::identity() - k * T::from(0.5) + k * k * c
}

/// Writes the 6-vector `[a; b]` (through `part`) into column `j` of `out`.
fn write_column<T>(
    out: &mut MatMut<'_, f64>,
    j: usize,
    a: &Vector3<T>,
    b: &Vector3<T>,
    part: impl Fn(&T) -> f64,
) {
    for r in 0..3 {
        out[(r, j)] = part(&a[r]);
        out[(r + 3, j)] = part(&b[r]);
    }
}

impl ChainPoseMap {
    /// Smallest accepted distance (rad) of the rotation angle `‖r‖` from its
    /// singularity `π`: evaluations with `‖r‖ ≥ π − 0.1` are refused. There
    /// `sin φ ≥ 0.0998`, so `r = φ / sin φ · v` loses at most a factor `≈ 30`
    /// of precision.
    pub const ANGLE_MARGIN: f64 = 0.1;

    /// The position-and-orientation task map (m = 6) of `chain` with world
    /// reference orientation `reference` (`R_ref`, renormalised).
    ///
    /// # Errors
    /// [`KinematicsError::NotRedundant`] unless the chain has `n > 6`
    /// joints; [`KinematicsError::NonFinite`]
    /// if `reference` has a non-finite or all-zero quaternion.
    pub fn new(
        chain: &SerialChain,
        reference: UnitQuaternion<f64>,
    ) -> Result<Self, KinematicsError> {
        let n = chain.dof();
        if n <= TASK_DIM {
            return Err(KinematicsError::NotRedundant { n, m: TASK_DIM });
        }
        let q = reference.into_inner();
        let unit = q.coords / q.coords.norm();
        if let Some(index) = unit.iter().position(|v| !v.is_finite()) {
            return Err(KinematicsError::NonFinite {
                what: "reference",
                index,
                value: q.coords[index],
            });
        }
        let reference = UnitQuaternion::new_unchecked(nalgebra::Quaternion::from(unit));
        Ok(Self {
            geometry: ChainGeometry::new(chain),
            reference_inverse: reference.to_rotation_matrix().into_inner().transpose(),
        })
    }

    /// The world rotation `R(θ0)` of `chain`'s tool frame at `theta0` (n):
    /// a reference for [`ChainPoseMap::new`] that makes `r(θ0) = 0`.
    ///
    /// # Errors
    /// Wrong length or non-finite entries of `theta0`.
    pub fn tool_orientation(
        chain: &SerialChain,
        theta0: ColRef<'_, f64>,
    ) -> Result<UnitQuaternion<f64>, KinematicsError> {
        check_col("theta0", theta0, chain.dof())?;
        let geometry = ChainGeometry::new(chain);
        let tool = geometry.place_pose(|j| theta0[j], &mut Frames::new(chain.dof()));
        Ok(UnitQuaternion::from_rotation_matrix(
            &Rotation3::from_matrix(&tool.rotation),
        ))
    }

    /// The reference orientation `R_ref` (world frame).
    pub fn reference(&self) -> UnitQuaternion<f64> {
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(
            self.reference_inverse.transpose(),
        ))
    }

    /// The tool pose and `r` at `θ(j)`, refusing `‖r‖ ≥ π − ANGLE_MARGIN`.
    fn pose<T: Real>(
        &self,
        theta: impl Fn(usize) -> T,
        frames: &mut Frames<T>,
    ) -> Result<(ToolPose<T>, Vector3<T>), KinematicsError> {
        self.with_orientation(self.geometry.place_pose(theta, frames))
    }

    /// [`ChainPoseMap::pose`] at `theta` in `f64` (checked), with `ws.real`
    /// holding the axes and joint origins there: the forward pass runs
    /// unless `theta` is the last one seen.
    fn real_pose(
        &self,
        ws: &mut ChainPoseWorkspace,
        theta: ColRef<'_, f64>,
    ) -> Result<(ToolPose<f64>, Vector3<f64>), KinematicsError> {
        if !ws.key.same_as_last(theta) {
            ws.tool = self.geometry.place_pose(|j| theta[j], &mut ws.real);
        }
        self.with_orientation(ws.tool)
    }

    /// The tool pose and its `r`, refusing `‖r‖ ≥ π − ANGLE_MARGIN`.
    fn with_orientation<T: Real>(
        &self,
        tool: ToolPose<T>,
    ) -> Result<(ToolPose<T>, Vector3<T>), KinematicsError> {
        let q = lift::<T, 3, 3>(&self.reference_inverse) * tool.rotation;
        let phi = angle(&q.map(|v| v.re()));
        let limit = PI - Self::ANGLE_MARGIN;
        if phi >= limit {
            return Err(KinematicsError::OrientationSingular { angle: phi, limit });
        }
        Ok((tool, log(&q)))
    }

    /// Columns `[J_p; J_r]` of `J` at `θ(j)`, passed to `sink`: `J_p` as in
    /// the tool-position map, `J_r = J_l(r)⁻¹ R_refᵀ z_j` or `0`.
    fn columns<T: Real>(
        &self,
        theta: impl Fn(usize) -> T,
        frames: &mut Frames<T>,
        sink: impl FnMut(usize, &Vector3<T>, &Vector3<T>),
    ) -> Result<(), KinematicsError> {
        let (tool, r) = self.pose(theta, frames)?;
        self.columns_at(&tool, &r, frames, sink);
        Ok(())
    }

    /// [`ChainPoseMap::columns`] from the tool pose and `r` at the `θ` of
    /// `frames`.
    fn columns_at<T: Real>(
        &self,
        tool: &ToolPose<T>,
        r: &Vector3<T>,
        frames: &Frames<T>,
        mut sink: impl FnMut(usize, &Vector3<T>, &Vector3<T>),
    ) {
        let rotation_rate = left_jacobian_inverse(r) * lift::<T, 3, 3>(&self.reference_inverse);
        for j in 0..self.geometry.dof() {
            let position = self.geometry.column(frames, &tool.origin, j);
            let orientation = if self.geometry.is_revolute(j) {
                rotation_rate * frames.axis[j]
            } else {
                Vector3::from_element(T::from(0.0))
            };
            sink(j, &position, &orientation);
        }
    }
}

impl TaskMap for ChainPoseMap {
    type Workspace = ChainPoseWorkspace;

    fn dof(&self) -> usize {
        self.geometry.dof()
    }

    /// Always 6: tool position and rotation vector.
    fn task_dim(&self) -> usize {
        TASK_DIM
    }

    fn workspace(&self) -> ChainPoseWorkspace {
        let n = self.geometry.dof();
        ChainPoseWorkspace {
            real: Frames::new(n),
            dual: Frames::new(n),
            hyper: Frames::new(n),
            key: JointKey::new(n),
            tool: ToolPose {
                origin: Vector3::zeros(),
                rotation: Matrix3::identity(),
            },
        }
    }

    /// `x(θ) = [p; r]`: world tool origin `p` (m) and rotation vector
    /// `r = log(R_refᵀ R(θ))ᵛ` (rad); `theta` n, `out` 6.
    ///
    /// # Errors
    /// Wrong sizes, non-finite entries, or
    /// [`KinematicsError::OrientationSingular`] if `‖r‖ ≥ π − ANGLE_MARGIN`.
    fn position(
        &self,
        ws: &mut ChainPoseWorkspace,
        theta: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.geometry.check_theta(&ws.real, theta)?;
        check_shape("x output", out.nrows(), 1, TASK_DIM, 1)?;
        let (tool, r) = self.real_pose(ws, theta)?;
        for i in 0..3 {
            out[i] = tool.origin[i];
            out[i + 3] = r[i];
        }
        Ok(())
    }

    /// Jacobian, eq. (4), 6×n: column `j` is
    /// `[z_j × (p − p_j); J_l(r)⁻¹ R_refᵀ z_j]` (revolute) or `[z_j; 0]`
    /// (prismatic).
    ///
    /// # Errors
    /// As [`TaskMap::position`].
    fn jacobian(
        &self,
        ws: &mut ChainPoseWorkspace,
        theta: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.geometry.check_theta(&ws.real, theta)?;
        self.geometry.check_out("J output", &out, TASK_DIM)?;
        let (tool, r) = self.real_pose(ws, theta)?;
        self.columns_at(&tool, &r, &ws.real, |j, a, b| {
            write_column(&mut out, j, a, b, |v| *v);
        });
        Ok(())
    }

    /// `J̇(θ, θ̇)` (6×n): the derivative of `J(θ + s θ̇)` at `s = 0`, exact,
    /// as the `ε` part of [`TaskMap::jacobian`]'s formula evaluated in dual
    /// numbers at `θ + ε θ̇`; `dtheta` n.
    ///
    /// # Errors
    /// As [`TaskMap::position`].
    fn jacobian_rate(
        &self,
        ws: &mut ChainPoseWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.geometry.check_theta(&ws.real, theta)?;
        check_col("dtheta", dtheta, self.geometry.dof())?;
        self.geometry.check_out("Jdot output", &out, TASK_DIM)?;
        self.columns(
            |j| Dual64::new(theta[j], dtheta[j]),
            &mut ws.dual,
            |j, a, b| write_column(&mut out, j, a, b, |v| v.eps),
        )
    }

    /// `Σ_kl ∂²J/∂θ_k∂θ_l u_k w_l` (6×n): exact, as the `ε₁ε₂` part of
    /// [`TaskMap::jacobian`]'s formula evaluated in hyper-dual numbers at
    /// `θ + ε₁ u + ε₂ w`.
    ///
    /// # Errors
    /// As [`TaskMap::position`].
    fn jacobian_second_rate(
        &self,
        ws: &mut ChainPoseWorkspace,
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
        self.columns(
            |j| HyperDual64::new(theta[j], u[j], w[j], 0.0),
            &mut ws.hyper,
            |j, a, b| write_column(&mut out, j, a, b, |v| v.eps1eps2),
        )
    }
}
