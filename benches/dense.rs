//! The dense kernels of `selfmotion_linalg` against faer at the sizes around
//! the crossovers their docs quote: the Gram matrix `AᵀA` of a 3×p matrix
//! (the paper arm's `W`) for p = 9…24 against faer's general and
//! lower-triangular products, the Cholesky factorization for k = 3…48 and a
//! single-vector Cholesky solve for k = 9…128 against faer's LLT.
//!
//! Run with `cargo bench --workspace --bench dense`; on the shared 2-core
//! machine the figures in the crate docs are criterion medians with short
//! measurement times (`-- --measurement-time 1 --warm-up-time 0.3`), so read
//! them as crossovers, not as absolute timings.
#![allow(missing_docs)]

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::cholesky::llt;
use faer::linalg::matmul::{self, triangular::BlockStructure};
use faer::{Accum, Mat, Par};
use selfmotion_linalg::{cholesky, dense};
use std::hint::black_box;

/// A deterministic n×p test matrix with entries in [-0.4, 0.6).
fn filled(n: usize, p: usize) -> Mat<f64> {
    Mat::from_fn(n, p, |i, j| ((3 * i + 5 * j + 1) % 7) as f64 / 7.0 - 0.4)
}

/// A deterministic SPD k×k test matrix `G Gᵀ + k I`.
fn spd(k: usize) -> Mat<f64> {
    let g = filled(k, k);
    let gram = &g * g.transpose();
    Mat::from_fn(k, k, |i, j| {
        gram[(i, j)] + if i == j { k as f64 } else { 0.0 }
    })
}

fn gram(c: &mut Criterion) {
    let mut group = c.benchmark_group("gram 3xp");
    for p in [9, 12, 16, 20, 24] {
        let a = filled(3, p);
        let mut out = Mat::<f64>::zeros(p, p);
        group.bench_with_input(BenchmarkId::new("dense::gram", p), &p, |b, _| {
            b.iter(|| dense::gram(out.as_mut(), 1.0, black_box(a.as_ref())).unwrap())
        });
        group.bench_with_input(BenchmarkId::new("faer matmul", p), &p, |b, _| {
            b.iter(|| {
                let a = black_box(a.as_ref());
                matmul::matmul(
                    out.as_mut(),
                    Accum::Replace,
                    a.transpose(),
                    a,
                    1.0,
                    Par::Seq,
                )
            })
        });
        group.bench_with_input(BenchmarkId::new("faer triangular", p), &p, |b, _| {
            b.iter(|| {
                let a = black_box(a.as_ref());
                matmul::triangular::matmul(
                    out.as_mut(),
                    BlockStructure::TriangularLower,
                    Accum::Replace,
                    a.transpose(),
                    BlockStructure::Rectangular,
                    a,
                    BlockStructure::Rectangular,
                    1.0,
                    Par::Seq,
                )
            })
        });
    }
    group.finish();
}

fn cholesky_factor(c: &mut Criterion) {
    let mut group = c.benchmark_group("cholesky factor");
    for k in [3, 9, 11, 12, 13, 14, 16, 21, 24, 28, 32, 40, 48] {
        let a = spd(k);
        let mut l = Mat::<f64>::zeros(k, k);
        let mut buf = MemBuffer::new(llt::factor::cholesky_in_place_scratch::<f64>(
            k,
            Par::Seq,
            Default::default(),
        ));
        group.bench_with_input(BenchmarkId::new("cholesky", k), &k, |b, _| {
            b.iter(|| {
                l.copy_from(black_box(&a));
                cholesky::factor_in_place(l.as_mut()).unwrap()
            })
        });
        group.bench_with_input(BenchmarkId::new("faer LLT", k), &k, |b, _| {
            b.iter(|| {
                l.copy_from(black_box(&a));
                llt::factor::cholesky_in_place(
                    l.as_mut(),
                    Default::default(),
                    Par::Seq,
                    MemStack::new(&mut buf),
                    Default::default(),
                )
                .unwrap()
            })
        });
    }
    group.finish();
}

fn cholesky_solve(c: &mut Criterion) {
    let mut group = c.benchmark_group("cholesky solve 1 rhs");
    for k in [9, 24, 48, 80, 100, 128] {
        let a = spd(k);
        let mut l = a.clone();
        cholesky::factor_in_place(l.as_mut()).unwrap();
        let rhs = filled(k, 1);
        let mut x = rhs.clone();
        let mut buf = MemBuffer::new(llt::solve::solve_in_place_scratch::<f64>(k, 1, Par::Seq));
        group.bench_with_input(BenchmarkId::new("cholesky", k), &k, |b, _| {
            b.iter(|| {
                x.copy_from(black_box(&rhs));
                cholesky::solve_in_place(l.as_ref(), x.as_mut()).unwrap()
            })
        });
        group.bench_with_input(BenchmarkId::new("faer LLT", k), &k, |b, _| {
            b.iter(|| {
                x.copy_from(black_box(&rhs));
                llt::solve::solve_in_place(
                    l.as_ref(),
                    x.as_mut(),
                    Par::Seq,
                    MemStack::new(&mut buf),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, gram, cholesky_factor, cholesky_solve);
criterion_main!(benches);
