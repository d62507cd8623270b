//! Benchmark of `lashsim replay`'s pacing: how closely a replay at `--speed 1` keeps the gaps
//! the recording has between its samples. It prints its figures; no test asserts them (a
//! loaded host stretches any gap), and `tests/e2e/replay.rs` holds the order and content.
//!
//! `cargo bench --bench replay` (after `cargo build --release`): records 4 s of the default
//! scenario, then, in rounds, replays its ship motion from 1 s to 3.5 s at real time to a
//! reliable subscriber that busy-polls, timing each arrival on CLOCK_MONOTONIC. For each round:
//! the median and the 99th percentile of |arrival gap − recorded gap| (the recorded gap is
//! 10 ms), and the replayed span against the recorded 2.5 s.

mod common;
use common::{median, percentiles};

use std::process::{Command, Stdio};
use std::time::Instant;

use iceoryx2::prelude::*;

fn exe() -> std::path::PathBuf {
    let me = std::env::current_exe().unwrap();
    // target/release/deps/replay-… → target/release/lashsim
    me.parent().unwrap().parent().unwrap().join("lashsim")
}

fn main() {
    let dir = std::env::temp_dir().join(format!("lashsim-bench-replay-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("pace.mcap");
    let out = Command::new(exe()).args(["simulate", "--duration", "4", "--out"]).arg(&file).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let rounds = 5;
    let (mut medians, mut tails) = (Vec::new(), Vec::new());
    println!("replay --speed 1, ship motion from 1 s to 3.5 s (251 samples, 10 ms apart), {rounds} rounds");
    for round in 0..rounds {
        let run = format!("bench-replay-{}-{round}", std::process::id());
        let node = lashsim_bus::make_node::<ipc::Service>("bench-replay").unwrap();
        let service = lashsim_bus::reliable::<ipc::Service, lashsim_messages::ShipMotionMsg>(&node, &run, 1).unwrap();
        let sub = service.subscriber_builder().buffer_size(lashsim_bus::BUFFER).create().unwrap();
        lashsim_bus::connect(&sub);
        let mut replay = Command::new(exe())
            .args([
                "replay",
                "--speed",
                "1",
                "--topics",
                "ship/motion",
                "--subscribers",
                "1",
                "--from",
                "1",
                "--to",
                "3.5",
            ])
            .args(["--run", &run])
            .arg(&file)
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut arrivals: Vec<(f64, Instant)> = Vec::new();
        let give_up = Instant::now() + std::time::Duration::from_secs(60);
        while arrivals.len() < 251 && Instant::now() < give_up {
            match sub.receive().unwrap() {
                Some(s) => arrivals.push((s.t, Instant::now())),
                None => std::hint::spin_loop(),
            }
        }
        drop(sub);
        drop(service);
        let status = replay.wait().unwrap();
        assert!(status.success() && arrivals.len() == 251, "round {round}: {} samples", arrivals.len());
        let errors: Vec<f64> = arrivals
            .windows(2)
            .map(|w| ((w[1].1.duration_since(w[0].1).as_secs_f64()) - (w[1].0 - w[0].0)).abs())
            .collect();
        let (p50, p99) = percentiles(errors);
        let span = arrivals[250].1.duration_since(arrivals[0].1).as_secs_f64();
        println!(
            "round {round}: gap error p50 {:6.1} us, p99 {:7.1} us; 2.5 s replayed in {span:.4} s",
            p50 * 1e6,
            p99 * 1e6
        );
        medians.push(p50);
        tails.push(p99);
    }
    println!("median over rounds: gap error p50 {:.1} us, p99 {:.1} us", median(medians) * 1e6, median(tails) * 1e6);
    let _ = std::fs::remove_dir_all(&dir);
}
