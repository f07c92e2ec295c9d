//! placeholder

mod error;
mod joint_limits;
mod manipulability;
mod sub_task;
mod user_defined;

pub use error::ControlError;
pub use joint_limits::{JointLimits, JointLimitsWorkspace};
pub use manipulability::{Manipulability, ManipulabilityWorkspace};
pub use sub_task::{SubTask, SubTaskEval, SubTaskSignals, check_sub_task_gains};
pub use user_defined::{Objective, UserSubTask};
