//! The payloads lashsim's nodes exchange over iceoryx2 shared memory, and their MCAP encoding.
//!
//! Each payload is `#[repr(C)]`, fixed-size and `ZeroCopySend`, with an explicit versioned
//! type name so that Python, C and C++ processes can open the same services. Every payload
//! carries its step index and simulated time. In MCAP each is written as ROS 2 CDR
//! (`cdr` message encoding) against the `ros2msg` schema in `schemas/`, which this crate
//! embeds; variable-length parts are sequences of the used entries only.
#![warn(missing_docs)]
// The ZeroCopySend derive implements an unsafe marker trait; the types are plain data.
#![allow(unsafe_code)]

mod cdr;

use iceoryx2::prelude::*;
use lashsim_model::{Outputs, State};
use lashsim_seakeeping::ShipMotion;

pub use cdr::{CdrError, CdrReader, CdrWriter};

/// Largest number of lashings a payload carries.
pub const MAX_LASHINGS: usize = 32;
/// Largest number of supports (each with a port and a starboard contact).
pub const MAX_SUPPORTS: usize = 8;
/// Largest number of generalised coordinates.
pub const MAX_DOF: usize = 96;

/// Service names under a run id.
pub mod service {
    /// `lashsim/<run>/ship/motion`.
    pub fn ship_motion(run: &str) -> String {
        format!("lashsim/{run}/ship/motion")
    }
    /// `lashsim/<run>/trailer/state`.
    pub fn trailer_state(run: &str) -> String {
        format!("lashsim/{run}/trailer/state")
    }
    /// `lashsim/<run>/trailer/lashings`.
    pub fn trailer_lashings(run: &str) -> String {
        format!("lashsim/{run}/trailer/lashings")
    }
    /// `lashsim/<run>/trailer/supports`.
    pub fn trailer_supports(run: &str) -> String {
        format!("lashsim/{run}/trailer/supports")
    }
}

/// A message with its schema.
pub trait Schema {
    /// ROS 2 type name, e.g. `lashsim/msg/ShipMotion`.
    const SCHEMA_NAME: &'static str;
    /// The `ros2msg` definition (the file in `schemas/`).
    const SCHEMA: &'static str;
    /// Channel topic suffix, e.g. `ship/motion`.
    const TOPIC: &'static str;
    /// Step index.
    fn step(&self) -> u64;
    /// Simulated time, s.
    fn time(&self) -> f64;
    /// Append the CDR encoding's fields to `w` (which holds the encapsulation header).
    fn write_cdr(&self, w: &mut CdrWriter);
    /// Decode a payload written by [`Schema::write_cdr`]: the message is bit for bit the one
    /// that was encoded (unused capacity is zero, as [`Schema`] types are built).
    fn read_cdr(bytes: &[u8]) -> Result<Self, CdrError>
    where
        Self: Sized;
    /// The CDR encoding, with its 4-byte encapsulation header.
    fn to_cdr(&self) -> Vec<u8> {
        let mut w = CdrWriter::new();
        self.write_cdr(&mut w);
        w.finish()
    }
}

/// Ship motion at the reference point (`schemas/ShipMotion.msg`).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[type_name("lashsim::ShipMotion::v1")]
#[repr(C)]
pub struct ShipMotionMsg {
    /// Step index.
    pub step: u64,
    /// Simulated time, s.
    pub t: f64,
    /// Surge, sway, heave (m), roll, pitch, yaw (rad).
    pub disp: [f64; 6],
    /// Rates.
    pub vel: [f64; 6],
    /// Accelerations.
    pub acc: [f64; 6],
    /// Wave elevation at the reference point, m.
    pub wave_elevation: f64,
}

impl ShipMotionMsg {
    /// From a sample.
    pub fn new(step: u64, m: &ShipMotion) -> Self {
        Self { step, t: m.t, disp: m.disp, vel: m.vel, acc: m.acc, wave_elevation: m.wave_elevation }
    }
    /// Back to a sample.
    pub fn motion(&self) -> ShipMotion {
        ShipMotion { t: self.t, disp: self.disp, vel: self.vel, acc: self.acc, wave_elevation: self.wave_elevation }
    }
}

impl Schema for ShipMotionMsg {
    const SCHEMA_NAME: &'static str = "lashsim/msg/ShipMotion";
    const SCHEMA: &'static str = include_str!("../../../schemas/ShipMotion.msg");
    const TOPIC: &'static str = "ship/motion";
    fn step(&self) -> u64 {
        self.step
    }
    fn time(&self) -> f64 {
        self.t
    }
    fn write_cdr(&self, w: &mut CdrWriter) {
        w.u64(self.step);
        w.f64(self.t);
        w.f64s(&self.disp);
        w.f64s(&self.vel);
        w.f64s(&self.acc);
        w.f64(self.wave_elevation);
    }
    fn read_cdr(bytes: &[u8]) -> Result<Self, CdrError> {
        let mut r = CdrReader::new(bytes)?;
        let mut m = Self::new(r.u64("step")?, &ShipMotion::still(0.0));
        m.t = r.f64("t")?;
        r.f64s(&mut m.disp, "disp")?;
        r.f64s(&mut m.vel, "vel")?;
        r.f64s(&mut m.acc, "acc")?;
        m.wave_elevation = r.f64("wave_elevation")?;
        Ok(m)
    }
}

/// The trailer's state (`schemas/TrailerState.msg`).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[type_name("lashsim::TrailerState::v1")]
#[repr(C)]
pub struct TrailerStateMsg {
    /// Step index.
    pub step: u64,
    /// Simulated time, s.
    pub t: f64,
    /// Number of coordinates used.
    pub n_dof: u32,
    /// Number of friction anchors used (support sides).
    pub n_anchors: u32,
    /// Coordinates (m, rad).
    pub q: [f64; MAX_DOF],
    /// Rates.
    pub v: [f64; MAX_DOF],
    /// Friction anchors (x, y) per support side, m.
    pub anchors: [[f64; 2]; 2 * MAX_SUPPORTS],
}

impl TrailerStateMsg {
    /// From a state.
    pub fn new(step: u64, s: &State) -> Self {
        let mut m = Self {
            step,
            t: s.t,
            n_dof: 0,
            n_anchors: 0,
            q: [0.0; MAX_DOF],
            v: [0.0; MAX_DOF],
            anchors: [[0.0; 2]; 2 * MAX_SUPPORTS],
        };
        m.set(step, s);
        m
    }
    /// Overwrite with a later state of the same model (the unused tail stays as it was:
    /// zero, if this came from [`TrailerStateMsg::new`]). A node that publishes every step
    /// keeps one message and sets it, rather than building a new one.
    pub fn set(&mut self, step: u64, s: &State) {
        self.step = step;
        self.t = s.t;
        self.n_dof = s.q.len().min(MAX_DOF) as u32;
        self.n_anchors = s.anchors.len().min(2 * MAX_SUPPORTS) as u32;
        let n = self.n_dof as usize;
        self.q[..n].copy_from_slice(&s.q[..n]);
        self.v[..n].copy_from_slice(&s.v[..n]);
        let a = self.n_anchors as usize;
        self.anchors[..a].copy_from_slice(&s.anchors[..a]);
    }
}

impl Schema for TrailerStateMsg {
    const SCHEMA_NAME: &'static str = "lashsim/msg/TrailerState";
    const SCHEMA: &'static str = include_str!("../../../schemas/TrailerState.msg");
    const TOPIC: &'static str = "trailer/state";
    fn step(&self) -> u64 {
        self.step
    }
    fn time(&self) -> f64 {
        self.t
    }
    fn write_cdr(&self, w: &mut CdrWriter) {
        w.u64(self.step);
        w.f64(self.t);
        let n = self.n_dof as usize;
        w.seq_f64(&self.q[..n]);
        w.seq_f64(&self.v[..n]);
        w.seq_f64(self.anchors[..self.n_anchors as usize].as_flattened());
    }
    fn read_cdr(bytes: &[u8]) -> Result<Self, CdrError> {
        let mut r = CdrReader::new(bytes)?;
        let step = r.u64("step")?;
        let t = r.f64("t")?;
        let n = r.len(MAX_DOF, "q")?;
        let mut m = Self {
            step,
            t,
            n_dof: n as u32,
            n_anchors: 0,
            q: [0.0; MAX_DOF],
            v: [0.0; MAX_DOF],
            anchors: [[0.0; 2]; 2 * MAX_SUPPORTS],
        };
        r.f64s(&mut m.q[..n], "q")?;
        let nv = r.len(MAX_DOF, "v")?;
        if nv != n {
            return Err(CdrError::TooLong { field: "v", n: nv, max: n });
        }
        r.f64s(&mut m.v[..n], "v")?;
        let na = r.len(4 * MAX_SUPPORTS, "anchors")?;
        m.n_anchors = (na / 2) as u32;
        for a in &mut m.anchors[..na / 2] {
            r.f64s(a, "anchors")?;
        }
        Ok(m)
    }
}

/// One lashing in a [`LashingsMsg`].
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct LashingMsg {
    /// Tension, N.
    pub tension: f64,
    /// Force on the trailer in deck axes, N.
    pub force: [f64; 3],
    /// Length, m.
    pub length: f64,
    /// Elongation L − L₀, m.
    pub elongation: f64,
    /// Tension / MSL.
    pub utilisation: f64,
    /// 1 while slack, else 0. Before `moment`, as on the wire and in `Lashings.msg`: the
    /// memory order is the wire order (issue 15; v1 had them the other way round).
    pub slack: u8,
    /// Padding, zero.
    pub reserved: [u8; 7],
    /// Moment on the trailer about its nominal centre of gravity, N·m.
    pub moment: [f64; 3],
}

const EMPTY_LASHING: LashingMsg = LashingMsg {
    tension: 0.0,
    force: [0.0; 3],
    length: 0.0,
    elongation: 0.0,
    utilisation: 0.0,
    moment: [0.0; 3],
    slack: 0,
    reserved: [0; 7],
};

/// Every lashing (`schemas/Lashings.msg`).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[type_name("lashsim::Lashings::v2")]
#[repr(C)]
pub struct LashingsMsg {
    /// Step index.
    pub step: u64,
    /// Simulated time, s.
    pub t: f64,
    /// Number of lashings used.
    pub count: u32,
    /// Padding, zero.
    pub reserved: u32,
    /// The lashings, in scenario order.
    pub lashings: [LashingMsg; MAX_LASHINGS],
}

impl LashingsMsg {
    /// From a step's outputs.
    pub fn new(step: u64, o: &Outputs) -> Self {
        let mut m = Self { step, t: o.t, count: 0, reserved: 0, lashings: [EMPTY_LASHING; MAX_LASHINGS] };
        m.set(step, o);
        m
    }
    /// Overwrite with a later step of the same model, as [`TrailerStateMsg::set`].
    pub fn set(&mut self, step: u64, o: &Outputs) {
        self.step = step;
        self.t = o.t;
        self.count = o.lashings.len().min(MAX_LASHINGS) as u32;
        for (i, (l, w)) in o.lashings.iter().zip(&o.lashing_wrenches).take(MAX_LASHINGS).enumerate() {
            self.lashings[i] = LashingMsg {
                tension: l.tension,
                force: l.force,
                length: l.length,
                elongation: l.elongation,
                utilisation: l.utilisation,
                moment: w.moment,
                slack: l.slack as u8,
                reserved: [0; 7],
            };
        }
    }
    /// The used lashings.
    pub fn used(&self) -> &[LashingMsg] {
        &self.lashings[..self.count as usize]
    }
}

impl Schema for LashingsMsg {
    const SCHEMA_NAME: &'static str = "lashsim/msg/Lashings";
    const SCHEMA: &'static str = include_str!("../../../schemas/Lashings.msg");
    const TOPIC: &'static str = "trailer/lashings";
    fn step(&self) -> u64 {
        self.step
    }
    fn time(&self) -> f64 {
        self.t
    }
    fn write_cdr(&self, w: &mut CdrWriter) {
        w.u64(self.step);
        w.f64(self.t);
        w.u32(self.count);
        for l in self.used() {
            w.f64(l.tension);
            w.f64s(&l.force);
            w.f64(l.length);
            w.f64(l.elongation);
            w.f64(l.utilisation);
            w.bool(l.slack != 0);
            w.f64s(&l.moment);
        }
    }
    fn read_cdr(bytes: &[u8]) -> Result<Self, CdrError> {
        let mut r = CdrReader::new(bytes)?;
        let step = r.u64("step")?;
        let t = r.f64("t")?;
        let n = r.len(MAX_LASHINGS, "lashings")?;
        let mut m = Self { step, t, count: n as u32, reserved: 0, lashings: [EMPTY_LASHING; MAX_LASHINGS] };
        for l in &mut m.lashings[..n] {
            l.tension = r.f64("tension")?;
            r.f64s(&mut l.force, "force")?;
            l.length = r.f64("length")?;
            l.elongation = r.f64("elongation")?;
            l.utilisation = r.f64("utilisation")?;
            l.slack = r.bool("slack")? as u8;
            r.f64s(&mut l.moment, "moment")?;
        }
        Ok(m)
    }
}

/// One support in a [`SupportsMsg`].
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[repr(C)]
pub struct SupportMsg {
    /// Vertical reaction of the port contact, N.
    pub port_normal: f64,
    /// Its friction (x, y), N.
    pub port_friction: [f64; 2],
    /// Vertical reaction of the starboard contact, N.
    pub starboard_normal: f64,
    /// Its friction (x, y), N.
    pub starboard_friction: [f64; 2],
    /// Total force on the trailer, deck axes, N.
    pub force: [f64; 3],
    /// Total moment about the trailer's nominal centre of gravity, N·m.
    pub moment: [f64; 3],
}

const EMPTY_SUPPORT: SupportMsg = SupportMsg {
    port_normal: 0.0,
    port_friction: [0.0; 2],
    starboard_normal: 0.0,
    starboard_friction: [0.0; 2],
    force: [0.0; 3],
    moment: [0.0; 3],
};

/// Trestle and suspension (`schemas/Supports.msg`).
#[derive(Debug, Clone, Copy, PartialEq, ZeroCopySend)]
#[type_name("lashsim::Supports::v1")]
#[repr(C)]
pub struct SupportsMsg {
    /// Step index.
    pub step: u64,
    /// Simulated time, s.
    pub t: f64,
    /// Number of supports used.
    pub count: u32,
    /// Padding, zero.
    pub reserved: u32,
    /// The supports, in scenario order.
    pub supports: [SupportMsg; MAX_SUPPORTS],
}

impl SupportsMsg {
    /// From a step's outputs.
    pub fn new(step: u64, o: &Outputs) -> Self {
        let mut m = Self { step, t: o.t, count: 0, reserved: 0, supports: [EMPTY_SUPPORT; MAX_SUPPORTS] };
        m.set(step, o);
        m
    }
    /// Overwrite with a later step of the same model, as [`TrailerStateMsg::set`].
    pub fn set(&mut self, step: u64, o: &Outputs) {
        self.step = step;
        self.t = o.t;
        self.count = o.support_wrenches.len().min(MAX_SUPPORTS) as u32;
        for (i, w) in o.support_wrenches.iter().take(MAX_SUPPORTS).enumerate() {
            let (p, s) = (o.contacts[2 * i], o.contacts[2 * i + 1]);
            self.supports[i] = SupportMsg {
                port_normal: p.normal,
                port_friction: p.friction,
                starboard_normal: s.normal,
                starboard_friction: s.friction,
                force: w.force,
                moment: w.moment,
            };
        }
    }
    /// The used supports.
    pub fn used(&self) -> &[SupportMsg] {
        &self.supports[..self.count as usize]
    }
}

impl Schema for SupportsMsg {
    const SCHEMA_NAME: &'static str = "lashsim/msg/Supports";
    const SCHEMA: &'static str = include_str!("../../../schemas/Supports.msg");
    const TOPIC: &'static str = "trailer/supports";
    fn step(&self) -> u64 {
        self.step
    }
    fn time(&self) -> f64 {
        self.t
    }
    fn write_cdr(&self, w: &mut CdrWriter) {
        w.u64(self.step);
        w.f64(self.t);
        w.u32(self.count);
        for s in self.used() {
            w.f64(s.port_normal);
            w.f64s(&s.port_friction);
            w.f64(s.starboard_normal);
            w.f64s(&s.starboard_friction);
            w.f64s(&s.force);
            w.f64s(&s.moment);
        }
    }
    fn read_cdr(bytes: &[u8]) -> Result<Self, CdrError> {
        let mut r = CdrReader::new(bytes)?;
        let step = r.u64("step")?;
        let t = r.f64("t")?;
        let n = r.len(MAX_SUPPORTS, "supports")?;
        let mut m = Self { step, t, count: n as u32, reserved: 0, supports: [EMPTY_SUPPORT; MAX_SUPPORTS] };
        for s in &mut m.supports[..n] {
            s.port_normal = r.f64("port_normal")?;
            r.f64s(&mut s.port_friction, "port_friction")?;
            s.starboard_normal = r.f64("starboard_normal")?;
            r.f64s(&mut s.starboard_friction, "starboard_friction")?;
            r.f64s(&mut s.force, "force")?;
            r.f64s(&mut s.moment, "moment")?;
        }
        Ok(m)
    }
}

/// Any of the four messages, as read from a recording.
// The variants are the fixed-size payloads themselves, read and used one at a time; boxing
// them would add an allocation per message read for no saving.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyMsg {
    /// `ship/motion`.
    Ship(ShipMotionMsg),
    /// `trailer/state`.
    State(TrailerStateMsg),
    /// `trailer/lashings`.
    Lashings(LashingsMsg),
    /// `trailer/supports`.
    Supports(SupportsMsg),
}

/// The four topics, in channel order.
pub const TOPICS: [&str; 4] = [ShipMotionMsg::TOPIC, TrailerStateMsg::TOPIC, LashingsMsg::TOPIC, SupportsMsg::TOPIC];

impl AnyMsg {
    /// Decode a payload of `topic` (one of [`TOPICS`]); `None` for another topic.
    pub fn decode(topic: &str, bytes: &[u8]) -> Option<Result<Self, CdrError>> {
        Some(match topic {
            ShipMotionMsg::TOPIC => ShipMotionMsg::read_cdr(bytes).map(Self::Ship),
            TrailerStateMsg::TOPIC => TrailerStateMsg::read_cdr(bytes).map(Self::State),
            LashingsMsg::TOPIC => LashingsMsg::read_cdr(bytes).map(Self::Lashings),
            SupportsMsg::TOPIC => SupportsMsg::read_cdr(bytes).map(Self::Supports),
            _ => return None,
        })
    }
    /// Its index in [`TOPICS`].
    pub fn index(&self) -> usize {
        match self {
            Self::Ship(_) => 0,
            Self::State(_) => 1,
            Self::Lashings(_) => 2,
            Self::Supports(_) => 3,
        }
    }
    /// Its step.
    pub fn step(&self) -> u64 {
        match self {
            Self::Ship(m) => m.step,
            Self::State(m) => m.step,
            Self::Lashings(m) => m.step,
            Self::Supports(m) => m.step,
        }
    }
    /// Its simulated time, s.
    pub fn time(&self) -> f64 {
        match self {
            Self::Ship(m) => m.t,
            Self::State(m) => m.t,
            Self::Lashings(m) => m.t,
            Self::Supports(m) => m.t,
        }
    }
}

/// Checks that a model fits the payloads' capacities.
pub fn check_capacity(lashings: usize, supports: usize, ndof: usize) -> Result<(), String> {
    if lashings > MAX_LASHINGS {
        return Err(format!("{lashings} lashings: the messages carry at most {MAX_LASHINGS}"));
    }
    if supports > MAX_SUPPORTS {
        return Err(format!("{supports} supports: the messages carry at most {MAX_SUPPORTS}"));
    }
    if ndof > MAX_DOF {
        return Err(format!("{ndof} coordinates: the messages carry at most {MAX_DOF}"));
    }
    Ok(())
}
