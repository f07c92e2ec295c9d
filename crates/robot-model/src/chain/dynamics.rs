//! The rigid-body dynamics of a [`SerialChain`], linear in the standard
//! inertial parameters: [`ChainDynamics`].

use super::SerialChain;
use super::crba::Crba;
use super::frames::{Frames, Real};
use super::regressor::{BODY_PARAMETERS, body_regressor};
use super::rnea::Rnea;
use crate::dynamics::check_output;
use crate::{Dynamics, ModelError};
use faer::{Col, ColMut, ColRef, MatMut, MatRef};
use num_dual::Dual64;
use selfmotion_linalg::check::{check_col, check_shape};

/// The joint friction model of a [`ChainDynamics`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Friction {
    /// Viscous friction `f_v,j θ̇_j` per joint (the default).
    #[default]
    Viscous,
    /// Viscous plus a smooth Coulomb term, `f_v,j θ̇_j + f_c,j tanh(θ̇_j / smoothing)`.
    ViscousAndCoulomb {
        /// Rate (rad/s or m/s) over which the smooth sign goes from −0.76 to
        /// 0.76, `> 0`; for example 0.01.
        smoothing: f64,
    },
}

/// Rigid-body dynamics of a spatial serial chain, `M(θ)θ̈ + N(θ,θ̇) = τ`
/// (eq. 1), linear in the standard inertial parameters (eq. 3).
///
/// # Parameter order
/// `φ = [π_1, …, π_n, f_v1 … f_vn, (f_c1 … f_cn)]`, `p = 11n` with
/// [`Friction::Viscous`] and `12n` with [`Friction::ViscousAndCoulomb`]:
/// - `π_i` (columns `10(i−1) … 10i − 1`): the 10 standard parameters of body
///   `i` in Pinocchio's order ([`super::RigidBody::parameters`]),
///   `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`
///   (kg, kg·m, kg·m²), in body `i`'s frame, inertia about its origin;
/// - `f_vj` (column `10n + j − 1`): viscous friction of joint `j` (N·m·s/rad
///   or N·s/m, the URDF's `damping`);
/// - `f_cj` (column `11n + j − 1`): Coulomb friction level of joint `j` (N·m
///   or N, the URDF's `friction`), multiplied by `tanh(θ̇_j / smoothing)`.
///
/// # Algorithms
/// - [`ChainDynamics::regressor`], `Y_M` and `Y_N`: the Newton–Euler
///   regressor of Atkeson, An and Hollerbach (1986), the object Pinocchio's
///   `computeJointTorqueRegressor` computes, O(n²) with body-frame
///   velocities and accelerations (gravity as the base acceleration `−g`);
/// - `Y_Ṁ(θ, θ̇, v)` and `Ṁ`: the same recursions on dual numbers at
///   `θ + ε θ̇`, whose `ε` part is the derivative along `θ̇` (exact, not a
///   finite difference);
/// - `M(θ;φ)`: the composite-rigid-body algorithm (Featherstone 2008,
///   ch. 6) in the base frame, O(n²); `Ṁ` is the same on dual numbers;
/// - [`ChainDynamics::inverse_dynamics`] and `N`: Featherstone's recursive
///   Newton–Euler algorithm in 6×6 Plücker form, written independently of the
///   regressor.
///
/// Any `φ` is accepted (it need not be physical).
#[derive(Debug, Clone)]
pub struct ChainDynamics {
    chain: SerialChain,
    friction: Friction,
}

/// Scratch memory of a [`ChainDynamics`]: body frames and CRBA buffers in
/// `f64` and in dual numbers, and the RNEA's buffers.
#[derive(Debug, Clone)]
pub struct ChainWorkspace {
    real: Frames<f64>,
    dual: Frames<Dual64>,
    crba: Crba<f64>,
    crba_dual: Crba<Dual64>,
    rnea: Rnea,
    q: Vec<f64>,
    dq: Vec<f64>,
    ddq: Vec<f64>,
    phi: Vec<f64>,
    tau: Vec<f64>,
    /// `M` or `Ṁ`, n×n column major, before it is copied out.
    matrix: Vec<f64>,
}

/// Which joint-state terms a recursion sees.
#[derive(Clone, Copy)]
struct State<'a> {
    theta: ColRef<'a, f64>,
    dtheta: Option<ColRef<'a, f64>>,
    ddtheta: Option<ColRef<'a, f64>>,
    gravity: bool,
}

/// Loads `q` (and `q̇`, `q̈` or zeros) into `frames` and runs the forward pass;
/// `position(i)` gives `q_i` in the frames' scalar.
fn load<T: Real>(frames: &mut Frames<T>, state: State<'_>, position: impl Fn(usize) -> T) {
    let value = |x: Option<ColRef<'_, f64>>, i: usize| T::from(x.map_or(0.0, |x| x[i]));
    for i in 0..frames.dof() {
        frames.q[i] = position(i);
        frames.dq[i] = value(state.dtheta, i);
        frames.ddq[i] = value(state.ddtheta, i);
    }
    frames.forward(state.gravity);
}

/// Loads `q_i = position(i)` into `frames` and poses the bodies (no velocities
/// or accelerations: all that `M` needs).
fn load_positions<T: Real>(frames: &mut Frames<T>, position: impl Fn(usize) -> T) {
    for i in 0..frames.dof() {
        frames.q[i] = position(i);
    }
    frames.pose();
}

impl ChainDynamics {
    /// Dynamics of `chain` with the friction model `friction`.
    ///
    /// # Errors
    /// [`ModelError::NonPhysical`] for a Coulomb smoothing that is not finite
    /// and `> 0`.
    pub fn new(chain: SerialChain, friction: Friction) -> Result<Self, ModelError> {
        if let Friction::ViscousAndCoulomb { smoothing } = friction {
            if !(smoothing.is_finite() && smoothing > 0.0) {
                return Err(ModelError::NonPhysical {
                    link: 0,
                    what: "Coulomb friction smoothing",
                    value: smoothing,
                    why: "must be finite and > 0",
                });
            }
        }
        Ok(Self { chain, friction })
    }

    /// The chain.
    #[must_use]
    pub fn chain(&self) -> &SerialChain {
        &self.chain
    }

    /// The friction model.
    #[must_use]
    pub fn friction(&self) -> Friction {
        self.friction
    }

    /// The parameters `φ` (length `p`, order of [`ChainDynamics`]) of the
    /// chain's bodies and joints: each body's [`super::RigidBody::parameters`],
    /// then the joints' `damping` and, with Coulomb friction, their `coulomb`.
    #[must_use]
    pub fn parameters(&self) -> Col<f64> {
        let n = self.dof();
        let mut phi = Col::<f64>::zeros(self.num_parameters());
        for (i, (body, joint)) in self
            .chain
            .bodies()
            .iter()
            .zip(self.chain.joints())
            .enumerate()
        {
            for (c, value) in body.parameters().into_iter().enumerate() {
                phi[BODY_PARAMETERS * i + c] = value;
            }
            phi[BODY_PARAMETERS * n + i] = joint.damping;
            if let Friction::ViscousAndCoulomb { .. } = self.friction {
                phi[(BODY_PARAMETERS + 1) * n + i] = joint.coulomb;
            }
        }
        phi
    }

    /// Full regressor of eq. (3): writes `Y(θ,θ̇,θ̈)` (n×p) into `out`, so that
    /// `Y φ = M(θ;φ) θ̈ + N(θ,θ̇;φ)` (N·m or N per row; `θ` in rad or m, `θ̇`,
    /// `θ̈` their rates). The same matrix as Pinocchio's
    /// `computeJointTorqueRegressor` in the columns `π_i`, plus the friction
    /// columns.
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    pub fn regressor(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        ddtheta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        check_col("ddtheta", ddtheta, n)?;
        let state = State {
            theta,
            dtheta: Some(dtheta),
            ddtheta: Some(ddtheta),
            gravity: true,
        };
        self.real_regressor(ws, state, out)
    }

    /// Recursive Newton–Euler inverse dynamics, eq. (1): writes
    /// `τ = M(θ;φ) θ̈ + N(θ,θ̇;φ)` (n, N·m or N) into `tau` for any `φ`,
    /// building each body's spatial inertia from `π_i` (Featherstone's RNEA
    /// plus the friction of [`Friction`]).
    ///
    /// # Errors
    /// Wrong sizes or non-finite entries.
    pub fn inverse_dynamics(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        ddtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        tau: ColMut<'_, f64>,
    ) -> Result<(), ModelError> {
        check_col("ddtheta", ddtheta, self.dof())?;
        self.rnea(ws, theta, dtheta, Some(ddtheta), phi, tau)
    }

    /// RNEA with friction, `θ̈ = 0` when `ddtheta` is `None`.
    fn rnea(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        ddtheta: Option<ColRef<'_, f64>>,
        phi: ColRef<'_, f64>,
        mut tau: ColMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        check_col("phi", phi, self.num_parameters())?;
        check_shape("vector output", tau.nrows(), 1, n, 1)?;
        for i in 0..n {
            ws.q[i] = theta[i];
            ws.dq[i] = dtheta[i];
            ws.ddq[i] = ddtheta.map_or(0.0, |a| a[i]);
        }
        for (k, slot) in ws.phi.iter_mut().enumerate() {
            *slot = phi[k];
        }
        ws.rnea
            .torques(&self.chain, &ws.q, &ws.dq, &ws.ddq, &ws.phi, &mut ws.tau);
        for i in 0..n {
            tau[i] = ws.tau[i] + self.friction_torque(i, dtheta[i], phi);
        }
        Ok(())
    }

    /// Friction torque of joint `j` at rate `rate` for parameters `φ`.
    fn friction_torque(&self, j: usize, rate: f64, phi: ColRef<'_, f64>) -> f64 {
        let n = self.dof();
        let viscous = phi[BODY_PARAMETERS * n + j] * rate;
        match self.friction {
            Friction::Viscous => viscous,
            Friction::ViscousAndCoulomb { smoothing } => {
                viscous + phi[(BODY_PARAMETERS + 1) * n + j] * (rate / smoothing).tanh()
            }
        }
    }

    /// Writes the `f64` regressor at `state` into `out` (friction columns
    /// from `state.dtheta`, zero without it). Checks `out` only.
    fn real_regressor(
        &self,
        ws: &mut ChainWorkspace,
        state: State<'_>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_output("regressor output", &out, self.dof(), self.num_parameters())?;
        load(&mut ws.real, state, |i| state.theta[i]);
        out.fill(0.0);
        let at_rest = state.dtheta.is_none();
        body_regressor(&mut ws.real, at_rest, |j, c, value| out[(j, c)] = value);
        if let Some(dtheta) = state.dtheta {
            for j in 0..n {
                out[(j, BODY_PARAMETERS * n + j)] = dtheta[j];
                if let Friction::ViscousAndCoulomb { smoothing } = self.friction {
                    out[(j, (BODY_PARAMETERS + 1) * n + j)] = (dtheta[j] / smoothing).tanh();
                }
            }
        }
        Ok(())
    }

    /// Loads the dual frames at `θ + ε θ̇` with `q̇ = 0`, `q̈ = v`, no gravity.
    fn load_dual(
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
    ) {
        let state = State {
            theta,
            dtheta: None,
            ddtheta: Some(v),
            gravity: false,
        };
        load(&mut ws.dual, state, |i| Dual64::new(theta[i], dtheta[i]));
    }
}

/// The `10 n` body parameters `[π_1 … π_n]` at the head of `φ`, as a slice:
/// `φ`'s own memory when it is contiguous, else copied into `buffer`.
fn body_parameters<'a>(phi: ColRef<'a, f64>, n: usize, buffer: &'a mut [f64]) -> &'a [f64] {
    let len = BODY_PARAMETERS * n;
    match phi.try_as_col_major() {
        Some(contiguous) => &contiguous.as_slice()[..len],
        None => {
            for (k, slot) in buffer[..len].iter_mut().enumerate() {
                *slot = phi[k];
            }
            &buffer[..len]
        }
    }
}

impl Dynamics for ChainDynamics {
    type Workspace = ChainWorkspace;

    fn dof(&self) -> usize {
        self.chain.dof()
    }

    fn num_parameters(&self) -> usize {
        let n = self.dof();
        match self.friction {
            Friction::Viscous => (BODY_PARAMETERS + 1) * n,
            Friction::ViscousAndCoulomb { .. } => (BODY_PARAMETERS + 2) * n,
        }
    }

    fn workspace(&self) -> ChainWorkspace {
        let n = self.dof();
        ChainWorkspace {
            real: Frames::new(&self.chain),
            dual: Frames::new(&self.chain),
            crba: Crba::new(n),
            crba_dual: Crba::new(n),
            rnea: Rnea::new(n),
            q: vec![0.0; n],
            dq: vec![0.0; n],
            ddq: vec![0.0; n],
            phi: vec![0.0; self.num_parameters()],
            tau: vec![0.0; n],
            matrix: vec![0.0; n * n],
        }
    }

    /// `Y_M(θ, v)`: the regressor with `θ̇ = 0`, `θ̈ = v`, no gravity and no
    /// friction (friction columns zero).
    fn inertia_regressor(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("v", v, n)?;
        let state = State {
            theta,
            dtheta: None,
            ddtheta: Some(v),
            gravity: false,
        };
        self.real_regressor(ws, state, out)
    }

    /// `Y_N(θ, θ̇)`: the regressor with `θ̈ = 0`, gravity and friction.
    fn nonlinear_regressor(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        let state = State {
            theta,
            dtheta: Some(dtheta),
            ddtheta: None,
            gravity: true,
        };
        self.real_regressor(ws, state, out)
    }

    /// `Y_Ṁ(θ, θ̇, v) = d/dε Y_M(θ + ε θ̇, v)` at `ε = 0`: the `Y_M` recursion
    /// on dual numbers `θ + ε θ̇` (friction columns zero).
    fn inertia_rate_regressor(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        check_col("v", v, n)?;
        check_output("regressor output", &out, self.dof(), self.num_parameters())?;
        Self::load_dual(ws, theta, dtheta, v);
        out.fill(0.0);
        body_regressor(&mut ws.dual, true, |j, c, value| out[(j, c)] = value.eps);
        Ok(())
    }

    /// `M(θ;φ)` by the composite-rigid-body algorithm (Featherstone 2008,
    /// ch. 6; friction parameters do not enter), exactly symmetric.
    fn inertia(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("phi", phi, self.num_parameters())?;
        check_output("matrix output", &out, self.dof(), n)?;
        load_positions(&mut ws.real, |i| theta[i]);
        let parameters = body_parameters(phi, n, &mut ws.phi);
        ws.crba
            .inertia_matrix(&ws.real, parameters, |x| x, &mut ws.matrix);
        out.copy_from(MatRef::from_column_major_slice(&ws.matrix, n, n));
        Ok(())
    }

    /// `N(θ,θ̇;φ)`: the RNEA with `θ̈ = 0`, gravity and friction.
    fn nonlinear(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        out: ColMut<'_, f64>,
    ) -> Result<(), ModelError> {
        self.rnea(ws, theta, dtheta, None, phi, out)
    }

    /// `Ṁ(θ,θ̇;φ) = d/dε M(θ + ε θ̇; φ)` at `ε = 0`: the CRBA of
    /// [`Dynamics::inertia`] on dual numbers.
    fn inertia_rate(
        &self,
        ws: &mut ChainWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        check_col("phi", phi, self.num_parameters())?;
        check_output("matrix output", &out, self.dof(), n)?;
        load_positions(&mut ws.dual, |i| Dual64::new(theta[i], dtheta[i]));
        let parameters = body_parameters(phi, n, &mut ws.phi);
        ws.crba_dual
            .inertia_matrix(&ws.dual, parameters, |x| x.eps, &mut ws.matrix);
        out.copy_from(MatRef::from_column_major_slice(&ws.matrix, n, n));
        Ok(())
    }
}
