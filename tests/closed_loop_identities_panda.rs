//! The closed loop's exact identities (ERRATA, "Exact identities") on the
//! 7-joint Franka Panda (`robots/panda.urdf`, p = 77) with the 3-D tool task,
//! built by `ChainScenario::panda`, each its own test: (A3), (44)/(45),
//! (55)/(D5) and (C3), for k_s = 2 and 0, from θ̇(t0) ≠ 0 and the scenario's
//! wrong estimate over [0, 1.5] s; M̂ positive definite throughout; plus energy
//! conservation of the free Panda along a DOPRI5 trajectory.
//!
//! Tolerance rule: `closed_loop_common` (accepted steps × (RTOL·scale + ATOL)).

mod closed_loop_common;

use closed_loop_common as common;
use faer::linalg::solvers::Solve;
use faer::{Col, ColRef, Mat};
use selfmotion::model::{ChainDynamics, Dynamics};
use selfmotion::sim::{
    ChainEstimate, ChainScenario, Control, Dopri5, Integrator, OdeSystem, Output, Recording,
    RobotSource, simulate,
};
use std::sync::OnceLock;

/// Run length (s) and sample interval (s).
const T1: f64 = 1.5;
const DT: f64 = 0.002;
/// `Γ(t0) = GAMMA0 · I₇₇`. The demo's 0.02 makes the least-squares dynamics
/// stiff (about 2 500 DOPRI5 steps per simulated second); 0.001 keeps a run
/// near 1 s at opt-level 1 (measured), and leaves the projection inactive over
/// long stretches, where (C3) is checked.
const GAMMA0: f64 = 0.001;
/// The shortest projection-free stretch (s) each run must have, so that (C3)
/// is checked over a quarter of the run; measured: the longest stretch is
/// 0.65 s with k_s = 2 (the projection acts in bursts after that).
const MIN_STRETCH: f64 = 0.25 * T1;

fn urdf() -> RobotSource {
    RobotSource::File(concat!(env!("CARGO_MANIFEST_DIR"), "/robots/panda.urdf").into())
}

fn scenario(k_s: f64) -> ChainScenario {
    ChainScenario::panda(urdf(), k_s, GAMMA0).expect("valid scenario")
}

/// One run: its k_s, recording and the set's bound scale·μ on `M̂`.
struct Run {
    k_s: f64,
    recording: Recording,
    mhat_bound: f64,
}

impl Run {
    fn label(&self) -> String {
        format!("Panda, k_s {}", self.k_s)
    }
}

/// The two runs (k_s = 2, 0), computed once per test binary.
fn runs() -> &'static [Run] {
    static RUNS: OnceLock<Vec<Run>> = OnceLock::new();
    RUNS.get_or_init(|| {
        [2.0, 0.0]
            .into_iter()
            .map(|k_s| {
                let s = scenario(k_s);
                let (mut closed_loop, y0) = s.build().expect("valid scenario");
                let certificate = s
                    .setup()
                    .expect("valid setup")
                    .dynamics
                    .inertia_certificate(s.length_scale)
                    .expect("revolute chain");
                let recording = simulate(&mut closed_loop, &y0, 0.0, T1, DT, common::options())
                    .expect("valid run");
                Run {
                    k_s,
                    recording,
                    mhat_bound: certificate.scale * s.margin,
                }
            })
            .collect()
    })
}

#[test]
fn every_run_completes_with_mhat_positive_definite() {
    for run in runs() {
        let failure = &run.recording.failure;
        assert!(failure.is_none(), "{}: {failure:?}", run.label());
        let eig = common::column(&run.recording.table, "mhat_min_eig");
        let min = eig.iter().copied().fold(f64::INFINITY, f64::min);
        eprintln!(
            "{}: min lambda_min(M-hat) {min:.3e}, bound {:.3e}",
            run.label(),
            run.mhat_bound
        );
        assert!(
            min > 0.0 && min >= run.mhat_bound,
            "{}: λ_min(M̂) = {min}",
            run.label()
        );
    }
}

#[test]
fn filter_identity_a3_holds() {
    for run in runs() {
        common::assert_filter_identity(&run.label(), &run.recording, 7);
    }
}

#[test]
fn y_decays_as_eq_44_45() {
    for run in runs() {
        common::assert_y_decay(&run.label(), &run.recording, 3, 8.0);
    }
}

#[test]
fn p_norm_decays_as_eq_55_d5() {
    for run in runs() {
        let p0 = common::assert_p_decay(&run.label(), &run.recording, 8.0);
        assert!(p0 > 1e-2, "{}: p(t0) = {p0} should be nonzero", run.label());
    }
}

#[test]
fn lyapunov_balance_c3_holds_while_projection_inactive() {
    for run in runs() {
        let longest = common::assert_lyapunov_balance(&run.label(), &run.recording);
        assert!(
            longest >= MIN_STRETCH,
            "{}: longest stretch {longest} s",
            run.label()
        );
    }
}

/// The sub-task is felt: the joint paths with k_s = 2 and 0 differ.
#[test]
fn sub_task_changes_the_motion() {
    let runs = runs();
    let theta = |run: &Run| common::vectors(&run.recording.table, "theta", 7);
    let gap = theta(&runs[0])
        .iter()
        .zip(&theta(&runs[1]))
        .flat_map(|(a, b)| a.iter().zip(b).map(|(x, y)| (x - y).abs()))
        .fold(0.0, f64::max);
    assert!(gap > 1e-2, "joint paths differ by only {gap} rad");
}

/// The free Panda: `M(θ)θ̈ + N(θ,θ̇) = 0` with the true φ and friction set to
/// zero, state `[θ, θ̇]`.
struct FreeArm {
    model: ChainDynamics,
    ws: <ChainDynamics as Dynamics>::Workspace,
    phi: Col<f64>,
    mass: Mat<f64>,
    bias: Col<f64>,
}

impl OdeSystem for FreeArm {
    type Error = selfmotion::model::ModelError;
    fn dim(&self) -> usize {
        14
    }
    fn rhs(&mut self, _t: f64, y: &[f64], dy: &mut [f64]) -> Result<(), Self::Error> {
        let theta = ColRef::from_slice(&y[..7]);
        let dtheta = ColRef::from_slice(&y[7..]);
        let phi = self.phi.as_ref();
        self.model
            .inertia(&mut self.ws, theta, phi, self.mass.as_mut())?;
        self.model
            .nonlinear(&mut self.ws, theta, dtheta, phi, self.bias.as_mut())?;
        let rhs = Mat::from_fn(7, 1, |i, _| -self.bias[i]);
        let accel = self
            .mass
            .llt(faer::Side::Lower)
            .expect("M is SPD")
            .solve(rhs);
        dy[..7].copy_from_slice(&y[7..]);
        for i in 0..7 {
            dy[7 + i] = accel[(i, 0)];
        }
        Ok(())
    }
}

/// Kinetic `½ θ̇ᵀ M θ̇` and potential `−Σᵢ mᵢ gᵀ cᵢ(θ)` energy (J), `cᵢ` body
/// `i`'s world centre of mass, computed from the poses (not from `N`).
fn energies(arm: &mut FreeArm, y: &[f64]) -> (f64, f64) {
    let theta = ColRef::from_slice(&y[..7]);
    arm.model
        .inertia(&mut arm.ws, theta, arm.phi.as_ref(), arm.mass.as_mut())
        .expect("valid state");
    let kinetic = 0.5
        * (0..7)
            .map(|i| {
                (0..7)
                    .map(|j| y[7 + i] * arm.mass[(i, j)] * y[7 + j])
                    .sum::<f64>()
            })
            .sum::<f64>();
    let chain = arm.model.chain();
    let mut poses = vec![*chain.base(); 7];
    chain.body_poses(&y[..7], &mut poses).expect("valid state");
    let g = chain.gravity();
    // gᵀ(R (m c) + m t) = (Rᵀg)·(m c) + m gᵀt for body frame (R, t).
    let potential = -chain
        .bodies()
        .iter()
        .zip(&poses)
        .map(|(body, pose)| {
            let pi = body.parameters();
            let local_g = pose.rotation.inverse_transform_vector(g);
            let first_moment = local_g[0] * pi[1] + local_g[1] * pi[2] + local_g[2] * pi[3];
            first_moment + pi[0] * g.dot(&pose.translation.vector)
        })
        .sum::<f64>();
    (kinetic, potential)
}

/// With τ = 0 and no friction, `T + V` is conserved along the trajectory.
/// DOPRI5 keeps each step's local error below `RTOL·|y| + ATOL`; the energy
/// error it causes is the state error times `∂E/∂y`, so the drift is accepted
/// up to the common rule with the scale `max_t (T + |V|)` (J): accepted steps
/// × (RTOL·scale + ATOL).
#[test]
fn free_panda_conserves_energy() {
    let s = scenario(0.0);
    let setup = s.setup().expect("valid setup");
    let model = setup.dynamics;
    let mut phi = model.parameters();
    for i in 70..77 {
        phi[i] = 0.0;
    }
    let ws = model.workspace();
    let mut arm = FreeArm {
        model,
        ws,
        phi,
        mass: Mat::zeros(7, 7),
        bias: Col::zeros(7),
    };
    let mut y0 = setup.theta0.clone();
    y0.extend([0.5, -0.4, 0.6, 0.3, -0.8, 0.7, 1.0]);
    let mut solver = Dopri5::new(14, common::options()).expect("valid options");
    let mut states = Vec::new();
    let outcome = solver
        .integrate(
            &mut arm,
            0.0,
            &y0,
            1.0,
            Output::Grid { dt: 0.01 },
            |_, y| {
                states.push(y.to_vec());
                Ok(Control::Continue)
            },
        )
        .expect("the free arm integrates");
    assert_eq!(outcome.t, 1.0);
    let energy: Vec<(f64, f64)> = states.iter().map(|y| energies(&mut arm, y)).collect();
    let total = |e: &(f64, f64)| e.0 + e.1;
    let drift = energy
        .iter()
        .map(|e| (total(e) - total(&energy[0])).abs())
        .fold(0.0, f64::max);
    let scale = energy.iter().map(|e| e.0 + e.1.abs()).fold(0.0, f64::max);
    let swing = energy
        .iter()
        .map(|e| (e.0 - energy[0].0).abs())
        .fold(0.0, f64::max);
    let steps = solver.stats().accepted_steps as f64;
    let bound = steps * (common::RTOL * scale + common::ATOL);
    eprintln!(
        "energy drift {drift:.2e} J, bound {bound:.2e} J, scale {scale:.2e} J, kinetic swing {swing:.2e} J"
    );
    // The motion exchanges kinetic and potential energy: the test sees gravity.
    assert!(swing > 1.0, "kinetic energy changed by only {swing} J");
    assert!(drift <= bound, "energy drift {drift} J > bound {bound} J");
}

/// Bad inputs come back as errors, never panics.
#[test]
fn scenario_rejects_bad_inputs() {
    let mut s = scenario(2.0);
    s.theta0[3] = 0.0; // joint 4's limits are [−3.0718, −0.0698] rad
    assert!(s.build().is_err(), "theta0 outside a limit");
    let mut s = scenario(2.0);
    s.theta0.pop();
    assert!(s.build().is_err(), "short theta0");
    let mut s = scenario(2.0);
    s.tool = "no_such_frame".into();
    assert!(s.build().is_err(), "unknown tool");
    let mut s = scenario(2.0);
    s.curve.axes = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0]];
    assert!(s.build().is_err(), "parallel curve axes");
    let mut s = scenario(2.0);
    s.curve.period = 0.0;
    assert!(s.build().is_err(), "zero period");
    let mut s = scenario(2.0);
    s.initial_estimate = ChainEstimate::BodyFactors(vec![1.0; 6]);
    assert!(s.build().is_err(), "six body factors");
    let mut s = scenario(2.0);
    s.initial_estimate = ChainEstimate::BodyFactors(vec![0.01; 7]);
    assert!(s.build().is_err(), "estimate outside the admissible set");
    let mut s = scenario(2.0);
    s.length_scale = f64::NAN;
    assert!(s.build().is_err(), "NaN length scale");
}
