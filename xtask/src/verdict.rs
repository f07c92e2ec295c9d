//! Whether a task's runs succeeded: a run that stops before its end time or
//! records a non-finite value fails the task, and the report says so at its
//! top (issue 12: a failed run must not look successful).

use selfmotion::sim::Recording;

/// What went wrong in the run `name`, one sentence per problem (empty if
/// nothing did): an early stop, with its time and cause chain, and the first
/// non-finite value recorded, with its column and time.
pub fn run_problems(name: &str, recording: &Recording) -> Vec<String> {
    let table = &recording.table;
    let t_end = table
        .rows()
        .last()
        .and_then(|row| row.first().copied())
        .unwrap_or(f64::NAN);
    let mut problems = Vec::new();
    if let Some(e) = &recording.failure {
        problems.push(format!(
            "run {name} stopped early, at t = {t_end:.3} s: {}",
            error_chain(e)
        ));
    }
    let first_bad = table.rows().iter().find_map(|row| {
        let j = row.iter().position(|v| !v.is_finite())?;
        Some((row.first().copied().unwrap_or(f64::NAN), j, row[j]))
    });
    if let Some((t, j, value)) = first_bad {
        let column = table.columns().get(j).map_or("?", String::as_str);
        problems.push(format!(
            "run {name} recorded a non-finite value: {column} = {value} at t = {t} s"
        ));
    }
    problems
}

/// The problem of the run `name` whose closed-loop identities did not all hold.
pub fn identity_problem(name: &str) -> String {
    format!("run {name}: a closed-loop identity exceeded its tolerance (see the identities table)")
}

/// An error and its sources, joined by `": "`.
pub fn error_chain(e: &dyn std::error::Error) -> String {
    let mut text = e.to_string();
    let mut source = e.source();
    while let Some(s) = source {
        text.push_str(": ");
        text.push_str(&s.to_string());
        source = s.source();
    }
    text
}

/// The block a report opens with when `problems` is not empty (empty text otherwise).
pub fn banner(problems: &[String]) -> String {
    if problems.is_empty() {
        return String::new();
    }
    let mut md =
        String::from("> **This run of the task FAILED** (the command exits with status 1):\n");
    for p in problems {
        md.push_str(&format!(">\n> - {p}\n"));
    }
    md.push('\n');
    md
}

/// Prints `problems` to stderr; returns whether there were none.
pub fn report(problems: &[String]) -> bool {
    for p in problems {
        eprintln!("{p}");
    }
    problems.is_empty()
}

#[cfg(test)]
mod tests {
    use super::*;
    use selfmotion::sim::{SimError, Stats, Table};

    fn recording(
        rows: Vec<Vec<f64>>,
        failure: Option<SimError<selfmotion::sim::LoopError>>,
    ) -> Recording {
        let mut table = Table::new(vec!["t".into(), "tau1".into()]);
        for r in rows {
            table.push(r).unwrap();
        }
        Recording {
            table,
            failure,
            stats: Stats::default(),
        }
    }

    #[test]
    fn a_completed_finite_run_has_no_problem() {
        let r = recording(vec![vec![0.0, 1.0], vec![0.01, 2.0]], None);
        assert!(run_problems("a", &r).is_empty());
        assert_eq!(banner(&[]), "");
    }

    #[test]
    fn an_early_stop_and_a_non_finite_value_are_both_problems() {
        // What `--initial-estimate 1e300` gave: a stop at t = 0 on the step
        // budget and an infinite torque in the one row recorded.
        let failure = SimError::TooManySteps {
            t: 0.0,
            max_steps: 200_000,
        };
        let r = recording(vec![vec![0.0, f64::INFINITY]], Some(failure));
        let problems = run_problems("protocol_ks2", &r);
        assert_eq!(problems.len(), 2, "{problems:?}");
        assert!(problems[0].contains("stopped early, at t = 0.000 s"));
        assert!(problems[0].contains("maximum of 200000 steps"));
        assert_eq!(
            problems[1],
            "run protocol_ks2 recorded a non-finite value: tau1 = inf at t = 0 s"
        );
        let top = banner(&problems);
        assert!(top.starts_with("> **This run of the task FAILED**"));
        assert!(top.contains(&problems[1]));
    }

    #[test]
    fn a_non_finite_value_in_a_completed_run_is_a_problem() {
        let r = recording(vec![vec![0.0, 1.0], vec![0.01, f64::NAN]], None);
        assert_eq!(
            run_problems("x", &r),
            ["run x recorded a non-finite value: tau1 = NaN at t = 0.01 s"]
        );
    }
}
