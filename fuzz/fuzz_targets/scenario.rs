//! Fuzz target `scenario`: see `lashsim::fuzzing::scenario`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| lashsim::fuzzing::scenario(data));
