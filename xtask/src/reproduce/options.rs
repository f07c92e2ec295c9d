//! Command-line options of `cargo xtask reproduce`.

use super::runs::MAX_STEPS;
use crate::output::{OutputArgs, step_budget};
use selfmotion::sim::Dopri5Options;
use std::fmt;
use std::path::PathBuf;

/// Which window(s) to run.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Only {
    /// Both: runs over [0, 100] s, the paper window [0, 40] s read from them.
    Both,
    /// The paper window [0, 40] s only.
    Paper,
    /// The extended window [0, 100] s only.
    Extended,
}

/// The window named by `--only`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum Window {
    /// [0, 40] s.
    Paper,
    /// [0, 100] s.
    Extended,
}

/// The initial estimate named on the command line.
#[derive(Debug, Clone, PartialEq)]
pub enum Estimate {
    /// `φ̂(t0) = f φ`.
    Fraction(f64),
    /// Explicit values.
    Values(Vec<f64>),
}

impl fmt::Display for Estimate {
    /// As the command line would give it (shortest round-trip numbers).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Fraction(x) => write!(f, "{x:?}"),
            Self::Values(v) => {
                let text: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
                write!(f, "{}", text.join(","))
            }
        }
    }
}

pub const EXIT_STATUS: &str = "\
Writes target/reproduce (or --out) and rewrites no tracked file unless
--refresh-docs or --docs is given.

Exit status: 1 when a run stops before its end time (a controller or plant
error: singular J, M-hat not invertible, an estimate leaving the admissible
set; a non-finite state; the step budget; a collapsing step), when a run
records a non-finite value, when a closed-loop identity exceeds its tolerance
on the samples recorded (report.md then says so at its top), or on a bad
option (one line on stderr) or a failure to write; 0 otherwise.";

/// `cargo xtask reproduce`: the simulation of Tatlicioglu et al. (2009),
/// section 7, under the project's protocol (DESIGN.md): runs with k_s = 2 and
/// k_s = 0, CSVs of every sample, the paper's six figures and more (PNG +
/// SVG), and report.md with the claims table and every departure from the
/// printed paper.
#[derive(Debug, Clone, PartialEq, clap::Args)]
#[command(after_help = EXIT_STATUS)]
pub struct ReproduceArgs {
    #[command(flatten)]
    pub output: OutputArgs,
    /// The protocol's initial estimate: half | exact | a fraction f
    /// (phi_hat = f*phi) | 9 comma-separated numbers
    #[arg(long, value_name = "E", default_value = "half", value_parser = parse_estimate,
          allow_hyphen_values = true)]
    pub initial_estimate: Estimate,
    /// Integrator relative tolerance, in [2.2e-15, 0.01) (absolute tolerance
    /// 1e-3 * R)
    #[arg(long, value_name = "R", default_value = "1e-9", value_parser = parse_rtol,
          allow_hyphen_values = true)]
    pub rtol: f64,
    /// Only the [0, 40] s or the [0, 100] s window [default: both, from
    /// [0, 100] s runs]
    #[arg(long, value_enum)]
    pub only: Option<Window>,
    /// Step budget of each run (accepted + rejected steps)
    #[arg(long, value_name = "N", default_value_t = MAX_STEPS,
          value_parser = step_budget)]
    pub max_steps: usize,
}

/// The options resolved.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Output folder.
    pub out: PathBuf,
    /// The protocol's initial estimate.
    pub estimate: Estimate,
    /// Relative tolerance of the integrator (the absolute one is 1e-3 × it).
    pub rtol: f64,
    /// Window selection.
    pub only: Only,
    /// Step budget of each run.
    pub max_steps: usize,
    /// Where to refresh the committed copies of the figures and the report
    /// (`None`, the default: do not).
    pub docs: Option<PathBuf>,
}

impl ReproduceArgs {
    /// The options with their defaults filled in.
    pub fn resolve(&self) -> Options {
        Options {
            out: self.output.out("target/reproduce"),
            estimate: self.initial_estimate.clone(),
            rtol: self.rtol,
            only: match self.only {
                None => Only::Both,
                Some(Window::Paper) => Only::Paper,
                Some(Window::Extended) => Only::Extended,
            },
            max_steps: self.max_steps,
            docs: self.output.docs("docs/reproduction"),
        }
    }
}

/// A relative tolerance the integrator accepts ([`Dopri5Options::validate`],
/// with the absolute tolerance 1e-3 times it) and below 0.01.
fn parse_rtol(s: &str) -> Result<f64, String> {
    let rtol: f64 = s.parse().map_err(|_| format!("not a number: {s}"))?;
    if !(rtol > 0.0 && rtol < 1e-2) {
        return Err("must be in (0, 0.01)".into());
    }
    let options = Dopri5Options {
        rtol,
        atol: 1e-3 * rtol,
        ..Default::default()
    };
    options.validate().map_err(|e| e.to_string())?;
    Ok(rtol)
}

fn parse_estimate(s: &str) -> Result<Estimate, String> {
    match s {
        "half" => return Ok(Estimate::Fraction(0.5)),
        "exact" => return Ok(Estimate::Fraction(1.0)),
        _ => {}
    }
    let values: Result<Vec<f64>, _> = s.split(',').map(|v| v.trim().parse::<f64>()).collect();
    match values {
        Ok(v) if v.iter().any(|x| !x.is_finite()) => Err(format!("non-finite value in {s}")),
        Ok(v) if v.len() == 1 => Ok(Estimate::Fraction(v[0])),
        Ok(v) if v.len() == 9 => Ok(Estimate::Values(v)),
        Ok(v) => Err(format!(
            "takes half, exact, one fraction or 9 numbers; got {} numbers",
            v.len()
        )),
        Err(_) => Err(format!("cannot read {s}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{Cli, Task};
    use clap::Parser;

    fn parse(s: &str) -> Result<Options, String> {
        match crate::parse_line(&format!("xtask reproduce {s}"))? {
            Task::Reproduce(a) => Ok(a.resolve()),
            other => Err(format!("{other:?}")),
        }
    }

    #[test]
    fn parses_every_option_and_rejects_bad_ones() {
        let o = parse("--out x --initial-estimate exact --rtol 1e-8 --only paper").unwrap();
        assert_eq!(o.out, PathBuf::from("x"));
        assert_eq!(o.estimate, Estimate::Fraction(1.0));
        assert_eq!(o.rtol, 1e-8);
        assert_eq!(o.only, Only::Paper);
        assert_eq!(o.max_steps, MAX_STEPS);
        let d = parse("").unwrap();
        assert_eq!(d.out, PathBuf::from("target/reproduce"));
        assert_eq!(d.docs, None, "the default rewrites no tracked file");
        assert_eq!(d.only, Only::Both);
        assert_eq!(d.estimate, Estimate::Fraction(0.5));
        assert_eq!(parse("--no-docs").unwrap().docs, None);
        assert_eq!(
            parse("--refresh-docs").unwrap().docs,
            Some(PathBuf::from("docs/reproduction"))
        );
        assert_eq!(parse("--docs d").unwrap().docs, Some(PathBuf::from("d")));
        let nine = parse("--initial-estimate 1,2,3,4,5,6,7,8,9").unwrap();
        assert_eq!(
            nine.estimate,
            Estimate::Values((1..=9).map(f64::from).collect())
        );
        assert_eq!(
            nine.estimate.to_string(),
            "1.0,2.0,3.0,4.0,5.0,6.0,7.0,8.0,9.0"
        );
        for (bad, names) in [
            ("--rtol 0", "--rtol"),
            ("--rtol x", "--rtol"),
            ("--rtol 1e-250", "--rtol"),
            ("--only all", "--only"),
            ("--initial-estimate 1,2", "--initial-estimate"),
            ("--initial-estimate inf", "--initial-estimate"),
            ("--max-steps 0", "--max-steps"),
            ("--frobnicate", "--frobnicate"),
            ("--out", "--out"),
            ("--no-docs --refresh-docs", "--refresh-docs"),
        ] {
            let e = parse(bad).expect_err(bad);
            assert!(e.contains(names), "{bad}: {e}");
            assert!(!e.contains('\n'), "{bad}: one line, got {e}");
        }
        // The library's tolerance floor is the reason given, once.
        let e = parse("--rtol 1e-250").unwrap_err();
        assert!(e.contains("f64 cannot resolve"), "{e}");
    }

    #[test]
    fn an_empty_output_folder_is_refused() {
        let e = Cli::try_parse_from(["xtask", "reproduce", "--out", ""]).unwrap_err();
        assert!(crate::one_line(&e).contains("--out"), "{e}");
    }
}
