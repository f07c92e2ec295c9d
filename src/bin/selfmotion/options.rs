//! Command-line options of `selfmotion inspect`.

use crate::states::State;
use std::path::PathBuf;

/// Usage of `selfmotion inspect`, printed by `--help`.
pub const HELP: &str = "\
selfmotion inspect: print a model's dynamics and kinematics at given joint states as JSON

Usage:
  selfmotion inspect MODEL [--phi a,b,...] STATE

MODEL (one of):
  --model paper           the paper's planar 3-link arm (eq. 68, ERRATA E1), its phi,
                          the tip-position task (m = 2)
  --model panda           the shipped Franka Emika Panda (robots/panda.urdf), tool
                          frame panda_tool unless --tool NAME, tool-position task (m = 3)
  --urdf PATH --tool NAME a serial chain from a URDF file, from its root to the link
                          NAME (the tool frame); viscous friction from <dynamics damping>
  --phi a,b,...           use these p parameters instead of the model's own phi

STATE (one of):
  --theta a,b,...         joint positions (rad or m), n values
  [--dtheta a,b,...]      joint rates, n values (default 0)
  [--ddtheta a,b,...]     joint accelerations, n values (default 0)
  --states FILE.json      an array of {\"theta\": [...], \"dtheta\": [...], \"ddtheta\": [...]}
                          (dtheta and ddtheta may be left out: zero)

Output (stdout): one JSON object per state (an array of them for --states) with
model, tool, n, p, phi, parameters (the names of phi's entries, in order), theta,
dtheta, ddtheta, M (n x n, rows), N, Y (n x p), Y_M = Y_M(theta, ddtheta),
Y_N = Y_N(theta, dtheta), tau (inverse dynamics, = Y phi = M ddtheta + N), x, J
(m x n) and Jdot. Numbers are printed in the shortest form that reads back to
the same f64.

Exit status: 0 on success, 2 on bad input (unknown option, wrong list length,
NaN or infinity, unreadable or malformed file, unknown tool frame, a model
error), with a one-line message on stderr.";

/// Where the model comes from.
#[derive(Debug, Clone, PartialEq)]
pub enum ModelChoice {
    /// The paper's 3-link arm.
    Paper,
    /// The shipped Panda, with this tool frame (default `panda_tool`).
    Panda {
        /// The URDF link whose frame is the tool.
        tool: String,
    },
    /// A URDF file and its tool frame.
    Urdf {
        /// The file.
        path: PathBuf,
        /// The URDF link whose frame is the tool.
        tool: String,
    },
}

/// Where the joint states come from.
#[derive(Debug, Clone, PartialEq)]
pub enum StateSource {
    /// One state from `--theta`, `--dtheta`, `--ddtheta`.
    Lists(State),
    /// A JSON file of states.
    File(PathBuf),
}

/// What `selfmotion inspect` was asked to do.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// The model.
    pub model: ModelChoice,
    /// `φ` in place of the model's own, unchecked length.
    pub phi: Option<Vec<f64>>,
    /// The states.
    pub states: StateSource,
}

/// The flags that take a value, as given (each at most once).
#[derive(Default)]
struct Raw {
    model: Option<String>,
    urdf: Option<String>,
    tool: Option<String>,
    phi: Option<String>,
    theta: Option<String>,
    dtheta: Option<String>,
    ddtheta: Option<String>,
    states: Option<String>,
}

impl Raw {
    /// The slot of flag `name`, `None` for an unknown flag.
    fn slot(&mut self, name: &str) -> Option<&mut Option<String>> {
        Some(match name {
            "--model" => &mut self.model,
            "--urdf" => &mut self.urdf,
            "--tool" => &mut self.tool,
            "--phi" => &mut self.phi,
            "--theta" => &mut self.theta,
            "--dtheta" => &mut self.dtheta,
            "--ddtheta" => &mut self.ddtheta,
            "--states" => &mut self.states,
            _ => return None,
        })
    }
}

/// Parses the arguments after `inspect`: `Ok(None)` for `--help`.
///
/// Flags take their value as the next argument or after `=`
/// (`--theta=0.1,0.2`), so negative numbers need no quoting.
pub fn parse(args: &[String]) -> Result<Option<Options>, String> {
    let mut raw = Raw::default();
    let mut it = args.iter();
    while let Some(arg) = it.next() {
        if arg == "-h" || arg == "--help" {
            return Ok(None);
        }
        let (name, inline) = match arg.split_once('=') {
            Some((name, value)) if name.starts_with("--") => (name, Some(value.to_owned())),
            _ => (arg.as_str(), None),
        };
        let slot = raw
            .slot(name)
            .ok_or_else(|| format!("unknown option {arg:?} (see selfmotion inspect --help)"))?;
        if slot.is_some() {
            return Err(format!("{name} is given twice"));
        }
        let value = match inline {
            Some(value) => value,
            None => it
                .next()
                .cloned()
                .ok_or_else(|| format!("{name} needs a value"))?,
        };
        *slot = Some(value);
    }
    let model = model_choice(&mut raw)?;
    let phi = raw.phi.as_deref().map(|s| list("--phi", s)).transpose()?;
    let states = state_source(raw)?;
    Ok(Some(Options { model, phi, states }))
}

/// The model named by `--model` or `--urdf` and `--tool`.
fn model_choice(raw: &mut Raw) -> Result<ModelChoice, String> {
    let tool = raw.tool.take();
    match (raw.model.take(), raw.urdf.take()) {
        (Some(_), Some(_)) => Err("give either --model or --urdf, not both".into()),
        (None, None) => {
            Err("no model: give --model paper, --model panda or --urdf PATH --tool NAME".into())
        }
        (None, Some(path)) => {
            let tool = tool.ok_or("--urdf needs --tool NAME (the tool frame's link)")?;
            Ok(ModelChoice::Urdf {
                path: path.into(),
                tool,
            })
        }
        (Some(name), None) => match (name.as_str(), tool) {
            ("paper", None) => Ok(ModelChoice::Paper),
            ("paper", Some(_)) => Err("--tool does not apply to --model paper".into()),
            ("panda", tool) => Ok(ModelChoice::Panda {
                tool: tool.unwrap_or_else(|| "panda_tool".into()),
            }),
            (other, _) => Err(format!("unknown model {other:?} (paper or panda)")),
        },
    }
}

/// The states of `--states` or of the three lists.
fn state_source(raw: Raw) -> Result<StateSource, String> {
    match (raw.states, raw.theta) {
        (Some(_), Some(_)) => Err("give either --states or --theta, not both".into()),
        (None, None) => Err("no state: give --theta (and --dtheta, --ddtheta) or --states".into()),
        (Some(path), None) => {
            if raw.dtheta.is_some() || raw.ddtheta.is_some() {
                return Err("--dtheta and --ddtheta go with --theta, not --states".into());
            }
            Ok(StateSource::File(path.into()))
        }
        (None, Some(theta)) => {
            let optional = |name, value: Option<String>| value.map(|s| list(name, &s)).transpose();
            Ok(StateSource::Lists(State {
                theta: list("--theta", &theta)?,
                dtheta: optional("--dtheta", raw.dtheta)?,
                ddtheta: optional("--ddtheta", raw.ddtheta)?,
            }))
        }
    }
}

/// A comma-separated list of numbers given to flag `name`.
fn list(name: &str, s: &str) -> Result<Vec<f64>, String> {
    s.split(',')
        .enumerate()
        .map(|(i, item)| {
            let item = item.trim();
            item.parse::<f64>()
                .map_err(|_| format!("{name}: entry {i} ({item:?}) is not a number"))
        })
        .collect()
}
