//! Fuzz target `cargo_unit`: see `lashsim::fuzzing::cargo_unit`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| lashsim::fuzzing::cargo_unit(data));
