//! Redundancy resolution: the right pseudo-inverse `J⁺` (eq. 5), its time
//! derivative, the null-space projector `I − J⁺J`, `J_φ` (eq. 14) and
//! `d/dt(J⁺J)` (eq. 13), with the singularity test of Remark 2.

use crate::KinematicsError;
use faer::{Mat, MatMut, MatRef};
use selfmotion_linalg::check::check_mat;
use selfmotion_linalg::smallest_eigenvalue::SmallestEigenvalue;
use selfmotion_linalg::{cholesky, dense};

/// Preallocated redundancy resolution for an m×n Jacobian (`n > m ≥ 1`):
/// [`Redundancy::update`] takes `(J, J̇)` and computes, without allocating,
/// every matrix of the paper's section 3.
///
/// Shapes: `J`, `J̇` m×n (m/rad, m/(rad·s)); `J⁺`, `d/dt J⁺` n×m;
/// `I − J⁺J`, `J_φ`, `d/dt(J⁺J)` n×n (`J_φ` and `d/dt(J⁺J)` in 1/s).
///
/// ERRATA E7: the paper prints the zero matrices of (11) and (12) as
/// `0_{n×1}` and that of (15) with a wrong size too; the right sizes are
/// `J(I − J⁺J) = 0_{m×n}` (11), `(I − J⁺J)J⁺ = 0_{n×m}` (12) and
/// `J J_φ = 0_{m×n}` (15).
///
/// Before the first successful update the value holds the results for
/// `J = [I_m 0]`, `J̇ = 0`. A failed update leaves the previous results untouched.
///
/// [`Redundancy::update_projection`] skips the two rates that the control law
/// does not use, `d/dt J⁺` and `d/dt(J⁺J)`; their accessors then return `None`
/// until the next [`Redundancy::update`].
#[derive(Debug, Clone)]
pub struct Redundancy {
    jacobian: Mat<f64>,
    jacobian_rate: Mat<f64>,
    sigma_min: f64,
    /// `JJᵀ`, then its Cholesky factor `L` (lower triangle), m×m.
    gram: Mat<f64>,
    /// `λ_min(JJᵀ)` alone (closed-form start up to m = 3).
    smallest: SmallestEigenvalue,
    /// m×m scratch: `J J̇ᵀ`, then `J̇ J⁺`.
    small: Mat<f64>,
    /// m×n scratch: right-hand sides solved with `JJᵀ`.
    solved: Mat<f64>,
    /// `E = (I − J⁺J) J̇ᵀ`, n×m.
    projected_rate_t: Mat<f64>,
    pseudo_inverse: Mat<f64>,
    pseudo_inverse_rate: Mat<f64>,
    null_space_projector: Mat<f64>,
    j_phi: Mat<f64>,
    projection_rate: Mat<f64>,
    /// Whether `pseudo_inverse_rate` and `projection_rate` belong to the last update.
    rates_valid: bool,
}

impl Redundancy {
    /// Buffers for an m×n Jacobian with `n` joints and `m` task coordinates
    /// (the only allocation).
    ///
    /// # Errors
    /// [`KinematicsError::EmptyTask`] if `m = 0`,
    /// [`KinematicsError::NotRedundant`] unless `n > m`.
    pub fn new(n: usize, m: usize) -> Result<Self, KinematicsError> {
        if m == 0 {
            return Err(KinematicsError::EmptyTask);
        }
        if n <= m {
            return Err(KinematicsError::NotRedundant { n, m });
        }
        let mut redundancy = Self {
            jacobian: Mat::zeros(m, n),
            jacobian_rate: Mat::zeros(m, n),
            sigma_min: 0.0,
            gram: Mat::zeros(m, m),
            smallest: SmallestEigenvalue::new(m),
            small: Mat::zeros(m, m),
            solved: Mat::zeros(m, n),
            projected_rate_t: Mat::zeros(n, m),
            pseudo_inverse: Mat::zeros(n, m),
            pseudo_inverse_rate: Mat::zeros(n, m),
            null_space_projector: Mat::zeros(n, n),
            j_phi: Mat::zeros(n, n),
            projection_rate: Mat::zeros(n, n),
            rates_valid: false,
        };
        let selector = Mat::from_fn(m, n, |i, j| if i == j { 1.0 } else { 0.0 });
        redundancy.update(selector.as_ref(), Mat::zeros(m, n).as_ref(), 1.0)?;
        Ok(redundancy)
    }

    /// Number of joints `n`.
    #[must_use]
    pub fn dof(&self) -> usize {
        self.jacobian.ncols()
    }

    /// Number of task coordinates `m`.
    #[must_use]
    pub fn task_dim(&self) -> usize {
        self.jacobian.nrows()
    }

    /// Recomputes every output from the Jacobian `J` (m×n) and its time
    /// derivative `J̇` (m×n), refusing a Jacobian with `σ_min(J) < δ`: what
    /// [`Redundancy::update_projection`] computes, then the two rates.
    ///
    /// With `A = JJᵀ = L Lᵀ` (Cholesky, never an explicit inverse):
    /// - `σ_min(J) = sqrt(λ_min(A))` ([`SmallestEigenvalue`] of the m×m `A`),
    ///   tested against `δ` (Remark 2, ERRATA E7) before any solve, so every
    ///   Cholesky pivot is at least `δ`;
    /// - `J⁺ = Jᵀ A⁻¹` (eq. 5), as the transpose of the solution of `A X = J`;
    /// - `I − J⁺J`;
    /// - `d/dt J⁺ = (I − J⁺J) J̇ᵀ A⁻¹ − J⁺ J̇ J⁺`. Derivation: differentiate
    ///   `J⁺ = Jᵀ A⁻¹` with `d/dt A⁻¹ = −A⁻¹ (J̇Jᵀ + JJ̇ᵀ) A⁻¹`:
    ///   `d/dt J⁺ = J̇ᵀA⁻¹ − J⁺J̇ Jᵀ A⁻¹ − J⁺J J̇ᵀA⁻¹`, and `Jᵀ A⁻¹ = J⁺`;
    /// - `J_φ = (d/dt J⁺) J + J⁺ J̇ J⁺ J` (eq. 14). Substituting the line above,
    ///   the `J⁺J̇J⁺J` terms cancel and `J_φ = (I − J⁺J) J̇ᵀ A⁻¹ J
    ///   = (I − J⁺J)(J⁺J̇)ᵀ`, which is how it is computed (O(n²m));
    /// - `d/dt(J⁺J) = J_φ + J⁺J̇(I − J⁺J)` (eq. 13). Its second term is
    ///   `J_φᵀ` by the form above and the symmetry of `I − J⁺J` (eq. 10), so
    ///   it is computed as `J_φ + J_φᵀ` (symmetric, as the derivative of the
    ///   symmetric `J⁺J` must be).
    ///
    /// `delta` is the bound `δ > 0` of Remark 2 (same units as `J`).
    ///
    /// # Errors
    /// [`KinematicsError::InvalidBound`] unless `δ` is finite and > 0;
    /// [`KinematicsError::Argument`] for wrong sizes or non-finite entries (or
    /// if the smallest eigenvalue of `JJᵀ` does not converge);
    /// [`KinematicsError::Singular`] naming `σ_min(J)` and `δ` when
    /// `σ_min(J) < δ`. On error nothing is changed.
    pub fn update(
        &mut self,
        J: MatRef<'_, f64>,
        Jdot: MatRef<'_, f64>,
        delta: f64,
    ) -> Result<(), KinematicsError> {
        self.update_projection(J, Jdot, delta)?;
        self.compute_rates();
        Ok(())
    }

    /// [`Redundancy::update`] without the two rates `d/dt J⁺` and `d/dt(J⁺J)`:
    /// `σ_min(J)`, `J⁺`, `I − J⁺J` and `J_φ`, which is what the null-space law
    /// (54) needs (the controller's call; on the paper arm it saves a fifth
    /// of the update). The rates' accessors return `None` until the next
    /// [`Redundancy::update`].
    ///
    /// # Errors
    /// As [`Redundancy::update`]; on error nothing is changed.
    pub fn update_projection(
        &mut self,
        J: MatRef<'_, f64>,
        Jdot: MatRef<'_, f64>,
        delta: f64,
    ) -> Result<(), KinematicsError> {
        if !(delta.is_finite() && delta > 0.0) {
            return Err(KinematicsError::InvalidBound(delta));
        }
        let (m, n) = (self.task_dim(), self.dof());
        check_mat("J", J, m, n)?;
        check_mat("Jdot", Jdot, m, n)?;

        // Singularity test on A = JJᵀ, before anything is overwritten but A.
        product(self.gram.as_mut(), false, J, J.transpose(), 1.0);
        let lambda_min = self.smallest.compute(self.gram.as_ref())?;
        let sigma_min = lambda_min.max(0.0).sqrt();
        if sigma_min < delta {
            return Err(KinematicsError::Singular { sigma_min, delta });
        }
        cholesky::factor_in_place(self.gram.as_mut())?;
        self.sigma_min = sigma_min;
        dense::copy(self.jacobian.as_mut(), J)?;
        dense::copy(self.jacobian_rate.as_mut(), Jdot)?;
        let (J, Jdot, L) = (
            self.jacobian.as_ref(),
            self.jacobian_rate.as_ref(),
            self.gram.as_ref(),
        );

        // J⁺ = (A⁻¹ J)ᵀ, eq. (5).
        dense::copy(self.solved.as_mut(), J)?;
        cholesky::solve_in_place(L, self.solved.as_mut())?;
        dense::copy(self.pseudo_inverse.as_mut(), self.solved.transpose())?;
        let pinv = self.pseudo_inverse.as_ref();

        // I − J⁺J.
        let mut projector = self.null_space_projector.as_mut();
        projector.fill(0.0);
        for i in 0..n {
            projector[(i, i)] = 1.0;
        }
        product(projector, true, pinv, J, -1.0);

        // E = (I − J⁺J) J̇ᵀ = J̇ᵀ − J⁺ (J J̇ᵀ), n×m.
        product(self.small.as_mut(), false, J, Jdot.transpose(), 1.0);
        dense::copy(self.projected_rate_t.as_mut(), Jdot.transpose())?;
        product(
            self.projected_rate_t.as_mut(),
            true,
            pinv,
            self.small.as_ref(),
            -1.0,
        );
        let e = self.projected_rate_t.as_ref();

        // J_φ = E A⁻¹ J = E J⁺ᵀ, eq. (14).
        product(self.j_phi.as_mut(), false, e, pinv.transpose(), 1.0);
        self.rates_valid = false;
        Ok(())
    }

    /// The Jacobian `J` of the last successful update (m×n).
    #[must_use]
    pub fn jacobian(&self) -> MatRef<'_, f64> {
        self.jacobian.as_ref()
    }

    /// The Jacobian rate `J̇` of the last successful update (m×n).
    #[must_use]
    pub fn jacobian_rate(&self) -> MatRef<'_, f64> {
        self.jacobian_rate.as_ref()
    }

    /// The smallest singular value `σ_min(J) = sqrt(λ_min(JJᵀ))`, Remark 2.
    #[must_use]
    pub fn sigma_min(&self) -> f64 {
        self.sigma_min
    }

    /// The right pseudo-inverse `J⁺ = Jᵀ(JJᵀ)⁻¹`, eq. (5) (n×m); `J J⁺ = I_m` (eq. 6).
    #[must_use]
    pub fn pseudo_inverse(&self) -> MatRef<'_, f64> {
        self.pseudo_inverse.as_ref()
    }

    /// The time derivative `d/dt J⁺ = (I − J⁺J) J̇ᵀ (JJᵀ)⁻¹ − J⁺ J̇ J⁺` (n×m),
    /// the `J̇⁺` of eq. (14); `None` after [`Redundancy::update_projection`].
    #[must_use]
    pub fn pseudo_inverse_rate(&self) -> Option<MatRef<'_, f64>> {
        self.rates_valid.then(|| self.pseudo_inverse_rate.as_ref())
    }

    /// The null-space projector `I_n − J⁺J` (n×n), symmetric and idempotent
    /// (eqs. 9, 10), with `J(I − J⁺J) = 0_{m×n}` (eq. 11).
    #[must_use]
    pub fn null_space_projector(&self) -> MatRef<'_, f64> {
        self.null_space_projector.as_ref()
    }

    /// The auxiliary matrix `J_φ = J̇⁺ J + J⁺ J̇ J⁺ J`, eq. (14) (n×n, 1/s);
    /// `J J_φ = 0_{m×n}` (eq. 15) and `(I − J⁺J) J_φ = J_φ` (eq. 16).
    #[must_use]
    pub fn j_phi(&self) -> MatRef<'_, f64> {
        self.j_phi.as_ref()
    }

    /// The time derivative `d/dt(J⁺J) = J_φ + J⁺J̇(I − J⁺J)`, eq. (13) (n×n,
    /// 1/s); `None` after [`Redundancy::update_projection`].
    #[must_use]
    pub fn projection_rate(&self) -> Option<MatRef<'_, f64>> {
        self.rates_valid.then(|| self.projection_rate.as_ref())
    }

    /// `d/dt(J⁺J) = J_φ + J_φᵀ` and `d/dt J⁺ = E A⁻¹ − J⁺ (J̇ J⁺)` from the
    /// last update's `J⁺`, `J̇`, `J_φ` and `E = (I − J⁺J) J̇ᵀ` (derivations in
    /// [`Redundancy::update`]). `A⁻¹ = (JJᵀ)⁻¹` is formed as `J⁺ᵀJ⁺` (m×m,
    /// from `J⁺ = JᵀA⁻¹`; O(nm²), no solve), so nothing here can fail.
    fn compute_rates(&mut self) {
        let n = self.dof();
        for j in 0..n {
            for i in 0..n {
                self.projection_rate[(i, j)] = self.j_phi[(i, j)] + self.j_phi[(j, i)];
            }
        }
        let pinv = self.pseudo_inverse.as_ref();
        product(self.small.as_mut(), false, pinv.transpose(), pinv, 1.0);
        product(
            self.pseudo_inverse_rate.as_mut(),
            false,
            self.projected_rate_t.as_ref(),
            self.small.as_ref(),
            1.0,
        );
        product(
            self.small.as_mut(),
            false,
            self.jacobian_rate.as_ref(),
            pinv,
            1.0,
        );
        product(
            self.pseudo_inverse_rate.as_mut(),
            true,
            pinv,
            self.small.as_ref(),
            -1.0,
        );
        self.rates_valid = true;
    }
}

/// `out ← out + α a b` if `accumulate`, else `out ← α a b`, by faer's
/// product (its small-size kernels beat the former triple loop over
/// bounds-checked entries: 7-link controller step 96.0k against 89.9k
/// instructions, paper arm 29.4k against 29.1k).
fn product(
    out: MatMut<'_, f64>,
    accumulate: bool,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    alpha: f64,
) {
    let accum = if accumulate {
        faer::Accum::Add
    } else {
        faer::Accum::Replace
    };
    faer::linalg::matmul::matmul(out, accum, a, b, alpha, faer::Par::Seq);
}
