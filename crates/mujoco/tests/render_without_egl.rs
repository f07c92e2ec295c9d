//! Without an EGL driver the renderer is an error that says what to
//! install, not a panic (feature `render`). The test hides every EGL vendor
//! from libglvnd (`__EGL_VENDOR_LIBRARY_FILENAMES`) before anything loads
//! EGL, which is why it is the only test of its binary.

#![cfg(feature = "render")]

mod common;

use common::{panda_chain, panda_plant};
use selfmotion_mujoco::render::{ArmRenderer, Camera};
use selfmotion_mujoco::{MujocoError, PlantSettings};

#[test]
fn without_an_egl_device_opening_a_renderer_is_an_error_naming_egl() {
    // SAFETY: this binary's only test sets the variable before any thread
    // reads the environment or loads libEGL.
    unsafe {
        std::env::set_var(
            "__EGL_VENDOR_LIBRARY_FILENAMES",
            "/nonexistent/egl_vendor.json",
        )
    };
    let plant = panda_plant(PlantSettings::exact(&panda_chain()));
    let camera = Camera {
        lookat: [0.0, 0.0, 0.4],
        distance: 2.0,
        azimuth: 90.0,
        elevation: -15.0,
    };
    match ArmRenderer::new(&plant, 64, 48, camera) {
        Err(MujocoError::Render { message }) => {
            assert!(
                message.contains("EGL") && message.contains("libegl1"),
                "{message}"
            );
        }
        other => panic!("expected a rendering error, got {other:?}"),
    }
}
