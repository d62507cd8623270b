//! Batches handed to a worker thread over a bounded channel, and handed back empty for reuse:
//! the one mechanism behind `lashsim_recording::BackgroundRecorder` (the MCAP writer's thread)
//! and the trailer node's publishing thread. A full channel makes [`Handoff::send`] wait, so
//! a worker that falls behind slows its producer: backpressure, never loss.

use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use anyhow::{Result, anyhow};

/// The producer's end of a worker thread that takes batches `B` and ends with `R`.
pub struct Handoff<B, R> {
    full: Option<SyncSender<B>>,
    empty: Receiver<B>,
    thread: Option<JoinHandle<Result<R>>>,
    name: &'static str,
}

impl<B, R> std::fmt::Debug for Handoff<B, R> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Handoff").field("thread", &self.name).finish()
    }
}

impl<B: Send + 'static, R: Send + 'static> Handoff<B, R> {
    /// Start thread `name`. `work` gets the batches in order and a channel to give each back
    /// on once done with it (`try_send`; a full one drops it), and returns what the thread
    /// ends with, or the error that stopped it. `depth` batches may wait in the channel.
    pub fn spawn(
        name: &'static str,
        depth: usize,
        work: impl FnOnce(Receiver<B>, SyncSender<B>) -> Result<R> + Send + 'static,
    ) -> Result<Self> {
        let (full, batches) = sync_channel::<B>(depth);
        let (give_back, empty) = sync_channel::<B>(depth + 2);
        let thread = std::thread::Builder::new()
            .name(name.into())
            .spawn(move || work(batches, give_back))
            .map_err(|e| anyhow!("starting the {name} thread: {e}"))?;
        Ok(Self { full: Some(full), empty, thread: Some(thread), name })
    }

    /// A batch the worker gave back, if one is waiting.
    pub fn recycled(&self) -> Option<B> {
        self.empty.try_recv().ok()
    }

    /// Hand a batch over, waiting while the channel is full. If the worker has stopped, its
    /// error (or the fact that it stopped) is the result.
    pub fn send(&mut self, batch: B) -> Result<()> {
        if self.full.as_ref().is_some_and(|tx| tx.send(batch).is_ok()) {
            return Ok(());
        }
        self.finish_inner()?;
        Err(anyhow!("the {} thread stopped", self.name))
    }

    /// No more batches: wait for the worker and return what it ends with.
    pub fn finish(mut self) -> Result<R> {
        self.finish_inner()?.ok_or_else(|| anyhow!("the {} thread already stopped", self.name))
    }

    fn finish_inner(&mut self) -> Result<Option<R>> {
        self.full = None;
        match self.thread.take().map(|t| t.join()) {
            Some(Ok(r)) => r.map(Some),
            Some(Err(_)) => Err(anyhow!("the {} thread panicked", self.name)),
            None => Ok(None),
        }
    }
}

impl<B, R> Drop for Handoff<B, R> {
    /// Abandoned (an error on the producer's side): ask the worker to stop and wait for it, so
    /// that it never outlives the process's exit holding shared memory (an iceoryx2 node that
    /// is not dropped leaves its resources behind as a dead node).
    fn drop(&mut self) {
        if self.thread.is_some() {
            crate::request_stop();
            self.full = None;
            if let Some(t) = self.thread.take() {
                let _ = t.join();
            }
        }
    }
}
