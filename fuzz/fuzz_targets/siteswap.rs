#![no_main]
//! Placeholder: filled in by the owner of this target.
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = data;
});
