//! The `inspect` command line on arbitrary arguments (NUL-separated): clap,
//! then the project's own checks (model choice, lists, `--lock`, `--coulomb`):
//! errors, never panics.
#![no_main]

#[path = "../../src/bin/selfmotion/options.rs"]
#[allow(dead_code)]
mod options;
#[path = "../../src/bin/selfmotion/states.rs"]
#[allow(dead_code)]
mod states;

use clap::Parser;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let args = std::iter::once("selfmotion").chain(text.split('\0'));
    if let Ok(cli) = options::Cli::try_parse_from(args) {
        let options::Command::Inspect(args) = cli.command;
        let _ = args.options();
    }
});
