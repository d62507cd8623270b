//! A run across two shared-memory domains linked over zenoh (issue 20): two iceoryx2 roots on
//! this machine stand in for two hosts, so that no service is shared but through the link, and
//! the link talks over explicit loopback endpoints only (no scouting, no gossip).

use crate::common;

use crate::common::{kill, lashsim, payloads, pid_of};

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};

fn tmp(name: &str) -> PathBuf {
    common::tmp_in("link", name)
}

fn run_id(tag: &str) -> String {
    format!("t{}-{tag}", std::process::id())
}

/// An iceoryx2 configuration whose services live under their own root: a domain of its own.
fn domain(tag: &str) -> PathBuf {
    let root = tmp(&format!("domain-{tag}"));
    std::fs::create_dir_all(&root).unwrap();
    let file = tmp(&format!("domain-{tag}.toml"));
    std::fs::write(&file, format!("[global]\nroot-path = \"{}/\"\n", root.display())).unwrap();
    file
}

/// A free TCP port on the loopback interface.
fn port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port()
}

/// `lashsim ARGS` in domain `d`.
fn in_domain(d: &Path) -> Command {
    let mut c = lashsim();
    c.env("LASHSIM_ICEORYX2_CONFIG", d);
    c
}

/// The two halves of run `run`: the ship in domain A (listening on `port`), the trailer and
/// the recorder in domain B (connecting), started together.
fn split_run(run: &str, a: &Path, b: &Path, port: u16, out: &Path, extra: &[&str]) -> (Child, Child) {
    split_run_holding(run, a, b, port, out, extra, &[])
}

/// As [`split_run`], with `ship_extra` given to the ship's side alone (`--hold-at-step`, which
/// holds the ship-motion node).
fn split_run_holding(
    run: &str,
    a: &Path,
    b: &Path,
    port: u16,
    out: &Path,
    extra: &[&str],
    ship_extra: &[&str],
) -> (Child, Child) {
    let ship = in_domain(a)
        .args(["launch", "--run", run, "--nodes", "ship", "--listen", &format!("tcp/127.0.0.1:{port}")])
        .args(extra)
        .args(ship_extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let trailer = in_domain(b)
        .args(["launch", "--run", run, "--nodes", "trailer,recorder", "--connect", &format!("tcp/127.0.0.1:{port}")])
        .args(extra)
        .arg("--out")
        .arg(out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    (ship, trailer)
}

/// Stop both halves of a linked run with Ctrl-C (SIGINT), once a test has done what it ran
/// them for: each says it was interrupted, and no process of the run is left.
fn interrupt(run: &str, ship: Child, trailer: Child) {
    kill(trailer.id(), "-INT");
    kill(ship.id(), "-INT");
    for (c, side) in [(trailer, "B"), (ship, "A")] {
        let (ok, err) = finish(c, side);
        assert!(!ok && err.contains("interrupted"), "side {side}: {err}");
    }
    common::none_left(&format!("--run {run}"));
}

fn finish(c: Child, side: &str) -> (bool, String) {
    let o = common::output_within_deadline(format!("side {side}"), c);
    let err = String::from_utf8_lossy(&o.stderr).into_owned();
    println!("--- {side}\n{err}");
    (o.status.success(), err)
}

/// Acceptance 1: the ship-motion node in domain A, the trailer-dynamics node and the recorder
/// in domain B, at full speed over 30 001 steps. The run completes, no sample is lost, and the
/// recording's messages are byte for byte those `simulate --out` writes in one process.
#[test]
fn a_run_split_over_two_linked_domains_records_what_simulate_does() {
    let _bus = common::shared();
    let (a, b) = (domain("a1"), domain("b1"));
    let run = run_id("split");
    let (linked, single) = (tmp("split.mcap"), tmp("single.mcap"));
    let set = ["--set", "solver.duration_s=300"];
    let (ship, trailer) = split_run(&run, &a, &b, port(), &linked, &set);
    let (ok_b, err_b) = finish(trailer, "B");
    let (ok_a, err_a) = finish(ship, "A");
    assert!(ok_a && ok_b, "A: {err_a}\nB: {err_b}");
    assert!(err_a.contains("ship/motion: 30001 samples sent"), "{err_a}");
    assert!(err_b.contains("ship/motion: 30001 samples delivered"), "{err_b}");
    let o = lashsim().args(["simulate", "--run", &run]).args(set).arg("--out").arg(&single).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let (pl, ps) = (payloads(&linked), payloads(&single));
    assert_eq!(pl.keys().collect::<Vec<_>>(), ps.keys().collect::<Vec<_>>());
    for (topic, msgs) in &pl {
        assert!(msgs == &ps[topic], "{topic}: the linked run's messages differ from simulate's");
    }
    assert_eq!(pl["ship/motion"].len(), 30001);
    assert_eq!(pl["trailer/lashings"].len(), 30001);
}

/// Acceptance 2: a monitor in domain A (`lashsim echo`) sees the lashings the trailer node
/// publishes in domain B, named by the run's description, which crossed the link too.
#[test]
fn a_monitor_in_the_ships_domain_sees_the_trailers_lashings() {
    let _bus = common::shared();
    let (a, b) = (domain("a2"), domain("b2"));
    let run = run_id("monitor");
    let out = tmp("monitor.mcap");
    // At five times real time, for as long as the monitors take: stopped then.
    let (ship, trailer) =
        split_run(&run, &a, &b, port(), &out, &["--realtime", "5", "--set", "solver.duration_s=1000"]);
    // The description crosses first: the trailer node hands it out once it runs.
    let d = in_domain(&a).args(["echo", "--run", &run, "run/description", "-n", "1", "--wait", "30"]).output().unwrap();
    let described = String::from_utf8_lossy(&d.stdout).into_owned();
    assert!(described.contains(&format!("run_id={run}")) && described.contains("lashing id=R4"), "{described}");
    let echo =
        in_domain(&a).args(["echo", "--run", &run, "trailer/lashings", "-n", "5", "--wait", "20"]).output().unwrap();
    let text = String::from_utf8_lossy(&echo.stdout).into_owned();
    interrupt(&run, ship, trailer);
    assert!(echo.status.success(), "{}", String::from_utf8_lossy(&echo.stderr));
    let lines: Vec<&str> = text.lines().collect();
    assert_eq!(lines.len(), 5, "{text}");
    for l in &lines {
        assert!(l.starts_with("step=") && l.contains("L1_tension_N=") && l.contains("R4_tension_N="), "{l}");
    }
    // Not the latched sample over and over: the steps advance.
    let step = |l: &str| l.split(' ').next().unwrap().trim_start_matches("step=").parse::<u64>().unwrap();
    assert!(step(lines[4]) > step(lines[0]), "{text}");
}

/// Acceptance 3: killing the link mid-run. Both sides notice, stop and say why; the recording
/// reads back up to its last chunk; the next run with the same id is not blocked by what the
/// dead link left behind.
#[test]
fn killing_the_link_mid_run_stops_both_sides_and_the_next_run_goes_on() {
    let _bus = common::shared();
    let (a, b) = (domain("a3"), domain("b3"));
    let run = run_id("kill");
    let out = tmp("kill.mcap");
    let _ = std::fs::remove_file(&out);
    let port = port();
    // Mid-run: the ship at step 1500 of 6000 at once, held until the recorder has flushed two
    // chunks, then stepping at five times real time while the link is killed (a ship that
    // steps notices that its consumers have gone; a held one waits for the link's word).
    let go = tmp("kill.release");
    let _ = std::fs::remove_file(&go);
    let g = go.to_str().unwrap();
    let hold = ["--hold-at-step", "1500", "--release-file", g, "--realtime", "5"];
    let (ship, trailer) = split_run_holding(&run, &a, &b, port, &out, &["--set", "solver.duration_s=60"], &hold);
    common::wait_for_recorded(&out, "trailer/lashings", 1000);
    common::release(&go);
    let link = pid_of(&format!("lashsim link --run {run} --here trailer")).expect("the link of domain B");
    kill(link, "-KILL");
    let (ok_b, err_b) = finish(trailer, "B");
    let (ok_a, err_a) = finish(ship, "A");
    assert!(!ok_b && err_b.contains("the link process failed with signal 9 (SIGKILL)"), "{err_b}");
    assert!(!ok_a && err_a.contains("the link process failed") && err_a.contains("has gone"), "{err_a}");
    common::none_left(&format!("--run {run}"));
    // The recording: what was recorded, finished as an interrupted run.
    let p = payloads(&out);
    let n = p["trailer/lashings"].len();
    assert!((1000..6001).contains(&n), "{n} steps recorded");
    let s = common::summary(&out);
    assert_eq!(s["completed"], "false");
    assert_eq!(s["messages.trailer/lashings"], n.to_string());
    // Again, with the same id and the same endpoints.
    let again = tmp("again.mcap");
    let (ship, trailer) = split_run(&run, &a, &b, port, &again, &["--set", "solver.duration_s=20"]);
    let (ok_b, err_b) = finish(trailer, "B");
    let (ok_a, err_a) = finish(ship, "A");
    assert!(ok_a && ok_b, "A: {err_a}\nB: {err_b}");
    assert_eq!(payloads(&again)["trailer/lashings"].len(), 2001);
}

/// N11 across the link: with domain B's link process stopped, B's trailer node and recorder
/// waited for it without a word (9.7 minutes in the campaign, until killed). B's launcher now
/// names its stopped link after the stall timeout and stops B's run, and A, whose importer has
/// gone, stops too.
#[test]
fn a_stopped_link_is_named_and_both_sides_stop() {
    let _bus = common::shared();
    let (a, b) = (domain("a-stop"), domain("b-stop"));
    let run = run_id("stopped-link");
    let out = tmp("stopped-link.mcap");
    let _ = std::fs::remove_file(&out);
    let port = port();
    let mut ship = in_domain(&a);
    let mut trailer = in_domain(&b);
    for c in [&mut ship, &mut trailer] {
        c.env("LASHSIM_STALL_TIMEOUT_S", "0.5");
    }
    let ship = ship
        .args(["launch", "--run", &run, "--nodes", "ship", "--listen", &format!("tcp/127.0.0.1:{port}")])
        .args(["--set", "solver.duration_s=100000", "--realtime", "5"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let trailer = trailer
        .args(["launch", "--run", &run, "--nodes", "trailer,recorder", "--connect", &format!("tcp/127.0.0.1:{port}")])
        .args(["--set", "solver.duration_s=100000", "--realtime", "5", "--out"])
        .arg(&out)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    common::wait_for_recorded(&out, "trailer/lashings", 500);
    let link = pid_of(&format!("lashsim link --run {run} --here trailer")).expect("the link of domain B");
    kill(link, "-STOP");
    let (ok_b, err_b) = finish(trailer, "B");
    let (ok_a, err_a) = finish(ship, "A");
    assert!(!ok_b && err_b.contains(&format!("the link process (pid {link}) has been stopped for 0.5 s")), "{err_b}");
    assert!(!ok_a && err_a.contains("has gone"), "{err_a}");
    common::none_left(&format!("--run {run}"));
    let s = common::summary(&out);
    assert_eq!(s["completed"], "false");
}

/// N13: a second importer of a run's channel was not refused as documented. With the ship in
/// domain A serving domain B, a domain C that imports the same run (its own trailer and
/// recorder, the same run id and endpoint) is told by A's exporter that it serves another
/// domain, and stops with that word; A and B go on and complete, B's recording whole.
#[test]
fn a_second_importing_domain_is_refused_and_the_first_goes_on() {
    let _bus = common::shared();
    let (a, b, c) = (domain("a-two"), domain("b-two"), domain("c-two"));
    let run = run_id("two-importers");
    let (out, other) = (tmp("two-importers.mcap"), tmp("two-importers-c.mcap"));
    let _ = std::fs::remove_file(&out);
    let _ = std::fs::remove_file(&other);
    let port = port();
    let go = tmp("two-importers.release");
    let _ = std::fs::remove_file(&go);
    let hold = ["--hold-at-step", "1500", "--release-file", go.to_str().unwrap()];
    let (ship, trailer) = split_run_holding(&run, &a, &b, port, &out, &["--set", "solver.duration_s=20"], &hold);
    // B is in the stream: its recorder has written two chunks.
    common::wait_for_recorded(&out, "trailer/lashings", 1000);
    let third = in_domain(&c)
        .args(["launch", "--run", &run, "--nodes", "trailer,recorder", "--connect", &format!("tcp/127.0.0.1:{port}")])
        .args(["--set", "solver.duration_s=20", "--out"])
        .arg(&other)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (ok_c, err_c) = finish(third, "C");
    assert!(!ok_c && err_c.contains("refused by the other end: its exporter serves another domain already"), "{err_c}");
    common::release(&go);
    let (ok_b, err_b) = finish(trailer, "B");
    let (ok_a, err_a) = finish(ship, "A");
    assert!(ok_a && ok_b, "A: {err_a}\nB: {err_b}");
    assert_eq!(payloads(&out)["trailer/lashings"].len(), 2001);
    common::none_left(&format!("--run {run}"));
}

/// N12: with the ship's launcher killed (SIGKILL), its link, told by the parent-death signal
/// to stop, panicked on its first line to the dead launcher's stderr (EPIPE), and left its
/// latched services as a dead node's. Every line a lashsim process writes to stderr now goes
/// through `lashsim_bus::writeln_err`, which a closed stderr cannot turn into a panic: domain A
/// is left clean, and B stops naming the link's end.
#[test]
fn killing_the_ships_launcher_leaves_its_domain_clean() {
    let _bus = common::shared();
    let (a, b) = (domain("a-n12"), domain("b-n12"));
    let run = run_id("n12");
    let out = tmp("n12.mcap");
    let _ = std::fs::remove_file(&out);
    let go = tmp("n12.release");
    let _ = std::fs::remove_file(&go);
    let hold = ["--hold-at-step", "1500", "--release-file", go.to_str().unwrap(), "--realtime", "5"];
    let (ship, trailer) = split_run_holding(&run, &a, &b, port(), &out, &["--set", "solver.duration_s=60"], &hold);
    common::wait_for_recorded(&out, "trailer/lashings", 1000);
    common::release(&go);
    kill(ship.id(), "-KILL");
    let _ = common::output_within_deadline("side A", ship);
    let (ok_b, err_b) = finish(trailer, "B");
    assert!(!ok_b && err_b.contains("has gone"), "{err_b}");
    common::none_left(&format!("--run {run}"));
    let list = common::run_within_deadline(in_domain(&a).args(["list"]));
    let text = String::from_utf8_lossy(&list.stdout);
    assert!(!text.contains("dead") && !text.contains("stale"), "domain A after its launcher's SIGKILL:\n{text}");
}

/// Bad input to a linked launch is refused before anything starts, naming the flag.
#[test]
fn bad_link_arguments_start_nothing() {
    let _bus = common::shared();
    let a = domain("a4");
    let cases: [(&[&str], &str); 6] = [
        (&["--nodes", "ship"], "give --listen ENDPOINT or --connect ENDPOINT"),
        (&["--nodes", "ship", "--listen", "127.0.0.1:7447"], "--listen `127.0.0.1:7447`: not a zenoh endpoint"),
        (&["--nodes", "ship", "--connect", "udp/127.0.0.1:7447"], "over TCP only"),
        (&["--nodes", "ship", "--zenoh-config", "/nonexistent/zenoh.json5"], "/nonexistent/zenoh.json5"),
        (&["--nodes", "boat", "--listen", "tcp/127.0.0.1:7447"], "boat"),
        (&["--nodes", "ship", "--listen", "tcp/127.0.0.1:99999"], "a port from 0 to 65535"),
    ];
    for (args, expect) in cases {
        let o = in_domain(&a).args(["launch", "--run", &run_id("bad")]).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        assert!(!o.status.success() && err.contains(expect), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    let o = lashsim().env("LASHSIM_ICEORYX2_CONFIG", "/nonexistent/iox2.toml").args(["list"]).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!o.status.success() && err.contains("LASHSIM_ICEORYX2_CONFIG=/nonexistent/iox2.toml"), "{err}");
}

/// The link's wire is readable without lashsim: a plain zenoh subscriber (Python's
/// `eclipse-zenoh`) on `lashsim/<run>/ship/motion` gets samples whose encoding names their
/// schema, `application/cdr;lashsim/msg/ShipMotion`, and a CDR reader nobody here wrote
/// (`mcap-ros2-support`, given schemas/ShipMotion.msg) decodes them to the recording's values.
#[test]
fn a_plain_zenoh_subscriber_decodes_the_links_cdr_with_a_third_party_reader() {
    let _bus = common::shared();
    let (a, b) = (domain("a5"), domain("b5"));
    let run = run_id("zpy");
    let out = tmp("zpy.mcap");
    let p = port();
    // At five times real time, until the recorder has every step the subscriber took.
    let (ship, trailer) = split_run(&run, &a, &b, p, &out, &["--realtime", "5", "--set", "solver.duration_s=1000"]);
    let py = Command::new(common::python())
        .arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/zenoh_subscriber.py"))
        .arg(format!("tcp/127.0.0.1:{p}"))
        .arg(format!("lashsim/{run}/ship/motion"))
        .arg("50")
        .output()
        .unwrap();
    assert!(py.status.success(), "{}", String::from_utf8_lossy(&py.stderr));
    let lines: Vec<serde_json::Value> =
        String::from_utf8_lossy(&py.stdout).lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    let newest = lines.iter().filter_map(|l| l["fields"]["step"].as_u64()).max().unwrap_or(0) as usize;
    common::wait_for_recorded(&out, "ship/motion", newest + 1);
    interrupt(&run, ship, trailer);
    let recorded = payloads(&out)["ship/motion"].clone();
    assert_eq!(lines.len(), 50);
    let mut last = None;
    for l in &lines {
        assert_eq!(l["encoding"], "application/cdr;lashsim/msg/ShipMotion", "{l}");
        let f = &l["fields"];
        let k = f["step"].as_u64().unwrap();
        if let Some(j) = last {
            assert_eq!(k, j + 1, "the subscriber's samples are contiguous");
        }
        last = Some(k);
        let m =
            <lashsim_messages::ShipMotionMsg as lashsim_messages::Message>::read_cdr(&recorded[k as usize]).unwrap();
        assert_eq!(f["t"].as_f64().unwrap(), m.t);
        let disp: Vec<f64> = f["disp"].as_array().unwrap().iter().map(|v| v.as_f64().unwrap()).collect();
        assert_eq!(disp, m.disp.to_vec(), "step {k}");
        assert_eq!(f["wave_elevation"].as_f64().unwrap(), m.wave_elevation);
    }
}

/// A third domain of monitors only (a shore workstation): its `lashsim link` connects to both
/// hosts, its `echo` sees the trailer's lashings, and killing it mid-run disturbs nothing: the
/// run completes, its recording whole.
#[test]
fn a_monitors_domain_comes_and_goes_without_disturbing_the_run() {
    let _bus = common::shared();
    let (a, b, c) = (domain("a6"), domain("b6"), domain("c6"));
    let run = run_id("shore");
    let out = tmp("shore.mcap");
    let (pa, pb) = (port(), port());
    let ship = in_domain(&a)
        .args(["launch", "--run", &run, "--nodes", "ship", "--listen", &format!("tcp/127.0.0.1:{pa}")])
        .args(["--realtime", "5", "--set", "solver.duration_s=40"])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let trailer = in_domain(&b)
        .args(["launch", "--run", &run, "--nodes", "trailer,recorder"])
        .args(["--connect", &format!("tcp/127.0.0.1:{pa}"), "--listen", &format!("tcp/127.0.0.1:{pb}")])
        .args(["--realtime", "5", "--set", "solver.duration_s=40", "--out"])
        .arg(&out)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut shore = in_domain(&c)
        .args(["link", "--run", &run, "--connect", &format!("tcp/127.0.0.1:{pa}")])
        .args(["--connect", &format!("tcp/127.0.0.1:{pb}")])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let echo =
        in_domain(&c).args(["echo", "--run", &run, "trailer/lashings", "-n", "3", "--wait", "30"]).output().unwrap();
    let text = String::from_utf8_lossy(&echo.stdout).into_owned();
    assert!(echo.status.success(), "{}", String::from_utf8_lossy(&echo.stderr));
    assert_eq!(text.lines().count(), 3, "{text}");
    assert!(text.lines().all(|l| l.starts_with("step=") && l.contains("L1_tension_N=")), "{text}");
    kill(shore.id(), "-KILL");
    shore.wait().unwrap();
    let (ok_b, err_b) = finish(trailer, "B");
    let (ok_a, err_a) = finish(ship, "A");
    assert!(ok_a && ok_b, "A: {err_a}\nB: {err_b}");
    assert_eq!(payloads(&out)["trailer/lashings"].len(), 4001);
    assert_eq!(common::summary(&out)["completed"], "true");
}

/// Nothing of a linked run talks to any address but the loopback interface's: both halves
/// run under strace, and every socket address their processes (launch, the nodes, the link,
/// zenoh's threads) connect, bind or send to is 127.0.0.1, a Unix socket (iceoryx2's events)
/// or the kernel's netlink (zenoh listing the interfaces). No multicast scouting, no gossip.
#[test]
fn a_linked_run_talks_to_the_loopback_interface_only() {
    let _bus = common::shared();
    let strace = Command::new("strace").arg("-V").output();
    assert!(
        strace.is_ok_and(|o| o.status.success()),
        "this test needs strace: `apt-get install strace` (.ci/run installs it)"
    );
    let (a, b) = (domain("a7"), domain("b7"));
    let run = run_id("loopback");
    let out = tmp("loopback.mcap");
    let p = port();
    let traced = |d: &Path, log: &Path, args: &[&str]| {
        Command::new("strace")
            .args(["-f", "-qq", "-e", "trace=connect,bind,sendto,sendmsg,sendmmsg", "-o"])
            .arg(log)
            .arg(env!("CARGO_BIN_EXE_lashsim"))
            .args(args)
            .env("LASHSIM_ICEORYX2_CONFIG", d)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (la, lb) = (tmp("strace-a.log"), tmp("strace-b.log"));
    let listen = format!("tcp/127.0.0.1:{p}");
    let ship = traced(
        &a,
        &la,
        &["launch", "--run", &run, "--nodes", "ship", "--listen", &listen, "--set", "solver.duration_s=10"],
    );
    let o = out.to_str().unwrap();
    let trailer = traced(
        &b,
        &lb,
        &[
            "launch",
            "--run",
            &run,
            "--nodes",
            "trailer,recorder",
            "--connect",
            &listen,
            "--set",
            "solver.duration_s=10",
            "--out",
            o,
        ],
    );
    let (ok_b, err_b) = finish(trailer, "B");
    let (ok_a, err_a) = finish(ship, "A");
    assert!(ok_a && ok_b, "A: {err_a}\nB: {err_b}");
    let mut inet = 0;
    for log in [&la, &lb] {
        let text = std::fs::read_to_string(log).unwrap();
        for line in text.lines().filter(|l| l.contains("sa_family=AF_INET")) {
            inet += 1;
            let loopback = line.contains("inet_addr(\"127.0.0.1\")") || line.contains("inet_pton(AF_INET6, \"::1\"");
            assert!(loopback, "{}: a socket address that is not the loopback interface's: {line}", log.display());
        }
        for line in text.lines().filter(|l| l.contains("sa_family=")) {
            let family_ok =
                ["AF_INET", "AF_UNIX", "AF_NETLINK"].iter().any(|f| line.contains(&format!("sa_family={f}")));
            assert!(family_ok, "{}: {line}", log.display());
        }
    }
    // The trace saw the link's own connection: it is not empty for want of tracing.
    assert!(inet > 0, "no AF_INET socket address in the traces");
}

/// A secret for linked runs in `dir`, made as a user would (`lashsim link-secret`).
fn secret(tag: &str) -> PathBuf {
    let f = tmp(&format!("secret-{tag}"));
    let _ = std::fs::remove_file(&f);
    let o = lashsim().arg("link-secret").arg(&f).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    f
}

/// Issue 31, N1 and N2 (reproducers R1 and `zenoh_attack.py`): a foreign zenoh peer connected
/// to both sides of an authenticated run, flooding and injecting ship motion, granting credit,
/// saying `done`, announcing fake importers and exporters, answering for the run's description
/// and putting forged live lashings (L1 at 9 990 kN), changes nothing: the recording is byte
/// for byte `simulate`'s, and `echo` in the ship's domain never prints the forged tension.
/// Twice: a peer without the secret (zenoh refuses it: it never has a peer), and one that has
/// the zenoh password but not the key of the message tags (it connects; every message of it is
/// dropped and counted).
#[test]
fn a_foreign_zenoh_peer_changes_nothing_in_an_authenticated_run() {
    let _bus = common::shared();
    let key = secret("attack");
    for (tag, knows_password) in [("stranger", false), ("password", true)] {
        let (a, b) = (domain(&format!("a7{tag}")), domain(&format!("b7{tag}")));
        let run = run_id(&format!("atk-{tag}"));
        let (linked, single) = (tmp(&format!("atk-{tag}.mcap")), tmp(&format!("atk-{tag}-single.mcap")));
        let (pa, pb) = (port(), port());
        let set = ["--set", "solver.duration_s=20", "--realtime", "4"];
        let k = key.to_str().unwrap();
        let ship = in_domain(&a)
            .args(["launch", "--run", &run, "--nodes", "ship", "--listen", &format!("tcp/127.0.0.1:{pa}")])
            .args(["--secret", k])
            .args(set)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let trailer = in_domain(&b)
            .args(["launch", "--run", &run, "--nodes", "trailer,recorder", "--connect", &format!("tcp/127.0.0.1:{pa}")])
            .args(["--listen", &format!("tcp/127.0.0.1:{pb}"), "--secret", k])
            .args(set)
            .arg("--out")
            .arg(&linked)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut attacker = Command::new(common::python());
        attacker.arg(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/python/zenoh_attacker.py")).args([
            run.as_str(),
            "6",
            &format!("tcp/127.0.0.1:{pa}"),
            &format!("tcp/127.0.0.1:{pb}"),
        ]);
        if knows_password {
            attacker.arg("--zenoh-password-of").arg(&key);
        }
        let attacker = attacker.stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        let echo =
            in_domain(&a).args(["echo", "--run", &run, "trailer/lashings", "-n", "150", "--wait", "20"]).output();
        let (ok_b, err_b) = finish(trailer, "B");
        let (ok_a, err_a) = finish(ship, "A");
        let atk = common::output_within_deadline("the attacker", attacker);
        let report = String::from_utf8_lossy(&atk.stdout).into_owned();
        assert!(atk.status.success(), "{report}{}", String::from_utf8_lossy(&atk.stderr));
        let report: serde_json::Value = serde_json::from_str(report.trim()).unwrap();
        println!("{tag}: {report}");
        assert!(ok_a && ok_b, "A: {err_a}\nB: {err_b}");
        let echo = echo.unwrap();
        let printed = String::from_utf8_lossy(&echo.stdout).into_owned();
        assert!(echo.status.success() && printed.lines().count() == 150, "{printed}");
        assert!(!printed.contains("9990000"), "echo printed the foreign tension: {printed}");
        let o = lashsim().args(["simulate", "--run", &run]).args(&set[..2]).arg("--out").arg(&single).output().unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let (pl, ps) = (payloads(&linked), payloads(&single));
        assert_eq!(pl.keys().collect::<Vec<_>>(), ps.keys().collect::<Vec<_>>());
        for (topic, msgs) in &pl {
            assert!(msgs == &ps[topic], "{tag}: {topic}: the attacked run's messages differ from simulate's");
        }
        assert_eq!(pl["ship/motion"].len(), 2001);
        let sent = &report["sent"];
        assert!(sent["flood"].as_u64().unwrap() > 1000 && sent["done"].as_u64().unwrap() > 100, "{report}");
        if knows_password {
            // It was in: it saw the genuine samples, forged from them, and all was dropped.
            assert_eq!(report["peers"], 2, "{report}");
            assert!(sent["inject"].as_u64().unwrap() > 100 && sent["live"].as_u64().unwrap() > 10, "{report}");
            assert!(
                err_b.contains("ship/motion: dropped") && err_b.contains("whose tag did not verify dropped"),
                "{err_b}"
            );
            assert!(err_a.contains("whose tag does not verify"), "{err_a}");
        } else {
            assert_eq!(report["peers"], 0, "zenoh let a peer without the secret in: {report}");
            assert_eq!(report["seen"]["ship/motion"], 0, "{report}");
        }
    }
}

/// Issue 31, N1: a link without a secret talks to the loopback interface only, and says so; a
/// secret must be its user's alone, a regular file, and long enough.
#[test]
fn a_link_without_a_secret_stays_on_loopback_and_a_secret_is_its_users_alone() {
    let _bus = common::shared();
    let a = domain("a8");
    let open = tmp("secret-open");
    std::fs::write(&open, "0123456789abcdef0123456789abcdef\n").unwrap();
    let short = tmp("secret-short");
    std::fs::write(&short, "hunter2\n").unwrap();
    let lan = tmp("zenoh-lan.json5");
    std::fs::write(
        &lan,
        r#"{ listen: { endpoints: ["tcp/10.1.2.3:7447"] }, scouting: { multicast: { enabled: false } } }"#,
    )
    .unwrap();
    let scouting = tmp("zenoh-scouting.json5");
    std::fs::write(&scouting, r#"{ listen: { endpoints: ["tcp/127.0.0.1:0"] } }"#).unwrap();
    {
        use std::os::unix::fs::PermissionsExt as _;
        std::fs::set_permissions(&open, std::fs::Permissions::from_mode(0o644)).unwrap();
        std::fs::set_permissions(&short, std::fs::Permissions::from_mode(0o600)).unwrap();
    }
    let (o, s, l, sc) =
        (open.to_str().unwrap(), short.to_str().unwrap(), lan.to_str().unwrap(), scouting.to_str().unwrap());
    let cases: [(&[&str], &str); 8] = [
        (
            &["--listen", "tcp/192.168.1.10:7447"],
            "--listen `tcp/192.168.1.10:7447`: a link without --secret talks to the loopback interface only",
        ),
        (&["--listen", "tcp/0.0.0.0:7447"], "--listen `tcp/0.0.0.0:7447`: a link without --secret"),
        (&["--connect", "tcp/10.0.0.1:7447"], "--connect `tcp/10.0.0.1:7447`: a link without --secret"),
        (&["--zenoh-config", l], "`tcp/10.1.2.3:7447` (from --zenoh-config"),
        (&["--zenoh-config", sc], "scouting/multicast/enabled is on (from --zenoh-config"),
        (
            &["--listen", "tcp/127.0.0.1:7447", "--secret", o],
            "its mode is 644, readable or writable by others: `chmod 600",
        ),
        (&["--listen", "tcp/127.0.0.1:7447", "--secret", s], "7 bytes: a secret is at least 32 bytes"),
        (&["--listen", "tcp/127.0.0.1:7447", "--secret", "/dev/zero"], "--secret /dev/zero: is not a regular file"),
    ];
    for (args, expect) in cases {
        for cmd in [&["launch", "--nodes", "ship"][..], &["link", "--here", "ship"][..]] {
            let o = in_domain(&a).args(cmd).args(["--run", &run_id("lo")]).args(args).output().unwrap();
            let err = String::from_utf8_lossy(&o.stderr);
            assert!(!o.status.success() && err.contains(expect), "{cmd:?} {args:?}: {err}");
            assert!(!err.contains("panicked"), "{err}");
        }
    }
    // A link on loopback without a secret runs, and says what it is.
    let p = port();
    let mut link = in_domain(&a)
        .args(["link", "--run", &run_id("lo"), "--listen", &format!("tcp/127.0.0.1:{p}")])
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = String::new();
    std::io::BufRead::read_line(&mut std::io::BufReader::new(link.stderr.take().unwrap()), &mut first).unwrap();
    let line = first;
    kill(link.id(), "-INT");
    let _ = common::output_within_deadline("the link", link);
    assert!(line.contains("unauthenticated (no --secret): loopback only"), "{line}");
}
