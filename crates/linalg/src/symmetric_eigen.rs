//! Eigenvalues (and optionally eigenvectors) of a small dense symmetric matrix
//! by cyclic Jacobi rotations, on caller-provided buffers and without
//! allocation.
//!
//! Where it is used: [`SymmetricEigen`] runs it up to [`JACOBI_MAX_DIM`]`= 4`
//! and faer's self-adjoint EVD above; in the layers, only the estimator
//! calls it, on a failure path (to name `λ_min` of a matrix whose Cholesky
//! factor failed). The per-evaluation smallest eigenvalues (`λ_min(JJᵀ)` for
//! Remark 2, `λ_min(M̂)` for the diagnostics) use
//! [`crate::smallest_eigenvalue`] instead. Measured with
//! `benches/symmetric_eigen.rs` (criterion medians, 2026-12-17, on the shared
//! 2-core machine while other builds ran; eigenvalues and vectors): Jacobi is
//! 2–4 times faster than faer's EVD up to 4×4 (121 against 484 ns at 2×2,
//! 0.45 against 1.69 µs at 3×3, 0.86 against 1.45 µs at 4×4), whose fixed
//! per-call cost dominates there, 1.3 times faster at 5×5 (1.9 against 2.5
//! µs), and slower from 6×6 on (4.9 against 4.4 µs; 8.1 against 7.2 µs at
//! 8×8, 69 against 18 µs at 16×16); hence the bound of 4, and faer for the
//! estimator's n ≤ 7 joints above it.
//!
//! **Method.** Each rotation `A ← Rᵀ A R` in a plane `(p, q)` zeroes `a_pq`;
//! a sweep visits every pair `p < q` once and rotates only where
//! `|a_pq| > ε ‖A‖_F / k` (ε the f64 machine epsilon, `‖A‖_F` of the input).
//! With accumulated rotations `V ← V R` the columns of `V` end as the
//! eigenvectors. The sweeps stop at the first one that rotates nothing.
//!
//! The per-entry threshold is what makes the stop reliable. A global test
//! `off(A)² = Σ_{i≠j} a_ij² ≤ ε² ‖A‖_F²` asks for less than the rounding noise
//! the rotations leave inside a cluster of (nearly) equal eigenvalues; on
//! random matrices up to 8×8 with exactly repeated eigenvalues it needed up to 30
//! sweeps. Entries below the threshold are left alone, so that noise is never
//! chased.
//!
//! **Accuracy.** At the stop every off-diagonal entry is at most
//! `ε ‖A‖_F / k`, so `off(A) < ε ‖A‖_F`. By Weyl's inequality each diagonal
//! entry then lies within `ε ‖A‖_F` of an eigenvalue; with the rounding of the
//! rotations each eigenvalue is accurate to a small multiple of `ε ‖A‖_F`
//! (absolute; tiny eigenvalues are not resolved to relative accuracy). The
//! eigenvectors are orthonormal to a small multiple of `ε` and satisfy
//! `‖A v − λ v‖ ≲ ε ‖A‖_F`; eigenvectors of (nearly) repeated eigenvalues are
//! an orthonormal basis of their eigenspace, not individually determined.
//!
//! **Sweep bound.** Convergence of the cyclic method is ultimately quadratic.
//! For k ≤ 8, over 400 000 random matrices, distinct spectra took at most 7
//! sweeps and exactly repeated eigenvalues at most 10. [`MAX_SWEEPS`] bounds
//! the work; exceeding it is reported as [`LinalgError::NoConvergence`].

use crate::LinalgError;
use crate::check::check_shape;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Col, ColMut, ColRef, Mat, MatMut, MatRef, Par};

/// Upper bound on the Jacobi sweeps of [`eigen_in_place`]; convergence is
/// quadratic and k ≤ 8 needed at most 10 in the module docs' trials.
pub const MAX_SWEEPS: usize = 30;

/// Entries whose largest magnitude lies outside `[2⁻⁵⁰⁰, 2⁵⁰⁰]` are rescaled by
/// an exact power of two first, so that `‖A‖_F²` neither overflows nor
/// underflows.
const SAFE_EXPONENT: i32 = 500;

/// Overwrites `values` (k) with the eigenvalues of the symmetric `a` (k×k) in
/// ascending order and, if given, `vectors` (k×k) with matching orthonormal
/// eigenvectors as columns: `A vⱼ = λⱼ vⱼ`. Returns the number of sweeps used.
///
/// Only the lower triangle of `a` is read; all of `a` is overwritten (it ends
/// nearly diagonal). Accuracy: each eigenvalue to a small multiple of
/// `ε ‖A‖_F` ([module docs](self)). Units: those of `a` for the eigenvalues;
/// the eigenvectors are unit vectors. Up to k = 8 the sweeps run on a stack
/// copy of fixed size (`[[f64; K]; K]`: loops unrolled, no bounds checks),
/// above on the view itself; the arithmetic is the same either way.
///
/// # Errors
/// [`LinalgError::Dimension`] if `a` is not square or `values`/`vectors` do not
/// match it; [`LinalgError::NonFinite`] for a NaN or infinity in the lower
/// triangle of `a`; [`LinalgError::NoConvergence`] after [`MAX_SWEEPS`] sweeps
/// (not observed for finite input). On error the outputs are unspecified.
pub fn eigen_in_place(
    mut a: MatMut<'_, f64>,
    mut values: ColMut<'_, f64>,
    mut vectors: Option<MatMut<'_, f64>>,
) -> Result<usize, LinalgError> {
    let k = a.nrows();
    check_shape("symmetric matrix", k, a.ncols(), k, k)?;
    check_shape("eigenvalues", values.nrows(), 1, k, 1)?;
    if let Some(v) = vectors.as_ref() {
        check_shape("eigenvectors", v.nrows(), v.ncols(), k, k)?;
    }
    let (sweeps, unscale) = match k {
        1 => diagonalize_fixed::<1>(a.as_mut(), vectors.as_mut())?,
        2 => diagonalize_fixed::<2>(a.as_mut(), vectors.as_mut())?,
        3 => diagonalize_fixed::<3>(a.as_mut(), vectors.as_mut())?,
        4 => diagonalize_fixed::<4>(a.as_mut(), vectors.as_mut())?,
        5 => diagonalize_fixed::<5>(a.as_mut(), vectors.as_mut())?,
        6 => diagonalize_fixed::<6>(a.as_mut(), vectors.as_mut())?,
        7 => diagonalize_fixed::<7>(a.as_mut(), vectors.as_mut())?,
        8 => diagonalize_fixed::<8>(a.as_mut(), vectors.as_mut())?,
        _ => diagonalize(&mut a, vectors.as_mut())?,
    };
    for i in 0..k {
        values[i] = a[(i, i)] * unscale;
    }
    sort_ascending(values, vectors);
    Ok(sweeps)
}

/// Square storage the Jacobi sweeps run on: a faer view, or a fixed-size
/// column-major array (`a[j][i]` is entry `(i, j)`) whose size the compiler knows.
trait Square {
    fn dim(&self) -> usize;
    fn at(&self, i: usize, j: usize) -> f64;
    fn put(&mut self, i: usize, j: usize, value: f64);
}

impl Square for MatMut<'_, f64> {
    fn dim(&self) -> usize {
        self.nrows()
    }
    fn at(&self, i: usize, j: usize) -> f64 {
        self[(i, j)]
    }
    fn put(&mut self, i: usize, j: usize, value: f64) {
        self[(i, j)] = value;
    }
}

impl<const K: usize> Square for [[f64; K]; K] {
    fn dim(&self) -> usize {
        K
    }
    fn at(&self, i: usize, j: usize) -> f64 {
        self[j][i]
    }
    fn put(&mut self, i: usize, j: usize, value: f64) {
        self[j][i] = value;
    }
}

/// [`diagonalize`] on a K×K stack copy of `a` (lower triangle), written back
/// to `a` and `vectors` afterwards.
fn diagonalize_fixed<const K: usize>(
    mut a: MatMut<'_, f64>,
    vectors: Option<&mut MatMut<'_, f64>>,
) -> Result<(usize, f64), LinalgError> {
    let mut fixed = [[0.0; K]; K];
    for j in 0..K {
        for i in j..K {
            fixed[j][i] = a[(i, j)];
        }
    }
    let mut fixed_vectors = [[0.0; K]; K];
    let result = diagonalize(&mut fixed, vectors.is_some().then_some(&mut fixed_vectors));
    for j in 0..K {
        for i in 0..K {
            a[(i, j)] = fixed[j][i];
        }
    }
    if let Some(v) = vectors {
        for j in 0..K {
            for i in 0..K {
                v[(i, j)] = fixed_vectors[j][i];
            }
        }
    }
    result
}

/// Cyclic Jacobi sweeps on the symmetric `a` (lower triangle read) until a
/// sweep finds no `|a_pq| > ε ‖A‖_F / k`, accumulating the rotations into `vectors` (set to the
/// identity first) if given. Returns the sweeps used and the factor that
/// restores the eigenvalues from the diagonal of `a` (see [`symmetrize_and_scale`]).
fn diagonalize<S: Square, V: Square>(
    a: &mut S,
    mut vectors: Option<&mut V>,
) -> Result<(usize, f64), LinalgError> {
    let k = a.dim();
    let unscale = symmetrize_and_scale(a)?;
    if let Some(v) = vectors.as_deref_mut() {
        for j in 0..k {
            for i in 0..k {
                v.put(i, j, if i == j { 1.0 } else { 0.0 });
            }
        }
    }

    let mut total = 0.0;
    for j in 0..k {
        total += a.at(j, j) * a.at(j, j);
        for i in j + 1..k {
            total += 2.0 * a.at(i, j) * a.at(i, j);
        }
    }
    let threshold = f64::EPSILON * total.sqrt() / k as f64;
    let mut sweeps = 0;
    loop {
        let mut rotated = false;
        for p in 0..k {
            for q in p + 1..k {
                if a.at(q, p).abs() > threshold {
                    rotate(a, vectors.as_deref_mut(), p, q);
                    rotated = true;
                }
            }
        }
        if !rotated {
            break;
        }
        sweeps += 1;
        if sweeps == MAX_SWEEPS {
            return Err(LinalgError::NoConvergence {
                what: "symmetric eigenvalues (Jacobi)",
                iterations: sweeps,
            });
        }
    }
    Ok((sweeps, unscale))
}

/// Copies the lower triangle of `a` onto its upper one, checking finiteness,
/// and rescales `a` by an exact power of two if its entries are extreme;
/// returns the factor that restores the original eigenvalues.
fn symmetrize_and_scale<S: Square>(a: &mut S) -> Result<f64, LinalgError> {
    let k = a.dim();
    let largest = lower_triangle_largest(k, |i, j| a.at(i, j))?;
    for j in 0..k {
        for i in j + 1..k {
            a.put(j, i, a.at(i, j));
        }
    }
    let Some((scale, unscale)) = power_of_two_scale(largest) else {
        return Ok(1.0);
    };
    for j in 0..k {
        for i in 0..k {
            a.put(i, j, a.at(i, j) * scale);
        }
    }
    Ok(unscale)
}

/// The largest magnitude in the lower triangle of a k×k matrix read through
/// `at(i, j)`.
///
/// # Errors
/// [`LinalgError::NonFinite`] for the first NaN or infinity (column-major
/// index).
pub(crate) fn lower_triangle_largest(
    k: usize,
    at: impl Fn(usize, usize) -> f64,
) -> Result<f64, LinalgError> {
    let mut largest = 0.0_f64;
    for j in 0..k {
        for i in j..k {
            let value = at(i, j);
            if !value.is_finite() {
                return Err(LinalgError::NonFinite {
                    what: "symmetric matrix",
                    index: j * k + i,
                    value,
                });
            }
            largest = largest.max(value.abs());
        }
    }
    Ok(largest)
}

/// For entries whose largest magnitude lies outside `[2⁻⁵⁰⁰, 2⁵⁰⁰]`, the exact
/// powers of two `(scale, unscale)` that bring it to `[1, 2)` and restore the
/// eigenvalues afterwards (so that squares neither overflow nor underflow);
/// `None` if no rescaling is needed.
pub(crate) fn power_of_two_scale(largest: f64) -> Option<(f64, f64)> {
    let lo = 2f64.powi(-SAFE_EXPONENT);
    if largest == 0.0 || (lo..=1.0 / lo).contains(&largest) {
        return None;
    }
    // 2^e ≤ largest < 2^(e+1); scaling by 2^-e is exact (barring underflow of
    // entries ~2^-1000 below the largest, which cannot affect the result).
    let exponent = (largest.log2().floor() as i32).clamp(-1000, 1000);
    Some((2f64.powi(-exponent), 2f64.powi(exponent)))
}

/// One Jacobi rotation `A ← Rᵀ A R` (and `V ← V R`) in the (p, q) plane that
/// zeroes `a_pq` and `a_qp` of the symmetric `a`.
fn rotate<S: Square, V: Square>(a: &mut S, vectors: Option<&mut V>, p: usize, q: usize) {
    let apq = a.at(p, q);
    if apq == 0.0 {
        return;
    }
    // t = tan of the rotation angle, the smaller root of t² + 2θt − 1 = 0;
    // for huge θ, t ≈ 1/(2θ) (θ² would overflow).
    let theta = (a.at(q, q) - a.at(p, p)) / (2.0 * apq);
    let t = if theta.abs() > 1e150 {
        0.5 / theta
    } else {
        theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt())
    };
    let c = 1.0 / (t * t + 1.0).sqrt();
    let s = t * c;
    for r in 0..a.dim() {
        if r != p && r != q {
            let arp = a.at(r, p);
            let arq = a.at(r, q);
            let (new_rp, new_rq) = (c * arp - s * arq, s * arp + c * arq);
            a.put(r, p, new_rp);
            a.put(r, q, new_rq);
            a.put(p, r, new_rp);
            a.put(q, r, new_rq);
        }
    }
    a.put(p, p, a.at(p, p) - t * apq);
    a.put(q, q, a.at(q, q) + t * apq);
    a.put(p, q, 0.0);
    a.put(q, p, 0.0);
    if let Some(v) = vectors {
        for r in 0..v.dim() {
            let vrp = v.at(r, p);
            let vrq = v.at(r, q);
            v.put(r, p, c * vrp - s * vrq);
            v.put(r, q, s * vrp + c * vrq);
        }
    }
}

/// Sorts `values` ascending (selection sort: k is small), permuting the
/// columns of `vectors` alike.
fn sort_ascending(mut values: ColMut<'_, f64>, mut vectors: Option<MatMut<'_, f64>>) {
    let k = values.nrows();
    for i in 0..k {
        let mut smallest = i;
        for j in i + 1..k {
            if values[j] < values[smallest] {
                smallest = j;
            }
        }
        if smallest != i {
            let value = values[i];
            values[i] = values[smallest];
            values[smallest] = value;
            if let Some(v) = vectors.as_mut() {
                for r in 0..k {
                    let entry = v[(r, i)];
                    v[(r, i)] = v[(r, smallest)];
                    v[(r, smallest)] = entry;
                }
            }
        }
    }
}

/// Largest dimension at which [`SymmetricEigen`] uses the Jacobi routine;
/// above it, faer's self-adjoint EVD: the measured winners on each side (the
/// module docs give the figures of `benches/symmetric_eigen.rs`).
pub const JACOBI_MAX_DIM: usize = 4;

/// A symmetric eigen-decomposition of a fixed size with every buffer owned:
/// [`eigen_in_place`] up to [`JACOBI_MAX_DIM`], faer's self-adjoint EVD
/// (scratch allocated here) above. [`SymmetricEigen::compute`] allocates nothing.
pub struct SymmetricEigen {
    work: Mat<f64>,
    values: Col<f64>,
    vectors: Option<Mat<f64>>,
    faer_scratch: Option<MemBuffer>,
}

impl std::fmt::Debug for SymmetricEigen {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SymmetricEigen")
            .field("dim", &self.values.nrows())
            .field("vectors", &self.vectors.is_some())
            .finish_non_exhaustive()
    }
}

impl SymmetricEigen {
    /// Buffers for `dim`×`dim` matrices; eigenvectors too if `with_vectors`.
    #[must_use]
    pub fn new(dim: usize, with_vectors: bool) -> Self {
        let faer_scratch = (dim > JACOBI_MAX_DIM).then(|| {
            let compute = if with_vectors {
                ComputeEigenvectors::Yes
            } else {
                ComputeEigenvectors::No
            };
            MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(
                dim,
                compute,
                Par::Seq,
                Default::default(),
            ))
        });
        Self {
            work: Mat::zeros(dim, dim),
            values: Col::zeros(dim),
            vectors: with_vectors.then(|| Mat::zeros(dim, dim)),
            faer_scratch,
        }
    }

    /// Decomposes the symmetric `a` (only its lower triangle is read):
    /// eigenvalues ascending in [`SymmetricEigen::values`], unit eigenvectors
    /// as the columns of [`SymmetricEigen::vectors`] (if asked for).
    ///
    /// # Errors
    /// A wrong size or a non-finite entry; [`LinalgError::NoConvergence`].
    pub fn compute(&mut self, a: MatRef<'_, f64>) -> Result<(), LinalgError> {
        let dim = self.values.nrows();
        check_shape("symmetric matrix", a.nrows(), a.ncols(), dim, dim)?;
        match &mut self.faer_scratch {
            None => {
                self.work.copy_from(a);
                eigen_in_place(
                    self.work.as_mut(),
                    self.values.as_mut(),
                    self.vectors.as_mut().map(Mat::as_mut),
                )?;
            }
            Some(buf) => {
                crate::check::check_mat("symmetric matrix", a, dim, dim)?;
                evd::self_adjoint_evd(
                    a,
                    self.values.as_mut().as_diagonal_mut(),
                    self.vectors.as_mut().map(Mat::as_mut),
                    Par::Seq,
                    MemStack::new(buf),
                    Default::default(),
                )
                .map_err(|_| LinalgError::NoConvergence {
                    what: "symmetric eigenvalues (faer EVD)",
                    iterations: 0,
                })?;
            }
        }
        Ok(())
    }

    /// The eigenvalues of the last decomposition, ascending.
    #[must_use]
    pub fn values(&self) -> ColRef<'_, f64> {
        self.values.as_ref()
    }

    /// The unit eigenvectors of the last decomposition (columns, in the order
    /// of [`SymmetricEigen::values`]); `None` if built without them.
    #[must_use]
    pub fn vectors(&self) -> Option<MatRef<'_, f64>> {
        self.vectors.as_ref().map(Mat::as_ref)
    }
}
