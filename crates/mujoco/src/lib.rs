//! MuJoCo as an independent plant for the adaptive controller of
//! Tatlicioglu et al. (2009): the same robot, simulated by another engine
//! with the effects the controller's model leaves out.
//!
//! The controller of selfmotion models `M(θ)θ̈ + N(θ, θ̇) = τ` (eq. 1) with
//! parameters `φ`. Its closed loops in selfmotion-sim integrate that same
//! model as the plant. Here the plant is MuJoCo 3.17.0 (through
//! `mujoco-rs = "=7.0.0"`): [`MujocoRobot::from_urdf`] compiles the URDF the
//! controller's model reads, in-process, adds one torque (motor) actuator per
//! joint and applies a [`Mismatch`]: rotor inertia (`armature`), Coulomb
//! friction (`frictionloss`), viscous damping other than the model's, drive
//! torque limits, joint-limit constraints. [`MujocoPlant`] steps it with
//! MuJoCo's own integrator under a torque held over each control period and
//! reports what it applied.
//!
//! With [`Mismatch::exact`] MuJoCo's `M` and `N` are selfmotion's to about
//! 1e-15 relative on the Panda (`tests/dynamics.rs`).
//!
//! # Building
//! This crate is its own Cargo workspace, excluded from the root one, so
//! that the root's `cargo test --workspace` needs no MuJoCo. It links the
//! libmujoco of the PyPI wheel `mujoco==3.17.0`, installed into
//! `target/mujoco` (`.ci/run` and `cargo xtask validate` do it):
//!
//! ```sh
//! python3 -m pip install --no-deps --target target/mujoco mujoco==3.17.0
//! ln -sf libmujoco.so.3.17.0 target/mujoco/mujoco/libmujoco.so
//! cd crates/mujoco && cargo test
//! ```
//!
//! `crates/mujoco/.cargo/config.toml` points mujoco-rs's build script there
//! (`MUJOCO_DYNAMIC_LINK_DIR`) and shares the root's `target/`; this crate's
//! build script adds an rpath, so its binaries find the library.
//!
//! # Pictures
//! With the feature `render`, the module `render` draws a run offscreen (EGL, no
//! window): the robot at each recorded θ, the desired path and the tool's
//! trace, written as PNGs and an animated GIF; the `render` program
//! (`cargo run --release --features render --bin render`) makes those of
//! `docs/validation/render/`.
//!
//! # Example
//! MuJoCo's inertia of the Panda is selfmotion's, plus the armature on the
//! diagonal:
//! ```
//! use selfmotion_model::chain::SerialChain;
//! use selfmotion_mujoco::{MujocoPlant, MujocoRobot, PlantSettings};
//!
//! let urdf = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/panda.urdf"))?;
//! let chain = SerialChain::from_urdf_str(&urdf, "panda_tool")?;
//! let mut settings = PlantSettings::exact(&chain);
//! let exact = MujocoRobot::from_urdf(&urdf, &chain, settings.clone())?;
//! settings.mismatch.armature = vec![0.1; 7];
//! let with_rotors = MujocoRobot::from_urdf(&urdf, &chain, settings)?;
//!
//! let theta = [0.3, -0.5, -0.4, -2.2, 0.4, 1.3, 2.3];
//! let m0 = MujocoPlant::new(exact, 0.0, &theta, &[0.0; 7])?.forward(&theta, &[0.0; 7], &[0.0; 7])?.inertia;
//! let m1 = MujocoPlant::new(with_rotors, 0.0, &theta, &[0.0; 7])?.forward(&theta, &[0.0; 7], &[0.0; 7])?.inertia;
//! for i in 0..7 {
//!     assert!((m1[(i, i)] - m0[(i, i)] - 0.1).abs() < 1e-14);
//! }
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod error;
mod plant;
#[cfg(feature = "render")]
pub mod render;
mod robot;
mod scenario;
mod settings;

pub use error::MujocoError;
pub use plant::{Forward, MujocoPlant};
pub use robot::{MUJOCO_VERSION, MujocoRobot, check_library_version};
pub use scenario::{integrator, scenario_plant};
pub use settings::{Integrator, Mismatch, PlantSettings};
