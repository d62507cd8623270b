//! Fuzz target `cdr`: see `lashsim::fuzzing::cdr`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| lashsim::fuzzing::cdr(data));
