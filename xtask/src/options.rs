//! Command-line options of `cargo xtask reproduce`.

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

/// The initial estimate named on the command line.
#[derive(Debug, Clone, PartialEq)]
pub enum Estimate {
    /// `φ̂(t0) = f φ`.
    Fraction(f64),
    /// Explicit values.
    Values(Vec<f64>),
}

/// Parsed options.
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
    /// Where to refresh the committed copies of the figures and the report
    /// (`None`: do not).
    pub docs: Option<PathBuf>,
}

pub const HELP: &str = "\
cargo xtask reproduce [OPTIONS]

Reproduces the simulation of Tatlicioglu et al. (2009), section 7, under the
project's protocol (DESIGN.md): runs with k_s = 2 and k_s = 0, CSVs of every
sample, the paper's six figures and more (PNG + SVG), and report.md with the
claims table and every departure from the printed paper.

Options:
  --out DIR                   output folder (default: target/reproduce)
  --initial-estimate E        half | exact | a fraction f (phi_hat = f*phi) |
                              9 comma-separated numbers (default: half)
  --rtol R                    integrator relative tolerance (default: 1e-9;
                              absolute tolerance 1e-3 * R)
  --only paper|extended       only the [0, 40] s or the [0, 100] s window
                              (default: both, from [0, 100] s runs)
  --docs DIR                  also copy the PNG figures and report.md there
                              (default: docs/reproduction, the copies the
                              README shows)
  --no-docs                   do not refresh those copies
  -h, --help                  this text

Exit status: 1 when a run fails (the controller or the plant returns an
error: singular J, M-hat not invertible, an estimate leaving the admissible
set; or the state becomes non-finite), when a closed-loop identity exceeds its
tolerance on the samples recorded, or on a bad option or a failure to write;
0 otherwise. A run that ends on its step budget (the adaptive step shrinking
without end as the solution enters a fast transient) is a result, not a
failure: it is reported with its time, and the claims it cannot reach are
marked not reproduced.";

/// Parses `args` (without the program name and the `reproduce` word).
pub fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let mut o = Options {
        out: PathBuf::from("target/reproduce"),
        estimate: Estimate::Fraction(0.5),
        rtol: 1e-9,
        only: Only::Both,
        docs: Some(PathBuf::from("docs/reproduction")),
    };
    let (mut out, mut docs) = (o.out.clone(), o.docs.clone());
    let help = !walk(args, &mut out, &mut docs, |a, value| {
        match a {
            "--initial-estimate" => o.estimate = parse_estimate(&value("--initial-estimate")?)?,
            "--rtol" => {
                let v = value("--rtol")?;
                o.rtol = number("--rtol", &v)?;
                if !(o.rtol.is_finite() && o.rtol > 0.0 && o.rtol < 1e-2) {
                    return Err(format!("--rtol must be in (0, 0.01), got {v}"));
                }
            }
            "--only" => {
                o.only = match value("--only")?.as_str() {
                    "paper" => Only::Paper,
                    "extended" => Only::Extended,
                    other => return Err(format!("--only takes paper or extended, got {other}")),
                }
            }
            _ => return Ok(false),
        }
        Ok(true)
    })?;
    (o.out, o.docs) = (out, docs);
    Ok((!help).then_some(o))
}

/// The next command-line word, as a flag's value (`name` names the flag in the error).
pub type Value<'a> = dyn FnMut(&str) -> Result<String, String> + 'a;

/// Walks `args`: the shared flags ([`output_flag`]) set `out` and `docs`,
/// every other flag goes to `own(flag, value)`, which returns `Ok(false)` for
/// a flag it does not know. Returns `Ok(false)` for `--help`.
pub fn walk(
    args: &[String],
    out: &mut PathBuf,
    docs: &mut Option<PathBuf>,
    mut own: impl FnMut(&str, &mut Value<'_>) -> Result<bool, String>,
) -> Result<bool, String> {
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value (see --help)"))
        };
        match output_flag(a, &mut value, out, docs)? {
            Flag::Help => return Ok(false),
            Flag::Taken => {}
            Flag::Other => {
                if !own(a, &mut value)? {
                    return Err(format!("unknown option {a} (see --help)"));
                }
            }
        }
    }
    Ok(true)
}

/// What [`output_flag`] made of a command-line word.
pub enum Flag {
    /// `-h` or `--help`.
    Help,
    /// One of the output flags, applied.
    Taken,
    /// Not one of them: the command's own flag, or unknown.
    Other,
}

/// The flags `reproduce` and `demo` share: `-h`/`--help`, `--out DIR`,
/// `--docs DIR` and `--no-docs`, applied to `out` and `docs`; `value` takes
/// the next word as the flag's value.
pub fn output_flag(
    flag: &str,
    value: &mut impl FnMut(&str) -> Result<String, String>,
    out: &mut PathBuf,
    docs: &mut Option<PathBuf>,
) -> Result<Flag, String> {
    match flag {
        "-h" | "--help" => return Ok(Flag::Help),
        "--out" => *out = PathBuf::from(value("--out")?),
        "--docs" => *docs = Some(PathBuf::from(value("--docs")?)),
        "--no-docs" => *docs = None,
        _ => return Ok(Flag::Other),
    }
    Ok(Flag::Taken)
}

/// The number in the value `v` of flag `name`.
pub fn number(name: &str, v: &str) -> Result<f64, String> {
    v.parse().map_err(|_| format!("{name}: not a number: {v}"))
}

fn parse_estimate(s: &str) -> Result<Estimate, String> {
    match s {
        "half" => return Ok(Estimate::Fraction(0.5)),
        "exact" => return Ok(Estimate::Fraction(1.0)),
        _ => {}
    }
    let values: Result<Vec<f64>, _> = s.split(',').map(|v| v.trim().parse::<f64>()).collect();
    match values {
        Ok(v) if v.iter().any(|x| !x.is_finite()) => {
            Err(format!("--initial-estimate: non-finite value in {s}"))
        }
        Ok(v) if v.len() == 1 => Ok(Estimate::Fraction(v[0])),
        Ok(v) if v.len() == 9 => Ok(Estimate::Values(v)),
        Ok(v) => Err(format!(
            "--initial-estimate takes half, exact, one fraction or 9 numbers; got {} numbers",
            v.len()
        )),
        Err(_) => Err(format!("--initial-estimate: cannot read {s}")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn parses_every_option_and_rejects_bad_ones() {
        let o = parse(&args(
            "--out x --initial-estimate exact --rtol 1e-8 --only paper",
        ))
        .unwrap()
        .unwrap();
        assert_eq!(o.out, PathBuf::from("x"));
        assert_eq!(o.estimate, Estimate::Fraction(1.0));
        assert_eq!(o.rtol, 1e-8);
        assert_eq!(o.only, Only::Paper);
        assert_eq!(o.docs, Some(PathBuf::from("docs/reproduction")));
        assert_eq!(parse(&args("--no-docs")).unwrap().unwrap().docs, None);
        assert_eq!(
            parse(&args("--docs d")).unwrap().unwrap().docs,
            Some(PathBuf::from("d"))
        );
        let nine = parse(&args("--initial-estimate 1,2,3,4,5,6,7,8,9"))
            .unwrap()
            .unwrap();
        assert_eq!(
            nine.estimate,
            Estimate::Values((1..=9).map(f64::from).collect())
        );
        assert_eq!(parse(&args("--help")).unwrap(), None);
        for bad in [
            "--rtol 0",
            "--rtol x",
            "--only all",
            "--initial-estimate 1,2",
            "--frobnicate",
            "--out",
        ] {
            assert!(parse(&args(bad)).is_err(), "{bad} accepted");
        }
    }
}
