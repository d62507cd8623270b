//! lashsim's runtime on the shared-memory bus, shared by every node and by the commands that
//! watch a run. Generic over the iceoryx2 service type, so that tests can run the node loops
//! in one process (`local::Service`) as well as across processes (`ipc::Service`).
//!
//! # Services
//! Under a run id: `lashsim/<run>/ship/motion`, `.../trailer/state`, `.../trailer/lashings`,
//! `.../trailer/supports` ([`lashsim_messages::CHANNELS`]). These are **reliable**: no
//! overflow, and publishers retry until delivered, so the trailer node and the recorder never
//! lose a sample and a slow recorder slows the run. Each also has a **live** copy,
//! `lashsim/<run>/live/...`, with safe overflow: monitors subscribe there, lossy, and can
//! neither slow the run nor take samples from the recorder. The run's events,
//! `lashsim/<run>/trailer/events`, are reliable too, one message per event, each sent before
//! the state of the step it was seen in; a run whose cargo is lost ends at that step. The
//! run's description, `lashsim/<run>/run/description`, is latched ([`Description`]).
//!
//! # Start and end
//! A publisher waits until its expected subscribers are connected before its first sample,
//! and after its last sample until they have gone, so that nothing is sent to nobody and
//! nothing queued is dropped. Every node stops cleanly on SIGINT, SIGTERM or SIGHUP; the
//! recorder then finishes its file with `completed = false`.
//!
//! | module | what |
//! | --- | --- |
//! | `stop` | the stop flag, signals, the launcher's death, foreign peers |
//! | `services` | names, quality of service, [`Outlet`], [`receive`], [`Arrivals`], [`Description`] |
//! | `runs` | run ids, [`RunLock`], dead nodes, [`make_node`] |
//! | [`handoff`] | batches to a worker thread with backpressure |
//! | [`timing`] | clocks for the benchmarks |
//! | [`node`] | the arguments every node binary takes and its `main` |
//! | [`error`] | iceoryx2's errors in words |

pub mod error;
pub mod handoff;
pub mod node;
mod runs;
mod services;
mod stop;
pub mod timing;

pub use runs::*;
pub use services::*;
pub use stop::*;
pub use timing::*;
