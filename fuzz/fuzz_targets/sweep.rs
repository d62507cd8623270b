//! Fuzz target `sweep`: see `lashsim::fuzzing::sweep`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| lashsim::fuzzing::sweep(data));
