//! The Panda demo's closed loop (`ChainScenario::panda`: the tool on a
//! circle, joint-limit sub-task, wrong initial estimate) run sampled-data
//! through the deployment API on MuJoCo with the model's exact dynamics,
//! against the same loop on selfmotion's own plant (`ModelPlant`, DOPRI5 at
//! 1e-10). Both hold the same torque over each period and advance the
//! controller identically, so they differ only by MuJoCo's integration of
//! the plant over a period: with one semi-implicit Euler step per period
//! the joint trajectories agree to first order in the period, with one RK4
//! step per period far closer. Measured over [0, 0.4] s: 1.79, 0.93, 0.41
//! mrad at 4, 2, 1 ms with Euler (ratios 1.9 and 2.3), 1.1e-8 rad with RK4
//! at 1 ms.

mod common;

use common::{panda_chain, panda_urdf};
use selfmotion_mujoco::{Integrator, MujocoPlant, MujocoRobot, PlantSettings};
use selfmotion_sim::{
    ChainScenario, Dopri5Options, LoopError, Plant, RobotSource, SampledRecording, SimError, Table,
    simulate_sampled,
};

const T1: f64 = 0.4;
/// `Γ(t0) = GAMMA0 · I₇₇`, as `tests/closed_loop_identities_panda.rs` takes.
const GAMMA0: f64 = 0.001;

fn scenario() -> ChainScenario {
    let urdf = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/panda.urdf");
    ChainScenario::panda(RobotSource::File(urdf.into()), 2.0, GAMMA0).unwrap()
}

fn options() -> Dopri5Options {
    Dopri5Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..Default::default()
    }
}

/// θ(t) at every sample of a run.
fn joint_paths(table: &Table) -> Vec<Vec<f64>> {
    let first = table.index("theta1").unwrap();
    table
        .rows()
        .iter()
        .map(|row| row[first..first + 7].to_vec())
        .collect()
}

/// The largest joint-angle difference between two runs, over every sample (rad).
fn distance(a: &[Vec<f64>], b: &[Vec<f64>]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| x.iter().zip(y).map(|(p, q)| (p - q).abs()))
        .fold(0.0, f64::max)
}

/// The demo's loop sampled at `period` on selfmotion's plant.
fn on_model(period: f64) -> Vec<Vec<f64>> {
    let (closed_loop, y0) = scenario().build().unwrap();
    let mut parts = closed_loop.into_sampled(0.0, &y0, options()).unwrap();
    let run: SampledRecording<SimError<LoopError>> = simulate_sampled(
        &mut parts.plant,
        &mut parts.controller,
        &parts.trajectory,
        T1,
        period,
        Some(parts.truth.as_ref()),
    )
    .unwrap();
    assert!(run.completed(), "{:?}", run.failure);
    joint_paths(&run.table)
}

/// The same loop with MuJoCo as the plant, one `integrator` step per period.
fn on_mujoco(period: f64, integrator: Integrator) -> Vec<Vec<f64>> {
    let scenario = scenario();
    let (closed_loop, y0) = scenario.build().unwrap();
    let mut parts = closed_loop.into_sampled(0.0, &y0, options()).unwrap();
    let chain = panda_chain();
    let mut settings = PlantSettings::exact(&chain);
    settings.timestep = period;
    settings.integrator = integrator;
    let robot = MujocoRobot::from_urdf(&panda_urdf(), &chain, settings).unwrap();
    let state = parts.plant.true_state();
    let mut plant = MujocoPlant::new(robot, 0.0, state.theta, state.dtheta).unwrap();
    let run = simulate_sampled(
        &mut plant,
        &mut parts.controller,
        &parts.trajectory,
        T1,
        period,
        Some(parts.truth.as_ref()),
    )
    .unwrap();
    assert!(run.completed(), "{:?}", run.failure);
    joint_paths(&run.table)
}

#[test]
fn the_mujoco_loop_agrees_with_the_model_loop_to_first_order_in_the_period() {
    let periods = [4e-3, 2e-3, 1e-3];
    let euler: Vec<f64> = periods
        .iter()
        .map(|&h| distance(&on_mujoco(h, Integrator::Euler), &on_model(h)))
        .collect();
    eprintln!("max |θ_MuJoCo − θ_model| with Euler at 4, 2, 1 ms: {euler:?} rad");
    for k in 1..periods.len() {
        let ratio = euler[k - 1] / euler[k];
        assert!(
            (1.6..2.5).contains(&ratio),
            "halving the period divides the difference by {ratio} (first order: 2)"
        );
    }
    let rk4 = distance(&on_mujoco(1e-3, Integrator::Rk4), &on_model(1e-3));
    eprintln!("with RK4 at 1 ms: {rk4:e} rad");
    assert!(
        rk4 < 0.01 * euler[2],
        "RK4 {rk4:e} against Euler {:e}",
        euler[2]
    );
}
