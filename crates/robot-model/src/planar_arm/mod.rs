//! A general planar arm of `n ≥ 2` revolute joints, in closed form.
//!
//! The derivation and the parameter order are in the docs of [`PlanarArm`].
//!
//! Split by concept: the links and the plane (`link.rs`), the base
//! parameters and their order (`parameters.rs`), the pair terms
//! `D_jk × coefficient` shared by `K`, `K̇` and the Coriolis matrix
//! (`pairs.rs`), the inertia certificate (`certificate.rs`) and the
//! evaluations of [`Dynamics`](crate::Dynamics) (`dynamics.rs`).

mod certificate;
mod dynamics;
mod link;
mod pairs;
mod parameters;

pub use dynamics::PlanarArmWorkspace;
pub use link::{PlanarLink, Plane};

use crate::ModelError;

/// A planar serial arm of `n ≥ 2` revolute joints with dynamics linear in the
/// base parameters `(a, b, f)`.
///
/// # Derivation
/// With `θ` the relative joint angles (rad), the absolute link angles are
/// `q_j = θ_1 + … + θ_j`, i.e. `q = Tθ` and `ω = Tθ̇` with `T` lower-triangular
/// ones. Link `j` has length `l_j`, mass `m_j`, centre of mass at `c_j` along
/// the link, inertia `I_j` about its centre of mass and viscous joint friction
/// `f_j`. Its kinetic and potential energies sum to `½ ωᵀ K(q) ω` and
/// `U = g Σ_j b_j sin q_j` (vertical plane, gravity `g` along −y) with the
/// base (minimal) parameters
///
/// ```text
/// a_j = I_j + m_j c_j² + l_j² Σ_{i>j} m_i     (kg·m²)
/// b_j = m_j c_j + l_j Σ_{i>j} m_i              (kg·m, first moment about joint j)
/// K_jj = a_j,   K_jk = K_kj = D_jk cos(q_k − q_j),   D_jk = l_min(j,k) b_max(j,k).
/// ```
///
/// Lagrange's equations in `q` give the generalised forces
/// `K q̈ + c + G` with `c_j = −Σ_{k≠j} D_jk sin(q_k − q_j) ω_k²` and
/// `G_j = g b_j cos q_j`. Since `q = Tθ`, joint torques are `Tᵀ` times them, so
/// in the form of eq. (1):
///
/// ```text
/// M(θ) = Tᵀ K T,   N(θ, θ̇) = Tᵀ (c + G) + F θ̇,   Ṁ = Tᵀ K̇ T,
/// K̇_jk = −D_jk sin(q_k − q_j)(ω_k − ω_j),   F = diag(f_1 … f_n).
/// ```
///
/// Every term is linear in `(a, b, f)`, which gives the regressors of eq. (3).
/// `Tᵀ w` is a suffix sum and `T v` a prefix sum, so each evaluation is O(n²).
///
/// # Parameter order
/// - [`Plane::Horizontal`]: `φ = [a_1 … a_n, b_2 … b_n, f_1 … f_n]`, `p = 3n − 1`
///   (`b_1` only enters through gravity);
/// - [`Plane::Vertical`]: `φ = [a_1 … a_n, b_1 … b_n, f_1 … f_n]`, `p = 3n`.
#[derive(Debug, Clone)]
pub struct PlanarArm {
    links: Vec<PlanarLink>,
    lengths: Vec<f64>,
    plane: Plane,
}

impl PlanarArm {
    /// Builds the arm from its links, base first.
    ///
    /// # Errors
    /// [`ModelError::TooFewJoints`] for fewer than 2 links,
    /// [`ModelError::NonPhysical`] for a link that breaks a rule of
    /// [`PlanarLink`], [`ModelError::NonFinite`] for a non-finite gravity.
    pub fn new(links: &[PlanarLink], plane: Plane) -> Result<Self, ModelError> {
        if links.len() < 2 {
            return Err(ModelError::TooFewJoints {
                what: "planar arm",
                min: 2,
                got: links.len(),
            });
        }
        for (i, link) in links.iter().enumerate() {
            link.validate(i)?;
        }
        if let Plane::Vertical { gravity } = plane {
            if !gravity.is_finite() {
                return Err(ModelError::NonFinite {
                    what: "gravity",
                    index: 0,
                    value: gravity,
                });
            }
        }
        Ok(Self::from_valid_links(links, plane))
    }

    /// Builds the arm from links already known to be physical.
    pub(crate) fn from_valid_links(links: &[PlanarLink], plane: Plane) -> Self {
        Self {
            links: links.to_vec(),
            lengths: links.iter().map(|l| l.length).collect(),
            plane,
        }
    }

    /// The links, base first.
    #[must_use]
    pub fn links(&self) -> &[PlanarLink] {
        &self.links
    }

    /// The link lengths `l_1 … l_n` (m).
    #[must_use]
    pub fn lengths(&self) -> &[f64] {
        &self.lengths
    }

    /// The plane the arm moves in.
    #[must_use]
    pub fn plane(&self) -> Plane {
        self.plane
    }
}
