//! Moving a body's inertial data to another frame and joining two bodies, as
//! the URDF and DH constructors need when they change frames or merge links.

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

/// The rigid union of `a` and `b`, both given in the same frame, named after
/// `a`: `m = m_a + m_b`, `c = (m_a c_a + m_b c_b)/m`, and
/// `I_c = Σ_k I_k + m_k ([d_k]ₓ[d_k]ₓᵀ)` with `d_k = c_k − c` (parallel-axis
/// theorem). Two massless bodies give a massless body with its centre of mass
/// at `a`'s and the sum of their tensors (a massless body's tensor does not
/// depend on the point it is taken about).
///
/// # Errors
/// [`ModelError::NonFinite`] or [`ModelError::NonPhysical`] from
/// [`RigidBody::new`].
#[cfg(feature = "urdf")]
pub(super) fn combine(a: &RigidBody, b: &RigidBody) -> Result<RigidBody, ModelError> {
    let mass = a.mass + b.mass;
    if mass == 0.0 {
        let inertia = symmetric(a.inertia_com + b.inertia_com);
        return RigidBody::new(a.name.clone(), 0.0, a.com, inertia);
    }
    let com = (a.com * a.mass + b.com * b.mass) / mass;
    let shifted = |body: &RigidBody| {
        let d = body.com - com;
        body.inertia_com + (Matrix3::identity() * d.dot(&d) - d * d.transpose()) * body.mass
    };
    let inertia = symmetric(shifted(a) + shifted(b));
    RigidBody::new(a.name.clone(), mass, com, inertia)
}

/// The symmetric part `(I + Iᵀ)/2`, which removes the rounding asymmetry of
/// `R I Rᵀ`.
fn symmetric(i: Matrix3<f64>) -> Matrix3<f64> {
    (i + i.transpose()) * 0.5
}
