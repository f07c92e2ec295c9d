//! A general planar arm of `n ≥ 2` revolute joints, in closed form.
//!
//! The derivation and the parameter order are in the docs of [`PlanarArm`].

use crate::JointKey;
use crate::absolute_angles::{
    congruence, min_singular_value_squared, prefix_sum, suffix_sum, suffix_sum_columns,
};
use crate::{Dynamics, InertiaCertificate, ModelError};
use faer::reborrow::ReborrowMut;
use faer::{Col, ColMut, ColRef, Mat, MatMut};
use selfmotion_linalg::check::{check_col, check_shape};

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

/// Scratch memory of a [`PlanarArm`]: absolute angles, their cosines and
/// sines, absolute rates and an n×n matrix. The cosines and sines of the last
/// `θ` are reused while the same `θ` (bit for bit) comes back: a controller
/// step evaluates the model six times at one `θ`.
#[derive(Debug, Clone)]
pub struct PlanarArmWorkspace {
    /// The `θ` of `cos_q` and `sin_q`.
    key: JointKey,
    cos_q: Vec<f64>,
    sin_q: Vec<f64>,
    omega: Vec<f64>,
    u: Vec<f64>,
    x: Mat<f64>,
}

impl PlanarLink {
    /// Checks the link is physical: length > 0, mass > 0, inertia ≥ 0,
    /// friction ≥ 0, all finite.
    fn validate(&self, link: usize) -> Result<(), ModelError> {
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

    /// The base parameters `φ` (length `p`, order of [`PlanarArm`])
    /// of the physical links: `a_j = I_j + m_j c_j² + l_j² Σ_{i>j} m_i`,
    /// `b_j = m_j c_j + l_j Σ_{i>j} m_i`, `f_j`.
    #[must_use]
    pub fn parameters(&self) -> Col<f64> {
        let n = self.links.len();
        let mut phi = Col::<f64>::zeros(self.num_parameters());
        let mut outer_mass = 0.0; // Σ_{i>j} m_i
        for j in (0..n).rev() {
            let PlanarLink {
                length: l,
                mass: m,
                com: c,
                inertia,
                friction,
            } = self.links[j];
            phi[j] = inertia + m * c * c + l * l * outer_mass;
            if let Some(b) = self.b_index(j) {
                phi[b] = m * c + l * outer_mass;
            }
            phi[self.friction_index(j)] = friction;
            outer_mass += m;
        }
        phi
    }

    /// Certificate that `M(θ;φ) ⪰ σ_min(T)² λ_min(K₀(φ)) I` for every `θ`
    /// whenever `λ_min(K₀(φ)) ≥ 0`, with `K₀ = K` at all relative angles zero
    /// (`K₀_jj = a_j`, `K₀_jk = D_jk`), linear in `φ`.
    ///
    /// Proof: with `U = diag(e^{i q_j})` (unitary), `K(q) = Re(U* K₀ U)`, so for
    /// real `ω`, `ωᵀ K ω = (Uω)* K₀ (Uω) ≥ λ_min(K₀) |Uω|² = λ_min(K₀) |ω|²`.
    /// With `ω = Tθ̇` and `|Tθ̇|² ≥ σ_min(T)² |θ̇|²`, `θ̇ᵀ M θ̇ ≥ σ_min(T)² λ_min(K₀) |θ̇|²`
    /// when `λ_min(K₀) ≥ 0`. The bound on `K` is tight (`K = K₀` at θ = 0), and
    /// since `M(0) = Tᵀ K₀ T` is congruent to `K₀`, `K₀ ≻ 0` is also necessary
    /// for `M(θ) ≻ 0` at every `θ`. `scale = σ_min(T)² = 1/(4 cos²(π/(2n+1)))`.
    #[must_use]
    pub fn inertia_certificate(&self) -> InertiaCertificate {
        let n = self.dof();
        InertiaCertificate::single_block(
            n,
            self.num_parameters(),
            min_singular_value_squared(n),
            |phi, mut k0| {
                self.fill_pairs(phi, |_, _| (1.0, 1.0), k0.rb_mut());
                for j in 0..n {
                    k0[(j, j)] = phi[j];
                }
            },
        )
    }

    /// Column of `b_k` in `φ` (`None` for `b_1` of a horizontal arm).
    fn b_index(&self, k: usize) -> Option<usize> {
        let n = self.links.len();
        match self.plane {
            Plane::Horizontal => (k > 0).then(|| n + k - 1),
            Plane::Vertical { .. } => Some(n + k),
        }
    }

    /// Column of `f_j` in `φ`.
    fn friction_index(&self, j: usize) -> usize {
        self.num_parameters() - self.links.len() + j
    }

    /// `b_k` read from `φ` (0 for `b_1` of a horizontal arm, where it never enters).
    fn b(&self, phi: &(impl std::ops::Index<usize, Output = f64> + ?Sized), k: usize) -> f64 {
        self.b_index(k).map_or(0.0, |i| phi[i])
    }

    /// Writes the off-diagonal entries `X_jk = D_jk A_jk`, `X_kj = D_jk B_jk`
    /// (j < k, `D_jk = l_j b_k`) of a matrix for parameters `φ`; leaves the diagonal.
    fn fill_pairs(
        &self,
        phi: &(impl std::ops::Index<usize, Output = f64> + ?Sized),
        coefficients: impl Fn(usize, usize) -> (f64, f64),
        mut x: MatMut<'_, f64>,
    ) {
        for k in 1..self.links.len() {
            let b = self.b(phi, k);
            for j in 0..k {
                let (a_jk, b_jk) = coefficients(j, k);
                let d = self.lengths[j] * b;
                x[(j, k)] = d * a_jk;
                x[(k, j)] = d * b_jk;
            }
        }
    }

    /// Adds `∂(X u)/∂b_k` to column `b_k` of `out` for each `k ≥ 1`, where `X`
    /// is the pair matrix of [`Self::fill_pairs`]: row j < k gets
    /// `l_j A_jk u_k`, row k gets `Σ_{j<k} l_j B_jk u_j`.
    fn add_pair_regressor(
        &self,
        coefficients: impl Fn(usize, usize) -> (f64, f64),
        u: &[f64],
        mut out: MatMut<'_, f64>,
    ) {
        for k in 1..self.links.len() {
            let Some(col) = self.b_index(k) else { continue };
            let mut row_k = 0.0;
            for j in 0..k {
                let (a_jk, b_jk) = coefficients(j, k);
                let l = self.lengths[j];
                out[(j, col)] += l * a_jk * u[k];
                row_k += l * b_jk * u[j];
            }
            out[(k, col)] += row_k;
        }
    }

    /// Gravity acceleration of the plane (0 when horizontal).
    fn gravity(&self) -> f64 {
        match self.plane {
            Plane::Horizontal => 0.0,
            Plane::Vertical { gravity } => gravity,
        }
    }

    /// Checks an n×`cols` output buffer named `what`.
    fn check_out(
        &self,
        what: &'static str,
        out: &MatMut<'_, f64>,
        cols: usize,
    ) -> Result<(), ModelError> {
        Ok(check_shape(
            what,
            out.nrows(),
            out.ncols(),
            self.dof(),
            cols,
        )?)
    }
}

impl PlanarArmWorkspace {
    /// Stores `q = Tθ` (as cos, sin; kept if `θ` is the last one) and, if
    /// given, `ω = Tθ̇`.
    fn load(&mut self, theta: ColRef<'_, f64>, dtheta: Option<ColRef<'_, f64>>) {
        if !self.key.same_as_last(theta) {
            prefix_sum(theta, &mut self.u);
            for (j, q) in self.u.iter().enumerate() {
                (self.sin_q[j], self.cos_q[j]) = q.sin_cos();
            }
        }
        if let Some(dtheta) = dtheta {
            prefix_sum(dtheta, &mut self.omega);
        }
    }
}

/// `(cos(q_k − q_j), same)`: the pair coefficients of `K`.
fn inertia_pairs<'a>(c: &'a [f64], s: &'a [f64]) -> impl Fn(usize, usize) -> (f64, f64) + 'a {
    move |j, k| {
        let cjk = c[k] * c[j] + s[k] * s[j];
        (cjk, cjk)
    }
}

/// `(−sin(q_k − q_j)(ω_k − ω_j), same)`: the pair coefficients of `K̇`.
fn inertia_rate_pairs<'a>(
    c: &'a [f64],
    s: &'a [f64],
    w: &'a [f64],
) -> impl Fn(usize, usize) -> (f64, f64) + 'a {
    move |j, k| {
        let r = -(s[k] * c[j] - c[k] * s[j]) * (w[k] - w[j]);
        (r, r)
    }
}

/// `(−sin(q_k − q_j), +sin(q_k − q_j))`: the pair coefficients of the matrix
/// `E` with `c = E ω²` (centripetal and Coriolis forces in `q`).
fn coriolis_pairs<'a>(c: &'a [f64], s: &'a [f64]) -> impl Fn(usize, usize) -> (f64, f64) + 'a {
    move |j, k| {
        let sjk = s[k] * c[j] - c[k] * s[j];
        (-sjk, sjk)
    }
}

impl Dynamics for PlanarArm {
    type Workspace = PlanarArmWorkspace;

    fn dof(&self) -> usize {
        self.links.len()
    }

    fn num_parameters(&self) -> usize {
        match self.plane {
            Plane::Horizontal => 3 * self.dof() - 1,
            Plane::Vertical { .. } => 3 * self.dof(),
        }
    }

    fn workspace(&self) -> PlanarArmWorkspace {
        let n = self.dof();
        PlanarArmWorkspace {
            key: JointKey::new(n),
            cos_q: vec![0.0; n],
            sin_q: vec![0.0; n],
            omega: vec![0.0; n],
            u: vec![0.0; n],
            x: Mat::zeros(n, n),
        }
    }

    /// `Y_M(θ, v) = Tᵀ ∂(K T v)/∂φ`: column `a_j` is `Tᵀ e_j (Tv)_j`, column
    /// `b_k` from the pair terms `D_jk cos(q_k − q_j)`; friction columns zero.
    fn inertia_regressor(
        &self,
        ws: &mut PlanarArmWorkspace,
        theta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let (n, p) = (self.dof(), self.num_parameters());
        check_col("theta", theta, n)?;
        check_col("v", v, n)?;
        self.check_out("regressor output", &out, p)?;
        ws.load(theta, None);
        out.fill(0.0);
        prefix_sum(v, &mut ws.u);
        for j in 0..n {
            out[(j, j)] = ws.u[j];
        }
        self.add_pair_regressor(inertia_pairs(&ws.cos_q, &ws.sin_q), &ws.u, out.rb_mut());
        suffix_sum_columns(out, 0..p - n);
        Ok(())
    }

    /// `Y_N(θ, θ̇) = Tᵀ ∂(E ω² + G)/∂φ + ∂(F θ̇)/∂φ` with `E ω² = c` the
    /// centripetal-Coriolis vector and `G_j = g b_j cos q_j` of [`PlanarArm`].
    fn nonlinear_regressor(
        &self,
        ws: &mut PlanarArmWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let (n, p) = (self.dof(), self.num_parameters());
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        self.check_out("regressor output", &out, p)?;
        ws.load(theta, Some(dtheta));
        out.fill(0.0);
        for (o, w) in ws.u.iter_mut().zip(&ws.omega) {
            *o = w * w;
        }
        self.add_pair_regressor(coriolis_pairs(&ws.cos_q, &ws.sin_q), &ws.u, out.rb_mut());
        let g = self.gravity();
        for j in 0..n {
            if let Some(col) = self.b_index(j).filter(|_| g != 0.0) {
                out[(j, col)] += g * ws.cos_q[j];
            }
        }
        suffix_sum_columns(out.rb_mut(), 0..p - n);
        for j in 0..n {
            out[(j, self.friction_index(j))] = dtheta[j];
        }
        Ok(())
    }

    /// `Y_Ṁ(θ, θ̇, v) = Tᵀ ∂(K̇ T v)/∂φ`, pair terms `−D_jk sin(q_k − q_j)(ω_k − ω_j)`.
    fn inertia_rate_regressor(
        &self,
        ws: &mut PlanarArmWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let (n, p) = (self.dof(), self.num_parameters());
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        check_col("v", v, n)?;
        self.check_out("regressor output", &out, p)?;
        ws.load(theta, Some(dtheta));
        out.fill(0.0);
        prefix_sum(v, &mut ws.u);
        let pairs = inertia_rate_pairs(&ws.cos_q, &ws.sin_q, &ws.omega);
        self.add_pair_regressor(pairs, &ws.u, out.rb_mut());
        suffix_sum_columns(out, 0..p - n);
        Ok(())
    }

    /// `M(θ;φ) = Tᵀ K(θ;φ) T`.
    fn inertia(
        &self,
        ws: &mut PlanarArmWorkspace,
        theta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("phi", phi, self.num_parameters())?;
        self.check_out("matrix output", &out, n)?;
        ws.load(theta, None);
        self.fill_pairs(&phi, inertia_pairs(&ws.cos_q, &ws.sin_q), out.rb_mut());
        for j in 0..n {
            out[(j, j)] = phi[j];
        }
        congruence(out);
        Ok(())
    }

    /// `N(θ,θ̇;φ) = Tᵀ (E ω² + G) + F θ̇`.
    fn nonlinear(
        &self,
        ws: &mut PlanarArmWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        check_col("phi", phi, self.num_parameters())?;
        check_shape("vector output", out.nrows(), 1, n, 1)?;
        ws.load(theta, Some(dtheta));
        let e = &mut ws.x;
        self.fill_pairs(&phi, coriolis_pairs(&ws.cos_q, &ws.sin_q), e.as_mut());
        let g = self.gravity();
        for j in 0..n {
            let mut acc = g * self.b(&phi, j) * ws.cos_q[j];
            for k in (0..n).filter(|&k| k != j) {
                acc += e[(j, k)] * ws.omega[k] * ws.omega[k];
            }
            out[j] = acc;
        }
        suffix_sum(out.rb_mut());
        for j in 0..n {
            out[j] += phi[self.friction_index(j)] * dtheta[j];
        }
        Ok(())
    }

    /// `Ṁ(θ,θ̇;φ) = Tᵀ K̇(θ,θ̇;φ) T` (`K̇` has a zero diagonal).
    fn inertia_rate(
        &self,
        ws: &mut PlanarArmWorkspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let n = self.dof();
        check_col("theta", theta, n)?;
        check_col("dtheta", dtheta, n)?;
        check_col("phi", phi, self.num_parameters())?;
        self.check_out("matrix output", &out, n)?;
        ws.load(theta, Some(dtheta));
        let pairs = inertia_rate_pairs(&ws.cos_q, &ws.sin_q, &ws.omega);
        self.fill_pairs(&phi, pairs, out.rb_mut());
        for j in 0..n {
            out[(j, j)] = 0.0;
        }
        congruence(out);
        Ok(())
    }
}
