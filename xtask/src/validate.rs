//! `cargo xtask validate`: the MuJoCo validation ladder of issue 15 with its
//! set-up in one command. It installs libmujoco 3.17.0 from PyPI into
//! `target/mujoco` when it is missing (`crates/mujoco/install-mujoco.sh`),
//! then runs the `validate` program of `crates/mujoco` (a Cargo workspace of
//! its own, so that `cargo test --workspace` never needs MuJoCo) in release
//! mode, which writes one CSV per run, `summary.md` and the figures
//! (`figures/*.png`, `*.svg`) into `--out`.

use clap::Args;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Options of `cargo xtask validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// Folder for the runs' CSVs, summary.md and figures/ (created if missing)
    #[arg(long, default_value = "target/validation")]
    pub out: PathBuf,
    /// Simulated time of each run (s, > 0)
    #[arg(long, default_value_t = 8.0)]
    pub t1: f64,
}

/// Checks the options before anything is installed or built.
fn check(args: &ValidateArgs) -> Result<(), String> {
    if !(args.t1 > 0.0 && args.t1.is_finite()) {
        return Err(format!(
            "--t1 must be a finite number of seconds > 0, not {}",
            args.t1
        ));
    }
    if args.out.as_os_str().is_empty() {
        return Err("--out must name a folder, not the empty string".into());
    }
    Ok(())
}

/// Runs `program` with `arguments` in `dir`, failing with `what` and the
/// exit status if it does not succeed.
fn run(
    what: &str,
    dir: &Path,
    program: &Path,
    arguments: &[&std::ffi::OsStr],
) -> Result<bool, String> {
    let status = Command::new(program)
        .args(arguments)
        .current_dir(dir)
        .status()
        .map_err(|e| format!("{what}: could not start {}: {e}", program.display()))?;
    if !status.success() {
        eprintln!("{what} failed ({status})");
    }
    Ok(status.success())
}

/// `cargo xtask validate`: `Ok(false)` if the installation or a run failed
/// (the validation program prints why and exits non-zero).
pub fn validate(args: &ValidateArgs) -> Result<bool, String> {
    check(args)?;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .ok_or("xtask is not inside the repository")?
        .to_path_buf();
    let crate_dir = root.join("crates/mujoco");
    let out = std::env::current_dir()
        .map_err(|e| format!("current folder: {e}"))?
        .join(&args.out);
    if !run(
        "installing MuJoCo",
        &root,
        &crate_dir.join("install-mujoco.sh"),
        &[],
    )? {
        return Ok(false);
    }
    // The crate's .cargo/config.toml (target folder, library path) is found
    // from the current folder, so cargo runs inside the crate.
    let cargo = PathBuf::from(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    let t1 = args.t1.to_string();
    run(
        "the validation ladder",
        &crate_dir,
        &cargo,
        &[
            "run".as_ref(),
            "--release".as_ref(),
            "--quiet".as_ref(),
            "--bin".as_ref(),
            "validate".as_ref(),
            "--".as_ref(),
            "--out".as_ref(),
            out.as_os_str(),
            "--t1".as_ref(),
            t1.as_ref(),
        ],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn args(out: &str, t1: f64) -> ValidateArgs {
        ValidateArgs {
            out: out.into(),
            t1,
        }
    }

    #[test]
    fn bad_options_are_refused_before_anything_runs() {
        for t1 in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            let message = validate(&args("target/validation", t1)).unwrap_err();
            assert!(message.contains("--t1"), "{message}");
        }
        let message = validate(&args("", 1.0)).unwrap_err();
        assert!(message.contains("--out"), "{message}");
        assert!(check(&args("target/validation", 8.0)).is_ok());
    }
}
