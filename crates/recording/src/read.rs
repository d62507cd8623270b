//! Reading recordings back, for `info`, `export`, `plot` and `replay`.
//!
//! A recording is read with positioned reads, never loaded whole and never mapped: its
//! footer, its summary section (through mcap's sans-IO summary reader), then one chunk at a
//! time as the chunk index points. Memory therefore stays at a chunk (about 0.7 MB) plus the
//! summary (about 100 bytes a chunk) whatever the file's length, and a file that another
//! process truncates or rewrites while it is read gives a read error, reported as a warning,
//! where a mapping would have made the reader die of SIGBUS. A chunk index lets a reader start
//! at a time without reading what comes before. A recording without a readable summary
//! (truncated, still being written, or damaged at its end) is read from the start, record by
//! record, up to the first damaged one; [`Recording::warnings`] then says what is missing.
//! Nothing here panics on a damaged file.

use std::collections::BTreeMap;
use std::ops::ControlFlow;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use lashsim_messages::{AnyMsg, TOPICS};

/// The most a summary section, or a metadata record, may hold: a chunk index is about 100
/// bytes and a chunk holds 500 steps, so a simulated day (8.6 million steps) has a summary of
/// about 2 MB.
pub const MAX_SUMMARY_BYTES: u64 = 64 << 20;

/// The largest record believed (a chunk, compressed): lashsim's are about 0.3 MB.
const MAX_RECORD: u64 = 1 << 30;

/// The largest decompressed chunk believed: lashsim's chunks are about 0.7 MB.
const MAX_CHUNK: u64 = 1 << 30;

/// Where a recording's bytes come from: a file read with positioned reads, or bytes already
/// in memory (the fuzzer's).
enum Source {
    File { file: std::fs::File, len: u64 },
    Bytes(Vec<u8>),
}

impl Source {
    /// The file at `path`, which must be a regular file (a FIFO or device is refused before
    /// it is opened, and opened without blocking in case one is swapped in).
    fn open(path: &Path) -> Result<Self> {
        use std::os::unix::fs::{FileTypeExt, OpenOptionsExt};
        let p = path.display();
        let kind = |t: std::fs::FileType| -> Result<()> {
            if t.is_dir() {
                bail!("{p}: is a directory, not a recording");
            }
            if t.is_fifo() || t.is_socket() || t.is_char_device() || t.is_block_device() {
                bail!("{p}: is not a regular file (a FIFO, socket or device); a recording is a file");
            }
            Ok(())
        };
        kind(std::fs::metadata(path).with_context(|| format!("{p}: cannot open the recording"))?.file_type())?;
        let file = std::fs::OpenOptions::new()
            .read(true)
            .custom_flags(libc::O_NONBLOCK)
            .open(path)
            .with_context(|| format!("{p}: cannot open the recording"))?;
        let m = file.metadata().with_context(|| format!("{p}: cannot read its size"))?;
        kind(m.file_type())?;
        Ok(Self::File { file, len: m.len() })
    }

    /// The size, as it was when the file was opened.
    fn len(&self) -> u64 {
        match self {
            Self::File { len, .. } => *len,
            Self::Bytes(b) => b.len() as u64,
        }
    }

    /// The file's size now, if it is smaller than it was when it was opened: another process
    /// truncated it or is rewriting it.
    fn shrank(&self) -> Option<u64> {
        match self {
            Self::File { file, len } => file.metadata().ok().map(|m| m.len()).filter(|now| now < len),
            Self::Bytes(_) => None,
        }
    }

    /// An error for a read that failed because the file shrank under it, naming both sizes.
    fn shrank_error(&self, path: &Path) -> Result<()> {
        match self.shrank() {
            Some(now) => bail!(
                "{}: the file shrank from {} to {now} bytes while it was read: another process truncated or is \
                 rewriting it; read it again once it is written",
                path.display(),
                self.len()
            ),
            None => Ok(()),
        }
    }

    /// Up to `buf.len()` bytes at `at`: fewer at the end of the file (or of what is left of it).
    fn read_some(&self, at: u64, buf: &mut [u8]) -> std::io::Result<usize> {
        match self {
            Self::File { file, .. } => {
                use std::os::unix::fs::FileExt;
                loop {
                    match file.read_at(buf, at) {
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                        r => return r,
                    }
                }
            }
            Self::Bytes(b) => {
                let start = usize::try_from(at).unwrap_or(usize::MAX).min(b.len());
                let n = buf.len().min(b.len() - start);
                buf[..n].copy_from_slice(&b[start..start + n]);
                Ok(n)
            }
        }
    }

    /// Exactly `n` bytes at `at`: an error if they lie outside the file as it was opened
    /// (checked before anything is allocated), or if the file has since shrunk.
    fn read_at(&self, at: u64, n: u64) -> std::io::Result<Vec<u8>> {
        use std::io::{Error, ErrorKind};
        if at.checked_add(n).is_none_or(|end| end > self.len()) {
            return Err(Error::new(
                ErrorKind::UnexpectedEof,
                format!("{n} bytes at byte {at} lie past the end of the file ({} bytes)", self.len()),
            ));
        }
        let mut b = vec![0u8; n as usize];
        let mut got = 0;
        while got < b.len() {
            match self.read_some(at + got as u64, &mut b[got..])? {
                0 => {
                    return Err(Error::new(
                        ErrorKind::UnexpectedEof,
                        format!(
                            "the file ends at byte {} where it held {} bytes: it shrank while it was read",
                            at + got as u64,
                            self.len()
                        ),
                    ));
                }
                k => got += k,
            }
        }
        Ok(b)
    }

    /// The summary section, through mcap's sans-IO summary reader: `Ok(None)` for a file
    /// without one.
    fn summary(&self) -> mcap::McapResult<Option<mcap::Summary>> {
        use mcap::sans_io::summary_reader::{SummaryReadEvent, SummaryReader, SummaryReaderOptions};
        let options = SummaryReaderOptions::default()
            .with_file_size(self.len())
            .with_record_length_limit(MAX_SUMMARY_BYTES as usize);
        let mut reader = SummaryReader::new_with_options(options);
        let mut pos = 0u64;
        while let Some(event) = reader.next_event() {
            match event? {
                SummaryReadEvent::ReadRequest(need) => {
                    let n = self.read_some(pos, reader.insert(need))?;
                    pos += n as u64;
                    reader.notify_read(n);
                }
                SummaryReadEvent::SeekRequest(to) => {
                    let target = match to {
                        std::io::SeekFrom::Start(x) => Some(x),
                        std::io::SeekFrom::End(x) => self.len().checked_add_signed(x),
                        std::io::SeekFrom::Current(x) => pos.checked_add_signed(x),
                    };
                    pos = target.ok_or(mcap::McapError::UnexpectedEof)?;
                    reader.notify_seeked(pos);
                }
            }
        }
        Ok(reader.finish())
    }

    /// The metadata record an index points at.
    fn metadata(&self, i: &mcap::records::MetadataIndex) -> Result<mcap::records::Metadata> {
        if i.length > MAX_SUMMARY_BYTES {
            bail!("its index gives it {} bytes", i.length);
        }
        let bytes = self.read_at(i.offset, i.length)?;
        match record_at(&bytes, 0).map(|(op, body)| mcap::read::parse_record(op, body)) {
            Some(Ok(mcap::records::Record::Metadata(m))) => Ok(m),
            Some(Err(e)) => bail!("{e}"),
            _ => bail!("it is not where its index says"),
        }
    }

    /// Every record after the start magic, in file order, as (its byte, its opcode, its
    /// body), up to the footer, the end of the file, or the first record that is damaged or
    /// runs past the end, which is reported in `warnings`. For a file without a readable
    /// summary only: it reads the whole file, a record at a time.
    fn records(
        &self,
        warnings: &mut Vec<String>,
        mut f: impl FnMut(u64, mcap::records::Record<'_>) -> Result<ControlFlow<()>>,
    ) -> Result<()> {
        let len = self.len();
        let mut pos = mcap::MAGIC.len() as u64;
        while pos < len {
            if len - pos < 9 {
                if len - pos != mcap::MAGIC.len() as u64 {
                    warnings.push(format!("the records end early: {} stray bytes at byte {pos}", len - pos));
                }
                break;
            }
            let head = match self.read_at(pos, 9) {
                Ok(h) => h,
                Err(e) => {
                    warnings.push(format!("the records end early: {e}"));
                    break;
                }
            };
            let n = u64::from_le_bytes(head[1..9].try_into().expect("8 bytes"));
            if n > MAX_RECORD || n > len - pos - 9 {
                // The closing magic can look like a record's start only at the very end.
                if len - pos != mcap::MAGIC.len() as u64 {
                    warnings.push(format!(
                        "the records end early: the record at byte {pos} says it holds {n} bytes, past the end of the file"
                    ));
                }
                break;
            }
            let body = match self.read_at(pos + 9, n) {
                Ok(b) => b,
                Err(e) => {
                    warnings.push(format!("the records end early: {e}"));
                    break;
                }
            };
            match mcap::read::parse_record(head[0], &body) {
                Ok(mcap::records::Record::Footer(_)) => break,
                Ok(rec) => {
                    if f(pos, rec)?.is_break() {
                        break;
                    }
                }
                Err(e) => {
                    warnings.push(format!("the records end early: the record at byte {pos} is damaged ({e})"));
                    break;
                }
            }
            pos += 9 + n;
        }
        Ok(())
    }
}

/// The metadata record `name` of a finished recording, read through its footer, its summary
/// section and the record alone: what `launch` prints at the end of a run, whatever the
/// recording's size (it used to read the whole file into memory, 908 MB for a 6000 s run).
/// `None` if the file has no summary section or no such record; an error for a file that is
/// not a finished MCAP recording.
pub fn summary_metadata(path: &Path, name: &str) -> Result<Option<BTreeMap<String, String>>> {
    let p = path.display();
    let source = Source::open(path)?;
    let summary = source.summary().map_err(|e| anyhow::anyhow!("{p}: not a finished MCAP recording ({e})"))?;
    let Some(summary) = summary else { return Ok(None) };
    let Some(i) = summary.metadata_indexes.iter().find(|m| m.name == name) else { return Ok(None) };
    let m = source.metadata(i).with_context(|| format!("{p}: its {name} record"))?;
    Ok(Some(m.metadata))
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
    source: Source,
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
        Self::from_source(Source::open(path)?, path)
    }

    /// A recording's bytes, read from `path` (named in its messages).
    pub fn from_bytes(bytes: Vec<u8>, path: &Path) -> Result<Self> {
        Self::from_source(Source::Bytes(bytes), path)
    }

    fn from_source(source: Source, path: &Path) -> Result<Self> {
        let magic = source.read_at(0, mcap::MAGIC.len() as u64).ok();
        if magic.as_deref() != Some(mcap::MAGIC) {
            bail!("{}: not an MCAP recording (it does not start with the MCAP magic bytes)", path.display());
        }
        let mut r = Self {
            path: path.to_path_buf(),
            source,
            summary: None,
            meta: BTreeMap::new(),
            end_meta: None,
            warnings: Vec::new(),
        };
        match r.source.summary() {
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
                match self.source.metadata(i) {
                    Ok(m) => found.push((m.name, m.metadata)),
                    Err(e) => self.warnings.push(format!("metadata record `{}` is damaged: {e:#}", i.name)),
                }
            }
        } else {
            // Damage is reported by the message pass.
            let mut ignored = Vec::new();
            let pass = self.source.records(&mut ignored, |_, rec| {
                if let mcap::records::Record::Metadata(m) = rec {
                    found.push((m.name, m.metadata));
                }
                Ok(ControlFlow::Continue(()))
            });
            if let Err(e) = pass {
                self.warnings.push(format!("cannot read the records: {e:#}"));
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

    /// The file's size in bytes, as it was when it was opened.
    pub fn size(&self) -> u64 {
        self.source.len()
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
                if c.chunk_length > MAX_RECORD {
                    warnings.push(format!("chunk at byte {at}: its index gives it {} bytes: skipped", c.chunk_length));
                    continue;
                }
                let bytes = match self.source.read_at(at, c.chunk_length) {
                    Ok(b) => b,
                    Err(e) => {
                        self.source.shrank_error(&self.path)?;
                        warnings.push(format!("chunk at byte {at} cannot be read ({e}): skipped"));
                        continue;
                    }
                };
                let Some((op, body)) = record_at(&bytes, 0) else {
                    warnings
                        .push(format!("chunk at byte {at}: the index points at a record that does not fit: skipped"));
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
        let mut ended = Vec::new();
        self.source.records(&mut ended, |at, rec| match rec {
            mcap::records::Record::Chunk { header, data } => {
                chunk(&header, &data, at, from, to, &mut topics, &mut warnings, &mut f)
            }
            rec => inner(rec, from, to, &mut topics, &mut f),
        })?;
        if !ended.is_empty() {
            self.source.shrank_error(&self.path)?;
        }
        warnings.extend(ended);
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
