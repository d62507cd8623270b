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
pub mod def;
pub mod generate;

use lashsim_model::{Outputs, State};
use lashsim_seakeeping::ShipMotion;

pub use cdr::{CdrError, CdrReader, CdrWriter};
pub use def::{Labels, Message, Wire};
#[doc(hidden)]
pub use iceoryx2::prelude::ZeroCopySend;

/// Largest number of lashings a payload carries.
pub const MAX_LASHINGS: usize = 32;
/// Largest number of supports (each with a port and a starboard contact).
pub const MAX_SUPPORTS: usize = 8;
/// Largest number of generalised coordinates.
pub const MAX_DOF: usize = 96;

message! {
    /// The ship's motion at its motion reference point, one per step.
    /// Ship axes x forward, y to port, z up; surge, sway, heave in m (earth axes moving with
    /// the mean speed); roll, pitch, yaw in rad (Z-Y-X Euler angles; positive roll lowers
    /// starboard, positive pitch lowers the bow).
    #[message(name = "ShipMotion", type_name = "lashsim::ShipMotion::v1")]
    pub struct ShipMotionMsg {
        /// Exchange step index.
        pub step: u64 => data,
        /// Simulated time.
        pub t: f64 => data["s", names = &["time"]],
        /// Surge, sway, heave, roll, pitch, yaw.
        pub disp: [f64; 6] => data["m, rad", names = &SHIP_DOF, units = &["m", "m", "m", "rad", "rad", "rad"]],
        /// Their rates.
        pub vel: [f64; 6] => data["m/s, rad/s", names = &SHIP_RATE, units = &["m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s"]],
        /// Their accelerations.
        pub acc: [f64; 6] => data["m/s^2, rad/s^2", names = &SHIP_ACCEL,
            units = &["m/s^2", "m/s^2", "m/s^2", "rad/s^2", "rad/s^2", "rad/s^2"]],
        /// Wave elevation at the reference point.
        pub wave_elevation: f64 => data["m"],
    }
}

/// Column names of the ship's six motions.
const SHIP_DOF: [&str; 6] = ["surge", "sway", "heave", "roll", "pitch", "yaw"];
const SHIP_RATE: [&str; 6] = ["surge_rate", "sway_rate", "heave_rate", "roll_rate", "pitch_rate", "yaw_rate"];
const SHIP_ACCEL: [&str; 6] = ["surge_accel", "sway_accel", "heave_accel", "roll_accel", "pitch_accel", "yaw_accel"];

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

message! {
    /// One friction anchor: where a support side's stick-slip friction spring is anchored.
    #[message(name = "Anchor")]
    pub struct AnchorMsg {
        /// Deck x of the anchor.
        pub x: f64 => data["m"],
        /// Deck y of the anchor.
        pub y: f64 => data["m"],
    }
}

message! {
    /// The trailer's generalised coordinates relative to the deck.
    /// Rigid chassis: x, y, z (m), pitch, yaw (rad), then one roll (rad) per section.
    /// Flexible chassis (modal, the default): the rigid chassis's, then the amplitude of each
    /// kept spine mode (its largest component's, m or rad), vertical modes before lateral.
    /// Flexible chassis (nodal): x, y, z (m), roll, pitch (rad) of each section in turn.
    /// The run description names every coordinate.
    #[message(name = "TrailerState", type_name = "lashsim::TrailerState::v2")]
    pub struct TrailerStateMsg {
        /// Exchange step index.
        pub step: u64 => data,
        /// Simulated time.
        pub t: f64 => data["s", names = &["time"]],
        /// Number of coordinates used, of `q` and of `v`.
        pub n_dof: u32 => len,
        /// Number of friction anchors used (two per support: port, starboard).
        pub n_anchors: u32 => len,
        /// Coordinates (m or rad).
        pub q: [f64; MAX_DOF] => seq(n_dof),
        /// Their rates (m/s or rad/s).
        pub v: [f64; MAX_DOF] => seq(n_dof),
        /// Friction anchors, port then starboard of each support in turn.
        pub anchors: [AnchorMsg; 2 * MAX_SUPPORTS] => seq(n_anchors),
    }
}

impl TrailerStateMsg {
    /// From a state.
    pub fn new(step: u64, s: &State) -> Self {
        let mut m = <Self as Wire>::ZERO;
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
        for (m, a) in self.anchors.iter_mut().zip(&s.anchors) {
            *m = AnchorMsg { x: a[0], y: a[1] };
        }
    }
}

message! {
    /// One lashing. Forces and moments in deck (ship) axes; moments about the trailer's
    /// nominal centre of gravity.
    #[message(name = "Lashing")]
    pub struct LashingMsg {
        /// Tension, never negative.
        pub tension: f64 => data["N"],
        /// Force of the lashing on the trailer.
        pub force: [f64; 3] => data["N", names = &["force_x", "force_y", "force_z"]],
        /// Length.
        pub length: f64 => data["m"],
        /// Elongation L - L0 (negative while slack).
        pub elongation: f64 => data["m"],
        /// Tension / MSL.
        pub utilisation: f64 => data["1"],
        /// 1 while slack (carries no load), else 0.
        pub slack: u8 => flag,
        /// Padding, zero.
        pub reserved: [u8; 7] => pad,
        /// Moment of the lashing on the trailer.
        pub moment: [f64; 3] => data["N m", names = &["moment_x", "moment_y", "moment_z"]],
    }
}

message! {
    /// Every lashing's state at the end of a step, in scenario order.
    #[message(name = "Lashings", type_name = "lashsim::Lashings::v2")]
    pub struct LashingsMsg {
        /// Exchange step index.
        pub step: u64 => data,
        /// Simulated time.
        pub t: f64 => data["s", names = &["time"]],
        /// Number of lashings used.
        pub count: u32 => len,
        /// Padding, zero.
        pub reserved: u32 => pad,
        /// One per lashing.
        pub lashings: [LashingMsg; MAX_LASHINGS] => seq(count),
    }
}

impl LashingsMsg {
    /// From a step's outputs.
    pub fn new(step: u64, o: &Outputs) -> Self {
        let mut m = <Self as Wire>::ZERO;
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

message! {
    /// One support (trestle or suspension), both sides. Deck axes; moments about the
    /// trailer's nominal centre of gravity.
    #[message(name = "Support")]
    pub struct SupportMsg {
        /// Vertical reaction of the port contact on the trailer.
        pub port_normal: f64 => data["N"],
        /// Its friction force (x, y).
        pub port_friction: [f64; 2] => data["N", names = &["port_friction_x", "port_friction_y"]],
        /// Vertical reaction of the starboard contact.
        pub starboard_normal: f64 => data["N"],
        /// Its friction force (x, y).
        pub starboard_friction: [f64; 2] => data["N", names = &["starboard_friction_x", "starboard_friction_y"]],
        /// Total force of the support on the trailer.
        pub force: [f64; 3] => data["N", names = &["force_x", "force_y", "force_z"]],
        /// Total moment of the support on the trailer.
        pub moment: [f64; 3] => data["N m", names = &["moment_x", "moment_y", "moment_z"]],
    }
}

message! {
    /// Trestle and suspension forces at the end of a step.
    #[message(name = "Supports", type_name = "lashsim::Supports::v1")]
    pub struct SupportsMsg {
        /// Exchange step index.
        pub step: u64 => data,
        /// Simulated time.
        pub t: f64 => data["s", names = &["time"]],
        /// Number of supports used.
        pub count: u32 => len,
        /// Padding, zero.
        pub reserved: u32 => pad,
        /// One per support, in scenario order.
        pub supports: [SupportMsg; MAX_SUPPORTS] => seq(count),
    }
}

impl SupportsMsg {
    /// From a step's outputs.
    pub fn new(step: u64, o: &Outputs) -> Self {
        let mut m = <Self as Wire>::ZERO;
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

/// Longest lashing id and support name, bytes: the scenario refuses longer ones, so that
/// the run description carries them whole.
pub const MAX_NAME_BYTES: usize = 31;
// An id or name of MAX_NAME_BYTES fits `LashingInfoMsg::id` and `SupportInfoMsg::name` with its NUL.
const _: () = assert!(MAX_NAME_BYTES < 32);

message! {
    /// One lashing of a run, as the scenario names it.
    #[message(name = "LashingInfo")]
    pub struct LashingInfoMsg {
        /// Its id (`L1`): the name every command, file and monitor gives it.
        pub id: [u8; 32] => text,
        /// 0 on the trailer's port side, 1 on its starboard side.
        pub side: u8 => data,
        /// Padding, zero.
        pub reserved: [u8; 7] => pad,
        /// Maximum securing load.
        pub msl: f64 => data["N"],
        /// Breaking load: at this tension it parts (infinite for one that never does).
        pub breaking_load: f64 => data["N"],
    }
}

message! {
    /// One support of a run.
    #[message(name = "SupportInfo")]
    pub struct SupportInfoMsg {
        /// Its name, as the scenario gives it.
        pub name: [u8; 32] => text,
    }
}

message! {
    /// One generalised coordinate of a run's trailer model.
    #[message(name = "DofInfo")]
    pub struct DofInfoMsg {
        /// Its name, e.g. `chassis x` or `section trestle roll`.
        pub name: [u8; 48] => text,
        /// 1 if it is an angle (rad), 0 if a length (m).
        pub angle: u8 => data,
        /// Padding, zero.
        pub reserved: [u8; 7] => pad,
    }
}

message! {
    /// What a run is: its id and scenario, and the names of its lashings, supports and
    /// coordinates in the order the other messages carry them. Published once, latched, on
    /// `lashsim/<run>/run/description` (a late subscriber gets it), so that any monitor can
    /// name a lashing `L1` without the scenario file.
    #[message(name = "RunDescription", type_name = "lashsim::RunDescription::v2")]
    pub struct RunDescriptionMsg {
        /// Run id.
        pub run_id: [u8; 72] => text,
        /// Scenario name.
        pub scenario_name: [u8; 128] => text,
        /// lashsim version that runs it.
        pub version: [u8; 32] => text,
        /// Exchange step.
        pub step_s: f64 => data["s"],
        /// Number of lashings used.
        pub n_lashings: u32 => len,
        /// Number of supports used.
        pub n_supports: u32 => len,
        /// Number of coordinates used.
        pub n_dof: u32 => len,
        /// Padding, zero.
        pub reserved: u32 => pad,
        /// The lashings, in message order.
        pub lashings: [LashingInfoMsg; MAX_LASHINGS] => seq(n_lashings),
        /// The supports, in message order.
        pub supports: [SupportInfoMsg; MAX_SUPPORTS] => seq(n_supports),
        /// The coordinates, in the order of `TrailerState.q`.
        pub dofs: [DofInfoMsg; MAX_DOF] => seq(n_dof),
    }
}

/// The topic of the run description, under the run.
pub const DESCRIPTION_TOPIC: &str = "run/description";

/// The topic of the run's events, under the run.
pub const EVENTS_TOPIC: &str = "trailer/events";

message! {
    /// One event of a run, published when it happens on the reliable `trailer/events`: a
    /// lashing parted, a support side lifted off or landed, a support started or stopped
    /// sliding, the cargo was lost (`docs/verdict.md`).
    #[message(name = "TrailerEvent", type_name = "lashsim::TrailerEvent::v1")]
    pub struct TrailerEventMsg {
        /// Exchange step in which it was seen.
        pub step: u64 => data,
        /// When it happened (a parting is located within its step).
        pub t: f64 => data["s", names = &["time"]],
        /// What: 0 lashing-parted, 1 lifted-off, 2 landed, 3 sliding-started,
        /// 4 sliding-stopped, 5 cargo-lost.
        pub kind: u32 => data,
        /// Of which lashing, support side (support i: 2i port, 2i + 1 starboard) or support;
        /// for cargo-lost, 0 by displacement and 1 by tilt.
        pub index: u32 => data,
        /// The figure with it: a tension (N), a reaction (N), a slide (m), a displacement (m)
        /// or a tilt (rad).
        pub value: f64 => data["N, m or rad"],
        /// Its subject by name: a lashing id, a support side (`trestle port`), a support, or
        /// `displacement` / `tilt`.
        pub subject: [u8; 48] => text,
    }
}

impl TrailerEventMsg {
    /// The message of `e`, seen in step `step` of a run of a trailer with `params`.
    pub fn new(step: u64, e: &lashsim_model::Event, params: &lashsim_model::TrailerParams) -> Self {
        let mut m = <Self as Wire>::ZERO;
        m.step = step;
        m.t = e.t;
        m.kind = lashsim_model::EventKind::ALL.iter().position(|k| *k == e.kind).unwrap_or(0) as u32;
        m.index = e.index as u32;
        m.value = e.value;
        def::set_text(&mut m.subject, &e.subject(params));
        m
    }
    /// Its kind, if this version knows its code.
    pub fn kind(&self) -> Option<lashsim_model::EventKind> {
        lashsim_model::EventKind::ALL.get(self.kind as usize).copied()
    }
    /// The event it carries (`None` for a kind this version does not know).
    pub fn event(&self) -> Option<lashsim_model::Event> {
        Some(lashsim_model::Event { t: self.t, kind: self.kind()?, index: self.index as usize, value: self.value })
    }
    /// Its kind's name (`lashing-parted`, …), or `unknown` for a code this version does not know.
    pub fn kind_name(&self) -> &'static str {
        self.kind().map_or("unknown", lashsim_model::EventKind::name)
    }
    /// Its subject's name.
    pub fn subject(&self) -> &str {
        def::text(&self.subject)
    }
    /// Whether it is the loss of the cargo: the run ends at its step.
    pub fn is_cargo_lost(&self) -> bool {
        self.kind() == Some(lashsim_model::EventKind::CargoLost)
    }
}

impl RunDescriptionMsg {
    /// The description of a run of `model`.
    pub fn new(
        run_id: &str,
        scenario_name: &str,
        version: &str,
        step_s: f64,
        model: &lashsim_model::TrailerModel,
    ) -> Self {
        let mut d = <Self as Wire>::ZERO;
        def::set_text(&mut d.run_id, run_id);
        def::set_text(&mut d.scenario_name, scenario_name);
        def::set_text(&mut d.version, version);
        d.step_s = step_s;
        let p = model.params();
        d.n_lashings = p.lashings.len().min(MAX_LASHINGS) as u32;
        for (m, l) in d.lashings.iter_mut().zip(&p.lashings) {
            def::set_text(&mut m.id, &l.id);
            m.side = matches!(l.side, lashsim_model::Side::Starboard) as u8;
            m.msl = l.msl;
            m.breaking_load = l.breaking_load;
        }
        d.n_supports = p.supports.len().min(MAX_SUPPORTS) as u32;
        for (m, s) in d.supports.iter_mut().zip(&p.supports) {
            def::set_text(&mut m.name, &s.name);
        }
        d.n_dof = model.ndof().min(MAX_DOF) as u32;
        for (i, m) in d.dofs.iter_mut().take(d.n_dof as usize).enumerate() {
            def::set_text(&mut m.name, &model.dof_name(i));
            m.angle = model.dof_is_angle(i) as u8;
        }
        d
    }
    /// The lashing ids, in message order.
    pub fn lashing_ids(&self) -> Vec<String> {
        self.lashings[..self.n_lashings as usize].iter().map(|l| def::text(&l.id).to_string()).collect()
    }
    /// The support names, in message order.
    pub fn support_names(&self) -> Vec<String> {
        self.supports[..self.n_supports as usize].iter().map(|s| def::text(&s.name).to_string()).collect()
    }
}

/// A channel of a run: a topic and the message it carries. [`CHANNELS`] lists them, and
/// [`each_channel`] and [`with_channel`] walk them generically, so that the recorder, replay,
/// export, echo, monitor, info and the tests iterate one list instead of naming four.
pub trait Channel: Topic {
    /// Its index in [`CHANNELS`].
    const INDEX: usize;
    /// As an [`AnyMsg`].
    fn any(self) -> AnyMsg;
    /// This channel's message in `m`, if `m` is one.
    fn from_any(m: &AnyMsg) -> Option<&Self>;
}

/// A message with a service of its own under the run: every [`Channel`] (one message per
/// step), the run's events (one per event) and its description.
pub trait Topic: Message + ZeroCopySend {
    /// Topic under the run, e.g. `trailer/lashings`.
    const TOPIC: &'static str;
    /// Step index.
    fn step(&self) -> u64;
    /// Simulated time, s.
    fn time(&self) -> f64;
}

impl Topic for TrailerEventMsg {
    const TOPIC: &'static str = EVENTS_TOPIC;
    fn step(&self) -> u64 {
        self.step
    }
    fn time(&self) -> f64 {
        self.t
    }
}

/// Something done for one channel's message type: see [`each_channel`] and [`with_channel`].
pub trait ForChannel {
    /// What it gives back.
    type Output;
    /// Do it for channel `T`.
    fn run<T: Channel>(&mut self) -> Self::Output;
}

/// One channel's description.
#[derive(Debug, Clone, Copy)]
pub struct ChannelInfo {
    /// Topic under the run.
    pub topic: &'static str,
    /// ROS 2 type name.
    pub schema_name: &'static str,
    /// iceoryx2 type name.
    pub type_name: &'static str,
    /// The `ros2msg` schema text.
    pub schema: fn() -> &'static str,
}

macro_rules! channels {
    ($($variant:ident($msg:ident) = $index:literal, $topic:literal;)*) => {
        $(impl Topic for $msg {
            const TOPIC: &'static str = $topic;
            fn step(&self) -> u64 {
                self.step
            }
            fn time(&self) -> f64 {
                self.t
            }
        }
        impl Channel for $msg {
            const INDEX: usize = $index;
            fn any(self) -> AnyMsg {
                AnyMsg::$variant(self)
            }
            fn from_any(m: &AnyMsg) -> Option<&Self> {
                match m {
                    AnyMsg::$variant(x) => Some(x),
                    _ => None,
                }
            }
        })*

        /// Any channel's message, as read from a recording.
        // The variants are the fixed-size payloads themselves, read and used one at a time;
        // boxing them would add an allocation per message read for no saving.
        #[allow(clippy::large_enum_variant)]
        #[derive(Debug, Clone, Copy, PartialEq)]
        pub enum AnyMsg {
            $(#[doc = concat!("`", $topic, "`.")] $variant($msg),)*
        }

        /// The channels, in channel order (the order of the recording's channels).
        pub const CHANNELS: [ChannelInfo; [$($index),*].len()] = [$(ChannelInfo {
            topic: $topic,
            schema_name: <$msg as Message>::SCHEMA_NAME,
            type_name: <$msg as Message>::TYPE_NAME,
            schema: <$msg as Message>::schema,
        }),*];

        /// The topics, in channel order.
        pub const TOPICS: [&str; CHANNELS.len()] = [$($topic),*];

        /// Do `f` for every channel, in channel order.
        pub fn each_channel<F: ForChannel>(f: &mut F) -> Vec<F::Output> {
            vec![$(f.run::<$msg>()),*]
        }

        /// Do `f` for the channel at `index` in [`CHANNELS`]; `None` past the end.
        pub fn with_channel<F: ForChannel>(index: usize, f: &mut F) -> Option<F::Output> {
            match index {
                $($index => Some(f.run::<$msg>()),)*
                _ => None,
            }
        }

        impl AnyMsg {
            /// Decode a payload of `topic` (one of [`TOPICS`]); `None` for another topic.
            pub fn decode(topic: &str, bytes: &[u8]) -> Option<Result<Self, CdrError>> {
                Some(match topic {
                    $($topic => $msg::read_cdr(bytes).map(Self::$variant),)*
                    _ => return None,
                })
            }
            /// Its index in [`CHANNELS`].
            pub fn index(&self) -> usize {
                match self {
                    $(Self::$variant(_) => $index,)*
                }
            }
            /// Its step.
            pub fn step(&self) -> u64 {
                match self {
                    $(Self::$variant(m) => m.step,)*
                }
            }
            /// Its simulated time, s.
            pub fn time(&self) -> f64 {
                match self {
                    $(Self::$variant(m) => m.t,)*
                }
            }
            /// Its column names with units (CSV header, `echo`), its sequences sized as in
            /// `self` and named by `labels`.
            pub fn column_names(&self, labels: &dyn Labels) -> Vec<String> {
                match self {
                    $(Self::$variant(m) => m.column_names(labels),)*
                }
            }
            /// Its values in [`AnyMsg::column_names`] order, into `out` (cleared first).
            pub fn values(&self, out: &mut Vec<f64>) {
                out.clear();
                match self {
                    $(Self::$variant(m) => m.values(out),)*
                }
            }
            /// Its CDR encoding.
            pub fn to_cdr(&self) -> Vec<u8> {
                match self {
                    $(Self::$variant(m) => m.to_cdr(),)*
                }
            }
        }
    };
}

channels! {
    Ship(ShipMotionMsg) = 0, "ship/motion";
    State(TrailerStateMsg) = 1, "trailer/state";
    Lashings(LashingsMsg) = 2, "trailer/lashings";
    Supports(SupportsMsg) = 3, "trailer/supports";
}

/// The index in [`CHANNELS`] of `topic`.
pub fn channel_index(topic: &str) -> Option<usize> {
    TOPICS.iter().position(|t| *t == topic)
}

/// A lashsim service name, built and parsed in one place: `lashsim/<run>/<topic>` for a
/// reliable service, `lashsim/<run>/live/<topic>` for its lossy live copy.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct BusName {
    /// Run id.
    pub run: String,
    /// Whether it is the live (lossy) copy.
    pub live: bool,
    /// Topic under the run (`trailer/lashings`, or another service such as `run/description`).
    pub topic: String,
}

impl BusName {
    /// The reliable service `lashsim/<run>/<topic>`.
    pub fn reliable(run: &str, topic: &str) -> Self {
        Self { run: run.into(), live: false, topic: topic.into() }
    }
    /// The live copy `lashsim/<run>/live/<topic>`.
    pub fn live(run: &str, topic: &str) -> Self {
        Self { run: run.into(), live: true, topic: topic.into() }
    }
    /// Parse a full name; `None` if it is not under `lashsim/`.
    pub fn parse(name: &str) -> Option<Self> {
        let (run, rest) = name.strip_prefix("lashsim/")?.split_once('/')?;
        if run.is_empty() || rest.is_empty() {
            return None;
        }
        Some(match rest.strip_prefix("live/") {
            Some(topic) => Self::live(run, topic),
            None => Self::reliable(run, rest),
        })
    }
    /// The channel it carries, if it is one of [`CHANNELS`].
    pub fn channel(&self) -> Option<usize> {
        channel_index(&self.topic)
    }
}

impl std::fmt::Display for BusName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "lashsim/{}/{}{}", self.run, if self.live { "live/" } else { "" }, self.topic)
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
