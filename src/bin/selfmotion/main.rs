//! `selfmotion`: command-line tools on the library. `selfmotion inspect`
//! prints a model's `M`, `N`, regressors, inverse dynamics and task
//! kinematics at given joint states as JSON, for comparison with other tools;
//! `selfmotion inspect --help` says how.

mod options;
mod report;
mod robot;
mod states;

use options::{Options, StateSource};
use report::Report;
use robot::Robot;
use std::io::Write;
use std::process::ExitCode;

/// Top-level usage.
const USAGE: &str = "\
selfmotion <command>

commands:
  inspect   a model's dynamics and kinematics at joint states, as JSON
            (see `selfmotion inspect --help`)";

/// Exit status for bad input.
const BAD_INPUT: u8 = 2;

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            // One line, whatever a parser's message holds.
            let line: Vec<&str> = message.lines().map(str::trim).collect();
            eprintln!("selfmotion: {}", line.join(" "));
            ExitCode::from(BAD_INPUT)
        }
    }
}

/// Runs the command the arguments name.
fn run() -> Result<(), String> {
    let args = std::env::args_os()
        .skip(1)
        .map(|a| {
            a.into_string()
                .map_err(|a| format!("argument {a:?} is not valid UTF-8"))
        })
        .collect::<Result<Vec<String>, String>>()?;
    match args.first().map(String::as_str) {
        Some("inspect") => match options::parse(&args[1..])? {
            Some(options) => inspect(&options),
            None => print(options::HELP),
        },
        Some("-h" | "--help") => print(USAGE),
        Some(other) => Err(format!("unknown command {other:?} (try selfmotion --help)")),
        None => Err("no command given (try selfmotion --help)".into()),
    }
}

/// `selfmotion inspect`: loads the model, evaluates every state, prints JSON.
fn inspect(options: &Options) -> Result<(), String> {
    let robot = Robot::load(&options.model)?;
    let own = robot.parameters();
    let phi = match &options.phi {
        Some(values) => states::values_for("--phi", values, own.nrows())?,
        None => own,
    };
    let names = robot.parameter_names();
    let n = robot.dof();
    let report = |state: &states::JointState| {
        let evaluation = robot.evaluate(phi.as_ref(), state)?;
        Report::new(&robot, &names, phi.as_ref(), state, &evaluation)
    };
    let text = match &options.states {
        StateSource::Lists(state) => {
            let report = report(&state.check(n, |field| format!("--{field}"))?)?;
            serde_json::to_string_pretty(&report)
        }
        StateSource::File(path) => {
            let reports = states::read_file(path)?
                .iter()
                .enumerate()
                .map(|(k, state)| {
                    let label = |field: &str| format!("{}: state {k}: {field}", path.display());
                    report(&state.check(n, label)?)
                })
                .collect::<Result<Vec<_>, String>>()?;
            serde_json::to_string_pretty(&reports)
        }
    }
    .map_err(|e| format!("JSON output: {e}"))?;
    print(&text)
}

/// Writes `text` and a newline to stdout.
fn print(text: &str) -> Result<(), String> {
    writeln!(std::io::stdout().lock(), "{text}").map_err(|e| format!("cannot write output: {e}"))
}
