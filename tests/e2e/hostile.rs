//! lashsim tried as a careless or hostile user would (issue 13): nothing recorded is lost,
//! nothing foreign gets into a run, and no input crashes or hangs it. Every test here failed
//! on the code before issue 13 (the old behaviour is named in each).

use crate::common;

use crate::common::{
    Launch, kill, lashsim, none_left, output_within_deadline, pid_of, release, spawn_launch, wait_until_live,
    within_deadline,
};

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};

fn tmp(name: &str) -> PathBuf {
    common::tmp_in("hostile", name)
}

/// A path in the test's directory with no file at it (one left by an earlier run removed).
fn fresh(name: &str) -> PathBuf {
    let p = tmp(name);
    let _ = std::fs::remove_file(&p);
    p
}

fn run_id(tag: &str) -> String {
    format!("h{}-{tag}", std::process::id())
}

fn run(args: &[&str]) -> Output {
    common::run_within_deadline(lashsim().args(args))
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// Refused cleanly: exit status 1 (not 101, a panic; not a signal) with a one-line reason
/// that contains `want`.
fn refused(o: &Output, want: &str) {
    use std::os::unix::process::ExitStatusExt;
    let e = stderr(o);
    assert_eq!(o.status.signal(), None, "killed by a signal: {e}");
    assert_eq!(o.status.code(), Some(1), "exit status {:?}: {e}", o.status.code());
    assert!(!e.contains("panicked"), "{e}");
    assert!(e.contains(want), "`{want}` not in: {e}");
}

/// Wait until run `run` is running: live, with every reliable subscriber connected (the
/// trailer node and the recorder on `ship/motion`, the recorder on `trailer/supports`).
fn wait_until_connected(run: &str) {
    use iceoryx2::prelude::*;
    wait_until_live(run);
    let node = lashsim_bus::make_node::<ipc::Service>("hostile-watch").unwrap();
    // Opening, with a requirement of one subscriber, an existing service: never creating one.
    let ship = lashsim_bus::reliable::<ipc::Service, lashsim_messages::ShipMotionMsg>(&node, run, 1).unwrap();
    let supports = lashsim_bus::reliable::<ipc::Service, lashsim_messages::SupportsMsg>(&node, run, 1);
    within_deadline(format!("run {run}: its reliable subscribers never all connected"), || {
        let s = ship.dynamic_config().number_of_subscribers();
        let t = supports.as_ref().map_or(0, |x| x.dynamic_config().number_of_subscribers());
        s == 2 && t == 1
    });
}

fn wait_output(child: std::process::Child) -> Output {
    child.wait_with_output().unwrap()
}

// ---------------------------------------------------------------- data loss

/// D1: a launch refused because its run id is live used to truncate the live run's file to
/// 0 bytes (the writability probe ran before the liveness check), and the live run then ended
/// with a file that was not MCAP. Now the refused launch touches nothing, with or without
/// --overwrite, and the first file decodes completely with the third-party reader.
#[test]
fn a_refused_launch_leaves_the_live_runs_recording_whole() {
    let _bus = common::shared();
    let run = run_id("d1");
    let path = fresh("d1.mcap");
    let go = tmp("d1.release");
    // The first run held at step 600 of 1200 while the others try.
    let first = Launch::held(&run, "12", &path, 600, Some(&go), &[]);
    let before = std::fs::metadata(&path).unwrap().len();
    for extra in [&[][..], &["--overwrite"][..]] {
        let o = lashsim()
            .args(["launch", "--run", &run, "--set", "solver.duration_s=2", "--out"])
            .arg(&path)
            .args(extra)
            .output()
            .unwrap();
        refused(&o, "");
        let e = stderr(&o);
        assert!(e.contains("live") || e.contains("being written") || e.contains("exists; nothing was written"), "{e}");
        assert!(std::fs::metadata(&path).unwrap().len() >= before, "the live run's file shrank");
    }
    // Another run id, the same file: the file is locked by its writer.
    let o = lashsim()
        .args(["launch", "--run", &run_id("d1b"), "--set", "solver.duration_s=2", "--overwrite", "--out"])
        .arg(&path)
        .output()
        .unwrap();
    refused(&o, "is being written by another lashsim process");
    release(&go);
    let (status, e) = first.finish();
    assert!(status.success(), "{e}");
    let v = common::decode_topics_with_python(&path, &["trailer/lashings"]);
    assert_eq!(v["messages"][format!("lashsim/{run}/trailer/lashings")].as_array().unwrap().len(), 1201);
    assert_eq!(v["metadata"]["lashsim.summary"]["completed"], "true");
}

/// The rule: no command overwrites an existing recording unless given --overwrite, and none
/// writes its output over one of its inputs (D2: `replay X --resimulate --out X` used to
/// wipe X).
#[test]
fn no_command_overwrites_a_recording_or_its_own_input() {
    let _bus = common::shared();
    let path = fresh("keep.mcap");
    let o = run(&["simulate", "--duration", "1", "--out", path.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let original = std::fs::read(&path).unwrap();
    let p = path.to_str().unwrap();
    for args in
        [vec!["simulate", "--duration", "1", "--out", p], vec!["launch", "--set", "solver.duration_s=1", "--out", p]]
    {
        refused(&run(&args), "exists; nothing was written. Give --overwrite");
        assert_eq!(std::fs::read(&path).unwrap(), original, "{args:?} changed the file");
    }
    for args in
        [vec!["replay", p, "--resimulate", "--out", p], vec!["replay", p, "--resimulate", "--out", p, "--overwrite"]]
    {
        refused(&run(&args), "an input of this command");
        assert_eq!(std::fs::read(&path).unwrap(), original, "{args:?} changed its input");
    }
    // A scenario's own input (its motion CSV) is not an output either.
    let csv = tmp("motion.csv");
    let motion = "time_s,roll_deg\n0,0\n1,1\n2,0\n3,1\n4,0\n";
    std::fs::write(&csv, motion).unwrap();
    let set = format!("motion={{ csv = {{ file = \"{}\" }} }}", csv.display());
    let o = run(&["simulate", "--duration", "1", "--set", &set, "--out", csv.to_str().unwrap(), "--overwrite"]);
    refused(&o, "an input of this command");
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), motion);
    let o =
        run(&["launch", "--set", &set, "--set", "solver.duration_s=1", "--out", csv.to_str().unwrap(), "--overwrite"]);
    refused(&o, "an input of this command");
    assert_eq!(std::fs::read_to_string(&csv).unwrap(), motion);
    // With --overwrite the recording is replaced, and is whole.
    let o = run(&["simulate", "--duration", "2", "--out", p, "--overwrite"]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(std::fs::read(&path).unwrap().len() > original.len());
}

/// D3: two launches with one run id started together both used to fail with nothing
/// recorded. Exactly one records now, the other is refused without touching anything, and no
/// shared memory is left once both have ended: 20 rounds in a row (issue 31, N8: on a fresh
/// clone under load one of 3 rounds once left "shared memory of … is left").
#[test]
fn of_two_racing_launches_exactly_one_records() {
    let _bus = common::serial();
    for round in 0..20 {
        let run = run_id(&format!("race{round}"));
        let a = tmp(&format!("race{round}-a.mcap"));
        let b = tmp(&format!("race{round}-b.mcap"));
        let _ = std::fs::remove_file(&a);
        let _ = std::fs::remove_file(&b);
        // Both held at step 100 (the one that runs, that is), so that neither has ended before
        // the other has tried.
        let go = tmp(&format!("race{round}.release"));
        let _ = std::fs::remove_file(&go);
        let hold = ["--hold-at-step", "100", "--release-file", go.to_str().unwrap()];
        let ca = spawn_launch(&run, "1000", "3", &a, &hold);
        let cb = spawn_launch(&run, "1000", "3", &b, &hold);
        exactly_one_records(&run, [(&a, ca), (&b, cb)], &go, &format!("round {round}"));
    }
}

/// Of two launches of run `run` (3 s each, held at step 100 until `go` exists), recording to
/// the two files given: one is refused and exits, touching nothing; then the other is let go,
/// and records the whole run; and no shared memory of the run is left.
fn exactly_one_records(run: &str, launches: [(&Path, std::process::Child); 2], go: &Path, what: &str) {
    let [(a, ca), (b, cb)] = launches;
    within_deadline("one of the two launches is refused", || {
        pid_of(&format!("--out {}", a.display())).is_none() || pid_of(&format!("--out {}", b.display())).is_none()
    });
    release(go);
    let (oa, ob) = (output_within_deadline("launch a", ca), output_within_deadline("launch b", cb));
    let wins = [&oa, &ob].iter().filter(|o| o.status.success()).count();
    assert_eq!(wins, 1, "{what}: a: {} b: {}", stderr(&oa), stderr(&ob));
    let (winner, loser, loser_file) = if oa.status.success() { (a, &ob, b) } else { (b, &oa, a) };
    refused(loser, "is live");
    assert!(!loser_file.exists(), "the refused launch made {}", loser_file.display());
    assert_eq!(common::payloads(winner)["trailer/lashings"].len(), 301);
    assert!(no_shared_memory_of(run), "{what}: shared memory of {run} is left");
}

/// Whether no iceoryx2 service of `run` exists and no node is dead.
fn no_shared_memory_of(run: &str) -> bool {
    use iceoryx2::prelude::*;
    let mut left = Vec::new();
    let _ = ipc::Service::list(Config::global_config(), |s| {
        let n = s.static_details.name().to_string();
        if n.starts_with(&format!("lashsim/{run}/")) {
            left.push(n);
        }
        CallbackProgression::Continue
    });
    let mut dead = 0;
    let _ = Node::<ipc::Service>::list(Config::global_config(), |n| {
        if let NodeState::Dead(view) = n {
            dead += 1;
            use iceoryx2::node::NodeView as _;
            let name = view.details().as_ref().map(|d| d.name().to_string());
            eprintln!("dead node {name:?}, pid {:?}", view.id().pid::<ipc::Service>().map(|p| p.value()));
        }
        CallbackProgression::Continue
    });
    if !left.is_empty() || dead > 0 {
        eprintln!("left: {left:?}, dead nodes: {dead}");
    }
    left.is_empty() && dead == 0
}

/// C6 and C7: killing the launcher used to make the recorder panic on a broken pipe (losing
/// up to 500 steps and the summary) and, in half the tries, leave the trailer node running
/// for ever. Now every node stops with it (parent-death signal), and the recorder finishes
/// its file: the third-party reader decodes it whole, summary included.
#[test]
fn killing_the_launcher_leaves_no_node_and_a_finished_recording() {
    let _bus = common::shared();
    // Killed while held at a step (every node idle), and while running at full speed.
    for (round, sig, held) in [(0, "-KILL", true), (1, "-KILL", false), (2, "-TERM", true)] {
        let run = run_id(&format!("kill{round}"));
        let path = fresh(&format!("kill{round}.mcap"));
        // Mid-run: once step 400 is out.
        let l = if held {
            Launch::held(&run, "3000", &path, 400, None, &[])
        } else {
            let l = Launch::start(&run, "3000", &path, &[]);
            common::wait_for_step(&run, 400);
            l
        };
        kill(l.child.id(), sig);
        let (status, e) = l.finish();
        none_left(&format!("--run {run}"));
        let v = common::decode_topics_with_python(&path, &["trailer/lashings"]);
        let lashings = v["messages"][format!("lashsim/{run}/trailer/lashings")]
            .as_array()
            .unwrap_or_else(|| panic!("round {round}: no lashings in {}: {e}", path.display()))
            .len();
        assert!(lashings > 10, "round {round}: {lashings} lashing messages");
        assert_eq!(v["metadata"]["lashsim.summary"]["completed"], "false", "round {round}");
        if sig == "-TERM" {
            // SIGTERM used to end the launcher with status 143 and no word.
            assert!(e.contains("SIGTERM") && e.contains("interrupted"), "{e}");
            assert_eq!(status.code(), Some(1), "{e}");
        }
    }
}

/// A graceful stop (SIGINT to the launcher) used to leave a dead node's shared memory in
/// 10-25 % of stops: the trailer node's publishing thread was not joined.
#[test]
fn a_graceful_stop_leaves_no_dead_node() {
    let _bus = common::serial();
    lashsim_bus::clean_dead_nodes();
    for round in 0..6 {
        let run = run_id(&format!("int{round}"));
        let path = fresh(&format!("int{round}.mcap"));
        let l = Launch::start(&run, "3000", &path, &[]);
        // Stopped mid-flow, at a different step each round: what the trailer node's publishing
        // thread is doing then differs.
        common::wait_for_step(&run, 50 + 997 * round as u64);
        kill(l.child.id(), "-INT");
        let (_, e) = l.finish();
        assert!(e.contains("SIGINT"), "{e}");
        assert!(no_shared_memory_of(&run), "round {round}");
    }
}

// ---------------------------------------------------------------- integrity

/// S2 and S3: a process of the same user could pre-create a run's `ship/motion` service with
/// more publisher slots, and its bogus sample was integrated by the trailer node; or open a
/// reliable subscriber that never reads and stall the run for ever. Now a reliable service
/// that exists before the run makes launch refuse and name it, and once the run has made its
/// services no foreign publisher or subscriber is admitted. The run's recording is then
/// byte-identical to `simulate --out`'s: not one foreign sample reached the trailer.
#[test]
fn a_foreign_port_is_refused_before_and_after_launch_makes_the_service() {
    use iceoryx2::prelude::*;
    use lashsim_messages::ShipMotionMsg;
    let _bus = common::shared();
    let run = run_id("foreign");
    let path = fresh("foreign.mcap");
    let node = lashsim_bus::make_node::<ipc::Service>("foreign-test").unwrap();
    let name: ServiceName = format!("lashsim/{run}/ship/motion").as_str().try_into().unwrap();
    {
        // Before: a service with room for two publishers, and a publisher on it.
        let service = node
            .service_builder(&name)
            .publish_subscribe::<ShipMotionMsg>()
            .max_publishers(2)
            .max_subscribers(8)
            .create()
            .unwrap();
        let publisher = service.publisher_builder().create().unwrap();
        let o = run_cmd_launch(&run, &path, "2");
        refused(&o, &format!("service lashsim/{run}/ship/motion has a publisher"));
        assert!(!path.exists(), "the refused launch made a file");
        drop(publisher);
        // The service alone, with no port on it, held by another process's node.
        let o = run_cmd_launch(&run, &path, "2");
        refused(&o, &format!("service lashsim/{run}/ship/motion already exists"));
        assert!(!path.exists(), "the refused launch made a file");
    }
    // After: the run has made its services; a foreign publisher or subscriber is refused.
    let go = tmp("foreign.release");
    let held = Launch::held(&run, "6", &path, 300, Some(&go), &[]);
    wait_until_connected(&run);
    // Opened as compatibly as possible (a default open asks for more ports than it has).
    let service = lashsim_bus::reliable::<ipc::Service, ShipMotionMsg>(&node, &run, 1).unwrap();
    assert!(service.publisher_builder().create().is_err(), "a foreign publisher was admitted");
    assert!(service.subscriber_builder().create().is_err(), "a foreign reliable subscriber was admitted");
    let default_open = node.service_builder(&name).publish_subscribe::<ShipMotionMsg>().open();
    if let Ok(s) = &default_open {
        assert!(s.publisher_builder().create().is_err(), "a foreign publisher was admitted");
    }
    release(&go);
    let (status, e) = held.finish();
    assert!(status.success(), "{e}");
    // The same scenario in one process: the recording's payloads must be the same bytes.
    let reference = fresh("foreign-simulate.mcap");
    let s = lashsim().args(["simulate", "--duration", "6", "--out"]).arg(&reference).output().unwrap();
    assert!(s.status.success(), "{}", stderr(&s));
    let (got, want) = (common::payloads(&path), common::payloads(&reference));
    for topic in ["ship/motion", "trailer/lashings", "trailer/state"] {
        assert_eq!(got[topic].len(), 601, "{topic}");
        assert!(got[topic] == want[topic], "{topic}: the run's payloads differ from simulate's");
    }
}

fn run_cmd_launch(run: &str, out: &Path, duration: &str) -> Output {
    lashsim()
        .args(["launch", "--run", run, "--set", &format!("solver.duration_s={duration}"), "--out"])
        .arg(out)
        .output()
        .unwrap()
}

/// S3's other half: a subscriber that stops taking samples (here the run's own recorder,
/// stopped with SIGSTOP) used to stall the run silently for ever. Now the publisher names
/// the stalled service after its stall timeout (10 s; 0.5 s here, through the test knob
/// `LASHSIM_STALL_TIMEOUT_S` the nodes inherit) and the run stops.
#[test]
fn a_stalled_subscriber_is_named_and_the_run_stops() {
    let _bus = common::shared();
    let run = run_id("stall");
    let path = fresh("stall.mcap");
    let mut cmd = lashsim();
    cmd.env("LASHSIM_STALL_TIMEOUT_S", "0.5")
        .args(["launch", "--run", &run, "--set", "solver.duration_s=100000", "--out"])
        .arg(&path);
    let l = Launch::spawn(cmd);
    wait_until_connected(&run);
    let recorder = pid_of(&format!("lashsim-recorder --run {run}")).expect("the recorder");
    kill(recorder, "-STOP");
    // Named, by whichever looks first: its publisher, whose buffer to it is full, or the
    // launcher, which sees its process stopped (and lets it go on, to finish its file).
    let (status, e) = l.finish();
    assert!(!status.success());
    let by_publisher = e.contains("has taken nothing for 0.5 s") && e.contains(&format!("lashsim/{run}/"));
    let by_launcher = e.contains(&format!("the recorder node (pid {recorder}) has been stopped for 0.5 s"));
    assert!(by_publisher || by_launcher, "{e}");
    none_left(&format!("--run {run}"));
}

/// N11: a stopped producer was not named: with the ship-motion node stopped the trailer node
/// and the recorder waited for its next sample without a word (25 s, and then for ever). The
/// launcher now looks at its processes' states; one stopped for the stall timeout (0.5 s here,
/// 10 s by default) is named and the run stops, its recording finished with what it holds.
#[test]
fn a_stopped_producer_is_named_and_the_run_stops() {
    let _bus = common::shared();
    for (node, binary) in [("ship-motion", "lashsim-ship-motion"), ("trailer-dynamics", "lashsim-trailer-dynamics")] {
        let run = run_id(&format!("stopped-{node}"));
        let path = fresh(&format!("stopped-{node}.mcap"));
        let mut cmd = lashsim();
        cmd.env("LASHSIM_STALL_TIMEOUT_S", "0.5")
            .args(["launch", "--run", &run, "--set", "solver.duration_s=100000", "--out"])
            .arg(&path);
        let l = Launch::spawn(cmd);
        wait_until_connected(&run);
        // In the stream: the trailer has published step 2000 (so the recording holds steps).
        common::wait_for_step(&run, 2000);
        let pid = pid_of(&format!("{binary} --run {run}")).expect("the node");
        kill(pid, "-STOP");
        let (status, e) = l.finish();
        assert!(!status.success(), "{node}: {e}");
        let named = format!("the {node} node (pid {pid}) has been stopped for 0.5 s");
        assert!(e.contains(&named), "{node}: {e}");
        // The last line says why the run ended: the stopped node, not what followed from it.
        assert!(e.trim_end().lines().last().is_some_and(|l| l.contains(&named)), "{node}: {e}");
        none_left(&format!("--run {run}"));
        let s = common::summary(&path);
        assert_eq!(s["completed"], "false", "{node}");
        assert!(s["messages.trailer/lashings"].parse::<u64>().unwrap() > 0, "{node}");
    }
}

/// S1: a scenario or sweep name such as `../../..` used to write files outside the output
/// directory. Names that become file names are now letters, digits, '.', '-' and '_'.
#[test]
fn names_cannot_lead_out_of_the_output_directory() {
    for name in ["../../escape", "a/b", ".hidden", "x y", ""] {
        let o = run(&["simulate", "--duration", "1", "--set", &format!("name=\"{name}\"")]);
        refused(&o, "`name`");
    }
    let sweep = tmp("evil-sweep.toml");
    std::fs::write(&sweep, "name = \"../../evil\"\n[[axis]]\nfield = \"placement.x_over_l\"\nvalues = [0.5]\n")
        .unwrap();
    let out = tmp("evil-out");
    let o = run(&["sweep", sweep.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    refused(&o, "name");
    assert!(!out.exists());
}

/// S4: another Unix user could not use lashsim at all and got "InternalError" or
/// "InsufficientPermissions". Now the message says what was refused and why. (Needs root, to
/// run the command as `nobody`; said and skipped otherwise.)
#[test]
fn another_user_is_told_why_the_bus_refuses_them() {
    #[allow(unsafe_code)]
    // SAFETY: getuid takes nothing and cannot fail.
    if unsafe { libc::getuid() } != 0 {
        eprintln!("skipped: needs root to run lashsim as another user");
        return;
    }
    let _bus = common::shared();
    // Root's bus exists (this machine's tests have used it); make sure of it.
    let _n = lashsim_bus::make_node::<iceoryx2::prelude::ipc::Service>("s4-owner").unwrap();
    let dir = tmp("s4");
    std::fs::create_dir_all(&dir).unwrap();
    Command::new("chmod").arg("777").arg(&dir).status().unwrap();
    let mut p = dir.clone();
    while let Some(parent) = p.parent() {
        Command::new("chmod").arg("o+x").arg(parent).status().unwrap();
        p = parent.to_path_buf();
    }
    let o = Command::new("setpriv")
        .args(["--reuid=65534", "--regid=65534", "--clear-groups", env!("CARGO_BIN_EXE_lashsim")])
        .args(["launch", "--run", &run_id("s4"), "--set", "solver.duration_s=1", "--out"])
        .arg(dir.join("s4.mcap"))
        .current_dir(&dir)
        .output()
        .unwrap();
    refused(&o, "permission denied");
    let e = stderr(&o);
    assert!(e.contains("another") && e.contains("Unix user"), "{e}");
    for internal in ["InternalError", "InsufficientPermissions"] {
        assert!(!e.contains(internal), "{e}");
    }
}

// ---------------------------------------------------------------- panics and hangs

/// Each used to panic (exit 101) or abort; each is now a one-line refusal naming the flag.
#[test]
fn absurd_flags_are_refused_not_panicked_on() {
    let _bus = common::shared();
    let rec = tmp("flags.mcap");
    if !rec.exists() {
        assert!(run(&["simulate", "--duration", "1", "--out", rec.to_str().unwrap()]).status.success());
    }
    let r = rec.to_str().unwrap();
    for (args, want) in [
        (vec!["replay", r, "--speed", "1e-300"], "--speed"),
        (vec!["replay", r, "--speed", "inf"], "--speed"),
        (vec!["replay", r, "--run", "a b"], "run id"),
        (vec!["launch", "--realtime", "1e-300", "--set", "solver.duration_s=1"], "--realtime"),
        (vec!["launch", "--realtime", "1e300", "--set", "solver.duration_s=1"], "--realtime"),
        (vec!["echo", "ship/motion", "--wait", "1e300"], "--wait"),
        (vec!["echo", "ship/motion", "--wait", "inf"], "--wait"),
        (vec!["monitor", "--wait", "1e300"], "--wait"),
        (vec!["monitor", "--wait", "nan"], "--wait"),
        (vec!["simulate", "--duration", "nan"], "--duration"),
    ] {
        let o = run(&args);
        refused(&o, want);
        assert!(!stderr(&o).contains("--set"), "{args:?}: {}", stderr(&o));
    }
}

/// The tests' own knobs are checked like any flag: a hold the run never reaches (which would
/// also leave a `--realtime` run unpaced), a release file in no directory, a hold where the
/// ship node runs elsewhere; and a bad `LASHSIM_STALL_TIMEOUT_S` is named when the nodes start,
/// not at the first stall.
#[test]
fn the_test_knobs_are_checked_like_any_flag() {
    let _bus = common::shared();
    let out = fresh("knobs.mcap");
    let o = out.to_str().unwrap();
    for (args, want) in [
        (
            vec!["launch", "--hold-at-step", "1000", "--set", "solver.duration_s=1", "--out", o],
            "--hold-at-step 1000 is past the run's last step, 100",
        ),
        (
            vec![
                "launch",
                "--hold-at-step",
                "10",
                "--release-file",
                "/nonexistent/dir/go",
                "--set",
                "solver.duration_s=1",
                "--overwrite",
                "--out",
                o,
            ],
            "--release-file /nonexistent/dir/go: its directory does not exist",
        ),
        (
            vec![
                "launch",
                "--nodes",
                "trailer,recorder",
                "--connect",
                "tcp/127.0.0.1:9",
                "--hold-at-step",
                "10",
                "--out",
                o,
            ],
            "--hold-at-step holds the ship-motion node",
        ),
    ] {
        refused(&run(&args), want);
    }
    let o = common::run_within_deadline(
        lashsim()
            .env("LASHSIM_STALL_TIMEOUT_S", "abc")
            .args(["launch", "--run", &run_id("knob"), "--set", "solver.duration_s=1", "--overwrite", "--out"])
            .arg(&out),
    );
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("LASHSIM_STALL_TIMEOUT_S=\"abc\" is not a number of seconds"), "{}", stderr(&o));
}

/// A sweep range step of 1e-300 used to die of "capacity overflow", a huge product of axes
/// of an allocation failure, and `--workers 100000` spawned threads without limit. The case
/// count and the workers are bounded, and said so.
#[test]
fn sweeps_are_bounded_before_anything_runs() {
    let f = tmp("huge.toml");
    std::fs::write(&f, "[[axis]]\nfield = \"placement.x_over_l\"\nrange = { from = 0.1, to = 0.9, step = 1e-300 }\n")
        .unwrap();
    refused(&run(&["sweep", f.to_str().unwrap(), "--out", tmp("huge-out").to_str().unwrap()]), "at most 100000 cases");
    let mut text = String::new();
    for field in ["placement.x_over_l", "ship.speed_kn", "ship.gm_m", "placement.yaw_deg"] {
        text += &format!("[[axis]]\nfield = \"{field}\"\nrange = {{ from = 0.0, to = 0.99, step = 0.01 }}\n");
    }
    let g = tmp("product.toml");
    std::fs::write(&g, text).unwrap();
    refused(&run(&["sweep", g.to_str().unwrap(), "--out", tmp("product-out").to_str().unwrap()]), "more than 100000");
    let ok = tmp("one.toml");
    std::fs::write(&ok, "[[axis]]\nfield = \"placement.x_over_l\"\nvalues = [0.5]\n").unwrap();
    let out = tmp("workers-out");
    refused(&run(&["sweep", ok.to_str().unwrap(), "--workers", "100000", "--out", out.to_str().unwrap()]), "--workers");
    assert!(!out.exists(), "the refused sweep made its directory");
}

/// C5: `export` and `plot` died of SIGBUS when the file they had mapped was truncated under
/// them (6 crashes in 10 tries). A recording is now read, not mapped: a file that changes
/// gives an error or warnings, never a signal.
#[test]
fn a_recording_rewritten_while_it_is_read_gives_no_signal() {
    use std::os::unix::process::ExitStatusExt;
    let _bus = common::shared();
    let path = tmp("rewritten.mcap");
    let p = path.to_str().unwrap();
    assert!(run(&["simulate", "--duration", "30", "--out", p, "--overwrite"]).status.success());
    let whole = std::fs::metadata(&path).unwrap().len();
    for round in 0..8u64 {
        let mut writer = lashsim()
            .args(["simulate", "--duration", "30", "--out", p, "--overwrite"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        // Read once the writer has truncated the file and rewritten round/8 of it (or has
        // finished, on a host fast enough to outrun the look): each round reads at another
        // point of the rewrite, chosen by the file's own size, not by a sleep.
        let len = || std::fs::metadata(&path).map_or(0, |m| m.len());
        let done = |w: &mut std::process::Child| w.try_wait().unwrap().is_some();
        while len() >= whole && !done(&mut writer) {}
        while len() < whole * round / 8 && !done(&mut writer) {}
        let cmd = if round % 2 == 0 { "export" } else { "info" };
        let o = if cmd == "export" {
            run(&["export", p, "--csv", tmp(&format!("rw-csv{round}")).to_str().unwrap()])
        } else {
            run(&["info", p])
        };
        assert_eq!(o.status.signal(), None, "round {round}: {cmd} died of a signal: {}", stderr(&o));
        assert!(!stderr(&o).contains("panicked"), "{}", stderr(&o));
        let _ = wait_output(writer);
    }
}

/// Every subcommand with its stdout closed (a pipe whose reader has gone, as with `| head`)
/// and again with stdout on /dev/full: `scenario | head`, `export | head` and `plot | head`
/// panicked with exit 101, and `> /dev/full` gave a backtrace. None panics now; a closed pipe
/// exits quietly, a full device says so in one line.
#[test]
fn no_command_panics_on_a_closed_or_full_stdout() {
    use std::os::unix::process::ExitStatusExt;
    let _bus = common::shared();
    let rec = tmp("pipes.mcap");
    let r = rec.to_str().unwrap().to_string();
    assert!(run(&["simulate", "--duration", "2", "--out", &r, "--overwrite"]).status.success());
    let sweep = tmp("pipes-sweep.toml");
    std::fs::write(&sweep, "name = \"pipes\"\n[[axis]]\nfield = \"placement.x_over_l\"\nvalues = [0.5]\n").unwrap();
    let csv_dir = tmp("pipes-csv");
    let plot_dir = tmp("pipes-plot");
    let sweep_dir = tmp("pipes-sweep");
    let scratch = tmp("pipes-cwd");
    std::fs::create_dir_all(&scratch).unwrap();
    let commands: Vec<Vec<String>> = vec![
        vec!["scenario".into()],
        vec!["simulate".into(), "--duration".into(), "1".into()],
        vec!["csm".into()],
        vec!["csm".into(), "--json".into()],
        vec!["csm".into(), "--tables".into(), "printed".into()],
        vec!["csm".into(), "--print-tables".into()],
        vec!["motion".into(), "--csv".into(), "-".into(), "--duration".into(), "2".into()],
        vec!["info".into(), r.clone()],
        vec!["info".into(), r.clone(), "--scenario".into()],
        vec!["export".into(), r.clone(), "--csv".into(), csv_dir.display().to_string()],
        vec!["plot".into(), r.clone(), "--out".into(), plot_dir.display().to_string()],
        vec!["sweep".into(), sweep.display().to_string(), "--out".into(), sweep_dir.display().to_string()],
        vec![
            "launch".into(),
            "--set".into(),
            "solver.duration_s=1".into(),
            "--out".into(),
            tmp("pipes-l.mcap").display().to_string(),
            "--overwrite".into(),
        ],
        vec!["--help".into()],
        vec!["replay".into(), r.clone(), "--max-speed".into(), "--run".into(), run_id("pipes-replay")],
        vec!["echo".into(), "ship/motion".into(), "--wait".into(), "0".into()],
        vec!["monitor".into(), "--wait".into(), "0".into()],
        vec!["list".into(), "--rate-window".into(), "0".into()],
        vec!["list".into(), "--json".into(), "--rate-window".into(), "0".into()],
        vec!["help".into(), "launch".into()],
    ];
    for c in &commands {
        for mode in ["closed", "full"] {
            let stdout = match mode {
                "full" => Stdio::from(std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap()),
                _ => Stdio::piped(),
            };
            // In a scratch directory, so that nothing a command writes lands in the checkout
            // (`motion --csv -` once wrote a file named `-` there, which was committed).
            let mut child =
                lashsim().args(c).current_dir(&scratch).stdout(stdout).stderr(Stdio::piped()).spawn().unwrap();
            // The reader of the pipe goes away before the command writes anything.
            drop(child.stdout.take());
            let o = child.wait_with_output().unwrap();
            let e = stderr(&o);
            assert_eq!(o.status.signal(), None, "{c:?} [{mode}]: killed by a signal: {e}");
            assert_ne!(o.status.code(), Some(101), "{c:?} [{mode}] panicked: {e}");
            assert!(!e.contains("panicked"), "{c:?} [{mode}]: {e}");
            let no_run = (c[0] == "echo" || c[0] == "monitor") && e.contains("no live run");
            if no_run {
                assert_eq!(o.status.code(), Some(1), "{c:?} [{mode}]: {e}");
            } else if mode == "closed" {
                assert_eq!(o.status.code(), Some(0), "{c:?} [closed]: {e}");
            } else if c[0] == "--help" || c[0] == "help" {
                // Issue 31 (N19): help on a full device used to exit 0 having printed nothing.
                assert_eq!(o.status.code(), Some(1), "{c:?} [full]: {e}");
                assert!(e.contains("No space left on device"), "{c:?} [full]: {e}");
            } else if o.status.code() != Some(0) {
                assert!(e.contains("No space left on device"), "{c:?} [full]: {e}");
                assert_eq!(e.lines().filter(|l| l.starts_with("error")).count(), 1, "{c:?} [full]: {e}");
            }
        }
        // And with stderr a pipe whose reader has gone (a launcher killed under its nodes: its
        // link panicked on its next line, issue 31, N12): whatever the command says there is
        // lost, but it must not panic.
        let mut child =
            lashsim().args(c).current_dir(&scratch).stdout(Stdio::null()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stderr.take());
        let o = child.wait_with_output().unwrap();
        assert_eq!(o.status.signal(), None, "{c:?} [stderr closed]: killed by a signal");
        assert_ne!(o.status.code(), Some(101), "{c:?} [stderr closed]: panicked");
    }
}

/// The live views on a closed or full stdout, while a run is live: `echo` and `monitor`
/// write all the time, and end quietly (a closed pipe) or with one line (a full device).
#[test]
fn live_views_end_quietly_on_a_closed_or_full_stdout() {
    use std::os::unix::process::ExitStatusExt;
    let _bus = common::shared();
    let run = run_id("pipes-live");
    let path = fresh("pipes-live.mcap");
    let launch = spawn_launch(&run, "2", "30", &path, &[]);
    wait_until_connected(&run);
    for args in [
        vec!["echo", "trailer/lashings", "--run", &run, "-n", "500"],
        vec!["monitor", "--run", &run, "--duration", "2"],
    ] {
        for mode in ["closed", "full"] {
            let stdout = match mode {
                "full" => Stdio::from(std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap()),
                _ => Stdio::piped(),
            };
            let mut child = lashsim().args(&args).stdout(stdout).stderr(Stdio::piped()).spawn().unwrap();
            drop(child.stdout.take());
            let o = child.wait_with_output().unwrap();
            let e = stderr(&o);
            assert_eq!(o.status.signal(), None, "{args:?} [{mode}]: {e}");
            assert!(!e.contains("panicked"), "{args:?} [{mode}]: {e}");
            match mode {
                "closed" => assert_eq!(o.status.code(), Some(0), "{args:?} [closed]: {e}"),
                _ => {
                    assert!(o.status.code() == Some(1) && e.contains("No space left on device"), "{args:?} [full]: {e}")
                }
            }
        }
    }
    kill(launch.id(), "-INT");
    let _ = wait_output(launch);
}

/// C8: `plot` looped for ever inside plotters on inf, NaN or values near f64::MAX, which a
/// motion CSV with a 1e307 rad spike once made lashsim record itself (such a CSV is refused
/// now: issue 31, N20). A recording altered to hold them (a roll of 1e307 rad, an infinite
/// and a NaN tension) is drawn: such values are left out with a warning, the axes bounded.
#[test]
fn plot_finishes_on_a_recording_with_absurd_values() {
    use lashsim_messages::Message as _;
    let _bus = common::shared();
    let plain = fresh("spike-src.mcap");
    assert!(run(&["simulate", "--duration", "3", "--out", plain.to_str().unwrap()]).status.success());
    let rec = fresh("spike.mcap");
    common::altered_recording(&plain, &rec, |m| {
        if m.channel.topic.ends_with("/ship/motion") && m.sequence == 150 {
            let mut s = lashsim_messages::ShipMotionMsg::read_cdr(&m.data).unwrap();
            s.disp[3] = 1e307;
            m.data = s.to_cdr().into();
        }
        if m.channel.topic.ends_with("/trailer/lashings") && (m.sequence == 100 || m.sequence == 200) {
            let mut l = lashsim_messages::LashingsMsg::read_cdr(&m.data).unwrap();
            l.lashings[0].tension = if m.sequence == 100 { f64::INFINITY } else { f64::NAN };
            m.data = l.to_cdr().into();
        }
        false
    });
    let out = tmp("spike-plots");
    let child = lashsim()
        .args(["plot", rec.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let o = output_within_deadline("plot of a 1e307 spike", child);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("were left out"), "{}", stderr(&o));
    assert!(out.join("ship-motion.png").exists());
}

/// C9: `replay` ignored SIGINT while it slept through a long recorded gap (over 30 s at
/// `--speed 0.0001`). It now stops at once: here the gap is 1000 s (`--speed 0.00001`), far
/// past the tests' deadline, so a replay that slept through it would fail the test. (How
/// soon it stops is a figure, not a test's business.)
#[test]
fn replay_stops_at_once_on_sigint_during_a_long_gap() {
    let _bus = common::shared();
    let rec = tmp("gap.mcap");
    if !rec.exists() {
        assert!(run(&["simulate", "--duration", "1", "--out", rec.to_str().unwrap()]).status.success());
    }
    let run = run_id("gap");
    let child = lashsim()
        .args(["replay", rec.to_str().unwrap(), "--speed", "0.00001", "--run", &run])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The replay publishes (its first sample goes at once, the next 1000 s later): it is in
    // the gap, with its stop handler installed.
    wait_until_live(&run);
    kill(child.id(), "-INT");
    let o = output_within_deadline("replay interrupted in a 1000 s gap", child);
    assert!(stderr(&o).contains("interrupted"), "{}", stderr(&o));
}

/// C10: values accepted but meaning effectively infinite work (a wave period of 1e-300, a
/// speed of 1e300, 10⁹ substeps) computed for ever with no output. Each physical field has a
/// range a real ship and trailer can have; each is refused at once, naming the field.
#[test]
fn absurd_scenario_values_are_refused_at_once_with_their_field() {
    for (set, field) in [
        ("motion.regular-wave.period_s=1e-6", "motion.regular-wave.period_s"),
        ("motion.regular-wave.period_s=1e-300", "motion.regular-wave.period_s"),
        ("ship.motions.roll.period_s=1e-300", "ship.motions.roll.period_s"),
        (
            "motion={ irregular-sea = { spectrum = \"jonswap\", hs_m = 3.0, tp_s = 1e-6, heading_deg = 90.0 } }",
            "motion.irregular-sea.tp_s",
        ),
        ("ship.speed_kn=1e300", "ship.speed_kn"),
        ("motion.regular-wave.speed_kn=1e300", "motion.regular-wave.speed_kn"),
        ("solver.substeps=1000000000", "solver.substeps"),
        ("solver.duration_s=1e12", "solver.duration_s"),
        ("trailer.spine.axial_stiffness_mn=1e300", "trailer.spine.axial_stiffness_mn"),
        ("ship.gm_m=-1e300", "ship.gm_m"),
        ("lashings[0].deck_point_m=[1.5, 1.5, 5.0]", "lashings[0].deck_point_m[2]"),
        ("lashings[0].deck_point_m=[1000.0, 1.5, 0.0]", "lashings[0].deck_point_m"),
    ] {
        // (`--duration` would override the duration under test.) Refused, naming the field,
        // is the proof that nothing was computed: a run of 1e12 s would not end in the deadline.
        let duration = if set.starts_with("solver.duration_s") { "1e12" } else { "1" };
        let o = run(&["simulate", "--set", set, "--duration", duration]);
        refused(&o, &format!("`{field}`"));
        let e = stderr(&o);
        // No 150-300-digit numbers: shortest or scientific formatting.
        assert!(!e.chars().collect::<Vec<_>>().windows(20).any(|w| w.iter().all(char::is_ascii_digit)), "{e}");
        assert!(!e.contains("18446744073709551615"), "{e}");
        assert!(!e.contains("friction") || set.contains("friction"), "{set}: {e}");
    }
}

/// C11: `echo` and `monitor --run ID` waited for ever for a run that does not exist,
/// ignoring `--wait`.
#[test]
fn echo_and_monitor_give_up_on_a_run_that_does_not_exist() {
    for args in [
        vec!["echo", "ship/motion", "--run", "nosuchrun", "--wait", "1"],
        vec!["monitor", "--run", "nosuchrun", "--wait", "1"],
    ] {
        let o = run(&args);
        refused(&o, "no run `nosuchrun` is live");
    }
    // A run id something publishes under is found, even when it publishes only some topics
    // (a replay of the lashings alone has no ship-motion publisher).
    let _bus = common::shared();
    let rec = fresh("some-topics.mcap");
    assert!(run(&["simulate", "--duration", "20", "--out", rec.to_str().unwrap()]).status.success());
    let id = run_id("some-topics");
    let mut replay = lashsim()
        .args(["replay", rec.to_str().unwrap(), "--topics", "trailer/lashings", "--loop", "--run", &id])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let o = run(&["echo", "trailer/lashings", "--run", &id, "-n", "3", "--wait", "10"]);
    kill(replay.id(), "-INT");
    let _ = replay.wait();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(String::from_utf8_lossy(&o.stdout).lines().count(), 3);
}

// ---------------------------------------------------------------- messages

/// A full disk: `simulate` reported ENOSPC without naming the file, and under `launch` the
/// recorder said only "the recorder thread already stopped" while launch blamed another node.
/// Both now name the file, the cause and (under launch) the recorder.
#[test]
fn a_full_disk_is_named_with_its_file_and_node() {
    let _bus = common::shared();
    let o = run(&["simulate", "--duration", "30", "--out", "/dev/full"]);
    refused(&o, "/dev/full");
    assert!(stderr(&o).contains("No space left on device"), "{}", stderr(&o));
    let o = run(&["launch", "--run", &run_id("full"), "--set", "solver.duration_s=30", "--out", "/dev/full"]);
    refused(&o, "the recorder node failed");
    let e = stderr(&o);
    assert!(e.contains("/dev/full") && e.contains("No space left on device"), "{e}");
    assert!(!e.contains("already stopped"), "{e}");
    // A disk that fills mid-run: a 3 MB tmpfs (root may mount one; said and skipped if not).
    let small = tmp("small-disk");
    std::fs::create_dir_all(&small).unwrap();
    let mounted = Command::new("mount").args(["-t", "tmpfs", "-o", "size=3m", "tmpfs"]).arg(&small).status();
    if !mounted.is_ok_and(|s| s.success()) {
        eprintln!("skipped the mid-run part: cannot mount a tmpfs here");
        return;
    }
    let file = small.join("full.mcap");
    let o = lashsim()
        .args(["launch", "--run", &run_id("fullmid"), "--set", "solver.duration_s=300", "--out"])
        .arg(&file)
        .output()
        .unwrap();
    let e = stderr(&o);
    let last = e.lines().last().unwrap_or_default().to_string();
    let partial = common::payloads(&file);
    let _ = Command::new("umount").arg(&small).status();
    assert!(!o.status.success(), "{e}");
    assert!(last.contains("the recorder node failed"), "{last}");
    assert!(last.contains(&file.display().to_string()) && last.contains("No space left on device"), "{last}");
    assert!(last.contains("readable up to its last complete chunk"), "{last}");
    assert!(partial["trailer/lashings"].len() >= 500, "{} steps readable", partial["trailer/lashings"].len());
}

/// `--set` type errors did not name the field; `csm` named internal `cargo.*` fields for a
/// scenario's `csm.*` ones.
#[test]
fn refusals_name_the_field_the_user_wrote() {
    refused(&run(&["simulate", "--set", "ship.gm_m=abc"]), "`ship.gm_m`: --set ship.gm_m=abc");
    refused(&run(&["simulate", "--set", "solver.substeps=1.5"]), "`solver.substeps`");
    let o = run(&["simulate", "--set", "csm.friction_coefficient=7.0"]);
    refused(&o, "`csm.friction_coefficient`");
    assert!(!stderr(&o).contains("cargo."), "{}", stderr(&o));
}

/// The motion CSV and RAO readers: an unknown column `surgeon` was told to write
/// `surgeon_m_m`; a heading of −0.0 was a heading of its own beside 0.0; a file-wide error
/// showed line 0.
#[test]
fn the_motion_readers_say_sensible_things() {
    let csv = tmp("surgeon.csv");
    std::fs::write(&csv, "time_s,surgeon_m\n0,0\n1,0\n").unwrap();
    let set = format!("motion={{ csv = {{ file = \"{}\" }} }}", csv.display());
    let o = run(&["simulate", "--duration", "1", "--set", &set]);
    refused(&o, "column `surgeon_m` is not time_s or one of");
    assert!(!stderr(&o).contains("surgeon_m_m"), "{}", stderr(&o));

    let mut rao = String::new();
    for per in [5.0, 10.0, 20.0] {
        for beta in ["-0.0", "90.0", "180.0", "270.0"] {
            for mode in 1..=6 {
                rao += &format!("{per} {beta} {mode} 0.5 0.0 0.5 0.0\n");
            }
        }
    }
    let table = lashsim_seakeeping::RaoTable::parse(&rao, "neg.4", 1.0).expect("−0.0 is 0.0");
    assert_eq!(table.headings, vec![0.0, 90.0, 180.0, 270.0]);
    assert!(table.headings[0].is_sign_positive());
    let e = lashsim_seakeeping::RaoTable::parse("# nothing\n", "empty.4", 1.0).unwrap_err().to_string();
    assert!(!e.contains(":0:"), "{e}");
    assert!(e.starts_with("empty.4: "), "{e}");
}

/// A directory or a FIFO given as a recording said "No such device".
#[test]
fn a_directory_or_fifo_is_not_a_recording() {
    let dir = tmp("a-dir.mcap");
    std::fs::create_dir_all(&dir).unwrap();
    refused(&run(&["info", dir.to_str().unwrap()]), "is a directory, not a recording");
    let fifo = fresh("a-fifo.mcap");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    refused(&run(&["info", fifo.to_str().unwrap()]), "is not a regular file");
}

/// Messages on a channel that is not lashsim's were dropped by `export` without a word.
#[test]
fn export_warns_of_channels_it_does_not_know() {
    let path = tmp("foreign-channel.mcap");
    {
        let f = std::io::BufWriter::new(std::fs::File::create(&path).unwrap());
        let mut w = mcap::Writer::new(f).unwrap();
        let ch = w.add_channel(0, "someone/else", "json", &Default::default()).unwrap();
        for k in 0..3u64 {
            w.write_to_known_channel(
                &mcap::records::MessageHeader { channel_id: ch, sequence: k as u32, log_time: k, publish_time: k },
                b"{}",
            )
            .unwrap();
        }
        w.finish().unwrap();
    }
    let o = run(&["export", path.to_str().unwrap(), "--csv", tmp("foreign-csv").to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert!(stderr(&o).contains("3 message(s) on channel `someone/else`"), "{}", stderr(&o));
}

/// `launch` sometimes dropped a node's last log line: its reader tasks were not awaited. A
/// node that fails at run time (here the trailer, driven by a motion with a 1.5 rad roll
/// spike one sample long, which makes it run away) now always has its error line in launch's
/// output.
#[test]
fn launch_keeps_a_failing_nodes_last_line() {
    let _bus = common::shared();
    let csv = tmp("spike-launch.csv");
    let mut text = String::from("time_s,roll_rad\n");
    for k in 0..=300 {
        let v = if k == 150 { 1.5 } else { 0.0 };
        text += &format!("{},{v:e}\n", k as f64 * 0.01);
    }
    std::fs::write(&csv, text).unwrap();
    let set = format!("motion={{ csv = {{ file = \"{}\" }} }}", csv.display());
    for round in 0..4 {
        let path = fresh(&format!("lastline{round}.mcap"));
        let o = lashsim()
            .args(["launch", "--run", &run_id(&format!("last{round}")), "--set", "solver.duration_s=3", "--set", &set])
            .arg("--out")
            .arg(&path)
            .output()
            .unwrap();
        let e = stderr(&o);
        assert!(!o.status.success(), "{e}");
        assert!(e.contains("[trailer-dynamics] trailer-dynamics: error:"), "round {round}: {e}");
    }
}

/// Issue 31, N3 (reproducer R2): a same-user process that pre-creates a run's live copies,
/// description or scenario used to be joined: `echo` printed its 9 990 kN tension and its
/// lashings EVIL0-7. Now every service of a run is its own:
/// - one that exists before the launch (any of them: reliable, live, latched, the paced
///   ship's event) is refused, named, and nothing is recorded;
/// - a monitor opens only a run's own services (its nonce, one publisher) of a run whose lock is
///   held: with none held, the foreign live copy is refused and none of its values printed;
/// - while the run is live a foreign publisher on its live copy is refused (the run holds the
///   one it admits), and one that opens the services without the run's nonce cannot.
#[test]
fn a_run_and_its_monitors_refuse_services_the_run_did_not_make() {
    use iceoryx2::prelude::*;
    use lashsim_messages::{LashingsMsg, Message as _, RunDescriptionMsg};
    let _bus = common::shared();
    let node = lashsim_bus::make_node::<ipc::Service>("foreign-precreate").unwrap();
    let forged = || {
        let mut m = LashingsMsg::read_cdr(&common::payloads(&reference())["trailer/lashings"][5]).unwrap();
        m.lashings[0].tension = 9.99e6;
        m
    };
    for topic in ["live/trailer/lashings", "live/ship/motion", "run/description", "run/scenario", "ship/motion/sent"] {
        let run = run_id(&format!("pre-{}", topic.replace('/', "-")));
        let name: ServiceName = format!("lashsim/{run}/{topic}").as_str().try_into().unwrap();
        let path = fresh(&format!("pre-{}.mcap", topic.replace('/', "-")));
        // Made as the reproducer does: room for four publishers, one of them its own.
        let (_keep, _event): (Option<Box<dyn std::any::Any>>, _) = match topic {
            "live/trailer/lashings" => {
                let s =
                    node.service_builder(&name).publish_subscribe::<LashingsMsg>().max_publishers(4).create().unwrap();
                let p = s.publisher_builder().create().unwrap();
                p.send_copy(forged()).unwrap();
                (Some(Box::new((s, p))), None)
            }
            "run/description" => {
                let s = node.service_builder(&name).publish_subscribe::<RunDescriptionMsg>().max_publishers(4).create();
                (Some(Box::new(s.unwrap())), None)
            }
            "ship/motion/sent" => (None, Some(node.service_builder(&name).event().create().unwrap())),
            "run/scenario" => {
                let s = node.service_builder(&name).publish_subscribe::<[u8]>().max_publishers(4).create();
                (Some(Box::new(s.unwrap())), None)
            }
            _ => {
                let s = node
                    .service_builder(&name)
                    .publish_subscribe::<lashsim_messages::ShipMotionMsg>()
                    .enable_safe_overflow(true)
                    .subscriber_max_buffer_size(16)
                    .history_size(1)
                    .max_publishers(1)
                    .max_subscribers(32)
                    .create();
                (Some(Box::new(s.unwrap())), None)
            }
        };
        let o = run_cmd_launch(&run, &path, "2");
        refused(
            &o,
            &format!("service lashsim/{run}/{topic} already exists, made or held by a process this run did not start"),
        );
        assert!(!path.exists(), "{topic}: the refused launch made a file");
        if topic == "live/trailer/lashings" {
            // No run of this id holds its lock: the monitor does not take the foreign copy.
            let e =
                lashsim().args(["echo", "--run", &run, "trailer/lashings", "-n", "1", "--wait", "1"]).output().unwrap();
            let out = String::from_utf8_lossy(&e.stdout);
            assert!(!e.status.success() && !out.contains("9990000"), "echo printed the foreign copy: {out}");
            assert!(stderr(&e).contains(&format!("no run `{run}` is live")), "{}", stderr(&e));
        }
    }
    // While a run is live: its live copy admits no foreign publisher, and a process that does
    // not require the run's nonce opens nothing it could write to.
    let run = run_id("pre-during");
    let path = fresh("pre-during.mcap");
    let go = tmp("pre-during.release");
    // Paced once released, so that the run is still live when the monitor looks.
    let held = Launch::held(&run, "6", &path, 300, Some(&go), &["--realtime", "1"]);
    let live: ServiceName = format!("lashsim/{run}/live/trailer/lashings").as_str().try_into().unwrap();
    let opened = node
        .service_builder(&live)
        .publish_subscribe::<LashingsMsg>()
        .enable_safe_overflow(true)
        .subscriber_max_buffer_size(16)
        .history_size(1)
        .max_publishers(1)
        .max_subscribers(1)
        .open()
        .unwrap();
    assert!(opened.publisher_builder().create().is_err(), "a foreign publisher joined the live copy");
    let echo = lashsim()
        .args(["echo", "--run", &run, "trailer/lashings", "-n", "3", "--wait", "10"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // The run steps again: the monitor gets its next samples.
    release(&go);
    let e = output_within_deadline("echo", echo);
    let out = String::from_utf8_lossy(&e.stdout).into_owned();
    assert!(e.status.success() && out.lines().count() == 3 && !out.contains("9990000"), "{out}{}", stderr(&e));
    drop(opened);
    let (status, err) = held.finish();
    assert!(status.success(), "{err}");
}

/// The recording of `simulate --duration 2` (payloads to forge from).
fn reference() -> PathBuf {
    let p = tmp("pre-reference.mcap");
    if !p.exists() {
        let s = lashsim().args(["simulate", "--duration", "2", "--out"]).arg(&p).output().unwrap();
        assert!(s.status.success(), "{}", stderr(&s));
    }
    p
}

/// Issue 31, N6 (reproducer R5): `/dev/zero` or `/dev/urandom` as a scenario, cargo unit, sweep,
/// RAO file, motion CSV, zenoh configuration or secret grew about 1.5 GB/s without limit (one run
/// reached 23.9 GB and the out-of-memory killer), and a FIFO as `--zenoh-config` blocked for
/// ever. Each is now refused at once, naming the file: text inputs are regular files of at
/// most a documented size (`lashsim_scenario::bounded`).
#[test]
fn devices_and_fifos_as_text_inputs_are_refused_at_once() {
    let _bus = common::shared();
    let fifo = tmp("input.fifo");
    let _ = std::fs::remove_file(&fifo);
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let f = fifo.to_str().unwrap().to_string();
    for dev in ["/dev/zero", "/dev/urandom", f.as_str()] {
        let sweep_out = tmp("devzero-sweep");
        let rao = format!(
            "motion={{ regular-wave = {{ period_s = 10.0, height_m = 2.0, heading_deg = 90.0, rao = {{ file = \"{dev}\" }} }} }}"
        );
        let csv = format!("motion={{ csv = {{ file = \"{dev}\" }} }}");
        let cases: Vec<Vec<String>> = vec![
            vec!["simulate".into(), dev.into()],
            vec!["launch".into(), dev.into(), "--run".into(), run_id("devzero")],
            vec!["csm".into(), dev.into()],
            vec!["sweep".into(), dev.into(), "--out".into(), sweep_out.display().to_string()],
            vec!["simulate".into(), "--duration".into(), "1".into(), "--set".into(), rao],
            vec!["simulate".into(), "--duration".into(), "1".into(), "--set".into(), csv],
            vec!["link".into(), "--run".into(), run_id("devzero"), "--zenoh-config".into(), dev.into()],
            vec![
                "link".into(),
                "--run".into(),
                run_id("devzero"),
                "--listen".into(),
                "tcp/127.0.0.1:7447".into(),
                "--secret".into(),
                dev.into(),
            ],
        ];
        for c in cases {
            // Each with its peak memory: the bound is 64 MiB (a read without end grew
            // about 1.5 GB/s).
            let args: Vec<&str> = c.iter().map(String::as_str).collect();
            let (o, peak) = common::run_measuring_memory(&args);
            let e = stderr(&o);
            assert!(!o.status.success() && e.contains(dev) && e.contains("not a regular file"), "{c:?}: {e}");
            assert!(!e.contains("panicked"), "{c:?}: {e}");
            assert!(peak < 64 << 20, "{c:?}: {} MiB resident", peak >> 20);
        }
    }
}

/// Issue 31, N8 (reproducer `d3_tmpdir.sh`): the run lock lived under `$TMPDIR`, the bus is
/// machine-wide, so two launches with one id and different `TMPDIR` both started, and in 3 of
/// 5 rounds neither recorded. The lock now lives beside the bus: of the two, exactly one runs
/// and records, the other is refused before it touches anything.
#[test]
fn two_launches_with_one_id_and_different_tmpdirs_do_not_both_start() {
    let _bus = common::serial();
    let run = run_id("tmpdirs");
    let go = tmp("tmpdirs.release");
    let _ = std::fs::remove_file(&go);
    let (a, b) = (fresh("tmpdirs-a.mcap"), fresh("tmpdirs-b.mcap"));
    let spawn = |out: &Path, dir: &str| {
        let t = tmp(dir);
        std::fs::create_dir_all(&t).unwrap();
        lashsim()
            .env("TMPDIR", &t)
            .args(["launch", "--run", &run, "--set", "solver.duration_s=3", "--hold-at-step", "100"])
            .arg("--release-file")
            .arg(&go)
            .arg("--out")
            .arg(out)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap()
    };
    let (ca, cb) = (spawn(&a, "tmpdir-a"), spawn(&b, "tmpdir-b"));
    exactly_one_records(&run, [(&a, ca), (&b, cb)], &go, "different TMPDIRs");
}
