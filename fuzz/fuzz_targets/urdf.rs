//! The URDF reader on arbitrary bytes (libFuzzer): a chain or an error, never
//! a panic; the case is the plain-loop fuzzer's (`fuzz_cases/urdf.rs`).
#![no_main]

#[path = "../../crates/robot-model/tests/fuzz_cases/urdf.rs"]
mod urdf_case;

libfuzzer_sys::fuzz_target!(|data: &[u8]| urdf_case::read(data));
