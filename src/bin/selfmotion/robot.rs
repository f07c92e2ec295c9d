//! The models `selfmotion inspect` can load and their evaluation at one state.

use crate::options::{ModelChoice, Options};
use crate::states::JointState;
use faer::reborrow::ReborrowMut;
use faer::{Col, ColMut, ColRef, Mat, MatMut};
use selfmotion::kinematics::{ChainTaskMap, PlanarTask, PlanarTaskMap, TaskMap};
use selfmotion::model::chain::{RigidBody, SerialChain, UrdfOptions};
use selfmotion::model::{
    ChainDynamics, Dynamics, Friction, InertiaCertificate, ModelError, PaperArm,
};

/// The shipped Panda description, embedded so that the binary runs anywhere.
const PANDA_URDF: &str = include_str!("../../../robots/panda.urdf");

/// Names of the 10 standard parameters of a body, in
/// [`selfmotion::model::chain::RigidBody::parameters`]'s order.
const BODY_PARAMETER_NAMES: [&str; 10] = [
    "m", "mcx", "mcy", "mcz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz",
];

/// Most joints `inspect` evaluates: its output holds `Y`, `Y_M` and `Y_N`, each
/// n × 12n, so the size is checked before anything of it is allocated.
pub const MAX_JOINTS: usize = 256;

/// Relative tolerance of the physical-consistency check of `--phi`.
const CONSISTENCY_TOLERANCE: f64 = 1e-12;

/// A loaded model: dynamics and task map.
// One value per run: the size difference of the variants does not matter.
#[allow(clippy::large_enum_variant)]
pub enum Robot {
    /// The paper's arm with the tip-position task (m = 2).
    Paper {
        /// The tip-position task map on [`PaperArm::LINK_LENGTHS`].
        task: PlanarTaskMap,
    },
    /// A spatial chain with the tool-position task (m = 3).
    Chain {
        /// `"panda"` or the URDF path as given.
        name: String,
        /// Dynamics with viscous friction.
        dynamics: ChainDynamics,
        /// Tool-position task map.
        task: ChainTaskMap,
    },
}

/// Everything printed for one state.
#[allow(non_snake_case)]
pub struct Evaluation {
    /// `M(θ;φ)`, n×n.
    pub M: Mat<f64>,
    /// `N(θ,θ̇;φ)`, n.
    pub N: Col<f64>,
    /// `Y(θ,θ̇,θ̈)`, n×p.
    pub Y: Mat<f64>,
    /// `Y_M(θ,θ̈)`, n×p.
    pub Y_M: Mat<f64>,
    /// `Y_N(θ,θ̇)`, n×p.
    pub Y_N: Mat<f64>,
    /// Inverse dynamics `τ`, n.
    pub tau: Col<f64>,
    /// Task position `x(θ)`, m.
    pub x: Col<f64>,
    /// `J(θ)`, m×n.
    pub J: Mat<f64>,
    /// `J̇(θ,θ̇)`, m×n.
    pub Jdot: Mat<f64>,
}

impl Robot {
    /// Loads the model `options` names, with its URDF warnings (the
    /// caller prints them).
    pub fn load(options: &Options) -> Result<(Self, Vec<String>), String> {
        let urdf = UrdfOptions {
            locked: options.locked.clone(),
        };
        let (name, read) = match &options.model {
            ModelChoice::Paper => {
                let task = PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position)
                    .map_err(|e| format!("paper arm task map: {e}"))?;
                return Ok((Self::Paper { task }, Vec::new()));
            }
            ModelChoice::Panda { tool } => (
                "panda".to_owned(),
                SerialChain::from_urdf_str_with(PANDA_URDF, tool, &urdf),
            ),
            ModelChoice::Urdf { path, tool } => (
                path.display().to_string(),
                SerialChain::from_urdf_file_with(path, tool, &urdf),
            ),
        };
        let read = read.map_err(|e| format!("model {name}: {e}"))?;
        let chain = read.chain;
        if chain.dof() > MAX_JOINTS {
            return Err(format!(
                "model {name}: {} joints, more than inspect's limit of {MAX_JOINTS}",
                chain.dof()
            ));
        }
        let warnings = read
            .warnings
            .iter()
            .map(|w| format!("model {name}: {w}"))
            .collect();
        let task =
            ChainTaskMap::new(&chain).map_err(|e| format!("model {name}: tool position: {e}"))?;
        let friction = match options.coulomb {
            None => Friction::Viscous,
            Some(smoothing) => Friction::ViscousAndCoulomb { smoothing },
        };
        let dynamics =
            ChainDynamics::new(chain, friction).map_err(|e| format!("model {name}: {e}"))?;
        let robot = Self::Chain {
            name,
            dynamics,
            task,
        };
        Ok((robot, warnings))
    }

    /// `Ok` if `phi` is certified physical: every block of the model's
    /// inertia certificate ([`PaperArm::inertia_certificate`],
    /// [`ChainDynamics::inertia_certificate`]) is positive semidefinite at
    /// `phi`, which gives `M(θ;φ) ⪰ 0` for every `θ`. A chain with a prismatic
    /// joint has no certificate; its bodies' pseudo-inertias
    /// ([`RigidBody::pseudo_inertia`], the same blocks up to a congruence)
    /// are checked instead, which is physical consistency itself.
    pub fn check_physical(&self, phi: ColRef<'_, f64>) -> Result<(), String> {
        let values: Vec<f64> = phi.iter().copied().collect();
        let blocks = match self {
            Self::Paper { .. } => certified_blocks(&PaperArm.inertia_certificate(), &values),
            Self::Chain { dynamics, .. } => match dynamics.inertia_certificate(1.0) {
                Ok(certificate) => certified_blocks(&certificate, &values),
                Err(_) => (0..dynamics.dof())
                    .map(|i| {
                        let pi: [f64; 10] = std::array::from_fn(|c| values[10 * i + c]);
                        let j = RigidBody::pseudo_inertia(&pi);
                        Mat::from_fn(4, 4, |r, c| j[(r, c)])
                    })
                    .collect(),
            },
        };
        for (k, block) in blocks.iter().enumerate() {
            let lowest = block
                .self_adjoint_eigenvalues(faer::Side::Lower)
                .map_err(|e| format!("--phi: eigenvalues of certificate block {k}: {e:?}"))?
                .into_iter()
                .fold(f64::INFINITY, f64::min);
            let size = (0..block.nrows())
                .map(|r| block[(r, r)].abs())
                .fold(0.0, f64::max);
            if lowest.is_nan() || lowest < -CONSISTENCY_TOLERANCE * size {
                return Err(format!(
                    "--phi is not physically consistent: block {} of the inertia certificate \
                     has the eigenvalue {lowest:e} < 0, so M(theta; phi) may be indefinite \
                     (give --non-physical to use it anyway)",
                    k + 1
                ));
            }
        }
        Ok(())
    }

    /// The model's name.
    pub fn name(&self) -> &str {
        match self {
            Self::Paper { .. } => "paper",
            Self::Chain { name, .. } => name,
        }
    }

    /// The tool frame of a chain, `None` for the paper's arm.
    pub fn tool(&self) -> Option<&str> {
        match self {
            Self::Paper { .. } => None,
            Self::Chain { dynamics, .. } => Some(dynamics.chain().tool_name()),
        }
    }

    /// Number of joints `n`.
    pub fn dof(&self) -> usize {
        match self {
            Self::Paper { .. } => PaperArm.dof(),
            Self::Chain { dynamics, .. } => dynamics.dof(),
        }
    }

    /// The model's own parameters `φ`: the paper's printed values (which
    /// ERRATA E1 leaves unchanged) or the chain's from its URDF.
    pub fn parameters(&self) -> Col<f64> {
        match self {
            Self::Paper { .. } => PaperArm::printed_parameters(),
            Self::Chain { dynamics, .. } => dynamics.parameters(),
        }
    }

    /// The names of `φ`'s entries, in order: `phi1`…`phi6` and
    /// `joint1.fv`…`joint3.fv` for the paper's arm (its φ7…φ9 are the joints'
    /// viscous friction); `bodyI.m`, `bodyI.mcx`, … `bodyI.Izz` per body,
    /// `jointJ.fv` per joint and, with `--coulomb`, `jointJ.fc` per joint for
    /// a chain (from 1 at the base).
    pub fn parameter_names(&self) -> Vec<String> {
        let n = self.dof();
        let friction = (1..=n).map(|j| format!("joint{j}.fv"));
        match self {
            Self::Paper { .. } => (1..=6).map(|k| format!("phi{k}")).chain(friction).collect(),
            Self::Chain { dynamics, .. } => {
                let coulomb = match dynamics.friction() {
                    Friction::Viscous => 0..0,
                    Friction::ViscousAndCoulomb { .. } => 1..n + 1,
                };
                (1..=n)
                    .flat_map(|i| BODY_PARAMETER_NAMES.map(|c| format!("body{i}.{c}")))
                    .chain(friction)
                    .chain(coulomb.map(|j| format!("joint{j}.fc")))
                    .collect()
            }
        }
    }

    /// Evaluates the model at `state` with parameters `phi`.
    pub fn evaluate(&self, phi: ColRef<'_, f64>, state: &JointState) -> Result<Evaluation, String> {
        match self {
            Self::Paper { task } => evaluate(&PaperArm, task, phi, state),
            Self::Chain { dynamics, task, .. } => evaluate(dynamics, task, phi, state),
        }
    }
}

/// The blocks `B_k(φ) = Σᵢ φᵢ A_{k,i}` of `certificate` at `phi`.
fn certified_blocks(certificate: &InertiaCertificate, phi: &[f64]) -> Vec<Mat<f64>> {
    certificate
        .blocks
        .iter()
        .map(|block| {
            let mut sum = Mat::<f64>::zeros(block[0].nrows(), block[0].ncols());
            for (a, &value) in block.iter().zip(phi) {
                sum += a * value;
            }
            sum
        })
        .collect()
}

/// The full regressor and inverse dynamics of a model, on top of [`Dynamics`].
trait InverseDynamics: Dynamics {
    /// Writes `Y(θ,θ̇,θ̈)` (n×p, eq. 3) into `out`.
    fn full_regressor(
        &self,
        ws: &mut Self::Workspace,
        state: &JointState,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError>;

    /// Writes `τ = M(θ;φ)θ̈ + N(θ,θ̇;φ)` (n, eq. 1) into `out`.
    fn torque(
        &self,
        ws: &mut Self::Workspace,
        state: &JointState,
        phi: ColRef<'_, f64>,
        out: ColMut<'_, f64>,
    ) -> Result<(), ModelError>;
}

impl InverseDynamics for PaperArm {
    /// `Y = Y_M(θ,θ̈) + Y_N(θ,θ̇)`: the arm has no separate full regressor.
    fn full_regressor(
        &self,
        ws: &mut Self::Workspace,
        state: &JointState,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let (n, p) = (self.dof(), self.num_parameters());
        let mut y_n = Mat::zeros(n, p);
        self.inertia_regressor(
            ws,
            state.theta.as_ref(),
            state.ddtheta.as_ref(),
            out.rb_mut(),
        )?;
        self.nonlinear_regressor(
            ws,
            state.theta.as_ref(),
            state.dtheta.as_ref(),
            y_n.as_mut(),
        )?;
        out += &y_n;
        Ok(())
    }

    /// `τ = M θ̈ + N` from the closed form of eq. (68).
    fn torque(
        &self,
        ws: &mut Self::Workspace,
        state: &JointState,
        phi: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        let mut m = Mat::zeros(n, n);
        self.inertia(ws, state.theta.as_ref(), phi, m.as_mut())?;
        self.nonlinear(
            ws,
            state.theta.as_ref(),
            state.dtheta.as_ref(),
            phi,
            out.rb_mut(),
        )?;
        out += &m * &state.ddtheta;
        Ok(())
    }
}

impl InverseDynamics for ChainDynamics {
    /// The Newton–Euler regressor, [`ChainDynamics::regressor`].
    fn full_regressor(
        &self,
        ws: &mut Self::Workspace,
        state: &JointState,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let JointState {
            theta,
            dtheta,
            ddtheta,
        } = state;
        self.regressor(ws, theta.as_ref(), dtheta.as_ref(), ddtheta.as_ref(), out)
    }

    /// Featherstone's RNEA, [`ChainDynamics::inverse_dynamics`].
    fn torque(
        &self,
        ws: &mut Self::Workspace,
        state: &JointState,
        phi: ColRef<'_, f64>,
        out: ColMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let JointState {
            theta,
            dtheta,
            ddtheta,
        } = state;
        self.inverse_dynamics(
            ws,
            theta.as_ref(),
            dtheta.as_ref(),
            ddtheta.as_ref(),
            phi,
            out,
        )
    }
}

/// Every quantity of [`Evaluation`] for `dynamics` and `task` at `state`.
#[allow(non_snake_case)]
fn evaluate<D: InverseDynamics, T: TaskMap>(
    dynamics: &D,
    task: &T,
    phi: ColRef<'_, f64>,
    state: &JointState,
) -> Result<Evaluation, String> {
    let (n, p, m) = (dynamics.dof(), dynamics.num_parameters(), task.task_dim());
    let (theta, dtheta, ddtheta) = (
        state.theta.as_ref(),
        state.dtheta.as_ref(),
        state.ddtheta.as_ref(),
    );
    let mut e = Evaluation {
        M: Mat::zeros(n, n),
        N: Col::zeros(n),
        Y: Mat::zeros(n, p),
        Y_M: Mat::zeros(n, p),
        Y_N: Mat::zeros(n, p),
        tau: Col::zeros(n),
        x: Col::zeros(m),
        J: Mat::zeros(m, n),
        Jdot: Mat::zeros(m, n),
    };
    let mut ws = dynamics.workspace();
    let dynamics_error = |e: ModelError| format!("dynamics: {e}");
    (|| {
        dynamics.inertia(&mut ws, theta, phi, e.M.as_mut())?;
        dynamics.nonlinear(&mut ws, theta, dtheta, phi, e.N.as_mut())?;
        dynamics.full_regressor(&mut ws, state, e.Y.as_mut())?;
        dynamics.inertia_regressor(&mut ws, theta, ddtheta, e.Y_M.as_mut())?;
        dynamics.nonlinear_regressor(&mut ws, theta, dtheta, e.Y_N.as_mut())?;
        dynamics.torque(&mut ws, state, phi, e.tau.as_mut())
    })()
    .map_err(dynamics_error)?;
    let mut ws = task.workspace();
    (|| {
        task.position(&mut ws, theta, e.x.as_mut())?;
        task.jacobian(&mut ws, theta, e.J.as_mut())?;
        task.jacobian_rate(&mut ws, theta, dtheta, e.Jdot.as_mut())
    })()
    .map_err(|e| format!("kinematics: {e}"))?;
    Ok(e)
}
