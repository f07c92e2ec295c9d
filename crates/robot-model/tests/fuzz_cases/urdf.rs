//! One fuzz case of the URDF reader, shared by the plain-loop fuzzer
//! (`tests/fuzz_urdf.rs`) and the cargo-fuzz target (`fuzz/fuzz_targets/urdf.rs`).

use selfmotion_model::chain::{SerialChain, UrdfOptions};

/// The reader on one input: a chain or an error, never a panic.
pub fn read(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // The tool is the last link named in the text, if any, so that deep paths
    // are reached; locks on "j1" and "finger1" exercise the locking code.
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
