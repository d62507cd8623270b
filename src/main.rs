//! The `lashsim` command line.

use std::io::Write as _;

use clap::{Parser, Subcommand};

mod cmd;

/// Simulate a semi-trailer lashed to the deck of a Ro/Ro ship.
#[derive(Debug, Parser)]
#[command(name = "lashsim", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

// Parsed once per process: the size of its largest variant costs nothing.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Subcommand)]
enum Command {
    /// Run the co-simulation: ship-motion, trailer-dynamics and recorder nodes over shared memory.
    Launch(cmd::launch::Args),
    /// Run a scenario in one process and print a summary.
    Simulate(cmd::simulate::Args),
    /// Print the embedded default scenario (the paper's case).
    Scenario(cmd::scenario::Args),
    /// The prescriptive Cargo Securing Manual check (IMO CSS Code, Annex 13).
    Csm(cmd::csm::Args),
    /// Write the ship's motion for inspection (CSV, figure).
    Motion(cmd::motion::Args),
    /// Describe a recording: channels, counts, time span, scenario, lashing peaks.
    Info(cmd::inspect::InfoArgs),
    /// Write a recording's channels as CSV files, one per channel.
    Export(cmd::inspect::ExportArgs),
    /// Draw a recording's figures (PNG and SVG).
    Plot(cmd::inspect::PlotArgs),
    /// Republish a recording onto the bus, or re-simulate the trailer against its ship motion.
    Replay(cmd::replay::Args),
    /// A terminal view of a live run: services, rates, ship motion, lashing utilisation.
    Monitor(cmd::monitor::MonitorArgs),
    /// Print a live service's messages as they arrive.
    Echo(cmd::monitor::EchoArgs),
    /// Run a sweep file's cases in parallel into one table of lashing loads and CSM verdicts.
    Sweep(cmd::sweep::Args),
    /// The runs on this host's bus: their nodes, services and rates, and stale ones.
    List(cmd::list::Args),
    /// Serve a live run to Foxglove over its WebSocket protocol: its channels and its 3D scene.
    Foxglove(cmd::foxglove::Args),
    /// Link a run's services to another shared-memory domain (another host) over zenoh.
    Link(cmd::link::Args),
    /// Make a new secret for linked runs (`--secret FILE`): 256 random bits in a new file of
    /// mode 600. Copy it to the other host by a channel you trust (scp, for example).
    LinkSecret {
        /// The file to create (an existing file is never replaced).
        file: std::path::PathBuf,
    },
    /// Print a Foxglove layout for a recording's run or a live run: the 3D scene and the plots.
    Layout(cmd::layout::Args),
}

impl Command {
    /// Whether `--check` was given: the exit status is then the verdict (0, 1) or 2.
    fn checks(&self) -> bool {
        match self {
            Command::Simulate(a) => a.check,
            Command::Csm(a) => a.check,
            Command::Launch(a) => a.check,
            Command::Sweep(a) => a.checks(),
            Command::Replay(a) => a.check,
            _ => false,
        }
    }
}

fn main() -> std::process::ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        // --help and --version print to standard output, which may be full or closed: say so
        // (`lashsim --help > /dev/full` used to exit 0 having printed nothing).
        Err(e) if matches!(e.kind(), clap::error::ErrorKind::DisplayHelp | clap::error::ErrorKind::DisplayVersion) => {
            return match e.print().and_then(|()| std::io::Write::flush(&mut std::io::stdout())) {
                Ok(()) => std::process::ExitCode::SUCCESS,
                Err(io) if io.kind() == std::io::ErrorKind::BrokenPipe => std::process::ExitCode::SUCCESS,
                Err(io) => {
                    let _ = writeln!(std::io::stderr(), "error: writing to standard output: {io}");
                    std::process::ExitCode::FAILURE
                }
            };
        }
        Err(e) => e.exit(),
    };
    let command = cli.command.unwrap_or(Command::Launch(cmd::launch::Args::default()));
    let checking = command.checks();
    let result = lashsim_bus::init_domain().and_then(|()| match command {
        Command::Launch(a) => cmd::launch::run(a),
        Command::Simulate(a) => cmd::simulate::run(a),
        Command::Scenario(a) => cmd::scenario::run(a),
        Command::Csm(a) => cmd::csm::run(a),
        Command::Motion(a) => cmd::motion::run(a),
        Command::Info(a) => cmd::inspect::info(a),
        Command::Export(a) => cmd::inspect::export(a),
        Command::Plot(a) => cmd::inspect::plot(a),
        Command::Replay(a) => cmd::replay::run(a),
        Command::Monitor(a) => cmd::monitor::monitor(a),
        Command::Echo(a) => cmd::monitor::echo(a),
        Command::Sweep(a) => cmd::sweep::run(a),
        Command::List(a) => cmd::list::run(a),
        Command::Foxglove(a) => cmd::foxglove::run(a),
        Command::Layout(a) => cmd::layout::run(a),
        Command::Link(a) => cmd::link::run(a),
        Command::LinkSecret { file } => lashsim::link_auth::make_secret(&file).map(|()| {
            lashsim_bus::writeln_err(&format!(
                "{}: a new secret; give it to both sides' `launch` or `link` as --secret",
                file.display()
            ));
        }),
    });
    // Everything printed is in the pipe or the file before the exit status says so: a
    // buffered write that fails at exit would otherwise fail silently.
    let result = result.and_then(|()| std::io::Write::flush(&mut std::io::stdout()).map_err(anyhow::Error::from));
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        // A closed pipe (`lashsim csm | head`) is not a failure of the command: exit quietly,
        // as ripgrep and the other Unix tools do.
        Err(e) if io_kind(&e) == Some(std::io::ErrorKind::BrokenPipe) => std::process::ExitCode::SUCCESS,
        // `--check` and the verdict fails: it has been printed; the status says it.
        Err(e) if e.downcast_ref::<cmd::Fails>().is_some() => {
            let _ = writeln!(std::io::stderr(), "{e}");
            std::process::ExitCode::from(1)
        }
        Err(e) => {
            // stderr may be closed too; nothing is left to tell then.
            // A bare I/O error, with no file named by any context, came from printing.
            let what =
                if e.chain().count() == 1 && io_kind(&e).is_some() { "writing to standard output: " } else { "" };
            let _ = writeln!(std::io::stderr(), "error: {what}{}", lashsim_bus::node::chain(&e));
            if checking { std::process::ExitCode::from(2) } else { std::process::ExitCode::FAILURE }
        }
    }
}

/// The kind of the first I/O error in an error's chain, serde_json's and csv's wrapped ones
/// included.
fn io_kind(e: &anyhow::Error) -> Option<std::io::ErrorKind> {
    e.chain().find_map(|c| {
        c.downcast_ref::<std::io::Error>()
            .map(std::io::Error::kind)
            .or_else(|| c.downcast_ref::<serde_json::Error>().and_then(serde_json::Error::io_error_kind))
    })
}
