//! Fuzz target `motion_csv`: see `lashsim::fuzzing::motion_csv`.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| lashsim::fuzzing::motion_csv(data));
