//! Benchmark of the co-simulation: prints its figures, measured side by side in one run.
//!
//! `cargo bench --bench cosim` (after `cargo build --release`, which builds the nodes) times a
//! one-hour run of the default scenario in three forms, alternating them so that the shared
//! machine's noise falls on all alike:
//! - (a) `lashsim launch`: three processes over iceoryx2, with recording;
//! - (b) `lashsim simulate --out`: one process, with recording;
//! - (c) `lashsim simulate`: one process, no output;
//!
//! in rounds, and reports each run's wall and CPU seconds, the medians of the rounds' ratios
//! a/b and b/c, and the recording's size per simulated hour. Then, in
//! real-time mode, the one-way latency from the ship-motion node's publish to the trailer
//! node's receive (p50, p99), beside iceoryx2's own publish–subscribe latency between two
//! processes of this machine on the same payload: to a busy-polling subscriber, and to one
//! blocked on an event the publisher signals (as the trailer node waits in real-time mode),
//! all timed on CLOCK_MONOTONIC.

mod common;
use common::{median, percentiles, read_marks};

use std::process::Command;
use std::time::Instant;

fn exe() -> std::path::PathBuf {
    let me = std::env::current_exe().unwrap();
    // target/release/deps/cosim-… → target/release/lashsim
    me.parent().unwrap().parent().unwrap().join("lashsim")
}

/// CPU seconds (user + system) of this process's children that have ended, their own
/// children included (launch waits for its nodes).
fn children_cpu() -> f64 {
    lashsim_bus::cpu_seconds(libc::RUSAGE_CHILDREN)
}

/// Wall and CPU seconds of one run of lashsim.
fn time(args: &[&str]) -> (f64, f64) {
    let cpu = children_cpu();
    let t = Instant::now();
    let out = Command::new(exe()).args(args).output().expect("run lashsim");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    (t.elapsed().as_secs_f64(), children_cpu() - cpu)
}

const BASELINE_SAMPLES: u64 = 2000;

/// The baseline's subscriber process: receive by busy polling, or (`event`) block on an
/// iceoryx2 event listener until the publisher signals, as the trailer node does in
/// real-time mode; mark each arrival.
fn baseline_subscriber(run: &str, out: &str, event: bool) {
    use iceoryx2::prelude::*;
    let node = lashsim_bus::make_node::<ipc::Service>("baseline-sub").unwrap();
    let service = lashsim_bus::reliable::<ipc::Service, lashsim_messages::ShipMotionMsg>(&node, run, 1).unwrap();
    let sub = service.subscriber_builder().create().unwrap();
    let events = lashsim_bus::ship_event::<ipc::Service>(&node, run).unwrap();
    let listener = events.listener_builder().create().unwrap();
    let mut marks = String::new();
    let mut n = 0;
    while n < BASELINE_SAMPLES {
        if let Some(s) = sub.receive().unwrap() {
            marks += &format!("{} {}\n", s.step, lashsim_bus::monotonic_ns());
            n += 1;
        } else if event {
            let _ = listener.timed_wait(|_| (), std::time::Duration::from_millis(100));
        }
    }
    std::fs::write(out, marks).unwrap();
}

/// iceoryx2's own one-way latency between two processes at 100 Hz: this binary as the
/// subscriber process (busy polling, or blocked on an event the publisher signals after each
/// sample), a publisher here. Returns p50 and p99, µs.
fn baseline(dir: &std::path::Path, event: bool) -> (f64, f64) {
    use iceoryx2::prelude::*;
    let run = format!("benchbase{}{}", std::process::id(), if event { "e" } else { "p" });
    let marks = dir.join("baseline.timing");
    let mode = if event { "event" } else { "poll" };
    let mut child = Command::new(std::env::current_exe().unwrap())
        .args(["--baseline-sub", &run, marks.to_str().unwrap(), mode])
        .spawn()
        .unwrap();
    let node = lashsim_bus::make_node::<ipc::Service>("baseline-pub").unwrap();
    let mut outlet = lashsim_bus::Outlet::<ipc::Service, lashsim_messages::ShipMotionMsg>::new(&node, &run, 1).unwrap();
    let events = lashsim_bus::ship_event::<ipc::Service>(&node, &run).unwrap();
    let notifier = events.notifier_builder().create().unwrap();
    outlet.wait_for_subscribers(&node, 1, "the baseline subscriber").unwrap();
    let mut sent = std::collections::BTreeMap::new();
    let mut msg = lashsim_messages::ShipMotionMsg::new(0, &lashsim_seakeeping::ShipMotion::still(0.0));
    for k in 0..BASELINE_SAMPLES {
        std::thread::sleep(std::time::Duration::from_millis(10));
        msg.step = k;
        sent.insert(k, lashsim_bus::monotonic_ns());
        outlet.send(&msg).unwrap();
        if event {
            notifier.notify().unwrap();
        }
    }
    child.wait().unwrap();
    let got = read_marks(&marks);
    percentiles(sent.iter().filter_map(|(k, t)| got.get(k).map(|u| (*u as f64 - *t as f64) / 1e3)).collect())
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    if let Some(i) = args.iter().position(|a| a == "--baseline-sub") {
        baseline_subscriber(&args[i + 1], &args[i + 2], args[i + 3] == "event");
        return;
    }
    let dir = std::env::temp_dir().join(format!("lashsim-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (fa, fb) = (dir.join("a.mcap"), dir.join("b.mcap"));
    let hour = "solver.duration_s=3600";
    // Rounds of (a), (b), (c) back to back: the host's load drifts over minutes, so each
    // round's ratios compare runs made under the same load, and their medians are given.
    const ROUNDS: usize = 5;
    let mut rounds = Vec::new();
    for i in 0..ROUNDS {
        let run = format!("bench{}-{i}", std::process::id());
        // Each round writes over the last round's files (`--overwrite`: lashsim refuses to
        // replace a file without it).
        let a = time(&["launch", "--run", &run, "--set", hour, "--out", fa.to_str().unwrap(), "--overwrite"]);
        let b = time(&["simulate", "--set", hour, "--out", fb.to_str().unwrap(), "--overwrite"]);
        let c = time(&["simulate", "--set", hour]);
        rounds.push([a, b, c]);
    }
    // (wall, CPU) seconds of (a), (b) and (c) in a round.
    type Round = [(f64, f64); 3];
    let col = |f: &dyn Fn(&Round) -> f64| median(rounds.iter().map(f).collect());
    let size = std::fs::metadata(&fa).unwrap().len() as f64 / 1e6;
    println!("one simulated hour of the default scenario (0.01 s step, 360 000 steps), {ROUNDS} rounds:");
    println!("  round    (a) wall  cpu     (b) wall  cpu     (c) wall  cpu     a/b    b/c");
    for (i, [a, b, c]) in rounds.iter().enumerate() {
        println!(
            "  {i}       {:7.2} {:5.2}     {:7.2} {:5.2}     {:7.2} {:5.2}    {:5.2}  {:5.2}",
            a.0,
            a.1,
            b.0,
            b.1,
            c.0,
            c.1,
            a.0 / b.0,
            b.0 / c.0
        );
    }
    let forms = [
        "(a) launch, 3 processes over iceoryx2, recording",
        "(b) simulate --out, one process, recording",
        "(c) simulate, one process, no output",
    ];
    for (i, label) in forms.iter().enumerate() {
        println!("  {label:<50} {:7.2} s wall, {:5.2} s CPU", col(&|r| r[i].0), col(&|r| r[i].1));
    }
    println!(
        "  median of the rounds' ratios: a/b = {:.2}   b/c = {:.2}   (goals 1.2 and 1.3)",
        col(&|r| r[0].0 / r[1].0),
        col(&|r| r[1].0 / r[2].0)
    );
    println!("  recording: {size:.0} MB per simulated hour ({:.0} bytes per step, 4 channels)", size * 1e6 / 360_001.0);

    // Real-time latency of the co-simulation: 30 s at real time, 3001 samples.
    let (ship, trailer) = (dir.join("ship.timing"), dir.join("trailer.timing"));
    let run = format!("benchrt{}", std::process::id());
    let out = Command::new(exe())
        .args([
            "launch",
            "--run",
            &run,
            "--realtime",
            "1",
            "--set",
            "solver.duration_s=30",
            "--out",
            fb.to_str().unwrap(),
            "--overwrite",
        ])
        .env("LASHSIM_TIMING_SHIP", &ship)
        .env("LASHSIM_TIMING_TRAILER", &trailer)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (p, r) = (read_marks(&ship), read_marks(&trailer));
    let lat: Vec<f64> = p.iter().filter_map(|(k, t)| r.get(k).map(|u| (*u as f64 - *t as f64) / 1e3)).collect();
    let (p50, p99) = percentiles(lat);

    let (b50, b99) = baseline(&dir, false);
    let (e50, e99) = baseline(&dir, true);
    println!("real-time one-way latency, CLOCK_MONOTONIC across processes:");
    println!("  ship-motion publish -> trailer-dynamics receive (3001 samples)   p50 {p50:7.1} us   p99 {p99:7.1} us");
    println!(
        "  iceoryx2 publish -> busy-polling subscriber ({BASELINE_SAMPLES} samples)     p50 {b50:7.1} us   p99 {b99:7.1} us"
    );
    println!(
        "  iceoryx2 publish + event -> blocked subscriber ({BASELINE_SAMPLES} samples)  p50 {e50:7.1} us   p99 {e99:7.1} us"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
