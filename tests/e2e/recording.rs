//! MCAP recordings of `lashsim simulate --out` (issue 5, recording part): schemas, timing,
//! metadata, compression, and decoding by third-party readers.

use crate::common;

use std::process::Command;

use lashsim_messages::{LashingsMsg, ShipMotionMsg, SupportsMsg, Topic, TrailerStateMsg};
use serde_json::Value;

fn tmp(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("lashsim-rec-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn record(duration: &str, path: &std::path::Path, extra: &[&str]) {
    let out = Command::new(env!("CARGO_BIN_EXE_lashsim"))
        .args(["simulate", "--duration", duration, "--run", "test"])
        .args(extra)
        .arg("--out")
        .arg(path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
}

/// The Python interpreter with `mcap` and `mcap-ros2-support` (scripts/test.sh makes it).
fn decode(path: &std::path::Path) -> Value {
    common::decode_with_python(path)
}

fn f64s(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

/// Issue 5, acceptance 3: the Python `mcap` and `mcap-ros2-support` readers decode every
/// message and field, and the values equal the Rust side's, bit for bit.
#[test]
fn third_party_readers_decode_every_field() {
    // A quick heel loads the lashings within the three seconds.
    const HEEL: &str = "motion={ static = { heel_deg = 15.0, ramp_s = 1.0 } }";
    let path = tmp("decode.mcap");
    record("3", &path, &["--set", HEEL]);
    let d = decode(&path);

    // The Rust side: the same scenario run in process, its messages built directly.
    let built = common::paper(&["solver.duration_s=3", HEEL]);
    let mut want: Vec<(ShipMotionMsg, TrailerStateMsg, LashingsMsg, SupportsMsg)> = Vec::new();
    lashsim_run::run(&built, built.steps, |k, ship, sim, out| {
        want.push((
            ShipMotionMsg::new(k, ship),
            TrailerStateMsg::new(k, sim.state()),
            LashingsMsg::new(k, out),
            SupportsMsg::new(k, out),
        ));
    })
    .unwrap();
    let msgs = &d["messages"];
    let topic = |t: &str| &msgs[format!("lashsim/test/{t}")];
    let ship = topic(ShipMotionMsg::TOPIC).as_array().unwrap();
    let state = topic(TrailerStateMsg::TOPIC).as_array().unwrap();
    let lash = topic(LashingsMsg::TOPIC).as_array().unwrap();
    let sup = topic(SupportsMsg::TOPIC).as_array().unwrap();
    assert_eq!(ship.len(), want.len());
    assert_eq!(state.len(), want.len());
    assert_eq!(lash.len(), want.len());
    assert_eq!(sup.len(), want.len());
    for (k, (s, st, l, su)) in want.iter().enumerate() {
        let m = &ship[k];
        assert_eq!(m["step"].as_u64(), Some(s.step));
        assert_eq!(m["t"].as_f64(), Some(s.t));
        assert_eq!(f64s(&m["disp"]), s.disp);
        assert_eq!(f64s(&m["vel"]), s.vel);
        assert_eq!(f64s(&m["acc"]), s.acc);
        assert_eq!(m["wave_elevation"].as_f64(), Some(s.wave_elevation));
        let m = &state[k];
        assert_eq!(f64s(&m["q"]), &st.q[..st.n_dof as usize]);
        assert_eq!(f64s(&m["v"]), &st.v[..st.n_dof as usize]);
        let anchors = m["anchors"].as_array().unwrap();
        assert_eq!(anchors.len(), st.n_anchors as usize);
        for (x, y) in anchors.iter().zip(&st.anchors) {
            assert_eq!((x["x"].as_f64(), x["y"].as_f64()), (Some(y.x), Some(y.y)));
        }
        let ls = lash[k]["lashings"].as_array().unwrap();
        assert_eq!(ls.len(), l.count as usize);
        for (x, y) in ls.iter().zip(l.used()) {
            assert_eq!(x["tension"].as_f64(), Some(y.tension));
            assert_eq!(f64s(&x["force"]), y.force);
            assert_eq!(x["length"].as_f64(), Some(y.length));
            assert_eq!(x["elongation"].as_f64(), Some(y.elongation));
            assert_eq!(x["utilisation"].as_f64(), Some(y.utilisation));
            assert_eq!(x["slack"].as_bool(), Some(y.slack != 0));
            assert_eq!(f64s(&x["moment"]), y.moment);
        }
        let ss = sup[k]["supports"].as_array().unwrap();
        assert_eq!(ss.len(), su.count as usize);
        for (x, y) in ss.iter().zip(su.used()) {
            assert_eq!(x["port_normal"].as_f64(), Some(y.port_normal));
            assert_eq!(f64s(&x["port_friction"]), y.port_friction);
            assert_eq!(x["starboard_normal"].as_f64(), Some(y.starboard_normal));
            assert_eq!(f64s(&x["starboard_friction"]), y.starboard_friction);
            assert_eq!(f64s(&x["force"]), y.force);
            assert_eq!(f64s(&x["moment"]), y.moment);
        }
    }
    // Some lashing carried load, so the comparison covered non-trivial values.
    assert!(want.iter().any(|w| w.2.used().iter().any(|l| l.tension > 1000.0)));
    // The run's description: one message, which names every lashing, support and
    // coordinate as the scenario and the model do.
    let desc = topic("run/description").as_array().unwrap();
    assert_eq!(desc.len(), 1);
    let p = built.model.params();
    let ids: Vec<&str> = desc[0]["lashings"].as_array().unwrap().iter().map(|l| l["id"].as_str().unwrap()).collect();
    assert_eq!(ids, p.lashings.iter().map(|l| l.id.as_str()).collect::<Vec<_>>());
    for (x, l) in desc[0]["lashings"].as_array().unwrap().iter().zip(&p.lashings) {
        assert_eq!(x["msl"].as_f64(), Some(l.msl));
        assert_eq!(x["side"].as_u64(), Some(matches!(l.side, lashsim_model::Side::Starboard) as u64));
    }
    let supports: Vec<&str> =
        desc[0]["supports"].as_array().unwrap().iter().map(|s| s["name"].as_str().unwrap()).collect();
    assert_eq!(supports, p.supports.iter().map(|s| s.name.as_str()).collect::<Vec<_>>());
    let dofs = desc[0]["dofs"].as_array().unwrap();
    assert_eq!(dofs.len(), built.model.ndof());
    assert_eq!(dofs[0]["name"].as_str(), Some(built.model.dof_name(0).as_str()));
    assert_eq!(desc[0]["run_id"], "test");
}

/// Schemas embedded in the file are the files in `schemas/`; times, sequences, compression,
/// metadata, the attachment and the summary record are as documented.
#[test]
fn recordings_are_self_describing() {
    let path = tmp("describe.mcap");
    record("12", &path, &[]);
    let d = decode(&path);
    for (topic, name, file) in [
        (ShipMotionMsg::TOPIC, "lashsim/msg/ShipMotion", "ShipMotion.msg"),
        (TrailerStateMsg::TOPIC, "lashsim/msg/TrailerState", "TrailerState.msg"),
        (LashingsMsg::TOPIC, "lashsim/msg/Lashings", "Lashings.msg"),
        (SupportsMsg::TOPIC, "lashsim/msg/Supports", "Supports.msg"),
    ] {
        let s = &d["schemas"][format!("lashsim/test/{topic}")];
        let on_disk = std::fs::read_to_string(format!("{}/schemas/{file}", env!("CARGO_MANIFEST_DIR"))).unwrap();
        assert_eq!(s[0], name);
        assert_eq!(s[1], "ros2msg");
        assert_eq!(s[2].as_str().unwrap(), on_disk, "the embedded schema of {topic} differs from schemas/{file}");
        assert_eq!(s[3], "cdr");
        // log_time = publish_time = simulated time in ns; sequence = step, contiguous.
        let headers = d["headers"][format!("lashsim/test/{topic}")].as_array().unwrap();
        assert_eq!(headers.len(), 1201);
        for (k, h) in headers.iter().enumerate() {
            assert_eq!(h[0].as_u64(), Some(k as u64));
            assert_eq!(h[1].as_u64(), Some(k as u64 * 10_000_000));
            assert_eq!(h[1], h[2]);
        }
    }
    // Four channels a step, the run description once, and the 3D scene's two channels ten
    // times a simulated second (every tenth step).
    assert_eq!(d["statistics"]["message_count"].as_u64(), Some(4 * 1201 + 1 + 2 * 121));
    assert_eq!(d["statistics"]["compression"], serde_json::json!(["zstd"]));
    // 1200 steps at a flush every 500: three chunks.
    assert_eq!(d["statistics"]["chunk_count"].as_u64(), Some(3));
    let meta = &d["metadata"]["lashsim"];
    assert_eq!(meta["run_id"], "test");
    assert_eq!(meta["scenario_name"], "paper-0.9L-main-deck");
    assert_eq!(meta["lashsim_version"], env!("CARGO_PKG_VERSION"));
    assert!(meta["git_revision"].as_str().unwrap().len() >= 7);
    assert_eq!(meta["scenario"].as_str().unwrap(), lashsim_scenario::PAPER_SCENARIO);
    assert_eq!(d["attachments"]["scenario.toml"][0], "application/toml");
    assert_eq!(d["attachments"]["scenario.toml"][1].as_str().unwrap(), lashsim_scenario::PAPER_SCENARIO);
    let summary = &d["metadata"]["lashsim.summary"];
    assert_eq!(summary["completed"], "true");
    assert_eq!(summary["messages.trailer/lashings"], "1201");
    // The summary's peaks are the peaks of the recorded tensions.
    let lash = d["messages"]["lashsim/test/trailer/lashings"].as_array().unwrap();
    for (i, id) in ["L1", "L2", "L3", "L4", "R1", "R2", "R3", "R4"].iter().enumerate() {
        let peak = lash.iter().map(|m| m["lashings"][i]["tension"].as_f64().unwrap()).fold(0.0, f64::max);
        let written: f64 = summary[format!("peak_tension_n.{id}")].as_str().unwrap().parse().unwrap();
        assert_eq!(written, peak, "{id}");
    }
}

/// A file cut short (as by a SIGKILL) still reads back up to its last flushed chunk with the
/// MCAP crate's streaming reader.
#[test]
fn a_truncated_recording_reads_back_to_its_last_chunk() {
    let path = tmp("truncate.mcap");
    record("12", &path, &[]);
    let bytes = std::fs::read(&path).unwrap();
    let cut = &bytes[..bytes.len() * 3 / 4];
    let mut steps = Vec::new();
    for m in mcap::MessageStream::new(cut).unwrap() {
        match m {
            Ok(m) if m.channel.topic.ends_with("ship/motion") => steps.push(m.sequence),
            Ok(_) => {}
            Err(_) => break,
        }
    }
    // The first chunk (steps 0..=500, flushed at step 500) lies whole before the cut.
    assert!(steps.len() >= 501, "{} messages before the cut", steps.len());
    assert!(steps.len() < 1201, "the cut lost nothing?");
    assert!(steps.iter().enumerate().all(|(i, s)| *s as usize == i));
}

#[test]
fn decimation_thins_the_recording() {
    let path = tmp("decimated.mcap");
    record("2", &path, &["--set", "output.decimation=10"]);
    let d = decode(&path);
    let h = d["headers"]["lashsim/test/ship/motion"].as_array().unwrap();
    assert_eq!(h.len(), 21);
    assert_eq!(h[1][0].as_u64(), Some(10));
}

#[test]
fn an_output_path_that_cannot_be_written_is_refused_before_the_run() {
    let out = Command::new(env!("CARGO_BIN_EXE_lashsim"))
        .args(["simulate", "--out", "/proc/no/such/dir/x.mcap"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("/proc/no/such/dir") && !err.contains("panicked"), "{err}");
}

/// Issue 31, N7 and the reader: a recording is read with positioned reads, a chunk at a time,
/// so that reading one back takes the memory of a chunk, not of the file. Before, `info`,
/// `export`, `plot` and `replay` read the whole file (550 MB for this hour), and `launch` read
/// its recording back at the end (908 MB resident for a 6000 s run). The bound, 64 MiB, is
/// the issue's; the file is more than eight times larger, so that a reader that loads it
/// cannot pass.
#[test]
fn an_hour_is_read_back_and_a_6000_s_run_is_made_in_under_64_mb() {
    const LIMIT: u64 = 64 << 20;
    let _bus = common::shared();
    let mb = |b: u64| b as f64 / (1 << 20) as f64;
    let path = tmp("hour.mcap");
    // The hour (525 MiB) and its CSV export (1.2 GB) are on disk at once, then the 6000 s run
    // (875 MiB): a full disk would fail the commands for another reason than the one tested.
    let df = std::process::Command::new("df").arg("-Pk").arg(path.parent().unwrap()).output().unwrap();
    let free_kib: u64 = String::from_utf8_lossy(&df.stdout)
        .lines()
        .nth(1)
        .and_then(|l| l.split_whitespace().nth(3)?.parse().ok())
        .expect("df -Pk gives the free space");
    assert!(
        free_kib > 3 << 20,
        "this test needs 3 GiB free in {}; {} MiB are",
        path.parent().unwrap().display(),
        free_kib >> 10
    );
    record("3600", &path, &["--overwrite"]);
    let size = std::fs::metadata(&path).unwrap().len();
    assert!(size > 8 * LIMIT, "a one-hour recording of {:.0} MiB", mb(size));
    let p = path.to_str().unwrap();
    let csv = tmp("hour-csv");
    let figures = tmp("hour-plot");
    let replay_run = format!("hour-replay-{}", std::process::id());
    let commands: [(&str, Vec<&str>); 4] = [
        ("info", vec!["info", p]),
        ("export", vec!["export", p, "--csv", csv.to_str().unwrap()]),
        ("plot", vec!["plot", p, "--out", figures.to_str().unwrap()]),
        ("replay", vec!["replay", p, "--max-speed", "--run", &replay_run]),
    ];
    for (name, args) in &commands {
        let (o, peak) = common::run_measuring_memory(args);
        let (out, err) = (String::from_utf8_lossy(&o.stdout), String::from_utf8_lossy(&o.stderr));
        assert!(o.status.success(), "{name}: {err}");
        assert!(!err.contains("warning"), "{name}: {err}");
        eprintln!("{name} of a {:.0} MiB recording: {:.1} MiB resident at its peak", mb(size), mb(peak));
        // (Above a floor: the measure sees the process at all.)
        assert!(peak > 2 << 20 && peak < LIMIT, "{name}: {:.1} MiB resident", mb(peak));
        // Each read the whole hour.
        match *name {
            "info" => {
                assert!(out.contains("complete  yes"), "{out}");
                assert!(out.contains("(3600.000 s)"), "{out}");
            }
            "export" => assert!(out.contains("360001 rows"), "{out}"),
            "plot" => assert_eq!(out.lines().count(), 8, "{out}"),
            _ => assert!(err.contains("replay: 1440004 messages published"), "{err}"),
        }
    }
    let _ = std::fs::remove_dir_all(&csv);
    std::fs::remove_file(&path).unwrap();
    let long = tmp("launch-6000.mcap");
    let run = format!("long-{}", std::process::id());
    let (o, peak) = common::run_measuring_memory(&[
        "launch",
        "--run",
        &run,
        "--set",
        "solver.duration_s=6000",
        "--out",
        long.to_str().unwrap(),
        "--overwrite",
    ]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(o.status.success(), "{err}");
    assert!(err.contains("600000 steps (6000.0 s simulated)"), "{err}");
    // The peaks it prints are read back from the recording's summary record.
    assert!(String::from_utf8_lossy(&o.stdout).contains("L4"), "{}", String::from_utf8_lossy(&o.stdout));
    let size = std::fs::metadata(&long).unwrap().len();
    eprintln!(
        "launch of 6000 s ({:.0} MiB recorded): {:.1} MiB resident at its largest process's peak",
        mb(size),
        mb(peak)
    );
    assert!(peak < LIMIT, "launch: {:.1} MiB resident", mb(peak));
    std::fs::remove_file(&long).unwrap();
}

/// A recording that shrinks while it is read (another process truncates or rewrites it) gives
/// an error that says so, where a mapped file gave SIGBUS (C5) and a whole-file read gave the
/// old bytes: the reader looks at the file's size again when a read comes up short.
#[test]
fn a_recording_that_shrinks_while_it_is_read_is_an_error_that_says_so() {
    use std::ops::ControlFlow;
    let path = tmp("shrinks.mcap");
    record("20", &path, &["--overwrite"]);
    let whole = std::fs::metadata(&path).unwrap().len();
    let rec = lashsim_recording::read::Recording::open(&path).unwrap();
    assert!(rec.indexed() && rec.warnings.is_empty(), "{:?}", rec.warnings);
    let mut seen = 0u64;
    let warnings = rec.for_each(0, u64::MAX, |_| {
        seen += 1;
        Ok(ControlFlow::Continue(()))
    });
    assert!(warnings.unwrap().is_empty());
    // Cut to a third, then read again through the same open recording.
    std::fs::OpenOptions::new().write(true).open(&path).unwrap().set_len(whole / 3).unwrap();
    let mut after = 0u64;
    let e = rec
        .for_each(0, u64::MAX, |_| {
            after += 1;
            Ok(ControlFlow::Continue(()))
        })
        .expect_err("a read past the new end");
    let e = format!("{e:#}");
    assert!(e.contains(&format!("shrank from {whole} to {} bytes", whole / 3)), "{e}");
    assert!(after > 0 && after < seen, "{after} of {seen} messages before the error");
    // Without a summary (the footer is gone), read from the start: the same error if the file
    // shrinks again under that pass.
    let rec = lashsim_recording::read::Recording::open(&path).unwrap();
    assert!(!rec.indexed());
    std::fs::OpenOptions::new().write(true).open(&path).unwrap().set_len(whole / 6).unwrap();
    let e = format!("{:#}", rec.for_each(0, u64::MAX, |_| Ok(ControlFlow::Continue(()))).expect_err("shrank"));
    assert!(e.contains(&format!("shrank from {} to {} bytes", whole / 3, whole / 6)), "{e}");
}
