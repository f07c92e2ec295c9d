//! Records a log for the `estimation_offline` example: the paper's closed
//! loop (section 7, `PaperOptions::default()` with the sub-task gain
//! `k_s = 0`, the paper's second run) over 10 s, sampled every 25 ms, as a
//! CSV of `t, theta1..3, dtheta1..3, tau1..3` (s, rad, rad/s, N·m) on
//! standard output: what a joint encoder, a tachometer and the drive's torque
//! command would give. Its torque is
//! smooth over these 10 s; with `k_s = 2` it changes by hundreds of N·m in
//! 10 ms between 1 and 2 s, which a 25 ms log cannot follow.
//!
//! Uses `selfmotion-sim`. The committed `examples/data/paper_arm_run.csv` was
//! made with
//! `cargo run --example record_paper_run > examples/data/paper_arm_run.csv`.

use selfmotion_sim::paper::{PaperOptions, paper_loop};
use selfmotion_sim::{Dopri5Options, simulate};
use std::io::Write;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut paper = PaperOptions::default();
    paper.gains = paper.gains.with_k_s(0.0)?;
    let (mut closed_loop, y0) = paper_loop(&paper)?;
    let options = Dopri5Options {
        rtol: 1e-10,
        atol: 1e-12,
        ..Default::default()
    };
    let recording = simulate(&mut closed_loop, &y0, 0.0, 10.0, 0.025, options)?;
    if let Some(failure) = &recording.failure {
        return Err(format!("the run stopped early: {failure}").into());
    }
    let table = &recording.table;
    let names: Vec<String> = std::iter::once("t".to_string())
        .chain(
            ["theta", "dtheta", "tau"]
                .iter()
                .flat_map(|name| (1..=3).map(move |i| format!("{name}{i}"))),
        )
        .collect();
    let columns = names
        .iter()
        .map(|name| table.index(name).ok_or(format!("no column {name}")))
        .collect::<Result<Vec<_>, _>>()?;
    let mut out = std::io::BufWriter::new(std::io::stdout().lock());
    writeln!(out, "{}", names.join(","))?;
    for row in table.rows() {
        let fields: Vec<String> = columns.iter().map(|&c| format!("{:e}", row[c])).collect();
        writeln!(out, "{}", fields.join(","))?;
    }
    out.flush()?;
    Ok(())
}
