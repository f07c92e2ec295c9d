//! What the MuJoCo plant simulates beyond the controller's model, and how
//! MuJoCo integrates it: every effect is a field here, set explicitly.

use crate::MujocoError;
use mujoco_rs::mujoco_c::mjtIntegrator;
use selfmotion_model::chain::SerialChain;

/// MuJoCo's integrator (`mjOption.integrator`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Integrator {
    /// Semi-implicit Euler with implicit joint damping (`mjINT_EULER`,
    /// MuJoCo's default): first order.
    Euler,
    /// Classic fourth-order Runge–Kutta (`mjINT_RK4`).
    Rk4,
    /// Implicit in the velocity-dependent forces (`mjINT_IMPLICIT`).
    Implicit,
    /// Implicit in the velocity-dependent forces, without their Coriolis part
    /// (`mjINT_IMPLICITFAST`).
    ImplicitFast,
}

impl Integrator {
    /// MuJoCo's name of the integrator, as MJCF writes it.
    pub fn name(self) -> &'static str {
        match self {
            Self::Euler => "Euler",
            Self::Rk4 => "RK4",
            Self::Implicit => "implicit",
            Self::ImplicitFast => "implicitfast",
        }
    }

    pub(crate) fn ffi(self) -> mjtIntegrator {
        match self {
            Self::Euler => mjtIntegrator::mjINT_EULER,
            Self::Rk4 => mjtIntegrator::mjINT_RK4,
            Self::Implicit => mjtIntegrator::mjINT_IMPLICIT,
            Self::ImplicitFast => mjtIntegrator::mjINT_IMPLICITFAST,
        }
    }
}

/// The effects a real arm has and the controller's model leaves out, one
/// value per joint (in the controller model's joint order), each applied
/// exactly as given: nothing here is inferred from the URDF.
///
/// [`Mismatch::exact`] is MuJoCo with the controller model's own dynamics.
#[derive(Debug, Clone, PartialEq)]
pub struct Mismatch {
    /// Rotor inertia reflected to each joint (kg·m² for a revolute joint,
    /// kg for a prismatic one), ≥ 0: MuJoCo's joint `armature`, added to the
    /// diagonal of `M(θ)`. Exact: 0.
    pub armature: Vec<f64>,
    /// Coulomb (dry) friction level of each joint (N·m or N), ≥ 0: MuJoCo's
    /// joint `frictionloss`, a soft constraint whose force is bounded by it.
    /// Exact: 0.
    pub frictionloss: Vec<f64>,
    /// Viscous damping of each joint (N·m·s/rad or N·s/m), ≥ 0: MuJoCo's
    /// joint `damping`, force `−b θ̇ᵢ`. Exact: the model's own viscous
    /// friction (the URDF's `damping`).
    pub damping: Vec<f64>,
    /// Drive torque limits (N·m or N, each > 0): MuJoCo's actuator
    /// `forcerange = [−l, l]`, so the applied torque is the command clamped
    /// to `±l`. `None`: no limit at all, whatever the URDF's `effort` says
    /// (MuJoCo would turn `effort` into a force range; the plant removes it).
    pub torque_limits: Option<Vec<f64>>,
    /// Whether the joints' position limits (the URDF's `lower`, `upper`) act
    /// as MuJoCo's soft limit constraints. Exact: `false`.
    pub joint_limits: bool,
}

impl Mismatch {
    /// MuJoCo with exactly the controller model's dynamics on `chain`: no
    /// armature, no Coulomb friction, the model's viscous friction as
    /// damping, no torque limits, no joint-limit constraints.
    pub fn exact(chain: &SerialChain) -> Self {
        let n = chain.dof();
        Self {
            armature: vec![0.0; n],
            frictionloss: vec![0.0; n],
            damping: chain.joints().iter().map(|j| j.damping).collect(),
            torque_limits: None,
            joint_limits: false,
        }
    }

    /// Checks every field for `n` joints.
    ///
    /// # Errors
    /// [`MujocoError::Dimension`] for a list of another length than `n`,
    /// [`MujocoError::Invalid`] for a value that is not finite and ≥ 0 (a
    /// torque limit: > 0).
    pub fn check(&self, n: usize) -> Result<(), MujocoError> {
        let lists = [
            ("armature", &self.armature),
            ("frictionloss", &self.frictionloss),
            ("damping", &self.damping),
        ];
        for (what, values) in lists {
            check_len(what, values, n)?;
            check_each(what, values, |v| v >= 0.0, "must be finite and >= 0")?;
        }
        if let Some(limits) = &self.torque_limits {
            check_len("torque limits", limits, n)?;
            check_each(
                "torque limits",
                limits,
                |v| v > 0.0,
                "must be finite and > 0",
            )?;
        }
        Ok(())
    }
}

/// How MuJoCo simulates the plant: its timestep and integrator, and the
/// [`Mismatch`] from the controller's model.
#[derive(Debug, Clone, PartialEq)]
pub struct PlantSettings {
    /// MuJoCo's timestep `mjOption.timestep` (s), > 0; a control period
    /// must be a whole number of them. Usual value 1e-3 s.
    pub timestep: f64,
    /// MuJoCo's integrator.
    pub integrator: Integrator,
    /// What MuJoCo simulates beyond the controller's model.
    pub mismatch: Mismatch,
}

impl PlantSettings {
    /// MuJoCo with the model's exact dynamics on `chain` ([`Mismatch::exact`]),
    /// semi-implicit Euler at a 1 ms timestep.
    pub fn exact(chain: &SerialChain) -> Self {
        Self {
            timestep: 1e-3,
            integrator: Integrator::Euler,
            mismatch: Mismatch::exact(chain),
        }
    }

    /// Checks the settings for `n` joints.
    ///
    /// # Errors
    /// A timestep that is not finite and > 0; [`Mismatch::check`]'s errors.
    pub fn check(&self, n: usize) -> Result<(), MujocoError> {
        check_each(
            "timestep",
            &[self.timestep],
            |v| v > 0.0,
            "must be finite and > 0",
        )?;
        self.mismatch.check(n)
    }
}

pub(crate) fn check_len(what: &'static str, values: &[f64], n: usize) -> Result<(), MujocoError> {
    if values.len() == n {
        Ok(())
    } else {
        Err(MujocoError::Dimension {
            what,
            expected: n,
            got: values.len(),
        })
    }
}

/// `Ok` when every value is finite and passes `rule_holds`.
pub(crate) fn check_each(
    what: &'static str,
    values: &[f64],
    rule_holds: impl Fn(f64) -> bool,
    rule: &'static str,
) -> Result<(), MujocoError> {
    match values
        .iter()
        .position(|&v| !(v.is_finite() && rule_holds(v)))
    {
        None => Ok(()),
        Some(index) => Err(MujocoError::Invalid {
            what,
            index,
            value: values[index],
            rule,
        }),
    }
}
