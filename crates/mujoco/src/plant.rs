//! The MuJoCo plant: a [`MujocoRobot`] stepped by MuJoCo's own integrator
//! under a torque held over each control period, measured at its ends.

use crate::robot::JointAddress;
use crate::settings::{check_each, check_len};
use crate::{MujocoError, MujocoRobot, PlantSettings};
use faer::{Col, ColRef, Mat};
use mujoco_rs::mujoco_c::mjtWarning;
use mujoco_rs::prelude::{MjData, MjModel};
use selfmotion_sim::{LoopError, MeasurementNoise, NoiseSource, Plant, PlantState};

/// Number of MuJoCo warning kinds (`mjNWARNING`).
const WARNINGS: usize = mjtWarning::mjNWARNING as usize;

/// MuJoCo's dynamics at one state, in the controller model's joint order:
/// what [`MujocoPlant::forward`] returns.
#[derive(Debug, Clone, PartialEq)]
pub struct Forward {
    /// The joint-space inertia `M(θ)` (n×n, kg·m²), armature included
    /// (`mj_fullM`).
    pub inertia: Mat<f64>,
    /// The bias forces `C(θ, θ̇)θ̇ + g(θ)` (n, N·m; `qfrc_bias`).
    pub bias: Col<f64>,
    /// The joint acceleration `θ̈` MuJoCo's forward dynamics gives (n,
    /// rad/s²; `qacc`), constraints included.
    pub acceleration: Col<f64>,
    /// The actuators' joint torque (n, N·m; `qfrc_actuator`): the command
    /// after any force range.
    pub actuator: Col<f64>,
    /// The passive joint torque (n, N·m; `qfrc_passive`): damping.
    pub passive: Col<f64>,
    /// The constraint joint torque (n, N·m; `qfrc_constraint`): friction
    /// loss and joint limits.
    pub constraint: Col<f64>,
    /// Active joint-limit constraints (`nl`).
    pub active_limits: usize,
    /// Active friction-loss constraints (`nf`).
    pub active_friction: usize,
}

/// A robot simulated by MuJoCo as the plant of a sampled-data loop: the
/// torque of each control period is held on its motors (zero-order hold)
/// while MuJoCo takes `period / timestep` steps of its own integrator
/// ([`PlantSettings`]); the joint state is read at the end of the period.
///
/// It reports what it applied over the last period, averaged over its
/// MuJoCo steps: the motor torque (the command, or the command clamped to
/// [`crate::Mismatch::torque_limits`]), the passive torque (damping) and the
/// constraint torque (friction loss, joint limits). Nothing else acts on
/// the robot: no contacts (the URDF's collision geometry aside), no torque
/// limit, friction or armature that the settings do not name.
///
/// A MuJoCo warning during a step (MuJoCo then resets the state by itself)
/// or a non-finite state is an error; the plant's state is then undefined
/// and the run should stop.
pub struct MujocoPlant {
    data: MjData<Box<MjModel>>,
    joints: Vec<JointAddress>,
    settings: PlantSettings,
    t: f64,
    theta: Vec<f64>,
    dtheta: Vec<f64>,
    applied: Col<f64>,
    passive: Col<f64>,
    constraint: Col<f64>,
    steps: u64,
    full_m: Vec<f64>,
    noise: Option<NoiseSource>,
}

impl std::fmt::Debug for MujocoPlant {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("MujocoPlant")
            .field("t", &self.t)
            .field("theta", &self.theta)
            .field("dtheta", &self.dtheta)
            .field("settings", &self.settings)
            .finish_non_exhaustive()
    }
}

impl MujocoPlant {
    /// The plant of `robot` at time `t0` (s) in the state `θ0`, `θ̇0` (n
    /// each; rad or m, rad/s or m/s) with zero torque. All memory is
    /// allocated here.
    ///
    /// # Errors
    /// Wrong lengths, non-finite values.
    pub fn new(
        robot: MujocoRobot,
        t0: f64,
        theta0: &[f64],
        dtheta0: &[f64],
    ) -> Result<Self, MujocoError> {
        check_each("t0", &[t0], |_| true, "must be finite")?;
        let MujocoRobot {
            model,
            joints,
            settings,
        } = robot;
        let n = joints.len();
        let mut plant = Self {
            data: MjData::new(Box::new(model)),
            joints,
            settings,
            t: t0,
            theta: vec![0.0; n],
            dtheta: vec![0.0; n],
            applied: Col::zeros(n),
            passive: Col::zeros(n),
            constraint: Col::zeros(n),
            steps: 0,
            full_m: vec![0.0; n * n],
            noise: None,
        };
        plant.set_state(theta0, dtheta0)?;
        Ok(plant)
    }

    /// The settings MuJoCo runs with.
    pub fn settings(&self) -> &PlantSettings {
        &self.settings
    }

    /// The true joint positions `θ` (n; rad or m) at [`MujocoPlant::time`].
    pub fn theta(&self) -> &[f64] {
        &self.theta
    }

    /// The true joint rates `θ̇` (n; rad/s or m/s) at [`MujocoPlant::time`].
    pub fn dtheta(&self) -> &[f64] {
        &self.dtheta
    }

    /// The same plant with Gaussian measurement noise: [`Plant::measure`]
    /// returns `θ + n_θ`, `θ̇ + n_θ̇`, drawn anew at each call by
    /// selfmotion-sim's [`NoiseSource`] (joint by joint, angle then rate;
    /// the generator of selfmotion's model plant, so that both plants draw
    /// the same numbers for the same settings). The true state
    /// ([`Plant::true_state`]) has no noise.
    ///
    /// # Errors
    /// [`MujocoError::Invalid`] (`"theta noise"`, `"dtheta noise"`, or the
    /// same with `" (count)"`) for a deviation that is not finite and ≥ 0 or
    /// a list of neither one nor n deviations.
    pub fn with_measurement_noise(mut self, noise: MeasurementNoise) -> Result<Self, MujocoError> {
        let source = NoiseSource::new(noise, self.dof()).map_err(|e| match e {
            LoopError::InvalidSetting {
                what,
                index,
                value,
                rule,
            } => MujocoError::Invalid {
                what,
                index,
                value,
                rule,
            },
            other => MujocoError::Compile {
                message: other.to_string(),
            },
        })?;
        self.noise = Some(source);
        Ok(self)
    }

    /// The measurement noise, if any.
    pub fn measurement_noise(&self) -> Option<&MeasurementNoise> {
        self.noise.as_ref().map(NoiseSource::noise)
    }

    /// The passive joint torque (n, N·m: damping) over the last period,
    /// averaged over its MuJoCo steps (`qfrc_passive`).
    pub fn passive_torque(&self) -> &Col<f64> {
        &self.passive
    }

    /// The constraint joint torque (n, N·m: friction loss, joint limits)
    /// over the last period, averaged over its MuJoCo steps
    /// (`qfrc_constraint`).
    pub fn constraint_torque(&self) -> &Col<f64> {
        &self.constraint
    }

    /// Where each joint of the controller's model lives in MuJoCo's arrays.
    #[cfg(feature = "render")]
    pub(crate) fn joints(&self) -> &[JointAddress] {
        &self.joints
    }

    /// MuJoCo steps taken so far.
    pub fn steps(&self) -> u64 {
        self.steps
    }

    /// MuJoCo's data (read-only), for what this crate does not wrap (for
    /// example rendering).
    pub fn data(&self) -> &MjData<Box<MjModel>> {
        &self.data
    }

    /// Moves the plant to the state `θ`, `θ̇` (n each) at its current time,
    /// with the motor command kept (MuJoCo's solver warm start too).
    ///
    /// # Errors
    /// Wrong lengths, non-finite values.
    pub fn set_state(&mut self, theta: &[f64], dtheta: &[f64]) -> Result<(), MujocoError> {
        let n = self.dof();
        for (what, values) in [("theta", theta), ("dtheta", dtheta)] {
            check_len(what, values, n)?;
            check_each(what, values, |_| true, "must be finite")?;
        }
        let qpos = self.data.qpos_mut();
        for (joint, &value) in self.joints.iter().zip(theta) {
            qpos[joint.qpos] = value;
        }
        let qvel = self.data.qvel_mut();
        for (joint, &value) in self.joints.iter().zip(dtheta) {
            qvel[joint.dof] = value;
        }
        self.theta.copy_from_slice(theta);
        self.dtheta.copy_from_slice(dtheta);
        self.data.set_time(self.t);
        Ok(())
    }

    /// Holds `torque` (n, N·m) on the motors for `period` seconds and moves
    /// the plant to `time() + period` ([`Plant::apply`]).
    fn hold(&mut self, torque: ColRef<'_, f64>, period: f64) -> Result<(), MujocoError> {
        let n = self.dof();
        if torque.nrows() != n {
            return Err(MujocoError::Dimension {
                what: "torque",
                expected: n,
                got: torque.nrows(),
            });
        }
        if let Some(index) = (0..n).find(|&i| !torque[i].is_finite()) {
            return Err(MujocoError::Invalid {
                what: "torque",
                index,
                value: torque[index],
                rule: "must be finite",
            });
        }
        let h = self.settings.timestep;
        check_each("period", &[period], |p| p > 0.0, "must be finite and > 0")?;
        let steps = (period / h).round();
        if !(steps >= 1.0 && (steps * h - period).abs() <= 1e-9 * period) {
            return Err(MujocoError::Invalid {
                what: "period",
                index: 0,
                value: period,
                rule: "must be a whole number of MuJoCo timesteps",
            });
        }
        let ctrl = self.data.ctrl_mut();
        for (i, joint) in self.joints.iter().enumerate() {
            ctrl[joint.actuator] = torque[i];
        }
        self.applied.fill(0.0);
        self.passive.fill(0.0);
        self.constraint.fill(0.0);
        let mut warnings = [0i32; WARNINGS];
        for (count, w) in warnings.iter_mut().zip(self.data.warning()) {
            *count = w.number;
        }
        let steps = steps as u64;
        for step in 0..steps {
            self.data.step();
            self.steps += 1;
            if let Some(kind) =
                (0..WARNINGS).find(|&k| self.data.warning()[k].number != warnings[k])
            {
                // MuJoCo has reset its state (and time) by now.
                return Err(MujocoError::Warning {
                    t: self.t + (step + 1) as f64 * h,
                    warning: warning_name(kind).to_string(),
                });
            }
            let (force, passive, constraint) = (
                self.data.actuator_force(),
                self.data.qfrc_passive(),
                self.data.qfrc_constraint(),
            );
            for (i, joint) in self.joints.iter().enumerate() {
                self.applied[i] += force[joint.actuator];
                self.passive[i] += passive[joint.dof];
                self.constraint[i] += constraint[joint.dof];
            }
        }
        let scale = 1.0 / steps as f64;
        for i in 0..n {
            self.applied[i] *= scale;
            self.passive[i] *= scale;
            self.constraint[i] *= scale;
        }
        self.t += period;
        self.data.set_time(self.t);
        let (qpos, qvel) = (self.data.qpos(), self.data.qvel());
        for (i, joint) in self.joints.iter().enumerate() {
            self.theta[i] = qpos[joint.qpos];
            self.dtheta[i] = qvel[joint.dof];
        }
        if let Some(index) = self
            .theta
            .iter()
            .chain(&self.dtheta)
            .position(|v| !v.is_finite())
        {
            return Err(MujocoError::Diverged { t: self.t, index });
        }
        Ok(())
    }

    /// MuJoCo's forward dynamics (`mj_forward`) at `θ`, `θ̇` with motor
    /// command `torque` (n each): the plant is moved to that state (its time
    /// unchanged) and its inertia, forces and acceleration returned.
    /// Allocates its result; meant for checks, not for the control loop.
    ///
    /// # Errors
    /// As [`MujocoPlant::set_state`]; a torque of the wrong length or not finite.
    pub fn forward(
        &mut self,
        theta: &[f64],
        dtheta: &[f64],
        torque: &[f64],
    ) -> Result<Forward, MujocoError> {
        let n = self.dof();
        check_len("torque", torque, n)?;
        check_each("torque", torque, |_| true, "must be finite")?;
        self.set_state(theta, dtheta)?;
        let ctrl = self.data.ctrl_mut();
        for (joint, &value) in self.joints.iter().zip(torque) {
            ctrl[joint.actuator] = value;
        }
        self.data.forward();
        self.data
            .full_m(&mut self.full_m)
            .map_err(|e| MujocoError::Compile {
                message: format!("mj_fullM: {e:?}"),
            })?;
        let j = &self.joints;
        let d = &self.data;
        let pick = |values: &[f64]| Col::from_fn(n, |i| values[j[i].dof]);
        Ok(Forward {
            inertia: Mat::from_fn(n, n, |r, c| self.full_m[j[r].dof * n + j[c].dof]),
            bias: pick(d.qfrc_bias()),
            acceleration: pick(d.qacc()),
            actuator: pick(d.qfrc_actuator()),
            passive: pick(d.qfrc_passive()),
            constraint: pick(d.qfrc_constraint()),
            active_limits: d.ffi().nl as usize,
            active_friction: d.ffi().nf as usize,
        })
    }
}

/// MuJoCo's name of warning kind `k` (`mjtWarning`).
fn warning_name(k: usize) -> &'static str {
    const NAMES: [&str; WARNINGS] = [
        "mjWARN_INERTIA: inertia is not positive definite",
        "mjWARN_CONTACTFULL: too many contacts",
        "mjWARN_CNSTRFULL: too many constraints",
        "mjWARN_BADQPOS: bad qpos, MuJoCo reset the state",
        "mjWARN_BADQVEL: bad qvel, MuJoCo reset the state",
        "mjWARN_BADQACC: bad qacc, MuJoCo reset the state",
        "mjWARN_BADCTRL: bad ctrl",
    ];
    NAMES.get(k).copied().unwrap_or("unknown warning")
}

impl Plant for MujocoPlant {
    type Error = MujocoError;

    fn dof(&self) -> usize {
        self.joints.len()
    }

    fn time(&self) -> f64 {
        self.t
    }

    /// The joint state at [`Plant::time`] from MuJoCo's `qpos`, `qvel`, plus
    /// the measurement noise if any.
    fn measure(&mut self, theta: &mut [f64], dtheta: &mut [f64]) -> Result<(), MujocoError> {
        let n = self.dof();
        check_len("theta", theta, n)?;
        check_len("dtheta", dtheta, n)?;
        theta.copy_from_slice(&self.theta);
        dtheta.copy_from_slice(&self.dtheta);
        if let Some(source) = &mut self.noise {
            source.corrupt(theta, dtheta);
        }
        Ok(())
    }

    fn true_state(&self) -> PlantState<'_> {
        PlantState {
            t: self.t,
            theta: &self.theta,
            dtheta: &self.dtheta,
        }
    }

    /// Holds `torque` (n, N·m) on the motors for `period` seconds, a whole
    /// number of MuJoCo timesteps (`period / timestep` calls of `mj_step`),
    /// and moves the plant to `time() + period`.
    ///
    /// # Errors
    /// A torque of the wrong length or not finite; a period that is not
    /// finite, > 0 and within 1e-9 relative of a whole number of timesteps;
    /// [`MujocoError::Warning`] and [`MujocoError::Diverged`] from a step.
    fn apply(&mut self, torque: ColRef<'_, f64>, period: f64) -> Result<(), MujocoError> {
        self.hold(torque, period)
    }

    /// The motor torque (n, N·m) applied over the last [`Plant::apply`],
    /// averaged over its MuJoCo steps (MuJoCo's `actuator_force`: the command,
    /// clamped to the torque limits if any); zero before the first.
    fn applied_torque(&self) -> ColRef<'_, f64> {
        self.applied.as_ref()
    }
}
