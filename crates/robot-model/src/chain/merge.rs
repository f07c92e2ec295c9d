//! Moving a body's inertial data to another frame, as the DH constructors
//! need when they change frames.

use super::RigidBody;
use crate::ModelError;
use nalgebra::{Isometry3, Matrix3};

/// `body` (data in its own frame `B`) expressed in a frame `A` in which `B`
/// sits at `pose = ᴬT_B`: `c_A = ᴬT_B · c_B`, `I_A = R I_B Rᵀ` with `R` the
/// rotation of `pose` (the tensor about the centre of mass does not move with
/// the origin, only with the axes).
///
/// # Errors
/// [`ModelError::NonFinite`] or [`ModelError::NonPhysical`] from
/// [`RigidBody::new`] (only for a non-finite pose: a rotation keeps a
/// consistent body consistent).
pub(super) fn express(body: &RigidBody, pose: &Isometry3<f64>) -> Result<RigidBody, ModelError> {
    let r = pose.rotation.to_rotation_matrix().into_inner();
    let inertia = symmetric(r * body.inertia_com * r.transpose());
    RigidBody::new(
        body.name.clone(),
        body.mass,
        pose.transform_point(&body.com.into()).coords,
        inertia,
    )
}

/// The symmetric part `(I + Iᵀ)/2`, which removes the rounding asymmetry of
/// `R I Rᵀ`.
fn symmetric(i: Matrix3<f64>) -> Matrix3<f64> {
    (i + i.transpose()) * 0.5
}
