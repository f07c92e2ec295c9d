//! The Jacobi eigen-solver of `selfmotion_linalg::symmetric_eigen` against
//! faer's self-adjoint EVD on well-conditioned SPD matrices of sizes 2 to 6, 8
//! and 16, eigenvalues only and with eigenvectors: where the crossover lies;
//! and `SmallestEigenvalue` (tridiagonal reduction + Laguerre), for when only
//! `λ_min` is wanted.
#![allow(missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::evd::{self, ComputeEigenvectors};
use faer::{Col, Mat, Par};
use selfmotion_linalg::smallest_eigenvalue::SmallestEigenvalue;
use selfmotion_linalg::symmetric_eigen::eigen_in_place;
use std::hint::black_box;

/// A deterministic SPD k×k test matrix `G Gᵀ + k I`.
fn spd(k: usize) -> Mat<f64> {
    let g = Mat::from_fn(k, k, |i, j| ((3 * i + 5 * j + 1) % 7) as f64 / 7.0 - 0.4);
    let gram = &g * g.transpose();
    Mat::from_fn(k, k, |i, j| {
        gram[(i, j)] + if i == j { k as f64 } else { 0.0 }
    })
}

fn symmetric_eigen(c: &mut Criterion) {
    let mut group = c.benchmark_group("symmetric eigen");
    for k in [2, 3, 4, 5, 6, 8, 16] {
        let a = spd(k);
        let mut work = a.clone();
        let mut values = Col::<f64>::zeros(k);
        let mut vectors = Mat::<f64>::zeros(k, k);
        for (label, want) in [("values", false), ("vectors", true)] {
            group.bench_function(format!("Jacobi {label} k={k}"), |b| {
                b.iter(|| {
                    work.copy_from(black_box(&a));
                    let v = want.then_some(vectors.as_mut());
                    eigen_in_place(work.as_mut(), values.as_mut(), v).unwrap();
                })
            });
            let compute = if want {
                ComputeEigenvectors::Yes
            } else {
                ComputeEigenvectors::No
            };
            let mut buf = MemBuffer::new(evd::self_adjoint_evd_scratch::<f64>(
                k,
                compute,
                Par::Seq,
                Default::default(),
            ));
            group.bench_function(format!("faer EVD {label} k={k}"), |b| {
                b.iter(|| {
                    evd::self_adjoint_evd(
                        black_box(a.as_ref()),
                        values.as_mut().as_diagonal_mut(),
                        want.then_some(vectors.as_mut()),
                        Par::Seq,
                        MemStack::new(&mut buf),
                        Default::default(),
                    )
                    .unwrap();
                })
            });
        }
        let mut smallest = SmallestEigenvalue::new(k);
        group.bench_function(format!("smallest only k={k}"), |b| {
            b.iter(|| smallest.compute(black_box(a.as_ref())).unwrap())
        });
    }
    group.finish();
}

criterion_group!(benches, symmetric_eigen);
criterion_main!(benches);
