//! One `Controller::step` on a serial chain with joint limits, set up the way
//! benches/panda.rs and benches/scaling.rs time it: tool-position task
//! (m = 3), normalized joint-limit sub-task, the paper's gains, the admissible
//! set at a quarter of the true parameters' `H(φ)`, `φ̂(t0) = 0.8 φ`, and
//! `x_d` at the tool's position. Needs `mod common` and
//! `#[path = "common/state.rs"] mod state` beside it.

use crate::common::Alternating;
use crate::state::AlternatingState;
use faer::{Col, ColRef, Mat};
use selfmotion_control::{Controller, EstimatorChoice, Gains, JointLimits, Reference};
use selfmotion_estimation::{AdmissibleSet, Update};
use selfmotion_kinematics::{ChainTaskMap, TaskMap};
use selfmotion_model::chain::SerialChain;
use selfmotion_model::{ChainDynamics, Dynamics, Friction};

/// The initial estimate `φ̂(t0)` as a fraction of the true parameters.
pub const INITIAL_FRACTION: f64 = 0.8;

/// The controller of one chain and the inputs of its steps.
pub struct ChainStep {
    controller: Controller<ChainDynamics, ChainTaskMap, JointLimits>,
    thetas: Alternating,
    dtheta: Col<f64>,
    /// `Some` under least squares: a new `R` at every step, as off the
    /// admissible set's boundary. `None` under the gradient law, whose `R`
    /// never changes (its factor is reused, as in a run).
    states: Option<AlternatingState>,
    state: Vec<f64>,
    x_d: Col<f64>,
    dx_d: Col<f64>,
    ddx_d: Col<f64>,
    dstate: Vec<f64>,
}

/// The admissible set at a quarter of the true parameters'
/// `H(φ) = 1/Σtr(B_k⁻¹)` (both bounds), which `φ̂(t0)` lies well inside.
pub fn admissible_set(model: &ChainDynamics) -> AdmissibleSet {
    let certificate = model.inertia_certificate(0.1).unwrap();
    let h_true = AdmissibleSet::new(certificate.clone(), 1e-12, 1e-12)
        .unwrap()
        .evaluate(model.parameters().as_ref())
        .unwrap()
        + 1e-12;
    AdmissibleSet::new(certificate, 0.25 * h_true, 0.25 * h_true).unwrap()
}

impl ChainStep {
    /// The controller of `chain` (every joint limited; viscous friction, so
    /// p = 11n) with the estimator's `update` and `Γ(t0) = gamma0 · I`, to be
    /// stepped at `θ` (alternated with `θ + 1e-9`) and `θ̇`.
    pub fn new(
        chain: &SerialChain,
        theta: ColRef<'_, f64>,
        dtheta: ColRef<'_, f64>,
        update: Update,
        gamma0: f64,
    ) -> Self {
        let model = ChainDynamics::new(chain.clone(), Friction::Viscous).unwrap();
        let task = ChainTaskMap::new(chain).unwrap();
        let (p, m) = (model.num_parameters(), task.task_dim());
        let limits = chain.limits().unwrap();
        let sub_task = JointLimits::normalized(
            &limits.iter().map(|l| l[0]).collect::<Vec<_>>(),
            &limits.iter().map(|l| l[1]).collect::<Vec<_>>(),
        )
        .unwrap();
        let mut x_d = Col::<f64>::zeros(m);
        task.position(&mut task.workspace(), theta, x_d.as_mut())
            .unwrap();
        let phi_hat0 = model.parameters() * faer::Scale(INITIAL_FRACTION);
        let set = admissible_set(&model);
        let mut controller = Controller::new(
            model,
            task,
            sub_task,
            Gains::paper(),
            set,
            EstimatorChoice { update },
        )
        .unwrap();
        let mut state = vec![0.0; controller.layout().dim()];
        controller
            .initial_state(
                theta,
                dtheta,
                phi_hat0.as_ref(),
                (Mat::<f64>::identity(p, p) * faer::Scale(gamma0)).as_ref(),
                &mut state,
            )
            .unwrap();
        let states = match update {
            Update::Gradient => None,
            _ => Some(AlternatingState::new(
                &state,
                controller.layout().gain().start,
            )),
        };
        Self {
            thetas: Alternating::new(theta),
            dtheta: dtheta.to_owned(),
            states,
            dstate: vec![0.0; state.len()],
            state,
            x_d,
            dx_d: Col::from_fn(m, |i| 0.05 * (i as f64 + 1.0)),
            ddx_d: Col::from_fn(m, |i| -0.01 * i as f64),
            controller,
        }
    }

    /// The controller.
    pub fn controller(&self) -> &Controller<ChainDynamics, ChainTaskMap, JointLimits> {
        &self.controller
    }

    /// The inputs of the next step: `θ` (the other one than last time), `θ̇`
    /// and the state (under least squares, the other gain state than last time).
    pub fn inputs(&mut self) -> (ColRef<'_, f64>, ColRef<'_, f64>, &[f64]) {
        let state = next_state(&mut self.states, &self.state);
        (self.thetas.next(), self.dtheta.as_ref(), state)
    }

    /// One `Controller::step` at the next inputs.
    pub fn step(&mut self) {
        let reference = Reference {
            position: std::hint::black_box(self.x_d.as_ref()),
            velocity: self.dx_d.as_ref(),
            acceleration: self.ddx_d.as_ref(),
        };
        let state = next_state(&mut self.states, &self.state);
        self.controller
            .step(
                std::hint::black_box(self.thetas.next()),
                self.dtheta.as_ref(),
                reference,
                state,
                &mut self.dstate,
            )
            .unwrap();
    }
}

/// The state of the next step: the other of the alternating ones, or the
/// one state.
fn next_state<'a>(states: &'a mut Option<AlternatingState>, state: &'a [f64]) -> &'a [f64] {
    match states {
        Some(states) => states.next(),
        None => state,
    }
}
