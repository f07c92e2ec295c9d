//! Fuzzing the URDF reader with the plain-loop mutation fuzzer of
//! `fuzz_support` (issue 12). Ignored by default; run with
//! `SELFMOTION_FUZZ_SECONDS=60 cargo test --workspace --test fuzz_urdf -- --ignored --nocapture`.
#![cfg(feature = "urdf")]

mod fuzz_support;

#[path = "fuzz_cases/urdf.rs"]
mod urdf_case;

use urdf_case::read;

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
