//! The inertia of one rigid body and its 10 standard inertial parameters.

use crate::ModelError;
use nalgebra::{Matrix3, Matrix4, Vector3};

/// Mass, centre of mass and rotational inertia of a rigid body, in the body's
/// frame.
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody {
    /// Name (from the URDF link, or generated).
    pub name: String,
    /// Mass `m` (kg).
    pub mass: f64,
    /// Centre of mass `c` in the body frame (m).
    pub com: Vector3<f64>,
    /// Inertia tensor about the centre of mass, body axes (kg·m²).
    pub inertia_com: Matrix3<f64>,
}

/// Relative tolerance of the symmetry and consistency checks.
const TOLERANCE: f64 = 1e-9;

impl RigidBody {
    /// A body of mass `mass` with centre of mass `com` and inertia
    /// `inertia_com` about it, checked for physical consistency: `m ≥ 0`, the
    /// tensor symmetric with principal moments that satisfy the triangle
    /// inequalities, which is the condition that the 4×4 pseudo-inertia
    /// [`RigidBody::pseudo_inertia`] is positive semidefinite (Wensing, Kim
    /// and Slotine 2017). A massless body may have a rotational inertia (its
    /// pseudo-inertia is still positive semidefinite): URDF dummy links and
    /// rotor inertias are written so, and Pinocchio keeps them too.
    ///
    /// # Errors
    /// [`ModelError::NonFinite`] or [`ModelError::NonPhysical`].
    pub fn new(
        name: impl Into<String>,
        mass: f64,
        com: Vector3<f64>,
        inertia_com: Matrix3<f64>,
    ) -> Result<Self, ModelError> {
        let finite = std::iter::once(mass)
            .chain(com.iter().copied())
            .chain(inertia_com.iter().copied());
        for (index, value) in finite.enumerate() {
            if !value.is_finite() {
                return Err(ModelError::NonFinite {
                    what: "body inertial data (m, c, I)",
                    index,
                    value,
                });
            }
        }
        let non_physical = |what, value, why| ModelError::NonPhysical {
            link: 0,
            what,
            value,
            why,
        };
        if mass < 0.0 {
            return Err(non_physical("mass", mass, "must be >= 0"));
        }
        let size = inertia_com.abs().max();
        let asymmetry = (inertia_com - inertia_com.transpose()).abs().max();
        if asymmetry > TOLERANCE * size {
            return Err(non_physical(
                "inertia asymmetry",
                asymmetry,
                "the inertia tensor must be symmetric",
            ));
        }
        // Σ_c = ½ tr(I_c) 1 − I_c ⪰ 0  ⇔  principal moments satisfy the triangle inequalities.
        let sigma = Matrix3::identity() * (0.5 * inertia_com.trace()) - inertia_com;
        let lowest = sigma.symmetric_eigenvalues().min();
        if lowest < -TOLERANCE * size {
            return Err(non_physical(
                "lowest eigenvalue of ½tr(I)1 − I",
                lowest,
                "principal moments must satisfy the triangle inequalities",
            ));
        }
        Ok(Self {
            name: name.into(),
            mass,
            com,
            inertia_com,
        })
    }

    /// Inertia tensor about the body frame's origin (parallel-axis theorem):
    /// `I_o = I_c + m ([c]ₓ[c]ₓᵀ) = I_c + m (cᵀc 1 − c cᵀ)`.
    pub fn inertia_origin(&self) -> Matrix3<f64> {
        let c = self.com;
        self.inertia_com + (Matrix3::identity() * c.dot(&c) - c * c.transpose()) * self.mass
    }

    /// The 10 standard inertial parameters in Pinocchio's order
    /// (`Inertia::toDynamicParameters`):
    /// `[m, m c_x, m c_y, m c_z, I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`, with `I`
    /// the inertia about the body frame's origin ([`RigidBody::inertia_origin`]).
    pub fn parameters(&self) -> [f64; 10] {
        let h = self.com * self.mass;
        let i = self.inertia_origin();
        [
            self.mass,
            h.x,
            h.y,
            h.z,
            i[(0, 0)],
            i[(0, 1)],
            i[(1, 1)],
            i[(0, 2)],
            i[(1, 2)],
            i[(2, 2)],
        ]
    }

    /// The 4×4 pseudo-inertia of the parameters `π` (in the order of
    /// [`RigidBody::parameters`]): `[[Σ, h], [hᵀ, m]]` with `h = m c` and
    /// `Σ = ½ tr(I_o) 1 − I_o` the second moment of the mass about the origin.
    /// It is linear in `π`, and positive semidefinite exactly for physically
    /// consistent parameters (Wensing, Kim and Slotine 2017).
    pub fn pseudo_inertia(parameters: &[f64; 10]) -> Matrix4<f64> {
        let [m, hx, hy, hz, ixx, ixy, iyy, ixz, iyz, izz] = *parameters;
        let i = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
        let sigma = Matrix3::identity() * (0.5 * i.trace()) - i;
        let mut out = Matrix4::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&sigma);
        let h = Vector3::new(hx, hy, hz);
        out.fixed_view_mut::<3, 1>(0, 3).copy_from(&h);
        out.fixed_view_mut::<1, 3>(3, 0).copy_from(&h.transpose());
        out[(3, 3)] = m;
        out
    }
}
