//! The co-simulation at the process boundary (issue 5): three real processes over iceoryx2
//! shared memory, supervised by `lashsim launch`.

use crate::common;

use crate::common::{Launch, kill, lashsim, release, summary, wait_for_pid, wait_for_recorded};

use std::collections::BTreeMap;

fn tmp(name: &str) -> std::path::PathBuf {
    common::tmp_in("cosim", name)
}

fn run_id(tag: &str) -> String {
    format!("t{}-{tag}", std::process::id())
}

/// Every message of the per-step channels of a recording, per channel suffix (after
/// `lashsim/<run>/`): (sequence, log_time, data). The 3D scene (a message every tenth step)
/// is left to [`read_scene`].
fn read(path: &std::path::Path) -> BTreeMap<String, Vec<(u32, u64, Vec<u8>)>> {
    let mut all = read_all(path);
    all.retain(|topic, _| !topic.starts_with("scene/"));
    all
}

/// The 3D scene's channels of a recording, as [`read`] gives the others.
fn read_scene(path: &std::path::Path) -> BTreeMap<String, Vec<(u32, u64, Vec<u8>)>> {
    let mut all = read_all(path);
    all.retain(|topic, _| topic.starts_with("scene/"));
    all
}

fn read_all(path: &std::path::Path) -> BTreeMap<String, Vec<(u32, u64, Vec<u8>)>> {
    let bytes = std::fs::read(path).unwrap();
    assert!(bytes.len() > 8, "{}: {} bytes", path.display(), bytes.len());
    let mut out: BTreeMap<String, Vec<(u32, u64, Vec<u8>)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let Ok(m) = m else { break };
        let topic = m.channel.topic.splitn(3, '/').nth(2).unwrap().to_string();
        // The per-step channels only: the run description (one message) is checked apart.
        if topic == lashsim_messages::DESCRIPTION_TOPIC {
            continue;
        }
        out.entry(topic).or_default().push((m.sequence, m.log_time, m.data.to_vec()));
    }
    out
}

fn launch(args: &[&str]) -> std::process::Output {
    lashsim().arg("launch").args(args).output().unwrap()
}

/// Acceptance 2: `launch` and `simulate` on one scenario record byte-identical payloads,
/// channel by channel.
#[test]
fn launch_and_simulate_record_identical_payloads() {
    let _bus = common::shared();
    let (a, b) = (tmp("launch.mcap"), tmp("simulate.mcap"));
    let out = launch(&["--run", &run_id("same"), "--set", "solver.duration_s=30", "--out", a.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out =
        lashsim().args(["simulate", "--set", "solver.duration_s=30", "--out", b.to_str().unwrap()]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let (ra, rb) = (read(&a), read(&b));
    assert_eq!(ra.keys().collect::<Vec<_>>(), rb.keys().collect::<Vec<_>>());
    for (topic, msgs) in &ra {
        assert_eq!(msgs.len(), 3001, "{topic}");
        assert!(msgs == &rb[topic], "{topic}: payloads differ between launch and simulate");
    }
    // The scene too: drawn by the recorder node from the messages it received, by `simulate`
    // from the ones it made.
    let (sa, sb) = (read_scene(&a), read_scene(&b));
    assert_eq!(sa.keys().collect::<Vec<_>>(), ["scene/entities", "scene/transforms"]);
    for (topic, msgs) in &sa {
        assert_eq!(msgs.len(), 301, "{topic}");
        assert!(msgs == &sb[topic], "{topic}: the scene differs between launch and simulate");
    }
}

/// Acceptance 1: over 10⁵ steps every sample reaches the trailer node and every message
/// reaches the file: counts equal the steps, sequences contiguous.
#[test]
fn a_hundred_thousand_steps_arrive_complete_and_in_order() {
    let _bus = common::shared();
    let path = tmp("long.mcap");
    let out = launch(&["--run", &run_id("long"), "--set", "solver.duration_s=1000", "--out", path.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let r = read(&path);
    assert_eq!(r.len(), 4);
    // And the run's description, once, naming the lashings as the scenario does.
    let bytes = std::fs::read(&path).unwrap();
    let described: Vec<_> = mcap::MessageStream::new(&bytes)
        .unwrap()
        .filter_map(Result::ok)
        .filter(|m| m.channel.topic.ends_with("/run/description"))
        .collect();
    assert_eq!(described.len(), 1);
    let d = <lashsim_messages::RunDescriptionMsg as lashsim_messages::Message>::read_cdr(&described[0].data).unwrap();
    assert_eq!(d.lashing_ids(), ["L1", "L2", "L3", "L4", "R1", "R2", "R3", "R4"]);
    for (topic, msgs) in &r {
        assert_eq!(msgs.len(), 100_001, "{topic}");
        for (k, (seq, time, _)) in msgs.iter().enumerate() {
            assert_eq!(*seq as usize, k, "{topic}");
            assert_eq!(*time, k as u64 * 10_000_000, "{topic}");
        }
    }
    let s = summary(&path);
    assert_eq!(s["completed"], "true");
    assert_eq!(s["messages.trailer/lashings"], "100001");
    // What launch prints its peaks from: the summary record read through the footer and the
    // summary section alone (issue 31, N7), the same as the mcap crate's whole-file reader.
    assert_eq!(lashsim_recording::read::summary_metadata(&path, "lashsim.summary").unwrap(), Some(s));
}

/// A device as the recording (`--out /dev/null`) is a sink: the run completes and says that
/// its peaks are not read back (issue 31, N10: it used to exit 1 after a good run).
#[test]
fn a_device_as_the_recording_is_a_sink() {
    let _bus = common::shared();
    let out = launch(&["--run", &run_id("sink"), "--set", "solver.duration_s=5", "--out", "/dev/null"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    assert!(err.contains("/dev/null is not a file: the peaks are not read back"), "{err}");
    assert!(String::from_utf8_lossy(&out.stdout).contains("lashings hold"));
}

/// No process of run `run` is left.
fn none_left(run: &str) {
    common::none_left(&format!("--run {run}"));
}

/// Acceptance 5a: killing the trailer node mid-run makes `launch` exit non-zero naming it;
/// the recording is valid up to the failure, summary included.
#[test]
fn a_killed_trailer_node_is_named_and_the_recording_survives() {
    let _bus = common::shared();
    let run = run_id("killtrailer");
    let path = tmp("killtrailer.mcap");
    // Mid-run: held at step 1300 of 6000, once the recorder has flushed its first two chunks
    // (it hands the writer 250 steps at a time, which closes a chunk every 500: steps 0 to
    // 1000 are on disk once step 1249 has reached it).
    let held = Launch::held(&run, "60", &path, 1300, None, &[]);
    let pid = wait_for_pid(&format!("lashsim-trailer-dynamics --run {run}"));
    wait_for_recorded(&path, "trailer/lashings", 1000);
    kill(pid, "-KILL");
    let (status, err) = held.finish();
    assert!(!status.success());
    assert!(err.contains("the trailer-dynamics node failed with signal 9 (SIGKILL)"), "{err}");
    none_left(&run);
    let r = read(&path);
    let n = r["trailer/lashings"].len();
    assert!((1001..=1301).contains(&n), "{n} steps recorded");
    let s = summary(&path);
    assert_eq!(s["completed"], "false");
    assert_eq!(s["messages.trailer/lashings"], n.to_string());
}

/// Acceptance 5b: a recorder killed with SIGKILL leaves a file that reads back up to its last
/// flushed chunk.
#[test]
fn a_recorder_killed_with_sigkill_leaves_a_readable_file() {
    let _bus = common::shared();
    let run = run_id("killrec");
    let path = tmp("killrec.mcap");
    let held = Launch::held(&run, "60", &path, 1250, None, &[]);
    let pid = wait_for_pid(&format!("lashsim-recorder --run {run}"));
    // Two chunks of 500 steps flushed: what the killed recorder must leave readable.
    wait_for_recorded(&path, "ship/motion", 1000);
    kill(pid, "-KILL");
    let (status, err) = held.finish();
    assert!(!status.success());
    assert!(err.contains("the recorder node failed with signal 9"), "{err}");
    none_left(&run);
    let r = read(&path);
    let n = r.get("ship/motion").map_or(0, |v| v.len());
    assert!((1001..=1251).contains(&n), "{n} messages readable");
    for (k, (seq, _, _)) in r["ship/motion"].iter().enumerate() {
        assert_eq!(*seq as usize, k);
    }
}

/// Acceptance 6: a run killed with SIGKILL leaves shared memory behind; the next launch with
/// the same id still starts and cleans it up.
#[test]
fn shared_memory_left_by_sigkill_is_cleaned_by_the_next_launch() {
    // Alone on the bus: another launch's start-up cleanup of these dead nodes, racing this
    // one's, would leave it looking at half-removed services.
    let _bus = common::serial();
    let run = run_id("stale");
    let path = tmp("stale.mcap");
    let mut held = Launch::held(&run, "60", &path, 100, None, &[]);
    let pids: Vec<u32> = ["recorder", "trailer-dynamics", "ship-motion"]
        .iter()
        .map(|n| wait_for_pid(&format!("lashsim-{n} --run {run}")))
        .collect();
    held.child.kill().unwrap();
    for p in pids {
        kill(p, "-KILL");
    }
    let _ = held.finish();
    none_left(&run);
    let out = launch(&["--run", &run, "--set", "solver.duration_s=5", "--overwrite", "--out", path.to_str().unwrap()]);
    // It starts and completes on the same run id. (Which launch removes the dead nodes'
    // shared memory depends on the tests running beside this one; every launch cleans first.)
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(read(&path)["ship/motion"].len(), 501);
    assert_eq!(summary(&path)["completed"], "true");
}

/// Two runs with different ids coexist; a second run with a live id is refused.
#[test]
fn runs_are_separated_by_id() {
    let _bus = common::shared();
    let (r1, r2) = (run_id("one"), run_id("two"));
    let (p1, p2) = (tmp("one.mcap"), tmp("two.mcap"));
    let go = tmp("one.release");
    // Run one held at step 1000 of 2000 while the others try.
    let a = Launch::held(&r1, "20", &p1, 1000, Some(&go), &[]);
    let same = launch(&["--run", &r1, "--set", "solver.duration_s=5", "--out", tmp("refused.mcap").to_str().unwrap()]);
    assert!(!same.status.success());
    assert!(String::from_utf8_lossy(&same.stderr).contains(&format!("a run with id `{r1}` is live")));
    let other = launch(&["--run", &r2, "--set", "solver.duration_s=5", "--out", p2.to_str().unwrap()]);
    assert!(other.status.success(), "{}", String::from_utf8_lossy(&other.stderr));
    release(&go);
    let (status, err) = a.finish();
    assert!(status.success(), "{err}");
    assert_eq!(read(&p1)["trailer/state"].len(), 2001);
    assert_eq!(read(&p2)["trailer/state"].len(), 501);
}

/// Acceptance 7: bad input is a clear error and leaves no process running.
#[test]
fn bad_input_starts_nothing() {
    let _bus = common::shared();
    let run = run_id("bad");
    let out = launch(&["no-such-scenario.toml", "--run", &run]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("no-such-scenario.toml: cannot read"));
    let bad = tmp("bad.toml");
    std::fs::write(&bad, "name = 1\n").unwrap();
    let out = launch(&[bad.to_str().unwrap(), "--run", &run]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("bad.toml:"));
    let out = launch(&["--run", &run, "--out", "/proc/nowhere/x.mcap"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("/proc/nowhere"));
    let empty = tmp("no-nodes");
    std::fs::create_dir_all(&empty).unwrap();
    let out =
        launch(&["--run", &run, "--nodes-dir", empty.to_str().unwrap(), "--out", tmp("x.mcap").to_str().unwrap()]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("node binary") && err.contains("not found"), "{err}");
    none_left(&run);
}

/// Acceptance 4: a lossy monitor that joins mid-run receives live data; the recorder's
/// counts are unchanged by it.
#[test]
fn a_lossy_monitor_joins_mid_run_without_slowing_it() {
    let _bus = common::shared();
    use iceoryx2::prelude::*;
    let run = run_id("monitor");
    let path = tmp("monitor.mcap");
    let go = tmp("monitor.release");
    // Mid-run: held at step 300 of 1600 while the monitor subscribes.
    let held = Launch::held(&run, "16", &path, 300, Some(&go), &[]);
    let node = lashsim_bus::make_node::<ipc::Service>("test-monitor").unwrap();
    let service = lashsim_bus::open_live::<ipc::Service, lashsim_messages::LashingsMsg>(&node, &run).unwrap();
    let sub = service.subscriber_builder().create().unwrap();
    release(&go);
    // A slow monitor: it takes what its buffer holds now and then, until the run has ended
    // (and once more after, for what was left in it).
    let mut steps = Vec::new();
    let take = |steps: &mut Vec<u64>| {
        while let Some(s) = sub.receive().unwrap() {
            steps.push(s.step);
        }
    };
    let mut held = held;
    while held.child.try_wait().unwrap().is_none() {
        take(&mut steps);
        std::thread::sleep(std::time::Duration::from_millis(20));
    }
    take(&mut steps);
    drop(sub);
    let (status, err) = held.finish();
    assert!(status.success(), "{err}");
    assert!(steps.len() >= 10, "the monitor received {} samples", steps.len());
    assert!(steps.windows(2).all(|w| w[1] > w[0]), "live samples arrive in order");
    assert!(steps[0] >= 300, "it joined mid-run (first step {})", steps[0]);
    // That it does not slow the run is a speed, measured by `cargo bench --bench cosim`, not
    // asserted here; what a test can hold is that it took nothing from the recorder.
    let r = read(&path);
    for (topic, msgs) in &r {
        assert_eq!(msgs.len(), 1601, "{topic}");
    }
}

/// The node loops are generic over the service type: the three run as threads of one process
/// over `local::Service`, and record what `simulate` records.
#[test]
fn node_loops_run_in_one_process_over_local_services() {
    let _bus = common::shared();
    use iceoryx2::prelude::*;
    let run = run_id("local");
    let scenario =
        lashsim_scenario::Scenario::parse(lashsim_scenario::PAPER_SCENARIO, "paper", &["solver.duration_s=5".into()])
            .unwrap();
    let built = std::sync::Arc::new(scenario.build("paper").unwrap());
    let steps = built.steps;
    let (r1, b1) = (run.clone(), built.clone());
    let recorder = std::thread::spawn(move || {
        let node = lashsim_bus::make_node::<local::Service>("rec").unwrap();
        let mut got = Vec::new();
        lashsim_recorder::recorder_node(
            &node,
            &r1,
            b1.steps,
            |_, (a, _, c, _, _)| {
                got.push((*a, *c));
                Ok(())
            },
            |_| {},
        )
        .unwrap();
        got
    });
    let (r2, b2) = (run.clone(), built.clone());
    let trailer = std::thread::spawn(move || {
        let node = lashsim_bus::make_node::<local::Service>("trailer").unwrap();
        lashsim_trailer_dynamics::trailer_node(&node, &r2, "paper", &b2, 1, None).unwrap();
    });
    let (r3, b3) = (run.clone(), built.clone());
    let ship = std::thread::spawn(move || {
        let node = lashsim_bus::make_node::<local::Service>("ship").unwrap();
        lashsim_ship_motion::ship_motion_node(
            &node,
            &r3,
            &b3,
            None,
            2,
            lashsim_ship_motion::ShipSource::Scenario,
            None,
        )
        .unwrap();
    });
    ship.join().unwrap();
    trailer.join().unwrap();
    let got = recorder.join().unwrap();
    let mut want = Vec::new();
    lashsim_run::run(&built, steps, |k, m, _, o| {
        want.push((lashsim_messages::ShipMotionMsg::new(k, m), lashsim_messages::LashingsMsg::new(k, o)));
    })
    .unwrap();
    assert_eq!(got.len(), 501);
    assert!(got == want, "the in-process co-simulation differs from simulate");
}
