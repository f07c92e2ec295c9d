//! Fuzzing the `selfmotion` binary's own parsers, the states file (JSON) and
//! the command line (clap, then the project's checks), with the plain-loop
//! mutation fuzzer of the model crate's `fuzz_support` (issue 12). The
//! binary's modules are compiled in here from their files. Ignored by
//! default; run with
//! `SELFMOTION_FUZZ_SECONDS=60 cargo test --workspace --test fuzz_cli -- --ignored --nocapture`.

#[path = "fuzz_cases/cli.rs"]
mod cli_case;
#[path = "../crates/robot-model/tests/fuzz_support/mod.rs"]
mod fuzz_support;
#[allow(dead_code)]
#[path = "../src/bin/selfmotion/options.rs"]
mod options;
#[allow(dead_code)]
#[path = "../src/bin/selfmotion/states.rs"]
mod states;

#[test]
#[ignore = "fuzzing: run on purpose, with a time budget"]
fn fuzz_states_file() {
    let seeds: Vec<Vec<u8>> = [
        r#"[{"theta": [1, 2, 3]}, {"theta": [0.1, -0.2, 3e-5], "dtheta": [0, 0, 1], "ddtheta": [1, 1, 1]}]"#,
        r#"[{"theta": [1, 2, 3], "dtheta": null}]"#,
        "[]",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    let cases = fuzz_support::run("states", &seeds, 10, cli_case::states_file);
    assert!(cases > 0);
}

#[test]
#[ignore = "fuzzing: run on purpose, with a time budget"]
fn fuzz_command_line() {
    // Arguments separated by NUL.
    let seeds: Vec<Vec<u8>> = [
        "inspect\x00--model\x00paper\x00--theta\x000.1,0.2,0.3\x00--phi\x001,2,3,4,5,6,7,8,9",
        "inspect\x00--urdf\x00a.urdf\x00--tool\x00t\x00--lock\x00j1=0.5\x00--coulomb\x000.01\x00--states\x00s.json",
        "inspect\x00--model=panda\x00--tool=panda_tool\x00--theta=-1,2\x00--dtheta=1e400\x00--non-physical",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    let cases = fuzz_support::run("command_line", &seeds, 10, cli_case::command_line);
    assert!(cases > 0);
}
