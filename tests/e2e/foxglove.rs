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

/// The door's limits, as `src/cmd/foxglove_door.rs` states them (a test of the documented figures:
/// if they change, this test and the docs change with them).
const MAX_CLIENTS: usize = 16;
const CLIENT_BACKLOG_BYTES: u64 = 1 << 20;

/// A raw WebSocket client of the Foxglove protocol on a plain socket: what it got in answer to
/// its handshake.
enum Attempt {
    /// Upgraded (`101`), the advertisement read, every one of its channels subscribed to: the
    /// socket, never read again, and how many channels.
    Subscribed(std::net::TcpStream, usize),
    /// Anything else: the whole answer, as text.
    Answered(String),
}

/// Connect to `port` on the loopback interface, ask for `foxglove.sdk.v1`, and (once upgraded)
/// read up to the advertisement of run `run`'s channels and subscribe to each, with one masked
/// text frame, as the protocol asks of a client. The port it connected from, beside.
fn raw_client(port: u16, run: &str) -> (Attempt, u16) {
    let mut s = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
    let local = s.local_addr().unwrap().port();
    (handshake(&mut s, port, run), local)
}

fn handshake(s: &mut std::net::TcpStream, port: u16, run: &str) -> Attempt {
    use std::io::{Read as _, Write as _};
    s.set_read_timeout(Some(common::DEADLINE)).unwrap();
    write!(
        s,
        "GET / HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
         Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\
         Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n\r\n"
    )
    .unwrap();
    let mut buf = Vec::new();
    let mut chunk = [0u8; 65536];
    let head_end = loop {
        if let Some(i) = buf.windows(4).position(|w| w == b"\r\n\r\n") {
            break i + 4;
        }
        let n = s.read(&mut chunk).unwrap();
        if n == 0 {
            return Attempt::Answered(String::from_utf8_lossy(&buf).into_owned());
        }
        buf.extend_from_slice(&chunk[..n]);
    };
    if !buf.starts_with(b"HTTP/1.1 101") {
        // The rest of the answer, to its end.
        let _ = s.read_to_end(&mut buf);
        return Attempt::Answered(String::from_utf8_lossy(&buf).into_owned());
    }
    buf.drain(..head_end);
    // Server frames: unmasked. The server's info comes first, then the advertisement.
    let channels: Vec<u64> = loop {
        let need = |buf: &Vec<u8>| -> Option<(usize, usize)> {
            if buf.len() < 2 {
                return None;
            }
            let (off, len) = match buf[1] & 0x7f {
                126 => (4, u16::from_be_bytes(buf.get(2..4)?.try_into().unwrap()) as usize),
                127 => (10, u64::from_be_bytes(buf.get(2..10)?.try_into().unwrap()) as usize),
                n => (2, n as usize),
            };
            (buf.len() >= off + len).then_some((off, len))
        };
        while need(&buf).is_none() {
            let n = s.read(&mut chunk).unwrap();
            assert!(n > 0, "the server closed before it advertised its channels");
            buf.extend_from_slice(&chunk[..n]);
        }
        let (off, len) = need(&buf).unwrap();
        let frame: Vec<u8> = buf.drain(..off + len).collect();
        if frame[0] & 0x0f == 1 {
            let m: serde_json::Value = serde_json::from_slice(&frame[off..]).unwrap();
            if m["op"] == "advertise" {
                let prefix = format!("lashsim/{run}/");
                break m["channels"]
                    .as_array()
                    .unwrap()
                    .iter()
                    .filter(|c| c["topic"].as_str().unwrap().starts_with(&prefix))
                    .map(|c| c["id"].as_u64().unwrap())
                    .collect();
            }
        }
    };
    let subs: Vec<serde_json::Value> =
        channels.iter().enumerate().map(|(i, c)| serde_json::json!({"id": i + 1, "channelId": c})).collect();
    let text = serde_json::to_vec(&serde_json::json!({"op": "subscribe", "subscriptions": subs})).unwrap();
    let mask = [0x5a, 0x13, 0xc7, 0x2e];
    let mut frame = vec![0x81];
    assert!(text.len() < 65536);
    if text.len() < 126 {
        frame.push(0x80 | text.len() as u8);
    } else {
        frame.push(0x80 | 126);
        frame.extend_from_slice(&(text.len() as u16).to_be_bytes());
    }
    frame.extend_from_slice(&mask);
    frame.extend(text.iter().enumerate().map(|(i, b)| b ^ mask[i % 4]));
    s.write_all(&frame).unwrap();
    Attempt::Subscribed(s.try_clone().unwrap(), channels.len())
}

/// A process's resident memory, and its peak, in bytes (`/proc/<pid>/status`); `None` once it
/// has gone.
fn rss(pid: u32) -> Option<(u64, u64)> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let kb = |key: &str| -> Option<u64> {
        let line = status.lines().find(|l| l.starts_with(key))?;
        Some(line.split_whitespace().nth(1)?.parse::<u64>().ok()? * 1024)
    };
    Some((kb("VmRSS:")?, kb("VmHWM:")?))
}

/// What a reading client got is the run's data: every lashings message with its advertised
/// schema, eight finite tensions and steps that only go forward (none reordered or torn on the
/// way), L1 loaded in some; the scene with its entities.
fn check_client_data(got: &serde_json::Value, run: &str, count: usize) {
    let lashings = got["lashings"].as_array().unwrap();
    assert!(lashings.len() >= count, "{} lashings messages", lashings.len());
    let mut last = None;
    let mut loaded = 0;
    for m in lashings {
        let step = m[0].as_u64().unwrap();
        assert!(last.is_none_or(|l| step > l), "step {step} after {last:?}");
        last = Some(step);
        let t: Vec<f64> = m[2].as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect();
        assert!(t.len() == 8 && t.iter().all(|x| x.is_finite() && *x >= 0.0), "step {step}: {t:?}");
        loaded += usize::from(t[0] > 0.0);
    }
    assert!(loaded > 0, "L1 carried load in none of the messages");
    assert_eq!(got["schemas"][format!("lashsim/{run}/trailer/lashings")][0], "lashsim/msg/Lashings");
    assert!(got["scenes"].as_u64().unwrap() > 0, "no scene");
    let ids: Vec<&str> = got["scene_ids"].as_array().unwrap().iter().map(|v| v.as_str().unwrap()).collect();
    assert!(ids.contains(&"lashing/L1"), "the scene has no L1: {ids:?}");
}

/// Issue 31, N9: the live server is bounded. Against `launch --foxglove` of a run at 400 times
/// real time (full speed on a busy host; the server forwards at its caps from 1.2 times up):
/// MAX_CLIENTS − 1 raw clients connect, subscribe to every channel and never read; the Node
/// client takes the last place and gets its data while they stay; 17 more raw clients are
/// answered 503 with the reason, and the launcher names each refused peer. Through the rest of
/// the run the launcher's resident memory stays within what the limits allow:
///
///   peak − (its resident memory when held, before any client)
///     < MAX_CLIENTS × (CLIENT_BACKLOG_BYTES + 1 MiB) + 8 MiB = 40 MiB,
///
/// the 1 MiB a client for its buffers (the door's 96 KiB of buffers, the SDK's queue of 256 messages,
/// tungstenite's write buffer of 128 KiB, the advertisement's 15 KB) and 8 MiB for the
/// allocator and the launcher's own growth over a run. Before the door every one of the 32
/// raw clients was taken, and the launcher grew by 92.6 MiB: about 3 MiB a stalled client once
/// the kernel's socket buffers (4 MB a client) were full. The recording is byte for byte the
/// run's without the server.
#[test]
fn stalled_clients_past_the_limit_are_refused_and_memory_stays_bounded() {
    let _bus = common::shared();
    let run = run_id("bounded");
    let go = tmp("bounded.release");
    // 37.5 s of wall time at least, however fast the host: long enough for a stalled client's
    // socket buffers and then the server's queue to fill before the door (about 25 s). Decimated,
    // so that the two recordings are small (20 MB): their bytes are compared, not the client's
    // steps with the recording's (the server forwards steps a multiple of 64 apart at this
    // speed, which a decimated recording keeps few of; the tests above compare them).
    let args = [
        "--set",
        "solver.duration_s=15000",
        "--set",
        "output.decimation=100",
        "--overwrite",
        "--hold-at-step",
        "100",
        "--release-file",
        go.to_str().unwrap(),
    ];
    // The run without the server, at full speed (a recording does not depend on the pace).
    let plain = tmp("bounded-plain.mcap");
    release(&go);
    let mut cmd = lashsim();
    cmd.args(["launch", "--run", &run]).args(args).arg("--out").arg(&plain);
    let (status, err) = Launch::spawn(cmd).finish();
    assert!(status.success(), "{err}");
    let reference = std::fs::read(&plain).unwrap();

    let _ = std::fs::remove_file(&go);
    let path = tmp("bounded.mcap");
    let mut cmd = lashsim();
    cmd.args(["launch", "--run", &run]).args(args).arg("--out").arg(&path);
    cmd.args(["--realtime", "400", "--foxglove", "127.0.0.1:0"]);
    let (mut launch, url) = spawn_serving(cmd);
    launch.wait_for_line("held at step 100");
    let pid = launch.child.id();
    let port: u16 = url.rsplit(':').next().unwrap().parse().unwrap();
    let (base, _) = rss(pid).unwrap();
    // The launcher's memory, sampled until it exits: the largest resident size seen, and the
    // kernel's own peak (VmHWM) at the last look.
    let sampler = std::thread::spawn(move || {
        let mut peak = 0;
        while let Some((now, hwm)) = rss(pid) {
            peak = peak.max(now).max(hwm);
            std::thread::sleep(std::time::Duration::from_millis(20));
        }
        peak
    });

    let mut stalled = Vec::new();
    for i in 0..MAX_CLIENTS - 1 {
        match raw_client(port, &run).0 {
            Attempt::Subscribed(s, n) => {
                assert_eq!(n, 7, "client {i}: the run's channels: five of its messages and the scene's two");
                stalled.push(s);
            }
            Attempt::Answered(a) => panic!("client {i} of {MAX_CLIENTS} refused: {a}"),
        }
    }
    // The last place: a client that reads (1000 lashings messages, 8 s of the server's 120 a
    // second).
    let mut client = spawn_client(&url, &run, 1000);
    let _rest = client_says(&mut client, "subscribed");
    let mut refused_ports = Vec::new();
    for i in 0..17 {
        let (attempt, local) = raw_client(port, &run);
        refused_ports.push(local);
        match attempt {
            Attempt::Answered(a) => {
                assert!(a.starts_with("HTTP/1.1 503 "), "extra client {i}: {a}");
                let body = a.split("\r\n\r\n").nth(1).unwrap_or_default();
                assert!(
                    body.lines().count() == 1 && body.contains("16 connections") && body.contains("limit"),
                    "extra client {i}: the reason: {body:?}"
                );
            }
            Attempt::Subscribed(..) => panic!("extra client {i}: admitted past the limit of {MAX_CLIENTS}"),
        }
    }
    release(&go);
    let got = client_output(client);
    check_client_data(&got, &run, 1000);
    let (status, err) = launch.finish();
    let peak = sampler.join().unwrap();
    assert!(status.success(), "{err}");
    let n_stalled = stalled.len();
    drop(stalled);
    eprintln!(
        "resident memory of the launcher: {:.1} MiB held, {:.1} MiB at its peak ({:.1} MiB more)",
        base as f64 / 1048576.0,
        peak as f64 / 1048576.0,
        (peak - base) as f64 / 1048576.0
    );
    let bound = MAX_CLIENTS as u64 * (CLIENT_BACKLOG_BYTES + (1 << 20)) + (8 << 20);
    assert!(
        peak.saturating_sub(base) < bound,
        "the launcher grew by {} MiB with {} stalled clients: more than the {} MiB the limits allow",
        (peak - base) >> 20,
        n_stalled,
        bound >> 20
    );
    // Each refused connection named.
    let refusals: Vec<&str> = err.lines().filter(|l| l.contains("foxglove: refused 127.0.0.1:")).collect();
    assert_eq!(refusals.len(), 17, "{err}");
    for p in &refused_ports {
        assert!(refusals.iter().any(|l| l.contains(&format!("127.0.0.1:{p}:"))), "no line names port {p}: {err}");
    }
    assert!(err.contains("17 connection(s) refused past the limit of 16"), "{err}");
    assert!(err.contains(&format!("to at most {MAX_CLIENTS} client(s)")), "{err}");
    // The stalled clients' oldest samples were dropped (the bound was reached), and none was
    // disconnected: what may not be dropped is far below the limit.
    assert!(err.contains("messages dropped for clients that fell behind"), "nothing was dropped: {err}");
    assert!(!err.contains("disconnected"), "{err}");
    let bytes = std::fs::read(&path).unwrap();
    assert!(bytes == reference, "the recording differs from the run without the server");
}

/// Issue 31, N14: an address off the loopback interface is served, with a warning that says the
/// protocol has no authentication and how to keep it on loopback; the loopback interface
/// (the default) has none. The client connects to the loopback interface only.
#[test]
fn serving_off_the_loopback_interface_warns() {
    let _bus = common::shared();
    for (addr, warns) in [("0.0.0.0:0", true), ("127.0.0.1:0", false)] {
        let run = run_id(if warns { "exposed" } else { "loopback" });
        let go = tmp(&format!("{run}.release"));
        let _ = std::fs::remove_file(&go);
        let path = tmp(&format!("{run}.mcap"));
        let mut cmd = lashsim();
        cmd.args(["launch", "--run", &run, "--set", "solver.duration_s=2", "--overwrite", "--hold-at-step", "10"])
            .args(["--release-file", go.to_str().unwrap(), "--foxglove", addr, "--out"])
            .arg(&path);
        let (mut launch, url) = spawn_serving(cmd);
        launch.wait_for_line("held at step 10");
        let port: u16 = url.rsplit(':').next().unwrap().parse().unwrap();
        match raw_client(port, &run).0 {
            Attempt::Subscribed(_, n) => assert_eq!(n, 7, "{addr}"),
            Attempt::Answered(a) => panic!("{addr}: {a}"),
        }
        release(&go);
        let (status, err) = launch.finish();
        assert!(status.success(), "{addr}: {err}");
        let warning = err.lines().find(|l| l.contains("not the loopback interface"));
        if warns {
            let w = warning.unwrap_or_else(|| panic!("{addr}: no warning: {err}"));
            assert!(w.starts_with("warning: --foxglove: serving on 0.0.0.0:"), "{w}");
            for needed in ["no authentication", "anyone who can reach this host", "127.0.0.1", "ssh -L"] {
                assert!(w.contains(needed), "{addr}: the warning does not say `{needed}`: {w}");
            }
        } else {
            assert!(warning.is_none(), "{addr}: {err}");
        }
    }
}

/// The door's other limits (issue 31, N9), on a held run: a connection that sends nothing is
/// closed (the handshake has 10 s), a client that sends a message past 64 KiB is disconnected
/// and named, the SDK's own refusal of a handshake without its subprotocol passes through, and
/// closed connections free their places: then MAX_CLIENTS subscribe at once, and one more is
/// refused.
#[test]
fn the_door_closes_silent_and_oversized_clients_and_frees_their_places() {
    use std::io::{Read as _, Write as _};
    let _bus = common::shared();
    let run = run_id("door");
    let go = tmp("door.release");
    let _ = std::fs::remove_file(&go);
    let path = tmp("door.mcap");
    let mut cmd = lashsim();
    cmd.args(["launch", "--run", &run, "--set", "solver.duration_s=2", "--overwrite", "--hold-at-step", "10"])
        .args(["--release-file", go.to_str().unwrap(), "--foxglove", "127.0.0.1:0", "--out"])
        .arg(&path);
    let (mut launch, url) = spawn_serving(cmd);
    launch.wait_for_line("held at step 10");
    let port: u16 = url.rsplit(':').next().unwrap().parse().unwrap();
    let connect = || {
        let s = std::net::TcpStream::connect(("127.0.0.1", port)).unwrap();
        s.set_read_timeout(Some(common::DEADLINE)).unwrap();
        s
    };
    // Until the door closes it: all it reads is the end (or a reset, for what it sent unread).
    let closed = |s: &mut std::net::TcpStream| -> Vec<u8> {
        let mut got = Vec::new();
        let mut chunk = [0u8; 65536];
        loop {
            match s.read(&mut chunk) {
                Ok(0) => return got,
                Ok(n) => got.extend_from_slice(&chunk[..n]),
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionReset => return got,
                Err(e) => panic!("not closed: {e}"),
            }
        }
    };
    let mut silent = connect();

    // A binary message of 1 MiB announced: the door cuts it at the header.
    let mut big = connect();
    let big_port = big.local_addr().unwrap().port();
    match handshake(&mut big, port, &run) {
        Attempt::Subscribed(..) => {}
        Attempt::Answered(a) => panic!("{a}"),
    }
    let mut frame = vec![0x82, 0x80 | 127];
    frame.extend_from_slice(&(1u64 << 20).to_be_bytes());
    frame.extend_from_slice(&[0; 4]);
    frame.resize(frame.len() + 4096, 0);
    let _ = big.write_all(&frame);
    closed(&mut big);
    launch.wait_for_line(&format!("foxglove: disconnected 127.0.0.1:{big_port}: it sent a message of 1048576 bytes"));

    // No subprotocol: the SDK's 400, through the door.
    let mut plain = connect();
    plain
        .write_all(
            b"GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n\
              Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n",
        )
        .unwrap();
    let answer = String::from_utf8_lossy(&closed(&mut plain)).into_owned();
    assert!(answer.starts_with("HTTP/1.1 400 ") && answer.contains("sec-websocket-protocol"), "{answer}");

    // The silent one is closed without a word from it.
    assert!(closed(&mut silent).is_empty());

    // Every place is free again: MAX_CLIENTS at once, and one more refused.
    let mut held = Vec::new();
    for i in 0..MAX_CLIENTS {
        match raw_client(port, &run).0 {
            Attempt::Subscribed(s, _) => held.push(s),
            Attempt::Answered(a) => panic!("client {i}: {a}"),
        }
    }
    match raw_client(port, &run).0 {
        Attempt::Answered(a) => assert!(a.starts_with("HTTP/1.1 503 "), "{a}"),
        Attempt::Subscribed(..) => panic!("admitted past the limit"),
    }
    release(&go);
    let (status, err) = launch.finish();
    drop(held);
    assert!(status.success(), "{err}");
    assert!(err.contains("1 client(s) disconnected by a limit; 1 connection(s) refused past the limit of 16"), "{err}");
}
