//! `render [--out DIR] [--t1 S]` (feature `render`): pictures of the Panda
//! demo on MuJoCo, the run `docs/validation/report.md` shows.
//!
//! The run: `scenarios/panda_circle.toml` (the tool on a 10 cm circle in 4
//! s, k_s = 2, φ̂(t0) from body factors 0.7–1.3, Γ(t0) = 0.02·I) with
//! `plant.kind = "mujoco"` (exact dynamics, Euler) and a control period
//! and MuJoCo timestep of 0.1 ms, over `--t1` seconds (default 4, one lap),
//! recorded every period. At the ladder's 1 ms period this loop diverges
//! (the report says why); at 0.1 ms it tracks.
//!
//! Writes into `--out` (default `../../target/render`): `panda_circle.gif`
//! (320 × 240, one frame per 40 ms of simulated time, shown in real time) and
//! `panda_circle_t<T>.png` (640 × 480) at t = 0, 1, 2 s and the end. Each
//! frame shows the arm as MuJoCo poses it at the recorded θ, the desired
//! circle (green) and the tool's trace so far (red). Prints the run's end,
//! its tracking error, the rendering time per frame and the GIF's size.

use selfmotion_mujoco::render::{ArmRenderer, Camera, Frame, Overlay, write_gif, write_png};
use selfmotion_mujoco::scenario_plant;
use selfmotion_scenario::{Override, Resolved, tracking_error};
use selfmotion_sim::{Control, Table};
use std::error::Error;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Key-frame times (s); the run's last row is added.
const KEY_TIMES: [f64; 3] = [0.0, 1.0, 2.0];
/// Simulated time between GIF frames (s): 25 frames per second, shown at
/// the GIF's 4 hundredths of a second each, so in real time.
const FRAME_PERIOD: f64 = 0.04;

fn main() {
    if let Err(e) = run() {
        eprintln!("render: {e}");
        std::process::exit(1);
    }
}

/// The columns `name1`, `name2`, … of every row of `table`.
fn columns(table: &Table, name: &str, count: usize) -> Result<Vec<Vec<f64>>, String> {
    let first = table
        .index(&format!("{name}1"))
        .ok_or_else(|| format!("the run recorded no {name}1"))?;
    Ok(table
        .rows()
        .iter()
        .map(|r| r[first..first + count].to_vec())
        .collect())
}

/// The first row at or after `t` (`times` ascending).
fn row_at(times: &[f64], t: f64) -> usize {
    times.partition_point(|&s| s < t - 1e-9)
}

/// The three coordinates of each row.
fn points(rows: &[Vec<f64>]) -> Vec<[f64; 3]> {
    rows.iter().map(|r| [r[0], r[1], r[2]]).collect()
}

fn run() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let (mut out, mut t1) = (PathBuf::from("../../target/render"), 4.0);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--out" => out = args.next().ok_or("--out needs a folder")?.into(),
            "--t1" => t1 = args.next().ok_or("--t1 needs seconds")?.parse()?,
            other => return Err(format!("unknown argument {other} (use --out DIR, --t1 S)").into()),
        }
    }
    if !(t1 > 0.0 && t1 <= 8.0) {
        return Err(format!("--t1 must be in (0, 8] s, not {t1}").into());
    }
    std::fs::create_dir_all(&out)?;
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenarios/panda_circle.toml");
    let set = [
        "plant.kind=\"mujoco\"".to_string(),
        "plant.period=0.0001".to_string(),
        format!("run.t1={t1:?}"),
    ]
    .iter()
    .map(|s| Override::parse(s))
    .collect::<Result<Vec<_>, _>>()?;
    let resolved = Resolved::read_with(&file, &set)?;
    let mut plant = scenario_plant(&resolved)?;
    let started = Instant::now();
    let outcome = resolved.simulate_on(&mut plant, &mut |_| Control::Continue)?;
    let simulated = started.elapsed();
    let table = &outcome.table;
    let n = resolved.scenario.robot.theta0.as_ref().map_or(0, Vec::len);
    let theta = columns(table, "theta", n)?;
    let (tool, desired) = (
        points(&columns(table, "x", 3)?),
        points(&columns(table, "xd", 3)?),
    );
    let times: Vec<f64> = table.rows().iter().map(|r| r[0]).collect();
    let errors = tracking_error(table);
    println!(
        "run: {} to t = {:.2} s ({:.1} s wall), max ‖e‖ {:.1} mm, final ‖e‖ {:.2} mm",
        outcome
            .failure
            .as_ref()
            .map_or("completed".to_string(), |f| format!("stopped ({f})")),
        times.last().copied().unwrap_or(0.0),
        simulated.as_secs_f64(),
        1e3 * errors.iter().copied().fold(0.0, f64::max),
        1e3 * errors.last().copied().unwrap_or(f64::NAN),
    );

    let centre = desired
        .iter()
        .fold([0.0; 3], |c, p| [c[0] + p[0], c[1] + p[1], c[2] + p[2]]);
    let centre = centre.map(|c| c / desired.len().max(1) as f64);
    let camera = Camera {
        lookat: [0.5 * centre[0], 0.5 * centre[1], 0.5 * (centre[2] + 0.4)],
        distance: 1.5,
        azimuth: 115.0,
        elevation: -15.0,
    };
    let mut renderer = ArmRenderer::new(&plant, 640, 480, camera)?;
    let mut render = |k: usize| -> Result<Frame, Box<dyn Error>> {
        let overlay = Overlay {
            path: &desired,
            trace: &tool[..=k],
            desired: Some(desired[k]),
            tool: tool[k],
        };
        Ok(renderer.frame(&theta[k], &overlay)?)
    };
    let last = times
        .len()
        .checked_sub(1)
        .ok_or("the run recorded no row")?;
    let mut keys: Vec<usize> = KEY_TIMES
        .iter()
        .map(|&t| row_at(&times, t))
        .filter(|&k| k < last)
        .collect();
    keys.push(last);
    for &k in &keys {
        let path = out.join(format!("panda_circle_t{:.1}.png", times[k]));
        write_png(&render(k)?, &path)?;
        println!("wrote {}", path.display());
    }
    let started = Instant::now();
    let mut frames = Vec::new();
    let count = (times[last] / FRAME_PERIOD + 1e-9).floor() as usize;
    for j in 0..=count {
        frames.push(render(row_at(&times, j as f64 * FRAME_PERIOD).min(last))?.half());
    }
    let per_frame = started.elapsed().as_secs_f64() / frames.len() as f64;
    let gif = out.join("panda_circle.gif");
    write_gif(&frames, 4, &gif)?;
    println!(
        "wrote {} ({} frames, {:.0} kB); {:.1} ms per 640×480 frame (render, read back, halve)",
        gif.display(),
        frames.len(),
        std::fs::metadata(&gif)?.len() as f64 / 1e3,
        1e3 * per_frame
    );
    Ok(())
}
