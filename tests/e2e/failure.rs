//! Issue 17 at the command line: the verdict as the exit status, recorded events that
//! third-party readers decode, and one verdict in every command.

use crate::common;

use std::ops::ControlFlow;

use crate::common::paper;

use lashsim_model::EventKind;
use lashsim_run::run_until;

/// The unbroken run's largest tension of each lashing, N.
fn run_maxima(overrides: &[&str]) -> Vec<f64> {
    let mut max = vec![0.0f64; 8];
    let built = paper(overrides);
    run_until(&built, built.steps, |s| {
        for (m, l) in max.iter_mut().zip(&s.out.lashings) {
            *m = m.max(l.tension);
        }
        ControlFlow::Continue(())
    })
    .unwrap();
    max
}

/// Acceptance 5 and 6: progressive failure, and `--check`. L3's breaking load is just below
/// its unbroken peak, and L2's is above its own unbroken peak but below what it carries once L3
/// has gone (5 % above it: on the flexible chassis L2 takes more than that within 0.1 s of L3
/// parting; on the rigid chassis 1.9 times): L3 parts first, then L2. The events come in that
/// order, the verdict names L3, and `--check` makes the exit status 1. A holding run exits 0
/// and bad input 2, for `simulate` and for `csm`.
#[test]
fn failure_progresses_and_check_makes_the_verdict_the_exit_status() {
    let base = ["solver.duration_s=140", "lashings[1].msl_kn=5", "lashings[2].msl_kn=5"];
    let max = run_maxima(&base);
    let sets = [
        "solver.duration_s=140".to_string(),
        "lashings[1].msl_kn=5".into(),
        "lashings[2].msl_kn=5".into(),
        "verdict.criterion=breaking-load".into(),
        format!("lashings[2].breaking_load_kn={}", 0.97 * max[2] / 1e3),
        format!("lashings[1].breaking_load_kn={}", 1.05 * max[1] / 1e3),
    ];
    let refs: Vec<&str> = sets.iter().map(String::as_str).collect();
    let f = run_until(&paper(&refs), 14_000, |_| ControlFlow::Continue(())).unwrap();
    let parted: Vec<(usize, f64)> =
        f.outcome.events.iter().filter(|e| e.kind == EventKind::LashingParted).map(|e| (e.index, e.t)).collect();
    eprintln!("parted (lashing, s): {parted:?}");
    assert_eq!(parted.iter().map(|p| p.0).collect::<Vec<_>>(), [2, 1], "L3 then L2");
    assert!(parted[0].1 < parted[1].1);

    let mut cmd = common::lashsim();
    cmd.arg("simulate").arg("--check");
    for s in &sets {
        cmd.arg("--set").arg(s);
    }
    let out = cmd.output().unwrap();
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}\n{}", String::from_utf8_lossy(&out.stderr));
    let verdict = stdout.lines().find(|l| l.starts_with("FAILS:")).expect("a FAILS line");
    assert!(verdict.contains("lashing L3 parted"), "{verdict}");
    let l3 = stdout.find("lashing-parted   L3").expect("L3's event");
    let l2 = stdout.find("lashing-parted   L2").expect("L2's event");
    assert!(l3 < l2, "{stdout}");
    // The same run without --check: the verdict is printed, the exit status is 0.
    let mut plain = common::lashsim();
    plain.arg("simulate");
    for s in &sets {
        plain.arg("--set").arg(s);
    }
    assert_eq!(plain.output().unwrap().status.code(), Some(0));

    let code = |args: &[&str]| common::lashsim().args(args).output().unwrap().status.code();
    assert_eq!(code(&["simulate", "--check", "--set", "solver.duration_s=30"]), Some(0), "a holding run");
    assert_eq!(code(&["simulate", "--check", "--set", "lashings[0].msl_kn=-1"]), Some(2), "bad input");
    assert_eq!(code(&["simulate", "--set", "lashings[0].msl_kn=-1"]), Some(1), "bad input without --check");
    assert_eq!(code(&["csm", "--check"]), Some(0), "the paper's trailer holds by the Code");
    assert_eq!(code(&["csm", "--check", "no-such-file.toml"]), Some(2), "bad input");
    // A unit whose lashings are a tenth as strong fails the Code's balances.
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cargo-unit.toml")).unwrap();
    let weak = common::tmp_in("failure", "weak-unit.toml");
    std::fs::write(&weak, text.replace("msl_kn = 100.0", "msl_kn = 5.0").replace("msl_kn = 80.0", "msl_kn = 4.0"))
        .unwrap();
    let out = common::lashsim().args(["csm", "--check"]).arg(&weak).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stdout));
    assert!(String::from_utf8_lossy(&out.stderr).contains("FAILS"));
    assert_eq!(common::lashsim().arg("csm").arg(&weak).output().unwrap().status.code(), Some(0), "without --check");
    // And a sweep: bad input is 2 (a sweep whose holding cases' --check is 0 is in
    // tests/e2e/sweep.rs beside the failing one).
    let bad_sweep = common::tmp_in("failure", "bad-sweep.toml");
    std::fs::write(&bad_sweep, "name = \"bad\"\n[[axis]]\nfield = \"solver.duration_s\"\nvalues = [-1.0]\n").unwrap();
    assert_eq!(code(&["sweep", "--check", bad_sweep.to_str().unwrap()]), Some(2), "bad sweep input");
}

/// Acceptance 7: a recording holds the events on `lashsim/<run>/trailer/events`, one message
/// per event, and the third-party Python readers (`mcap`, `mcap-ros2-support`) decode them from
/// the recorded `ros2msg` schema alone, with the values the run reported. `info` lists them.
#[test]
fn events_are_recorded_and_third_party_readers_decode_them() {
    let base = ["solver.duration_s=60", "lashings[2].msl_kn=10"];
    let max = run_maxima(&base);
    let sets = [
        "solver.duration_s=60".to_string(),
        "lashings[2].msl_kn=10".into(),
        format!("lashings[2].breaking_load_kn={}", 0.97 * max[2] / 1e3),
    ];
    let refs: Vec<&str> = sets.iter().map(String::as_str).collect();
    let f = run_until(&paper(&refs), 6000, |_| ControlFlow::Continue(())).unwrap();
    assert!(!f.outcome.events.is_empty());
    let path = common::tmp_in("failure", "events.mcap");
    let mut cmd = common::lashsim();
    cmd.args(["simulate", "--run", "ev", "--overwrite", "--out"]).arg(&path);
    for s in &sets {
        cmd.arg("--set").arg(s);
    }
    let out = cmd.output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let d = common::decode_topics_with_python(&path, &["trailer/events"]);
    let events = d["messages"]["lashsim/ev/trailer/events"].as_array().expect("the events channel").clone();
    assert_eq!(events.len(), f.outcome.events.len(), "{events:?}");
    let kinds: Vec<&str> = lashsim_model::EventKind::ALL.iter().map(|k| k.name()).collect();
    for (got, want) in events.iter().zip(&f.outcome.events) {
        assert_eq!(got["t"].as_f64().unwrap(), want.t, "bit for bit");
        assert_eq!(got["value"].as_f64().unwrap(), want.value);
        assert_eq!(kinds[got["kind"].as_u64().unwrap() as usize], want.kind.name());
        assert_eq!(got["index"].as_u64().unwrap() as usize, want.index);
    }
    let parted = events.iter().find(|e| e["kind"] == 0).expect("the parting");
    assert_eq!(parted["subject"], "L3");
    assert!(d["schemas"]["lashsim/ev/trailer/events"][2].as_str().unwrap().contains("float64 value"));
    let info = common::lashsim().arg("info").arg(&path).output().unwrap();
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(text.contains("lashing-parted   L3"), "{text}");
    // `plot` marks the parting on L3's tension.
    let figs = common::tmp_in("failure", "figs");
    let out = common::lashsim().arg("plot").arg(&path).arg("--out").arg(&figs).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let svg = std::fs::read_to_string(figs.join("lashing-tensions.svg")).unwrap();
    assert!(svg.contains("lashing-parted at"), "no marker in the figure");
    // `replay` republishes the events, and `echo trailer/events` prints them as they come.
    let _bus = common::shared();
    let run = format!("ev-replay-{}", std::process::id());
    let echo = common::lashsim()
        .args(["echo", "trailer/events", "--run", &run, "--wait", "20"])
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let replay = common::lashsim().arg("replay").arg(&path).args(["--run", &run, "--speed", "20"]).output().unwrap();
    assert!(replay.status.success(), "{}", String::from_utf8_lossy(&replay.stderr));
    let printed = echo.wait_with_output().unwrap();
    let lines = String::from_utf8_lossy(&printed.stdout);
    assert!(lines.contains("kind=lashing-parted subject=\"L3\""), "{lines}");
}

/// The verdict block of a command's output: from `verdict` to the prescriptive line.
fn verdict_block(stdout: &[u8]) -> String {
    let text = String::from_utf8_lossy(stdout);
    let start = text.find("verdict   criterion").unwrap_or_else(|| panic!("no verdict in:\n{text}"));
    let end = text[start..].find("prescriptive").map_or(text.len(), |e| start + e);
    text[start..end].to_string()
}

/// One verdict everywhere: `simulate`, `launch` (three processes over iceoryx2, the verdict
/// from its recording) and `replay --resimulate` print the same block for the same run, and
/// `--check` makes it the exit status of each. A run whose cargo is lost ends there in the
/// co-simulation too, with a complete recording.
#[test]
fn one_verdict_in_every_command() {
    let _bus = common::shared();
    let base = ["solver.duration_s=60", "lashings[1].msl_kn=10", "lashings[2].msl_kn=10"];
    let max = run_maxima(&base);
    let mut sets: Vec<String> = base.iter().map(|s| s.to_string()).collect();
    sets.push("verdict.criterion=breaking-load".into());
    sets.push(format!("lashings[2].breaking_load_kn={}", 0.97 * max[2] / 1e3));
    let with_sets = |cmd: &mut std::process::Command| {
        for s in &sets {
            cmd.arg("--set").arg(s);
        }
    };
    let mut sim = common::lashsim();
    sim.args(["simulate", "--check"]);
    with_sets(&mut sim);
    let s = sim.output().unwrap();
    assert_eq!(s.status.code(), Some(1));
    let run = format!("verdict-{}", std::process::id());
    let rec = common::tmp_in("failure", "launch.mcap");
    let mut launch = common::lashsim();
    launch.args(["launch", "--check", "--overwrite", "--run", &run, "--out"]).arg(&rec);
    with_sets(&mut launch);
    let l = launch.output().unwrap();
    assert_eq!(l.status.code(), Some(1), "{}", String::from_utf8_lossy(&l.stderr));
    assert_eq!(verdict_block(&l.stdout), verdict_block(&s.stdout), "launch and simulate disagree");
    assert!(verdict_block(&l.stdout).contains("FAILS: breaking-load criterion, lashing L3 parted"));
    let again = common::tmp_in("failure", "resimulated.mcap");
    let r = common::lashsim()
        .arg("replay")
        .arg(&rec)
        .args(["--resimulate", "--check", "--overwrite", "--out"])
        .arg(&again)
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(1), "{}", String::from_utf8_lossy(&r.stderr));
    assert_eq!(verdict_block(&r.stdout), verdict_block(&s.stdout), "replay --resimulate and simulate disagree");
    // A holding run exits 0, bad input 2.
    let ok = common::lashsim()
        .args(["launch", "--check", "--overwrite", "--run", &run, "--set", "solver.duration_s=20", "--out"])
        .arg(&rec)
        .output()
        .unwrap();
    assert_eq!(ok.status.code(), Some(0), "{}", String::from_utf8_lossy(&ok.stderr));
    let bad = common::lashsim()
        .args(["launch", "--check", "--run", &run, "--set", "lashings[0].msl_kn=-1", "--out"])
        .arg(&rec)
        .output()
        .unwrap();
    assert_eq!(bad.status.code(), Some(2));
    // The cargo lost in the co-simulation: the run ends there, the recording is complete.
    let lost = common::lashsim()
        .args(["launch", "--overwrite", "--run", &run, "--out"])
        .arg(&rec)
        .args(["--set", "lashings=[]", "--set", "motion={ static = { heel_deg = 15.0, ramp_s = 2.0 } }"])
        .args(["--set", "trailer.supports[0].friction_coefficient=0.05"])
        .args(["--set", "trailer.supports[1].friction_coefficient=0.05", "--set", "solver.duration_s=30"])
        .output()
        .unwrap();
    assert_eq!(lost.status.code(), Some(0), "{}", String::from_utf8_lossy(&lost.stderr));
    assert!(String::from_utf8_lossy(&lost.stdout).contains("the cargo was lost at"));
    let info = common::lashsim().arg("info").arg(&rec).output().unwrap();
    let text = String::from_utf8_lossy(&info.stdout);
    assert!(text.contains("complete  yes"), "{text}");
    assert!(text.contains("cargo-lost"), "{text}");
}
