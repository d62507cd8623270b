//! The lashed-trailer model of *Dynamics of lashed trailers on board ships under the combined
//! effect of roll and pitch motions*, as a pure and deterministic library: no IO, no clock.
//!
//! - [`TrailerParams`] describes the trailer, its supports and lashings in SI units.
//! - [`TrailerModel`] resolves the geometry, settles the trailer on a level deck, sets the
//!   lashings up on the loaded geometry, and evaluates the equations of motion.
//! - [`Simulator`] integrates them with fixed-step RK4 between ship-motion samples.
//! - [`Outputs`] carries every lashing's and support's forces for a step.
//!
//! `docs/model.md` derives every equation and lists each departure from the printed paper.
#![warn(missing_docs)]

mod build;
pub mod elements;
pub mod equations;
mod equilibrium;
mod error;
pub mod geometry;
mod integrate;
pub mod laws;
mod model;
mod outputs;
pub mod params;
pub mod validate;
mod watch;

pub use equilibrium::{Linearised, RK4_IMAGINARY_LIMIT, Stability};
pub use error::{DynamicsError, ModelError};
pub use integrate::Simulator;
pub use model::{CHASSIS_DOF_NAMES, FrameLoad, SECTION_DOF, SECTION_DOF_NAMES, State, TrailerModel, Workspace, modes};
pub use outputs::{ContactOutput, LashingOutput, Outputs, Wrench};
pub use params::{
    Chassis, Lashing, Placement, Section, Side, Spine, SpineCoordinates, Support, SupportKind, TrailerParams,
};
pub use watch::{Event, EventKind, Limits, Outcome, Watch};
