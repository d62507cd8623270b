//! Recording an in-process run to MCAP: the same channels and payloads as the co-simulation.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use crate::{Peaks, Recorder, RunInfo};
use anyhow::Result;
use lashsim_messages::{CdrWriter, Channel, LashingsMsg, ShipMotionMsg, SupportsMsg, Topic, TrailerStateMsg};
use lashsim_model::{Outputs, Simulator};
use lashsim_scenario::Built;
use lashsim_seakeeping::ShipMotion;

use lashsim_bus::handoff::Handoff;

/// lashsim's version and git revision, for recordings.
pub fn version() -> (String, String) {
    (env!("CARGO_PKG_VERSION").to_string(), env!("LASHSIM_GIT_REVISION").to_string())
}

/// What a recording of `built` says about its run.
pub fn run_info(
    built: &Built,
    run_id: &str,
    scenario_name: &str,
    scenario_text: &str,
    overrides: &[String],
) -> RunInfo {
    let (version, git_revision) = version();
    RunInfo {
        overrides: overrides.to_vec(),
        run_id: run_id.to_string(),
        scenario_name: scenario_name.to_string(),
        scenario_text: scenario_text.to_string(),
        lashing_ids: built.model.params().lashings.iter().map(|l| l.id.clone()).collect(),
        version,
        git_revision,
        statistics_from_s: built.statistics.from_s,
        statistics_reason: built.statistics.reason.clone(),
        description: Some(lashsim_messages::RunDescriptionMsg::new(
            run_id,
            scenario_name,
            env!("CARGO_PKG_VERSION"),
            built.step,
            &built.model,
        )),
    }
}

/// Create the recording `path` (and its directory) by the rules of [`crate::output`]: an
/// existing recording is replaced only with `overwrite`, never one of `inputs`, never one
/// that another lashsim process is writing; the file stays locked while it is written.
pub fn create(path: &Path, overwrite: bool, inputs: &[&Path]) -> Result<BufWriter<File>> {
    crate::output::create_buffered(path, "recording", overwrite, inputs)
}

/// Create the recording `path` as [`create`] does, write its header (`info`), and start its
/// writer thread: the one way every command and node starts a recording. Every error names
/// the file.
pub fn start(path: &Path, overwrite: bool, inputs: &[&Path], info: &RunInfo) -> Result<BackgroundRecorder> {
    let w = create(path, overwrite, inputs)?;
    let rec = Recorder::new(w, info)
        .map_err(|e| anyhow::Error::from(e).context(format!("{}: writing the recording's header", path.display())))?;
    BackgroundRecorder::spawn(rec, path)
}

/// Let the thread that runs the dynamics go first: the writer has its queue as slack, and
/// on a machine with fewer free cores than busy threads it should be the one to wait.
fn lower_priority() {
    #[allow(unsafe_code)]
    // SAFETY: gettid and setpriority take plain integers and touch no memory of ours.
    unsafe {
        let tid = libc::gettid();
        let _ = libc::setpriority(libc::PRIO_PROCESS, tid as libc::id_t, 5);
    }
}

/// Steps handed to the writer thread at a time.
const BATCH: usize = 250;

/// Encoded steps on their way to the writer thread.
#[derive(Debug, Default)]
struct Batch {
    /// The CDR payloads, back to back.
    bytes: Vec<u8>,
    /// Per step: its index, time, and where each channel's payload ends in `bytes`.
    steps: Vec<(u64, f64, [usize; 4])>,
    /// Events: how many steps of `steps` come before each, its step, time and where its
    /// payload ends in `bytes` (it starts where the step before it ends).
    events: Vec<(usize, u64, f64, usize)>,
    /// The lashings' peaks over the batch.
    peaks: Peaks,
}

/// A [`Recorder`] on a thread of its own, so that the MCAP writer and zstd run beside the
/// dynamics instead of after each step. The caller's thread encodes each step's messages
/// (which balances the two threads); they go over in batches through a bounded channel, so
/// that when the writer falls behind, [`BackgroundRecorder::push`] waits: backpressure,
/// never loss.
pub struct BackgroundRecorder {
    batch: Batch,
    cdr: CdrWriter,
    messages: Option<Box<(TrailerStateMsg, LashingsMsg, SupportsMsg)>>,
    statistics_from: f64,
    writer: Handoff<Batch, Recorder<BufWriter<File>>>,
}

impl std::fmt::Debug for BackgroundRecorder {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("BackgroundRecorder").field("pending", &self.batch.steps.len()).finish()
    }
}

impl BackgroundRecorder {
    /// Start the writer thread for the recording at `path` (named in its errors).
    pub fn spawn(mut rec: Recorder<BufWriter<File>>, path: &Path) -> Result<Self> {
        let path = path.to_path_buf();
        let statistics_from = rec.statistics_from();
        let writer = Handoff::<Batch, _>::spawn("recorder", 4, move |batches, give_back| {
            lower_priority();
            let failed = |e: anyhow::Error, step: u64| {
                e.context(format!(
                    "{}: writing the recording at step {step}; the file is readable up to its last complete chunk",
                    path.display()
                ))
            };
            for mut batch in batches {
                let mut start = 0;
                let mut events = batch.events.iter().peekable();
                // Events of the last step of the batch before (queued after it was sent).
                while let Some(&&(_, step, t, end)) = events.peek().filter(|e| e.0 == 0) {
                    rec.event_encoded(step, t, &batch.bytes[start..end]).map_err(|e| failed(e.into(), step))?;
                    start = end;
                    events.next();
                }
                for (i, &(step, t, ends)) in batch.steps.iter().enumerate() {
                    for (channel, end) in ends.into_iter().enumerate() {
                        rec.write_encoded(channel, step, t, &batch.bytes[start..end])
                            .map_err(|e| failed(e.into(), step))?;
                        start = end;
                    }
                    // The step's events, after its messages.
                    while let Some(&&(_, step, t, end)) = events.peek().filter(|e| e.0 == i + 1) {
                        rec.event_encoded(step, t, &batch.bytes[start..end]).map_err(|e| failed(e.into(), step))?;
                        start = end;
                        events.next();
                    }
                    rec.end_step(step).map_err(|e| failed(e.into(), step))?;
                }
                rec.merge_peaks(&batch.peaks);
                batch.bytes.clear();
                batch.steps.clear();
                batch.events.clear();
                batch.peaks.clear();
                let _ = give_back.try_send(batch);
            }
            Ok(rec)
        })?;
        Ok(Self { batch: Batch::default(), cdr: CdrWriter::new(), messages: None, statistics_from, writer })
    }

    /// Queue step `k` of an in-process run.
    pub fn push(&mut self, k: u64, ship: &ShipMotion, sim: &Simulator, out: &Outputs) -> Result<()> {
        // One set of messages, overwritten each step, as the trailer node does.
        let mut m = self.messages.take().unwrap_or_else(|| {
            Box::new((TrailerStateMsg::new(k, sim.state()), LashingsMsg::new(k, out), SupportsMsg::new(k, out)))
        });
        m.0.set(k, sim.state());
        m.1.set(k, out);
        m.2.set(k, out);
        let r = self.push_messages(&ShipMotionMsg::new(k, ship), &m.0, &m.1, &m.2);
        self.messages = Some(m);
        r
    }

    /// Queue an event seen in the step queued last (by [`BackgroundRecorder::push`]).
    pub fn push_event(&mut self, e: &lashsim_messages::TrailerEventMsg) {
        self.cdr.clear();
        lashsim_messages::Message::write_cdr(e, &mut self.cdr);
        self.batch.bytes.extend_from_slice(self.cdr.as_bytes());
        let b = &mut self.batch;
        b.events.push((b.steps.len(), e.step, e.t, b.bytes.len()));
    }

    /// Queue one step's four messages.
    pub fn push_messages(
        &mut self,
        ship: &ShipMotionMsg,
        state: &TrailerStateMsg,
        lashings: &LashingsMsg,
        supports: &SupportsMsg,
    ) -> Result<()> {
        let ends = [self.encode(ship), self.encode(state), self.encode(lashings), self.encode(supports)];
        let b = &mut self.batch;
        b.steps.push((ship.step, ship.time(), ends));
        b.peaks.note(ship.time(), self.statistics_from, lashings.used().iter().map(|l| l.tension));
        if b.steps.len() == BATCH { self.send() } else { Ok(()) }
    }

    fn encode(&mut self, m: &impl Channel) -> usize {
        self.cdr.clear();
        m.write_cdr(&mut self.cdr);
        self.batch.bytes.extend_from_slice(self.cdr.as_bytes());
        self.batch.bytes.len()
    }

    fn send(&mut self) -> Result<()> {
        let next = self.writer.recycled().unwrap_or_default();
        let batch = std::mem::replace(&mut self.batch, next);
        self.writer.send(batch)
    }

    /// Write what is queued, the summary and the MCAP summary section.
    pub fn finish(mut self, completed: bool) -> Result<()> {
        if !self.batch.steps.is_empty() {
            self.send()?;
        }
        self.writer.finish()?.finish(completed)?;
        Ok(())
    }
}
