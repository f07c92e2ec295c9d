//! The URDF reader on arbitrary text: it returns a chain or an error, never
//! panics, overflows the stack or allocates without bound.
#![no_main]

use libfuzzer_sys::fuzz_target;
use selfmotion_model::chain::{SerialChain, UrdfOptions};

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    // The tool is the last link named in the text, if any, so that deep paths
    // are reached; a lock on "j1" exercises the locking code.
    let tool = text
        .rsplit("<link name=\"")
        .next()
        .and_then(|rest| rest.split('"').next())
        .unwrap_or("tool");
    let options = UrdfOptions::default().lock("j1", 0.0);
    for options in [UrdfOptions::default(), options] {
        if let Ok(read) = SerialChain::from_urdf_str_with(text, tool, &options) {
            assert!(read.chain.dof() >= 1);
            for w in &read.warnings {
                let _ = w.to_string();
            }
        }
    }
});
