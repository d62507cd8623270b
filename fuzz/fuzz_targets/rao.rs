//! Fuzz target `rao`: see `lashsim::fuzzing::rao`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| lashsim::fuzzing::rao(data));
