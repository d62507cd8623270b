//! `lashsim launch`: the co-simulation. Starts the recorder, the trailer-dynamics node and the
//! ship-motion node as separate processes, prefixes their log lines with their names, shows
//! progress, and supervises them: a failing node stops the others, and Ctrl-C stops them all
//! and lets the recorder finish its file.

use std::path::{Path, PathBuf};
use std::process::Stdio;
use std::time::{Duration, Instant};

use anyhow::{Context, Result, anyhow, bail};
use tokio::io::{AsyncBufReadExt, BufReader};
use tokio::process::Command;

/// Arguments of `lashsim launch`.
#[derive(Debug, Default, clap::Args)]
pub struct Args {
    /// Scenario file (TOML); the embedded paper scenario if omitted.
    pub scenario: Option<PathBuf>,
    /// Run id (default: unique per launch). The services live under `lashsim/<run>/`.
    #[arg(long)]
    pub run: Option<String>,
    /// The recording (default: `<output.directory>/<scenario>-<run>.mcap`).
    #[arg(long, value_name = "FILE.mcap")]
    pub out: Option<PathBuf>,
    /// Replace the recording if it exists (never one that another lashsim process is writing).
    #[arg(long)]
    pub overwrite: bool,
    /// Pace the ship-motion node by the wall clock, FACTOR times real time (default 1).
    #[arg(long, value_name = "FACTOR", num_args = 0..=1, default_missing_value = "1")]
    pub realtime: Option<f64>,
    /// Override a scenario field, as for `simulate`.
    #[arg(long = "set", value_name = "FIELD=VALUE")]
    pub set: Vec<String>,
    /// Make the verdict the exit status: 0 when the lashings hold and the cargo stays, 1 when
    /// something fails, 2 for bad input or a run that could not be made. Without it the exit
    /// status is 0 for any run that completes.
    #[arg(long)]
    pub check: bool,
    /// Serve the run live to Foxglove, over its WebSocket protocol, on ADDR (default
    /// 127.0.0.1:8765: the loopback interface on Foxglove's usual port). A lossy monitor: it
    /// never slows the run.
    #[arg(long, value_name = "ADDR", num_args = 0..=1, default_missing_value = "127.0.0.1:8765")]
    pub foxglove: Option<String>,
    /// Start only these of the run's nodes here (comma-separated: ship, trailer, recorder);
    /// the others come from the domain this one is linked to (`--listen`, `--connect`).
    #[arg(long, value_delimiter = ',', value_name = "NODES")]
    pub nodes: Vec<super::link::NodeKind>,
    /// Link this domain's part of the run to another host's over zenoh (`lashsim link`).
    #[command(flatten)]
    pub zenoh: super::link::ZenohArgs,
    /// Tests only: the ship-motion node says `held at step N` once it has published step N,
    /// and waits (for `--release-file`, or to be stopped): a test acts at a step it chose.
    #[arg(long, hide = true, value_name = "N")]
    pub hold_at_step: Option<u64>,
    /// Tests only: the held run goes on once this file exists.
    #[arg(long, hide = true, value_name = "FILE", requires = "hold_at_step")]
    pub release_file: Option<PathBuf>,
    /// Directory of the node binaries (default: beside this executable).
    #[arg(long, hide = true)]
    pub nodes_dir: Option<PathBuf>,
    /// Drive the run with the ship motion recorded in this file (`replay --resimulate`).
    #[arg(skip)]
    pub ship_from: Option<PathBuf>,
    /// The run, already resolved (`replay --resimulate` resolves it from the recording):
    /// then `scenario` and `set` are not read.
    #[arg(skip)]
    pub resolved: Option<lashsim_bus::node::ResolvedRun>,
}

const NODES: [&str; 3] = ["recorder", "trailer-dynamics", "ship-motion"];
/// The link's name among the processes a launch supervises.
const LINK: &str = "link";

/// Send a signal to a process.
#[allow(unsafe_code)]
fn signal(pid: u32, sig: i32) {
    // SAFETY: kill(2) has no memory effects; a stale pid only yields ESRCH.
    unsafe {
        libc::kill(pid as libc::pid_t, sig);
    }
}

/// Send `sig` to every process of the run that has not ended.
fn signal_running(pids: &[u32], done: &[bool], sig: i32) {
    for (pid, _) in pids.iter().zip(done).filter(|(_, d)| !**d) {
        signal(*pid, sig);
    }
}

/// Whether process `pid` is stopped (by SIGSTOP, SIGTSTP, or a debugger): its state in
/// `/proc/<pid>/stat` is `T` or `t`. The state follows the command's name, which is in
/// parentheses and may itself hold any character, so it is read after the last `)`.
fn is_stopped(pid: u32) -> bool {
    std::fs::read_to_string(format!("/proc/{pid}/stat"))
        .ok()
        .and_then(|s| s.rsplit_once(')').map(|(_, rest)| rest.trim_start().starts_with(['T', 't'])))
        .unwrap_or(false)
}

/// How often the launcher looks whether one of its processes is stopped.
const STOPPED_LOOK: Duration = Duration::from_millis(500);

fn describe(status: std::process::ExitStatus) -> String {
    use std::os::unix::process::ExitStatusExt;
    match (status.code(), status.signal()) {
        (Some(c), _) => format!("exit status {c}"),
        (None, Some(s)) => format!(
            "signal {s}{}",
            match s {
                9 => " (SIGKILL)",
                15 => " (SIGTERM)",
                2 => " (SIGINT)",
                11 => " (SIGSEGV)",
                6 => " (SIGABRT)",
                _ => "",
            }
        ),
        _ => "an unknown status".into(),
    }
}

/// Run.
pub fn run(args: Args) -> Result<()> {
    // Every check comes before anything is created, truncated or started.
    if let Some(f) = args.realtime {
        lashsim_bus::check_realtime(f)?;
    }
    let foxglove = super::foxglove::flag_addr(&args.foxglove)?;
    use super::link::NodeKind;
    let mut here: Vec<NodeKind> = if args.nodes.is_empty() { NodeKind::ALL.to_vec() } else { args.nodes.clone() };
    here.sort();
    here.dedup();
    let linked = args.zenoh.given();
    if here.len() < NodeKind::ALL.len() && !linked {
        bail!(
            "--nodes {}: the run's other nodes run in another domain, linked over zenoh: give --listen ENDPOINT or \
             --connect ENDPOINT (docs/cluster.md)",
            here.iter().map(|n| format!("{n:?}").to_lowercase()).collect::<Vec<_>>().join(",")
        );
    }
    if linked {
        // The endpoints and the file are checked before anything starts.
        args.zenoh.config()?;
    }
    let has = |n: NodeKind| here.contains(&n);
    if args.hold_at_step.is_some() && !has(NodeKind::Ship) {
        bail!("--hold-at-step holds the ship-motion node, which this launch does not start (--nodes)");
    }
    let run_id = args.run.clone().unwrap_or_else(|| {
        let t = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
        format!("run-{t}-{}", std::process::id())
    });
    lashsim_bus::check_run_id(&run_id)?;
    // The run is resolved once, here: the scenario file is read once, and every node builds
    // its model from this same text and these overrides, handed to it on its stdin.
    let resolved = match args.resolved.clone() {
        Some(r) => lashsim_bus::node::ResolvedRun { run: run_id.clone(), ..r },
        None => lashsim_bus::node::ResolvedRun::from_file(&run_id, args.scenario.as_deref(), &args.set)?,
    };
    let lashsim_bus::node::Loaded { scenario, built, .. } = resolved.load()?;
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from(&scenario.output.directory).join(format!("{}-{run_id}.mcap", scenario.name)));
    let read: Vec<PathBuf> =
        super::inputs_of(resolved.file.as_deref(), &scenario).into_iter().chain(args.ship_from.clone()).collect();
    let inputs: Vec<&Path> = read.iter().map(PathBuf::as_path).collect();
    if has(NodeKind::Recorder) {
        lashsim_recording::output::check(&out, "recording", args.overwrite, &inputs)?;
    }
    let dir = match &args.nodes_dir {
        Some(d) => d.clone(),
        None => std::env::current_exe()?
            .parent()
            .map(Path::to_path_buf)
            .ok_or_else(|| anyhow!("no directory for the node binaries"))?,
    };
    let kinds = [NodeKind::Recorder, NodeKind::Trailer, NodeKind::Ship];
    let binaries: Vec<PathBuf> = NODES.iter().map(|n| dir.join(format!("lashsim-{n}"))).collect();
    for b in binaries.iter().zip(kinds).filter(|(_, k)| has(*k)).map(|(b, _)| b) {
        if !b.is_file() {
            bail!("node binary {} not found: build it with `cargo build --release`", b.display());
        }
    }
    if let Some(f) = &args.ship_from
        && args.resolved.is_none()
    {
        // Checked before any process starts (`replay --resimulate`, which resolves the run,
        // has checked it on the recording it has open); the ship-motion node checks every
        // sample.
        lashsim_ship_motion::check_recorded_ship_motion(f, &built)?;
    }
    iceoryx2::prelude::set_log_level_from_env_or(iceoryx2::prelude::LogLevel::Error);
    // One launch per run id: the lock is taken atomically, so of two launches started
    // together exactly one goes on; it is held until this process ends (or dies).
    let _lock = lashsim_bus::RunLock::acquire(&run_id)?;
    // A run killed with SIGKILL leaves shared memory behind: clean it before starting.
    let cleaned = lashsim_bus::clean_dead_nodes();
    if cleaned > 0 {
        lashsim_bus::writeln_err(&format!("launch: removed the shared memory of {cleaned} dead node(s)"));
    }
    if lashsim_bus::run_is_live(&run_id)? {
        bail!(
            "a run with id `{run_id}` is live (service lashsim/{run_id}/ship/motion has a publisher): choose another \
             --run, or stop that run first"
        );
    }
    // The run's reliable services are its own: one that already exists was made by another
    // process, and its settings (or its ports) are not the run's.
    lashsim_bus::refuse_foreign_services(&run_id)?;

    let common: Vec<String> = vec!["--run".into(), run_id.clone(), "--resolved-stdin".into()];
    let mut per_node: Vec<Vec<String>> = vec![common.clone(); 3];
    per_node[0].extend(["--out".into(), out.display().to_string()]);
    if args.overwrite {
        per_node[0].push("--overwrite".into());
    }
    if let Some(f) = args.realtime {
        per_node[2].extend(["--realtime".into(), f.to_string()]);
    }
    if let Some(k) = args.hold_at_step {
        per_node[2].extend(["--hold-at-step".into(), k.to_string()]);
    }
    if let Some(f) = &args.release_file {
        per_node[2].extend(["--release-file".into(), f.display().to_string()]);
    }
    // The ship waits for its consumers here, and for the link if any is on the other side.
    per_node[2].extend([
        "--subscribers".into(),
        super::link::expected_subscribers(<lashsim_messages::ShipMotionMsg as lashsim_messages::Topic>::TOPIC, &here)
            .to_string(),
    ]);
    if let Some(f) = &args.ship_from {
        per_node[2].extend(["--replay".into(), f.display().to_string()]);
        per_node[0].extend(["--input".into(), f.display().to_string()]);
    }

    // The live view listens before any node starts: an address in use stops the launch here.
    let server = foxglove
        .map(|addr| super::foxglove::Server::start(&run_id, super::foxglove::scene_source(&built), addr, false))
        .transpose()?;
    if let Some(s) = &server {
        lashsim_bus::writeln_err(&format!(
            "launch: serving lashsim/{run_id}/ to Foxglove on ws://{} (in Foxglove: Open connection)",
            s.addr
        ));
    }
    // The processes to start: the link first (its importers make this domain's end of the
    // other side's channels), then the nodes here, consumers before producers.
    let mut procs: Vec<Proc> = Vec::new();
    if linked {
        let mut a = vec![LINK.to_string(), "--run".into(), run_id.clone()];
        a.push("--here".into());
        a.push(here.iter().map(|n| format!("{n:?}").to_lowercase()).collect::<Vec<_>>().join(","));
        a.extend(args.zenoh.to_args());
        procs.push(Proc { name: LINK, binary: std::env::current_exe()?, args: a, stdin: String::new() });
    }
    for (i, k) in kinds.iter().enumerate() {
        if has(*k) {
            procs.push(Proc {
                name: NODES[i],
                binary: binaries[i].clone(),
                args: per_node[i].clone(),
                stdin: resolved.to_json(),
            });
        }
    }
    let rt = tokio::runtime::Builder::new_current_thread().enable_all().build()?;
    let steps = built.steps;
    let step = built.step;
    let outcome = rt.block_on(supervise(&procs, steps, step));
    if let Some(s) = server {
        match s.stop() {
            Ok(x) => lashsim_bus::writeln_err(&format!("launch: Foxglove: {x}")),
            Err(e) => lashsim_bus::writeln_err(&format!("warning: launch: the Foxglove server: {e:#}")),
        }
    }
    match outcome {
        Ok((wall, verdict)) if !has(NodeKind::Recorder) => {
            lashsim_bus::writeln_err(&format!(
                "launch: run `{run_id}` complete here ({}) in {wall:.2} s wall; its recording is in the domain of its recorder",
                here.iter().map(|n| format!("{n:?}").to_lowercase()).collect::<Vec<_>>().join(", ")
            ));
            match verdict.as_deref().map(serde_json::from_str::<lashsim::verdict::Verdict>) {
                Some(Ok(v)) => {
                    let mut o = std::io::stdout().lock();
                    use std::io::Write as _;
                    writeln!(o)?;
                    v.write(&mut o)?;
                    drop(o);
                    super::check_verdict(args.check, &v)
                }
                _ => Ok(()),
            }
        }
        Ok((wall, verdict)) => {
            lashsim_bus::writeln_err(&format!(
                "launch: run `{run_id}` complete: {steps} steps ({:.1} s simulated) in {wall:.2} s wall; recording {}",
                steps as f64 * step,
                out.display()
            ));
            print_peaks(&out, &built)?;
            // The trailer node's verdict, made step by step as the run went; without it (a
            // node that could not say it), the recording read back.
            let verdict = match verdict.as_deref().map(serde_json::from_str::<lashsim::verdict::Verdict>) {
                Some(Ok(v)) => v,
                _ => {
                    let rec = lashsim_recording::read::Recording::open(&out)?;
                    lashsim::verdict::from_recording(&rec, &built)?
                }
            };
            let mut o = std::io::stdout().lock();
            use std::io::Write as _;
            writeln!(o)?;
            verdict.write(&mut o)?;
            super::write_prescriptive_for(&mut o, &scenario, &resolved.label)?;
            drop(o);
            super::check_verdict(args.check, &verdict)
        }
        Err(e) if has(NodeKind::Recorder) => {
            Err(e.context(format!("run `{run_id}`; whatever was recorded is in {}", out.display())))
        }
        Err(e) => Err(e.context(format!("run `{run_id}` (its recorder runs in the linked domain)"))),
    }
}

/// A process a launch starts and supervises: a node, or the link.
#[derive(Debug)]
struct Proc {
    name: &'static str,
    binary: PathBuf,
    args: Vec<String>,
    /// Written to its standard input, which is then closed.
    stdin: String,
}

/// Run the processes to their end; the run's wall time, and the verdict line the
/// trailer-dynamics node gave at its end (its JSON), if it gave one.
async fn supervise(procs: &[Proc], steps: u64, step: f64) -> Result<(f64, Option<String>)> {
    let started = Instant::now();
    let bar = indicatif::ProgressBar::new(steps);
    if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} steps  {msg}  eta {eta}").expect("template"),
        );
    } else {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let n = procs.len();
    let mut readers = Vec::new();
    let verdict: std::sync::Arc<std::sync::Mutex<Option<String>>> = Default::default();
    // Each process's last error line, to say why a failed one failed.
    let last_error: std::sync::Arc<std::sync::Mutex<Vec<Option<String>>>> =
        std::sync::Arc::new(std::sync::Mutex::new(vec![None; n]));
    // SIGTERM and SIGHUP stop the run as Ctrl-C does.
    let mut term = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::terminate())?;
    let mut hup = tokio::signal::unix::signal(tokio::signal::unix::SignalKind::hangup())?;
    let (ended_tx, mut ended) =
        tokio::sync::mpsc::unbounded_channel::<(usize, std::io::Result<std::process::ExitStatus>)>();
    let mut pids: Vec<u32> = Vec::new();
    for (i, p) in procs.iter().enumerate() {
        let mut child = Command::new(&p.binary)
            .args(&p.args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .kill_on_drop(true)
            // The node stops (SIGTERM, so the recorder finishes its file) if this process
            // dies without stopping it first: SIGKILL, a crash.
            .env(lashsim_bus::PARENT_ENV, std::process::id().to_string())
            // Their own process group: a Ctrl-C at the terminal reaches launch alone, which
            // stops the nodes in order and lets the recorder finish.
            .process_group(0)
            .spawn()
            .with_context(|| format!("starting {}", p.binary.display()))?;
        let name = p.name;
        // The resolved run, then end of input. A node that has already failed has closed
        // its end: its own error says why, and the supervision below reports it.
        if let Some(mut stdin) = child.stdin.take() {
            use tokio::io::AsyncWriteExt as _;
            let _ = stdin.write_all(p.stdin.as_bytes()).await;
            let _ = stdin.shutdown().await;
        }
        let out = child.stdout.take().expect("piped");
        let err = child.stderr.take().expect("piped");
        let bar_out = bar.clone();
        let verdict_out = verdict.clone();
        readers.push(tokio::spawn(async move {
            let mut lines = BufReader::new(out).lines();
            while let Ok(Some(line)) = lines.next_line().await {
                if let Some(json) = line.strip_prefix(lashsim_scenario::summary::VERDICT_LINE) {
                    *verdict_out.lock().unwrap_or_else(|e| e.into_inner()) = Some(json.to_string());
                } else if let Some(rest) = line.strip_prefix("progress ") {
                    if let Some(k) = rest.split(' ').next().and_then(|k| k.parse::<u64>().ok()) {
                        bar_out.set_position(k);
                        let wall = started.elapsed().as_secs_f64().max(1e-9);
                        bar_out.set_message(format!(
                            "t = {:.1} s, {:.0}x real time",
                            k as f64 * step,
                            k as f64 * step / wall
                        ));
                    }
                } else {
                    bar_out.suspend(|| lashsim_bus::writeln_err(&format!("[{name}] {line}")));
                }
            }
        }));
        let bar_err = bar.clone();
        let errors = last_error.clone();
        readers.push(tokio::spawn(async move {
            let mut lines = BufReader::new(err).lines();
            while let Ok(Some(line)) = lines.next_line().await {
                // A node says `<node>: error: ...`; the link, a lashsim command, `error: ...`.
                if let Some(why) = line.split_once(": error: ").map(|(_, w)| w).or_else(|| line.strip_prefix("error: "))
                {
                    errors.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(why.to_string());
                }
                bar_err.suspend(|| lashsim_bus::writeln_err(&format!("[{name}] {line}")));
            }
        }));
        // No pause between starts: each publisher waits for its subscribers (the ship-motion
        // node for the trailer node and the recorder, the trailer node for the recorder).
        pids.push(child.id().unwrap_or(0));
        let tx = ended_tx.clone();
        tokio::spawn(async move {
            let status = child.wait().await;
            let _ = tx.send((i, status));
        });
    }
    let mut done = vec![false; n];
    // Processes that failed, in the order they ended.
    let mut failed: Vec<(usize, String)> = Vec::new();
    let mut interrupted: Option<&str> = None;
    let mut deadline: Option<tokio::time::Instant> = None;
    let mut link_termed = false;
    // A process of the run that is stopped (SIGSTOP, a debugger) leaves the others waiting for
    // it without a word: the run's consumers wait for a producer, and a producer waits for a
    // consumer only until its buffer is full. Once one has been stopped for the stall timeout
    // (10 s, `lashsim_bus::stall_timeout`), counted in looks the launcher made while it ran itself
    // (so that Ctrl-Z, which stops the launcher with its nodes, and `fg` do not count), it is
    // named and the run is stopped; it is let go on (SIGCONT) after SIGTERM, so that it ends as
    // the others do. Across a link the other side's link sees this side's go within its zenoh
    // lease and stops too.
    let mut stopped_looks = vec![0u32; n];
    let looks_to_stall =
        (lashsim_bus::stall_timeout().as_secs_f64() / STOPPED_LOOK.as_secs_f64()).ceil().max(1.0) as u32;
    let mut stalled: Option<String> = None;
    let mut look = tokio::time::interval(STOPPED_LOOK);
    look.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Skip);
    while done.iter().any(|d| !d) {
        tokio::select! {
            _ = look.tick(), if stalled.is_none() && interrupted.is_none() => {
                for (i, pid) in pids.iter().enumerate() {
                    stopped_looks[i] = if !done[i] && is_stopped(*pid) { stopped_looks[i] + 1 } else { 0 };
                }
                if let Some(i) = (0..n).find(|&i| stopped_looks[i] >= looks_to_stall) {
                    let what = if procs[i].name == LINK { "process" } else { "node" };
                    let why = format!(
                        "the {} {what} (pid {}) has been stopped for {} s (SIGSTOP, or a debugger): the rest of the \
                         run waits for it",
                        procs[i].name,
                        pids[i],
                        lashsim_bus::stall_timeout().as_secs_f64()
                    );
                    bar.suspend(|| lashsim_bus::writeln_err(&format!("launch: {why}; stopping the run")));
                    signal_running(&pids, &done, libc::SIGTERM);
                    signal(pids[i], libc::SIGCONT);
                    stalled = Some(why);
                    deadline = Some(tokio::time::Instant::now() + Duration::from_secs(10));
                }
            }
            e = ended.recv() => {
                let Some((i, s)) = e else { break };
                done[i] = true;
                let status = s?;
                if !status.success() && interrupted.is_none() {
                    failed.push((i, describe(status)));
                }
                if !status.success() && interrupted.is_none() && stalled.is_none() && failed.len() == 1 {
                    // The first failure: stop the others; SIGTERM lets the recorder finish its file.
                    signal_running(&pids, &done, libc::SIGTERM);
                    deadline = Some(tokio::time::Instant::now() + Duration::from_secs(10));
                }
                // The nodes here have ended: the link has nothing more to carry.
                if procs.iter().enumerate().all(|(j, p)| done[j] || p.name == LINK) {
                    for (j, p) in procs.iter().enumerate() {
                        if !done[j] && p.name == LINK && deadline.is_none() {
                            deadline = Some(tokio::time::Instant::now() + Duration::from_secs(1));
                        }
                    }
                }
            }
            sig = async {
                tokio::select! {
                    _ = tokio::signal::ctrl_c() => "SIGINT",
                    _ = term.recv() => "SIGTERM",
                    _ = hup.recv() => "SIGHUP",
                }
            }, if interrupted.is_none() => {
                interrupted = Some(sig);
                bar.suspend(|| lashsim_bus::writeln_err(&format!("launch: {sig}: stopping every node; the recorder finishes its file")));
                signal_running(&pids, &done, libc::SIGTERM);
                deadline = Some(tokio::time::Instant::now() + Duration::from_secs(10));
            }
            _ = async { match deadline { Some(d) => tokio::time::sleep_until(d).await, None => std::future::pending().await } } => {
                let only_link = procs.iter().enumerate().all(|(j, p)| done[j] || p.name == LINK);
                if only_link && !link_termed && interrupted.is_none() && failed.is_empty() {
                    // The nodes here have ended and the link has not: ask it to stop.
                    link_termed = true;
                    signal_running(&pids, &done, libc::SIGTERM);
                    deadline = Some(tokio::time::Instant::now() + Duration::from_secs(5));
                } else {
                    signal_running(&pids, &done, libc::SIGKILL);
                    deadline = None;
                }
            }
        }
    }
    // Every process has ended: let their last lines through before saying how it ended.
    for r in readers {
        let _ = tokio::time::timeout(Duration::from_secs(2), r).await;
    }
    bar.finish_and_clear();
    if let Some(why) = stalled {
        bail!("{why}");
    }
    if !failed.is_empty() {
        // Blame the process whose error is a cause, not a consequence of another's end
        // (a peer that has gone, a stop it was asked for), and say why it failed.
        let errors = last_error.lock().unwrap_or_else(|e| e.into_inner()).clone();
        let consequence = |i: usize| {
            errors[i].as_deref().is_none_or(|e| {
                e.contains("has gone") && procs[i].name != LINK
                    || e.contains("interrupted")
                    || e.contains("stopped before the end")
            })
        };
        let (i, how) = failed.iter().find(|(i, _)| !consequence(*i)).unwrap_or(&failed[0]).clone();
        let why = errors[i].as_deref().map_or(String::new(), |e| format!(": {e}"));
        let others: Vec<&str> = failed.iter().filter(|(j, _)| *j != i).map(|(j, _)| procs[*j].name).collect();
        let also =
            if others.is_empty() { String::new() } else { format!(" (then the {} stopped)", others.join(" and the ")) };
        bail!(
            "the {} {} failed with {how}{why}{also}",
            procs[i].name,
            if procs[i].name == LINK { "process" } else { "node" }
        );
    }
    if let Some(sig) = interrupted {
        bail!("interrupted by {sig}");
    }
    let verdict = verdict.lock().unwrap_or_else(|e| e.into_inner()).take();
    Ok((started.elapsed().as_secs_f64(), verdict))
}

/// Every lashing's peak tension (in the statistics window) against its MSL, and its
/// whole-run maximum, from the recording's summary record.
fn print_peaks(path: &Path, built: &lashsim_scenario::Built) -> Result<()> {
    let p = built.model.params();
    // A device or a FIFO as --out (`--out /dev/null`) is a sink: nothing to read back.
    if !std::fs::metadata(path).is_ok_and(|m| m.is_file()) {
        lashsim_bus::writeln_err(&format!("launch: {} is not a file: the peaks are not read back", path.display()));
        return Ok(());
    }
    // The summary record alone, not the whole recording: launch's memory does not grow with
    // the run.
    let Some(meta) = lashsim_recording::read::summary_metadata(path, "lashsim.summary")? else {
        bail!("{}: no lashsim.summary record", path.display());
    };
    use std::io::Write;
    let mut o = std::io::stdout().lock();
    lashsim_run::write_window(&mut o, &built.statistics, built.steps as f64 * built.step)?;
    writeln!(
        o,
        "{:<8} {:<10} {:>10} {:>11} {:>8} {:>7}",
        "lashing", "side", "peak kN", "run max kN", "MSL kN", "util"
    )?;
    let read = |key: String| meta.get(&key).and_then(|v| v.parse::<f64>().ok()).unwrap_or(f64::NAN);
    for l in &p.lashings {
        let peak = read(format!("peak_tension_n.{}", l.id));
        let util = peak / l.msl;
        writeln!(
            o,
            "{:<8} {:<10} {:>10.2} {:>11.2} {:>8.1} {:>6.0}%{}",
            l.id,
            l.side.name(),
            peak / 1e3,
            read(format!("run_max_tension_n.{}", l.id)) / 1e3,
            l.msl / 1e3,
            100.0 * util,
            if util > 1.0 { "  over MSL" } else { "" }
        )?;
    }
    Ok(())
}
