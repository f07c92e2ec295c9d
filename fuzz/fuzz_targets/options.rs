//! The `inspect` command line on arbitrary bytes (libFuzzer; arguments
//! separated by NUL): clap, then the project's own checks; the case is the
//! plain-loop fuzzer's (`tests/fuzz_cases/cli.rs`).
#![no_main]

#[path = "../../tests/fuzz_cases/cli.rs"]
#[allow(dead_code)] // the other target's case
mod cli_case;
#[path = "../../src/bin/selfmotion/options.rs"]
#[allow(dead_code)]
mod options;
#[path = "../../src/bin/selfmotion/states.rs"]
#[allow(dead_code)]
mod states;

libfuzzer_sys::fuzz_target!(|data: &[u8]| cli_case::command_line(data));
