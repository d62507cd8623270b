//! Replay and inspection (issue 6): recordings republished onto iceoryx2, re-simulated,
//! described, exported and drawn; live monitors in Rust and Python; the C header's layouts.

use crate::common;

use crate::common::lashsim;

use std::collections::BTreeMap;
use std::process::{Command, Stdio};

use iceoryx2::prelude::*;
use lashsim_messages::{LashingsMsg, Message, ShipMotionMsg, SupportsMsg, TrailerStateMsg};

fn tmp(name: &str) -> std::path::PathBuf {
    common::tmp_in("replay", name)
}

fn run_id(tag: &str) -> String {
    format!("r{}-{tag}", std::process::id())
}

fn ok(c: &mut Command) -> std::process::Output {
    let out = c.output().unwrap();
    assert!(out.status.success(), "{c:?}\n{}", String::from_utf8_lossy(&out.stderr));
    out
}

/// A recording of the default scenario, `duration` s long, made in one process.
fn record(name: &str, duration: &str) -> std::path::PathBuf {
    let path = tmp(name);
    if !path.exists() {
        ok(lashsim().args(["simulate", "--duration", duration, "--run", "orig", "--out"]).arg(&path));
    }
    path
}

/// Every message per channel suffix, read with the mcap crate (not lashsim's reader).
fn read(path: &std::path::Path) -> BTreeMap<String, Vec<(u32, u64, Vec<u8>)>> {
    let bytes = std::fs::read(path).unwrap();
    let mut out: BTreeMap<String, Vec<(u32, u64, Vec<u8>)>> = BTreeMap::new();
    for m in mcap::MessageStream::new(&bytes).unwrap() {
        let m = m.unwrap();
        let topic = m.channel.topic.splitn(3, '/').nth(2).unwrap().to_string();
        // The per-step channels only (the run description is published apart, latched; the
        // 3D scene is drawn from the replayed messages by whoever shows it).
        if topic == lashsim_messages::DESCRIPTION_TOPIC || topic.starts_with("scene/") {
            continue;
        }
        out.entry(topic).or_default().push((m.sequence, m.log_time, m.data.to_vec()));
    }
    out
}

type Sub<T> = iceoryx2::port::subscriber::Subscriber<ipc::Service, T, ()>;
type Factory<T> = iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>;

/// Reliable subscribers to all four services of a run, as a recorder would have.
struct Subscribers {
    _node: Node<ipc::Service>,
    _services: (Factory<ShipMotionMsg>, Factory<TrailerStateMsg>, Factory<LashingsMsg>, Factory<SupportsMsg>),
    ship: Sub<ShipMotionMsg>,
    state: Sub<TrailerStateMsg>,
    lashings: Sub<LashingsMsg>,
    supports: Sub<SupportsMsg>,
}

impl Subscribers {
    fn new(run: &str) -> Self {
        let node = lashsim_bus::make_node::<ipc::Service>("replay-test").unwrap();
        let s0 = lashsim_bus::reliable::<ipc::Service, ShipMotionMsg>(&node, run, 1).unwrap();
        let s1 = lashsim_bus::reliable::<ipc::Service, TrailerStateMsg>(&node, run, 1).unwrap();
        let s2 = lashsim_bus::reliable::<ipc::Service, LashingsMsg>(&node, run, 1).unwrap();
        let s3 = lashsim_bus::reliable::<ipc::Service, SupportsMsg>(&node, run, 1).unwrap();
        let b = lashsim_bus::BUFFER;
        let ship = s0.subscriber_builder().buffer_size(b).create().unwrap();
        let state = s1.subscriber_builder().buffer_size(b).create().unwrap();
        let lashings = s2.subscriber_builder().buffer_size(b).create().unwrap();
        let supports = s3.subscriber_builder().buffer_size(b).create().unwrap();
        lashsim_bus::connect(&ship);
        lashsim_bus::connect(&state);
        lashsim_bus::connect(&lashings);
        lashsim_bus::connect(&supports);
        Self { _node: node, _services: (s0, s1, s2, s3), ship, state, lashings, supports }
    }
}

fn cdr<T: lashsim_messages::Channel>(m: &T) -> Vec<u8> {
    m.to_cdr()
}

#[test]
fn replay_at_max_speed_delivers_every_message_in_order() {
    let _bus = common::shared();
    let file = record("max.mcap", "20");
    let recorded = read(&file);
    let run = run_id("max");
    let subs = Subscribers::new(&run);
    let replay = lashsim()
        .args(["replay", "--max-speed", "--subscribers", "1", "--run", &run])
        .arg(&file)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut got: BTreeMap<&str, Vec<Vec<u8>>> = BTreeMap::new();
    let want = recorded["ship/motion"].len();
    common::within_deadline("every replayed message", || {
        while let Some(s) = subs.ship.receive().unwrap() {
            got.entry("ship/motion").or_default().push(cdr(&*s));
        }
        while let Some(s) = subs.state.receive().unwrap() {
            got.entry("trailer/state").or_default().push(cdr(&*s));
        }
        while let Some(s) = subs.lashings.receive().unwrap() {
            got.entry("trailer/lashings").or_default().push(cdr(&*s));
        }
        while let Some(s) = subs.supports.receive().unwrap() {
            got.entry("trailer/supports").or_default().push(cdr(&*s));
        }
        got.values().map(Vec::len).sum::<usize>() >= 4 * want
    });
    drop(subs);
    let out = common::output_within_deadline("replay --max-speed", replay);
    assert!(out.status.success(), "replay failed: {}", String::from_utf8_lossy(&out.stderr));
    for (topic, msgs) in &recorded {
        let mine = &got[topic.as_str()];
        assert_eq!(mine.len(), msgs.len(), "{topic}: every message arrives");
        // In order and unchanged: what arrived, re-encoded, is what was recorded.
        for (k, (a, b)) in mine.iter().zip(msgs).enumerate() {
            assert_eq!(a, &b.2, "{topic}: message {k}");
        }
    }
    println!("replay --max-speed: {} messages per channel, all in order and byte-identical", want);
}

/// `--from` and `--to` seek: steps 100 to 350 of a recording, in order, nothing else, at a
/// pace of the recording's own (`--speed 20`). How closely the replay keeps the recorded gaps
/// is a figure: `cargo bench --bench replay` measures it.
#[test]
fn replay_keeps_the_recorded_order_and_seeks() {
    let _bus = common::shared();
    let file = record("pace.mcap", "4");
    let run = run_id("pace");
    let subs = Subscribers::new(&run);
    let replay = lashsim()
        .args([
            "replay",
            "--speed",
            "20",
            "--topics",
            "ship/motion",
            "--subscribers",
            "1",
            "--from",
            "1",
            "--to",
            "3.5",
        ])
        .args(["--run", &run])
        .arg(&file)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut arrivals: Vec<(u64, f64)> = Vec::new();
    common::within_deadline("251 samples replayed", || {
        while let Some(s) = subs.ship.receive().unwrap() {
            arrivals.push((s.step, s.t));
        }
        arrivals.len() >= 251
    });
    // And whatever else has come (nothing, after step 350); the replay ends once its
    // subscriber has gone.
    while let Some(s) = subs.ship.receive().unwrap() {
        arrivals.push((s.step, s.t));
    }
    drop(subs);
    let out = common::output_within_deadline("replay", replay);
    assert!(out.status.success(), "replay failed: {}", String::from_utf8_lossy(&out.stderr));
    // --from 1 --to 3.5 at a 0.01 s step: steps 100 to 350, nothing else, in order.
    let steps: Vec<u64> = arrivals.iter().map(|a| a.0).collect();
    assert_eq!(steps, (100..=350).collect::<Vec<u64>>());
    assert!(arrivals.iter().all(|(k, t)| (t - *k as f64 * 0.01).abs() < 1e-9), "t = 0.01 step");
}

#[test]
fn resimulation_is_byte_identical_and_follows_new_parameters() {
    let _bus = common::shared();
    let file = tmp("orig-launch.mcap");
    let run = run_id("orig");
    ok(lashsim().args(["launch", "--run", &run, "--set", "solver.duration_s=20", "--out"]).arg(&file));
    let same = tmp("resim-same.mcap");
    ok(lashsim().args(["replay", "--resimulate", "--run", &run_id("same"), "--out"]).arg(&same).arg(&file));
    let soft = tmp("resim-soft.mcap");
    ok(lashsim()
        .args(["replay", "--resimulate", "--run", &run_id("soft"), "--set", "lashings[0].stiffness_mn_per_m=4.0"])
        .arg("--out")
        .arg(&soft)
        .arg(&file));
    let (a, b, c) = (read(&file), read(&same), read(&soft));
    for topic in ["ship/motion", "trailer/state", "trailer/lashings", "trailer/supports"] {
        assert_eq!(a[topic].len(), 2001, "{topic}");
        assert!(a[topic] == b[topic], "{topic}: the re-simulation with the recorded scenario is byte-identical");
    }
    assert!(a["ship/motion"] == c["ship/motion"], "the softer run is driven by the same ship motion");
    let l1 = |m: &[(u32, u64, Vec<u8>)]| -> Vec<f64> {
        m.iter().map(|(_, _, d)| LashingsMsg::read_cdr(d).unwrap().lashings[0].tension).collect()
    };
    let (ta, tc) = (l1(&a["trailer/lashings"]), l1(&c["trailer/lashings"]));
    assert_eq!(tc.len(), 2001, "the softer run completes");
    let peak = |t: &[f64]| t.iter().copied().fold(0.0, f64::max);
    println!("L1 peak: {:.1} N recorded, {:.1} N with half its stiffness", peak(&ta), peak(&tc));
    assert!(ta.iter().zip(&tc).filter(|(x, y)| x != y).count() > 1000, "L1's forces differ");
}

#[test]
fn info_export_and_plot_read_whole_truncated_and_foreign_files() {
    let _bus = common::shared();
    let file = record("inspect.mcap", "10");
    let info = ok(lashsim().arg("info").arg(&file));
    let text = String::from_utf8(info.stdout).unwrap();
    for want in ["orig/ship/motion", "orig/trailer/lashings", "1001", "0.000 s to 10.000 s", "L1", "98.1", "paper"] {
        assert!(text.contains(want), "info lacks `{want}`:\n{text}");
    }
    // The CSV export against the in-process simulation of the same scenario.
    let dir = tmp("csv");
    ok(lashsim().arg("export").arg(&file).arg("--csv").arg(&dir));
    let csv = std::fs::read_to_string(dir.join("trailer_lashings.csv")).unwrap();
    let mut lines = csv.lines();
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    assert_eq!(&head[..4], &["step", "time_s", "L1_tension_N", "L1_force_x_N"]);
    assert!(head.contains(&"R4_utilisation_1") && head.contains(&"L3_moment_z_Nm"), "{head:?}");
    let built =
        lashsim_scenario::Scenario::parse(lashsim_scenario::PAPER_SCENARIO, "paper", &["solver.duration_s=10".into()])
            .unwrap()
            .build("paper")
            .unwrap();
    let mut direct = Vec::new();
    lashsim_run::run_until(&built, built.steps, |s| {
        let out = s.out;
        direct.push(out.lashings[3].tension);
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    let col = head.iter().position(|h| *h == "L4_tension_N").unwrap();
    let exported: Vec<f64> = lines.map(|l| l.split(',').nth(col).unwrap().parse().unwrap()).collect();
    assert_eq!(exported, direct, "the exported L4 tension is the simulated one, bit for bit");
    let figs = tmp("figs");
    ok(lashsim().arg("plot").arg(&file).arg("--out").arg(&figs));
    for f in ["ship-motion", "lashing-tensions", "support-forces", "peak-utilisation"] {
        for ext in ["png", "svg"] {
            let p = figs.join(format!("{f}.{ext}"));
            let bytes = std::fs::read(&p).unwrap();
            assert!(bytes.len() > 5000, "{}: {} bytes", p.display(), bytes.len());
            if ext == "png" {
                assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
            } else {
                assert!(String::from_utf8_lossy(&bytes).contains("<svg"));
            }
        }
    }

    // Truncated in the middle: warnings, what can be read, and no panic.
    let bytes = std::fs::read(&file).unwrap();
    let cut = tmp("cut.mcap");
    std::fs::write(&cut, &bytes[..bytes.len() * 2 / 3]).unwrap();
    let info = lashsim().arg("info").arg(&cut).output().unwrap();
    assert!(info.status.success());
    let (out, err) = (String::from_utf8_lossy(&info.stdout), String::from_utf8_lossy(&info.stderr));
    assert!(err.contains("warning") && err.contains("truncated"), "{err}");
    assert!(out.contains("orig/trailer/lashings") && out.contains("not whole"), "{out}");
    for cmd in [vec!["export", "--csv"], vec!["plot", "--out"]] {
        let o = lashsim().arg(cmd[0]).arg(&cut).arg(cmd[1]).arg(tmp(&format!("cut-{}", cmd[0]))).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stderr).contains("warning"));
    }

    // Not MCAP: a clear error naming the file.
    let foreign = tmp("scenario.mcap");
    std::fs::write(&foreign, lashsim_scenario::PAPER_SCENARIO).unwrap();
    for cmd in [vec!["info"], vec!["export", "--csv", "x"], vec!["plot", "--out", "x"], vec!["replay"]] {
        let o = lashsim().arg(cmd[0]).arg(&foreign).args(&cmd[1..]).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains("scenario.mcap") && err.contains("not an MCAP"), "{cmd:?}: {err}");
        assert!(!err.contains("panicked"));
    }
}

/// Byte flips and truncations at random places: every command reads what it can, warns, and
/// never panics.
#[test]
fn the_commands_survive_random_damage() {
    let _bus = common::shared();
    let file = record("damage.mcap", "5");
    let bytes = std::fs::read(&file).unwrap();
    // A fixed-seed generator: the damaged files are the same on every run.
    let mut x = 0x2545_f491_4f6c_dd1du64;
    let mut next = move || {
        x ^= x << 13;
        x ^= x >> 7;
        x ^= x << 17;
        x
    };
    for case in 0..8 {
        let mut b = bytes.clone();
        if case % 2 == 0 {
            b.truncate((next() as usize) % b.len());
        } else {
            for _ in 0..4 {
                let i = (next() as usize) % b.len();
                b[i] ^= 1 << (next() % 8);
            }
        }
        let p = tmp(&format!("damaged-{case}.mcap"));
        std::fs::write(&p, &b).unwrap();
        for cmd in [vec!["info"], vec!["export", "--csv"], vec!["plot", "--out"]] {
            let mut c = lashsim();
            c.arg(cmd[0]).arg(&p);
            if cmd.len() > 1 {
                c.arg(cmd[1]).arg(tmp(&format!("damaged-{case}-{}", cmd[0])));
            }
            let o = c.output().unwrap();
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(!err.contains("panicked") && o.status.code().is_some_and(|c| c <= 1), "{cmd:?} case {case}: {err}");
        }
    }
}

/// A run for monitors to watch: paced at 4x real time (400 steps a second, so that a lossy
/// monitor sees consecutive steps) for up to 1000 s, stopped by [`stop`] once the test's
/// monitors are done: it lasts as long as the test's action.
fn spawn_launch(run: &str) -> std::process::Child {
    lashsim()
        .args(["launch", "--run", run, "--realtime", "4", "--set", "solver.duration_s=1000"])
        .arg("--out")
        .arg(tmp(&format!("{run}.mcap")))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Stop a run of [`spawn_launch`] with Ctrl-C (SIGINT): the recorder finishes its file.
fn stop(launch: std::process::Child) {
    common::kill(launch.id(), "-INT");
    let o = common::output_within_deadline("the interrupted run", launch);
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("SIGINT"), "{e}");
}

#[test]
fn rust_monitors_receive_live_data() {
    let _bus = common::shared();
    let run = run_id("live");
    let launch = spawn_launch(&run);
    let echo = lashsim().args(["echo", "trailer/lashings", "--run", &run, "-n", "20"]).output().unwrap();
    assert!(echo.status.success(), "{}", String::from_utf8_lossy(&echo.stderr));
    let text = String::from_utf8(echo.stdout).unwrap();
    let steps: Vec<u64> = text
        .lines()
        .map(|l| l.split_whitespace().next().unwrap().strip_prefix("step=").unwrap().parse().unwrap())
        .collect();
    assert_eq!(steps.len(), 20);
    assert!(steps.windows(2).all(|w| w[1] > w[0]), "live steps increase: {steps:?}");
    // Named as the run names them, from its description on the bus (no --scenario given).
    for id in ["L1", "L4", "R1", "R4"] {
        assert!(text.lines().all(|l| l.contains(&format!(" {id}_tension_N="))), "{id} in every message:\n{text}");
    }
    assert!(!text.contains("lashing0"), "{text}");
    // The description itself, as echo prints it: one line per lashing with its side and MSL
    // from the scenario (eight chains of MSL 10 t·g = 98.1 kN, L on port, R on starboard),
    // and its breaking load (a chain's MSL is half of it, CSS Code Annex 13 Table 1).
    let d = lashsim().args(["echo", "run/description", "--run", &run]).output().unwrap();
    assert!(d.status.success(), "{}", String::from_utf8_lossy(&d.stderr));
    let d = String::from_utf8(d.stdout).unwrap();
    assert!(d.starts_with(&format!("run_id={run} scenario_name=paper-0.9L-main-deck ")), "{d}");
    assert!(d.contains("lashing id=L1 side=port msl_N=98100 breaking_load_N=196200\n"), "{d}");
    assert!(d.contains("lashing id=R4 side=starboard msl_N=98100 breaking_load_N=196200\n"), "{d}");
    assert!(
        d.contains("support name=trestle\n") && d.contains("coordinate index=0 name=\"chassis x\" unit=m\n"),
        "{d}"
    );
    let mon = lashsim().args(["monitor", "--run", &run, "--duration", "1.5", "--alarm", "0.05"]).output().unwrap();
    assert!(mon.status.success(), "{}", String::from_utf8_lossy(&mon.stderr));
    let m = String::from_utf8(mon.stdout).unwrap();
    let last = m.rsplit("lashsim monitor").next().unwrap();
    for want in [&format!("lashsim/{run}/live/trailer/lashings") as &str, "ship  t", "R4", "kN"] {
        assert!(last.contains(want), "monitor lacks `{want}`:\n{last}");
    }
    // It counts what it received: a positive rate on the ship's motion (how many a second is
    // the pacing's figure, not this test's).
    let rate: f64 = last
        .lines()
        .find(|l| l.contains("/live/ship/motion"))
        .and_then(|l| l.split_whitespace().nth(2))
        .unwrap()
        .parse()
        .unwrap();
    assert!(rate > 0.0, "{rate}");
    stop(launch);
}

#[test]
fn the_python_monitor_receives_live_data() {
    let _bus = common::shared();
    let python = common::python();
    let run = run_id("py");
    let launch = spawn_launch(&run);
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/python/monitor.py");
    // Built only from the generated ctypes mirrors: the lashing is named as the run names it,
    // from the run's description on the bus.
    let out =
        Command::new(python).arg(script).args(["--run", &run, "--count", "10", "--lashing", "L1"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("# step t_s L1_tension_N\n"), "{text}");
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .map(|l| l.split(' ').map(|x| x.parse().unwrap()).collect())
        .collect();
    assert_eq!(rows.len(), 10, "{text}");
    assert!(rows.iter().all(|r| r.len() == 3), "step, time and L1's tension: {text}");
    assert!(rows.windows(2).all(|w| w[1][0] > w[0][0]), "steps increase");
    assert!(rows.iter().all(|r| (r[1] - r[0] * 0.01).abs() < 1e-6), "t = 0.01 step");
    stop(launch);
    // What the Python monitor printed is, bit for bit (Python's repr round-trips), what the
    // run recorded for L1.
    let path = tmp(&format!("{run}.mcap"));
    let l1 =
        lashsim_recording::read::Recording::open(&path).unwrap().lashing_ids().iter().position(|x| x == "L1").unwrap();
    let rec = read(&path);
    for r in &rows {
        let (_, _, d) = &rec["trailer/lashings"][r[0] as usize];
        let m = LashingsMsg::read_cdr(d).unwrap();
        assert_eq!(m.lashings[l1].tension, r[2], "step {}: L1", r[0]);
    }
}

/// `--loop` starts again at the end, and a live monitor reads a replay as it reads a run.
#[test]
fn a_looping_replay_feeds_a_live_monitor() {
    let _bus = common::shared();
    let file = record("loop.mcap", "1");
    let run = run_id("loop");
    let replay = lashsim()
        .args(["replay", "--loop", "--speed", "4", "--topics", "ship/motion", "--run", &run])
        .arg(&file)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // 101 samples a pass at 4x: one pass every 0.25 s; 150 samples take a second pass.
    let echo = lashsim().args(["echo", "ship/motion", "--run", &run, "-n", "150"]).output().unwrap();
    assert!(echo.status.success(), "{}", String::from_utf8_lossy(&echo.stderr));
    let steps: Vec<u64> = String::from_utf8(echo.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().next().unwrap().strip_prefix("step=").unwrap().parse().unwrap())
        .collect();
    assert_eq!(steps.len(), 150);
    let restarts = steps.windows(2).filter(|w| w[1] < w[0]).count();
    assert!(restarts >= 1, "the replay went round again: {steps:?}");
    assert!(steps.windows(2).all(|w| w[1] > w[0] || w[1] <= 5), "in order within a pass");
    // Ctrl-C (SIGINT) ends it.
    #[allow(unsafe_code)]
    // SAFETY: kill(2) with a live child's pid.
    unsafe {
        libc::kill(replay.id() as i32, libc::SIGINT);
    }
    common::output_within_deadline("replay --loop after SIGINT", replay);
}

/// N20: `replay` published NaN, infinities and repeated steps from an altered file, without a
/// word, and monitors showed them as the run's. A copy of a recording, written with the mcap
/// crate, with a NaN roll at ship step 50, an infinite heave rate at ship step 70 and lashings
/// step 60 written twice: the replay publishes every other message, byte for byte, says what
/// it left out, and counts it.
#[test]
fn an_altered_recordings_nan_infinite_and_repeated_steps_are_not_published() {
    use lashsim_messages::Message as _;
    let _bus = common::shared();
    let file = record("alter-src.mcap", "5");
    let altered = tmp("altered.mcap");
    common::altered_recording(&file, &altered, |m| {
        let topic = m.channel.topic.clone();
        if topic.ends_with("/ship/motion") && (m.sequence == 50 || m.sequence == 70) {
            let mut s = ShipMotionMsg::read_cdr(&m.data).unwrap();
            if m.sequence == 50 {
                s.disp[3] = f64::NAN;
            } else {
                s.vel[2] = f64::INFINITY;
            }
            m.data = s.to_cdr().into();
        }
        topic.ends_with("/trailer/lashings") && m.sequence == 60
    });
    let recorded = read(&file);
    let run = run_id("altered");
    let subs = Subscribers::new(&run);
    let replay = lashsim()
        .args(["replay", "--max-speed", "--subscribers", "1", "--run", &run])
        .arg(&altered)
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (mut ship, mut lashings) = (Vec::new(), Vec::new());
    let want = recorded["ship/motion"].len();
    common::within_deadline("the replayed messages", || {
        while let Some(s) = subs.ship.receive().unwrap() {
            ship.push(cdr(&*s));
        }
        while let Some(s) = subs.lashings.receive().unwrap() {
            lashings.push(cdr(&*s));
        }
        while subs.state.receive().unwrap().is_some() {}
        while subs.supports.receive().unwrap().is_some() {}
        ship.len() >= want - 2 && lashings.len() >= want
    });
    drop(subs);
    let out = common::output_within_deadline("replay of the altered file", replay);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{err}");
    // Every recorded ship step but 50 and 70, unchanged; every lashings step once.
    let expected: Vec<&Vec<u8>> =
        recorded["ship/motion"].iter().filter(|(seq, ..)| *seq != 50 && *seq != 70).map(|m| &m.2).collect();
    assert_eq!(ship.iter().collect::<Vec<_>>(), expected);
    assert_eq!(
        lashings.iter().collect::<Vec<_>>(),
        recorded["trailer/lashings"].iter().map(|m| &m.2).collect::<Vec<_>>()
    );
    assert!(err.contains("ship/motion step 50 holds a value that is not finite (NaN or ±inf): not published"), "{err}");
    assert!(err.contains("trailer/lashings step 60 comes after step 60 of its channel"), "{err}");
    assert!(err.contains("2 message(s) with a value that is not finite and 1 repeating"), "{err}");
}
