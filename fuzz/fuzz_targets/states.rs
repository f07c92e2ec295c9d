//! The `inspect` states-file parser on arbitrary text, then the check of
//! each state against a 3-joint model: errors, never panics.
#![no_main]

#[path = "../../src/bin/selfmotion/states.rs"]
#[allow(dead_code)]
mod states;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    if let Ok(list) = states::parse(text) {
        for state in &list {
            if let Ok(checked) = state.check(3, |f| f.to_owned()) {
                assert!(checked.theta.iter().all(|v| v.is_finite()));
            }
        }
    }
});
