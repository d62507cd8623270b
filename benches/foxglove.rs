//! Benchmark of the live Foxglove server: what `launch --foxglove` costs the run, measured side
//! by side in one run.
//!
//! `cargo bench --bench foxglove` (after `cargo build --release`, and `npm ci --prefix
//! tests/node` for the client) alternates, in rounds so that the shared machine's noise falls
//! on all alike:
//! - (a) `lashsim launch`;
//! - (b) `lashsim launch --foxglove`, no client connected;
//! - (c) `lashsim launch --foxglove` with one client connected for the whole run: the Node
//!   client of `tests/node/client.mjs`, subscribed to every channel and decoding every message;
//!
//! at full speed (the default scenario, half an hour simulated: the ratio of wall times b/a
//! and c/a), and in real time (20 s simulated at 1×: the wall time is the clock's, so the
//! cost is the CPU the run's processes use, c/a and b/a of CPU seconds, the client's own CPU
//! reported beside it). The goals (issue 19): b/a within 1.05 at full speed, c/a within 1.2.

use std::io::BufRead as _;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn exe() -> std::path::PathBuf {
    let me = std::env::current_exe().unwrap();
    me.parent().unwrap().parent().unwrap().join("lashsim")
}

fn children_cpu() -> f64 {
    lashsim_bus::cpu_seconds(libc::RUSAGE_CHILDREN)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// One launch: wall and CPU seconds of launch and its nodes; with `client`, the client's CPU
/// seconds too. The launcher prints the server's address before it starts a node, and the
/// client is started on it then: it is connected within a fraction of a second of the start.
fn launch(args: &[&str], serve: bool, client: bool, run: &str) -> (f64, f64, f64) {
    let cpu0 = children_cpu();
    let t = Instant::now();
    let mut cmd = Command::new(exe());
    cmd.arg("launch").args(args).args(["--run", run]);
    if serve {
        cmd.args(["--foxglove", "127.0.0.1:0"]);
    }
    let mut child = cmd.stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
    let err = std::io::BufReader::new(child.stderr.take().unwrap());
    let mut lines = err.lines();
    let mut node = None;
    if serve {
        let url = loop {
            let line = lines.next().expect("launch prints the address").unwrap();
            if let Some(at) = line.find("ws://") {
                break line[at..].split_whitespace().next().unwrap().to_string();
            }
        };
        if client {
            let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/node");
            node = Some(
                Command::new("node")
                    .arg(dir.join("client.mjs"))
                    .args([&url, run, "0", "all"])
                    .current_dir(&dir)
                    .stdout(Stdio::null())
                    .spawn()
                    .expect("node and tests/node (npm ci --prefix tests/node)"),
            );
        }
    }
    let rest: Vec<String> = lines.map_while(Result::ok).collect();
    let status = child.wait().unwrap();
    assert!(status.success(), "{}", rest.join("\n"));
    let wall = t.elapsed().as_secs_f64();
    let cpu = children_cpu() - cpu0;
    let mut client_cpu = 0.0;
    if let Some(mut n) = node {
        if serve && client {
            assert!(rest.iter().any(|l| l.contains("to at most 1 client(s)")), "the client never connected: {rest:?}");
        }
        let before = children_cpu();
        let _ = n.kill();
        let _ = n.wait();
        client_cpu = children_cpu() - before;
    }
    (wall, cpu, client_cpu)
}

fn main() {
    let dir = std::env::temp_dir().join(format!("lashsim-bench-foxglove-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let out = dir.join("run.mcap");
    let out = out.to_str().unwrap();
    let pid = std::process::id();

    const ROUNDS: usize = 7;
    let full = ["--set", "solver.duration_s=1800", "--overwrite", "--out", out];
    let mut rows = Vec::new();
    for i in 0..ROUNDS {
        let a = launch(&full, false, false, &format!("fxa{pid}-{i}"));
        let b = launch(&full, true, false, &format!("fxb{pid}-{i}"));
        let c = launch(&full, true, true, &format!("fxc{pid}-{i}"));
        rows.push([a, b, c]);
    }
    println!("full speed: the default scenario, 1800 s simulated (180 000 steps), {ROUNDS} rounds:");
    println!("  round  (a) launch wall  (b) server wall  (c) + client wall  b/a    c/a   client cpu");
    for (i, [a, b, c]) in rows.iter().enumerate() {
        println!(
            "  {i:>5}  {:>14.2}  {:>15.2}  {:>17.2}  {:>5.3}  {:>5.3}  {:>9.2}",
            a.0,
            b.0,
            c.0,
            b.0 / a.0,
            c.0 / a.0,
            c.2
        );
    }
    let ba = median(rows.iter().map(|[a, b, _]| b.0 / a.0).collect());
    let ca = median(rows.iter().map(|[a, _, c]| c.0 / a.0).collect());
    println!("  median of the rounds' ratios: b/a {ba:.3} (goal ≤ 1.05), c/a {ca:.3} (goal ≤ 1.2)");

    const RT_ROUNDS: usize = 3;
    let realtime = ["--realtime", "1", "--set", "solver.duration_s=20", "--overwrite", "--out", out];
    let mut rows = Vec::new();
    for i in 0..RT_ROUNDS {
        let a = launch(&realtime, false, false, &format!("fxra{pid}-{i}"));
        let b = launch(&realtime, true, false, &format!("fxrb{pid}-{i}"));
        let c = launch(&realtime, true, true, &format!("fxrc{pid}-{i}"));
        rows.push([a, b, c]);
    }
    println!();
    println!("real time: 20 s simulated at 1x, {RT_ROUNDS} rounds; CPU seconds of launch and its nodes:");
    println!("  round  (a) cpu  (b) cpu  (c) cpu   b/a    c/a   (c) wall  client cpu");
    for (i, [a, b, c]) in rows.iter().enumerate() {
        println!(
            "  {i:>5}  {:>7.2}  {:>7.2}  {:>7.2}  {:>5.3}  {:>5.3}  {:>8.2}  {:>9.2}",
            a.1,
            b.1,
            c.1,
            b.1 / a.1,
            c.1 / a.1,
            c.0,
            c.2
        );
    }
    let ba = median(rows.iter().map(|[a, b, _]| b.1 / a.1).collect());
    let ca = median(rows.iter().map(|[a, _, c]| c.1 / a.1).collect());
    println!("  median of the rounds' CPU ratios: b/a {ba:.3}, c/a {ca:.3}");
    std::thread::sleep(Duration::from_millis(10));
    let _ = std::fs::remove_dir_all(&dir);
}
