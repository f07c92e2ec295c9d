//! The paper's simulation model: a planar, horizontal 3-link arm, eq. (68).
//!
//! `M(θ)θ̈ + V_m(θ,θ̇)θ̇ + F_d θ̇ = τ` with the printed entries `m_ij` (ERRATA
//! E1 corrected), the printed `v_ij`, `F_d = diag(φ7, φ8, φ9)`, and the
//! paper's 9 parameters in the paper's order. Written from the printed
//! formulas, independently of [`PlanarArm`]: the tests check that the two
//! derivations agree on the same robot.

use crate::JointKey;
use crate::absolute_angles::min_singular_value_squared;
use crate::dynamics::check_output;
use crate::{Dynamics, InertiaCertificate, ModelError, PlanarArm, PlanarLink, Plane};
use faer::reborrow::ReborrowMut;
use faer::{Col, ColMut, ColRef, MatMut};
use selfmotion_linalg::check::{check_col, check_shape};

/// The planar 3-link arm of the paper's section 7, eq. (68), with `φ ∈ R⁹`:
/// `φ1…φ6` (kg·m²) the inertia parameters, `φ7…φ9` (N·m·s/rad) the viscous
/// friction of the joints.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct PaperArm;

/// A 3×3 matrix in row-major arrays.
type Mat3 = [[f64; 3]; 3];

/// Sines and cosines of eq. (68): `c2 = cos θ2`, `c3`, `c23 = cos(θ2 + θ3)`, …
#[derive(Debug, Clone, Copy, Default)]
struct Trig {
    c2: f64,
    c3: f64,
    c23: f64,
    s2: f64,
    s3: f64,
    s23: f64,
}

impl Trig {
    fn new(theta: [f64; 3]) -> Self {
        let (s2, c2) = theta[1].sin_cos();
        let (s3, c3) = theta[2].sin_cos();
        let (s23, c23) = (theta[1] + theta[2]).sin_cos();
        Self {
            c2,
            c3,
            c23,
            s2,
            s3,
            s23,
        }
    }
}

/// Inertia entries of eq. (68) with ERRATA E1 (`m13 = φ3 + φ5c23 + φ6c3`,
/// `m23 = φ3 + φ6c3`; the paper prints φ2 in both). They are affine in
/// `(1, c2, c23, c3)`: `one` multiplies the constant terms, so passing
/// `(1, c2, c23, c3)` gives `M` and `(0, ċ2, ċ23, ċ3)` gives `Ṁ`.
fn printed_inertia(phi: &[f64], one: f64, c2: f64, c23: f64, c3: f64) -> Mat3 {
    let m11 = phi[0] * one + 2.0 * phi[3] * c2 + 2.0 * phi[4] * c23 + 2.0 * phi[5] * c3;
    let m12 = phi[1] * one + phi[3] * c2 + phi[4] * c23 + 2.0 * phi[5] * c3;
    let m13 = phi[2] * one + phi[4] * c23 + phi[5] * c3; // E1
    let m22 = phi[1] * one + 2.0 * phi[5] * c3;
    let m23 = phi[2] * one + phi[5] * c3; // E1
    let m33 = phi[2] * one;
    [[m11, m12, m13], [m12, m22, m23], [m13, m23, m33]]
}

/// The printed centripetal-Coriolis matrix `V_m(θ,θ̇)` of eq. (68).
fn printed_coriolis(phi: &[f64], t: &Trig, dq: [f64; 3]) -> Mat3 {
    let (p4, p5, p6) = (phi[3], phi[4], phi[5]);
    let (s2, s3, s23) = (t.s2, t.s3, t.s23);
    let [d1, d2, d3] = dq;
    [
        [
            -p4 * s2 * d2 - p5 * s23 * d2 - p5 * s23 * d3 - p6 * s3 * d3,
            -(p4 * s2 + p5 * s23) * (d1 + d2) - p5 * s23 * d3 - 2.0 * p6 * s3 * d3,
            -(p5 * s23 + p6 * s3) * (d1 + d3) - p5 * s23 * d2,
        ],
        [
            (p4 * s2 + p5 * s23) * d1,
            -p6 * s3 * d3,
            -p6 * s3 * (2.0 * d1 + d2 + d3),
        ],
        [(p5 * s23 + p6 * s3) * d1, p6 * s3 * (2.0 * d1 + d2), 0.0],
    ]
}

/// `M(θ;φ)` of eq. (68) (E1 corrected).
fn inertia_of(phi: &[f64], t: &Trig) -> Mat3 {
    printed_inertia(phi, 1.0, t.c2, t.c23, t.c3)
}

/// `Ṁ(θ,θ̇;φ)`: eq. (68)'s `M` with `(1, c2, c23, c3)` replaced by their time
/// derivatives `(0, −s2θ̇2, −s23(θ̇2 + θ̇3), −s3θ̇3)`.
fn inertia_rate_of(phi: &[f64], t: &Trig, dq: [f64; 3]) -> Mat3 {
    let (one, c2, c23, c3) = inertia_rate_factors(t, dq);
    printed_inertia(phi, one, c2, c23, c3)
}

/// The time derivatives `(0, −s2θ̇2, −s23(θ̇2 + θ̇3), −s3θ̇3)` of `(1, c2, c23, c3)`.
fn inertia_rate_factors(t: &Trig, dq: [f64; 3]) -> (f64, f64, f64, f64) {
    (0.0, -t.s2 * dq[1], -t.s23 * (dq[1] + dq[2]), -t.s3 * dq[2])
}

/// `N(θ,θ̇;φ) = V_m θ̇ + F_d θ̇`.
fn nonlinear_of(phi: &[f64], t: &Trig, dq: [f64; 3]) -> [f64; 3] {
    let v = apply(&printed_coriolis(phi, t, dq), dq);
    [0, 1, 2].map(|i| v[i] + phi[6 + i] * dq[i])
}

fn apply(m: &Mat3, v: [f64; 3]) -> [f64; 3] {
    [0, 1, 2].map(|i| m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2])
}

fn to_array(v: ColRef<'_, f64>) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

fn params(phi: ColRef<'_, f64>) -> [f64; PaperArm::NUM_PARAMETERS] {
    std::array::from_fn(|i| phi[i])
}

/// Writes `∂(M v)/∂φ` (3×9) for the inertia entries of [`printed_inertia`]
/// at `(one, c2, c23, c3)`: `Y_M(θ, v)` for `(1, c2, c23, c3)`, `Y_Ṁ(θ, θ̇, v)`
/// for their rates. Entry `(r, i)` is `Σ_j ∂m_rj/∂φ_i v_j`, read off eq. (68)
/// (E1 corrected) term by term, in the order `j = 1, 2, 3`; the friction
/// columns are zero.
fn inertia_regressor_of(
    one: f64,
    c2: f64,
    c23: f64,
    c3: f64,
    [v1, v2, v3]: [f64; 3],
    mut out: MatMut<'_, f64>,
) {
    let rows = [
        [
            one * v1,
            one * v2,
            one * v3,
            2.0 * c2 * v1 + c2 * v2,
            2.0 * c23 * v1 + c23 * v2 + c23 * v3,
            2.0 * c3 * v1 + 2.0 * c3 * v2 + c3 * v3,
        ],
        [
            0.0,
            one * v1 + one * v2,
            one * v3,
            c2 * v1,
            c23 * v1,
            2.0 * c3 * v1 + 2.0 * c3 * v2 + c3 * v3,
        ],
        [
            0.0,
            0.0,
            one * v1 + one * v2 + one * v3,
            0.0,
            c23 * v1,
            c3 * v1 + c3 * v2,
        ],
    ];
    for (r, row) in rows.iter().enumerate() {
        for (i, &entry) in row.iter().enumerate() {
            out[(r, i)] = entry;
        }
        for i in 6..PaperArm::NUM_PARAMETERS {
            out[(r, i)] = 0.0;
        }
    }
}

/// Writes `Y_N(θ, θ̇) = ∂(V_m θ̇ + F_d θ̇)/∂φ` (3×9): the columns of φ4, φ5, φ6
/// are [`printed_coriolis`]'s matrices at unit parameters times `θ̇`, the
/// friction columns `diag(θ̇)`, the columns of φ1…φ3 zero (eq. 68).
fn nonlinear_regressor_of(t: &Trig, dq: [f64; 3], mut out: MatMut<'_, f64>) {
    let (s2, s3, s23) = (t.s2, t.s3, t.s23);
    let [d1, d2, d3] = dq;
    // V_m(θ, θ̇; e_4), V_m(θ, θ̇; e_5), V_m(θ, θ̇; e_6), rows of eq. (68).
    let v4: Mat3 = [
        [-s2 * d2, -s2 * (d1 + d2), 0.0],
        [s2 * d1, 0.0, 0.0],
        [0.0; 3],
    ];
    let v5: Mat3 = [
        [
            -s23 * d2 - s23 * d3,
            -s23 * (d1 + d2) - s23 * d3,
            -s23 * (d1 + d3) - s23 * d2,
        ],
        [s23 * d1, 0.0, 0.0],
        [s23 * d1, 0.0, 0.0],
    ];
    let v6: Mat3 = [
        [-s3 * d3, -2.0 * s3 * d3, -s3 * (d1 + d3)],
        [0.0, -s3 * d3, -s3 * (2.0 * d1 + d2 + d3)],
        [s3 * d1, s3 * (2.0 * d1 + d2), 0.0],
    ];
    for (col, v) in [(3, &v4), (4, &v5), (5, &v6)] {
        let n = apply(v, dq);
        for r in 0..3 {
            out[(r, col)] = n[r];
        }
    }
    for r in 0..3 {
        for i in 0..3 {
            out[(r, i)] = 0.0;
            out[(r, 6 + i)] = if r == i { dq[r] } else { 0.0 };
        }
    }
}

fn write_mat(m: &Mat3, mut out: MatMut<'_, f64>) {
    for i in 0..3 {
        for j in 0..3 {
            out[(i, j)] = m[i][j];
        }
    }
}

impl PaperArm {
    /// Number of parameters, 9.
    pub const NUM_PARAMETERS: usize = 9;

    /// Link lengths `ℓ1, ℓ2, ℓ3` of section 7 (m).
    pub const LINK_LENGTHS: [f64; 3] = [0.40, 0.36, 0.32];

    /// The printed parameters of section 7,
    /// `φ = [1.2746, 0.39464, 0.0512, 0.4752, 0.128, 0.1152, 8, 8, 8]`
    /// (kg·m² for φ1…φ6, N·m·s/rad for φ7…φ9).
    #[must_use]
    pub fn printed_parameters() -> Col<f64> {
        let phi = [
            1.2746, 0.39464, 0.0512, 0.4752, 0.128, 0.1152, 8.0, 8.0, 8.0,
        ];
        Col::from_fn(Self::NUM_PARAMETERS, |i| phi[i])
    }

    /// The links that reproduce the printed `φ` (ERRATA E1): point masses
    /// `[3.6, 2.6, 2.0]` kg at mid-link on [`Self::LINK_LENGTHS`], zero link
    /// inertia, friction 8 N·m·s/rad at each joint.
    #[must_use]
    pub fn links() -> [PlanarLink; 3] {
        let masses = [3.6, 2.6, 2.0];
        std::array::from_fn(|i| PlanarLink {
            length: Self::LINK_LENGTHS[i],
            mass: masses[i],
            com: Self::LINK_LENGTHS[i] / 2.0,
            inertia: 0.0,
            friction: 8.0,
        })
    }

    /// The paper's `φ` of three physical links (ERRATA E1): with
    /// `a_j = I_j + m_j c_j² + l_j² Σ_{i>j} m_i`, `φ1 = a1 + a2 + a3`,
    /// `φ2 = a2 + a3`, `φ3 = a3`, `φ4 = m2 l1 c2 + m3 l1 l2`, `φ5 = m3 l1 c3`,
    /// `φ6 = m3 l2 c3`, `φ7…φ9` the joint frictions.
    #[must_use]
    pub fn parameters_from_links(links: &[PlanarLink; 3]) -> Col<f64> {
        let [k1, k2, k3] = links;
        let a3 = k3.inertia + k3.mass * k3.com * k3.com;
        let a2 = k2.inertia + k2.mass * k2.com * k2.com + k3.mass * k2.length * k2.length;
        let a1 =
            k1.inertia + k1.mass * k1.com * k1.com + (k2.mass + k3.mass) * k1.length * k1.length;
        let phi = [
            a1 + a2 + a3,
            a2 + a3,
            a3,
            k2.mass * k1.length * k2.com + k3.mass * k1.length * k2.length,
            k3.mass * k1.length * k3.com,
            k3.mass * k2.length * k3.com,
            k1.friction,
            k2.friction,
            k3.friction,
        ];
        Col::from_fn(Self::NUM_PARAMETERS, |i| phi[i])
    }

    /// The equivalent general model: [`Self::links`] as a horizontal
    /// [`PlanarArm`] (8 base parameters; the paper's 9 are not minimal, since
    /// `ℓ2 φ5 = ℓ1 φ6` for every physical arm).
    #[must_use]
    pub fn to_planar_arm(&self) -> PlanarArm {
        PlanarArm::from_valid_links(&Self::links(), Plane::Horizontal)
    }

    /// Certificate that `M(θ;φ) ⪰ σ_min(T)² λ_min(K₀(φ)) I` for every `θ` when
    /// `λ_min(K₀(φ)) ≥ 0`, with
    /// `K₀ = [[φ1−φ2, φ4, φ5], [φ4, φ2−φ3, φ6], [φ5, φ6, φ3]]`.
    ///
    /// eq. (68)'s `M` factors as `Tᵀ K(θ) T` with
    /// `K = [[φ1−φ2, φ4c2, φ5c23], [φ4c2, φ2−φ3, φ6c3], [φ5c23, φ6c3, φ3]]`,
    /// the kinetic-energy matrix in absolute link rates; the proof is that of
    /// [`PlanarArm::inertia_certificate`]. `scale = σ_min(T)² ≈ 0.3080`.
    #[must_use]
    pub fn inertia_certificate(&self) -> InertiaCertificate {
        InertiaCertificate::single_block(
            3,
            Self::NUM_PARAMETERS,
            min_singular_value_squared(3),
            |phi, mut k0| {
                let k = [
                    [phi[0] - phi[1], phi[3], phi[4]],
                    [phi[3], phi[1] - phi[2], phi[5]],
                    [phi[4], phi[5], phi[2]],
                ];
                write_mat(&k, k0.rb_mut());
            },
        )
    }
}

/// Checks a joint-space vector of the paper arm.
fn joint(what: &'static str, v: ColRef<'_, f64>) -> Result<[f64; 3], ModelError> {
    check_col(what, v, 3)?;
    Ok(to_array(v))
}

/// Checks `φ ∈ R⁹`.
fn parameters(phi: ColRef<'_, f64>) -> Result<[f64; PaperArm::NUM_PARAMETERS], ModelError> {
    check_col("phi", phi, PaperArm::NUM_PARAMETERS)?;
    Ok(params(phi))
}

/// Scratch of a [`PaperArm`]: the sines and cosines of the last `θ`, reused
/// while the same `θ` (bit for bit) comes back. A controller step evaluates
/// the model six times at one `θ` (three regressors, `M̂`, `M(θ; φ̂̇)`, `Ṁ`),
/// and the 18 sine-cosine pairs were a tenth of the paper arm's step.
#[derive(Debug, Clone)]
pub struct PaperArmWorkspace {
    /// The `θ` of `trig`.
    key: JointKey,
    trig: Trig,
}

impl PaperArmWorkspace {
    /// The trigonometric terms at `θ`, computed unless they are those of the last call.
    fn trig(&mut self, theta: ColRef<'_, f64>) -> Result<Trig, ModelError> {
        let values = joint("theta", theta)?;
        if !self.key.same_as_last(theta) {
            self.trig = Trig::new(values);
        }
        Ok(self.trig)
    }
}

impl Dynamics for PaperArm {
    /// Caches the trigonometric terms of the last `θ` (no heap memory).
    type Workspace = PaperArmWorkspace;

    fn dof(&self) -> usize {
        3
    }

    fn num_parameters(&self) -> usize {
        Self::NUM_PARAMETERS
    }

    fn workspace(&self) -> PaperArmWorkspace {
        PaperArmWorkspace {
            key: JointKey::new(3),
            trig: Trig::default(),
        }
    }

    /// `∂(M(θ;φ) v)/∂φ` in closed form from eq. (68) (E1 corrected).
    fn inertia_regressor(
        &self,
        ws: &mut PaperArmWorkspace,
        theta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let t = ws.trig(theta)?;
        let v = joint("v", v)?;
        check_output("regressor output", &out, 3, Self::NUM_PARAMETERS)?;
        inertia_regressor_of(1.0, t.c2, t.c23, t.c3, v, out);
        Ok(())
    }

    /// `∂(V_m(θ,θ̇;φ) θ̇ + F_d θ̇)/∂φ` in closed form from eq. (68).
    fn nonlinear_regressor(
        &self,
        ws: &mut PaperArmWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let t = ws.trig(theta)?;
        let dq = joint("dtheta", dtheta)?;
        check_output("regressor output", &out, 3, Self::NUM_PARAMETERS)?;
        nonlinear_regressor_of(&t, dq, out);
        Ok(())
    }

    /// `∂(Ṁ(θ,θ̇;φ) v)/∂φ` in closed form from eq. (68) (E1 corrected).
    fn inertia_rate_regressor(
        &self,
        ws: &mut PaperArmWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let t = ws.trig(theta)?;
        let dq = joint("dtheta", dtheta)?;
        let v = joint("v", v)?;
        check_output("regressor output", &out, 3, Self::NUM_PARAMETERS)?;
        let (one, c2, c23, c3) = inertia_rate_factors(&t, dq);
        inertia_regressor_of(one, c2, c23, c3, v, out);
        Ok(())
    }

    fn inertia(
        &self,
        ws: &mut PaperArmWorkspace,
        theta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let t = ws.trig(theta)?;
        let phi = parameters(phi)?;
        check_output("matrix output", &out, 3, 3)?;
        write_mat(&inertia_of(&phi, &t), out);
        Ok(())
    }

    fn nonlinear(
        &self,
        ws: &mut PaperArmWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let t = ws.trig(theta)?;
        let dq = joint("dtheta", dtheta)?;
        let phi = parameters(phi)?;
        check_shape("vector output", out.nrows(), 1, 3, 1)?;
        let n = nonlinear_of(&phi, &t, dq);
        for i in 0..3 {
            out[i] = n[i];
        }
        Ok(())
    }

    fn inertia_rate(
        &self,
        ws: &mut PaperArmWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let t = ws.trig(theta)?;
        let dq = joint("dtheta", dtheta)?;
        let phi = parameters(phi)?;
        check_output("matrix output", &out, 3, 3)?;
        write_mat(&inertia_rate_of(&phi, &t, dq), out);
        Ok(())
    }
}
