//! The root library's in-process tests: the paper's studies on reduced grids (the fast tier;
//! `tests/e2e/sweep.rs` runs the whole studies through `lashsim sweep`).

mod studies;
