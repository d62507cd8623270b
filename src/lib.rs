//! lashsim: a semi-trailer lashed to the deck of a Ro/Ro ship, simulated as the ship rolls
//! and pitches, with every lashing force recorded.
//!
//! This crate is the `lashsim` command line and the in-process run loop that it and the
//! nodes share. The physics is in `lashsim-model`, ship motion in `lashsim-seakeeping`, the
//! scenario file in `lashsim-scenario`.

pub mod bus_error;
pub mod capytaine;
pub mod cosim;
pub mod fields;
pub mod fuzzing;
mod handoff;
pub mod node_cli;
pub mod output;
pub mod plot;
pub mod read;
pub mod record;
pub mod run;
pub mod sweep;
