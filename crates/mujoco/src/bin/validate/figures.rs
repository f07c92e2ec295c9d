//! The validation figures (PNG + SVG by selfmotion-figures): one figure per
//! quantity of [`Signals`] against time, one curve per run of a ladder. A
//! run that stopped early has a curve that stops there. Quantities that
//! span decades are drawn as their base-10 logarithm (the figures crate has
//! linear axes only); a value of zero (‖e‖ at t0) is left out.

use crate::signals::Signals;
use selfmotion_figures::{Figure, Legend, Series, render};
use std::error::Error;
use std::path::Path;

/// One quantity: the file name's suffix, the title's noun, the y label, the
/// values, whether drawn as log₁₀, and the reference lines.
struct Quantity {
    file: &'static str,
    what: &'static str,
    label: &'static str,
    values: fn(&Signals) -> &[f64],
    log: bool,
    hlines: &'static [(f64, &'static str)],
}

const QUANTITIES: [Quantity; 5] = [
    Quantity {
        file: "tracking_error",
        what: "tracking error",
        label: "log₁₀ ‖e‖ [m]",
        values: |s| &s.error,
        log: true,
        hlines: &[],
    },
    Quantity {
        file: "joint_margin",
        what: "smallest joint-limit margin",
        label: "min over joints of the distance to a limit [rad]",
        values: |s| &s.margin,
        log: false,
        hlines: &[(0.0, "joint limit")],
    },
    Quantity {
        file: "beta",
        what: "sub-task β",
        label: "β",
        values: |s| &s.beta,
        log: false,
        hlines: &[(0.0, "β = 0")],
    },
    Quantity {
        file: "torque",
        what: "largest applied torque",
        label: "log₁₀ max |τᵢ| [N·m]",
        values: |s| &s.torque,
        log: true,
        hlines: &[],
    },
    Quantity {
        file: "parameter_error",
        what: "parameter error",
        label: "log₁₀ ‖φ̂ − φ‖ / ‖φ‖",
        values: |s| &s.parameter_error,
        log: true,
        hlines: &[],
    },
];

/// Writes `{prefix}_{quantity}.png` and `.svg` into `dir` for each
/// quantity, with `runs` (label, signals) as the curves and `title` before
/// the quantity's name.
pub fn plot(
    dir: &Path,
    prefix: &str,
    title: &str,
    runs: &[(String, Signals)],
) -> Result<(), Box<dyn Error>> {
    std::fs::create_dir_all(dir)?;
    for q in &QUANTITIES {
        let series = runs
            .iter()
            .map(|(label, signals)| Series {
                label: label.clone(),
                x: signals.t.clone(),
                y: (q.values)(signals)
                    .iter()
                    .map(|&v| if q.log { v.log10() } else { v })
                    .collect(),
            })
            .collect();
        let figure = Figure {
            title: format!("{title}: {}", q.what),
            x_label: "t [s]".into(),
            y_label: q.label.into(),
            series,
            hlines: q.hlines.iter().map(|&(v, l)| (v, l.into())).collect(),
            legend: Legend::UpperRight,
            ..Figure::default()
        };
        let name = format!("{prefix}_{}", q.file);
        render(
            &figure,
            &dir.join(format!("{name}.png")),
            &dir.join(format!("{name}.svg")),
        )?;
    }
    Ok(())
}
