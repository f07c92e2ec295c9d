//! Estimation-layer hot path: one `Estimator::evaluate` + `write_derivative`
//! (eqs. 31–34, 46–48 with the projection; the gain in each of its three
//! forms) for the paper's arm (p = 9), a
//! 7-link horizontal planar arm (p = 20), and the same arm padded to the
//! parameter count of a 7-DOF spatial chain (p = 77) with a certificate of the
//! chain's shape (seven 4×4 blocks on a few parameters each, plus the arm's).

mod common;
#[path = "common/state.rs"]
mod state;

use criterion::{Criterion, criterion_group, criterion_main};
use faer::reborrow::ReborrowMut;
use faer::{Col, ColMut, ColRef, Mat, MatMut};
use selfmotion_estimation::{AdmissibleSet, Estimator, EstimatorSettings, Update};
use selfmotion_model::{
    Dynamics, InertiaCertificate, ModelError, PaperArm, PlanarArm, PlanarLink, Plane,
};
use std::hint::black_box;

/// Extra parameters of [`Padded`] (20 + 57 = 77) and their 4×4 blocks.
const EXTRA: usize = 57;
const EXTRA_BLOCKS: usize = 7;
const PER_EXTRA_BLOCK: usize = 8;

/// A synthetic model with p = 77: a planar arm (its M, N, Ṁ) plus `EXTRA`
/// parameters that enter only `N`, each as `φ_i sin(θ_j + i/10) θ̇_j` in row
/// `j = i mod n`. Linear in the parameters, with `M` from the arm alone.
struct Padded {
    arm: PlanarArm,
}

impl Padded {
    fn base(&self) -> usize {
        self.arm.num_parameters()
    }

    /// The arm's certificate padded with zero matrices, and seven 4×4 blocks
    /// on the extra parameters (diagonal entries and the first row's
    /// off-diagonals `(0, 1), (0, 2), (0, 3), (1, 2)`, eight parameters each);
    /// the last extra parameter is free.
    fn certificate(&self) -> InertiaCertificate {
        let (n, base) = (self.arm.dof(), self.base());
        let p = base + EXTRA;
        let arm = self.arm.inertia_certificate();
        let mut first = arm.blocks[0].clone();
        first.resize(p, Mat::zeros(n, n));
        let mut blocks = vec![first];
        for b in 0..EXTRA_BLOCKS {
            blocks.push(
                (0..p)
                    .map(|i| {
                        let mut a = Mat::<f64>::zeros(4, 4);
                        let local = i.wrapping_sub(base + b * PER_EXTRA_BLOCK);
                        match local {
                            0..4 => a[(local, local)] = 1.0,
                            4..PER_EXTRA_BLOCK => {
                                let (r, c) = [(0, 1), (0, 2), (0, 3), (1, 2)][local - 4];
                                a[(r, c)] = 1.0;
                                a[(c, r)] = 1.0;
                            }
                            _ => {}
                        }
                        a
                    })
                    .collect(),
            );
        }
        InertiaCertificate {
            blocks,
            scale: arm.scale,
        }
    }

    /// The arm's parameters, then 1 for the blocks' diagonals, 0.1 elsewhere.
    fn parameters(&self) -> Col<f64> {
        let phi = self.arm.parameters();
        let base = self.base();
        Col::from_fn(base + EXTRA, |i| {
            if i < base {
                phi[i]
            } else if (i - base) % PER_EXTRA_BLOCK < 4 {
                1.0
            } else {
                0.1
            }
        })
    }
}

impl Dynamics for Padded {
    type Workspace = <PlanarArm as Dynamics>::Workspace;

    fn dof(&self) -> usize {
        self.arm.dof()
    }

    fn num_parameters(&self) -> usize {
        self.base() + EXTRA
    }

    fn workspace(&self) -> Self::Workspace {
        self.arm.workspace()
    }

    fn inertia_regressor(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let base = self.base();
        out.rb_mut().subcols_mut(base, EXTRA).fill(0.0);
        self.arm
            .inertia_regressor(ws, theta, v, out.subcols_mut(0, base))
    }

    fn nonlinear_regressor(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let (n, base) = (self.dof(), self.base());
        self.arm
            .nonlinear_regressor(ws, theta, dtheta, out.rb_mut().subcols_mut(0, base))?;
        let mut extra = out.subcols_mut(base, EXTRA);
        extra.fill(0.0);
        for i in 0..EXTRA {
            let j = i % n;
            extra[(j, i)] = (theta[j] + 0.1 * i as f64).sin() * dtheta[j];
        }
        Ok(())
    }

    fn inertia_rate_regressor(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        v: ColRef<'_, f64>,
        mut out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let base = self.base();
        out.rb_mut().subcols_mut(base, EXTRA).fill(0.0);
        self.arm
            .inertia_rate_regressor(ws, theta, dtheta, v, out.subcols_mut(0, base))
    }

    fn inertia(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        self.arm
            .inertia(ws, theta, phi.subrows(0, self.base()), out)
    }

    fn nonlinear(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        mut out: ColMut<'_, f64>,
    ) -> Result<(), ModelError> {
        let (n, base) = (self.dof(), self.base());
        self.arm
            .nonlinear(ws, theta, dtheta, phi.subrows(0, base), out.rb_mut())?;
        for i in 0..EXTRA {
            let j = i % n;
            out[j] += phi[base + i] * (theta[j] + 0.1 * i as f64).sin() * dtheta[j];
        }
        Ok(())
    }

    fn inertia_rate(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        phi: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), ModelError> {
        self.arm
            .inertia_rate(ws, theta, dtheta, phi.subrows(0, self.base()), out)
    }
}

/// One evaluation and derivative of the estimator on `model`, with the
/// least-squares gain in each of its three forms (the information form under
/// the plain `name`, the others as `name/covariance`, `name/square_root`).
fn bench_estimator<D: Dynamics>(
    c: &mut Criterion,
    name: &str,
    model: &D,
    phi: &Col<f64>,
    certificate: InertiaCertificate,
) {
    for (form, update) in [
        ("", Update::LeastSquares),
        ("/covariance", Update::LeastSquaresCovariance),
        ("/square_root", Update::LeastSquaresSquareRoot),
    ] {
        bench_form(
            c,
            &format!("{name}{form}"),
            model,
            phi,
            certificate.clone(),
            update,
        );
    }
}

/// [`bench_estimator`] for one law.
fn bench_form<D: Dynamics>(
    c: &mut Criterion,
    name: &str,
    model: &D,
    phi: &Col<f64>,
    certificate: InertiaCertificate,
    update: Update,
) {
    let (n, p) = (model.dof(), model.num_parameters());
    let set = AdmissibleSet::new(certificate, 1e-4, 1e-4).expect("valid set");
    let settings = EstimatorSettings {
        update,
        ..EstimatorSettings::default()
    };
    let mut est = Estimator::new(n, p, settings, set).expect("valid estimator");
    let mut ws = model.workspace();
    let th = Col::<f64>::from_fn(n, |i| 0.3 + 0.4 * i as f64);
    let dth = Col::<f64>::from_fn(n, |i| 0.5 - 0.2 * i as f64);
    let phi_hat = Col::<f64>::from_fn(p, |i| 0.9 * phi[i]);
    let gamma = Mat::<f64>::identity(p, p);
    let mut state = vec![0.0; est.layout().dim()];
    est.initial_state(
        model,
        &mut ws,
        th.as_ref(),
        dth.as_ref(),
        phi_hat.as_ref(),
        gamma.as_ref(),
        &mut state,
    )
    .expect("initial state");
    let tau_f = est.layout().filtered_torque();
    for (k, slot) in state[tau_f].iter_mut().enumerate() {
        *slot = 0.1 * (k as f64 + 1.0);
    }
    let tau = Col::<f64>::from_fn(n, |i| 0.2 * i as f64);
    let mut dstate = vec![0.0; state.len()];
    let mut thetas = common::Alternating::new(th.as_ref());
    let mut states = state::AlternatingState::new(&state, est.layout().gain().start);
    c.bench_function(&format!("{name}/evaluate+write_derivative"), |b| {
        b.iter(|| {
            let state = states.next();
            est.evaluate(
                model,
                &mut ws,
                black_box(thetas.next()),
                black_box(dth.as_ref()),
                black_box(state),
            )
            .expect("evaluates");
            est.write_derivative(tau.as_ref(), state, &mut dstate)
                .expect("writes");
        })
    });
}

fn estimation(c: &mut Criterion) {
    let paper = PaperArm;
    let phi = PaperArm::parameters_from_links(&PaperArm::links());
    bench_estimator(c, "paper_arm", &paper, &phi, paper.inertia_certificate());
    let links: Vec<PlanarLink> = (0..7)
        .map(|i| PlanarLink {
            length: 0.3 - 0.02 * i as f64,
            mass: 3.0 - 0.3 * i as f64,
            com: 0.15 - 0.01 * i as f64,
            inertia: 0.02,
            friction: 2.0,
        })
        .collect();
    let arm = PlanarArm::new(&links, Plane::Horizontal).expect("physical arm");
    let phi = arm.parameters();
    let certificate = arm.inertia_certificate();
    bench_estimator(c, "planar_7_link", &arm, &phi, certificate);
    let padded = Padded { arm };
    let (phi, certificate) = (padded.parameters(), padded.certificate());
    bench_estimator(c, "padded_7_link_p77", &padded, &phi, certificate);
}

criterion_group!(benches, estimation);
criterion_main!(benches);
