//! Benchmark of the recording writer: prints its figures, the zstd levels side by side.
//!
//! `cargo bench --bench recording` writes one simulated hour of the default scenario (the
//! payloads of `recordings/paper-sample.mcap`, 30 s, written 120 times over with their steps
//! and times moved on) through [`lashsim_recording::Recorder`] to a file, at zstd level 1
//! and at the fast levels, in alternated rounds. It prints the writer's CPU seconds (this
//! thread's, from getrusage) and the file's size per simulated hour, for each level, with
//! the 3D scene drawn as a recording draws it (`output.scene`, 10 Hz) and without it.

use std::time::Instant;

use lashsim_recording::{Recorder, RunInfo, ZSTD_LEVEL};

/// CPU seconds (user + system) of the calling thread so far.
fn thread_cpu() -> f64 {
    lashsim_bus::cpu_seconds(libc::RUSAGE_THREAD)
}

fn main() {
    let sample = concat!(env!("CARGO_MANIFEST_DIR"), "/recordings/paper-sample.mcap");
    let rec = lashsim_recording::read::Recording::open(std::path::Path::new(sample)).expect("the sample recording");
    let mut msgs: Vec<(usize, u64, f64, Vec<u8>)> = Vec::new();
    rec.for_each(0, u64::MAX, |m| {
        // The per-step channels; the run description (one message) the recorder writes itself.
        if let Some(i) = m.index {
            msgs.push((i, m.sequence as u64, m.log_time as f64 * 1e-9, m.data));
        }
        Ok(std::ops::ControlFlow::Continue(()))
    })
    .expect("reading the sample");
    // 3000 of the sample's 3001 steps a pass: a multiple of the scene's ten steps, so that the
    // steps moved on and the steps in the payloads call for the same scenes.
    msgs.truncate(4 * 3000);
    let steps_per_pass = msgs.len() as u64 / 4;
    const PASSES: u64 = 120;
    let info = RunInfo {
        run_id: "bench".into(),
        scenario_name: "paper".into(),
        scenario_text: String::new(),
        lashing_ids: Vec::new(),
        overrides: Vec::new(),
        version: "bench".into(),
        git_revision: "bench".into(),
        statistics_from_s: 0.0,
        statistics_reason: String::new(),
        description: None,
        scene: None,
    };
    let built = lashsim_scenario::Scenario::parse(lashsim_scenario::PAPER_SCENARIO, "paper", &[])
        .and_then(|s| s.build("paper"))
        .expect("the paper's scenario");
    let with_scene = RunInfo {
        scene: Some(lashsim_recording::scene::SceneSpec::new(&built.model, built.step, 10.0, 1)),
        ..info.clone()
    };
    let path = std::env::temp_dir().join(format!("lashsim-bench-recording-{}.mcap", std::process::id()));
    // (zstd level, with the scene)
    let levels = [(1, false), (ZSTD_LEVEL, false), (-10, false), (ZSTD_LEVEL, true)];
    let mut cpu = vec![Vec::new(); levels.len()];
    let mut wall = vec![Vec::new(); levels.len()];
    let mut size = vec![0.0; levels.len()];
    for _round in 0..3 {
        for (i, &(level, scene)) in levels.iter().enumerate() {
            let file = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(&path).unwrap());
            let (c0, t0) = (thread_cpu(), Instant::now());
            let mut r = Recorder::with_zstd_level(file, if scene { &with_scene } else { &info }, level).unwrap();
            for pass in 0..PASSES {
                let (dk, dt) = (pass * steps_per_pass, pass as f64 * steps_per_pass as f64 * 0.01);
                for step in msgs.chunks(4) {
                    for (channel, k, t, data) in step {
                        r.write_encoded(*channel, k + dk, t + dt, data).unwrap();
                    }
                    let k = step[0].1 + dk;
                    r.scene_encoded(k, [&step[0].3, &step[1].3, &step[2].3, &step[3].3]).unwrap();
                    r.end_step(k).unwrap();
                }
            }
            drop(r.finish(true).unwrap());
            cpu[i].push(thread_cpu() - c0);
            wall[i].push(t0.elapsed().as_secs_f64());
            let hours = (PASSES * steps_per_pass) as f64 * 0.01 / 3600.0;
            size[i] = std::fs::metadata(&path).unwrap().len() as f64 / 1e6 / hours;
        }
    }
    let _ = std::fs::remove_file(&path);
    let median = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "recording writer, one simulated hour ({} messages), median of 3 alternated rounds:",
        msgs.len() as u64 * PASSES
    );
    for (i, (level, scene)) in levels.iter().enumerate() {
        let mark = match (*level == ZSTD_LEVEL, scene) {
            (true, false) => "  (lashsim's level)",
            (true, true) => "  (lashsim's level, with the 3D scene at 10 Hz)",
            _ => "",
        };
        println!(
            "  zstd level {level:>3}: {:5.2} s CPU, {:5.2} s wall, {:4.0} MB per simulated hour{mark}",
            median(&mut cpu[i]),
            median(&mut wall[i]),
            size[i]
        );
    }
}
