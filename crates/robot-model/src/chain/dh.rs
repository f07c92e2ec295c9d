//! Serial chains from Denavit–Hartenberg tables, standard (distal) or
//! modified (Craig's, proximal); the conventions are stated on
//! [`SerialChain::from_dh`] and [`SerialChain::from_modified_dh`].

use super::{Joint, JointKind, RigidBody, SerialChain, merge};
use crate::ModelError;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

/// One row of a Denavit–Hartenberg table, with the joint it describes and the
/// inertial data of the link it moves.
///
/// Lengths in m, angles in rad. Which frame `body` is given in depends on the
/// constructor: DH frame `i` for [`SerialChain::from_dh`], Craig frame `i`
/// (body `i`'s own frame) for [`SerialChain::from_modified_dh`].
#[derive(Debug, Clone, PartialEq)]
pub struct DhLink {
    /// Revolute (the joint position adds to `theta`) or prismatic (it adds to `d`).
    pub kind: JointKind,
    /// Link length `a` (m): `a_i` in standard DH, `a_{i−1}` in Craig's.
    pub a: f64,
    /// Link twist `α` (rad): `α_i` in standard DH, `α_{i−1}` in Craig's.
    pub alpha: f64,
    /// Link offset `d_i` (m); its constant part for a prismatic joint.
    pub d: f64,
    /// Joint angle `θ_i` (rad); the joint offset for a revolute joint.
    pub theta: f64,
    /// Position limits `[lower, upper]` of the joint (rad or m), if any.
    pub limits: Option<[f64; 2]>,
    /// Viscous friction of the joint (N·m·s/rad or N·s/m); usually 0.
    pub damping: f64,
    /// Coulomb friction level of the joint (N·m or N); usually 0.
    pub coulomb: f64,
    /// Inertial data of the link, in the DH frame the constructor names.
    pub body: RigidBody,
}

impl DhLink {
    /// A revolute row `(a, α, d, θ)` moving `body`, with no limits and no
    /// friction.
    pub fn revolute(a: f64, alpha: f64, d: f64, theta: f64, body: RigidBody) -> Self {
        Self::new(JointKind::Revolute, a, alpha, d, theta, body)
    }

    /// A prismatic row `(a, α, d, θ)` moving `body`, with no limits and no
    /// friction.
    pub fn prismatic(a: f64, alpha: f64, d: f64, theta: f64, body: RigidBody) -> Self {
        Self::new(JointKind::Prismatic, a, alpha, d, theta, body)
    }

    /// The same row with joint limits `[lower, upper]` (rad or m); they are
    /// checked when the chain is built.
    pub fn with_limits(mut self, lower: f64, upper: f64) -> Self {
        self.limits = Some([lower, upper]);
        self
    }

    fn new(kind: JointKind, a: f64, alpha: f64, d: f64, theta: f64, body: RigidBody) -> Self {
        Self {
            kind,
            a,
            alpha,
            d,
            theta,
            limits: None,
            damping: 0.0,
            coulomb: 0.0,
            body,
        }
    }
}

/// The standard (distal) DH transform
/// `Rot_z(θ) · Trans_z(d) · Trans_x(a) · Rot_x(α)`: the pose of DH frame `i`
/// in frame `i − 1`.
pub fn dh_transform(a: f64, alpha: f64, d: f64, theta: f64) -> Isometry3<f64> {
    rot_z(theta)
        * trans(Vector3::new(0.0, 0.0, d))
        * trans(Vector3::new(a, 0.0, 0.0))
        * rot_x(alpha)
}

/// The modified (Craig) DH transform
/// `Rot_x(α) · Trans_x(a) · Rot_z(θ) · Trans_z(d)`: the pose of Craig frame
/// `i` in frame `i − 1`, with `(a, α) = (a_{i−1}, α_{i−1})`.
pub fn modified_dh_transform(a: f64, alpha: f64, d: f64, theta: f64) -> Isometry3<f64> {
    rot_x(alpha)
        * trans(Vector3::new(a, 0.0, 0.0))
        * rot_z(theta)
        * trans(Vector3::new(0.0, 0.0, d))
}

impl SerialChain {
    /// A chain from a standard (distal) DH table, base at DH frame 0, tool at
    /// DH frame `n`; each link's inertial data are given in its DH frame `i`
    /// and re-expressed in body `i`'s frame. Joints are named
    /// `joint1 … jointn`, their axes along `z` of their frames.
    ///
    /// Convention (Denavit and Hartenberg 1955; Spong, Hutchinson and
    /// Vidyasagar): frame `i` sits at the far end of link `i`, on the axis of
    /// joint `i + 1`, and
    /// `ⁱ⁻¹T_i = Rot_z(θ_i) · Trans_z(d_i) · Trans_x(a_i) · Rot_x(α_i)`, where a
    /// revolute joint adds its position to `θ_i` (`theta` is its offset) and a
    /// prismatic joint adds its position to `d_i`.
    ///
    /// Conversion to the chain's convention
    /// `ᵂT_i = ᵂT_{i−1} · origin_i · motion_i(q_i)`: joint `i` moves about or
    /// along `z_{i−1}` *before* link `i`'s fixed transform
    /// `F_i = Rot_z(θ_i) Trans_z(d_i) Trans_x(a_i) Rot_x(α_i)` (at the row's
    /// constant parts), so body `i`'s frame is DH frame `i − 1` moved by joint
    /// `i` (on joint `i`'s axis, `d_i` below Craig's frame `i`), `F_{i−1}` is
    /// the origin of joint `i` (the identity for joint 1), DH frame `i` is
    /// `B_i · F_i`, `F_n` is the tool pose, and the inertial data are moved
    /// from DH frame `i` into `B_i` through `F_i` (`c ↦ F_i c`,
    /// `I ↦ R I Rᵀ`).
    ///
    /// # Errors
    /// [`ModelError::NonFinite`] for a non-finite DH entry (index `4k + j`
    /// for row `k`, entry `j` of `(a, α, d, θ)`), and the errors of
    /// [`SerialChain::new`].
    pub fn from_dh(links: &[DhLink], gravity: Vector3<f64>) -> Result<Self, ModelError> {
        check_finite(links)?;
        let mut origin = Isometry3::identity();
        let mut joints = Vec::with_capacity(links.len());
        let mut bodies = Vec::with_capacity(links.len());
        for (i, link) in links.iter().enumerate() {
            let fixed = dh_transform(link.a, link.alpha, link.d, link.theta);
            joints.push(joint(i, link, origin)?);
            bodies.push(merge::express(&link.body, &fixed)?);
            origin = fixed;
        }
        let chain = Self::new(joints, bodies, gravity)?;
        chain.with_tool("tool", origin)
    }

    /// A chain from a modified (Craig) DH table: row `i` holds
    /// `(a_{i−1}, α_{i−1}, d_i, θ_i)`, each link's inertial data are given in
    /// Craig frame `i` (which is body `i`'s frame), the base is frame 0 and
    /// the tool frame is frame `n`. Joints are named `joint1 … jointn`, their
    /// axes along `z` of their frames.
    ///
    /// Convention (Craig 1986): frame `i` sits on the axis of joint `i`, is
    /// fixed to link `i`, and
    /// `ⁱ⁻¹T_i = Rot_x(α_{i−1}) · Trans_x(a_{i−1}) · Rot_z(θ_i) · Trans_z(d_i)`,
    /// a revolute joint adding its position to `θ_i`, a prismatic one to
    /// `d_i`. Frame `i` is exactly body `i`'s frame: joint `i`'s origin is the
    /// row's transform at its constant parts ([`modified_dh_transform`]) and
    /// the inertial data stay as given. Put a flange or tool offset (a last
    /// row without a joint) on with [`SerialChain::with_tool`] and
    /// [`modified_dh_transform`].
    ///
    /// # Errors
    /// As [`SerialChain::from_dh`].
    pub fn from_modified_dh(links: &[DhLink], gravity: Vector3<f64>) -> Result<Self, ModelError> {
        check_finite(links)?;
        let joints = links
            .iter()
            .enumerate()
            .map(|(i, link)| {
                let origin = modified_dh_transform(link.a, link.alpha, link.d, link.theta);
                joint(i, link, origin)
            })
            .collect::<Result<Vec<_>, _>>()?;
        let bodies = links.iter().map(|link| link.body.clone()).collect();
        Self::new(joints, bodies, gravity)
    }
}

/// Joint `i + 1` of a DH chain: about or along `z` of its frame at `origin`.
fn joint(i: usize, link: &DhLink, origin: Isometry3<f64>) -> Result<Joint, ModelError> {
    let name = format!("joint{}", i + 1);
    let mut joint = match link.kind {
        JointKind::Revolute => Joint::revolute(name, origin, Vector3::z()),
        JointKind::Prismatic => Joint::prismatic(name, origin, Vector3::z()),
    }?;
    joint.limits = link.limits;
    joint.damping = link.damping;
    joint.coulomb = link.coulomb;
    Ok(joint)
}

fn check_finite(links: &[DhLink]) -> Result<(), ModelError> {
    let entries = links
        .iter()
        .flat_map(|link| [link.a, link.alpha, link.d, link.theta]);
    for (index, value) in entries.enumerate() {
        if !value.is_finite() {
            return Err(ModelError::NonFinite {
                what: "DH parameters (a, alpha, d, theta)",
                index,
                value,
            });
        }
    }
    Ok(())
}

fn rot_z(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), angle),
    )
}

fn rot_x(angle: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::identity(),
        UnitQuaternion::from_axis_angle(&Vector3::x_axis(), angle),
    )
}

fn trans(v: Vector3<f64>) -> Isometry3<f64> {
    Isometry3::from_parts(Translation3::from(v), UnitQuaternion::identity())
}
