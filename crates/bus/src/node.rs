//! The arguments every node binary takes, and loading its scenario the same way in each.

use std::path::PathBuf;

use anyhow::Result;
use lashsim_scenario::{Built, Scenario};

/// Common node arguments.
#[derive(Debug, Clone, clap::Args)]
pub struct NodeArgs {
    /// Scenario file (TOML); the embedded paper scenario if omitted.
    #[arg(long, conflicts_with = "resolved_stdin")]
    pub scenario: Option<PathBuf>,
    /// Override a scenario field, as for `lashsim simulate`.
    #[arg(long = "set", value_name = "FIELD=VALUE", conflicts_with = "resolved_stdin")]
    pub set: Vec<String>,
    /// Run id: the services live under `lashsim/<run>/`.
    #[arg(long)]
    pub run: String,
    /// Read the run, resolved by `lashsim launch`, as JSON from standard input (see
    /// [`ResolvedRun`]) instead of loading a scenario file.
    #[arg(long, hide = true)]
    pub resolved_stdin: bool,
}

/// A run resolved once, by `lashsim launch` or `lashsim replay --resimulate`, and handed to
/// every node on its standard input: the scenario text as the launcher read it, the
/// overrides, the directory its relative file names resolve against, and the run id. Every
/// process builds its model once, from this one source, so that a scenario file edited while
/// a run starts cannot give its nodes different models.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ResolvedRun {
    /// Run id.
    pub run: String,
    /// The scenario's name in messages: its file, or the embedded scenario's name.
    pub label: String,
    /// The scenario file it was read from, if any (an input no output may replace).
    pub file: Option<PathBuf>,
    /// Its text, as read.
    pub text: String,
    /// The `--set` overrides, in order.
    pub overrides: Vec<String>,
    /// The directory the scenario's relative file names resolve against.
    pub base_dir: Option<PathBuf>,
}

/// A node's loaded scenario.
#[derive(Debug)]
pub struct Loaded {
    /// The run as resolved.
    pub resolved: ResolvedRun,
    /// The scenario.
    pub scenario: Scenario,
    /// Its name in messages.
    pub file: String,
    /// Its text.
    pub text: String,
    /// Built and checked.
    pub built: Built,
}

impl ResolvedRun {
    /// Resolve run `run` of the scenario file `path` (or the embedded scenario) with
    /// `overrides`: the file is read here, once.
    pub fn from_file(run: &str, path: Option<&std::path::Path>, overrides: &[String]) -> Result<Self> {
        // Read, not parsed: [`ResolvedRun::load`] parses it, once.
        let (label, text, base_dir) = read_scenario(path)?;
        Ok(Self {
            run: run.to_string(),
            label,
            file: path.map(PathBuf::from),
            text,
            overrides: overrides.to_vec(),
            base_dir,
        })
    }
    /// Its scenario, parsed with its overrides, its file names resolving against `base_dir`.
    pub fn scenario(&self) -> Result<Scenario> {
        let mut scenario = Scenario::parse(&self.text, &self.label, &self.overrides)?;
        scenario.base_dir = self.base_dir.clone();
        Ok(scenario)
    }
    /// Parse and build it, and check that the messages can carry its model.
    pub fn load(&self) -> Result<Loaded> {
        crate::check_run_id(&self.run)?;
        let scenario = self.scenario()?;
        let built = scenario.build(&self.label)?;
        check_capacity(&built).map_err(|e| anyhow::anyhow!("{}: {e}", self.label))?;
        Ok(Loaded { resolved: self.clone(), scenario, file: self.label.clone(), text: self.text.clone(), built })
    }
    /// As JSON, for a node's standard input.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).expect("plain data serialises")
    }
}

impl NodeArgs {
    /// Load and build the scenario: the one the launcher resolved (`--resolved-stdin`), or
    /// the file and overrides given.
    pub fn load(&self) -> Result<Loaded> {
        crate::check_run_id(&self.run)?;
        let resolved = if self.resolved_stdin {
            let text = lashsim_scenario::bounded::read_to_limit(
                std::io::stdin(),
                "standard input",
                "the resolved run",
                lashsim_scenario::bounded::CONFIG_LIMIT,
            )
            .map_err(|e| anyhow::anyhow!("{e}"))?;
            let r: ResolvedRun = serde_json::from_str(&text)
                .map_err(|e| anyhow::anyhow!("standard input: not a resolved run from `lashsim launch`: {e}"))?;
            if r.run != self.run {
                anyhow::bail!("standard input resolves run `{}`, but this node was started for `{}`", r.run, self.run);
            }
            r
        } else {
            ResolvedRun::from_file(&self.run, self.scenario.as_deref(), &self.set)?
        };
        resolved.load()
    }
}

/// Checks that the messages can carry `built`'s model.
pub fn check_capacity(built: &Built) -> Result<(), String> {
    let p = built.model.params();
    lashsim_messages::check_capacity(p.lashings.len(), p.supports.len(), built.model.ndof())
}

/// Load the scenario at `path` (file paths in it resolve against its directory), or the
/// embedded paper scenario; returns it with its name for messages and its text. The CLI and
/// every node load scenarios through this one function, so that they build the same model.
pub fn load_scenario(path: Option<&std::path::Path>, overrides: &[String]) -> Result<(Scenario, String, String)> {
    let r = ResolvedRun::from_file("", path, overrides)?;
    Ok((r.scenario()?, r.label, r.text))
}

/// The scenario file at `path` (or the embedded one): its name in messages, its text, and
/// the directory its relative file names resolve against.
fn read_scenario(path: Option<&std::path::Path>) -> Result<(String, String, Option<PathBuf>)> {
    match path {
        Some(p) => {
            let text = lashsim_scenario::bounded::read_text(p, "the scenario", lashsim_scenario::bounded::CONFIG_LIMIT)
                .map_err(|e| anyhow::anyhow!("{e}"))?;
            Ok((p.display().to_string(), text, p.parent().map(|d| d.to_path_buf())))
        }
        None => {
            Ok((lashsim_scenario::PAPER_SCENARIO_NAME.to_string(), lashsim_scenario::PAPER_SCENARIO.to_string(), None))
        }
    }
}

/// An error and its causes on one line, `a: b: c`, each said once: libraries that wrap an
/// error in one that prints the same text (zstd's inside mcap's) would otherwise repeat it.
pub fn chain(e: &anyhow::Error) -> String {
    let mut parts: Vec<String> = Vec::new();
    for c in e.chain() {
        let t = without_source_paths(&c.to_string());
        // A context that already ends with its cause's text (`{0}` wrappers) says it twice.
        if let Some(last) = parts.last_mut()
            && let Some(head) = last.strip_suffix(&t)
        {
            *last = head.trim_end_matches([':', ' ']).to_string();
        }
        if !parts.contains(&t) {
            parts.push(t);
        }
    }
    parts.retain(|p| !p.is_empty());
    parts.join(": ")
}

/// A dependency's error text without the source locations some put in it (zenoh's "Address
/// already in use (os error 98) at /root/.cargo/registry/src/…/tcp.rs:61."): they tell a user
/// nothing, and name the build machine's paths.
pub fn without_source_paths(t: &str) -> String {
    let mut out = String::with_capacity(t.len());
    let mut rest = t;
    while let Some(i) = rest.find(" at /") {
        let after = &rest[i + 4..];
        let end = after.find(|c: char| c.is_whitespace() || c == ']').unwrap_or(after.len());
        let path = after[..end].trim_end_matches('.');
        let located = path.rsplit_once(':').is_some_and(|(file, line)| {
            file.ends_with(".rs") && !line.is_empty() && line.bytes().all(|b| b.is_ascii_digit())
        });
        if located {
            out.push_str(&rest[..i]);
            rest = &after[path.len()..];
            rest = rest.strip_prefix('.').unwrap_or(rest);
        } else {
            out.push_str(&rest[..i + 4]);
            rest = after;
        }
    }
    out.push_str(rest);
    out
}

/// Run a node's main, printing the error chain and exiting non-zero on failure.
pub fn main(label: &str, f: impl FnOnce() -> Result<()>) -> std::process::ExitCode {
    // Read the stall timeout now, so that a bad LASHSIM_STALL_TIMEOUT_S is named at the
    // start rather than at the first stall.
    let _ = crate::stall_timeout();
    match crate::init_domain().and_then(|()| f()) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            // A closed stderr (the launcher has gone) must not turn an error into a panic.
            crate::writeln_err(&format!("{label}: error: {}", chain(&e)));
            std::process::ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod source_path_tests {
    use super::without_source_paths;

    /// Issue 31, N18: zenoh's errors showed the build machine's source paths.
    #[test]
    fn source_locations_are_left_out_and_nothing_else() {
        let zenoh = "Can not create a new TCP listener bound to tcp/127.0.0.1:54135: [127.0.0.1:54135: Address \
                     already in use (os error 98) at /root/.cargo/registry/src/index/zenoh-link-commons-1.10.2/src/tcp.rs:61.] \
                     at /root/.cargo/registry/src/index/zenoh-link-tcp-1.10.2/src/unicast.rs:338.";
        assert_eq!(
            without_source_paths(zenoh),
            "Can not create a new TCP listener bound to tcp/127.0.0.1:54135: [127.0.0.1:54135: Address already in \
             use (os error 98)]"
        );
        for kept in ["cannot open /tmp/x.mcap", "stopped at /dev/null", "at /src/main.rs:x", "at /a.rs: 12", "plain"] {
            assert_eq!(without_source_paths(kept), kept);
        }
    }
}
