//! # selfmotion
//!
//! Facade over the layers of the `selfmotion` workspace; depend on one layer
//! alone (`selfmotion-model`, `selfmotion-kinematics`, ...) if that is all you need.

pub use selfmotion_control as control;
pub use selfmotion_estimation as estimation;
pub use selfmotion_kinematics as kinematics;
pub use selfmotion_linalg as linalg;
pub use selfmotion_model as model;
pub use selfmotion_sim as sim;
