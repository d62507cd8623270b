//! Benchmark of `lashsim sweep`: prints its figures, measured side by side in one run.
//!
//! `cargo bench --bench sweep` (after `cargo build --release`) runs the paper's study (b)
//! (`sweeps/beam-period.toml`: 21 cases of 300 s) with one worker and with two, alternated
//! three times so that the shared machine's noise falls on both alike, and reports cases per
//! minute, the speed-up from one worker to two, and the cost of one simulated hour per case.

use std::path::Path;
use std::process::Command;
use std::time::Instant;

fn exe() -> std::path::PathBuf {
    let me = std::env::current_exe().unwrap();
    me.parent().unwrap().parent().unwrap().join("lashsim")
}

fn sweep(workers: usize, out: &Path) -> f64 {
    let file = Path::new(env!("CARGO_MANIFEST_DIR")).join("sweeps/beam-period.toml");
    let t = Instant::now();
    let o = Command::new(exe())
        .arg("sweep")
        .arg(&file)
        .args(["--fresh", "--workers", &workers.to_string(), "--out"])
        .arg(out)
        .output()
        .expect("run lashsim");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    t.elapsed().as_secs_f64()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

fn main() {
    let out = std::env::temp_dir().join(format!("lashsim-bench-sweep-{}", std::process::id()));
    let (mut one, mut two) = (Vec::new(), Vec::new());
    sweep(2, &out); // warm the file cache
    for _ in 0..3 {
        one.push(sweep(1, &out));
        two.push(sweep(2, &out));
    }
    let (t1, t2) = (median(one), median(two));
    let cases = 21.0;
    let simulated_h = cases * 300.0 / 3600.0;
    println!("study (b): 21 cases of 300 s simulated (beam seas, T = 6 to 16 s), median of 3:");
    println!("  1 worker   {t1:6.2} s   {:6.0} cases per minute", cases * 60.0 / t1);
    println!("  2 workers  {t2:6.2} s   {:6.0} cases per minute", cases * 60.0 / t2);
    println!("  speed-up 1 -> 2 workers: {:.2}", t1 / t2);
    println!("  one simulated hour per case costs {:.2} s of one worker", t1 / simulated_h);
    let _ = std::fs::remove_dir_all(&out);
}
