//! Offscreen pictures of a run (feature `render`): the robot as MuJoCo
//! poses it at each recorded θ, with the desired path and the tool's trace
//! drawn into the scene, written as key-frame PNGs and an animated GIF.
//!
//! [`ArmRenderer`] renders through mujoco-rs's `MjRenderer`, which opens an
//! OpenGL context on the first EGL device that gives one (headless: no
//! window, no X server). On a machine without a GPU, Mesa's software
//! device does it: install `libegl1 libegl-mesa0 libgl1-mesa-dri` (Debian,
//! Ubuntu). The device is chosen through `EGL_EXT_device_enumeration`, so
//! no `EGL_PLATFORM` setting is needed (the tests pass with none, with
//! `surfaceless` and with `x11` and no display). Without EGL, or with no
//! device that opens a context,
//! [`ArmRenderer::new`] returns [`MujocoError::Render`] naming the
//! packages; it does not panic.
//!
//! A URDF without visual geometry (the shipped Panda's carries only
//! inertias) compiles to a MuJoCo model with no geoms, so the robot is drawn
//! here as a skeleton: one capsule from each body's frame origin to its
//! parent's (MuJoCo's `xpos` after `mj_kinematics`), a sphere at each
//! origin, a capsule from the last body to the tool point. These decorations
//! change nothing in the model.
//!
//! OpenGL contexts belong to the thread that made them: make, use and drop
//! an [`ArmRenderer`] on one thread.
//!
//! # Example
//! The Panda at θ with a 5 cm circle drawn around its tool point, as a PNG
//! (`no_run`: it needs EGL):
//! ```no_run
//! use selfmotion_model::chain::SerialChain;
//! use selfmotion_mujoco::render::{ArmRenderer, Camera, Overlay, write_png};
//! use selfmotion_mujoco::{MujocoPlant, MujocoRobot, PlantSettings};
//!
//! let urdf = std::fs::read_to_string("robots/panda.urdf")?;
//! let chain = SerialChain::from_urdf_str(&urdf, "panda_tool")?;
//! let robot = MujocoRobot::from_urdf(&urdf, &chain, PlantSettings::exact(&chain))?;
//! let theta = [0.3, -0.5, -0.4, -2.2, 0.4, 1.3, 2.3];
//! let plant = MujocoPlant::new(robot, 0.0, &theta, &[0.0; 7])?;
//! let camera = Camera { lookat: [0.2, 0.0, 0.4], distance: 1.5, azimuth: 115.0, elevation: -15.0 };
//! let mut renderer = ArmRenderer::new(&plant, 640, 480, camera)?;
//! let tool = [0.45, 0.0, 0.45]; // the tool point, from the task map
//! let circle: Vec<[f64; 3]> = (0..=64)
//!     .map(|k| f64::from(k) * std::f64::consts::TAU / 64.0)
//!     .map(|a| [tool[0] + 0.05 * a.cos(), tool[1], tool[2] + 0.05 * a.sin()])
//!     .collect();
//! let overlay = Overlay { path: &circle, trace: &[], desired: None, tool };
//! write_png(&renderer.frame(&theta, &overlay)?, std::path::Path::new("panda.png"))?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

mod image;
mod scene;

pub use image::{Frame, write_gif, write_png};

use crate::robot::JointAddress;
use crate::settings::{check_each, check_len};
use crate::{MujocoError, MujocoPlant};
use mujoco_rs::prelude::{MjData, MjModel, MjvCamera};
use mujoco_rs::renderer::MjRenderer;

/// Room for the decorations of one frame: the skeleton, the desired path
/// and the trace, each polyline thinned to fit ([`scene::POLYLINE_SEGMENTS`]).
const USER_GEOMS: usize = 500;

/// Where the camera looks from: MuJoCo's free camera (`mjvCamera`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// The point looked at (m, world frame).
    pub lookat: [f64; 3],
    /// Distance from `lookat` (m, > 0).
    pub distance: f64,
    /// Azimuth (degrees; 90 looks along +y).
    pub azimuth: f64,
    /// Elevation (degrees; negative looks down).
    pub elevation: f64,
}

/// What one frame shows besides the robot: the whole desired path, the
/// tool's trace so far (both polylines of tool positions, m, world frame)
/// and the current desired and actual tool positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Overlay<'a> {
    /// The desired path (drawn thin, green), possibly empty.
    pub path: &'a [[f64; 3]],
    /// The tool's trace so far (drawn red), possibly empty.
    pub trace: &'a [[f64; 3]],
    /// The desired tool position now (a green sphere), if any.
    pub desired: Option<[f64; 3]>,
    /// The tool position now (the end of the skeleton, a red sphere).
    pub tool: [f64; 3],
}

/// An offscreen renderer of one MuJoCo robot at a fixed camera.
pub struct ArmRenderer {
    renderer: MjRenderer,
    data: MjData<Box<MjModel>>,
    joints: Vec<JointAddress>,
    width: usize,
    height: usize,
}

impl std::fmt::Debug for ArmRenderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("ArmRenderer")
            .field("width", &self.width)
            .field("height", &self.height)
            .finish_non_exhaustive()
    }
}

impl ArmRenderer {
    /// A renderer of the robot of `plant` (its MuJoCo model is copied; the
    /// plant is not moved) of `width` × `height` pixels, looking from
    /// `camera`.
    ///
    /// # Errors
    /// [`MujocoError::Invalid`] for a size of zero or above the model's
    /// offscreen buffer (MuJoCo's `visual/global offwidth, offheight`, 640 ×
    /// 480 unless the URDF says otherwise), or a camera that is not finite
    /// with a distance > 0; [`MujocoError::Render`] when no OpenGL context
    /// could be opened (no EGL, no device).
    pub fn new(
        plant: &MujocoPlant,
        width: usize,
        height: usize,
        camera: Camera,
    ) -> Result<Self, MujocoError> {
        let model: &MjModel = plant.data().model();
        let global = &model.vis().global;
        for (what, value, limit) in [
            ("width", width, global.offwidth),
            ("height", height, global.offheight),
        ] {
            if value == 0 || value > usize::try_from(limit).unwrap_or(0) {
                return Err(MujocoError::Invalid {
                    what,
                    index: 0,
                    value: value as f64,
                    rule: "must be > 0 and at most the model's offscreen buffer (offwidth × offheight)",
                });
            }
        }
        let numbers = [
            camera.lookat[0],
            camera.lookat[1],
            camera.lookat[2],
            camera.azimuth,
            camera.elevation,
        ];
        check_each("camera", &numbers, |_| true, "must be finite")?;
        check_each(
            "camera distance",
            &[camera.distance],
            |d| d > 0.0,
            "must be finite and > 0",
        )?;
        let model = model.clone();
        let mut view = MjvCamera::new_free(&model);
        view.lookat = camera.lookat;
        view.distance = camera.distance;
        view.azimuth = camera.azimuth;
        view.elevation = camera.elevation;
        let renderer = MjRenderer::builder()
            .width(width as u32)
            .height(height as u32)
            .num_visual_user_geom(USER_GEOMS as u32)
            .camera(view)
            .build(&model)
            .map_err(|e| render_error("opening the offscreen context", &e))?;
        Ok(Self {
            renderer,
            data: MjData::new(Box::new(model)),
            joints: plant.joints().to_vec(),
            width,
            height,
        })
    }

    /// Width × height of the frames (pixels).
    pub fn size(&self) -> (usize, usize) {
        (self.width, self.height)
    }

    /// The robot at joint positions `theta` (n; rad or m) with `overlay`
    /// drawn into the scene.
    ///
    /// # Errors
    /// [`MujocoError::Dimension`] for a θ of another length than the
    /// robot's n, [`MujocoError::Invalid`] for a non-finite θ or position;
    /// [`MujocoError::Render`] if drawing or reading the pixels fails.
    pub fn frame(&mut self, theta: &[f64], overlay: &Overlay<'_>) -> Result<Frame, MujocoError> {
        check_len("theta", theta, self.joints.len())?;
        check_each("theta", theta, |_| true, "must be finite")?;
        for (what, points) in [("path", overlay.path), ("trace", overlay.trace)] {
            check_each(what, points.as_flattened(), |_| true, "must be finite")?;
        }
        let now: Vec<f64> = overlay
            .desired
            .iter()
            .chain([&overlay.tool])
            .flatten()
            .copied()
            .collect();
        check_each("tool position", &now, |_| true, "must be finite")?;
        let qpos = self.data.qpos_mut();
        for (joint, &value) in self.joints.iter().zip(theta) {
            qpos[joint.qpos] = value;
        }
        self.data.kinematics();
        self.renderer
            .sync_data(&mut self.data)
            .map_err(|e| render_error("updating the scene", &e))?;
        let bodies = scene::skeleton(&self.data);
        scene::draw(self.renderer.user_scene_mut(), &bodies, overlay)?;
        self.renderer
            .render()
            .map_err(|e| render_error("drawing", &e))?;
        let rgb = self
            .renderer
            .rgb_flat()
            .ok_or_else(|| MujocoError::Render {
                message: "the renderer kept no RGB image".into(),
            })?;
        Frame::new(self.width, self.height, rgb.to_vec())
    }
}

/// [`MujocoError::Render`] for a failure of mujoco-rs's renderer while
/// `doing`, with every cause in the chain and, for an OpenGL failure, what
/// to install.
fn render_error(doing: &str, e: &mujoco_rs::prelude::RendererError) -> MujocoError {
    let mut message = format!("{doing}: {e}");
    let mut source = std::error::Error::source(e);
    while let Some(cause) = source {
        message.push_str(&format!(": {cause}"));
        source = cause.source();
    }
    if matches!(e, mujoco_rs::prelude::RendererError::GlutinError(_)) {
        message.push_str(
            " (no EGL device opened an OpenGL context; headless rendering needs EGL and Mesa: \
             apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri)",
        );
    }
    MujocoError::Render { message }
}
