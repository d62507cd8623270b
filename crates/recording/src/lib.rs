//! Recording lashsim's channels to MCAP, as a library generic over the output (`Write + Seek`),
//! so that the recorder node, `lashsim simulate --out` and tests share one writer.
//!
//! # What a recording holds
//! - one channel per service (`lashsim/<run>/ship/motion`, `.../trailer/state`,
//!   `.../trailer/lashings`, `.../trailer/supports`), each with its `ros2msg` schema from
//!   `schemas/` embedded, messages in `cdr` encoding;
//! - `log_time` and `publish_time` = the simulated time in ns, `sequence` = the step;
//! - zstd-compressed chunks with message indexes, and the summary section with statistics and
//!   chunk indexes;
//! - a `lashsim` metadata record (run id, lashsim version, git revision, scenario name and
//!   text) and the scenario file as an attachment;
//! - at the end, a `lashsim.summary` metadata record: message counts per channel, the peak
//!   tension of every lashing, and whether the run completed.
//!
//! # Flush cadence
//! A chunk is closed, written and flushed to the operating system every
//! [`Recorder::FLUSH_EVERY_STEPS`] steps (and at the end). A recorder killed with SIGKILL
//! loses at most the chunk it was filling; everything before stays readable by any MCAP
//! reader that reads a file without its summary.
#![warn(missing_docs)]

mod background;
pub mod output;
pub mod read;
pub mod scene;

pub use background::*;

use std::collections::BTreeMap;
use std::io::{Seek, Write};

use lashsim_messages::{
    BusName, CdrWriter, Channel, DESCRIPTION_TOPIC, EVENTS_TOPIC, LashingsMsg, Message, RunDescriptionMsg,
    ShipMotionMsg, SupportsMsg, Topic, TrailerEventMsg, TrailerStateMsg,
};

/// A failure to write the recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// From the MCAP writer (including the underlying IO).
    #[error("writing the MCAP recording: {0}")]
    Mcap(#[from] mcap::McapError),
    /// From the underlying IO.
    #[error("writing the MCAP recording: {0}")]
    Io(#[from] std::io::Error),
}

/// What a recording says about its run.
#[derive(Debug, Clone)]
pub struct RunInfo {
    /// Run id.
    pub run_id: String,
    /// Scenario name.
    pub scenario_name: String,
    /// The scenario file's text, as it was read.
    pub scenario_text: String,
    /// Lashing ids, in order.
    pub lashing_ids: Vec<String>,
    /// The `--set` overrides applied to the scenario text, in order.
    pub overrides: Vec<String>,
    /// lashsim's version.
    pub version: String,
    /// Git revision of the build ("unknown" outside a checkout).
    pub git_revision: String,
    /// Start of the statistics window, s: the summary's peaks are taken from here on.
    pub statistics_from_s: f64,
    /// Why the window starts there, in words.
    pub statistics_reason: String,
    /// The run's description, as its trailer node publishes it on the bus: recorded as one
    /// message on `lashsim/<run>/run/description` at time 0, before every other message.
    pub description: Option<RunDescriptionMsg>,
    /// The 3D scene to draw beside the data ([`scene`]), if any (`output.scene`).
    pub scene: Option<scene::SceneSpec>,
}

/// The zstd level of the chunks: one of zstd's fast, negative levels. The payloads are
/// mostly float64 samples that no level compresses much (level 1 gives 337 MB per simulated
/// hour, this one 359 MB), and this one costs the writer about 45 % less CPU than level 1
/// (`cargo bench --bench recording` on the current host, medians of three alternated rounds:
/// 2.1 s per simulated hour against 3.8 s; `docs/performance.md`), CPU that the run's own
/// threads would otherwise share.
///
/// mcap 0.26 takes the level as a `u32` and hands it to zstd as `i32`; the `as` casts
/// between the two keep the bits, so a negative level goes through unchanged. The test
/// `chunks_use_the_fast_level` fails if it ever stops doing so.
pub const ZSTD_LEVEL: i32 = -5;

/// Every lashing's largest tension, N: in the statistics window (from `from` s on) and over
/// the whole run. The recorder keeps one for the summary record; `lashsim info` rebuilds one
/// from a file without a summary.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Peaks {
    /// Per lashing, the peak in the window.
    pub window: Vec<f64>,
    /// Per lashing, the largest over the whole run.
    pub run: Vec<f64>,
}

impl Peaks {
    /// Take in one step's tensions at time `t` (s), with the window starting at `from` (s);
    /// grows to as many lashings as the step has.
    pub fn note(&mut self, t: f64, from: f64, tensions: impl IntoIterator<Item = f64>) {
        let inside = t >= from - 1e-9;
        for (i, x) in tensions.into_iter().enumerate() {
            if i == self.run.len() {
                self.run.push(0.0);
                self.window.push(0.0);
            }
            self.run[i] = self.run[i].max(x);
            if inside {
                self.window[i] = self.window[i].max(x);
            }
        }
    }

    /// Take in peaks gathered elsewhere (over another stretch of the same run).
    pub fn merge(&mut self, other: &Peaks) {
        for (mine, theirs) in [(&mut self.window, &other.window), (&mut self.run, &other.run)] {
            if mine.len() < theirs.len() {
                mine.resize(theirs.len(), 0.0);
            }
            for (p, x) in mine.iter_mut().zip(theirs) {
                *p = p.max(*x);
            }
        }
    }

    /// Forget everything, keeping the storage.
    pub fn clear(&mut self) {
        self.window.clear();
        self.run.clear();
    }
}

/// A simulated time (s) as a recording's `log_time` and `publish_time`, ns; the live view stamps
/// its messages the same way.
pub fn log_time(t: f64) -> u64 {
    (t * 1e9).round().max(0.0) as u64
}

/// The channels' topics, in channel order ([`lashsim_messages::CHANNELS`]).
pub const CHANNELS: [&str; N] = lashsim_messages::TOPICS;
const N: usize = lashsim_messages::CHANNELS.len();

/// Writes one run.
pub struct Recorder<W: Write + Seek> {
    writer: mcap::Writer<W>,
    channels: [u16; N],
    counts: [u64; N],
    peaks: Peaks,
    statistics_from: f64,
    lashing_ids: Vec<String>,
    last_flush_step: u64,
    cdr: CdrWriter,
    events_channel: u16,
    events: u64,
    scene: Option<Box<SceneChannels>>,
}

/// The scene's two channels and what drawing it needs.
#[derive(Debug)]
struct SceneChannels {
    scene: scene::Scene,
    every: u64,
    transforms: u16,
    entities: u16,
    counts: [u64; 2],
    /// Whether the step being written has an event (a scene is drawn at it).
    event: bool,
    buf: Vec<u8>,
    run: String,
}

impl SceneChannels {
    /// Whether step `step` gets a scene: one every `every` steps, and one at a step with events.
    fn due(&self, step: u64) -> bool {
        step.is_multiple_of(self.every) || self.event
    }
}

impl<W: Write + Seek> std::fmt::Debug for Recorder<W> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recorder").field("counts", &self.counts).finish()
    }
}

impl<W: Write + Seek> Recorder<W> {
    /// Steps between flushed chunks.
    pub const FLUSH_EVERY_STEPS: u64 = 500;

    /// Start a recording: header, metadata, the scenario attachment, schemas and channels.
    pub fn new(w: W, info: &RunInfo) -> Result<Self, RecordingError> {
        Self::with_zstd_level(w, info, ZSTD_LEVEL)
    }

    /// [`Recorder::new`] with another zstd level (`benches/recording.rs` compares them).
    pub fn with_zstd_level(w: W, info: &RunInfo, level: i32) -> Result<Self, RecordingError> {
        let options = mcap::WriteOptions::new()
            .compression(Some(mcap::Compression::Zstd))
            .profile("ros2")
            .library(format!("lashsim {}", info.version))
            // Chunks close at our flush cadence, not by size.
            .chunk_size(None)
            .compression_level(level as u32)
            // A chunk (500 steps, about 0.7 MB) is too small for zstd's worker threads to
            // help; they only add locking. `BackgroundRecorder` gives the writer a thread.
            .compression_threads(0);
        let mut writer = options.create(w)?;
        let mut meta = BTreeMap::new();
        meta.insert("run_id".to_string(), info.run_id.clone());
        meta.insert("lashsim_version".to_string(), info.version.clone());
        meta.insert("git_revision".to_string(), info.git_revision.clone());
        meta.insert("scenario_name".to_string(), info.scenario_name.clone());
        meta.insert("scenario".to_string(), info.scenario_text.clone());
        meta.insert("lashings".to_string(), info.lashing_ids.join(","));
        // One per line: the scenario as run is the text with these applied.
        meta.insert("overrides".to_string(), info.overrides.join("\n"));
        meta.insert("statistics_from_s".to_string(), format!("{}", info.statistics_from_s));
        meta.insert("statistics_window".to_string(), info.statistics_reason.clone());
        writer.write_metadata(&mcap::records::Metadata { name: "lashsim".into(), metadata: meta })?;
        writer.attach(&mcap::Attachment {
            log_time: 0,
            create_time: 0,
            name: "scenario.toml".into(),
            media_type: "application/toml".into(),
            data: std::borrow::Cow::Borrowed(info.scenario_text.as_bytes()),
        })?;
        let mut channels = [0u16; N];
        for (i, c) in lashsim_messages::CHANNELS.iter().enumerate() {
            let schema = writer.add_schema(c.schema_name, "ros2msg", (c.schema)().as_bytes())?;
            let topic = BusName::reliable(&info.run_id, c.topic).to_string();
            channels[i] = writer.add_channel(schema, &topic, "cdr", &BTreeMap::new())?;
        }
        if let Some(d) = &info.description {
            let schema =
                writer.add_schema(RunDescriptionMsg::SCHEMA_NAME, "ros2msg", RunDescriptionMsg::schema().as_bytes())?;
            let topic = BusName::reliable(&info.run_id, DESCRIPTION_TOPIC).to_string();
            let channel = writer.add_channel(schema, &topic, "cdr", &BTreeMap::new())?;
            let header =
                mcap::records::MessageHeader { channel_id: channel, sequence: 0, log_time: 0, publish_time: 0 };
            writer.write_to_known_channel(&header, &d.to_cdr())?;
        }
        // The run's events: always there, so that a reader finds the channel and its schema,
        // with a message only for each event.
        let schema =
            writer.add_schema(TrailerEventMsg::SCHEMA_NAME, "ros2msg", TrailerEventMsg::schema().as_bytes())?;
        let topic = BusName::reliable(&info.run_id, EVENTS_TOPIC).to_string();
        let events_channel = writer.add_channel(schema, &topic, "cdr", &BTreeMap::new())?;
        let scene = match &info.scene {
            Some(spec) => {
                let mut channel = |topic: &str, (name, data): (String, Vec<u8>)| -> Result<u16, RecordingError> {
                    let schema = writer.add_schema(&name, "protobuf", &data)?;
                    let topic = BusName::reliable(&info.run_id, topic).to_string();
                    Ok(writer.add_channel(schema, &topic, "protobuf", &BTreeMap::new())?)
                };
                let transforms =
                    channel(scene::TRANSFORMS_TOPIC, scene::schema::<foxglove::schemas::FrameTransforms>())?;
                let entities = channel(scene::ENTITIES_TOPIC, scene::schema::<foxglove::schemas::SceneUpdate>())?;
                Some(Box::new(SceneChannels {
                    scene: scene::Scene::new(&spec.model),
                    every: spec.every.max(1),
                    transforms,
                    entities,
                    counts: [0; 2],
                    event: false,
                    buf: Vec::new(),
                    run: info.run_id.clone(),
                }))
            }
            None => None,
        };
        Ok(Self {
            scene,
            events_channel,
            events: 0,
            writer,
            channels,
            counts: [0; N],
            peaks: Peaks { window: vec![0.0; info.lashing_ids.len()], run: vec![0.0; info.lashing_ids.len()] },
            statistics_from: info.statistics_from_s,
            lashing_ids: info.lashing_ids.clone(),
            last_flush_step: 0,
            cdr: CdrWriter::new(),
        })
    }

    fn write<M: Channel>(&mut self, index: usize, m: &M) -> Result<(), RecordingError> {
        let mut cdr = std::mem::take(&mut self.cdr);
        cdr.clear();
        m.write_cdr(&mut cdr);
        let r = self.write_encoded(index, m.step(), m.time(), cdr.as_bytes());
        self.cdr = cdr;
        r
    }

    /// Record one message already encoded as CDR (see [`Message::write_cdr`]) on channel
    /// `index` of [`CHANNELS`]. A lashings message written this way must also be passed to
    /// [`Recorder::note_peaks`] (or its peaks to [`Recorder::merge_peaks`]).
    pub fn write_encoded(&mut self, index: usize, step: u64, time: f64, cdr: &[u8]) -> Result<(), RecordingError> {
        self.write_on(self.channels[index], step, time, cdr)?;
        self.counts[index] += 1;
        Ok(())
    }

    /// Record one event already encoded as CDR, at its time `t` (s), seen in step `step`.
    pub fn event_encoded(&mut self, step: u64, t: f64, cdr: &[u8]) -> Result<(), RecordingError> {
        self.write_on(self.events_channel, step, t, cdr)?;
        self.events += 1;
        if let Some(s) = &mut self.scene {
            s.event = true;
            if let Ok(e) = TrailerEventMsg::read_cdr(cdr) {
                s.scene.note_event(&e);
            }
        }
        Ok(())
    }

    /// Draw the scene of a step already encoded as CDR (its four messages, in [`CHANNELS`]
    /// order), if the recording has one and the step is due: every `SceneSpec::every` steps,
    /// and at every step with an event (written before this). Call it after the step's
    /// events and before [`Recorder::end_step`].
    pub fn scene_encoded(&mut self, step: u64, cdr: [&[u8]; 4]) -> Result<(), RecordingError> {
        if !self.scene.as_ref().is_some_and(|s| s.due(step)) {
            return Ok(());
        }
        let bad = |e: lashsim_messages::CdrError| {
            RecordingError::Io(std::io::Error::new(std::io::ErrorKind::InvalidData, format!("drawing the scene: {e}")))
        };
        let ship = ShipMotionMsg::read_cdr(cdr[0]).map_err(bad)?;
        let state = TrailerStateMsg::read_cdr(cdr[1]).map_err(bad)?;
        let lashings = LashingsMsg::read_cdr(cdr[2]).map_err(bad)?;
        let supports = SupportsMsg::read_cdr(cdr[3]).map_err(bad)?;
        self.scene_step(&ship, &state, &lashings, &supports)
    }

    /// [`Recorder::scene_encoded`] of decoded messages.
    pub fn scene_step(
        &mut self,
        ship: &ShipMotionMsg,
        state: &TrailerStateMsg,
        lashings: &LashingsMsg,
        supports: &SupportsMsg,
    ) -> Result<(), RecordingError> {
        let Some(mut s) = self.scene.take() else { return Ok(()) };
        let r = (|| {
            if !s.due(ship.step) {
                return Ok(());
            }
            s.event = false;
            let Some(tf) = s.scene.transforms(ship, state) else {
                return Err(RecordingError::Io(std::io::Error::new(
                    std::io::ErrorKind::InvalidData,
                    format!(
                        "drawing the scene of lashsim/{}: step {} has {} coordinates, the model {}",
                        s.run,
                        state.step,
                        state.n_dof,
                        s.scene.ndof()
                    ),
                )));
            };
            let mut buf = std::mem::take(&mut s.buf);
            scene::encode(&tf, &mut buf);
            self.write_on(s.transforms, ship.step, ship.t, &buf)?;
            scene::encode(&s.scene.entities(lashings, supports), &mut buf);
            self.write_on(s.entities, ship.step, ship.t, &buf)?;
            s.buf = buf;
            s.counts[0] += 1;
            s.counts[1] += 1;
            Ok(())
        })();
        self.scene = Some(s);
        r
    }

    /// One message on MCAP channel `channel_id`, logged at `time` (s), its step as sequence.
    fn write_on(&mut self, channel_id: u16, step: u64, time: f64, cdr: &[u8]) -> Result<(), RecordingError> {
        let time = log_time(time);
        let header =
            mcap::records::MessageHeader { channel_id, sequence: step as u32, log_time: time, publish_time: time };
        Ok(self.writer.write_to_known_channel(&header, cdr)?)
    }

    /// Keep the peak of every lashing's tension at time `t` (s), for the summary: in the
    /// statistics window, and over the whole run.
    pub fn note_peaks(&mut self, t: f64, tensions: impl IntoIterator<Item = f64>) {
        self.peaks.note(t, self.statistics_from, tensions);
    }

    /// Merge peaks gathered elsewhere (a batch of steps noted with [`Recorder::statistics_from`]).
    pub fn merge_peaks(&mut self, peaks: &Peaks) {
        self.peaks.merge(peaks);
    }

    /// Start of the statistics window, s.
    pub fn statistics_from(&self) -> f64 {
        self.statistics_from
    }

    /// Record a message on its channel (and, for lashings, keep every lashing's peak).
    pub fn record<M: Channel>(&mut self, m: &M) -> Result<(), RecordingError> {
        if let Some(l) = (m as &dyn std::any::Any).downcast_ref::<LashingsMsg>() {
            self.note_peaks(l.time(), l.used().iter().map(|l| l.tension));
        }
        self.write(M::INDEX, m)
    }

    /// Record one step's four messages, in channel order, and flush at the cadence.
    pub fn step(
        &mut self,
        ship: &ShipMotionMsg,
        state: &TrailerStateMsg,
        lashings: &LashingsMsg,
        supports: &SupportsMsg,
    ) -> Result<(), RecordingError> {
        self.record(ship)?;
        self.record(state)?;
        self.record(lashings)?;
        self.record(supports)?;
        self.scene_step(ship, state, lashings, supports)?;
        self.end_step(ship.step)
    }

    /// Close and flush the current chunk if `step` is due at the flush cadence.
    pub fn end_step(&mut self, step: u64) -> Result<(), RecordingError> {
        if step >= self.last_flush_step + Self::FLUSH_EVERY_STEPS {
            self.writer.flush()?;
            self.last_flush_step = step;
        }
        Ok(())
    }

    /// Message counts per channel, in [`CHANNELS`] order.
    pub fn counts(&self) -> [u64; 4] {
        self.counts
    }

    /// Write the `lashsim.summary` record and the MCAP summary, and return the output.
    pub fn finish(mut self, completed: bool) -> Result<W, RecordingError> {
        let mut meta = BTreeMap::new();
        meta.insert("completed".to_string(), completed.to_string());
        for (c, n) in CHANNELS.iter().zip(self.counts) {
            meta.insert(format!("messages.{c}"), n.to_string());
        }
        meta.insert(format!("messages.{EVENTS_TOPIC}"), self.events.to_string());
        if let Some(s) = &self.scene {
            meta.insert(format!("messages.{}", scene::TRANSFORMS_TOPIC), s.counts[0].to_string());
            meta.insert(format!("messages.{}", scene::ENTITIES_TOPIC), s.counts[1].to_string());
        }
        meta.insert("statistics_from_s".to_string(), format!("{}", self.statistics_from));
        for ((id, p), m) in self.lashing_ids.iter().zip(&self.peaks.window).zip(&self.peaks.run) {
            // The peak in the statistics window; the whole run's maximum under its own name.
            meta.insert(format!("peak_tension_n.{id}"), format!("{p}"));
            meta.insert(format!("run_max_tension_n.{id}"), format!("{m}"));
        }
        self.writer.write_metadata(&mcap::records::Metadata { name: "lashsim.summary".into(), metadata: meta })?;
        self.writer.finish()?;
        let mut w = self.writer.into_inner();
        w.flush()?;
        Ok(w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A run description with nothing in it, for the tests of this crate.
    pub(crate) fn info() -> RunInfo {
        RunInfo {
            run_id: "t".into(),
            scenario_name: "t".into(),
            scenario_text: String::new(),
            lashing_ids: Vec::new(),
            overrides: Vec::new(),
            version: "0".into(),
            git_revision: "0".into(),
            statistics_from_s: 0.0,
            statistics_reason: String::new(),
            description: None,
            scene: None,
        }
    }

    /// The level reaches zstd as the negative level it is: each chunk of a recording is as
    /// large as zstd makes it at [`ZSTD_LEVEL`], and clearly larger than at level 1. (A
    /// level mangled on its way, to 0, a positive level or zstd's maximum, compresses at
    /// least as well as level 1.)
    #[test]
    fn chunks_use_the_fast_level() {
        let mut rec = Recorder::new(std::io::Cursor::new(Vec::new()), &info()).unwrap();
        // Smooth motion with a little noise from a fixed generator, like a simulation's.
        let mut x = 0x2545_f491_4f6c_dd1du64;
        for k in 0..4 * Recorder::<std::io::Cursor<Vec<u8>>>::FLUSH_EVERY_STEPS {
            let t = k as f64 * 0.01;
            let mut noise = || {
                x ^= x << 13;
                x ^= x >> 7;
                x ^= x << 17;
                (x >> 11) as f64 / (1u64 << 53) as f64 * 1e-3
            };
            let mut m = ShipMotionMsg { step: k, t, disp: [0.0; 6], vel: [0.0; 6], acc: [0.0; 6], wave_elevation: 0.0 };
            for i in 0..6 {
                m.disp[i] = (t * (0.3 + 0.1 * i as f64)).sin() + noise();
                m.vel[i] = (t * (0.3 + 0.1 * i as f64)).cos() + noise();
                m.acc[i] = -(t * (0.3 + 0.1 * i as f64)).sin() + noise();
            }
            rec.record(&m).unwrap();
            rec.end_step(k).unwrap();
        }
        let file = rec.finish(true).unwrap().into_inner();
        let mut chunks = 0;
        for record in mcap::read::LinearReader::new(&file).unwrap() {
            if let mcap::records::Record::Chunk { header, data } = record.unwrap() {
                assert_eq!(header.compression, "zstd");
                let raw = zstd::bulk::decompress(&data, header.uncompressed_size as usize).unwrap();
                let fast = zstd::bulk::compress(&raw, ZSTD_LEVEL).unwrap().len() as f64;
                let one = zstd::bulk::compress(&raw, 1).unwrap().len() as f64;
                let got = data.len() as f64;
                assert!(
                    one < 0.95 * fast,
                    "level 1 gives {one} bytes, level {ZSTD_LEVEL} {fast}: no difference to test"
                );
                assert!(
                    (got - fast).abs() < 0.02 * fast,
                    "chunk of {got} bytes: level {ZSTD_LEVEL} gives {fast}, level 1 {one}"
                );
                chunks += 1;
            }
        }
        assert!(chunks >= 4, "{chunks} chunks");
    }
}
