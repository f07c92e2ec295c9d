//! Saturating drives (`ClosedLoop::with_torque_limits`): the plant receives the
//! controller's torque clamped to its limits, and the filtered torque (32)
//! filters the clamped torque. The estimator's identities then still hold
//! exactly: (A3) τ_f = Y_f φ, and with it z = M̂⁻¹ Y_f φ̃ and the Lyapunov
//! balance (C3) while the projection is inactive, although the task-space
//! identities (45) and (D5), which assume the law's torque is applied, do not.
//! In the sampled-data loop the plant clamps the command and reports what it
//! applied, and the deployment API filters that.

// The task-space identity checks of the shared module do not apply here.
#[allow(dead_code)]
mod closed_loop_common;

use closed_loop_common as common;
use selfmotion::model::PaperArm;
use selfmotion::sim::InitialEstimate;
use selfmotion::sim::paper::{PaperOptions, paper_loop};
use selfmotion::sim::{ModelPlant, Plant, PlantState, simulate, simulate_sampled};

/// Limits (N·m) below the peak torques of the run without limits (4.2, 3.6 and
/// 2.7 N·m over [0, 3] s), so the drives saturate during its transient.
const LIMITS: [f64; 3] = [2.0, 2.0, 1.5];
const T1: f64 = 3.0;
const DT: f64 = 0.002;

#[test]
fn estimator_identities_hold_with_saturating_drives() {
    let options = PaperOptions {
        initial_estimate: InitialEstimate::Fraction(0.9),
        ..PaperOptions::default()
    };
    let (closed_loop, y0) = paper_loop(&options).unwrap();
    let mut closed_loop = closed_loop.with_torque_limits(&LIMITS).unwrap();
    let run = simulate(&mut closed_loop, &y0, 0.0, T1, DT, common::options()).unwrap();
    assert!(run.completed(), "{:?}", run.failure);
    let taus = common::vectors(&run.table, "tau", 3);
    let mut saturated = 0;
    for tau in &taus {
        for i in 0..3 {
            assert!(
                tau[i].abs() <= LIMITS[i],
                "|τ{}| = {} > {}",
                i + 1,
                tau[i].abs(),
                LIMITS[i]
            );
        }
        saturated += usize::from((0..3).any(|i| tau[i].abs() == LIMITS[i]));
    }
    let share = saturated as f64 / taus.len() as f64;
    eprintln!("a drive saturated at {:.0} % of the samples", 100.0 * share);
    assert!(share > 0.1, "the limits must bind: {share}");
    common::assert_filter_identity("saturated", &run, 3);
    let longest = common::assert_lyapunov_balance("saturated", &run);
    assert!(longest > 0.1 * T1, "(C3) checked over {longest} s only");
}

#[test]
fn bad_torque_limits_are_errors() {
    let options = PaperOptions::default();
    for limits in [
        vec![1.0, 1.0],
        vec![1.0, 0.0, 1.0],
        vec![1.0, f64::NAN, 1.0],
    ] {
        let (closed_loop, _) = paper_loop(&options).unwrap();
        assert!(
            closed_loop.with_torque_limits(&limits).is_err(),
            "{limits:?}"
        );
    }
}

/// The paper's loop taken apart for a sampled-data run, with drives that
/// saturate at [`LIMITS`] in the plant.
fn saturating_parts() -> selfmotion::sim::SampledParts<
    PaperArm,
    PaperArm,
    selfmotion::kinematics::PlanarTaskMap,
    selfmotion::control::JointLimits,
    selfmotion::sim::PaperTrajectory,
> {
    let options = PaperOptions {
        initial_estimate: InitialEstimate::Fraction(0.9),
        ..PaperOptions::default()
    };
    let (closed_loop, y0) = paper_loop(&options).unwrap();
    let mut parts = closed_loop
        .into_sampled(0.0, &y0, common::options())
        .unwrap();
    parts.plant = parts.plant.with_torque_limits(&LIMITS).unwrap();
    assert_eq!(parts.plant.torque_limits(), Some(LIMITS.as_slice()));
    parts
}

/// A plant that hides its saturation: it reports the command it was given
/// as the applied torque, as drives that do not report back would leave a
/// controller to assume.
struct Unreported<P: Plant> {
    plant: P,
    command: faer::Col<f64>,
}

impl<P: Plant> Plant for Unreported<P> {
    type Error = P::Error;
    fn dof(&self) -> usize {
        self.plant.dof()
    }
    fn time(&self) -> f64 {
        self.plant.time()
    }
    fn measure(&mut self, theta: &mut [f64], dtheta: &mut [f64]) -> Result<(), P::Error> {
        self.plant.measure(theta, dtheta)
    }
    fn true_state(&self) -> PlantState<'_> {
        self.plant.true_state()
    }
    fn apply(&mut self, torque: faer::ColRef<'_, f64>, period: f64) -> Result<(), P::Error> {
        self.command.copy_from(torque);
        self.plant.apply(torque, period)
    }
    fn applied_torque(&self) -> faer::ColRef<'_, f64> {
        self.command.as_ref()
    }
}

/// Drives that saturate in the sampled-data loop: the model plant clamps the
/// command to its limits and reports what it applied, bit for bit, and the
/// deployment API filters the applied torque (32), so that (A3) stays at its
/// O(period) level. Told the command instead, the filter breaks (A3) by the
/// size of the saturation.
#[test]
fn plant_torque_limits_are_applied_reported_and_filtered() {
    // A 1 kHz run of the saturating parts' controller on `plant(parts.plant)`.
    fn run_with<P: Plant>(
        plant: impl FnOnce(ModelPlant<PaperArm>) -> P,
    ) -> selfmotion::sim::SampledRecording<P::Error> {
        let mut parts = saturating_parts();
        let mut plant = plant(parts.plant);
        simulate_sampled(
            &mut plant,
            &mut parts.controller,
            &parts.trajectory,
            T1,
            1e-3,
            Some(parts.truth.as_ref()),
        )
        .unwrap()
    }
    let run = run_with(|plant| plant);
    assert!(run.completed(), "{:?}", run.failure);
    let tau = common::vectors(&run.table, "tau", 3);
    let applied = common::vectors(&run.table, "applied_tau", 3);
    let mut saturated = 0;
    for (command, applied) in tau.iter().zip(&applied).take(tau.len() - 1) {
        for i in 0..3 {
            let clamped = command[i].clamp(-LIMITS[i], LIMITS[i]);
            assert_eq!(applied[i].to_bits(), clamped.to_bits());
        }
        saturated += usize::from((0..3).any(|i| command[i].abs() > LIMITS[i]));
    }
    let share = saturated as f64 / tau.len() as f64;
    let a3 = |table: &selfmotion::sim::Table| {
        common::column(table, "filter_identity")
            .into_iter()
            .fold(0.0, f64::max)
    };
    let reported = a3(&run.table);

    let hidden = run_with(|plant| Unreported {
        plant,
        command: faer::Col::zeros(3),
    });
    let hidden_a3 = a3(&hidden.table);
    eprintln!(
        "commands beyond a limit at {:.0} % of the samples; max |τ_f − Y_f φ|: {reported:.2e} with the applied torque, {hidden_a3:.2e} with the command",
        100.0 * share
    );
    assert!(share > 0.1, "the limits must bind: {share}");
    assert!(reported < 1e-2, "(A3) at 1 ms: {reported}");
    assert!(hidden_a3 > 10.0 * reported);
}
