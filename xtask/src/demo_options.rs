//! Command-line options of `cargo xtask demo`.

use crate::options::{number, walk};
use std::path::PathBuf;

/// Parsed options.
#[derive(Debug, Clone, PartialEq)]
pub struct DemoOptions {
    /// Output folder (CSV, figures, report.md).
    pub out: PathBuf,
    /// Where to refresh the committed copies of the figures and the report
    /// (`None`: do not).
    pub docs: Option<PathBuf>,
    /// End of the runs (s).
    pub t1: f64,
}

/// The default horizon (s): two rounds of the 4 s circle (why: report.md,
/// "Setup").
pub const DEFAULT_T1: f64 = 8.0;

pub const HELP: &str = "\
cargo xtask demo [OPTIONS]

The 7-joint Franka Panda (robots/panda.urdf, p = 77 parameters) tracks a
circle with its tool from a wrong parameter estimate, with the joint-limit
sub-task (k_s = 2) and without it (k_s = 0). Writes a CSV of every sample
per run, figures (PNG + SVG) and report.md.

Options:
  --out DIR     output folder (default: target/demo)
  --t1 S        end of the runs in s (default: 8)
  --docs DIR    also copy the PNG figures and report.md there
                (default: docs/demo, the copies the README shows)
  --no-docs     do not refresh those copies
  -h, --help    this text

Exit status: 1 when a run stops early (a controller or plant error, a
non-finite state, the step budget), when a recorded value is not finite, when
a closed-loop identity exceeds its tolerance, or on a bad option or a failure
to write; 0 otherwise.";

/// Parses `args` (without the program name and the `demo` word); `None` for `--help`.
pub fn parse(args: &[String]) -> Result<Option<DemoOptions>, String> {
    let mut o = DemoOptions {
        out: PathBuf::from("target/demo"),
        docs: Some(PathBuf::from("docs/demo")),
        t1: DEFAULT_T1,
    };
    let (mut out, mut docs) = (o.out.clone(), o.docs.clone());
    let help = !walk(args, &mut out, &mut docs, |a, value| {
        match a {
            "--t1" => {
                let v = value("--t1")?;
                o.t1 = number("--t1", &v)?;
                if !(o.t1.is_finite() && o.t1 > 0.0) {
                    return Err(format!("--t1 must be finite and > 0, got {v}"));
                }
            }
            _ => return Ok(false),
        }
        Ok(true)
    })?;
    (o.out, o.docs) = (out, docs);
    Ok((!help).then_some(o))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn parses_every_option_and_rejects_bad_ones() {
        let o = parse(&args("--out x --t1 3.5")).unwrap().unwrap();
        assert_eq!(o.out, PathBuf::from("x"));
        assert_eq!(o.t1, 3.5);
        assert_eq!(o.docs, Some(PathBuf::from("docs/demo")));
        assert_eq!(parse(&args("--no-docs")).unwrap().unwrap().docs, None);
        assert_eq!(
            parse(&args("--docs d")).unwrap().unwrap().docs,
            Some(PathBuf::from("d"))
        );
        assert_eq!(parse(&args("-h")).unwrap(), None);
        for bad in ["--t1 0", "--t1 x", "--t1 inf", "--t1", "--frobnicate"] {
            assert!(parse(&args(bad)).is_err(), "{bad} accepted");
        }
    }
}
