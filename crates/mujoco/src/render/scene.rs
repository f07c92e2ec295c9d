//! The decorations of a frame, as user geoms of MuJoCo's scene
//! (`mjv_initGeom`, `mjv_connector`): the robot's skeleton, a floor, the
//! desired path, the trace and the current positions.

use super::Overlay;
use crate::MujocoError;
use mujoco_rs::prelude::{MjData, MjModel, MjtGeom, MjvScene};

/// At most this many capsules per polyline (path, trace): longer ones are
/// thinned to every k-th point, keeping the last.
pub(super) const POLYLINE_SEGMENTS: usize = 200;

/// Segments shorter than this (m) are not drawn (coinciding frames).
const SHORTEST: f64 = 1e-6;

const LINK: [f32; 4] = [0.88, 0.88, 0.90, 1.0];
const JOINT: [f32; 4] = [0.25, 0.25, 0.30, 1.0];
const FLOOR: [f32; 4] = [0.72, 0.74, 0.78, 1.0];
const PATH: [f32; 4] = [0.10, 0.75, 0.25, 0.9];
const TRACE: [f32; 4] = [0.90, 0.12, 0.10, 1.0];

/// The robot's bones: (parent's origin, body's origin) of every body but
/// the world, in MuJoCo's body order, after `mj_kinematics`.
pub(super) fn skeleton(data: &MjData<Box<MjModel>>) -> Vec<([f64; 3], [f64; 3])> {
    let (xpos, parents) = (data.xpos(), data.model().body_parentid());
    (1..xpos.len())
        .filter_map(|b| {
            let parent = usize::try_from(parents[b]).ok()?;
            Some((xpos[parent], xpos[b]))
        })
        .collect()
}

/// Replaces the geoms of `scene` by the skeleton `bones`, a floor at z = 0,
/// and `overlay`.
///
/// # Errors
/// [`MujocoError::Render`] if the scene has no room left (it is made for
/// [`super::USER_GEOMS`]).
pub(super) fn draw(
    scene: &mut MjvScene,
    bones: &[([f64; 3], [f64; 3])],
    overlay: &Overlay<'_>,
) -> Result<(), MujocoError> {
    scene.clear_geom();
    let mut add = Decorator { scene };
    // MuJoCo's headlight alone leaves a plane seen at a grazing angle dark.
    add.geom(MjtGeom::mjGEOM_PLANE, [1.5, 1.5, 0.05], [0.0; 3], FLOOR)?
        .emission = 0.6;
    for (from, to) in bones {
        add.capsule(*from, *to, 0.035, LINK)?;
        add.geom(MjtGeom::mjGEOM_SPHERE, [0.045; 3], *to, JOINT)?;
    }
    if let Some((_, last)) = bones.last() {
        add.capsule(*last, overlay.tool, 0.02, LINK)?;
    }
    add.polyline(overlay.path, 0.003, PATH)?;
    add.polyline(overlay.trace, 0.004, TRACE)?;
    if let Some(desired) = overlay.desired {
        add.geom(MjtGeom::mjGEOM_SPHERE, [0.012; 3], desired, PATH)?;
    }
    add.geom(MjtGeom::mjGEOM_SPHERE, [0.012; 3], overlay.tool, TRACE)?;
    Ok(())
}

/// Adds geoms to a scene.
struct Decorator<'a> {
    scene: &'a mut MjvScene,
}

impl Decorator<'_> {
    /// A geom of `kind` and `size` at `pos`, axes along the world's.
    fn geom(
        &mut self,
        kind: MjtGeom,
        size: [f64; 3],
        pos: [f64; 3],
        rgba: [f32; 4],
    ) -> Result<&mut mujoco_rs::prelude::MjvGeom, MujocoError> {
        let identity = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0];
        // SAFETY: mjv_initGeom gives the geom no material and no texture
        // (matid = texid = -1) and create_geom no object (objid = -1, not a
        // flex or a skin), the indices create_geom's contract allows.
        unsafe {
            self.scene
                .try_create_geom(kind, Some(size), Some(pos), Some(identity), Some(rgba))
        }
        .map_err(|e| MujocoError::Render {
            message: format!("adding a decoration to the scene: {e}"),
        })
    }

    /// A capsule of `radius` from `from` to `to`, unless they coincide.
    fn capsule(
        &mut self,
        from: [f64; 3],
        to: [f64; 3],
        radius: f64,
        rgba: [f32; 4],
    ) -> Result<(), MujocoError> {
        let length = (0..3)
            .map(|i| (to[i] - from[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        if length >= SHORTEST {
            self.geom(MjtGeom::mjGEOM_CAPSULE, [radius; 3], from, rgba)?
                .connect(radius, from, to);
        }
        Ok(())
    }

    /// Capsules along `points`, at most [`POLYLINE_SEGMENTS`] of them.
    fn polyline(
        &mut self,
        points: &[[f64; 3]],
        radius: f64,
        rgba: [f32; 4],
    ) -> Result<(), MujocoError> {
        let stride = points.len().div_ceil(POLYLINE_SEGMENTS).max(1);
        let mut kept: Vec<[f64; 3]> = points.iter().step_by(stride).copied().collect();
        if let Some(&last) = points.last()
            && kept.last() != Some(&last)
        {
            kept.push(last);
        }
        for pair in kept.windows(2) {
            self.capsule(pair[0], pair[1], radius, rgba)?;
        }
        Ok(())
    }
}
