//! Fuzz target `mcap`: see `lashsim::fuzzing::mcap`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| lashsim::fuzzing::mcap(data));
