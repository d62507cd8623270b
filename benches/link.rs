//! Benchmark of a run linked across two shared-memory domains over zenoh, beside the same run
//! over local IPC: prints its figures, measured side by side in one run.
//!
//! `cargo bench --bench link` (after `cargo build --release`) runs, in alternating rounds so
//! that the shared machine's noise falls on both alike:
//! - (l) `lashsim launch`: the three nodes in one domain, over iceoryx2 (local IPC);
//! - (z) the ship-motion node in domain A, the trailer-dynamics node and the recorder in
//!   domain B (two iceoryx2 roots), linked over zenoh on 127.0.0.1 (`launch --nodes`);
//!
//! a full-speed run of the default scenario (`DURATION` simulated seconds), and reports each
//! round's wall seconds and their ratio z/l (goal: within 3×). Then, at real time, the one-way
//! latency from the ship-motion node's publish to the trailer node's receive, p50 and p99,
//! for both (goal for the linked run: p99 under 2 ms), on CLOCK_MONOTONIC, one clock for
//! every process of the machine.

mod common;
use common::{median, percentiles, read_marks};

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Instant;

const DURATION: &str = "solver.duration_s=1200";
/// Rounds at full speed (`LASHSIM_BENCH_ROUNDS` to change: 0 measures the latency only).
fn rounds() -> usize {
    std::env::var("LASHSIM_BENCH_ROUNDS").ok().and_then(|s| s.parse().ok()).unwrap_or(3)
}

fn exe() -> PathBuf {
    let me = std::env::current_exe().unwrap();
    // target/release/deps/link-… → target/release/lashsim
    me.parent().unwrap().parent().unwrap().join("lashsim")
}

fn domain(dir: &Path, tag: &str) -> PathBuf {
    let root = dir.join(tag);
    std::fs::create_dir_all(&root).unwrap();
    let file = dir.join(format!("{tag}.toml"));
    std::fs::write(&file, format!("[global]\nroot-path = \"{}/\"\n", root.display())).unwrap();
    file
}

fn port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}

/// The local run: wall seconds.
fn local(run: &str, out: &Path, extra: &[&str], timing: &[(&str, &Path)]) -> f64 {
    let t = Instant::now();
    let mut c = Command::new(exe());
    c.args(["launch", "--run", run, "--set", DURATION]).args(extra).arg("--out").arg(out).arg("--overwrite");
    for (k, v) in timing {
        c.env(k, v);
    }
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    t.elapsed().as_secs_f64()
}

/// The linked run: wall seconds from the start of both halves to the end of both.
fn linked(dir: &Path, run: &str, out: &Path, extra: &[&str], timing: &[(&str, &Path)]) -> f64 {
    let (a, b) = (domain(dir, "A"), domain(dir, "B"));
    let p = port();
    let t = Instant::now();
    let mut ship = Command::new(exe());
    ship.env("LASHSIM_ICEORYX2_CONFIG", &a)
        .args(["launch", "--run", run, "--nodes", "ship", "--listen", &format!("tcp/127.0.0.1:{p}"), "--set", DURATION])
        .args(extra)
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    let mut trailer = Command::new(exe());
    trailer
        .env("LASHSIM_ICEORYX2_CONFIG", &b)
        .args(["launch", "--run", run, "--nodes", "trailer,recorder", "--connect", &format!("tcp/127.0.0.1:{p}")])
        .args(["--set", DURATION])
        .args(extra)
        .arg("--out")
        .arg(out)
        .arg("--overwrite")
        .stdout(Stdio::null())
        .stderr(Stdio::piped());
    for (k, v) in timing {
        ship.env(k, v);
        trailer.env(k, v);
    }
    let (s, r) = (ship.spawn().unwrap(), trailer.spawn().unwrap());
    let (s, r) = (s.wait_with_output().unwrap(), r.wait_with_output().unwrap());
    assert!(s.status.success(), "{}", String::from_utf8_lossy(&s.stderr));
    assert!(r.status.success(), "{}", String::from_utf8_lossy(&r.stderr));
    t.elapsed().as_secs_f64()
}

fn latency(ship: &Path, trailer: &Path) -> (f64, f64, usize) {
    let (p, r) = (read_marks(ship), read_marks(trailer));
    let lat: Vec<f64> = p.iter().filter_map(|(k, t)| r.get(k).map(|u| (*u as f64 - *t as f64) / 1e3)).collect();
    let n = lat.len();
    let (a, b) = percentiles(lat);
    (a, b, n)
}

fn main() {
    if std::env::args().any(|a| a == "--list") {
        return;
    }
    let dir = std::env::temp_dir().join(format!("lashsim-bench-link-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("run.mcap");
    let n = rounds();
    let mut rounds = Vec::new();
    for i in 0..n {
        let l = local(&format!("benchl{}-{i}", std::process::id()), &out, &[], &[]);
        let z = linked(&dir, &format!("benchz{}-{i}", std::process::id()), &out, &[], &[]);
        rounds.push((l, z));
    }
    if !rounds.is_empty() {
        println!("full speed, the default scenario, {DURATION} ({} rounds):", rounds.len());
        println!("  round   (l) local IPC   (z) linked over zenoh   z/l");
        for (i, (l, z)) in rounds.iter().enumerate() {
            println!("  {i}       {l:7.2} s       {z:7.2} s               {:5.2}", z / l);
        }
        println!(
            "  medians: local {:.2} s, linked {:.2} s; median of the rounds' ratios z/l = {:.2} (goal: within 3)",
            median(rounds.iter().map(|r| r.0).collect()),
            median(rounds.iter().map(|r| r.1).collect()),
            median(rounds.iter().map(|r| r.1 / r.0).collect())
        );
    }

    // Real time: 30 s, 3001 samples each.
    let rt = ["--realtime", "1", "--set", "solver.duration_s=30"];
    let (ls, lt) = (dir.join("l.ship"), dir.join("l.trailer"));
    local(
        &format!("benchlrt{}", std::process::id()),
        &out,
        &rt,
        &[("LASHSIM_TIMING_SHIP", &ls), ("LASHSIM_TIMING_TRAILER", &lt)],
    );
    let (zs, zt) = (dir.join("z.ship"), dir.join("z.trailer"));
    linked(
        &dir,
        &format!("benchzrt{}", std::process::id()),
        &out,
        &rt,
        &[("LASHSIM_TIMING_SHIP", &zs), ("LASHSIM_TIMING_TRAILER", &zt)],
    );
    let (l50, l99, ln) = latency(&ls, &lt);
    let (z50, z99, zn) = latency(&zs, &zt);
    println!("real-time one-way latency, ship-motion publish -> trailer-dynamics receive, CLOCK_MONOTONIC:");
    println!("  (l) local IPC ({ln} samples)              p50 {l50:7.1} us   p99 {l99:7.1} us");
    println!(
        "  (z) linked over zenoh ({zn} samples)      p50 {z50:7.1} us   p99 {z99:7.1} us   (goal: p99 under 2000 us)"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
