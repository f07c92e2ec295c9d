//! The smallest eigenvalue of a small symmetric matrix by cyclic Jacobi
//! rotations: `σ_min(J)² = λ_min(JJᵀ)` for the singularity test of Remark 2.

use faer::MatMut;

/// Upper bound on Jacobi sweeps; convergence is quadratic, a 6×6 matrix needs
/// fewer than 10.
const MAX_SWEEPS: usize = 50;

/// Smallest eigenvalue of the symmetric `a` (k×k, k ≥ 1), which is
/// overwritten (it ends nearly diagonal).
///
/// Each rotation `A ← Rᵀ A R` zeroes one off-diagonal pair; sweeps stop once
/// `Σ_{i≠j} a_ij² ≤ ε² ‖A‖_F²`, so each eigenvalue is accurate to about
/// `ε ‖A‖_F` in absolute terms.
pub(crate) fn min_eigenvalue_in_place(mut a: MatMut<'_, f64>) -> f64 {
    let k = a.nrows();
    for _ in 0..MAX_SWEEPS {
        let mut off = 0.0;
        let mut total = 0.0;
        for j in 0..k {
            for i in 0..k {
                let v = a[(i, j)] * a[(i, j)];
                total += v;
                if i != j {
                    off += v;
                }
            }
        }
        if off <= f64::EPSILON * f64::EPSILON * total {
            break;
        }
        for p in 0..k {
            for q in p + 1..k {
                rotate(a.as_mut(), p, q);
            }
        }
    }
    (0..k).map(|i| a[(i, i)]).fold(f64::INFINITY, f64::min)
}

/// One Jacobi rotation in the (p, q) plane that zeroes `a_pq` (and `a_qp`).
fn rotate(mut a: MatMut<'_, f64>, p: usize, q: usize) {
    let apq = a[(p, q)];
    if apq == 0.0 {
        return;
    }
    // t = tan of the rotation angle, the smaller root of t² + 2θt − 1 = 0.
    let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
    let t = theta.signum() / (theta.abs() + theta.mul_add(theta, 1.0).sqrt());
    let c = 1.0 / t.mul_add(t, 1.0).sqrt();
    let s = t * c;
    for r in 0..a.nrows() {
        if r != p && r != q {
            let arp = a[(r, p)];
            let arq = a[(r, q)];
            a[(r, p)] = c * arp - s * arq;
            a[(r, q)] = s * arp + c * arq;
            a[(p, r)] = a[(r, p)];
            a[(q, r)] = a[(r, q)];
        }
    }
    a[(p, p)] -= t * apq;
    a[(q, q)] += t * apq;
    a[(p, q)] = 0.0;
    a[(q, p)] = 0.0;
}

#[cfg(test)]
mod tests {
    use super::*;
    use faer::{Mat, Side};
    use proptest::prelude::*;

    /// A random symmetric k×k matrix, k from 1 to 6, possibly indefinite.
    fn symmetric() -> impl Strategy<Value = Mat<f64>> {
        (1usize..=6).prop_flat_map(|k| {
            prop::collection::vec(-3.0f64..3.0, k * k).prop_map(move |g| {
                let g = Mat::from_fn(k, k, |i, j| g[i * k + j]);
                &g + g.transpose()
            })
        })
    }

    proptest! {
        /// The Jacobi minimum eigenvalue agrees with faer's symmetric EVD.
        #[test]
        fn agrees_with_faer(a in symmetric()) {
            let reference = a.self_adjoint_eigenvalues(Side::Lower).unwrap()[0];
            let mut work = a.clone();
            let lambda = min_eigenvalue_in_place(work.as_mut());
            prop_assert!((lambda - reference).abs() <= 1e-13 * (1.0 + a.norm_l2()),
                "jacobi {lambda}, faer {reference}");
        }
    }
}
