//! Singularity avoidance: the manipulability sub-task `β = det(J Jᵀ)`.
//!
//! Yoshikawa's manipulability is `w = √det(J Jᵀ)`; this sub-task uses its
//! square. `w` has a cusp where `J` loses rank (at a rank-(m−1) point
//! `det(JJᵀ)` vanishes quadratically in the distance, so `w` behaves like
//! `|distance|`: no gradient there and an unbounded Hessian nearby), while
//! `det(JJᵀ)` is a polynomial in the entries of `J`, as smooth as the task map
//! itself. `J_s` and `ġ` of section 6 need the gradient and Hessian of β
//! everywhere, including at and near singularities, so the square is used.
//!
//! ## Derivatives (exact, division-free)
//! With `A = J Jᵀ` (m×m), `Jᵢ = ∂J/∂θᵢ = J̇(θ, eᵢ)`, `Jᵢⱼ = ∂²J/∂θᵢ∂θⱼ` (the
//! task map's `jacobian_second_rate(θ, eᵢ, eⱼ)`):
//!
//! - `Aᵢ = Jᵢ Jᵀ + J Jᵢᵀ`, `Aᵢⱼ = Jᵢⱼ Jᵀ + Jᵢ Jⱼᵀ + Jⱼ Jᵢᵀ + J Jᵢⱼᵀ`;
//! - `∂ᵢ det A = Σ_rk C_rk (Aᵢ)_rk` with the cofactors `C_rk = ∂det A/∂A_rk`;
//! - `∂ᵢ∂ⱼ det A = Σ_rk C_rk (Aᵢⱼ)_rk + Σ_{rk,sl} D_{rk,sl} (Aᵢ)_rk (Aⱼ)_sl` with
//!   the second-order cofactors `D_{rk,sl} = ∂²det A/∂A_rk∂A_sl`, the signed
//!   (m−2)-minors of A without rows r, s and columns k, l (0 if r = s or k = l).
//!
//! This is the chain rule on the polynomial `det`, so it holds at singular
//! `A` too, where Jacobi's form `det A · tr(A⁻¹ ∂A)` has no `A⁻¹`. The minors
//! are expanded by Laplace's rule, which is cheap for `m ≤ 6` (every task
//! space of a serial arm); larger `m` is rejected at construction.

use crate::ControlError;
use crate::sub_task::{SubTask, SubTaskEval};
use faer::{Col, ColRef, Mat, MatMut, MatRef};
use selfmotion_kinematics::TaskMap;
use selfmotion_linalg::check::{check_col, check_shape};

/// The largest task dimension `m` the manipulability sub-task supports.
const MAX_TASK_DIM: usize = 6;

/// Manipulability sub-task `β(θ) = det(J(θ) J(θ)ᵀ)` (the square of
/// Yoshikawa's measure; for a position task of dimension m, in m^(2m)), with
/// exact gradient and Hessian from the task map's derivatives.
#[derive(Debug, Clone)]
pub struct Manipulability<T: TaskMap> {
    map: T,
}

/// Scratch memory of the manipulability sub-task: the task map's workspace
/// and every J-, A- and cofactor-sized buffer an evaluation needs.
#[derive(Debug)]
pub struct ManipulabilityWorkspace<W> {
    map: W,
    unit_i: Col<f64>,
    unit_j: Col<f64>,
    jac: Mat<f64>,
    jac_partials: Vec<Mat<f64>>,
    jac_second: Mat<f64>,
    gram: Mat<f64>,
    gram_partials: Vec<Mat<f64>>,
    cofactor: Mat<f64>,
    second_cofactor: Vec<f64>,
    sym_cof_jac: Mat<f64>,
    sym_cof_jac_i: Mat<f64>,
    contraction: Mat<f64>,
}

impl<T: TaskMap> Manipulability<T> {
    /// Builds the sub-task on a task map with `1 ≤ m ≤ 6` task coordinates.
    ///
    /// # Errors
    /// [`ControlError::UnsupportedTaskDimension`] for `m = 0` or `m > 6`.
    pub fn new(map: T) -> Result<Self, ControlError> {
        let m = map.task_dim();
        if m == 0 || m > MAX_TASK_DIM {
            return Err(ControlError::UnsupportedTaskDimension {
                what: "manipulability",
                m,
                max: MAX_TASK_DIM,
            });
        }
        Ok(Self { map })
    }

    /// The task map whose Jacobian β is built from.
    #[must_use]
    pub fn task_map(&self) -> &T {
        &self.map
    }
}

impl<T: TaskMap> SubTask for Manipulability<T> {
    type Workspace = ManipulabilityWorkspace<T::Workspace>;

    fn dof(&self) -> usize {
        self.map.dof()
    }

    fn workspace(&self) -> Self::Workspace {
        let (n, m) = (self.map.dof(), self.map.task_dim());
        ManipulabilityWorkspace {
            map: self.map.workspace(),
            unit_i: Col::zeros(n),
            unit_j: Col::zeros(n),
            jac: Mat::zeros(m, n),
            jac_partials: (0..n).map(|_| Mat::zeros(m, n)).collect(),
            jac_second: Mat::zeros(m, n),
            gram: Mat::zeros(m, m),
            gram_partials: (0..n).map(|_| Mat::zeros(m, m)).collect(),
            cofactor: Mat::zeros(m, m),
            second_cofactor: vec![0.0; m * m * m * m],
            sym_cof_jac: Mat::zeros(m, n),
            sym_cof_jac_i: Mat::zeros(m, n),
            contraction: Mat::zeros(m, m),
        }
    }

    /// `β = det(JJᵀ)`, `∇β` and `∇²β` by the cofactor formulas of the module
    /// docs; calls the task map's `jacobian` once, `jacobian_rate` n times and
    /// `jacobian_second_rate` n(n+1)/2 times.
    fn evaluate(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        out: &mut SubTaskEval,
    ) -> Result<(), ControlError> {
        let (n, m) = (self.map.dof(), self.map.task_dim());
        check_col("theta", theta, n)?;
        out.check_dof(n)?;
        check_shape(
            "manipulability workspace",
            ws.jac.nrows(),
            ws.jac.ncols(),
            m,
            n,
        )?;

        self.map.jacobian(&mut ws.map, theta, ws.jac.as_mut())?;
        // The unit directions eᵢ, eⱼ; zeroed here, so an earlier failed call
        // cannot leave a stray 1 behind.
        ws.unit_i.as_mut().fill(0.0);
        ws.unit_j.as_mut().fill(0.0);
        for i in 0..n {
            ws.unit_i[i] = 1.0;
            let partial = ws.jac_partials[i].as_mut();
            self.map
                .jacobian_rate(&mut ws.map, theta, ws.unit_i.as_ref(), partial)?;
            ws.unit_i[i] = 0.0;
        }

        mul_transposed(ws.gram.as_mut(), ws.jac.as_ref(), ws.jac.as_ref(), false);
        for i in 0..n {
            let gi = ws.gram_partials[i].as_mut();
            mul_transposed(gi, ws.jac_partials[i].as_ref(), ws.jac.as_ref(), true);
        }
        cofactors(ws.gram.as_ref(), ws.cofactor.as_mut());
        second_cofactors(ws.gram.as_ref(), &mut ws.second_cofactor);
        out.beta = (0..m).map(|k| ws.gram[(0, k)] * ws.cofactor[(0, k)]).sum();

        // W = (C + Cᵀ) J, so that Σ_rk C_rk (X Yᵀ + Y Xᵀ)_rk = ⟨X, (C + Cᵀ) Y⟩.
        sym_mul(
            ws.sym_cof_jac.as_mut(),
            ws.cofactor.as_ref(),
            ws.jac.as_ref(),
        );
        for i in 0..n {
            out.gradient[i] = frobenius(ws.jac_partials[i].as_ref(), ws.sym_cof_jac.as_ref());
        }

        for i in 0..n {
            sym_mul(
                ws.sym_cof_jac_i.as_mut(),
                ws.cofactor.as_ref(),
                ws.jac_partials[i].as_ref(),
            );
            contract_second(
                &ws.second_cofactor,
                ws.gram_partials[i].as_ref(),
                ws.contraction.as_mut(),
            );
            ws.unit_i[i] = 1.0;
            for j in i..n {
                ws.unit_j[j] = 1.0;
                self.map.jacobian_second_rate(
                    &mut ws.map,
                    theta,
                    ws.unit_i.as_ref(),
                    ws.unit_j.as_ref(),
                    ws.jac_second.as_mut(),
                )?;
                ws.unit_j[j] = 0.0;
                let h = frobenius(ws.jac_second.as_ref(), ws.sym_cof_jac.as_ref())
                    + frobenius(ws.jac_partials[j].as_ref(), ws.sym_cof_jac_i.as_ref())
                    + frobenius(ws.gram_partials[j].as_ref(), ws.contraction.as_ref());
                out.hessian[(i, j)] = h;
                out.hessian[(j, i)] = h;
            }
            ws.unit_i[i] = 0.0;
        }
        Ok(())
    }
}

/// `out = a bᵀ` (or `a bᵀ + b aᵀ` with `symmetrize`); a, b are m×n, out m×m.
fn mul_transposed(
    mut out: MatMut<'_, f64>,
    a: MatRef<'_, f64>,
    b: MatRef<'_, f64>,
    symmetrize: bool,
) {
    let m = a.nrows();
    for r in 0..m {
        for k in 0..m {
            let mut s = 0.0;
            for c in 0..a.ncols() {
                s += a[(r, c)] * b[(k, c)];
                if symmetrize {
                    s += b[(r, c)] * a[(k, c)];
                }
            }
            out[(r, k)] = s;
        }
    }
}

/// `out = (C + Cᵀ) y`; C is m×m, y and out m×n.
fn sym_mul(mut out: MatMut<'_, f64>, c: MatRef<'_, f64>, y: MatRef<'_, f64>) {
    let m = c.nrows();
    for col in 0..y.ncols() {
        for r in 0..m {
            out[(r, col)] = (0..m).map(|k| (c[(r, k)] + c[(k, r)]) * y[(k, col)]).sum();
        }
    }
}

/// Frobenius inner product `⟨a, b⟩ = Σ a_rc b_rc` of equal-shape matrices.
fn frobenius(a: MatRef<'_, f64>, b: MatRef<'_, f64>) -> f64 {
    let mut s = 0.0;
    for c in 0..a.ncols() {
        for r in 0..a.nrows() {
            s += a[(r, c)] * b[(r, c)];
        }
    }
    s
}

/// `out_sl = Σ_rk D_{rk,sl} x_rk`: the second-order cofactors contracted with x (m×m).
fn contract_second(second: &[f64], x: MatRef<'_, f64>, mut out: MatMut<'_, f64>) {
    let m = x.nrows();
    for s in 0..m {
        for l in 0..m {
            let mut acc = 0.0;
            for r in 0..m {
                for k in 0..m {
                    acc += second[second_index(m, r, k, s, l)] * x[(r, k)];
                }
            }
            out[(s, l)] = acc;
        }
    }
}

/// Position of `D_{rk,sl}` in the flat m⁴ buffer.
fn second_index(m: usize, r: usize, k: usize, s: usize, l: usize) -> usize {
    ((r * m + k) * m + s) * m + l
}

/// The indices `0..m` without those in `skip`, written to the front of `buf`.
fn complement<'b>(m: usize, skip: &[usize], buf: &'b mut [usize; MAX_TASK_DIM]) -> &'b [usize] {
    let mut len = 0;
    for i in (0..m).filter(|i| !skip.contains(i)) {
        buf[len] = i;
        len += 1;
    }
    &buf[..len]
}

/// Determinant of the square submatrix `a[rows, cols]` by Laplace expansion
/// along its first row (no division, so exact in structure at singular a).
fn minor(a: MatRef<'_, f64>, rows: &[usize], cols: &[usize]) -> f64 {
    match rows.len() {
        0 => 1.0,
        1 => a[(rows[0], cols[0])],
        2 => {
            a[(rows[0], cols[0])] * a[(rows[1], cols[1])]
                - a[(rows[0], cols[1])] * a[(rows[1], cols[0])]
        }
        k => {
            let mut sub = [0usize; MAX_TASK_DIM];
            let mut sum = 0.0;
            for j in 0..k {
                let entry = a[(rows[0], cols[j])];
                if entry == 0.0 {
                    continue;
                }
                let mut len = 0;
                for (jj, &c) in cols.iter().enumerate() {
                    if jj != j {
                        sub[len] = c;
                        len += 1;
                    }
                }
                let sign = if j % 2 == 0 { 1.0 } else { -1.0 };
                sum += sign * entry * minor(a, &rows[1..], &sub[..len]);
            }
            sum
        }
    }
}

/// Sign `(−1)^p`.
fn parity_sign(p: usize) -> f64 {
    if p % 2 == 0 { 1.0 } else { -1.0 }
}

/// Cofactors `C_rk = ∂det a/∂a_rk = (−1)^{r+k} det a[≠r, ≠k]` (m×m).
fn cofactors(a: MatRef<'_, f64>, mut out: MatMut<'_, f64>) {
    let m = a.nrows();
    let (mut rows, mut cols) = ([0usize; MAX_TASK_DIM], [0usize; MAX_TASK_DIM]);
    for r in 0..m {
        for k in 0..m {
            let rs = complement(m, &[r], &mut rows);
            let cs = complement(m, &[k], &mut cols);
            out[(r, k)] = parity_sign(r + k) * minor(a, rs, cs);
        }
    }
}

/// Second-order cofactors `D_{rk,sl} = ∂²det a/∂a_rk∂a_sl`: 0 if r = s or
/// k = l, else `(−1)^{r+k+s'+l'} det a[∉{r,s}, ∉{k,l}]`, where s', l' are the
/// positions of row s and column l once row r and column k are removed.
fn second_cofactors(a: MatRef<'_, f64>, out: &mut [f64]) {
    let m = a.nrows();
    let (mut rows, mut cols) = ([0usize; MAX_TASK_DIM], [0usize; MAX_TASK_DIM]);
    for r in 0..m {
        for k in 0..m {
            for s in 0..m {
                for l in 0..m {
                    let value = if r == s || k == l {
                        0.0
                    } else {
                        let s_pos = s - usize::from(s > r);
                        let l_pos = l - usize::from(l > k);
                        let rs = complement(m, &[r, s], &mut rows);
                        let cs = complement(m, &[k, l], &mut cols);
                        parity_sign(r + k + s_pos + l_pos) * minor(a, rs, cs)
                    };
                    out[second_index(m, r, k, s, l)] = value;
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A fixed 4×4 test matrix with no special structure.
    fn sample(m: usize) -> Mat<f64> {
        Mat::from_fn(m, m, |i, j| {
            ((i * 7 + j * 3) % 5) as f64 * 0.3 - 0.4 + if i == j { 1.1 } else { 0.0 }
        })
    }

    #[test]
    fn laplace_determinant_matches_faer() {
        for m in 1..=MAX_TASK_DIM {
            let a = sample(m);
            let idx: Vec<usize> = (0..m).collect();
            let ours = minor(a.as_ref(), &idx, &idx);
            let theirs = a.as_ref().determinant();
            assert!(
                (ours - theirs).abs() < 1e-12 * theirs.abs().max(1.0),
                "m = {m}: {ours} vs {theirs}"
            );
        }
    }

    #[test]
    fn cofactors_are_derivatives_of_the_determinant() {
        // det is multilinear: det(a + t E_rk) = det a + t C_rk exactly, and
        // det(a + t E_rk + u E_sl) has the mixed coefficient D_{rk,sl}.
        let m = 4;
        let a = sample(m);
        let idx: Vec<usize> = (0..m).collect();
        let det = |x: &Mat<f64>| minor(x.as_ref(), &idx, &idx);
        let mut cof = Mat::zeros(m, m);
        cofactors(a.as_ref(), cof.as_mut());
        let mut second = vec![0.0; m * m * m * m];
        second_cofactors(a.as_ref(), &mut second);
        for (r, k, s, l) in [(0, 1, 2, 3), (1, 1, 3, 0), (2, 0, 2, 1), (3, 2, 0, 2)] {
            let mut plus = a.clone();
            plus[(r, k)] += 1.0;
            assert!((det(&plus) - det(&a) - cof[(r, k)]).abs() < 1e-12);
            let mut both = plus.clone();
            both[(s, l)] += 1.0;
            let mut other = a.clone();
            other[(s, l)] += 1.0;
            let mixed = det(&both) - det(&plus) - det(&other) + det(&a);
            assert!(
                (mixed - second[second_index(m, r, k, s, l)]).abs() < 1e-12,
                "{r}{k}{s}{l}"
            );
        }
    }
}
