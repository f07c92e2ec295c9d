//! Issue 12, "the controller step is all-or-nothing": regression tests.
//!
//! - A failed `Controller::step` (or `step_with_applied_torque`) left NaN in
//!   `torque()` and the failed step's values in `diagnostics()`, both
//!   documented as "the last successful step". Each stage is made to fail
//!   (bad input, task map, singular `J`, estimator, an overflow inside the
//!   task-space law, a non-finite torque) and the torque, the diagnostics and
//!   `dstate` must keep the bits of the last good step; the next good step
//!   must give the bits of a controller that never failed.
//! - An overflow inside the step came back as another layer's argument error
//!   (`Argument(NonFinite { what: "r" })`); it is a `NonFiniteSignal` naming
//!   the signal.
//! - Output buffers were checked as if they were inputs (`tracking_errors`
//!   refused an output holding NaN); outputs are written, never read.

mod controller_support;

use controller_support::{OwnedReference, col, paper_controller, paper_limits, paper_phi};
use faer::{Col, ColMut, ColRef, Mat, MatMut};
use selfmotion_control::null_space::{
    null_space_auxiliary_error, null_space_error, null_space_input,
};
use selfmotion_control::task_space::{
    auxiliary_error, auxiliary_input, estimation_input, filtered_error, task_input, tracking_errors,
};
use selfmotion_control::{
    AdmissibleSet, ControlError, Controller, Diagnostics, EstimationError, EstimatorChoice, Gains,
    JointLimits,
};
use selfmotion_kinematics::{KinematicsError, PlanarTask, PlanarTaskMap, TaskMap};
use selfmotion_model::PaperArm;
use std::cell::Cell;
use std::rc::Rc;

/// The paper's tip-position map, failing (as an orientation map can near its
/// singularity) while `fail` is set.
struct SwitchableMap {
    inner: PlanarTaskMap,
    fail: Rc<Cell<bool>>,
}

impl SwitchableMap {
    fn check(&self) -> Result<(), KinematicsError> {
        if self.fail.get() {
            return Err(KinematicsError::OrientationSingular {
                angle: 3.2,
                limit: 3.1,
            });
        }
        Ok(())
    }
}

impl TaskMap for SwitchableMap {
    type Workspace = <PlanarTaskMap as TaskMap>::Workspace;

    fn dof(&self) -> usize {
        self.inner.dof()
    }

    fn task_dim(&self) -> usize {
        self.inner.task_dim()
    }

    fn workspace(&self) -> Self::Workspace {
        self.inner.workspace()
    }

    fn position(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        out: ColMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.inner.position(ws, theta, out)
    }

    fn jacobian(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.check()?;
        self.inner.jacobian(ws, theta, out)
    }

    fn jacobian_rate(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.inner.jacobian_rate(ws, theta, dtheta, out)
    }

    fn jacobian_second_rate(
        &self,
        ws: &mut Self::Workspace,
        theta: ColRef<'_, f64>,
        u: ColRef<'_, f64>,
        w: ColRef<'_, f64>,
        out: MatMut<'_, f64>,
    ) -> Result<(), KinematicsError> {
        self.inner.jacobian_second_rate(ws, theta, u, w, out)
    }
}

type PaperController<M> = Controller<PaperArm, M, JointLimits>;

fn switchable_controller() -> (PaperController<SwitchableMap>, Rc<Cell<bool>>) {
    let fail = Rc::new(Cell::new(false));
    let map = SwitchableMap {
        inner: PlanarTaskMap::new(&PaperArm::LINK_LENGTHS, PlanarTask::Position).unwrap(),
        fail: Rc::clone(&fail),
    };
    let set = AdmissibleSet::new(PaperArm.inertia_certificate(), 1e-3, 1e-3).unwrap();
    let ctl = Controller::new(
        PaperArm,
        map,
        paper_limits(),
        Gains::paper(),
        set,
        EstimatorChoice::default(),
    )
    .unwrap();
    (ctl, fail)
}

/// The state at θ with θ̇, `φ̂ = ½φ`, `Γ = I`.
fn state_at<M: TaskMap>(ctl: &mut PaperController<M>, theta: &[f64], dtheta: &[f64]) -> Vec<f64> {
    let half = &paper_phi() * faer::Scale(0.5);
    let mut state = vec![0.0; ctl.layout().dim()];
    ctl.initial_state(
        col(theta).as_ref(),
        col(dtheta).as_ref(),
        half.as_ref(),
        Mat::identity(9, 9).as_ref(),
        &mut state,
    )
    .unwrap();
    state
}

fn bits(v: ColRef<'_, f64>) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Every number of the diagnostics, as bits.
fn diagnostics_bits(d: &Diagnostics) -> Vec<u64> {
    let vectors = [&d.x, &d.e, &d.de, &d.r, &d.y, &d.z, &d.de_n, &d.p, &d.phi_n];
    let scalars = [
        d.beta,
        d.y_a,
        d.sigma_min,
        d.mhat_min_eig,
        d.constraint,
        d.projection_weight,
    ];
    vectors
        .iter()
        .flat_map(|v| bits(v.as_ref()))
        .chain(scalars.iter().map(|s| s.to_bits()))
        .collect()
}

/// What a good step left: torque, diagnostics and dstate, as bits.
#[derive(Debug, PartialEq)]
struct Kept {
    torque: Vec<u64>,
    diagnostics: Vec<u64>,
}

fn kept<M: TaskMap>(ctl: &PaperController<M>) -> Kept {
    Kept {
        torque: bits(ctl.torque()),
        diagnostics: diagnostics_bits(ctl.diagnostics()),
    }
}

/// `state` with a filter state away from t0, so that `Y_f`, `z`, `u2` and
/// the update are nonzero.
fn moved_filter<M: TaskMap>(ctl: &PaperController<M>, state: &[f64]) -> Vec<f64> {
    let mut moved = state.to_vec();
    let filter = ctl.layout().filter();
    for (k, v) in moved[filter].iter_mut().enumerate() {
        *v += 0.05 * ((k as f64) * 0.7).sin();
    }
    moved
}

/// `state` with `τ_f = 1e300`: `z`, `φ̂̇` and every diagnostic stay finite
/// (about 1e303), but `(d/dt M̂) z = M(θ; φ̂̇) z + …` overflows, and with it
/// `u2` and the torque.
fn huge_filtered_torque<M: TaskMap>(ctl: &PaperController<M>, state: &[f64]) -> Vec<f64> {
    let mut huge = state.to_vec();
    let tau_f = ctl.layout().filtered_torque();
    huge[tau_f].fill(1e300);
    huge
}

const THETA: [f64; 3] = [0.6, 0.7, 2.0];
const DTHETA: [f64; 3] = [0.1, -0.2, 0.3];

fn reference() -> OwnedReference {
    OwnedReference::new(&[0.3, 0.4], &[0.01, 0.05], &[-0.005, 0.0])
}

#[test]
fn issue_12_failed_step_keeps_the_last_good_torque_and_diagnostics() {
    let (mut ctl, fail) = switchable_controller();
    let state = state_at(&mut ctl, &THETA, &DTHETA);
    let moved = moved_filter(&ctl, &state);
    let (theta, dtheta) = (col(&THETA), col(&DTHETA));
    let good = reference();
    let mut dstate = vec![0.0; state.len()];
    ctl.step(
        theta.as_ref(),
        dtheta.as_ref(),
        good.as_ref(),
        &moved,
        &mut dstate,
    )
    .unwrap();
    let last = kept(&ctl);
    assert!(ctl.torque().norm_max() > 0.0 && ctl.diagnostics().z.norm_max() > 0.0);

    // One failure per stage, each after the same good step.
    let stretched = col(&[0.5, 0.0, 0.0]); // σ_min(J) = 0 < δ
    let mut not_pd = moved.clone();
    not_pd[0] = -1.0; // φ1 < 0: M̂ has no Cholesky factor
    let overflow_r = OwnedReference::new(&[1e308, 0.4], &[0.0, 0.05], &[0.0, 0.0]);
    let huge_tau_f = huge_filtered_torque(&ctl, &moved);
    let nan = col(&[f64::NAN, 0.7, 2.0]);
    type Case<'a> = (&'a str, ColRef<'a, f64>, &'a OwnedReference, &'a [f64]);
    let cases: [Case; 6] = [
        ("bad input", nan.as_ref(), &good, &moved),
        ("task map", theta.as_ref(), &good, &moved),
        ("singular J", stretched.as_ref(), &good, &moved),
        ("estimator", theta.as_ref(), &good, &not_pd),
        ("overflow in r", theta.as_ref(), &overflow_r, &moved),
        ("non-finite torque", theta.as_ref(), &good, &huge_tau_f),
    ];
    for (stage, theta_k, reference_k, state_k) in cases {
        fail.set(stage == "task map");
        let mut dstate_k = vec![f64::MAX; state.len()];
        let err = ctl
            .step(
                theta_k,
                dtheta.as_ref(),
                reference_k.as_ref(),
                state_k,
                &mut dstate_k,
            )
            .unwrap_err();
        let expected = match stage {
            "bad input" => matches!(err, ControlError::Argument(_)),
            "task map" => matches!(
                err,
                ControlError::Kinematics(KinematicsError::OrientationSingular { .. })
            ),
            "singular J" => matches!(
                err,
                ControlError::Kinematics(KinematicsError::Singular { .. })
            ),
            "estimator" => matches!(
                err,
                ControlError::Estimation(EstimationError::InertiaNotPositiveDefinite { .. })
            ),
            "overflow in r" => {
                matches!(err, ControlError::NonFiniteSignal { what: "r", value } if value.is_infinite())
            }
            _ => {
                matches!(err, ControlError::NonFiniteSignal { what: "torque", value } if !value.is_finite())
            }
        };
        assert!(expected, "{stage}: {err:?}");
        assert_eq!(kept(&ctl), last, "{stage}: torque or diagnostics changed");
        assert!(
            dstate_k.iter().all(|&v| v == f64::MAX),
            "{stage}: dstate written on error"
        );

        // The same through step_with_applied_torque.
        let applied = col(&[1.0, -0.5, 0.25]);
        let mut dstate_k = vec![f64::MAX; state.len()];
        assert!(
            ctl.step_with_applied_torque(
                theta_k,
                dtheta.as_ref(),
                reference_k.as_ref(),
                state_k,
                &mut dstate_k,
                applied.as_ref(),
            )
            .is_err(),
            "{stage}"
        );
        assert_eq!(kept(&ctl), last, "{stage}, applied torque");
        assert!(dstate_k.iter().all(|&v| v == f64::MAX), "{stage}, applied");
    }
    fail.set(false);

    // A non-finite applied torque is refused at the boundary too.
    let mut dstate_k = vec![f64::MAX; state.len()];
    let bad_applied = col(&[1.0, f64::INFINITY, 0.0]);
    assert!(
        ctl.step_with_applied_torque(
            theta.as_ref(),
            dtheta.as_ref(),
            good.as_ref(),
            &moved,
            &mut dstate_k,
            bad_applied.as_ref(),
        )
        .is_err()
    );
    assert_eq!(kept(&ctl), last, "non-finite applied torque");
    assert!(dstate_k.iter().all(|&v| v == f64::MAX));

    // After all the failures, a good step gives the bits of a controller that
    // never failed.
    let mut again = vec![0.0; state.len()];
    ctl.step(
        theta.as_ref(),
        dtheta.as_ref(),
        good.as_ref(),
        &moved,
        &mut again,
    )
    .unwrap();
    let (mut fresh, _) = switchable_controller();
    let _ = state_at(&mut fresh, &THETA, &DTHETA);
    let mut fresh_dstate = vec![0.0; state.len()];
    fresh
        .step(
            theta.as_ref(),
            dtheta.as_ref(),
            good.as_ref(),
            &moved,
            &mut fresh_dstate,
        )
        .unwrap();
    assert_eq!(kept(&ctl), kept(&fresh));
    assert_eq!(kept(&ctl), last);
    let to_bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    assert_eq!(to_bits(&again), to_bits(&fresh_dstate));
    assert_eq!(to_bits(&again), to_bits(&dstate));
}

#[test]
fn issue_12_a_step_before_any_success_keeps_zero_torque() {
    let mut ctl = paper_controller(Gains::paper());
    let state = state_at(&mut ctl, &THETA, &DTHETA);
    let mut dstate = vec![0.0; state.len()];
    let huge = huge_filtered_torque(&ctl, &moved_filter(&ctl, &state));
    let err = ctl
        .step(
            col(&THETA).as_ref(),
            col(&DTHETA).as_ref(),
            reference().as_ref(),
            &huge,
            &mut dstate,
        )
        .unwrap_err();
    assert!(
        matches!(err, ControlError::NonFiniteSignal { what: "torque", .. }),
        "{err:?}"
    );
    assert!(ctl.torque().iter().all(|&t| t.to_bits() == 0));
    assert!(ctl.diagnostics().e.iter().all(|&e| e.to_bits() == 0));
}

#[test]
fn issue_12_13_overflow_is_a_non_finite_signal_not_an_argument_error() {
    let mut ctl = paper_controller(Gains::paper());
    let state = state_at(&mut ctl, &THETA, &DTHETA);
    let mut dstate = vec![0.0; state.len()];
    // x_d = 1e308 is a finite, valid input: e = x_d − x is finite and
    // r = ė + σ1 e overflows. Before the fix: Argument(NonFinite { what: "r" }).
    let overflow = OwnedReference::new(&[1e308, 0.4], &[0.0, 0.05], &[0.0, 0.0]);
    let err = ctl
        .step(
            col(&THETA).as_ref(),
            col(&DTHETA).as_ref(),
            overflow.as_ref(),
            &state,
            &mut dstate,
        )
        .unwrap_err();
    match err {
        ControlError::NonFiniteSignal { what, value } => {
            assert_eq!(what, "r");
            assert_eq!(value, f64::INFINITY);
        }
        other => panic!("expected NonFiniteSignal for r, got {other:?}"),
    }
    assert_eq!(err.to_string(), "r is not finite (inf)");
}

#[test]
fn issue_12_outputs_holding_nan_are_written_not_refused() {
    let gains = Gains::paper();
    let (m, n, p) = (2, 3, 4);
    let seq = |len: usize, a: f64| Col::from_fn(len, |i| a + 0.1 * i as f64);
    let mat = |r: usize, c: usize, a: f64| {
        Mat::from_fn(r, c, |i, j| a + 0.1 * i as f64 - 0.05 * j as f64)
    };
    let nan = |len: usize| Col::from_fn(len, |_| f64::NAN);
    let (x_d, dx_d, x, ddx_d) = (seq(m, 0.3), seq(m, 0.01), seq(m, 0.2), seq(m, -0.1));
    let (jac, jac_rate) = (mat(m, n, 0.5), mat(m, n, -0.2));
    let (dtheta, z) = (seq(n, 0.1), seq(n, -0.3));

    let (mut e, mut de) = (nan(m), nan(m));
    tracking_errors(
        x_d.as_ref(),
        dx_d.as_ref(),
        x.as_ref(),
        jac.as_ref(),
        dtheta.as_ref(),
        e.as_mut(),
        de.as_mut(),
    )
    .unwrap();
    assert_eq!(e, &x_d - &x);
    let want_de = &dx_d - &jac * &dtheta;
    assert!((&de - &want_de).norm_max() < 1e-15);

    let mut r = nan(m);
    filtered_error(e.as_ref(), de.as_ref(), &gains, r.as_mut()).unwrap();
    assert!((&r - (&de + &e * gains.sigma1())).norm_max() < 1e-15);
    let mut y = nan(m);
    auxiliary_error(r.as_ref(), jac.as_ref(), z.as_ref(), &gains, y.as_mut()).unwrap();
    assert!(y.iter().all(|v| v.is_finite()));
    let mut u_aux = nan(m);
    auxiliary_input(
        jac.as_ref(),
        jac_rate.as_ref(),
        z.as_ref(),
        &gains,
        u_aux.as_mut(),
    )
    .unwrap();
    let mut u1 = nan(m);
    task_input(
        ddx_d.as_ref(),
        e.as_ref(),
        de.as_ref(),
        jac_rate.as_ref(),
        dtheta.as_ref(),
        u_aux.as_ref(),
        &gains,
        u1.as_mut(),
    )
    .unwrap();
    assert!(u1.iter().all(|v| v.is_finite()));
    let mut u2 = nan(n);
    estimation_input(
        mat(n, p, 0.1).as_ref(),
        seq(p, 0.2).as_ref(),
        z.as_ref(),
        &gains,
        u2.as_mut(),
    )
    .unwrap();
    assert!(u2.iter().all(|v| v.is_finite()));

    let projector = mat(n, n, 0.3);
    let mut de_n = nan(n);
    null_space_error(projector.as_ref(), dtheta.as_ref(), de_n.as_mut()).unwrap();
    let mut p_err = nan(n);
    null_space_auxiliary_error(
        de_n.as_ref(),
        projector.as_ref(),
        z.as_ref(),
        &gains,
        p_err.as_mut(),
    )
    .unwrap();
    let (mut work, mut phi_n) = (nan(n), nan(n));
    null_space_input(
        projector.as_ref(),
        mat(n, n, -0.1).as_ref(),
        z.as_ref(),
        p_err.as_ref(),
        z.as_ref(),
        dtheta.as_ref(),
        &gains,
        work.as_mut(),
        phi_n.as_mut(),
    )
    .unwrap();
    assert!(
        de_n.iter()
            .chain(p_err.iter())
            .chain(phi_n.iter())
            .all(|v| v.is_finite())
    );

    // Inputs are still checked: a NaN input is refused, naming it.
    let err = filtered_error(nan(m).as_ref(), de.as_ref(), &gains, r.as_mut()).unwrap_err();
    assert!(matches!(err, ControlError::Argument(_)), "{err:?}");
}
