//! `[controller.estimator] update`: the least-squares gain's covariance and
//! square-root forms run on the continuous model plant (the same loop as the
//! information form's, to the integrator's tolerance; the square-root form
//! listed among the report's departures) and are refused on sampled plants,
//! whose period update is written in information form.

mod common;

use common::{refused, resolve_text};

/// The paper's arm over 0.5 s with `update` and the `[plant]` lines `plant`.
fn paper(update: &str, plant: &str) -> String {
    format!(
        "[robot]\nkind = \"paper\"\n[controller.estimator]\nupdate = \"{update}\"\n[run]\nt1 = 0.5\n[plant]\n{plant}\n"
    )
}

#[test]
fn the_gain_forms_run_the_same_loop_on_the_model_plant() {
    let run = |update: &str| {
        let resolved = resolve_text(&format!("{update}.toml"), &paper(update, "")).expect("valid");
        let outcome = resolved.simulate().expect("runs");
        assert!(outcome.completed(), "{update}: {:?}", outcome.failure);
        (resolved, outcome)
    };
    let (_, information) = run("least_squares");
    for update in ["least_squares_covariance", "least_squares_square_root"] {
        let (resolved, outcome) = run(update);
        let (a, b) = (information.table.rows(), outcome.table.rows());
        assert_eq!(a.len(), b.len());
        let column = information.table.index("theta3").expect("theta3");
        let gap = a
            .iter()
            .zip(b)
            .map(|(x, y)| (x[column] - y[column]).abs())
            .fold(0.0, f64::max);
        // rtol 1e-9 over a few hundred steps of angles near 3 rad.
        assert!(gap < 1e-6, "{update}: theta3 differs by {gap:e}");
        assert!(gap > 0.0, "{update}: another form, another rounding");
        let report = resolved.report(&outcome);
        assert_eq!(
            report.contains("S integrated, Γ = SSᵀ"),
            update == "least_squares_square_root",
            "{report}"
        );
    }
}

#[test]
fn the_continuous_gain_forms_are_refused_on_sampled_plants() {
    for update in ["least_squares_covariance", "least_squares_square_root"] {
        for kind in ["sampled", "mujoco"] {
            let m = refused(
                &format!("{update}_{kind}.toml"),
                &paper(update, &format!("kind = \"{kind}\"")),
                "controller.estimator.update",
                None,
            );
            assert!(m.contains(update) && m.contains("information form"), "{m}");
        }
    }
}
