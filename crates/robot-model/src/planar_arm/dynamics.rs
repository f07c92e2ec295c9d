//! The evaluations of [`Dynamics`] for a planar arm: `M`, `N`, `Ṁ` and the
//! regressors of eq. (3), in closed form.

use super::pairs::{coriolis_pairs, inertia_pairs, inertia_rate_pairs};
use super::{PlanarArm, Plane};
use crate::JointKey;
use crate::absolute_angles::{congruence, prefix_sum, suffix_sum, suffix_sum_columns};
use crate::dynamics::check_output;
use crate::{Dynamics, ModelError};
use faer::reborrow::ReborrowMut;
use faer::{ColMut, ColRef, Mat, MatMut};
use selfmotion_linalg::check::{check_col, check_shape};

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

impl PlanarArm {
    /// Gravity acceleration of the plane (0 when horizontal).
    fn gravity(&self) -> f64 {
        match self.plane {
            Plane::Horizontal => 0.0,
            Plane::Vertical { gravity } => gravity,
        }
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
        check_output("regressor output", &out, self.dof(), p)?;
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
        check_output("regressor output", &out, self.dof(), p)?;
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
        check_output("regressor output", &out, self.dof(), p)?;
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
        check_output("matrix output", &out, self.dof(), n)?;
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
        check_output("matrix output", &out, self.dof(), n)?;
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
