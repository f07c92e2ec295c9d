//! The validation ladder of issue 15 on the Panda: the demo's scenario
//! (`ChainScenario::panda`, k_s = 2, Γ(t0) = 0.02·I) run sampled-data at
//! 1 ms through the deployment API on MuJoCo with growing mismatch, each
//! rung beside the same scenario on selfmotion's own plant (which can carry
//! the rung's noise and torque limits, not its armature or friction).
//!
//! Then the paper's arm in MuJoCo (`paper.rs`): the reproduction's run of
//! `scenarios/paper.toml` beside `scenarios/paper_mujoco.toml` with its own
//! ladder.
//!
//! `validate [--out DIR] [--t1 S]` writes one CSV per run (one row per
//! control period: the plant's true θ, θ̇, the measured ones, the command
//! and the applied torque, the controller's signals), `summary.md`, and the
//! figures of both ladders into `figures/` (`figures.rs`), and prints the
//! summary. It exits 1 if a run could not be set up.

mod figures;
mod paper;
mod signals;
mod summary;

use signals::Signals;

use faer::Col;
use selfmotion_control::{SampledController, SubTask};
use selfmotion_kinematics::TaskMap;
use selfmotion_model::Dynamics;
use selfmotion_mujoco::{Integrator, Mismatch, MujocoPlant, MujocoRobot, PlantSettings};
use selfmotion_sim::{
    ChainScenario, Dopri5Options, MeasurementNoise, Plant, RobotSource, SampledParts, Table,
    Trajectory, simulate_sampled,
};
use std::error::Error;
use std::fmt::Write as _;
use std::path::PathBuf;

/// Control period = MuJoCo timestep (s).
const PERIOD: f64 = 1e-3;
/// Measurement noise of rungs 4 and 6: 1e-4 rad, 1e-3 rad/s, seed 1 (both
/// plants draw the same numbers: one generator, `selfmotion_sim::NoiseSource`).
fn noise() -> MeasurementNoise {
    MeasurementNoise::uniform(1e-4, 1e-3, 1)
}
/// The URDF's `effort` of the Panda (N·m), the torque limits of rungs 5 and 6.
const EFFORT: [f64; 7] = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];

/// One rung: its name, MuJoCo's mismatch, and the noise and torque limits
/// both plants get.
struct Rung {
    name: &'static str,
    mismatch: Mismatch,
    noise: bool,
    limits: bool,
}

fn ladder(exact: &Mismatch) -> Vec<Rung> {
    let armature = vec![0.1, 0.1, 0.1, 0.1, 0.05, 0.05, 0.05];
    let friction = vec![0.5, 0.5, 0.5, 0.5, 0.2, 0.2, 0.2];
    let with = |f: &dyn Fn(&mut Mismatch)| {
        let mut m = exact.clone();
        f(&mut m);
        m
    };
    vec![
        Rung {
            name: "1 exact dynamics",
            mismatch: exact.clone(),
            noise: false,
            limits: false,
        },
        Rung {
            name: "2 + armature",
            mismatch: with(&|m| m.armature = armature.clone()),
            noise: false,
            limits: false,
        },
        Rung {
            name: "3 + Coulomb friction",
            mismatch: with(&|m| m.frictionloss = friction.clone()),
            noise: false,
            limits: false,
        },
        Rung {
            name: "4 + sensor noise",
            mismatch: exact.clone(),
            noise: true,
            limits: false,
        },
        Rung {
            name: "5 + torque limits",
            mismatch: with(&|m| m.torque_limits = Some(EFFORT.to_vec())),
            noise: false,
            limits: true,
        },
        Rung {
            name: "6 all, joint limits on",
            mismatch: with(&|m| {
                m.armature = armature.clone();
                m.frictionloss = friction.clone();
                m.torque_limits = Some(EFFORT.to_vec());
                m.joint_limits = true;
            }),
            noise: true,
            limits: true,
        },
    ]
}

/// The sampled loop of `controller` tracking `trajectory` on `plant` over
/// `[0, t1]` (`truth`: the plant's φ for the diagnostics): the table and,
/// if it stopped early, why.
fn run_on<Q, D, T, S, R>(
    plant: &mut Q,
    controller: &mut SampledController<D, T, S>,
    trajectory: &R,
    truth: &Col<f64>,
    t1: f64,
) -> Result<(Table, Option<String>), Box<dyn Error>>
where
    Q: Plant,
    D: Dynamics,
    T: TaskMap,
    S: SubTask,
    R: Trajectory,
{
    let r = simulate_sampled(
        plant,
        controller,
        trajectory,
        t1,
        PERIOD,
        Some(truth.as_ref()),
    )?;
    Ok((r.table, r.failure.map(|f| f.to_string())))
}

fn main() {
    if let Err(e) = run() {
        eprintln!("validate: {e}");
        std::process::exit(1);
    }
}

fn run() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let (mut out, mut t1) = (PathBuf::from("../../target/validation"), 8.0);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = args.next().ok_or("--out needs a folder")?.into(),
            "--t1" => t1 = args.next().ok_or("--t1 needs seconds")?.parse()?,
            other => return Err(format!("unknown argument {other} (use --out DIR, --t1 S)").into()),
        }
    }
    std::fs::create_dir_all(&out)?;
    let urdf_path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../robots/panda.urdf");
    let urdf = std::fs::read_to_string(urdf_path)?;
    let scenario = ChainScenario::panda(RobotSource::File(urdf_path.into()), 2.0, 0.02)?;
    let chain = scenario.setup()?.dynamics.chain().clone();
    let limits = chain.limits().ok_or("the Panda has joint limits")?;
    let options = Dopri5Options {
        rtol: 1e-9,
        atol: 1e-11,
        ..Default::default()
    };
    let mut summary = String::new();
    writeln!(
        summary,
        "MuJoCo {}, timestep = period = {PERIOD} s, integrator {}, t1 = {t1} s.\n",
        selfmotion_mujoco::MUJOCO_VERSION,
        Integrator::Euler.name()
    )?;
    writeln!(summary, "| rung | plant | {} |", summary::HEADER)?;
    writeln!(summary, "|---|---|---|---|---|---|---|---|---|---|")?;
    let mut curves = Vec::new();
    for (k, rung) in ladder(&Mismatch::exact(&chain)).into_iter().enumerate() {
        for mujoco in [true, false] {
            let (closed_loop, y0) = scenario.build()?;
            let SampledParts {
                plant: model_plant,
                mut controller,
                trajectory,
                truth,
            } = closed_loop.into_sampled(0.0, &y0, options)?;
            let state = model_plant.true_state();
            let (theta0, dtheta0) = (state.theta.to_vec(), state.dtheta.to_vec());
            let (table, failure) = if mujoco {
                let settings = PlantSettings {
                    timestep: PERIOD,
                    integrator: Integrator::Euler,
                    mismatch: rung.mismatch.clone(),
                };
                let robot = MujocoRobot::from_urdf(&urdf, &chain, settings)?;
                let mut plant = MujocoPlant::new(robot, 0.0, &theta0, &dtheta0)?;
                if rung.noise {
                    plant = plant.with_measurement_noise(noise())?;
                }
                run_on(&mut plant, &mut controller, &trajectory, &truth, t1)?
            } else {
                let mut plant = model_plant;
                if rung.noise {
                    plant = plant.with_measurement_noise(noise())?;
                }
                if rung.limits {
                    plant = plant.with_torque_limits(&EFFORT)?;
                }
                run_on(&mut plant, &mut controller, &trajectory, &truth, t1)?
            };
            let name = if mujoco { "MuJoCo" } else { "selfmotion" };
            let file = out.join(format!("rung{}_{}.csv", k + 1, name.to_lowercase()));
            table.write_csv(std::io::BufWriter::new(std::fs::File::create(&file)?))?;
            let truth: Vec<f64> = truth.iter().copied().collect();
            let signals = Signals::of(&table, &limits, &truth)?;
            writeln!(
                summary,
                "| {} | {name} | {} |",
                rung.name,
                summary::summarize(&table, &signals, failure)
            )?;
            // selfmotion's plant once, as the reference: its rungs 1-3 are
            // the same run.
            if mujoco || k == 0 {
                curves.push((format!("{name} {}", rung.name), signals));
            }
        }
    }
    let figures = out.join("figures");
    figures::plot(&figures, "panda", "Panda ladder", &curves)?;
    paper::ladder(&out, &figures, &mut summary)?;
    print!("{summary}");
    std::fs::write(out.join("summary.md"), &summary)?;
    Ok(())
}
