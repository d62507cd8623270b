//! Foxglove (issue 19): the 3D scene in recordings, checked with third-party readers against a
//! hand calculation, and the live WebSocket server, checked with an independent Node client
//! (`tests/node/client.mjs`, on the published `@foxglove/ws-protocol` package).

use crate::common;

use crate::common::{Launch, lashsim, release};

use std::io::BufRead as _;
use std::process::{Child, Command, Stdio};

fn tmp(name: &str) -> std::path::PathBuf {
    common::tmp_in("foxglove", name)
}

fn run_id(tag: &str) -> String {
    format!("f{}-{tag}", std::process::id())
}

/// The Node client's directory, its packages installed (`scripts/test.sh` runs `npm ci` there).
fn node_client() -> std::path::PathBuf {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/node");
    assert!(
        dir.join("node_modules/@foxglove/ws-protocol").is_dir(),
        "the Node client's packages are missing: run `npm ci --prefix tests/node` (scripts/test.sh does)"
    );
    dir
}

/// Start the Node client on `url`, for run `run`, until `count` lashings messages and a scene.
fn spawn_client(url: &str, run: &str, count: usize) -> Child {
    let dir = node_client();
    Command::new("node")
        .arg(dir.join("client.mjs"))
        .args([url, run, &count.to_string()])
        .current_dir(&dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("node: install Node.js to run the Foxglove client test")
}

/// A `lashsim` command that serves Foxglove, started, and the `ws://` address it printed.
fn spawn_serving(cmd: Command) -> (Launch, String) {
    let mut l = Launch::spawn(cmd);
    let line = l.wait_for_line("ws://");
    let at = line.find("ws://").unwrap();
    let url = line[at..].split_whitespace().next().unwrap().to_string();
    (l, url)
}

/// Wait until the client's standard error says `what` (`subscribed`: it has subscribed to the
/// run's lashings; `receiving`: its first message has come); the rest of its stderr is left.
fn client_says(client: &mut Child, what: &str) -> std::io::Lines<std::io::BufReader<std::process::ChildStderr>> {
    let mut lines = std::io::BufReader::new(client.stderr.take().unwrap()).lines();
    for l in lines.by_ref() {
        let l = l.unwrap();
        if l == what {
            return lines;
        }
        assert!(l == "subscribed" || l == "receiving", "the client: {l}");
    }
    panic!("the client ended before it said `{what}`");
}

fn client_output(c: Child) -> serde_json::Value {
    let out = c.wait_with_output().unwrap();
    assert!(out.status.success(), "client: {}", String::from_utf8_lossy(&out.stderr));
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Every lashing's tension (N) per step of a recording, decoded by the third-party readers.
fn recorded_tensions(path: &std::path::Path, run: &str) -> std::collections::BTreeMap<u64, Vec<f64>> {
    let d = common::decode_topics_with_python(path, &["trailer/lashings"]);
    let msgs = d["messages"][format!("lashsim/{run}/trailer/lashings")].as_array().unwrap().clone();
    msgs.iter()
        .map(|m| {
            let t: Vec<f64> =
                m["lashings"].as_array().unwrap().iter().map(|l| l["tension"].as_f64().unwrap()).collect();
            (m["step"].as_u64().unwrap(), t)
        })
        .collect()
}

/// The client's lashings messages agree with the recording's, step by step, bit for bit: L1's
/// tension (which must carry load in some of them), and every other lashing's.
fn check_against_recording(got: &serde_json::Value, path: &std::path::Path, run: &str, count: usize) {
    let recorded = recorded_tensions(path, run);
    let lashings = got["lashings"].as_array().unwrap();
    assert!(lashings.len() >= count, "{} lashings messages", lashings.len());
    let mut loaded = 0;
    for m in lashings {
        let step = m[0].as_u64().unwrap();
        let live: Vec<f64> = m[2].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        let want = &recorded[&step];
        assert_eq!(live.len(), want.len(), "step {step}");
        for (i, (a, b)) in live.iter().zip(want).enumerate() {
            assert_eq!(a.to_bits(), b.to_bits(), "step {step}: lashing {i} {a} N live, {b} N recorded");
        }
        loaded += usize::from(live[0] > 0.0);
    }
    assert!(loaded > 0, "L1 carried load in none of the steps compared: nothing was tested");
    assert_eq!(got["schemas"][format!("lashsim/{run}/trailer/lashings")][0], "lashsim/msg/Lashings");
    assert_eq!(got["schemas"][format!("lashsim/{run}/scene/entities")][0], "foxglove.SceneUpdate");
    let ids: Vec<&str> = got["scene_ids"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    for id in ["deck", "trailer/trestle", "support/trestle port", "lashing/L1", "lashing/R4"] {
        assert!(ids.contains(&id), "the scene has no `{id}`: {ids:?}");
    }
}

/// Acceptance 1: an independent client connects to `launch --foxglove` during a run, decodes
/// at least 100 lashings messages and the scene with their advertised schemas, and L1's tension
/// equals the recording's for the same steps.
#[test]
fn an_independent_client_decodes_the_live_run() {
    let _bus = common::shared();
    let run = run_id("live");
    let path = tmp("live.mcap");
    let go = tmp("live.release");
    let _ = std::fs::remove_file(&go);
    // Held at step 2000, in the loaded part of the run (L1 is slack at first), until the client
    // has subscribed; then at ten times real time (the server forwards at most what a client
    // can follow, 120 messages a second: 300 of them span 25 s of the run, over two roll cycles).
    let mut cmd = lashsim();
    cmd.args(["launch", "--run", &run, "--realtime", "10", "--set", "solver.duration_s=60", "--overwrite"])
        .args(["--hold-at-step", "2000", "--release-file", go.to_str().unwrap()])
        .args(["--foxglove", "127.0.0.1:0", "--out"])
        .arg(&path);
    let (mut launch, url) = spawn_serving(cmd);
    launch.wait_for_line("held at step 2000");
    let mut client = spawn_client(&url, &run, 300);
    let _rest = client_says(&mut client, "subscribed");
    release(&go);
    let got = client_output(client);
    let (status, err) = launch.finish();
    assert!(status.success(), "{err}");
    check_against_recording(&got, &path, &run, 300);
    assert!(err.contains("to at most 1 client(s)"), "{err}");
}

/// The same from `lashsim foxglove --run`, attached to a run launched without the server (its
/// trailer comes from the run's published scenario), and from `replay --foxglove`.
#[test]
fn the_standalone_server_and_replay_serve_too() {
    let _bus = common::shared();
    let run = run_id("attach");
    let path = tmp("attach.mcap");
    let go = tmp("attach.release");
    // At step 2000 at once (L1 is slack at first), then at ten times real time while the server
    // attaches (it takes the run's scenario from its latched sample, which a run that is not
    // stepping does not hand to a newcomer) and the client takes its messages; then stopped.
    let launch = Launch::held(&run, "1000", &path, 2000, Some(&go), &["--overwrite", "--realtime", "10"]);
    release(&go);
    let mut cmd = lashsim();
    cmd.args(["foxglove", "--run", &run, "127.0.0.1:0"]);
    let (server, url) = spawn_serving(cmd);
    let got = client_output(spawn_client(&url, &run, 300));
    common::kill(launch.child.id(), "-INT");
    let (_, err) = launch.finish();
    assert!(err.contains("interrupted by SIGINT"), "{err}");
    // It stops by itself once the run has gone.
    let (status, err) = server.finish();
    assert!(status.success(), "{err}");
    assert!(!err.contains("without the 3D scene"), "{err}");
    check_against_recording(&got, &path, &run, 300);

    // The recording replayed, ten times as fast as recorded, from where L1 is loaded: 100
    // forwarded messages span 8 s of it.
    let replay_run = run_id("replayed");
    let mut cmd = lashsim();
    cmd.arg("replay").arg(&path).args([
        "--run",
        &replay_run,
        "--speed",
        "10",
        "--from",
        "20",
        "--foxglove",
        "127.0.0.1:0",
    ]);
    let (replay, url) = spawn_serving(cmd);
    let got = client_output(spawn_client(&url, &replay_run, 100));
    let (status, err) = replay.finish();
    assert!(status.success(), "{err}");
    // The replay publishes under its own id; the steps and tensions are the recording's.
    let renamed: serde_json::Value = {
        let mut v = got.clone();
        let schemas = v["schemas"].as_object_mut().unwrap();
        let moved: Vec<(String, serde_json::Value)> =
            schemas.iter().map(|(k, x)| (k.replace(&replay_run, &run), x.clone())).collect();
        schemas.clear();
        schemas.extend(moved);
        v
    };
    check_against_recording(&renamed, &path, &run, 100);
}

/// Acceptance 3: a client killed, or stalled with SIGSTOP, during a run changes nothing in
/// the recording: byte-identical to the same run without the server.
#[test]
fn a_killed_or_stalled_client_changes_nothing_in_the_recording() {
    let _bus = common::shared();
    let run = run_id("same");
    let go = tmp("same.release");
    // Held at step 100 until the first client is in, then at four times real time.
    let args = ["--realtime", "4", "--overwrite", "--hold-at-step", "100", "--release-file", go.to_str().unwrap()];
    let plain = tmp("plain.mcap");
    // The run without the server: released as soon as it is held.
    release(&go);
    let (status, err) = Launch::start(&run, "10", &plain, &args).finish();
    assert!(status.success(), "{err}");
    let reference = std::fs::read(&plain).unwrap();
    for (sig, name) in [("-STOP", "stalled"), ("-KILL", "killed")] {
        let _ = std::fs::remove_file(&go);
        let path = tmp(&format!("{name}.mcap"));
        let mut cmd = lashsim();
        cmd.args(["launch", "--run", &run, "--set", "solver.duration_s=10"]).args(args).arg("--out").arg(&path);
        cmd.args(["--foxglove", "127.0.0.1:0"]);
        let (mut launch, url) = spawn_serving(cmd);
        launch.wait_for_line("held at step 100");
        // A client that never finishes: it asks for more messages than the run has. It is
        // stalled or killed once it is in the stream.
        let mut client = spawn_client(&url, &run, 1_000_000);
        let mut lines = client_says(&mut client, "subscribed");
        release(&go);
        assert_eq!(lines.next().and_then(Result::ok).as_deref(), Some("receiving"), "{name}: the client's next line");
        common::kill(client.id(), sig);
        // Clients come and go at any time: one connecting now is served as the first was.
        let second = client_output(spawn_client(&url, &run, 50));
        assert!(second["lashings"].as_array().unwrap().len() >= 50, "{name}: the second client");
        let (status, err) = launch.finish();
        common::kill(client.id(), "-KILL");
        let _ = { client }.wait();
        assert!(status.success(), "{name} client: {err}");
        // A stalled client stays connected beside the second; a killed one may have gone first.
        let most = if name == "stalled" { "to at most 2 client(s)" } else { "client(s)" };
        assert!(err.contains(most) && !err.contains("at most 0 client"), "{name}: the clients connected: {err}");
        let bytes = std::fs::read(&path).unwrap();
        assert!(bytes == reference, "{name} client: the recording differs from the run without the server");
    }
}

/// Bad addresses are refused before anything starts, naming the flag; a port in use too.
#[test]
fn bad_addresses_are_refused_before_the_run() {
    let _bus = common::shared();
    let path = tmp("refused.mcap");
    let _ = std::fs::remove_file(&path);
    for bad in ["nonsense", "127.0.0.1:99999", "300.1.1.1:80"] {
        let out = lashsim().args(["launch", "--foxglove", bad, "--out"]).arg(&path).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains("--foxglove") && err.contains(bad), "{bad}: {err}");
        assert!(!path.exists(), "{bad}: a recording was started");
    }
    let taken = std::net::TcpListener::bind("127.0.0.1:0").unwrap();
    let addr = taken.local_addr().unwrap().to_string();
    let out = lashsim().args(["launch", "--foxglove", &addr, "--out"]).arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("cannot serve on") && err.contains(&addr), "{err}");
    assert!(!path.exists(), "a recording was started with the port taken");
    let out = lashsim().args(["foxglove", "--run", "nobody-runs-this", "--wait", "0.2"]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success() && err.contains("nobody-runs-this"), "{err}");
}

/// Acceptance 2: the scene in a recording decodes with the third-party readers
/// (`mcap-protobuf-support`), and every lashing line runs from the deck point to the spar end
/// computed by hand from the scenario and the recorded state (`tests/python/scene_check.py`
/// writes the rigid chassis's kinematics out) within 1 mm; the ship's frame carries the
/// recorded ship motion.
#[test]
fn the_recorded_scene_matches_a_hand_calculation() {
    let path = tmp("rigid.mcap");
    let out = lashsim()
        .args([
            "simulate",
            "--run",
            "rigid",
            "--duration",
            "60",
            "--set",
            "trailer.chassis=rigid",
            "--overwrite",
            "--out",
        ])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let check = |path: &std::path::Path| -> serde_json::Value {
        let out = Command::new(common::python())
            .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/scene_check.py"))
            .arg(path)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        serde_json::from_slice(&out.stdout).unwrap()
    };
    let v = check(&path);
    // 10 scenes a second (output.scene_rate_hz) over 60 s, and the first at 0.
    assert_eq!(v["scenes"], 601, "{v}");
    assert_eq!(v["frames"], 601, "{v}");
    assert_eq!(v["lines"], 601 * 8, "{v}");
    assert!(v["worst_mm"].as_f64().unwrap() < 1.0, "{v}");
    assert!(v["ship_worst"].as_f64().unwrap() < 1e-9, "{v}");
    assert_eq!(v["labels"], serde_json::json!(["L1", "L2", "L3", "L4", "R1", "R2", "R3", "R4"]));
}

/// The default (flexible) chassis's lines: each as long as the lashing's recorded length.
#[test]
fn the_flexible_chassis_lines_are_as_long_as_the_lashings() {
    let _bus = common::shared();
    let path = tmp("flexible.mcap");
    let out = lashsim()
        .args(["simulate", "--run", "flex", "--duration", "10", "--overwrite", "--out"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let d = common::decode_topics_with_python(&path, &["trailer/lashings", "scene/entities"]);
    let lashings = d["messages"]["lashsim/flex/trailer/lashings"].as_array().unwrap();
    let scenes = d["messages"]["lashsim/flex/scene/entities"].as_array().unwrap();
    let steps: Vec<u64> = d["headers"]["lashsim/flex/scene/entities"]
        .as_array()
        .unwrap()
        .iter()
        .map(|h| h[0].as_u64().unwrap())
        .collect();
    // A scene every tenth step of 1000 (the default 10 Hz), the first at step 0.
    assert_eq!(scenes.len(), 101);
    let mut worst: f64 = 0.0;
    for (scene, step) in scenes.iter().zip(steps) {
        let recorded = &lashings[step as usize]["lashings"];
        for (i, id) in ["L1", "L2", "L3", "L4", "R1", "R2", "R3", "R4"].iter().enumerate() {
            let e = scene["entities"].as_array().unwrap().iter().find(|e| e["id"] == format!("lashing/{id}")).unwrap();
            let p = e["lines"][0]["points"].as_array().unwrap();
            let at = |k: usize| ["x", "y", "z"].map(|c| p[k][c].as_f64().unwrap());
            let (a, b) = (at(0), at(1));
            let length = ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt();
            worst = worst.max((length - recorded[i]["length"].as_f64().unwrap()).abs());
        }
    }
    assert!(worst < 1e-3, "a line differs from its lashing's length by {worst} m");
}

/// `output.scene = false` leaves the scene out; `output.scene_rate_hz` sets how often it is
/// drawn; absurd rates are refused naming the field.
#[test]
fn the_scene_can_be_left_out_or_thinned() {
    let count = |extra: &[&str]| -> (u64, u64) {
        let path = tmp(&format!("rate-{}.mcap", extra.join("-").replace(['=', '.'], "_")));
        let out = lashsim()
            .args(["simulate", "--run", "rate", "--duration", "10", "--overwrite"])
            .args(extra.iter().flat_map(|s| ["--set", s]))
            .arg("--out")
            .arg(&path)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let bytes = std::fs::read(&path).unwrap();
        let n = mcap::MessageStream::new(&bytes)
            .unwrap()
            .filter(|m| m.as_ref().unwrap().channel.topic.ends_with("/scene/entities"))
            .count() as u64;
        (n, bytes.len() as u64)
    };
    let (with, size_with) = count(&[]);
    let (without, size_without) = count(&["output.scene=false"]);
    assert_eq!(with, 101);
    assert_eq!(without, 0);
    assert!(size_without < size_with);
    assert_eq!(count(&["output.scene_rate_hz=2"]).0, 21);
    // Decimated by 4: every scene on a recorded step, 25 Hz asked, 25 Hz drawn.
    assert_eq!(count(&["output.decimation=4", "output.scene_rate_hz=25"]).0, 251);
    for bad in ["0", "-1", "nan", "inf", "1000"] {
        let out = lashsim()
            .args(["simulate", "--duration", "1", "--set", &format!("output.scene_rate_hz={bad}")])
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains("output.scene_rate_hz"), "{bad}: {err}");
    }
}

/// The shipped layout is `lashsim layout` of the sample recording, and every message path in
/// it resolves in the sample (decoded by the third-party readers): each plotted field exists
/// and is a number, and the 3D panel's topics are the scene's channels.
#[test]
fn the_shipped_layout_is_the_sample_recordings_and_its_paths_resolve() {
    let _bus = common::shared();
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let sample = root.join("recordings/paper-sample.mcap");
    let out = lashsim().arg("layout").arg(&sample).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let shipped = std::fs::read(root.join("docs/foxglove-layout.json")).unwrap();
    assert!(out.stdout == shipped, "docs/foxglove-layout.json is not `lashsim layout recordings/paper-sample.mcap`");
    let layout: serde_json::Value = serde_json::from_slice(&shipped).unwrap();
    // The first message of each channel is all the layout's paths are resolved in.
    let d = common::decode_topics_with_python(&sample, &["--first=1"]);
    let msgs = &d["messages"];
    // `"topic".field[i].sub` → the field's value in the topic's first message.
    let resolve = |path: &str| -> serde_json::Value {
        let rest = path.strip_prefix('"').unwrap();
        let (topic, fields) = rest.split_once('"').unwrap();
        let first = msgs[topic].as_array().unwrap_or_else(|| panic!("{path}: no channel {topic}"))[0].clone();
        let mut v = first;
        for part in fields.trim_start_matches('.').split('.').filter(|p| !p.is_empty()) {
            let (name, index) = match part.split_once('[') {
                Some((n, i)) => (n, Some(i.trim_end_matches(']').parse::<usize>().unwrap())),
                None => (part, None),
            };
            v = v[name].clone();
            if let Some(i) = index {
                v = v[i].clone();
            }
        }
        v
    };
    let mut plotted = 0;
    for (id, config) in layout["configById"].as_object().unwrap() {
        if id.starts_with("Plot!") {
            for p in config["paths"].as_array().unwrap() {
                let path = p["value"].as_str().unwrap();
                assert!(resolve(path).is_number(), "{id}: {path} is not a number in the sample");
                plotted += 1;
            }
        }
        if id.starts_with("3D!") {
            for topic in config["topics"].as_object().unwrap().keys() {
                assert!(msgs[topic].is_array(), "{id}: no channel {topic}");
            }
        }
        if id.starts_with("RawMessages!") {
            // The events channel has no message in a run without events: its channel is there.
            let topic = config["topicPath"].as_str().unwrap().trim_matches('"');
            let bytes = std::fs::read(&sample).unwrap();
            let summary = mcap::Summary::read(&bytes).unwrap().unwrap();
            assert!(summary.channels.values().any(|c| c.topic == topic), "{id}: no channel {topic}");
        }
    }
    // Roll and pitch, eight tensions, eight utilisations, two supports' two sides.
    assert_eq!(plotted, 2 + 8 + 8 + 4);
}

/// A lashing that parts shows as parted from its parting on (two stubs, labelled), and a support
/// side is marked `lifted off` in exactly the scenes whose step has its reaction at zero.
#[test]
fn parted_lashings_and_lifted_supports_show_in_the_scene() {
    let _bus = common::shared();
    let record = |name: &str, sets: &[&str], duration: &str| -> serde_json::Value {
        let path = tmp(&format!("{name}.mcap"));
        let mut cmd = lashsim();
        cmd.args(["simulate", "--run", name, "--duration", duration, "--overwrite", "--out"]).arg(&path);
        for s in sets {
            cmd.arg("--set").arg(s);
        }
        let out = cmd.output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        common::decode_topics_with_python(&path, &["trailer/events", "trailer/supports", "scene/entities"])
    };
    let entity = |scene: &serde_json::Value, id: &str| -> serde_json::Value {
        scene["entities"]
            .as_array()
            .unwrap()
            .iter()
            .find(|e| e["id"] == id)
            .unwrap_or_else(|| panic!("no {id}"))
            .clone()
    };
    let scenes = |d: &serde_json::Value, run: &str| -> Vec<(u64, serde_json::Value)> {
        let steps = d["headers"][format!("lashsim/{run}/scene/entities")].as_array().unwrap();
        let msgs = d["messages"][format!("lashsim/{run}/scene/entities")].as_array().unwrap();
        steps.iter().map(|h| h[0].as_u64().unwrap()).zip(msgs.iter().cloned()).collect()
    };

    // L3 (index 2) with an MSL of 5 kN and a breaking load of 8 kN: it parts in the run.
    let d = record("part", &["lashings[2].msl_kn=5", "lashings[2].breaking_load_kn=8"], "40");
    let events = d["messages"]["lashsim/part/trailer/events"].as_array().unwrap();
    let parted = events.iter().find(|e| e["kind"] == 0 && e["index"] == 2).expect("L3 parts");
    let at = parted["step"].as_u64().unwrap();
    let all = scenes(&d, "part");
    assert!(all.iter().any(|(k, _)| *k == at), "a scene is drawn at the parting's step {at}");
    for (k, scene) in &all {
        let l3 = entity(scene, "lashing/L3");
        let text = l3["texts"][0]["text"].as_str().unwrap();
        let points = l3["lines"][0]["points"].as_array().unwrap().len();
        if *k >= at {
            assert_eq!((text, points), ("L3 parted", 4), "step {k}, after the parting at {at}");
        } else {
            assert!(!text.contains("parted") && points == 2, "step {k}, before the parting at {at}: {text}");
        }
    }

    // No lashings, a 40° heel: the trailer's upper side lifts off, then it tips over.
    let sets = [
        "lashings=[]",
        "motion={ static = { heel_deg = 40.0, ramp_s = 4.0 } }",
        "trailer.supports[0].friction_coefficient=2",
        "trailer.supports[1].friction_coefficient=2",
    ];
    let d = record("tip", &sets, "20");
    let supports = d["messages"]["lashsim/tip/trailer/supports"].as_array().unwrap();
    let mut lifted = 0;
    for (k, scene) in scenes(&d, "tip") {
        for (i, name) in ["trestle", "suspension"].iter().enumerate() {
            for side in ["port", "starboard"] {
                let normal = supports[k as usize]["supports"][i][format!("{side}_normal")].as_f64().unwrap();
                let e = entity(&scene, &format!("support/{name} {side}"));
                let marked =
                    e["texts"].as_array().unwrap().iter().any(|t| t["text"].as_str().unwrap().contains("lifted off"));
                assert_eq!(marked, normal <= 0.0, "step {k}: {name} {side} bears {normal} N");
                lifted += usize::from(marked);
            }
        }
    }
    assert!(lifted > 0, "no support lifted off in the scenes: nothing was tested");
}
