//! Studies (issue 7): the paper's section 6 reproduced through `lashsim sweep`, the
//! prescriptive check per case, resuming, bad sweep files, and the sample recording.

use crate::common;

use crate::common::lashsim;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Stdio;

use serde_json::Value;

fn tmp(name: &str) -> PathBuf {
    common::tmp_in("sweep", name)
}

fn repo(p: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(p)
}

/// Run a sweep file of the repository; its results (one JSON value per case).
fn sweep(file: &str) -> Vec<Value> {
    let out = tmp(file.trim_end_matches(".toml"));
    let o = lashsim()
        .arg("sweep")
        .arg(repo(&format!("sweeps/{file}")))
        .arg("--out")
        .arg(&out)
        .arg("--fresh")
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: Value = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let rows = v.as_array().unwrap().clone();
    // Every row says where its statistics start (issue 14) and keeps the whole run's maximum,
    // which the window's peak cannot exceed; the CSV carries the same start.
    let csv = std::fs::read_to_string(out.join("results.csv")).unwrap();
    let head: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    assert!(
        head.contains(&"statistics_from_s") && head.ends_with(&["verdict", "outcome", "events", "first_failure_s"])
    );
    for r in &rows {
        let from = r["statistics_from_s"].as_f64().unwrap();
        assert!(from >= 0.0 && from < r["duration_s"].as_f64().unwrap(), "{from}");
        assert!(!r["statistics_window"].as_str().unwrap().is_empty());
        for l in r["lashings"].as_array().unwrap() {
            assert!(l["run_max_kn"].as_f64().unwrap() >= l["peak_kn"].as_f64().unwrap() - 1e-12);
        }
    }
    rows
}

/// The value of a numeric axis (its field's last part, e.g. `period_s`) in a case.
fn axis(r: &Value, name: &str) -> f64 {
    r["case"]["axes"].as_array().unwrap().iter().find(|a| a["axis"].as_str().unwrap().ends_with(name)).unwrap()
        ["number"]
        .as_f64()
        .unwrap()
}

/// The label of an axis in a case.
fn label<'a>(r: &'a Value, name: &str) -> &'a str {
    r["case"]["axes"].as_array().unwrap().iter().find(|a| a["axis"] == name).unwrap()["label"].as_str().unwrap()
}

/// The peak tension of a lashing in the statistics window, kN.
fn peak(r: &Value, id: &str) -> f64 {
    lashing(r, id)["peak_kn"].as_f64().unwrap()
}

/// The mean tension of a lashing in the statistics window, kN.
fn mean(r: &Value, id: &str) -> f64 {
    lashing(r, id)["mean_kn"].as_f64().unwrap()
}

fn lashing<'a>(r: &'a Value, id: &str) -> &'a Value {
    r["lashings"].as_array().unwrap().iter().find(|l| l["id"] == id).unwrap()
}

/// The largest lashing load of a case.
fn load(r: &Value) -> f64 {
    r["lashings"].as_array().unwrap().iter().map(|l| l["peak_kn"].as_f64().unwrap()).fold(0.0, f64::max)
}

/// The study's cases in one reading: "roll+pitch" (the paper's) or "all" (lashsim's default).
fn reading<'a>(rows: &'a [Value], drive: &str) -> Vec<&'a Value> {
    rows.iter().filter(|r| label(r, "drive") == drive).collect()
}

/// Finding 1 (the paper's Figure 20 plots right lashing 1): in beam seas R1 grows with the
/// wave period up to the roll resonance period, 10 s, and falls after it, over the study's
/// whole range 6–16 s in the paper's reading, and from 7 s with all six motions. The largest lashing's curve is printed beside it; with
/// all six motions it is not the paper's shape (sway loads it in short waves, docs/validation.md).
#[test]
fn study_b_peaks_at_the_roll_resonance_period() {
    let _bus = common::shared();
    let rows = sweep("beam-period.toml");
    assert_eq!(rows.len(), 42);
    for drive in ["roll+pitch", "all"] {
        let cases = reading(&rows, drive);
        for r in &cases {
            println!(
                "{drive:<10} T = {:5.1} s  R1 {:6.2} kN  largest {:6.2} kN",
                axis(r, "period_s"),
                peak(r, "R1"),
                load(r)
            );
        }
        let (t, _) = cases
            .iter()
            .map(|r| (axis(r, "period_s"), peak(r, "R1")))
            .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
        assert!((t - 10.0).abs() <= 0.5 + 1e-9, "{drive}: R1 peaks at {t} s");
        let r1: Vec<(f64, f64)> = cases.iter().map(|r| (axis(r, "period_s"), peak(r, "R1"))).collect();
        for w in r1.windows(2) {
            let ((t0, p0), (t1, p1)) = (w[0], w[1]);
            // With all six motions the sway of the shortest, steepest waves (H/λ = 1/12 at 6 s)
            // gives R1 a shoulder below 7 s; from 7 s it grows to the resonance.
            let from = if drive == "all" { 7.0 } else { 0.0 };
            if t1 <= t && t0 >= from {
                assert!(p1 > p0, "{drive}: R1 must grow towards resonance: {t0} s {p0} kN, {t1} s {p1} kN");
            } else if t0 >= t {
                assert!(p1 < p0, "{drive}: R1 must fall after resonance: {t0} s {p0} kN, {t1} s {p1} kN");
            }
        }
    }
    // In the paper's reading the largest lashing has the same shape; with sway the largest load
    // in a 14 s beam sea is a third lower (the ship moves with the water, docs/validation.md).
    let at = |drive: &str, t: f64| {
        reading(&rows, drive).into_iter().find(|r| (axis(r, "period_s") - t).abs() < 1e-9).map(load).unwrap()
    };
    assert!(at("all", 14.0) < 0.8 * at("roll+pitch", 14.0), "{} vs {}", at("all", 14.0), at("roll+pitch", 14.0));
}

/// Finding 2: beam seas give the largest lashing loads, at the paper's 24 kn and at 0 kn, in
/// both readings. At 24 kn most headings are detuned by the speed (a 10 s wave at 135° is met
/// every 6.4 s, not at the roll's 10 s); at 0 kn every heading meets the wave at 10 s.
#[test]
fn study_a_is_largest_in_beam_seas() {
    let _bus = common::shared();
    let rows = sweep("heading.toml");
    assert_eq!(rows.len(), 28);
    for drive in ["roll+pitch", "all"] {
        for speed in [0.0, 24.0] {
            let cases: Vec<&Value> =
                reading(&rows, drive).into_iter().filter(|r| axis(r, "speed_kn") == speed).collect();
            assert_eq!(cases.len(), 7);
            for r in &cases {
                println!(
                    "{drive:<10} {speed:4} kn  heading {:5.1}°  largest {:6.2} kN",
                    axis(r, "heading_deg"),
                    load(r)
                );
            }
            let (h, _) = cases
                .iter()
                .map(|r| (axis(r, "heading_deg"), load(r)))
                .fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
            assert_eq!(h, 90.0, "{drive}, {speed} kn: beam seas give the largest load");
        }
    }
    let te = lashsim_seakeeping::encounter_frequency(
        std::f64::consts::TAU / 10.0,
        24.0 * lashsim_seakeeping::KNOT,
        135f64.to_radians(),
        9.81,
    );
    assert!((std::f64::consts::TAU / te - 6.4).abs() < 0.05, "{}", std::f64::consts::TAU / te);
}

/// Finding 3 (the paper's Figure 22 plots the mean of lashing 4, left and right): the mean
/// load of lashing 4 grows as the trailer moves away from the centres of roll and pitch,
/// positions 1 < 2 < 3 < 4, in both readings: on the left (the waves come from port) and for
/// left and right together. The peaks grow on the left too. Alone, the right lashing 4 dips at
/// position 3, the trailer having moved 8.5 m to port (docs/validation.md).
///
/// Finding 5: the lashings of one side do not share the load equally, unlike the
/// prescriptive check's assumption.
#[test]
fn study_c_grows_from_position_1_to_4_and_the_findings_on_sides_hold() {
    let _bus = common::shared();
    let rows = sweep("positions.toml");
    assert_eq!(rows.len(), 8);
    for drive in ["roll+pitch", "all"] {
        let cases = reading(&rows, drive);
        let series = |f: &dyn Fn(&Value) -> f64| cases.iter().map(|r| f(r)).collect::<Vec<f64>>();
        let grows = |v: &[f64]| v.windows(2).all(|w| w[1] > w[0]);
        let l4_mean = series(&|r| mean(r, "L4"));
        let both_mean = series(&|r| mean(r, "L4") + mean(r, "R4"));
        let l4_peak = series(&|r| peak(r, "L4"));
        println!(
            "{drive}: L4 mean {l4_mean:.2?}, L4+R4 mean {both_mean:.2?}, L4 peak {l4_peak:.2?}, R4 mean {:.2?} kN",
            series(&|r| mean(r, "R4"))
        );
        assert!(grows(&l4_mean) && grows(&both_mean) && grows(&l4_peak), "{drive}");
        for r in &cases {
            for side in ["L", "R"] {
                let p: Vec<f64> = (1..=4).map(|i| peak(r, &format!("{side}{i}"))).collect();
                let (lo, hi) = (p.iter().copied().fold(f64::MAX, f64::min), p.iter().copied().fold(0.0, f64::max));
                assert!(hi > 1.5 * lo, "{drive}: {side} lashings: {p:?}");
            }
        }
    }
}

/// Finding 4 (left and right lashing 1 differ because the waves come from port): in beam seas
/// it comes from heave alone. Driven by roll and pitch, or by every motion but heave, the
/// trailer on the centreline loads its left and right lashings alike, to 0.1 %; with heave
/// they differ by more than 20 %.
#[test]
fn finding_4_in_beam_seas_comes_from_heave() {
    let json = tmp("finding-4.json");
    let peaks = |drive: &str| -> (f64, f64) {
        let _ = std::fs::remove_file(&json);
        let out = lashsim()
            .args(["simulate", "--set", "motion.regular-wave.heading_deg=90"])
            .args(["--set", "motion.regular-wave.period_s=10", "--set", &format!("ship.drive={drive}")])
            .arg("--summary-json")
            .arg(&json)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
        let p = |id: &str| {
            v["lashings"].as_array().unwrap().iter().find(|l| l["id"] == id).unwrap()["tension_kn"]["peak"]
                .as_f64()
                .unwrap()
        };
        (p("L1"), p("R1"))
    };
    for drive in [r#"["roll","pitch"]"#, r#"["surge","sway","roll","pitch","yaw"]"#] {
        let (l, r) = peaks(drive);
        assert!((l - r).abs() <= 1e-3 * l.max(r), "{drive}: L1 {l} R1 {r}");
    }
    let (l, r) = peaks(r#"["surge","sway","heave","roll","pitch","yaw"]"#);
    assert!((l - r).abs() > 0.2 * l.max(r), "with heave: L1 {l} R1 {r}");
}

#[test]
fn each_case_carries_the_lashsim_csm_result_for_that_case() {
    let _bus = common::shared();
    let out = tmp("positions-csm");
    let o = lashsim().arg("sweep").arg(repo("sweeps/positions.toml")).arg("--out").arg(&out).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows: Vec<Value> = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let mut verdicts = BTreeMap::new();
    for r in &rows {
        let id = r["case"]["id"].as_str().unwrap();
        // The case's scenario, as the sweep wrote it, through `lashsim csm`.
        let csm =
            lashsim().arg("csm").arg(out.join("cases").join(format!("{id}.toml"))).arg("--json").output().unwrap();
        assert!(csm.status.success(), "{}", String::from_utf8_lossy(&csm.stderr));
        let report: Value = serde_json::from_slice(&csm.stdout).unwrap();
        let balances: Vec<&Value> =
            report["checks"].as_array().unwrap().iter().filter(|c| c["check"] != "rule of thumb").collect();
        let pass = balances.iter().all(|c| c["ok"].as_bool().unwrap());
        // What is held is the property, not a copy of the rule: the worst balance the sweep
        // reports is one of the report's own balances (its margin, exactly), and no other
        // balance has less margin relative to its demand (the definition in the sweep's docs).
        // Any implementation of "the least relative margin" passes; one that picks another
        // balance, or computes a margin of its own, fails.
        let relative = |c: &Value| c["margin"].as_f64().unwrap() / c["demand"].as_f64().unwrap().abs().max(1e-9);
        let reported = r["csm"]["worst_margin"].as_f64().unwrap();
        let named: Vec<&&Value> = balances.iter().filter(|c| c["margin"].as_f64().unwrap() == reported).collect();
        assert!(!named.is_empty(), "case {id}: worst margin {reported} is none of the report's balances");
        let worst_relative = named.iter().map(|c| relative(c)).fold(f64::INFINITY, f64::min);
        for c in &balances {
            assert!(
                relative(c) >= worst_relative,
                "case {id}: {} has less relative margin than the reported worst",
                c["check"]
            );
        }
        assert_eq!(r["csm"]["pass"].as_bool().unwrap(), pass, "case {id}");
        // The check does not depend on which motions drive the trailer: one verdict a position.
        let position = label(r, "position").to_string();
        let margin = r["csm"]["worst_margin"].as_f64().unwrap();
        assert!(verdicts.insert(position, margin).is_none_or(|m| m == margin), "case {id}");
    }
    println!("CSM worst margin by position: {verdicts:?}");
    // The check depends on the stowage: positions 2 and 3 share a row of Table 6 and 0.9 L.
    assert_eq!(verdicts["2"], verdicts["3"]);
    assert_ne!(verdicts["1"], verdicts["2"]);
    assert_ne!(verdicts["3"], verdicts["4"]);
}

#[test]
fn an_interrupted_sweep_resumes_and_ends_with_the_same_table() {
    let _bus = common::shared();
    let file = tmp("resume.toml");
    std::fs::write(
        &file,
        "name = \"resume\"\nset = [\"motion.regular-wave.heading_deg=90.0\", \"solver.duration_s=300\", \"trailer.chassis=rigid\"]\n\
         [[axis]]\nfield = \"motion.regular-wave.period_s\"\nvalues = [8.0, 9.0, 10.0, 11.0, 12.0, 13.0]\n",
    )
    .unwrap();
    let (a, b) = (tmp("resume-a"), tmp("resume-b"));
    let mut child = lashsim()
        .arg("sweep")
        .arg(&file)
        .args(["--workers", "1", "--out"])
        .arg(&a)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    // Kill it (SIGKILL: no chance to tidy up) once two cases are done.
    let count = |d: &Path| {
        std::fs::read_dir(d.join("cases"))
            .map(|r| r.filter_map(|e| e.ok()).filter(|e| e.path().extension().is_some_and(|x| x == "json")).count())
            .unwrap_or(0)
    };
    // (Each case takes a tenth of a second or more on one worker: the kill comes within a few
    // milliseconds of the second case's file, well inside the third case.)
    common::within_deadline("two cases of the sweep finished", || count(&a) >= 2);
    child.kill().unwrap();
    child.wait().unwrap();
    // Finished: the cases the manifest vouches for. (The kill may fall between a case's file
    // and the manifest's line for it: that case is run again.)
    let manifest: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(a.join("sweep.json")).unwrap()).unwrap();
    let finished = manifest["digests"].as_object().unwrap().len();
    assert!((1..6).contains(&finished) && count(&a) >= 2, "{finished} cases finished before the kill");
    let again = lashsim().arg("sweep").arg(&file).arg("--out").arg(&a).output().unwrap();
    assert!(again.status.success(), "{}", String::from_utf8_lossy(&again.stderr));
    let err = String::from_utf8_lossy(&again.stderr);
    println!("{err}");
    assert!(err.contains(&format!("{finished} finished before, {} to run", 6 - finished)), "{err}");
    let whole = lashsim().arg("sweep").arg(&file).arg("--out").arg(&b).output().unwrap();
    assert!(whole.status.success());
    for t in ["results.csv", "results.json"] {
        assert_eq!(std::fs::read(a.join(t)).unwrap(), std::fs::read(b.join(t)).unwrap(), "{t}");
    }
}

#[test]
fn bad_sweep_files_get_clear_errors() {
    let _bus = common::shared();
    let cases = [
        ("unknown.toml", "name = \"x\"\nbogus = 1\n", vec!["unknown.toml", "bogus"]),
        (
            "empty.toml",
            "[[axis]]\nfield = \"motion.regular-wave.period_s\"\nvalues = []\n",
            vec!["empty.toml", "axis[0]", "empty"],
        ),
        (
            "range.toml",
            "[[axis]]\nfield = \"motion.regular-wave.period_s\"\nrange = { from = 9.0, to = 6.0, step = 0.5 }\n",
            vec!["range.toml", "axis[0]", "empty"],
        ),
        (
            "refused.toml",
            "[[axis]]\nfield = \"motion.regular-wave.period_s\"\nvalues = [10.0, -3.0]\n",
            vec!["refused.toml", "case 1", "period_s=-3", "motion.regular-wave.period_s"],
        ),
        ("nofield.toml", "[[axis]]\nfield = \"lashings[0].colour\"\nvalues = [1]\n", vec!["nofield.toml", "colour"]),
    ];
    for (name, text, wants) in cases {
        let p = tmp(name);
        std::fs::write(&p, text).unwrap();
        let o = lashsim().arg("sweep").arg(&p).arg("--out").arg(tmp("bad-out")).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{name}");
        for w in wants {
            assert!(err.contains(w), "{name}: `{w}` missing from: {err}");
        }
        assert!(!err.contains("panicked"));
    }
}

#[test]
fn the_sample_recording_regenerates_byte_for_byte() {
    let _bus = common::shared();
    let sample = repo("recordings/paper-sample.mcap");
    let bytes = std::fs::read(&sample).unwrap();
    assert!(bytes.len() <= 5_000_000, "{} bytes", bytes.len());
    // The command recordings/README.md gives.
    let readme = std::fs::read_to_string(repo("recordings/README.md")).unwrap();
    let cmd = readme.lines().find(|l| l.contains("lashsim simulate") && l.contains("paper-sample.mcap")).unwrap();
    let args: Vec<&str> = cmd.split_whitespace().skip_while(|w| *w != "simulate").collect();
    let out = tmp("paper-sample.mcap");
    let args: Vec<String> = args
        .iter()
        .map(|a| if a.ends_with("paper-sample.mcap") { out.display().to_string() } else { a.to_string() })
        .collect();
    let o = lashsim().args(&args).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::read(&out).unwrap() == bytes, "regenerating {} with `{cmd}` changed it", sample.display());
    // And the readers read it whole.
    let info = lashsim().arg("info").arg(&sample).output().unwrap();
    assert!(info.status.success() && info.stderr.is_empty(), "{}", String::from_utf8_lossy(&info.stderr));
    assert!(String::from_utf8_lossy(&info.stdout).contains("3001"));
    for (cmd, flag) in [("export", "--csv"), ("plot", "--out")] {
        let o = lashsim().arg(cmd).arg(&sample).arg(flag).arg(tmp(&format!("sample-{cmd}"))).output().unwrap();
        assert!(o.status.success() && o.stderr.is_empty(), "{cmd}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn the_number_of_lashings_and_their_stiffness_are_axes_and_cases_can_be_recorded() {
    let _bus = common::shared();
    let file = tmp("lashings.toml");
    std::fs::write(
        &file,
        "set = [\"motion.regular-wave.heading_deg=90.0\", \"motion.regular-wave.period_s=10.0\", \"solver.duration_s=200\"]\n\
         record = true\n[[axis]]\nfield = \"lashings_per_side\"\nvalues = [2, 4]\n\
         [[axis]]\nfield = \"lashings[1].stiffness_mn_per_m\"\nvalues = [4.0, 8.0]\n",
    )
    .unwrap();
    let out = tmp("lashings-out");
    let o = lashsim().arg("sweep").arg(&file).arg("--out").arg(&out).arg("--fresh").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let rows: Vec<Value> = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let n: Vec<usize> = rows.iter().map(|r| r["lashings"].as_array().unwrap().len()).collect();
    assert_eq!(n, [4, 4, 8, 8]);
    // Half the lashings carry more: L2's peak with two a side against four a side.
    assert!(peak(&rows[1], "L2") > 1.5 * peak(&rows[3], "L2"), "{} vs {}", peak(&rows[1], "L2"), peak(&rows[3], "L2"));
    // A stiffer lashing takes more of the load.
    assert!(peak(&rows[3], "L2") > peak(&rows[2], "L2"));
    for r in &rows {
        let id = r["case"]["id"].as_str().unwrap();
        let rec = out.join("recordings").join(format!("{id}.mcap"));
        let info = lashsim().arg("info").arg(&rec).output().unwrap();
        assert!(info.status.success());
        assert!(String::from_utf8_lossy(&info.stdout).contains("20001"), "{}", String::from_utf8_lossy(&info.stdout));
    }
}

/// The paper's scenario with 26 more lashings (34 in all): more than the messages carry.
fn too_many_lashings() -> PathBuf {
    let text = lashsim_scenario::PAPER_SCENARIO;
    let start = text.find("[[lashings]]").unwrap();
    let end = text[start + 1..].find("[[lashings]]").unwrap() + start + 1;
    let block = &text[start..end];
    let mut big = text.to_string();
    for i in 0..26 {
        big += &format!("\n{}", block.replace("id = \"L1\"", &format!("id = \"X{i}\"")));
    }
    let p = tmp("big.toml");
    std::fs::write(&p, big).unwrap();
    p
}

#[test]
fn a_model_the_messages_cannot_carry_is_refused_before_anything_runs_or_records() {
    let _bus = common::shared();
    let big = too_many_lashings();
    let sweep = |record: bool| {
        let p = tmp(&format!("big-sweep-{record}.toml"));
        let text = format!(
            "base = \"big.toml\"\nrecord = {record}\nset = [\"solver.duration_s=0.5\"]\n\
             [[axis]]\nfield = \"motion.regular-wave.period_s\"\nvalues = [10.0, 12.0]\n"
        );
        std::fs::write(&p, text).unwrap();
        let out = tmp(&format!("big-sweep-{record}"));
        let o = lashsim().arg("sweep").arg(&p).arg("--out").arg(&out).output().unwrap();
        (p, out, o)
    };
    // Recorded: refused up front, naming the sweep file, the case, and the limit.
    let (p, out, o) = sweep(true);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{err}");
    for w in [p.to_str().unwrap(), "case 0", "record = true", "34 lashings", "at most 32"] {
        assert!(err.contains(w), "`{w}` missing from: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    let cases = out.join("cases");
    assert!(!cases.exists() || std::fs::read_dir(&cases).unwrap().next().is_none(), "no case may have run");
    // Not recorded: the messages play no part, and both cases run.
    let (_, out, o) = sweep(false);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let results: Value = serde_json::from_str(&std::fs::read_to_string(out.join("results.json")).unwrap()).unwrap();
    let results = results.as_array().or_else(|| results["cases"].as_array()).expect("a list of cases");
    assert_eq!(results.len(), 2);
    assert_eq!(results[0]["lashings"].as_array().unwrap().len(), 34);
    // The same model through `simulate --out` and `launch`: refused, naming the scenario file,
    // and no recording is left behind.
    for args in [vec!["simulate", "--out"], vec!["launch", "--out"]] {
        let rec = tmp(&format!("big-{}.mcap", args[0]));
        let o = lashsim().args(&args).arg(&rec).arg(&big).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success(), "{args:?}: {err}");
        for w in [big.to_str().unwrap(), "34 lashings", "at most 32"] {
            assert!(err.contains(w), "{args:?}: `{w}` missing from: {err}");
        }
        assert!(!rec.exists(), "{args:?} wrote {}", rec.display());
    }
}

/// Issue 17: every case carries its dynamic verdict; a seed axis gives the probability per
/// simulated hour that a lashing parts, with its exact 95 % interval, from the fraction of seeds
/// in which one did; `--check` makes the verdict over all cases the exit status; the sweep
/// ends with a table of its worst cases and its failures.
#[test]
fn a_sweep_carries_each_case_verdict_and_the_risk_per_hour() {
    let dir = tmp("risk");
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("risk.toml");
    std::fs::write(
        &file,
        r#"name = "risk"
base = "paper"
set = [
  'motion={ irregular-sea = { spectrum = "jonswap", hs_m = 6.0, tp_s = 10.0, heading_deg = 90.0, components = 50, ramp_s = 10.0 } }',
  "solver.duration_s=120",
  "lashings[3].msl_kn=10",
  "lashings[3].breaking_load_kn=42",
]

[[axis]]
field = "motion.irregular-sea.seed"
values = [1, 2, 3, 4, 5, 6]
"#,
    )
    .unwrap();
    let out = dir.join("out");
    let run = |check: bool| {
        let mut c = lashsim();
        c.arg("sweep").arg(&file).arg("--out").arg(&out).arg("--fresh");
        if check {
            c.arg("--check");
        }
        c.output().unwrap()
    };
    let o = run(false);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let table = String::from_utf8_lossy(&o.stdout);
    assert!(table.contains("the worst cases") && table.contains("cases fail dynamically"), "{table}");
    let rows: Vec<Value> = serde_json::from_str::<Value>(&std::fs::read_to_string(out.join("results.json")).unwrap())
        .unwrap()
        .as_array()
        .unwrap()
        .clone();
    let parted = rows.iter().filter(|r| r["verdict"]["parted"] == true).count();
    eprintln!("{parted} of {} seeds part a lashing", rows.len());
    assert!(parted > 0 && parted < rows.len(), "the test needs some seeds to part and some not: {parted}");
    for r in &rows {
        let v = &r["verdict"];
        if v["parted"] == true {
            assert_eq!(v["outcome"], "lashing-parted");
            assert!(v["line"].as_str().unwrap().starts_with("FAILS"));
            assert!(v["events"].as_u64().unwrap() >= 1);
        }
    }
    // The probability per hour from k of n two-minute runs: 1 − (1 − k/n)^30.
    let stats = std::fs::read_to_string(out.join("statistics.csv")).unwrap();
    let head: Vec<&str> = stats.lines().next().unwrap().split(',').collect();
    let line: Vec<&str> = stats.lines().nth(1).unwrap().rsplitn(7, ',').collect::<Vec<_>>().into_iter().rev().collect();
    let col = |name: &str| -> f64 {
        let i = head.iter().position(|h| *h == name).unwrap() - (head.len() - 7);
        line[i].parse().unwrap()
    };
    let want = 1.0 - (1.0 - parted as f64 / rows.len() as f64).powf(3600.0 / 120.0);
    assert!((col("p_part_per_hour") - want).abs() < 1e-12, "{} against {want}", col("p_part_per_hour"));
    assert!(
        col("p_part_per_hour_low95") < col("p_part_per_hour")
            && col("p_part_per_hour") <= col("p_part_per_hour_high95")
    );
    assert_eq!(col("p_lost_per_hour"), 0.0);
    let c = run(true);
    assert_eq!(c.status.code(), Some(1), "{}", String::from_utf8_lossy(&c.stderr));
    // The same sweep with the paper's lashings holds in every case: --check gives 0.
    let holding = dir.join("holding.toml");
    let text = std::fs::read_to_string(&file).unwrap();
    std::fs::write(
        &holding,
        text.replace("  \"lashings[3].msl_kn=10\",\n", "").replace("  \"lashings[3].breaking_load_kn=42\",\n", ""),
    )
    .unwrap();
    let h = lashsim()
        .arg("sweep")
        .arg(&holding)
        .arg("--out")
        .arg(dir.join("out-holding"))
        .args(["--fresh", "--check"])
        .output()
        .unwrap();
    assert_eq!(
        h.status.code(),
        Some(0),
        "{}\n{}",
        String::from_utf8_lossy(&h.stdout),
        String::from_utf8_lossy(&h.stderr)
    );
}

/// A sweep with cases of unequal cost and a seed axis (so that statistics.csv is written).
fn shard_sweep(name: &str, hs: &str) -> PathBuf {
    let file = tmp(&format!("{name}.toml"));
    std::fs::write(
        &file,
        format!(
            "name = \"shardy\"\nset = [\"trailer.chassis=rigid\", 'motion={{ irregular-sea = {{ spectrum = \"jonswap\", \
             hs_m = {hs}, tp_s = 10.0, heading_deg = 90.0, components = 30, ramp_s = 5.0 }} }}']\n\
             [[axis]]\nfield = \"solver.duration_s\"\nvalues = [20.0, 60.0, 40.0, 30.0]\n\
             [[axis]]\nfield = \"motion.irregular-sea.seed\"\nvalues = [1, 2, 3]\n"
        ),
    )
    .unwrap();
    file
}

fn run_ok(c: &mut std::process::Command) -> std::process::Output {
    let o = c.output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    o
}

/// Issue 20, acceptance 4: the same sweep run whole and as three shards in three processes,
/// merged, gives the same results.csv, results.json, statistics.csv and statistics.json, byte
/// for byte; the shards are balanced by expected cost (steps × substeps × coordinates).
#[test]
fn a_sweep_run_as_three_shards_and_merged_is_byte_identical_to_the_whole() {
    let _bus = common::shared();
    let file = shard_sweep("shardy", "4.0");
    let whole = tmp("shardy-whole");
    let _ = std::fs::remove_dir_all(&whole);
    run_ok(lashsim().arg("sweep").arg(&file).arg("--out").arg(&whole));
    let dirs: Vec<PathBuf> = (1..=3).map(|k| tmp(&format!("shardy-{k}"))).collect();
    let children: Vec<_> = dirs
        .iter()
        .enumerate()
        .map(|(k, d)| {
            let _ = std::fs::remove_dir_all(d);
            lashsim()
                .arg("sweep")
                .arg(&file)
                .args(["--workers", "1", "--shard", &format!("{}/3", k + 1), "--out"])
                .arg(d)
                .stdout(Stdio::null())
                .stderr(Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    for c in children {
        let o = c.wait_with_output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    }
    // Each shard holds its own cases, every case is in exactly one, and the shards carry the
    // same expected cost: the durations 20 + 30 + 40 + 60 s at each of three seeds deal out
    // as 150 s of simulated time per shard.
    let mut seen = BTreeMap::new();
    for d in &dirs {
        let m: Value = serde_json::from_str(&std::fs::read_to_string(d.join("shard.json")).unwrap()).unwrap();
        let mut simulated = 0.0;
        for i in m["assigned"].as_array().unwrap() {
            let i = i.as_u64().unwrap() as usize;
            *seen.entry(i).or_insert(0) += 1;
            simulated += [20.0, 60.0, 40.0, 30.0][i / 3];
            let id = m["cases"][i].as_str().unwrap();
            assert!(d.join("cases").join(format!("{id}.json")).is_file(), "{id} in {}", d.display());
        }
        assert_eq!(simulated, 150.0, "{}", d.display());
    }
    assert_eq!(seen.len(), 12);
    assert!(seen.values().all(|&n| n == 1));
    let merged = tmp("shardy-merged");
    let _ = std::fs::remove_dir_all(&merged);
    run_ok(lashsim().args(["sweep", "merge"]).args(&dirs).arg("--out").arg(&merged));
    for t in ["results.csv", "results.json", "statistics.csv", "statistics.json"] {
        let (a, b) = (std::fs::read(whole.join(t)).unwrap(), std::fs::read(merged.join(t)).unwrap());
        assert!(!a.is_empty(), "{t}");
        assert!(a == b, "{t} differs between the whole sweep and the merged shards");
    }
}

/// Issue 20, acceptance 4: every way a merge can be wrong is refused, naming the case and
/// the shard: a missing shard, a shard with an unfinished case, a shard given twice, a shard
/// of another sweep file, a shard of another code version.
#[test]
fn the_merge_refuses_missing_duplicated_and_foreign_shards_naming_case_and_shard() {
    let _bus = common::shared();
    let file = shard_sweep("refuse", "4.0");
    let dirs: Vec<PathBuf> = (1..=3).map(|k| tmp(&format!("refuse-{k}"))).collect();
    for (k, d) in dirs.iter().enumerate() {
        let _ = std::fs::remove_dir_all(d);
        run_ok(lashsim().arg("sweep").arg(&file).args(["--shard", &format!("{}/3", k + 1), "--out"]).arg(d));
    }
    let merge = |ds: &[&Path]| {
        let o = lashsim().args(["sweep", "merge"]).args(ds).arg("--out").arg(tmp("refuse-merged")).output().unwrap();
        assert!(!o.status.success(), "{}", String::from_utf8_lossy(&o.stdout));
        String::from_utf8_lossy(&o.stderr).into_owned()
    };
    let m3: Value = serde_json::from_str(&std::fs::read_to_string(dirs[2].join("shard.json")).unwrap()).unwrap();
    let first3 = m3["assigned"][0].as_u64().unwrap() as usize;
    let id3 = m3["cases"][first3].as_str().unwrap().to_string();
    let d = |i: usize| dirs[i].as_path();

    // A shard left out.
    let e = merge(&[d(0), d(1)]);
    assert!(e.contains("is in no shard's results") && e.contains("shard 3/3 is missing"), "{e}");
    // A case a shard did not finish (its result file gone).
    let partial = tmp("refuse-3-partial");
    let _ = std::fs::remove_dir_all(&partial);
    assert!(std::process::Command::new("cp").arg("-r").arg(d(2)).arg(&partial).status().unwrap().success());
    std::fs::remove_file(partial.join("cases").join(format!("{id3}.json"))).unwrap();
    let e = merge(&[d(0), d(1), &partial]);
    assert!(e.contains(&format!("case {first3} ({id3}) is in no shard's results")), "{e}");
    assert!(e.contains(&format!("shard 3/3 ({}) has not finished it", partial.display())), "{e}");
    // A shard given twice.
    let e = merge(&[d(0), d(1), d(2), d(1)]);
    assert!(e.contains("is in shard 2/3") && e.contains("give each shard once"), "{e}");
    // A shard of an edited sweep file.
    let other_file = shard_sweep("refuse-other", "4.5");
    let other = tmp("refuse-other-3");
    let _ = std::fs::remove_dir_all(&other);
    run_ok(lashsim().arg("sweep").arg(&other_file).args(["--shard", "3/3", "--out"]).arg(&other));
    let e = merge(&[d(0), d(1), &other]);
    assert!(e.contains(&format!("shard 3/3 ({})", other.display())) && e.contains("different sweep files"), "{e}");
    // A shard of another build: its manifest names another version.
    let older = tmp("refuse-2-older");
    let _ = std::fs::remove_dir_all(&older);
    assert!(std::process::Command::new("cp").arg("-r").arg(d(1)).arg(&older).status().unwrap().success());
    let mut m: Value = serde_json::from_str(&std::fs::read_to_string(older.join("shard.json")).unwrap()).unwrap();
    m["version"] = Value::from("0.0.1");
    std::fs::write(older.join("shard.json"), serde_json::to_string(&m).unwrap()).unwrap();
    let e = merge(&[d(0), &older, d(2)]);
    assert!(e.contains(&format!("shard 2/3 ({}) was run by lashsim 0.0.1", older.display())), "{e}");
    assert!(e.contains("different code versions"), "{e}");
    // A directory that is no shard's, and a shard that does not exist.
    let e = merge(&[d(0), &tmp("refuse-nowhere")]);
    assert!(e.contains("refuse-nowhere") && e.contains("shard.json"), "{e}");
    let o = lashsim().arg("sweep").arg(&file).args(["--shard", "4/3"]).output().unwrap();
    assert!(!o.status.success());
    assert!(String::from_utf8_lossy(&o.stderr).contains("1 <= K <= N"));
    // Far more shards than cases: the twelve cases take the first twelve, the rest are empty,
    // and nothing is allocated per shard.
    let many = tmp("refuse-many");
    let _ = std::fs::remove_dir_all(&many);
    run_ok(lashsim().arg("sweep").arg(&file).args(["--shard", "13/1000000000000", "--out"]).arg(&many));
    let m: Value = serde_json::from_str(&std::fs::read_to_string(many.join("shard.json")).unwrap()).unwrap();
    assert_eq!(m["assigned"].as_array().unwrap().len(), 0);
}

/// A resumed sweep takes a finished case only if this sweep file, its base scenario and this
/// build made it. Before, a case counted as done when its overrides matched, so editing the
/// base scenario file (or rebuilding lashsim with other physics) and running again without
/// `--fresh` kept the old rows: one table mixing two physics, with nothing to tell. Now such
/// cases run again and the sweep says why; the merge of shards refuses a case its shard's
/// build did not make.
#[test]
fn a_resumed_sweep_reruns_cases_made_by_another_build_or_base_scenario() {
    let _bus = common::shared();
    let dir = tmp("provenance");
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = dir.join("base.toml");
    let paper = String::from_utf8(run_ok(lashsim().arg("scenario")).stdout).unwrap();
    assert!(paper.contains("height_m = 4.725"));
    std::fs::write(&base, &paper).unwrap();
    let file = dir.join("provenance.toml");
    std::fs::write(
        &file,
        "name = \"provenance\"\nbase = \"base.toml\"\nset = [\"motion.regular-wave.heading_deg=90.0\", \"solver.duration_s=30\"]\n\
         [[axis]]\nfield = \"motion.regular-wave.period_s\"\nvalues = [9.0, 10.0, 11.0]\n",
    )
    .unwrap();
    let out = dir.join("out");
    let sweep = || {
        let o = run_ok(lashsim().arg("sweep").arg(&file).args(["--workers", "1", "--out"]).arg(&out));
        (String::from_utf8_lossy(&o.stderr).to_string(), std::fs::read(out.join("results.json")).unwrap())
    };
    let (_, first) = sweep();
    let rows: Vec<Value> = serde_json::from_slice(&first).unwrap();
    let made = &rows[0]["provenance"];
    assert_eq!(made["version"], env!("CARGO_PKG_VERSION"));
    assert!(!made["fingerprint"].as_str().unwrap().is_empty(), "{made}");

    // Unchanged: everything is finished.
    let (err, again) = sweep();
    assert!(err.contains("3 finished before, 0 to run") && !err.contains("running them again"), "{err}");
    assert_eq!(again, first);

    // One case from another build, one from before lashsim kept provenance: both run again,
    // and the table is the same as before (same sweep, same build).
    let case_file = |i: usize| {
        let id = rows[i]["case"]["id"].as_str().unwrap().to_string();
        out.join("cases").join(format!("{id}.json"))
    };
    let mut older: Value = serde_json::from_slice(&std::fs::read(case_file(0)).unwrap()).unwrap();
    older["provenance"]["version"] = Value::from("0.0.1");
    std::fs::write(case_file(0), serde_json::to_string(&older).unwrap()).unwrap();
    let mut unknown: Value = serde_json::from_slice(&std::fs::read(case_file(1)).unwrap()).unwrap();
    unknown.as_object_mut().unwrap().remove("provenance");
    std::fs::write(case_file(1), serde_json::to_string(&unknown).unwrap()).unwrap();
    // As those builds would have written them: the manifest vouching for each file (an edit
    // it does not vouch for is refused: `edited_case_files_and_another_sweeps_directory_are_refused`).
    let manifest = out.join("sweep.json");
    let mut m: Value = serde_json::from_str(&std::fs::read_to_string(&manifest).unwrap()).unwrap();
    for i in [0, 1] {
        use sha2::Digest as _;
        let d: String =
            sha2::Sha256::digest(std::fs::read(case_file(i)).unwrap()).iter().map(|b| format!("{b:02x}")).collect();
        m["digests"][rows[i]["case"]["id"].as_str().unwrap()] = Value::from(d);
    }
    std::fs::write(&manifest, serde_json::to_string(&m).unwrap()).unwrap();
    let (err, again) = sweep();
    assert!(err.contains("2 finished case(s) were made by another build"), "{err}");
    assert!(err.contains("lashsim 0.0.1") && err.contains("1 finished before, 2 to run"), "{err}");
    assert_eq!(again, first);

    // The base scenario edited (waves 4.725 m to 3 m high), the sweep file not: every case
    // runs again, and the table is the new physics', as a fresh sweep makes it.
    std::fs::write(&base, paper.replacen("height_m = 4.725", "height_m = 3.0", 1)).unwrap();
    let (err, edited) = sweep();
    assert!(
        err.contains("3 finished case(s) were made by another build or from another version of the sweep file"),
        "{err}"
    );
    assert!(err.contains("0 finished before, 3 to run"), "{err}");
    assert_ne!(edited, first);
    let fresh = dir.join("fresh");
    run_ok(lashsim().arg("sweep").arg(&file).args(["--workers", "1", "--out"]).arg(&fresh));
    assert_eq!(edited, std::fs::read(fresh.join("results.json")).unwrap());

    // A shard's case made by another build: the merge refuses it, naming case and shard.
    let shard = dir.join("shard");
    run_ok(lashsim().arg("sweep").arg(&file).args(["--shard", "1/1", "--out"]).arg(&shard));
    let m: Value = serde_json::from_slice(&std::fs::read(shard.join("shard.json")).unwrap()).unwrap();
    let id = m["cases"][2].as_str().unwrap();
    let p = shard.join("cases").join(format!("{id}.json"));
    let mut r: Value = serde_json::from_slice(&std::fs::read(&p).unwrap()).unwrap();
    r["provenance"]["revision"] = Value::from("0123456789ab");
    let text = serde_json::to_string(&r).unwrap();
    std::fs::write(&p, &text).unwrap();
    // Vouched for by its manifest, as that build would have written it.
    let mut m = m.clone();
    {
        use sha2::Digest as _;
        m["digests"][id] =
            Value::from(sha2::Sha256::digest(&text).iter().map(|b| format!("{b:02x}")).collect::<String>());
    }
    std::fs::write(shard.join("shard.json"), serde_json::to_string(&m).unwrap()).unwrap();
    let o = lashsim().args(["sweep", "merge"]).arg(&shard).arg("--out").arg(dir.join("merged")).output().unwrap();
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success(), "{e}");
    assert!(e.contains(&format!("case 2 ({id}) in shard 1/1")) && e.contains("revision 0123456789ab"), "{e}");
    assert!(e.contains("run the shard again"), "{e}");
}

/// Issue 31, N4 and N16 (reproducers R4 and `sweep_tamper.sh`): a case file edited after its
/// shard wrote it (a peak set to 999 kN, a forged verdict) used to be merged, and a resumed
/// sweep took it as done. Each manifest now records every case file's SHA-256 as it is
/// written; merge and resume refuse a case whose file does not match, naming the file. And a
/// sweep's `--out` that holds another sweep's results is refused unless `--overwrite`.
#[test]
fn edited_case_files_and_another_sweeps_directory_are_refused() {
    let _bus = common::shared();
    let file = shard_sweep("tamper", "4.0");
    let dirs: Vec<PathBuf> = (1..=2).map(|k| tmp(&format!("tamper-{k}"))).collect();
    for (k, d) in dirs.iter().enumerate() {
        let _ = std::fs::remove_dir_all(d);
        run_ok(lashsim().arg("sweep").arg(&file).args(["--shard", &format!("{}/2", k + 1), "--out"]).arg(d));
    }
    let m: Value = serde_json::from_str(&std::fs::read_to_string(dirs[1].join("shard.json")).unwrap()).unwrap();
    let i = m["assigned"][0].as_u64().unwrap() as usize;
    let id = m["cases"][i].as_str().unwrap().to_string();
    let case = dirs[1].join("cases").join(format!("{id}.json"));
    assert_eq!(m["digests"].as_object().unwrap().len(), m["assigned"].as_array().unwrap().len(), "{m}");
    let original = std::fs::read_to_string(&case).unwrap();
    let merged = tmp("tamper-merged");
    let _ = std::fs::remove_dir_all(&merged);
    run_ok(lashsim().args(["sweep", "merge"]).args(&dirs).arg("--out").arg(&merged));
    // Edits as the campaign made them: L4's peak to 999 kN; the verdict turned.
    let mut v: Value = serde_json::from_str(&original).unwrap();
    let l4 = v["lashings"].as_array_mut().unwrap().iter_mut().find(|l| l["id"] == "L4").unwrap();
    l4["peak_kn"] = serde_json::json!(999.0);
    let peak_edit = serde_json::to_string(&v).unwrap();
    let flipped = original.replacen("\"holds\":true", "\"holds\":false", 1);
    assert_ne!(flipped, original, "the case file has a verdict to turn: {original}");
    for edited in [peak_edit, flipped] {
        std::fs::write(&case, &edited).unwrap();
        let o =
            lashsim().args(["sweep", "merge"]).args(&dirs).arg("--out").arg(tmp("tamper-merged2")).output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(!o.status.success(), "an edited case file was merged");
        assert!(e.contains(&case.display().to_string()) && e.contains("was edited since"), "{e}");
        // Resuming that shard refuses it too, rather than take it as done.
        let o = lashsim().arg("sweep").arg(&file).args(["--shard", "2/2", "--out"]).arg(&dirs[1]).output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(
            !o.status.success() && e.contains(&format!("case {i} ({id})")) && e.contains("was edited since"),
            "{e}"
        );
    }
    std::fs::write(&case, &original).unwrap();
    run_ok(lashsim().args(["sweep", "merge"]).args(&dirs).arg("--out").arg(tmp("tamper-merged3")));
    // Another sweep in the merged tables' directory, and in a shard's: refused; with
    // --overwrite, it replaces them.
    let other = shard_sweep("tamper-other", "5.0");
    for d in [&merged, &dirs[0]] {
        let o = lashsim().arg("sweep").arg(&other).arg("--out").arg(d).output().unwrap();
        let e = String::from_utf8_lossy(&o.stderr).into_owned();
        assert!(!o.status.success() && e.contains("a directory of its own, or --overwrite"), "{e}");
    }
    let o = lashsim().arg("sweep").arg(&other).arg("--out").arg(&merged).arg("--overwrite").output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}
