//! Command-line options of `cargo xtask demo`.

use super::runs::MAX_STEPS;
use crate::output::{OutputArgs, step_budget};
use std::path::PathBuf;

/// The default horizon (s): two rounds of the 4 s circle (why: report.md,
/// "Setup").
pub const DEFAULT_T1: f64 = 8.0;

pub const EXIT_STATUS: &str = "\
Writes target/demo (or --out) and rewrites no tracked file unless
--refresh-docs or --docs is given.

Exit status: 1 when a run stops before its end time (a controller or plant
error, a non-finite state, the step budget), when a recorded value is not
finite, when a closed-loop identity exceeds its tolerance (report.md then
says so at its top), or on a bad option (one line on stderr) or a failure to
write; 0 otherwise.";

/// `cargo xtask demo`: the 7-joint Franka Panda (robots/panda.urdf, p = 77
/// parameters) tracks a circle with its tool from a wrong parameter
/// estimate, with the joint-limit sub-task (k_s = 2) and without it
/// (k_s = 0). Writes a CSV of every sample per run, figures (PNG + SVG) and
/// report.md.
#[derive(Debug, Clone, PartialEq, clap::Args)]
#[command(after_help = EXIT_STATUS)]
pub struct DemoArgs {
    #[command(flatten)]
    pub output: OutputArgs,
    /// End of the runs in s
    #[arg(long, value_name = "S", default_value_t = DEFAULT_T1, value_parser = parse_t1,
          allow_hyphen_values = true)]
    pub t1: f64,
    /// Step budget of each run (accepted + rejected steps)
    #[arg(long, value_name = "N", default_value_t = MAX_STEPS,
          value_parser = step_budget)]
    pub max_steps: usize,
}

/// The options resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoOptions {
    /// Output folder (CSV, figures, report.md).
    pub out: PathBuf,
    /// Where to refresh the committed copies of the figures and the report
    /// (`None`, the default: do not).
    pub docs: Option<PathBuf>,
    /// End of the runs (s).
    pub t1: f64,
    /// Step budget of each run.
    pub max_steps: usize,
}

impl DemoArgs {
    /// The options with their defaults filled in.
    pub fn resolve(&self) -> DemoOptions {
        DemoOptions {
            out: self.output.out("target/demo"),
            docs: self.output.docs("docs/demo"),
            t1: self.t1,
            max_steps: self.max_steps,
        }
    }
}

fn parse_t1(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(t) if t.is_finite() && t > 0.0 => Ok(t),
        Ok(_) => Err("must be finite and > 0".into()),
        Err(_) => Err(format!("not a number: {s}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Task;

    fn parse(s: &str) -> Result<DemoOptions, String> {
        match crate::parse_line(&format!("xtask demo {s}"))? {
            Task::Demo(a) => Ok(a.resolve()),
            other => Err(format!("{other:?}")),
        }
    }

    #[test]
    fn parses_every_option_and_rejects_bad_ones() {
        let o = parse("--out x --t1 3.5 --max-steps 10").unwrap();
        assert_eq!(o.out, PathBuf::from("x"));
        assert_eq!(o.t1, 3.5);
        assert_eq!(o.max_steps, 10);
        let d = parse("").unwrap();
        assert_eq!(d.out, PathBuf::from("target/demo"));
        assert_eq!(d.docs, None, "the default rewrites no tracked file");
        assert_eq!(d.t1, DEFAULT_T1);
        assert_eq!(
            parse("--refresh-docs").unwrap().docs,
            Some(PathBuf::from("docs/demo"))
        );
        assert_eq!(parse("--no-docs").unwrap().docs, None);
        assert_eq!(parse("--docs d").unwrap().docs, Some(PathBuf::from("d")));
        for (bad, names) in [
            ("--t1 0", "--t1"),
            ("--t1 x", "--t1"),
            ("--t1 inf", "--t1"),
            ("--t1", "--t1"),
            ("--frobnicate", "--frobnicate"),
            ("--docs d --no-docs", "--no-docs"),
        ] {
            let e = parse(bad).expect_err(bad);
            assert!(e.contains(names), "{bad}: {e}");
            assert!(!e.contains('\n'), "{bad}: one line, got {e}");
        }
    }
}
