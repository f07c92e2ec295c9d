//! The errors of the MuJoCo plant.

use thiserror::Error;

/// Why a MuJoCo model could not be built or a MuJoCo plant could not move.
#[derive(Debug, Clone, PartialEq, Error)]
#[non_exhaustive]
pub enum MujocoError {
    /// The MuJoCo library that was loaded is not the version the bindings
    /// were generated for.
    #[error(
        "libmujoco is version {found}, the bindings (mujoco-rs 7.0.0) need {expected}; install mujoco=={expected} from PyPI"
    )]
    LibraryVersion {
        /// The version string of the loaded library.
        found: String,
        /// The version the bindings need.
        expected: &'static str,
    },
    /// MuJoCo could not parse the robot description.
    #[error("MuJoCo could not parse the robot description: {message}")]
    Parse {
        /// MuJoCo's message.
        message: String,
    },
    /// MuJoCo parsed the description but could not compile it into a model.
    #[error("MuJoCo could not compile the model: {message}")]
    Compile {
        /// MuJoCo's message.
        message: String,
    },
    /// A joint of the controller's model has no joint of that name in MuJoCo.
    #[error(
        "joint {index} `{name}` of the controller's model has no joint of that name in the MuJoCo model"
    )]
    JointNotFound {
        /// Index in the controller's model, from 0.
        index: usize,
        /// Its name.
        name: String,
    },
    /// A joint is of another kind in MuJoCo than in the controller's model.
    #[error("joint `{name}` is {found} in MuJoCo but {expected} in the controller's model")]
    JointKind {
        /// The joint's name.
        name: String,
        /// Its kind in the controller's model.
        expected: &'static str,
        /// Its kind in MuJoCo.
        found: &'static str,
    },
    /// MuJoCo's model has another number of degrees of freedom than the
    /// controller's model.
    #[error("the MuJoCo model has {mujoco} degrees of freedom, the controller's model {model}")]
    DegreesOfFreedom {
        /// MuJoCo's `nv`.
        mujoco: usize,
        /// The controller model's `n`.
        model: usize,
    },
    /// An array argument has the wrong length.
    #[error("{what} has {got} entries, expected {expected}")]
    Dimension {
        /// The argument.
        what: &'static str,
        /// Its required length.
        expected: usize,
        /// Its length.
        got: usize,
    },
    /// A setting or an input breaks its rule.
    #[error("{what}[{index}] = {value} is invalid: {rule}")]
    Invalid {
        /// The setting or input.
        what: &'static str,
        /// Index of the offending entry (0 for a scalar).
        index: usize,
        /// Its value.
        value: f64,
        /// The rule it breaks.
        rule: &'static str,
    },
    /// A string passed to MuJoCo contains a NUL character.
    #[error("{what} contains a NUL character at byte {position}")]
    NulCharacter {
        /// The string.
        what: &'static str,
        /// Byte offset of the first NUL.
        position: usize,
    },
    /// MuJoCo's state became non-finite (MuJoCo resets a diverged state; the
    /// plant reports it instead).
    #[error("MuJoCo's state is not finite at t = {t} s (qpos/qvel entry {index})")]
    Diverged {
        /// Simulation time (s).
        t: f64,
        /// The first non-finite entry.
        index: usize,
    },
    /// MuJoCo raised a warning during a step (for example a bad `qacc` it
    /// reset): the step is not trusted.
    #[error("MuJoCo warned during the step to t = {t} s: {warning}")]
    Warning {
        /// Simulation time (s).
        t: f64,
        /// Which warning.
        warning: String,
    },
    /// Offscreen rendering or writing its images failed (feature `render`):
    /// no OpenGL context (no EGL, no device), a full scene, a file that
    /// cannot be written.
    #[cfg(feature = "render")]
    #[error("rendering: {message}")]
    Render {
        /// What failed, with its causes.
        message: String,
    },
}
