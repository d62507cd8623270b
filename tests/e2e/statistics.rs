//! The statistics window (issue 14): every summary takes its peaks, means and utilisation from
//! when the motion has settled, says where that is, and keeps the whole-run maximum beside.

use crate::common;

use crate::common::{lashsim, paper};

/// Hand calculation of the default start for the paper's case, from the scenario's numbers
/// (as crates/model/tests/statistics.rs works it): roll T_d = 10 s, ζ = 0.05, so
/// ω_n = 2π/10/√(1 − 0.05²) = 0.629105 rad/s, τ = 1/(ζω_n) = 31.7914 s, three of them after the
/// 20 s ramp: 20 + 95.374 = 115.374 s.
const PAPER_FROM_S: f64 = 115.374;

/// The summary's peaks are the largest tensions at t ≥ the window's start, its run maxima the
/// largest over the whole run: checked against the model's outputs collected step by step
/// here (a second, direct reading of the same run), in the JSON summary, the printed table
/// and the recording's summary record alike.
#[test]
fn every_summary_takes_its_peaks_over_the_window() {
    let dir = common::tmp_in("statistics", "window");
    std::fs::create_dir_all(&dir).unwrap();
    let (json, rec) = (dir.join("summary.json"), dir.join("run.mcap"));
    let _ = std::fs::remove_file(&json);
    let _ = std::fs::remove_file(&rec);
    let out = lashsim()
        .args(["simulate", "--duration", "200", "--summary-json"])
        .arg(&json)
        .arg("--out")
        .arg(&rec)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        text.contains("window    statistics from 115.4 s to 200.0 s (default: the 20 s ramp + 3 roll decay times"),
        "{text}"
    );
    assert!(!text.contains("warning"), "{text}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    let from = v["statistics"]["from_s"].as_f64().unwrap();
    assert!((from - PAPER_FROM_S).abs() < 1e-3);

    let built = paper(&["solver.duration_s=200"]);
    // The model's outputs of every step, read straight from the run loop (not from a summary).
    let mut outs = Vec::new();
    lashsim_run::run(&built, built.steps, |_, _, _, out| outs.push(out.clone())).unwrap();
    let meta = lashsim_recording::read::Recording::open(&rec).unwrap().end_meta.unwrap();
    let mut transient_seen = false;
    for (i, l) in v["lashings"].as_array().unwrap().iter().enumerate() {
        let all = outs.iter().map(|o| o.lashings[i].tension).fold(0.0, f64::max);
        let window = outs.iter().filter(|o| o.t >= from - 1e-9).map(|o| o.lashings[i].tension).fold(0.0, f64::max);
        let mean = {
            let w: Vec<f64> = outs.iter().filter(|o| o.t >= from - 1e-9).map(|o| o.lashings[i].tension).collect();
            w.iter().sum::<f64>() / w.len() as f64
        };
        let id = l["id"].as_str().unwrap();
        assert!((l["tension_kn"]["peak"].as_f64().unwrap() - window / 1e3).abs() < 1e-9, "{id}");
        assert!((l["tension_kn"]["mean"].as_f64().unwrap() - mean / 1e3).abs() < 1e-9, "{id}");
        assert!((l["run_max_kn"].as_f64().unwrap() - all / 1e3).abs() < 1e-9, "{id}");
        assert!((l["peak_utilisation"].as_f64().unwrap() - window / 98.1e3).abs() < 1e-12, "{id}");
        let recorded: f64 = meta[&format!("peak_tension_n.{id}")].parse().unwrap();
        let recorded_max: f64 = meta[&format!("run_max_tension_n.{id}")].parse().unwrap();
        assert!((recorded - window).abs() < 1e-6 && (recorded_max - all).abs() < 1e-6, "{id}");
        transient_seen |= all > window * 1.05;
    }
    // The paper's case does have a start-up transient above its steady peaks (L4: 21.7 kN in
    // the first 115 s against 21.0 after); otherwise this test would not tell the two apart.
    assert!(transient_seen);
}

#[test]
fn a_run_shorter_than_the_settling_time_says_its_peaks_include_the_start_up() {
    let out = lashsim().args(["simulate", "--duration", "45"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("window    statistics from 0.0 s to 45.0 s (whole run, start-up included"), "{text}");
    assert!(text.contains("warning   the peaks below include the start-up transient"), "{text}");
}

#[test]
fn a_window_set_by_hand_is_used_and_checked() {
    let built = paper(&["output.statistics_from_s=200"]);
    assert_eq!(built.statistics.from_s, 200.0);
    assert!(!built.statistics.includes_start_up);
    let early = paper(&["output.statistics_from_s=30"]);
    assert!(early.statistics.includes_start_up, "{:?}", early.statistics);
    for (value, reason) in [("300", "leaves no time for statistics"), ("-1", "must be 0 s or more"), ("nan", "")] {
        let out = lashsim().args(["simulate", "--set", &format!("output.statistics_from_s={value}")]).output().unwrap();
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("output.statistics_from_s") && err.contains(reason), "{value}: {err}");
    }
}

/// A recording cut short before its statistics window starts has no peak in the window:
/// `info` says so and shows "-", not 0 kN (which would read as a slack lashing), and still
/// gives the maximum of what it could read.
#[test]
fn info_on_a_file_cut_before_the_window_shows_no_peak() {
    let whole = common::tmp_in("statistics", "whole.mcap");
    let _ = std::fs::remove_file(&whole);
    let out = lashsim().args(["simulate", "--duration", "150", "--out"]).arg(&whole).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // The first 60 % of the file: about 90 s of the 150, all before 115.4 s.
    let bytes = std::fs::read(&whole).unwrap();
    let cut = common::tmp_in("statistics", "cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 6 / 10]).unwrap();
    let out = lashsim().arg("info").arg(&cut).output().unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("ends before the window starts: no peak in it"), "{text}");
    let l4 = text.lines().find(|l| l.starts_with("L4 ")).unwrap();
    let cols: Vec<&str> = l4.split_whitespace().collect();
    assert_eq!(cols[2], "-", "{l4}");
    assert!(cols[3].parse::<f64>().unwrap() > 1.0, "{l4}");
}
