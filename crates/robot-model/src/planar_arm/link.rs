//! The links of a planar arm and the plane it moves in.

use crate::ModelError;

/// One rigid link of a planar arm and the revolute joint that drives it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlanarLink {
    /// Length `l` from this joint to the next (m), `> 0`.
    pub length: f64,
    /// Mass `m` (kg), `> 0`.
    pub mass: f64,
    /// Distance `c` of the centre of mass from the joint, along the link (m), finite.
    pub com: f64,
    /// Moment of inertia `I` about the centre of mass, normal to the plane (kg·m²), `≥ 0`.
    pub inertia: f64,
    /// Viscous friction coefficient `f` of the joint (N·m·s/rad), `≥ 0`.
    pub friction: f64,
}

/// The plane the arm moves in.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Plane {
    /// Horizontal plane: no gravity torque.
    Horizontal,
    /// Vertical plane, angles measured from +x, gravity acting along −y.
    Vertical {
        /// Gravitational acceleration `g` (m/s², usually 9.81), finite.
        gravity: f64,
    },
}

impl PlanarLink {
    /// Checks the link is physical: length > 0, mass > 0, inertia ≥ 0,
    /// friction ≥ 0, all finite.
    pub(super) fn validate(&self, link: usize) -> Result<(), ModelError> {
        let rules: [(&'static str, f64, bool, &'static str); 5] = [
            (
                "length",
                self.length,
                self.length > 0.0,
                "must be finite and > 0",
            ),
            ("mass", self.mass, self.mass > 0.0, "must be finite and > 0"),
            ("com", self.com, true, "must be finite"),
            (
                "inertia",
                self.inertia,
                self.inertia >= 0.0,
                "must be finite and >= 0",
            ),
            (
                "friction",
                self.friction,
                self.friction >= 0.0,
                "must be finite and >= 0",
            ),
        ];
        for (what, value, ok, why) in rules {
            if !(ok && value.is_finite()) {
                return Err(ModelError::NonPhysical {
                    link,
                    what,
                    value,
                    why,
                });
            }
        }
        Ok(())
    }
}
