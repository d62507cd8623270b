//! The end-to-end tier: lashsim at the process boundary. Every test here runs the built
//! binaries (`lashsim` and the three nodes beside it), third-party readers (Python, Node.js,
//! a C compiler), strace or zenoh, or a whole study of the paper; one binary, one module per
//! area, so that they link once (as ripgrep's `tests/tests.rs` does).
//!
//! `cargo test --release` leaves this tier out (its `[[test]]` entry has `test = false`);
//! `cargo test --release --test e2e` runs it, and `./scripts/test.sh` runs both tiers.

mod common;

mod cli;
mod cosim;
mod damage;
mod failure;
mod foxglove;
mod hostile;
mod layout;
mod link;
mod list;
mod message_definition;
mod readme;
mod recording;
mod replay;
mod statistics;
mod sweep;
