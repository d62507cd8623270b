//! Studies (issue 7): the paper's section 6 reproduced through `lashsim sweep`, the
//! prescriptive check per case, resuming, bad sweep files, and the sample recording.

mod common;

use common::{lashsim, serial};

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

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
    assert_eq!(head.last(), Some(&"statistics_from_s"));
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

fn axis(r: &Value) -> f64 {
    r["case"]["axes"][0]["number"].as_f64().unwrap()
}

fn peak(r: &Value, id: &str) -> f64 {
    r["lashings"].as_array().unwrap().iter().find(|l| l["id"] == id).unwrap()["peak_kn"].as_f64().unwrap()
}

/// The largest lashing load of a case.
fn load(r: &Value) -> f64 {
    r["lashings"].as_array().unwrap().iter().map(|l| l["peak_kn"].as_f64().unwrap()).fold(0.0, f64::max)
}

#[test]
fn study_b_peaks_at_the_roll_resonance_period() {
    let _g = serial();
    let rows = sweep("beam-period.toml");
    assert_eq!(rows.len(), 21);
    let (t, l) = rows.iter().map(|r| (axis(r), load(r))).fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    for r in &rows {
        println!("T = {:5.1} s  largest peak {:6.2} kN", axis(r), load(r));
    }
    // The ship's roll period is 10 s (Table 1's decay test); in beam seas encounter = wave period.
    println!("largest load {l:.2} kN at T = {t} s; the roll resonance is at 10 s");
    assert!((t - 10.0).abs() <= 0.5 + 1e-9, "peak at {t} s");
    // Growing up to resonance and falling after it.
    let at = |p: f64| rows.iter().find(|r| (axis(r) - p).abs() < 1e-9).map(load).unwrap();
    assert!(at(7.0) < at(9.0) && at(9.0) < at(10.0), "grows towards resonance");
    assert!(at(10.0) > at(12.0) && at(12.0) > at(14.0) && at(14.0) > at(16.0), "falls after it");
}

#[test]
fn study_a_is_largest_in_beam_seas() {
    let _g = serial();
    let rows = sweep("heading.toml");
    assert_eq!(rows.len(), 7);
    for r in &rows {
        println!("heading {:5.1} deg  largest peak {:6.2} kN", axis(r), load(r));
    }
    let (h, _) = rows.iter().map(|r| (axis(r), load(r))).fold((0.0, 0.0), |a, b| if b.1 > a.1 { b } else { a });
    assert_eq!(h, 90.0, "beam seas give the largest load");
}

#[test]
fn study_c_grows_from_position_1_to_4_and_the_findings_on_sides_hold() {
    let _g = serial();
    let rows = sweep("positions.toml");
    assert_eq!(rows.len(), 4);
    // The paper's Figure 22 shows lashing 4, left and right.
    for id in ["L4", "R4"] {
        let p: Vec<f64> = rows.iter().map(|r| peak(r, id)).collect();
        println!("{id} peak at positions 1-4: {p:.2?} kN");
        assert!(p.windows(2).all(|w| w[1] > w[0]), "{id}: {p:?}");
    }
    // Finding 4: lashing 1 left and right differ, the waves coming from port. Finding 5: the
    // lashings of one side do not share the load equally, unlike the prescriptive check.
    for r in &rows {
        let (l1, r1) = (peak(r, "L1"), peak(r, "R1"));
        assert!((l1 - r1).abs() > 0.1 * l1.max(r1), "L1 {l1} against R1 {r1}");
        for side in ["L", "R"] {
            let p: Vec<f64> = (1..=4).map(|i| peak(r, &format!("{side}{i}"))).collect();
            let (lo, hi) = (p.iter().copied().fold(f64::MAX, f64::min), p.iter().copied().fold(0.0, f64::max));
            assert!(hi > 1.5 * lo, "{side} lashings: {p:?}");
        }
    }
}

#[test]
fn each_case_carries_the_lashsim_csm_result_for_that_case() {
    let _g = serial();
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
        verdicts.insert(
            r["case"]["axes"][0]["label"].as_str().unwrap().to_string(),
            r["csm"]["worst_margin"].as_f64().unwrap(),
        );
    }
    println!("CSM worst margin by position: {verdicts:?}");
    // The check depends on the stowage: positions 2 and 3 share a row of Table 6 and 0.9 L.
    assert_eq!(verdicts["2"], verdicts["3"]);
    assert_ne!(verdicts["1"], verdicts["2"]);
    assert_ne!(verdicts["3"], verdicts["4"]);
}

#[test]
fn an_interrupted_sweep_resumes_and_ends_with_the_same_table() {
    let _g = serial();
    let file = tmp("resume.toml");
    std::fs::write(
        &file,
        "name = \"resume\"\nset = [\"motion.regular-wave.heading_deg=90.0\", \"solver.duration_s=900\"]\n\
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
    let deadline = Instant::now() + Duration::from_secs(60);
    while count(&a) < 2 && Instant::now() < deadline {
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().unwrap();
    child.wait().unwrap();
    let finished = count(&a);
    assert!((2..6).contains(&finished), "{finished} cases finished before the kill");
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
    let _g = serial();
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
    let _g = serial();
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
    assert!(String::from_utf8_lossy(&info.stdout).contains("4501"));
    for (cmd, flag) in [("export", "--csv"), ("plot", "--out")] {
        let o = lashsim().arg(cmd).arg(&sample).arg(flag).arg(tmp(&format!("sample-{cmd}"))).output().unwrap();
        assert!(o.status.success() && o.stderr.is_empty(), "{cmd}: {}", String::from_utf8_lossy(&o.stderr));
    }
}

#[test]
fn the_number_of_lashings_and_their_stiffness_are_axes_and_cases_can_be_recorded() {
    let _g = serial();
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
    let _g = serial();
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
