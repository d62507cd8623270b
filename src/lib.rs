//! lashsim: a semi-trailer lashed to the deck of a Ro/Ro ship, simulated as the ship rolls
//! and pitches, with every lashing force recorded.
//!
//! This crate is the `lashsim` command line: the in-process run loop of `simulate` and the
//! sweeps, and the commands that read recordings and watch runs. The physics is in
//! `lashsim-model`, ship motion in `lashsim-seakeeping`, the scenario file in
//! `lashsim-scenario`, the messages in `lashsim-messages`, the bus runtime in `lashsim-bus`,
//! MCAP writing and reading in `lashsim-recording`, and each node's loop in its crate under
//! `nodes/`.

pub mod capytaine;
pub mod fields;
pub mod fuzzing;
pub mod link_auth;
pub mod plot;
pub mod sweep;
pub mod verdict;

#[cfg(test)]
mod tests;
