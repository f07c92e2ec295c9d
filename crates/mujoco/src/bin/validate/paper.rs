//! The paper's arm in MuJoCo against the reproduction: the run of
//! `scenarios/paper.toml` (the continuous loop `cargo xtask reproduce`
//! reports) beside `scenarios/paper_mujoco.toml` (the same controller
//! sampled at 1 ms on MuJoCo, compiled from `robots/paper_arm.urdf`), on
//! selfmotion's sampled plant, and on MuJoCo with what eq. (68) leaves out.

use crate::signals::Signals;
use crate::{figures, summary};
use selfmotion_mujoco::scenario_plant;
use selfmotion_scenario::{Built, Outcome, Override, PlantKind, Resolved};
use selfmotion_sim::{Control, Table};
use std::error::Error;
use std::fmt::Write as _;
use std::path::Path;

/// One run of the paper's ladder: its name, the file and the `--set`
/// overrides that make it.
struct Rung {
    name: &'static str,
    file: &'static str,
    set: &'static [&'static str],
}

/// The mismatch on MuJoCo, each effect alone then all together (RK4, so
/// that the integration adds nothing visible): rotor inertia 0.02 kg·m²
/// (0.4 of m33 = φ3), Coulomb friction 0.2 N·m, encoder noise 1e-4 rad and
/// 1e-3 rad/s (seed 1), and MuJoCo's joint-limit constraints.
const RUNGS: [Rung; 8] = [
    Rung {
        name: "reproduction (continuous model plant)",
        file: "paper.toml",
        set: &[],
    },
    Rung {
        name: "sampled model plant",
        file: "paper.toml",
        set: &["plant.kind=\"sampled\"", "plant.period=0.001"],
    },
    Rung {
        name: "MuJoCo, exact, RK4",
        file: "paper_mujoco.toml",
        set: &[],
    },
    Rung {
        name: "MuJoCo, exact, Euler",
        file: "paper_mujoco.toml",
        set: &["plant.mujoco.integrator=\"euler\""],
    },
    Rung {
        name: "MuJoCo + armature 0.02",
        file: "paper_mujoco.toml",
        set: &["plant.mujoco.armature=0.02"],
    },
    Rung {
        name: "MuJoCo + Coulomb 0.2 N·m",
        file: "paper_mujoco.toml",
        set: &["plant.mujoco.frictionloss=0.2"],
    },
    Rung {
        name: "MuJoCo + sensor noise",
        file: "paper_mujoco.toml",
        set: &["plant.noise={ theta = 1e-4, dtheta = 1e-3, seed = 1 }"],
    },
    Rung {
        name: "MuJoCo, all, joint limits on",
        file: "paper_mujoco.toml",
        set: &[
            "plant.mujoco.armature=0.02",
            "plant.mujoco.frictionloss=0.2",
            "plant.noise={ theta = 1e-4, dtheta = 1e-3, seed = 1 }",
            "plant.mujoco.joint_limits=true",
        ],
    },
];

/// The window of the second set of figures (s): the sampled runs' failures.
const EARLY: f64 = 4.0;

/// The largest `|θ − θ_reference|` (rad) at the reference's sample times.
fn distance(table: &Table, reference: &Table) -> f64 {
    let (a, b) = (
        table.index("theta1").expect("θ"),
        reference.index("theta1").expect("θ"),
    );
    let rows = table.rows();
    let period = rows.get(1).map_or(f64::NAN, |r| r[0] - rows[0][0]);
    reference
        .rows()
        .iter()
        .filter_map(|r| {
            let k = (r[0] / period).round() as usize;
            let row = rows
                .get(k)
                .filter(|row| (row[0] - r[0]).abs() < 0.25 * period)?;
            Some(
                (0..3)
                    .map(|i| (row[a + i] - r[b + i]).abs())
                    .fold(0.0, f64::max),
            )
        })
        .fold(0.0, f64::max)
}

fn simulate(resolved: &Resolved) -> Result<Outcome, Box<dyn Error>> {
    Ok(if resolved.scenario.plant.kind == Some(PlantKind::Mujoco) {
        let mut plant = scenario_plant(resolved)?;
        resolved.simulate_on(&mut plant, &mut |_| Control::Continue)?
    } else {
        resolved.simulate()?
    })
}

/// The paper arm's true φ in the controller's parameterization, from the
/// loop `resolved` builds.
fn truth(resolved: &Resolved) -> Result<Vec<f64>, Box<dyn Error>> {
    match resolved.build()? {
        Built::Paper(closed_loop, _) => Ok(closed_loop.true_parameters().iter().copied().collect()),
        _ => Err(format!("{}: not the paper's arm", resolved.file.display()).into()),
    }
}

/// Runs [`RUNGS`] over the reproduction's window (`scenarios/paper.toml`'s
/// `t1`, 40 s), writes `paper_K.csv` into `out`, appends their table to
/// `summary` and draws their figures into `figures` (`paper_*` over the
/// whole window, `paper_first_4s_*` over its first 4 s).
pub fn ladder(out: &Path, figures: &Path, summary: &mut String) -> Result<(), Box<dyn Error>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios");
    let t1 = Resolved::read(&dir.join("paper.toml"))?
        .scenario
        .run
        .t1
        .ok_or("paper.toml: run.t1 not resolved")?;
    writeln!(
        summary,
        "\nThe paper's arm: scenarios/paper.toml and scenarios/paper_mujoco.toml \
         over [0, {t1}] s (control period 1 ms, MuJoCo timestep 1 ms, RK4 unless named).\n"
    )?;
    writeln!(
        summary,
        "| case | {} | max ‖θ − θ_reproduction‖∞ (mrad) |",
        summary::HEADER
    )?;
    writeln!(summary, "|---|---|---|---|---|---|---|---|---|---|")?;
    let mut reference: Option<Table> = None;
    let mut curves = Vec::new();
    for (k, rung) in RUNGS.iter().enumerate() {
        let mut set = rung
            .set
            .iter()
            .map(|s| Override::parse(s))
            .collect::<Result<Vec<_>, _>>()?;
        set.push(Override::parse(&format!("run.t1={t1:?}"))?);
        let resolved = Resolved::read_with(&dir.join(rung.file), &set)?;
        let limits = resolved.joint_limits()?;
        let outcome = simulate(&resolved)?;
        let file = out.join(format!("paper_{}.csv", k + 1));
        outcome
            .table
            .write_csv(std::io::BufWriter::new(std::fs::File::create(&file)?))?;
        let gap = reference
            .as_ref()
            .map_or(0.0, |r| distance(&outcome.table, r));
        let signals = Signals::of(&outcome.table, &limits, &truth(&resolved)?)?;
        writeln!(
            summary,
            "| {} | {} | {:.3} |",
            rung.name,
            summary::summarize(&outcome.table, &signals, outcome.failure.clone()),
            1e3 * gap
        )?;
        curves.push((rung.name.to_string(), signals));
        reference.get_or_insert(outcome.table);
    }
    figures::plot(figures, "paper", "The paper's arm", &curves)?;
    // Most rungs stop within 2.2–3.1 s: the same curves over their first 4 s.
    let early: Vec<_> = curves
        .iter()
        .map(|(label, signals)| (label.clone(), signals.until(EARLY)))
        .collect();
    figures::plot(
        figures,
        "paper_first_4s",
        "The paper's arm, first 4 s",
        &early,
    )
}
