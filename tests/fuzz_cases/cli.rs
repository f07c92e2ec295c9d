//! Fuzz cases of the `selfmotion` binary's own parsers, shared by the
//! plain-loop fuzzer (`tests/fuzz_cli.rs`) and the cargo-fuzz targets
//! (`fuzz/fuzz_targets/states.rs`, `options.rs`). The including crate
//! compiles the binary's `states` and `options` modules in at its root.

use crate::{options, states};
use clap::Parser;

/// The states-file parser on one input, then the check of each state against
/// a 3-joint model: a bounded, non-empty list or an error, never a panic.
pub fn states_file(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(list) = states::parse(text) {
        assert!(!list.is_empty() && list.len() <= states::MAX_STATES);
        for state in &list {
            if let Ok(checked) = state.check(3, |f| f.to_owned()) {
                assert!(checked.theta.iter().all(|v| v.is_finite()));
            }
        }
    }
}

/// The `inspect` command line on one input (arguments separated by NUL):
/// clap, then the project's own checks; a valid set of options or an error
/// with a message, never a panic.
pub fn command_line(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let args = std::iter::once("selfmotion").chain(text.split('\0'));
    match options::Cli::try_parse_from(args) {
        Ok(cli) => {
            // `check` and `run` take only a path: clap alone parses them.
            if let options::Command::Inspect(args) = cli.command {
                if let Ok(options) = args.options() {
                    assert!(options.coulomb.is_none_or(|s| s.is_finite() && s > 0.0));
                }
            }
        }
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}
