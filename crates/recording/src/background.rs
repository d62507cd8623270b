//! Recording an in-process run to MCAP: the same channels and payloads as the co-simulation.

use std::fs::File;
use std::io::BufWriter;
use std::path::Path;

use crate::{Peaks, Recorder, RunInfo};
use anyhow::Result;
use lashsim_messages::{
    CdrWriter, Channel, LashingsMsg, ShipMotionMsg, SupportsMsg, Topic, TrailerEventMsg, TrailerStateMsg,
};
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
        scene: built
            .scene_rate_hz
            .map(|rate| crate::scene::SceneSpec::new(&built.model, built.step, rate, built.decimation)),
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
    /// Events: how many steps of `steps` come before each (at least its own), its step, time
    /// and where its payload ends in `bytes` (it starts where the payload before it ends).
    events: Vec<(usize, u64, f64, usize)>,
    /// The lashings' peaks over the batch.
    peaks: Peaks,
}

/// Whether step `k` is recorded: `decimation` keeps it, or events were seen in it (every event
/// is recorded, after its step).
fn recorded<E>(decimation: u64, k: u64, events: &[E]) -> bool {
    k.is_multiple_of(decimation.max(1)) || !events.is_empty()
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
                for (i, &(step, t, ends)) in batch.steps.iter().enumerate() {
                    let b = &batch.bytes;
                    let payloads =
                        [&b[start..ends[0]], &b[ends[0]..ends[1]], &b[ends[1]..ends[2]], &b[ends[2]..ends[3]]];
                    for (channel, payload) in payloads.iter().enumerate() {
                        rec.write_encoded(channel, step, t, payload).map_err(|e| failed(e.into(), step))?;
                    }
                    start = ends[3];
                    // The step's events, after its messages.
                    while let Some(&&(_, step, t, end)) = events.peek().filter(|e| e.0 == i + 1) {
                        rec.event_encoded(step, t, &batch.bytes[start..end]).map_err(|e| failed(e.into(), step))?;
                        start = end;
                        events.next();
                    }
                    rec.scene_encoded(step, payloads).map_err(|e| failed(e.into(), step))?;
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

    /// Queue step `k` of an in-process run, with the events seen in it: the step is recorded
    /// when `decimation` keeps it or it has events, and every event after its step.
    pub fn push(
        &mut self,
        decimation: u64,
        k: u64,
        ship: &ShipMotion,
        sim: &Simulator,
        out: &Outputs,
        events: &[lashsim_model::Event],
    ) -> Result<()> {
        if !recorded(decimation, k, events) {
            return Ok(());
        }
        // One set of messages, overwritten each step, as the trailer node does.
        let mut m = self.messages.take().unwrap_or_else(|| {
            Box::new((TrailerStateMsg::new(k, sim.state()), LashingsMsg::new(k, out), SupportsMsg::new(k, out)))
        });
        m.0.set(k, sim.state());
        m.1.set(k, out);
        m.2.set(k, out);
        let params = sim.model().params();
        let events: Vec<TrailerEventMsg> = events.iter().map(|e| TrailerEventMsg::new(k, e, params)).collect();
        let r = self.push_messages(decimation, &ShipMotionMsg::new(k, ship), &m.0, &m.1, &m.2, &events);
        self.messages = Some(m);
        r
    }

    /// Queue one step's four messages and the events seen in it, by the rule of
    /// [`BackgroundRecorder::push`].
    pub fn push_messages(
        &mut self,
        decimation: u64,
        ship: &ShipMotionMsg,
        state: &TrailerStateMsg,
        lashings: &LashingsMsg,
        supports: &SupportsMsg,
        events: &[TrailerEventMsg],
    ) -> Result<()> {
        if !recorded(decimation, ship.step, events) {
            return Ok(());
        }
        let ends = [self.encode(ship), self.encode(state), self.encode(lashings), self.encode(supports)];
        let b = &mut self.batch;
        b.steps.push((ship.step, ship.time(), ends));
        b.peaks.note(ship.time(), self.statistics_from, lashings.used().iter().map(|l| l.tension));
        for e in events {
            let end = self.encode_any(e);
            let b = &mut self.batch;
            b.events.push((b.steps.len(), e.step, e.t, end));
        }
        // A step and its events go in one batch.
        if self.batch.steps.len() == BATCH { self.send() } else { Ok(()) }
    }

    fn encode(&mut self, m: &impl Channel) -> usize {
        self.encode_any(m)
    }

    fn encode_any(&mut self, m: &impl lashsim_messages::Message) -> usize {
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

#[cfg(test)]
mod tests {
    use super::*;
    use lashsim_messages::Wire;

    /// Every event reaches the file, also one seen in the step that fills a batch: a step and
    /// its events go to the writer together (an event queued after its step's batch had gone
    /// was left in a batch with no steps, which `finish` did not send).
    #[test]
    fn an_event_in_the_step_that_fills_a_batch_is_recorded() {
        let path = std::env::temp_dir().join(format!("lashsim-background-{}.mcap", std::process::id()));
        let mut rec = start(&path, true, &[], &crate::tests::info()).unwrap();
        let (state, lashings, supports) =
            (<TrailerStateMsg as Wire>::ZERO, <LashingsMsg as Wire>::ZERO, <SupportsMsg as Wire>::ZERO);
        for k in 0..BATCH as u64 {
            let ship = ShipMotionMsg { step: k, t: k as f64 * 0.01, ..<ShipMotionMsg as Wire>::ZERO };
            let mut event = <TrailerEventMsg as Wire>::ZERO;
            (event.step, event.t) = (k, ship.t);
            let events = if k + 1 == BATCH as u64 { vec![event] } else { Vec::new() };
            rec.push_messages(1, &ship, &state, &lashings, &supports, &events).unwrap();
        }
        rec.finish(true).unwrap();
        let bytes = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        let topics: Vec<String> =
            mcap::MessageStream::new(&bytes).unwrap().map(|m| m.unwrap().channel.topic.clone()).collect();
        assert_eq!(topics.iter().filter(|t| t.ends_with("/ship/motion")).count(), BATCH);
        assert_eq!(topics.iter().filter(|t| t.ends_with("/trailer/events")).count(), 1, "the event is recorded");
        assert!(topics.last().unwrap().ends_with("/trailer/events"), "after its step");
    }
}
