//! Reading recordings back, for `info`, `export`, `plot` and `replay`.
//!
//! The file is read into memory (not mapped: see [`load`]). A whole
//! recording is read through its summary: its chunk index lets a reader start at a time
//! without decompressing what comes before. A recording without a readable summary
//! (truncated, still being written, or damaged at its end) is read from the start, record
//! by record, up to the first damaged one; [`Recording::warnings`] then says what is
//! missing. Nothing here panics on a damaged file.

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use lashsim_messages::{AnyMsg, TOPICS};

/// A recording read into memory. It is read, not mapped: a file that another process
/// truncates or rewrites while a mapping is in use makes the reader die of SIGBUS, where a
/// read gives whatever the file held at that moment, and the checks below then report any
/// damage as an error. (The price is memory equal to the file's size: 363 MB per simulated
/// hour at the default step.)
/// The most a summary section may hold for [`summary_metadata`]: a chunk index is about 100
/// bytes and a chunk holds 500 steps, so a simulated day (8.6 million steps) has a summary of
/// about 2 MB.
pub const MAX_SUMMARY_BYTES: u64 = 64 << 20;

/// The metadata record `name` of a finished recording, read through its footer, its summary
/// section and the record alone, with positioned reads: what `launch` prints at the end of a
/// run, whatever the recording's size (it used to read the whole file into memory, 908 MB for a
/// 6000 s run). `None` if the file has no summary section or no such record; an error for a
/// file that is not a finished MCAP recording.
pub fn summary_metadata(path: &Path, name: &str) -> Result<Option<BTreeMap<String, String>>> {
    use std::os::unix::fs::FileExt;
    let p = path.display();
    let file = std::fs::File::open(path).with_context(|| format!("{p}: cannot open the recording"))?;
    let len = file.metadata().with_context(|| format!("{p}: cannot read its size"))?.len();
    // The footer record (opcode, length, 20 bytes) and the closing magic.
    const TAIL: u64 = 1 + 8 + 20 + 8;
    if len < mcap::MAGIC.len() as u64 + TAIL {
        bail!("{p}: {len} bytes: not a finished MCAP recording");
    }
    let read_at = |at: u64, n: u64| -> Result<Vec<u8>> {
        let mut b = vec![0u8; n as usize];
        file.read_exact_at(&mut b, at).with_context(|| format!("{p}: cannot read {n} bytes at {at}"))?;
        Ok(b)
    };
    let mut tail = mcap::MAGIC.to_vec();
    tail.extend(read_at(len - TAIL, TAIL)?);
    let footer = mcap::read::footer(&tail).map_err(|e| anyhow::anyhow!("{p}: no MCAP footer at its end ({e})"))?;
    if footer.summary_start == 0 {
        return Ok(None);
    }
    let end = len - TAIL;
    if footer.summary_start >= end || end - footer.summary_start > MAX_SUMMARY_BYTES {
        bail!("{p}: its footer puts the summary section at {} of {len} bytes", footer.summary_start);
    }
    let summary = read_at(footer.summary_start, end - footer.summary_start)?;
    let mut index = None;
    for r in mcap::read::LinearReader::sans_magic(&summary) {
        match r {
            Ok(mcap::records::Record::MetadataIndex(m)) if m.name == name => index = Some(m),
            Ok(_) => {}
            Err(e) => bail!("{p}: a damaged summary section ({e})"),
        }
    }
    let Some(m) = index else { return Ok(None) };
    if m.offset.checked_add(m.length).is_none_or(|e| e > len) || m.length > MAX_SUMMARY_BYTES {
        bail!("{p}: the index of its {name} record points outside the file");
    }
    let bytes = read_at(m.offset, m.length)?;
    match mcap::read::LinearReader::sans_magic(&bytes).next() {
        Some(Ok(mcap::records::Record::Metadata(r))) => Ok(Some(r.metadata)),
        _ => bail!("{p}: its {name} record is not where its index says"),
    }
}

fn load(path: &Path) -> Result<Vec<u8>> {
    use std::os::unix::fs::FileTypeExt;
    let m = std::fs::metadata(path).with_context(|| format!("{}: cannot open the recording", path.display()))?;
    let t = m.file_type();
    if t.is_dir() {
        bail!("{}: is a directory, not a recording", path.display());
    }
    if t.is_fifo() || t.is_socket() || t.is_char_device() || t.is_block_device() {
        bail!("{}: is not a regular file (a FIFO, socket or device); a recording is a file", path.display());
    }
    std::fs::read(path).with_context(|| format!("{}: cannot read the recording", path.display()))
}

/// One message read back.
#[derive(Debug, Clone)]
pub struct Message {
    /// Its channel's topic, e.g. `lashsim/run-1/ship/motion`.
    pub topic: String,
    /// Index of its topic in [`TOPICS`], if it is one of lashsim's.
    pub index: Option<usize>,
    /// log_time, ns.
    pub log_time: u64,
    /// publish_time, ns.
    pub publish_time: u64,
    /// MCAP sequence (the step).
    pub sequence: u32,
    /// The payload as recorded.
    pub data: Vec<u8>,
}

impl Message {
    /// Decode the payload; `None` for a topic that is not lashsim's.
    pub fn decode(&self) -> Option<Result<AnyMsg>> {
        let i = self.index?;
        Some(
            AnyMsg::decode(TOPICS[i], &self.data)
                .expect("a lashsim topic")
                .with_context(|| format!("{} sequence {}: cannot decode the payload", self.topic, self.sequence)),
        )
    }
}

/// Whether a recorded channel is the run's description (`lashsim/<run>/run/description`):
/// lashsim's own, one message, not a per-step channel.
pub fn is_description(topic: &str) -> bool {
    lashsim_messages::BusName::parse(topic).is_some_and(|b| !b.live && b.topic == lashsim_messages::DESCRIPTION_TOPIC)
}

/// Whether a recorded channel is the run's events (`lashsim/<run>/trailer/events`):
/// lashsim's own, a message per event, not a per-step channel.
pub fn is_events(topic: &str) -> bool {
    lashsim_messages::BusName::parse(topic).is_some_and(|b| !b.live && b.topic == lashsim_messages::EVENTS_TOPIC)
}

/// Whether `topic` is one of a recording's 3D scene channels (`lashsim/<run>/scene/...`,
/// Foxglove's protobuf: [`crate::scene`]).
pub fn is_scene(topic: &str) -> bool {
    lashsim_messages::BusName::parse(topic).is_some_and(|b| {
        !b.live && [crate::scene::TRANSFORMS_TOPIC, crate::scene::ENTITIES_TOPIC].contains(&b.topic.as_str())
    })
}

/// The index in [`lashsim_messages::CHANNELS`] of a recorded channel `lashsim/<run>/<topic>`.
pub fn topic_index(topic: &str) -> Option<usize> {
    lashsim_messages::BusName::parse(topic).filter(|b| !b.live)?.channel()
}

/// A channel as the reader saw it.
#[derive(Debug, Clone, Default)]
pub struct ChannelInfo {
    /// Topic.
    pub topic: String,
    /// Channel name and encoding.
    pub schema: String,
    /// Message encoding.
    pub encoding: String,
    /// Messages (from the summary's statistics, or counted).
    pub count: u64,
}

/// An open recording.
pub struct Recording {
    /// Where it is.
    pub path: PathBuf,
    map: Vec<u8>,
    summary: Option<mcap::Summary>,
    /// The `lashsim` metadata (run id, version, scenario).
    pub meta: BTreeMap<String, String>,
    /// The `lashsim.summary` metadata written at the end of a run, if it is there.
    pub end_meta: Option<BTreeMap<String, String>>,
    /// What could not be read.
    pub warnings: Vec<String>,
}

impl std::fmt::Debug for Recording {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Recording").field("path", &self.path).field("warnings", &self.warnings).finish()
    }
}

impl Recording {
    /// Open a recording: an error if it is not MCAP at all; warnings if it is not whole.
    pub fn open(path: &Path) -> Result<Self> {
        Self::from_bytes(load(path)?, path)
    }

    /// A recording's bytes, read from `path` (named in its messages).
    pub fn from_bytes(map: Vec<u8>, path: &Path) -> Result<Self> {
        if map.len() < mcap::MAGIC.len() || &map[..mcap::MAGIC.len()] != mcap::MAGIC {
            bail!("{}: not an MCAP recording (it does not start with the MCAP magic bytes)", path.display());
        }
        let mut r = Self {
            path: path.to_path_buf(),
            map,
            summary: None,
            meta: BTreeMap::new(),
            end_meta: None,
            warnings: Vec::new(),
        };
        match mcap::Summary::read(&r.map) {
            Ok(Some(s)) if !s.chunk_indexes.is_empty() || s.stats.as_ref().is_some_and(|st| st.message_count == 0) => {
                r.summary = Some(s)
            }
            Ok(_) => r.warnings.push("the file has no summary section: reading it from the start".into()),
            Err(e) => r.warnings.push(format!(
                "the file ends without a readable summary ({e}): it was truncated or is still being written; \
                 reading it from the start up to the first damaged record"
            )),
        }
        r.read_metadata();
        Ok(r)
    }

    fn read_metadata(&mut self) {
        let mut found = Vec::new();
        if let Some(s) = &self.summary {
            for i in &s.metadata_indexes {
                match mcap::read::metadata(&self.map, i) {
                    Ok(m) => found.push((m.name, m.metadata)),
                    Err(e) => self.warnings.push(format!("metadata record `{}` is damaged: {e}", i.name)),
                }
            }
        } else {
            let reader =
                mcap::read::LinearReader::new_with_options(&self.map, mcap::read::Options::IgnoreEndMagic.into());
            match reader {
                Ok(reader) => {
                    for rec in reader {
                        match rec {
                            Ok(mcap::records::Record::Metadata(m)) => found.push((m.name, m.metadata)),
                            Ok(_) => {}
                            Err(_) => break, // reported by the message pass
                        }
                    }
                }
                Err(e) => self.warnings.push(format!("cannot read the records: {e}")),
            }
        }
        for (name, m) in found {
            match name.as_str() {
                "lashsim" => self.meta = m,
                "lashsim.summary" => self.end_meta = Some(m),
                _ => {}
            }
        }
        if self.end_meta.is_none() {
            self.warnings.push("no lashsim.summary record: the run did not finish writing this file".into());
        }
    }

    /// Whether the summary (and so the index) was read.
    pub fn indexed(&self) -> bool {
        self.summary.is_some()
    }

    /// The bytes of the file.
    pub fn bytes(&self) -> &[u8] {
        &self.map
    }

    /// The run id recorded in the metadata.
    pub fn run_id(&self) -> Option<&str> {
        self.meta.get("run_id").map(String::as_str)
    }

    /// The scenario text recorded in the metadata.
    pub fn scenario_text(&self) -> Option<&str> {
        self.meta.get("scenario").map(String::as_str)
    }

    /// The scenario the recorded run ran: its text with its overrides, if both parse.
    pub fn scenario(&self) -> Option<lashsim_scenario::Scenario> {
        lashsim_scenario::Scenario::parse(self.scenario_text()?, "recorded scenario", &self.overrides()).ok()
    }

    /// The `--set` overrides the recorded run applied to its scenario text.
    pub fn overrides(&self) -> Vec<String> {
        self.meta
            .get("overrides")
            .map(|s| s.lines().filter(|l| !l.is_empty()).map(String::from).collect())
            .unwrap_or_default()
    }

    /// Lashing ids, in order.
    pub fn lashing_ids(&self) -> Vec<String> {
        self.meta
            .get("lashings")
            .map(|s| s.split(',').filter(|x| !x.is_empty()).map(String::from).collect())
            .unwrap_or_default()
    }

    /// Channels and counts from the summary (None without one).
    pub fn indexed_channels(&self) -> Option<Vec<ChannelInfo>> {
        let s = self.summary.as_ref()?;
        let counts = s.stats.as_ref().map(|st| st.channel_message_counts.clone()).unwrap_or_default();
        Some(
            s.channels
                .values()
                .map(|c| ChannelInfo {
                    topic: c.topic.clone(),
                    schema: c.schema.as_ref().map(|s| format!("{} ({})", s.name, s.encoding)).unwrap_or_default(),
                    encoding: c.message_encoding.clone(),
                    count: counts.get(&c.id).copied().unwrap_or(0),
                })
                .collect(),
        )
    }

    /// The recorded time span, ns, from the summary.
    pub fn indexed_span(&self) -> Option<(u64, u64)> {
        let st = self.summary.as_ref()?.stats.as_ref()?;
        Some((st.message_start_time, st.message_end_time))
    }

    /// The run's events, in order, with what could not be read (as warnings).
    pub fn events(&self) -> Result<(Vec<lashsim_messages::TrailerEventMsg>, Vec<String>)> {
        use lashsim_messages::Message as _;
        let mut events = Vec::new();
        let mut bad = Vec::new();
        let warnings = self.for_each(0, u64::MAX, |m| {
            if is_events(&m.topic) {
                match lashsim_messages::TrailerEventMsg::read_cdr(&m.data) {
                    Ok(e) => events.push(e),
                    Err(e) => bad.push(format!("{} sequence {}: cannot decode the event: {e}", m.topic, m.sequence)),
                }
            }
            Ok(ControlFlow::Continue(()))
        })?;
        bad.extend(warnings);
        Ok((events, bad))
    }

    /// Call `f` with every message whose log time is in `[from, to]` (ns), in file order
    /// (which is time order for lashsim's recordings). With a summary, chunks wholly outside
    /// the range are skipped without being read. A damaged chunk is skipped, and a damaged
    /// record ends the pass over the part it is in, each with a warning in the result; it
    /// never panics. (Chunks are decompressed and CRC-checked here, with their sizes bounded,
    /// rather than by the mcap crate's streaming reader, which trusts the lengths it reads.)
    pub fn for_each(
        &self,
        from: u64,
        to: u64,
        mut f: impl FnMut(Message) -> Result<ControlFlow<()>>,
    ) -> Result<Vec<String>> {
        let mut warnings = Vec::new();
        let mut topics: BTreeMap<u16, String> = BTreeMap::new();
        if let Some(s) = &self.summary {
            topics.extend(s.channels.iter().map(|(id, c)| (*id, c.topic.clone())));
            let mut chunks: Vec<&mcap::records::ChunkIndex> =
                s.chunk_indexes.iter().filter(|c| c.message_end_time >= from && c.message_start_time <= to).collect();
            chunks.sort_by_key(|c| c.chunk_start_offset);
            for c in chunks {
                let at = c.chunk_start_offset;
                let record = usize::try_from(at).ok().and_then(|at| record_at(&self.map, at));
                let Some((op, body)) = record else {
                    warnings.push(format!("chunk at byte {at}: the index points outside the file: skipped"));
                    continue;
                };
                match mcap::read::parse_record(op, body) {
                    Ok(mcap::records::Record::Chunk { header, data }) => {
                        if chunk(&header, &data, at, from, to, &mut topics, &mut warnings, &mut f)?.is_break() {
                            return Ok(warnings);
                        }
                    }
                    Ok(_) => warnings.push(format!("chunk at byte {at}: the index points at another record: skipped")),
                    Err(e) => warnings.push(format!("chunk at byte {at} is damaged ({e}): skipped")),
                }
            }
            return Ok(warnings);
        }
        let reader =
            match mcap::read::LinearReader::new_with_options(&self.map, mcap::read::Options::IgnoreEndMagic.into()) {
                Ok(r) => r,
                Err(e) => {
                    warnings.push(format!("cannot read the records: {e}"));
                    return Ok(warnings);
                }
            };
        for rec in reader {
            match rec {
                Ok(mcap::records::Record::Chunk { header, data }) => {
                    let at = (data.as_ptr() as usize).saturating_sub(self.map.as_ptr() as usize);
                    if chunk(&header, &data, at as u64, from, to, &mut topics, &mut warnings, &mut f)?.is_break() {
                        break;
                    }
                }
                Ok(rec) => {
                    if inner(rec, from, to, &mut topics, &mut f)?.is_break() {
                        break;
                    }
                }
                Err(e) => {
                    warnings.push(format!("the records end early: {e}"));
                    break;
                }
            }
        }
        Ok(warnings)
    }
}

/// The record (opcode, body) at byte `at`, if it lies within `bytes`.
fn record_at(bytes: &[u8], at: usize) -> Option<(u8, &[u8])> {
    let op = *bytes.get(at)?;
    let len = u64::from_le_bytes(bytes.get(at + 1..at + 9)?.try_into().ok()?);
    let start = at + 9;
    let end = start.checked_add(usize::try_from(len).ok()?)?;
    Some((op, bytes.get(start..end)?))
}

/// The largest decompressed chunk believed: lashsim's chunks are about 0.7 MB.
const MAX_CHUNK: u64 = 1 << 30;

/// Decompress and check one chunk, then hand its messages on.
#[allow(clippy::too_many_arguments)]
fn chunk(
    header: &mcap::records::ChunkHeader,
    data: &[u8],
    at: u64,
    from: u64,
    to: u64,
    topics: &mut BTreeMap<u16, String>,
    warnings: &mut Vec<String>,
    f: &mut impl FnMut(Message) -> Result<ControlFlow<()>>,
) -> Result<ControlFlow<()>> {
    if header.message_end_time < from || header.message_start_time > to {
        return Ok(ControlFlow::Continue(()));
    }
    let bound = header.uncompressed_size.min(MAX_CHUNK).min(data.len() as u64 * 256 + 4096);
    let plain: std::borrow::Cow<'_, [u8]> = match header.compression.as_str() {
        "" => data.into(),
        "zstd" => match zstd::bulk::decompress(data, bound as usize) {
            Ok(d) => d.into(),
            Err(e) => {
                warnings.push(format!("chunk at byte {at} does not decompress ({e}): skipped"));
                return Ok(ControlFlow::Continue(()));
            }
        },
        other => {
            warnings
                .push(format!("chunk at byte {at} uses compression `{other}`, which lashsim does not read: skipped"));
            return Ok(ControlFlow::Continue(()));
        }
    };
    if plain.len() as u64 != header.uncompressed_size {
        warnings.push(format!(
            "chunk at byte {at} holds {} bytes where its header says {}: skipped",
            plain.len(),
            header.uncompressed_size
        ));
        return Ok(ControlFlow::Continue(()));
    }
    if header.uncompressed_crc != 0 && crc32fast::hash(&plain) != header.uncompressed_crc {
        warnings.push(format!("chunk at byte {at} fails its CRC: skipped"));
        return Ok(ControlFlow::Continue(()));
    }
    for rec in mcap::read::LinearReader::sans_magic(&plain) {
        match rec {
            Ok(rec) => {
                if inner(rec, from, to, topics, f)?.is_break() {
                    return Ok(ControlFlow::Break(()));
                }
            }
            Err(e) => {
                warnings.push(format!("chunk at byte {at} has a damaged record ({e}): the rest of it is skipped"));
                break;
            }
        }
    }
    Ok(ControlFlow::Continue(()))
}

/// One record from inside or outside a chunk: channels are noted, messages handed on.
fn inner(
    rec: mcap::records::Record<'_>,
    from: u64,
    to: u64,
    topics: &mut BTreeMap<u16, String>,
    f: &mut impl FnMut(Message) -> Result<ControlFlow<()>>,
) -> Result<ControlFlow<()>> {
    match rec {
        mcap::records::Record::Channel(c) => {
            topics.insert(c.id, c.topic);
        }
        mcap::records::Record::Message { header, data } if header.log_time >= from && header.log_time <= to => {
            let topic =
                topics.get(&header.channel_id).cloned().unwrap_or_else(|| format!("channel {}", header.channel_id));
            return f(Message {
                index: topic_index(&topic),
                topic,
                log_time: header.log_time,
                publish_time: header.publish_time,
                sequence: header.sequence,
                data: data.into_owned(),
            });
        }
        _ => {}
    }
    Ok(ControlFlow::Continue(()))
}
