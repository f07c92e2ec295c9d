//! Fuzzing the URDF reader with the plain-loop mutation fuzzer of
//! `fuzz_support` (issue 12). Ignored by default; run with
//! `SELFMOTION_FUZZ_SECONDS=60 cargo test --workspace --test fuzz_urdf -- --ignored --nocapture`.
#![cfg(feature = "urdf")]

mod fuzz_support;

use selfmotion_model::chain::{SerialChain, UrdfOptions};

/// The reader on one input: a chain or an error, never a panic.
fn read(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let tool = text
        .rsplit("<link name=\"")
        .next()
        .and_then(|rest| rest.split('"').next())
        .unwrap_or("tool");
    for options in [
        UrdfOptions::default(),
        UrdfOptions::default().lock("j1", 0.0).lock("finger1", 0.01),
    ] {
        if let Ok(read) = SerialChain::from_urdf_str_with(text, tool, &options) {
            assert!(read.chain.dof() >= 1);
            for warning in &read.warnings {
                assert!(!warning.to_string().is_empty());
            }
        }
    }
}

#[test]
#[ignore = "fuzzing: run on purpose, with a time budget"]
fn fuzz_urdf_reader() {
    let seeds: Vec<Vec<u8>> = [
        include_str!("urdf/iiwa_like.urdf"),
        include_str!("../../../robots/panda.urdf"),
        r#"<robot name="r"><link name="base"/><link name="l1"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
        <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/><dynamics damping="0.1" friction="0.2"/></joint></robot>"#,
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    let cases = fuzz_support::run("urdf", &seeds, 20, read);
    assert!(cases > 0);
}
