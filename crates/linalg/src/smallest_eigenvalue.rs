//! The smallest eigenvalue of a small dense symmetric matrix, without the rest
//! of the spectrum: Householder reduction to tridiagonal form, then Laguerre's
//! iteration on the tridiagonal's characteristic polynomial, safeguarded by
//! Sturm counts. On caller-owned buffers and without allocation.
//!
//! The controller's diagnostic `λ_min(M̂)` and the singularity test
//! `σ_min(J)² = λ_min(JJᵀ)` (Remark 2) need this one number at every step. A
//! full eigen-decomposition costs several times more at n = 7 (measured in
//! `benches/symmetric_eigen.rs`).
//!
//! **Method.** (1) `n − 2` Householder reflections `H = I − τ v vᵀ` reduce
//! `A` to a symmetric tridiagonal `T = Qᵀ A Q` (diagonal `d`, off-diagonal
//! `e`) with the same eigenvalues; only `T` is kept. (2) With the pivots
//! `q_i(x) = d_i − x − e_{i−1}² / q_{i−1}(x)` of the `LDLᵀ` factorization of
//! `T − xI`, `det(T − xI) = Π q_i` and, by Sylvester's law of inertia, the
//! number of negative pivots is the number of eigenvalues below `x` (the
//! Sturm count). The pivots' first and second derivatives in `x` follow the
//! same recurrence and give `p'/p` and `p''/p` of `p = det(T − xI)` in ratio
//! form, free of overflow. (3) Laguerre's iteration for a polynomial with
//! real roots, started left of every eigenvalue (at Gershgorin's lower
//! bound, or at 0 if a Sturm count there shows the matrix is positive
//! semi-definite; for k ≤ 3 just left of the closed-form root of the
//! characteristic polynomial), increases monotonically to the smallest one and converges
//! cubically. Every iterate is checked by its Sturm count: a count of zero
//! raises the lower end of a bracket `[lo, hi] ∋ λ_min`, a positive count
//! lowers the upper end, and a step that would leave the bracket is replaced
//! by bisection; a step below the tolerance from the right, or one from the
//! left that would pass `hi` (only rounding can cause that), is replaced by
//! the test point `hi − 2 ε ‖T‖_∞`; and a step from the left more than half
//! the previous one (Laguerre converges only linearly to a multiple
//! eigenvalue) is replaced by the bracket's midpoint. The iteration stops when a step from the
//! left is below `32 ε ‖T‖_∞` (its endpoint is then within rounding of
//! λ_min) or the bracket is `4 ε ‖T‖_∞` narrow.
//!
//! **Accuracy.** The Householder reduction is backward stable and the Sturm
//! recurrence is backward stable in `T` (Kahan), so the result is within a
//! small multiple of `ε ‖A‖` of `λ_min(A)` (absolute, like
//! [`eigen_in_place`](crate::symmetric_eigen::eigen_in_place)); the tests
//! check `1e-12 ‖A‖_F` against faer's decomposition.
//!
//! ```
//! use faer::mat;
//! use selfmotion_linalg::smallest_eigenvalue::SmallestEigenvalue;
//!
//! let a = mat![[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 2.0]];
//! let mut solver = SmallestEigenvalue::new(3);
//! let lambda = solver.compute(a.as_ref()).unwrap();
//! assert!((lambda - (2.0 - 2f64.sqrt())).abs() < 1e-14);
//! ```

use crate::LinalgError;
use crate::check::check_shape;
use crate::symmetric_eigen::{lower_triangle_largest, power_of_two_scale};
use faer::MatRef;

/// Iteration bound of the safeguarded Laguerre iteration: twice the roughly
/// 50 halvings that take the initial bracket (at most `2‖T‖_∞` wide) to the
/// tolerance `4 ε ‖T‖_∞`, which slow Laguerre progress falls back to; not
/// reached in the tests (at most 52 iterations, 50×50 with a 25-fold λ_min).
pub const MAX_ITERATIONS: usize = 200;

/// Buffers for the smallest eigenvalue of `dim`×`dim` symmetric matrices.
#[derive(Debug, Clone)]
pub struct SmallestEigenvalue {
    /// The matrix being reduced, column-major `dim × dim` (entry `(i, j)` at
    /// `j·dim + i`), so that the reduction runs on column slices.
    work: Vec<f64>,
    diagonal: Vec<f64>,
    off_diagonal: Vec<f64>,
    reflector: Vec<f64>,
    product: Vec<f64>,
}

impl SmallestEigenvalue {
    /// Buffers for `dim`×`dim` matrices.
    #[must_use]
    pub fn new(dim: usize) -> Self {
        Self {
            work: vec![0.0; dim * dim],
            diagonal: vec![0.0; dim],
            off_diagonal: vec![0.0; dim],
            reflector: vec![0.0; dim],
            product: vec![0.0; dim],
        }
    }

    /// The dimension the buffers were made for.
    #[must_use]
    pub fn dim(&self) -> usize {
        self.diagonal.len()
    }

    /// `λ_min(a)` of the symmetric `a` (only its lower triangle is read), in
    /// the units of `a`; accurate to a small multiple of `ε ‖a‖` ([module
    /// docs](self)).
    ///
    /// # Errors
    /// [`LinalgError::Dimension`] if `a` is not `dim`×`dim` or `dim = 0`;
    /// [`LinalgError::NonFinite`] for a NaN or infinity in the lower triangle;
    /// [`LinalgError::NoConvergence`] after [`MAX_ITERATIONS`] (not observed).
    pub fn compute(&mut self, a: MatRef<'_, f64>) -> Result<f64, LinalgError> {
        let k = self.dim();
        if k == 0 {
            return Err(LinalgError::Dimension {
                what: "symmetric matrix (buffers made for dim = 0)",
                expected_rows: 1,
                expected_cols: 1,
                rows: a.nrows(),
                cols: a.ncols(),
            });
        }
        check_shape("symmetric matrix", a.nrows(), a.ncols(), k, k)?;
        let unscale = self.load(a)?;
        self.tridiagonalize();
        Ok(self.tridiagonal_minimum()? * unscale)
    }

    /// Copies the lower triangle of `a` into both triangles of the work
    /// matrix, checking finiteness, rescaled by a power of two if extreme;
    /// returns the factor that restores the eigenvalues.
    fn load(&mut self, a: MatRef<'_, f64>) -> Result<f64, LinalgError> {
        let k = self.dim();
        let largest = lower_triangle_largest(k, |i, j| a[(i, j)])?;
        let (scale, unscale) = power_of_two_scale(largest).unwrap_or((1.0, 1.0));
        for j in 0..k {
            for i in j..k {
                let value = a[(i, j)] * scale;
                self.work[j * k + i] = value;
                self.work[i * k + j] = value;
            }
        }
        Ok(unscale)
    }

    /// Householder reduction of the work matrix to tridiagonal form: the
    /// diagonal into `diagonal`, the sub-diagonal into `off_diagonal[..k−1]`.
    fn tridiagonalize(&mut self) {
        let k = self.dim();
        let w = &mut self.work;
        let (v, p) = (&mut self.reflector, &mut self.product);
        for j in 0..k.saturating_sub(2) {
            // x = w[j+1.., j]; H x = α e₁ with α = −sign(x₀) ‖x‖.
            let x = &w[j * k + j + 1..(j + 1) * k];
            let sigma = x.iter().fold(0.0_f64, |m, xi| m.max(xi.abs()));
            if sigma == 0.0 {
                self.off_diagonal[j] = 0.0;
                continue;
            }
            let sum: f64 = x.iter().map(|xi| (xi / sigma) * (xi / sigma)).sum();
            let norm = sigma * sum.sqrt();
            let x0 = x[0];
            let alpha = if x0 > 0.0 { -norm } else { norm };
            // v = x − α e₁, τ = 2 / vᵀv = 1 / (‖x‖ (‖x‖ + |x₀|)).
            let v = &mut v[j + 1..k];
            v.copy_from_slice(x);
            v[0] -= alpha;
            let tau = 1.0 / (norm * (norm + x0.abs()));
            // p = τ A₂₂ v (by columns), K = (τ/2) vᵀ p, q = p − K v,
            // A₂₂ −= v qᵀ + q vᵀ.
            let p = &mut p[j + 1..k];
            p.fill(0.0);
            for (c, &vc) in v.iter().enumerate() {
                let column = &w[(j + 1 + c) * k + j + 1..(j + 2 + c) * k];
                for (pr, &a) in p.iter_mut().zip(column) {
                    *pr += a * vc;
                }
            }
            let mut kappa = 0.0;
            for (pr, &vr) in p.iter_mut().zip(v.iter()) {
                *pr *= tau;
                kappa += vr * *pr;
            }
            kappa *= 0.5 * tau;
            for (pr, &vr) in p.iter_mut().zip(v.iter()) {
                *pr -= kappa * vr;
            }
            for (c, (&vc, &pc)) in v.iter().zip(p.iter()).enumerate() {
                let column = &mut w[(j + 1 + c) * k + j + 1..(j + 2 + c) * k];
                for ((a, &vr), &pr) in column.iter_mut().zip(v.iter()).zip(p.iter()) {
                    *a -= vr * pc + pr * vc;
                }
            }
            self.off_diagonal[j] = alpha;
        }
        for i in 0..k {
            self.diagonal[i] = w[i * k + i];
        }
        if k >= 2 {
            self.off_diagonal[k - 2] = w[(k - 2) * k + k - 1];
        }
    }

    /// The smallest eigenvalue of the tridiagonal (`diagonal`, `off_diagonal`)
    /// by safeguarded Laguerre from Gershgorin's lower bound.
    fn tridiagonal_minimum(&self) -> Result<f64, LinalgError> {
        let k = self.dim();
        let (d, e) = (&self.diagonal, &self.off_diagonal);
        if k == 1 {
            return Ok(d[0]);
        }
        let off = |i: usize| if i < k - 1 { e[i].abs() } else { 0.0 };
        let mut lo = f64::INFINITY;
        let mut hi = f64::INFINITY;
        let mut norm = 0.0_f64;
        let mut largest_e2 = 0.0_f64;
        for i in 0..k {
            let radius = off(i) + if i > 0 { off(i - 1) } else { 0.0 };
            lo = lo.min(d[i] - radius);
            hi = hi.min(d[i]);
            norm = norm.max(d[i].abs() + radius);
            largest_e2 = largest_e2.max(off(i) * off(i));
        }
        if norm == 0.0 {
            return Ok(0.0);
        }
        let tolerance = 4.0 * f64::EPSILON * norm;
        let pivmin = f64::MIN_POSITIVE * largest_e2.max(1.0);
        let degree = k as f64;
        // For k ≤ 3 the closed form of the characteristic polynomial's
        // smallest root (accurate to a few tolerances), moved left by four,
        // is a start just left of λ_min: two evaluations instead of about
        // five on an estimated inertia. The Sturm count of the first
        // evaluation checks it like any other iterate.
        let closed_form_start = closed_form_minimum(d, e)
            .map(|estimate| estimate - 4.0 * tolerance)
            .filter(|&start| start > lo && start < hi);
        // Otherwise zero splits the Gershgorin interval for the matrices met
        // most (an estimated inertia, a Gram matrix: positive definite, often
        // with λ_min ≪ ‖T‖): one Sturm count there moves an end of the
        // bracket (a closed-form start needs no such count: its own
        // evaluation moves one).
        if closed_form_start.is_none() && lo < 0.0 && 0.0 < hi {
            let mut q = 1.0;
            let mut count = 0;
            for i in 0..k {
                q = if i == 0 {
                    d[0]
                } else {
                    d[i] - e[i - 1] * e[i - 1] / q
                };
                if q.abs() < pivmin {
                    q = -pivmin;
                }
                if q < 0.0 {
                    count += 1;
                }
            }
            if count == 0 {
                lo = 0.0;
            } else {
                hi = 0.0;
            }
        }
        let mut x = closed_form_start.unwrap_or(lo);
        // The previous Laguerre step from the left: near a multiple λ_min
        // Laguerre converges only linearly (by a factor that tends to 1 as
        // the dimension grows), which shows as a step more than half the
        // previous one; the next point is then the bracket's midpoint, so
        // that slow progress still halves the bracket.
        let mut last_step = f64::INFINITY;
        for _ in 0..MAX_ITERATIONS {
            // Pivots q, q', q'' and the sums Σ q'/q, Σ (q'/q)², Σ q''/q; one
            // division per pivot (`inv = 1/q` serves the sums and the next
            // pivot).
            let (mut inv, mut dq, mut ddq) = (0.0_f64, 0.0_f64, 0.0_f64);
            let (mut count, mut g, mut s2, mut t) = (0usize, 0.0, 0.0, 0.0);
            for i in 0..k {
                let (q, ndq, nddq) = if i == 0 {
                    (d[0] - x, -1.0, 0.0)
                } else {
                    // q_i = d_i − x − e²/q_{i−1}, differentiated twice in x.
                    let e2 = e[i - 1] * e[i - 1];
                    let ratio = e2 * inv * inv;
                    (
                        d[i] - x - e2 * inv,
                        -1.0 + ratio * dq,
                        ratio * (ddq - 2.0 * dq * dq * inv),
                    )
                };
                let q = if q.abs() < pivmin { -pivmin } else { q };
                if q < 0.0 {
                    count += 1;
                }
                inv = 1.0 / q;
                dq = ndq;
                ddq = nddq;
                let r = dq * inv;
                g += r;
                s2 += r * r;
                t += ddq * inv;
            }
            if count == 0 {
                lo = x;
            } else {
                hi = x;
            }
            if hi - lo <= tolerance {
                return Ok(0.5 * (lo + hi));
            }
            // Laguerre: x − n / (G ± sqrt((n − 1)(n H − G²))), H = −(p''/p − G²).
            let h = s2 - t;
            let root = ((degree - 1.0) * (degree * h - g * g)).max(0.0).sqrt();
            let denominator = if g >= 0.0 { g + root } else { g - root };
            let step = degree / denominator;
            let candidate = x - step;
            // A step from the left of at most 8 tolerances lands, by cubic
            // convergence, within rounding of λ_min (within a few steps'
            // length near a multiple eigenvalue, where convergence is
            // linear): the closed-form start of k ≤ 3 ends here at once.
            if count == 0 && step.abs() <= 8.0 * tolerance {
                return Ok(candidate.clamp(lo, hi));
            }
            // An iterate right of λ_min (rounding can put one there once
            // Laguerre has converged) ends the run of steps from the left
            // that the slowness test compares; without this reset the
            // halving bracket made every later step look slow and the
            // iteration crept to the tolerance by bisection (the paper arm's
            // M̂: 10 iterations instead of 4).
            let slow = count == 0 && step.abs() > 0.5 * last_step.abs();
            last_step = if count == 0 { step } else { f64::INFINITY };
            // A step of at most `tolerance`, or one from the left that would
            // pass `hi` (Laguerre from the left never passes λ_min in exact
            // arithmetic, so only rounding can cause it), puts λ_min within
            // rounding of `hi`: the test point `hi − tolerance/2` ends the
            // iteration if its count is zero. A step that is not finite or
            // leaves the bracket otherwise is replaced by bisection.
            let mid = 0.5 * (lo + hi);
            let near_hi = (hi - 0.5 * tolerance).max(mid);
            x = if slow || !(candidate.is_finite() && h.is_finite()) || candidate <= lo {
                mid
            } else if step.abs() <= tolerance || (count == 0 && candidate >= hi) {
                near_hi
            } else if candidate >= hi {
                mid
            } else {
                candidate
            };
        }
        Err(LinalgError::NoConvergence {
            what: "smallest eigenvalue (Laguerre)",
            iterations: MAX_ITERATIONS,
        })
    }
}

/// The smallest eigenvalue of a symmetric tridiagonal of dimension 2 or 3
/// (diagonal `d`, off-diagonal `e`) in closed form, accurate to rounding in
/// `‖T‖` (absolute); `None` for other dimensions. For k = 3 the trigonometric
/// solution of the characteristic cubic: with `m = tr T / 3`,
/// `p = sqrt(‖T − mI‖_F² / 6)` and `r = det(T − mI) / (2p³)`,
/// `λ_min = m + 2p cos(acos(r)/3 + 2π/3)`.
fn closed_form_minimum(d: &[f64], e: &[f64]) -> Option<f64> {
    match d.len() {
        // No overflow or harmful underflow in the squares: the matrix was
        // scaled to a largest entry in [2^-500, 2^500], and a square that
        // underflows is below the tolerance.
        2 => {
            let half_gap = 0.5 * (d[0] - d[1]);
            Some(0.5 * (d[0] + d[1]) - (half_gap * half_gap + e[0] * e[0]).sqrt())
        }
        3 => {
            let m = (d[0] + d[1] + d[2]) / 3.0;
            let (a0, a1, a2) = (d[0] - m, d[1] - m, d[2] - m);
            let (e0, e1) = (e[0] * e[0], e[1] * e[1]);
            let p = ((a0 * a0 + a1 * a1 + a2 * a2 + 2.0 * (e0 + e1)) / 6.0).sqrt();
            if p == 0.0 {
                return Some(m);
            }
            let det = a0 * a1 * a2 - a0 * e1 - a2 * e0;
            let r = (det / (2.0 * p * p * p)).clamp(-1.0, 1.0);
            Some(m + 2.0 * p * (r.acos() / 3.0 + 2.0 * core::f64::consts::FRAC_PI_3).cos())
        }
        _ => None,
    }
}
