//! What the URDF reader is asked to do beyond the description ([`UrdfOptions`])
//! and what it reports besides the chain ([`UrdfChain`], [`UrdfWarning`]).

use super::super::SerialChain;
use crate::error::shown;
use std::fmt;

/// Options of [`SerialChain::from_urdf_str_with`]: the joints to hold at a
/// fixed position. The default locks nothing.
///
/// # Why a moving joint off the root-to-tool path is refused unless locked
/// A gripper's fingers or a second arm hang from the chain; the model has
/// one serial chain, so such joints must be frozen. Freezing them at 0
/// without being asked (what a reduced model in Pinocchio does only for the
/// joints it is given) would silently put their mass at a position the user
/// never chose, and change `M` and the gravity torques of the arm. So the
/// reader refuses them and its error names every one; naming them here (or
/// with `selfmotion inspect --lock NAME=VALUE`) is one line.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct UrdfOptions {
    /// Joints held at a position: `(name, value)` with the value in rad
    /// (revolute, continuous) or m (prismatic), inside the joint's limits.
    /// A locked joint becomes a fixed joint at `origin · motion(value)`, on
    /// the root-to-tool path (the chain loses that joint) or off it.
    pub locked: Vec<(String, f64)>,
}

impl UrdfOptions {
    /// The same options with joint `name` also locked at `value` (rad or m).
    #[must_use]
    pub fn lock(mut self, name: impl Into<String>, value: f64) -> Self {
        self.locked.push((name.into(), value));
        self
    }
}

/// A chain read from a URDF description, with what the reader noticed but
/// accepted.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfChain {
    /// The serial chain.
    pub chain: SerialChain,
    /// Accepted oddities, in the order of the description; the library does
    /// not print them (the `selfmotion` binary writes them to stderr).
    pub warnings: Vec<UrdfWarning>,
}

/// Something in a description that the reader accepted and that a user
/// should know about.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum UrdfWarning {
    /// Links fixed to the root carry inertia, which a fixed-base chain never
    /// uses (the base does not move): it is ignored.
    RootInertiaIgnored {
        /// The root link and the links fixed to it that carry inertia.
        links: Vec<String>,
        /// Their total mass (kg).
        mass: f64,
    },
    /// A moving link has a rotational inertia but no mass, as dummy links
    /// often do; it is kept as given (a massless body's pseudo-inertia is
    /// still positive semidefinite).
    InertiaWithoutMass {
        /// The link.
        link: String,
        /// Its largest inertia entry (kg·m²).
        inertia: f64,
    },
    /// A joint with one finite bound only: a chain's limits need both, so
    /// the joint is read as unlimited.
    OneSidedLimit {
        /// The joint.
        joint: String,
        /// `<limit lower>`.
        lower: f64,
        /// `<limit upper>`.
        upper: f64,
    },
}

impl fmt::Display for UrdfWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::RootInertiaIgnored { links, mass } => write!(
                f,
                "the root link and the links fixed to it ({}) carry {} kg of inertia, which a \
                 fixed-base chain ignores",
                links.join(", "),
                shown(*mass)
            ),
            Self::InertiaWithoutMass { link, inertia } => write!(
                f,
                "link {link:?} has inertia (largest entry {}) but no mass; kept as given",
                shown(*inertia)
            ),
            Self::OneSidedLimit {
                joint,
                lower,
                upper,
            } => write!(
                f,
                "joint {joint:?} has the one-sided limits [{}, {}]; read as unlimited",
                shown(*lower),
                shown(*upper)
            ),
        }
    }
}
