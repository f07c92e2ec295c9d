//! Shared test fixtures: allocating wrappers around `Dynamics`, random arms,
//! finite differences and eigenvalues.
#![allow(dead_code, non_snake_case)]

use faer::{Col, ColRef, Mat, MatRef, Side};
use proptest::prelude::*;
use selfmotion_model::{Dynamics, PlanarArm, PlanarLink, Plane};

/// Column from a slice.
pub fn col(v: &[f64]) -> Col<f64> {
    Col::from_fn(v.len(), |i| v[i])
}

/// Unit vector `e_k` of length `n`.
pub fn unit(n: usize, k: usize) -> Col<f64> {
    Col::from_fn(n, |i| if i == k { 1.0 } else { 0.0 })
}

/// `a + h b`.
pub fn shifted(a: ColRef<'_, f64>, h: f64, b: ColRef<'_, f64>) -> Col<f64> {
    Col::from_fn(a.nrows(), |i| a[i] + h * b[i])
}

/// A model with its workspace, and allocating evaluations (test-only).
pub struct Eval<D: Dynamics> {
    pub model: D,
    pub ws: D::Workspace,
}

impl<D: Dynamics> Eval<D> {
    pub fn new(model: D) -> Self {
        let ws = model.workspace();
        Self { model, ws }
    }
    fn n(&self) -> usize {
        self.model.dof()
    }
    fn p(&self) -> usize {
        self.model.num_parameters()
    }
    pub fn y_m(&mut self, th: ColRef<'_, f64>, v: ColRef<'_, f64>) -> Mat<f64> {
        let mut out = Mat::zeros(self.n(), self.p());
        self.model
            .inertia_regressor(&mut self.ws, th, v, out.as_mut())
            .unwrap();
        out
    }
    pub fn y_n(&mut self, th: ColRef<'_, f64>, dth: ColRef<'_, f64>) -> Mat<f64> {
        let mut out = Mat::zeros(self.n(), self.p());
        self.model
            .nonlinear_regressor(&mut self.ws, th, dth, out.as_mut())
            .unwrap();
        out
    }
    pub fn y_mdot(
        &mut self,
        th: ColRef<'_, f64>,
        dth: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
    ) -> Mat<f64> {
        let mut out = Mat::zeros(self.n(), self.p());
        self.model
            .inertia_rate_regressor(&mut self.ws, th, dth, v, out.as_mut())
            .unwrap();
        out
    }
    pub fn m(&mut self, th: ColRef<'_, f64>, phi: ColRef<'_, f64>) -> Mat<f64> {
        let mut out = Mat::zeros(self.n(), self.n());
        self.model
            .inertia(&mut self.ws, th, phi, out.as_mut())
            .unwrap();
        out
    }
    pub fn nl(
        &mut self,
        th: ColRef<'_, f64>,
        dth: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
    ) -> Col<f64> {
        let mut out = Col::zeros(self.n());
        self.model
            .nonlinear(&mut self.ws, th, dth, phi, out.as_mut())
            .unwrap();
        out
    }
    pub fn mdot(
        &mut self,
        th: ColRef<'_, f64>,
        dth: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
    ) -> Mat<f64> {
        let mut out = Mat::zeros(self.n(), self.n());
        self.model
            .inertia_rate(&mut self.ws, th, dth, phi, out.as_mut())
            .unwrap();
        out
    }
}

/// Largest absolute entry.
pub fn max_abs(a: MatRef<'_, f64>) -> f64 {
    let mut m = 0.0f64;
    for j in 0..a.ncols() {
        for i in 0..a.nrows() {
            m = m.max(a[(i, j)].abs());
        }
    }
    m
}

/// Asserts `|a − b|_max ≤ tol (1 + |b|_max)`.
#[track_caller]
pub fn assert_close(a: MatRef<'_, f64>, b: MatRef<'_, f64>, tol: f64, what: &str) {
    assert_eq!(
        (a.nrows(), a.ncols()),
        (b.nrows(), b.ncols()),
        "{what}: shapes"
    );
    let diff = max_abs((a - b).as_ref());
    let bound = tol * (1.0 + max_abs(b));
    assert!(
        diff <= bound,
        "{what}: |a - b| = {diff:e} > {bound:e}\na = {a:?}\nb = {b:?}"
    );
}

/// Column version of [`assert_close`].
#[track_caller]
pub fn assert_close_col(a: ColRef<'_, f64>, b: ColRef<'_, f64>, tol: f64, what: &str) {
    assert_close(a.as_mat(), b.as_mat(), tol, what);
}

/// Eigenvalues (ascending) of the symmetric part of `a`.
pub fn eigenvalues(a: MatRef<'_, f64>) -> Vec<f64> {
    let sym = Mat::from_fn(a.nrows(), a.ncols(), |i, j| 0.5 * (a[(i, j)] + a[(j, i)]));
    sym.self_adjoint_eigenvalues(Side::Lower).unwrap()
}

/// Smallest eigenvalue of the symmetric part of `a`.
pub fn lambda_min(a: MatRef<'_, f64>) -> f64 {
    eigenvalues(a)[0]
}

/// `T⁻ᵀ M T⁻¹` with `T` lower-triangular ones (`T⁻¹`: 1 on the diagonal, −1
/// below): the kinetic-energy matrix in absolute link rates.
pub fn absolute_rate_inertia(m: MatRef<'_, f64>) -> Mat<f64> {
    let n = m.nrows();
    let t_inv = Mat::from_fn(n, n, |i, j| {
        if i == j {
            1.0
        } else if i == j + 1 {
            -1.0
        } else {
            0.0
        }
    });
    t_inv.transpose() * m * &t_inv
}

/// `Σᵢ φᵢ A_i` of the certificate's first block.
pub fn certificate_block(
    cert: &selfmotion_model::InertiaCertificate,
    phi: ColRef<'_, f64>,
) -> Mat<f64> {
    let a = &cert.blocks[0];
    let n = a[0].nrows();
    let mut k0 = Mat::zeros(n, n);
    for (i, ai) in a.iter().enumerate() {
        k0 += phi[i] * ai;
    }
    k0
}

/// Random physical link.
pub fn link() -> impl Strategy<Value = PlanarLink> {
    (
        0.1..1.0f64,
        0.1..5.0f64,
        -0.3..1.2f64,
        0.0..0.3f64,
        0.0..10.0f64,
    )
        .prop_map(
            |(length, mass, com_fraction, inertia, friction)| PlanarLink {
                length,
                mass,
                com: com_fraction * length,
                inertia,
                friction,
            },
        )
}

/// Random plane: horizontal, or vertical with gravity in [1, 20] m/s².
pub fn plane() -> impl Strategy<Value = Plane> {
    prop_oneof![
        Just(Plane::Horizontal),
        (1.0..20.0f64).prop_map(|gravity| Plane::Vertical { gravity })
    ]
}

/// Random planar arm with n in [2, 7].
pub fn planar_arm() -> impl Strategy<Value = PlanarArm> {
    (prop::collection::vec(link(), 2..=7), plane())
        .prop_map(|(links, plane)| PlanarArm::new(&links, plane).unwrap())
}

/// Random vector of length `n` with entries in `[-r, r]`.
pub fn vector(n: usize, r: f64) -> impl Strategy<Value = Col<f64>> {
    prop::collection::vec(-r..r, n).prop_map(|v| col(&v))
}

/// Random state `(θ, θ̇, θ̈, v)` of an n-joint arm.
pub fn state(n: usize) -> impl Strategy<Value = [Col<f64>; 4]> {
    (
        vector(n, 3.2),
        vector(n, 3.0),
        vector(n, 5.0),
        vector(n, 2.0),
    )
        .prop_map(|(a, b, c, d)| [a, b, c, d])
}
