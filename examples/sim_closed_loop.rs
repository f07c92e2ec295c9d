//! The simulation layer: the paper's closed loop over 10 s.
//!
//! Builds the paper's section 7 (3-link arm, tip-position task, joint-limit
//! avoidance, least squares from φ̂(t0) = ½φ under the project's reproduction
//! protocol: `PaperOptions::default()`), integrates plant and controller
//! together with Dormand–Prince 5(4) and prints, every second, the tracking
//! error `|e|`, the prediction error `|z|` and the estimate's distance from
//! the true parameters. Uses `selfmotion-sim` and the layers below it.
//!
//! Run with `cargo run --release --example sim_closed_loop`.

use selfmotion_sim::paper::{PaperOptions, paper_loop, true_parameters};
use selfmotion_sim::{Dopri5Options, simulate};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let (mut closed_loop, y0) = paper_loop(&PaperOptions::default())?;
    let options = Dopri5Options {
        rtol: 1e-8,
        atol: 1e-10,
        ..Default::default()
    };
    let recording = simulate(&mut closed_loop, &y0, 0.0, 10.0, 1.0, options)?;
    if let Some(failure) = &recording.failure {
        return Err(format!("the run stopped early: {failure}").into());
    }
    let table = &recording.table;
    let phi = true_parameters();
    let col = |name: &str| table.index(name).ok_or(format!("no column {name}"));
    let (t, e1, e2, z) = (col("t")?, col("e1")?, col("e2")?, col("z_norm")?);
    let phi_hat: Vec<usize> = (1..=phi.nrows())
        .map(|i| col(&format!("phi_hat{i}")))
        .collect::<Result<_, _>>()?;
    println!("   t (s)    |e| (m)     |z|   |phi_hat - phi|");
    for row in table.rows() {
        let e = row[e1].hypot(row[e2]);
        let miss = (0..phi.nrows())
            .map(|i| (row[phi_hat[i]] - phi[i]).powi(2))
            .sum::<f64>()
            .sqrt();
        println!("{:8.1} {:10.2e} {:8.2e} {:10.4}", row[t], e, row[z], miss);
    }
    Ok(())
}
