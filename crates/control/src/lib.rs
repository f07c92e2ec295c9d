//! placeholder

mod controller;
mod error;
mod gains;
mod joint_limits;
mod linalg;
mod manipulability;
pub mod null_space;
mod sub_task;
pub mod task_space;
mod user_defined;

pub use controller::{Controller, Diagnostics, EstimatorChoice, Reference};
pub use error::ControlError;
pub use gains::Gains;
pub use joint_limits::{JointLimits, JointLimitsWorkspace};
pub use manipulability::{Manipulability, ManipulabilityWorkspace};
pub use sub_task::{SubTask, SubTaskEval, SubTaskSignals, check_sub_task_gains};
pub use user_defined::{Objective, UserSubTask};
