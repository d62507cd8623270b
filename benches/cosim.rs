//! Benchmark of the co-simulation: prints its figures, measured side by side in one run.
//!
//! `cargo bench --bench cosim` (after `cargo build --release`, which builds the nodes) times a
//! one-hour run of the default scenario in three forms, alternating them so that the shared
//! machine's noise falls on all alike:
//! - (a) `lashsim launch`: three processes over iceoryx2, with recording;
//! - (b) `lashsim simulate --out`: one process, with recording;
//! - (c) `lashsim simulate`: one process, no output;
//!
//! and reports the ratios a/b and b/c and the recording's size per simulated hour.

use std::process::Command;
use std::time::Instant;

fn exe() -> std::path::PathBuf {
    let me = std::env::current_exe().unwrap();
    // target/release/deps/cosim-… → target/release/lashsim
    me.parent().unwrap().parent().unwrap().join("lashsim")
}

fn time(args: &[&str]) -> f64 {
    let t = Instant::now();
    let out = Command::new(exe()).args(args).output().expect("run lashsim");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    t.elapsed().as_secs_f64()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let dir = std::env::temp_dir().join(format!("lashsim-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let (fa, fb) = (dir.join("a.mcap"), dir.join("b.mcap"));
    let hour = "solver.duration_s=3600";
    let (mut a, mut b, mut c) = (Vec::new(), Vec::new(), Vec::new());
    for i in 0..3 {
        let run = format!("bench{}-{i}", std::process::id());
        a.push(time(&["launch", "--run", &run, "--set", hour, "--out", fa.to_str().unwrap()]));
        b.push(time(&["simulate", "--set", hour, "--out", fb.to_str().unwrap()]));
        c.push(time(&["simulate", "--set", hour]));
    }
    let (a, b, c) = (median(a), median(b), median(c));
    let size = std::fs::metadata(&fa).unwrap().len() as f64 / 1e6;
    println!("one simulated hour of the default scenario (0.01 s step, 360 000 steps), median of 3:");
    println!("  (a) launch, 3 processes over iceoryx2, recording   {a:7.2} s");
    println!("  (b) simulate --out, one process, recording         {b:7.2} s");
    println!("  (c) simulate, one process, no output               {c:7.2} s");
    println!("  a/b = {:.2}   b/c = {:.2}", a / b, b / c);
    println!("  recording: {size:.0} MB per simulated hour ({:.0} bytes per step, 4 channels)", size * 1e6 / 360_001.0);
    let _ = std::fs::remove_dir_all(&dir);
}
