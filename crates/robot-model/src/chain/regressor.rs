//! The joint-torque regressor of a serial chain (Atkeson, An and Hollerbach
//! 1986), from the body-frame kinematics of [`Frames`], generic over the
//! scalar.
//!
//! Body `i`'s Newton–Euler wrench `f_i = I_i a_i + v_i ×* I_i v_i` is linear
//! in its 10 parameters `π_i`: `f_i = A_i(v_i, a_i) π_i` (6×10). Joint `j`
//! carries `τ_j = Σ_{i≥j} S_jᵀ X*_{j←i} f_i = Σ_{i≥j} (X_{i←j} S_j)ᵀ A_i π_i`,
//! so the regressor block of row `j`, body `i ≥ j`, is `s_{ij}ᵀ A_i` with
//! `s_{ij} = X_{i←j} S_j` the joint axis carried out to body `i`. Writing
//! `s = (s_ω, s_v)`, `b = a + ω × v` (classical acceleration of the origin)
//! and `Ī` the inertia about the origin with `h = m c`, the 10 entries are
//!
//! ```text
//! m:  s_v · b
//! h:  b × s_ω + s_v × ω̇ + ω × (ω × s_v)
//! Ī:  Lᵀ(ω̇) s_ω + Lᵀ(ω) (s_ω × ω),   L(w) ī = Ī w
//! ```
//!
//! which is O(n²) small 3-vector operations, no 6×10 matrix formed.

use super::frames::{Frames, Motion, Real};
use nalgebra::Vector3;

/// Number of standard inertial parameters of one body.
pub(crate) const BODY_PARAMETERS: usize = 10;

/// `Lᵀ(w) u` in the order `[I_xx, I_xy, I_yy, I_xz, I_yz, I_zz]`: the
/// coefficients of the inertia entries in `u · (Ī w)`.
fn inertia_coefficients<T: Real>(w: &Vector3<T>, u: &Vector3<T>) -> [T; 6] {
    [
        u.x * w.x,
        u.x * w.y + u.y * w.x,
        u.y * w.y,
        u.x * w.z + u.z * w.x,
        u.y * w.z + u.z * w.y,
        u.z * w.z,
    ]
}

/// The 10 coefficients `s_{ij}ᵀ A_i` of `π_i` in joint `j`'s torque, for the
/// carried axis `s` and body `i`'s acceleration and velocity (`None` for a
/// body at rest, which drops the velocity terms).
fn body_row<T: Real>(
    s: &Motion<T>,
    acceleration: &Motion<T>,
    velocity: Option<&Motion<T>>,
) -> [T; 10] {
    let dw = &acceleration.w;
    let (b, i_coefficients) = match velocity {
        None => (acceleration.v, inertia_coefficients(dw, &s.w)),
        Some(Motion { w, v }) => {
            let i1 = inertia_coefficients(dw, &s.w);
            let i2 = inertia_coefficients(w, &s.w.cross(w));
            (
                acceleration.v + w.cross(v),
                std::array::from_fn(|k| i1[k] + i2[k]),
            )
        }
    };
    let mut h = b.cross(&s.w) + s.v.cross(dw);
    if let Some(Motion { w, .. }) = velocity {
        h += w.cross(&w.cross(&s.v));
    }
    let [ixx, ixy, iyy, ixz, iyz, izz] = i_coefficients;
    [s.v.dot(&b), h.x, h.y, h.z, ixx, ixy, iyy, ixz, iyz, izz]
}

/// The inertial part of the regressor at the loaded state (after
/// [`Frames::forward`]; `at_rest` if the loaded `q̇` is zero, which skips the
/// velocity terms): calls `write(j, 10 i + c, Y_{j, 10 i + c})` for every
/// `j ≤ i` (the entries with `j > i` are zero and not visited).
pub(crate) fn body_regressor<T: Real>(
    frames: &mut Frames<T>,
    at_rest: bool,
    mut write: impl FnMut(usize, usize, T),
) {
    frames.for_each_body(|i, frames, carried| {
        let velocity = (!at_rest).then_some(&frames.velocity[i]);
        for (j, s) in carried.iter().enumerate() {
            let row = body_row(s, &frames.acceleration[i], velocity);
            for (c, value) in row.into_iter().enumerate() {
                write(j, BODY_PARAMETERS * i + c, value);
            }
        }
    });
}
