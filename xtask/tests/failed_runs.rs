//! Regressions of issue 12, "Runs that fail must not look successful", on the
//! built `xtask` binary with short runs: an early stop or a non-finite value
//! exits with status 1 and opens the report; bad options are one line naming
//! the option; `--docs` equal to `--out` loses nothing.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn xtask(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_xtask"))
        .args(args)
        .output()
        .expect("xtask runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("xtask-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// One line on stderr naming `option`, status 1, nothing on stdout.
fn assert_refused(args: &[&str], option: &str) -> String {
    let out = xtask(args);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(option), "{args:?}: {err}");
    assert!(out.stdout.is_empty(), "{args:?}");
    err
}

#[test]
fn bad_options_are_one_line_naming_the_option() {
    assert_refused(&["reproduce", "--out", ""], "--out");
    assert_refused(&["demo", "--out", ""], "--out");
    let err = assert_refused(&["reproduce", "--rtol", "1e-250"], "--rtol");
    assert!(!err.contains("inf"), "{err}");
    assert_refused(
        &["reproduce", "--initial-estimate", "1,2"],
        "--initial-estimate",
    );
    let err = assert_refused(&["demo", "--t1", "-1"], "--t1");
    assert!(err.contains("must be finite and > 0"), "{err}");
    assert_refused(&["reproduce", "--rtol", "-1e-9"], "--rtol");
    assert_refused(
        &["reproduce", "--initial-estimate", "-1,2"],
        "--initial-estimate",
    );
    assert_refused(&["frobnicate"], "frobnicate");
    let help = xtask(&["reproduce", "--help"]);
    assert_eq!(help.status.code(), Some(0));
    assert!(text(&help.stdout).contains("--refresh-docs"));
}

#[test]
fn an_estimate_the_loop_refuses_names_the_option() {
    // φ̂(t0) = 1e308 φ overflows to inf in the controller's construction.
    let dir = scratch("estimate");
    let out = xtask(&[
        "reproduce",
        "--initial-estimate",
        "1e308",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("--initial-estimate 1e308: "), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn report(dir: &Path) -> String {
    std::fs::read_to_string(dir.join("report.md")).expect("report.md written")
}

#[test]
fn reproduce_runs_that_stop_early_fail_the_command_and_open_the_report() {
    // What `--initial-estimate 1e300` did (the runs stop at t = 0 on the
    // step budget, the CSV holds inf, the command exited 0), made short:
    // a 50-step budget stops every run early.
    let dir = scratch("reproduce-stop");
    let out = xtask(&[
        "reproduce",
        "--initial-estimate",
        "1e30",
        "--only",
        "paper",
        "--max-steps",
        "50",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("run protocol_ks2 stopped early"), "{err}");
    let md = report(&dir);
    let top: String = md.lines().take(6).collect::<Vec<_>>().join("\n");
    assert!(top.contains("FAILED"), "{top}");
    assert!(top.contains("run protocol_ks2 stopped early"), "{top}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn demo_runs_that_stop_early_fail_the_command_and_open_the_report() {
    let dir = scratch("demo-stop");
    let out = xtask(&[
        "demo",
        "--t1",
        "0.05",
        "--max-steps",
        "3",
        "--out",
        dir.to_str().unwrap(),
    ]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("run panda_ks2 stopped early"), "{err}");
    let md = report(&dir);
    assert!(md.lines().take(6).any(|l| l.contains("FAILED")), "{md}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn docs_equal_to_out_loses_nothing() {
    let dir = scratch("demo-self-copy");
    let d = dir.to_str().unwrap();
    let out = xtask(&["demo", "--t1", "0.02", "--out", d, "--docs", d]);
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "{}", text(&out.stderr));
    assert!(stdout.contains("is the output folder"), "{stdout}");
    assert!(!stdout.contains("refreshed"), "{stdout}");
    let mut pngs = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        assert!(!bytes.is_empty(), "{} was truncated", path.display());
        if path.extension().is_some_and(|x| x == "png") {
            assert_eq!(&bytes[1..4], b"PNG", "{}", path.display());
            pngs += 1;
        }
    }
    assert_eq!(pngs, 7);
    assert!(report(&dir).starts_with("# Demo"));
    let _ = std::fs::remove_dir_all(&dir);
}
