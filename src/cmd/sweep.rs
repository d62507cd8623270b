//! `lashsim sweep`: run a sweep file's cases in parallel, resumably, into one results table.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Instant;

use anyhow::{Context, Result, anyhow, bail};
use lashsim::sweep::{CaseResult, Sweep, sea_state_stats};
use rayon::prelude::*;

/// Arguments of `lashsim sweep`.
#[derive(Debug, clap::Args)]
#[command(args_conflicts_with_subcommands = true, subcommand_negates_reqs = true)]
pub struct Args {
    /// `lashsim sweep merge DIR...`: the shards' results as one sweep's.
    #[command(subcommand)]
    pub merge: Option<Merge>,
    /// The sweep file (TOML).
    #[arg(required = true)]
    pub file: Option<PathBuf>,
    /// Directory for the results (default: `sweep-results/<name>`, and
    /// `sweep-results/<name>/shard-K-of-N` for a shard).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Cases run at once (default: every core).
    #[arg(long)]
    pub workers: Option<usize>,
    /// Run only shard K of N (K from 1 to N): the cases are dealt to N shards by expected cost,
    /// the same way on every machine, and `lashsim sweep merge` makes the shards' case files
    /// one sweep's tables (docs/cluster.md).
    #[arg(long, value_name = "K/N", value_parser = parse_shard)]
    pub shard: Option<(usize, usize)>,
    /// Draw each axis against the lashing loads (PNG and SVG in `<out>/plots`).
    #[arg(long)]
    pub plot: bool,
    /// Run only the cases not finished before, and say which were skipped (the default);
    /// `--fresh` runs every case again.
    #[arg(long)]
    pub fresh: bool,
    /// Make the verdict over all cases the exit status: 0 when every case's lashings hold and
    /// its cargo stays, 1 when any case fails (its dynamic verdict), 2 for bad input or a case
    /// that could not be run. Without it the exit status is 0 whenever every case ran.
    #[arg(long)]
    pub check: bool,
    /// Replace another sweep's results in `--out` (without it, a directory that holds another
    /// sweep's manifest or tables is refused).
    #[arg(long)]
    pub overwrite: bool,
}

/// `lashsim sweep merge`.
#[derive(Debug, clap::Subcommand)]
pub enum Merge {
    /// Merge the shards of one sweep (`lashsim sweep FILE --shard K/N`) into its results.csv,
    /// results.json and statistics.csv, byte for byte what the sweep run whole writes.
    Merge(MergeArgs),
}

/// Arguments of `lashsim sweep merge`.
#[derive(Debug, clap::Args)]
pub struct MergeArgs {
    /// The shards' result directories, one per shard.
    #[arg(required = true, value_name = "DIR")]
    pub dirs: Vec<PathBuf>,
    /// Directory for the merged results (default: `sweep-results/<name>`).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Draw each axis against the lashing loads (PNG and SVG in `<out>/plots`).
    #[arg(long)]
    pub plot: bool,
    /// The verdict over all cases is the exit status, as for `lashsim sweep --check`.
    #[arg(long)]
    pub check: bool,
}

impl Args {
    /// Whether `--check` was given, to the sweep or to its merge.
    pub fn checks(&self) -> bool {
        match &self.merge {
            Some(Merge::Merge(m)) => m.check,
            None => self.check,
        }
    }
}

fn parse_shard(s: &str) -> std::result::Result<(usize, usize), String> {
    let bad = || format!("`{s}`: a shard is K/N, whole numbers with 1 <= K <= N (for example 2/8)");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if k == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

fn write_atomic(path: &Path, text: &str) -> Result<()> {
    lashsim_recording::output::write_atomic(path, text.as_bytes(), &[])
}

/// What a shard's directory says of itself (`shard.json`): which sweep, which build, which
/// shard, and which cases are its.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct Manifest {
    /// The sweep's name.
    sweep: String,
    /// What makes its cases: the sweep's fingerprint (its file's and base scenario's text) and
    /// lashsim's version and git revision, the same record each case file carries.
    #[serde(flatten)]
    made: lashsim::sweep::Provenance,
    /// K of N, from 1.
    shard: usize,
    of: usize,
    /// The sweep's axes, in order (the tables' columns).
    axis_names: Vec<String>,
    /// Every case id of the sweep, in order.
    cases: Vec<String>,
    /// The indices of this shard's cases.
    assigned: Vec<usize>,
    /// The SHA-256 of each finished case's result file (`cases/<id>.json`), by case id: a case
    /// file whose digest is not this one was edited, or is another sweep's, and merge and
    /// resume refuse it by name.
    #[serde(default)]
    digests: std::collections::BTreeMap<String, String>,
}

/// A shard's manifest.
const MANIFEST: &str = "shard.json";
/// A whole sweep's manifest (the same record, shard 1 of 1).
const WHOLE_MANIFEST: &str = "sweep.json";

/// The SHA-256 of `bytes`, in hexadecimal.
fn digest(bytes: &[u8]) -> String {
    use sha2::Digest as _;
    sha2::Sha256::digest(bytes).iter().map(|b| format!("{b:02x}")).collect()
}

/// The manifest in `dir` (a shard's or a whole sweep's), if there is one that reads.
fn read_manifest(dir: &Path) -> Option<(PathBuf, Manifest)> {
    [MANIFEST, WHOLE_MANIFEST].iter().find_map(|f| {
        let p = dir.join(f);
        let text =
            lashsim_scenario::bounded::read_text(&p, "a sweep manifest", lashsim_scenario::bounded::CONFIG_LIMIT)
                .ok()?;
        serde_json::from_str::<Manifest>(&text).ok().map(|m| (p, m))
    })
}

/// Run.
pub fn run(args: Args) -> Result<()> {
    if let Some(Merge::Merge(m)) = args.merge {
        return merge(m);
    }
    let file = args.file.clone().expect("clap requires the file without a subcommand");
    let sweep = Sweep::load(&file)?;
    let shard = args.shard.map(|(k, n)| (k, n, lashsim::sweep::shard_of_cases(&sweep.costs, n)));
    let out = args.out.clone().unwrap_or_else(|| {
        let whole = PathBuf::from("sweep-results").join(&sweep.name);
        match &shard {
            Some((k, n, _)) => whole.join(format!("shard-{k}-of-{n}")),
            None => whole,
        }
    });
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    let workers = args.workers.unwrap_or(cores);
    // A case is one core's work: more workers than a few per core only add threads.
    let most = 4 * cores;
    if !(1..=most).contains(&workers) {
        bail!("--workers takes 1 to {most} (four per core on this machine's {cores}), got {workers}");
    }
    let cases_dir = out.join("cases");
    std::fs::create_dir_all(&cases_dir)
        .with_context(|| format!("{}: cannot create the directory", cases_dir.display()))?;
    // This run's cases: every case, or the shard's.
    let mine: Vec<usize> = match &shard {
        Some((k, _, of)) => (0..sweep.cases.len()).filter(|&i| of[i] + 1 == *k).collect(),
        None => (0..sweep.cases.len()).collect(),
    };
    // Every sweep's directory has a manifest: a shard's (`shard.json`) or the whole sweep's
    // (`sweep.json`), with the digest of each finished case file.
    let (k, n) = shard.as_ref().map_or((1, 1), |(k, n, _)| (*k, *n));
    let manifest_path = out.join(if shard.is_some() { MANIFEST } else { WHOLE_MANIFEST });
    let mut manifest = Manifest {
        sweep: sweep.name.clone(),
        made: lashsim::sweep::Provenance::of(&sweep),
        shard: k,
        of: n,
        axis_names: sweep.axis_names.clone(),
        cases: sweep.cases.iter().map(|c| c.id.clone()).collect(),
        assigned: mine.clone(),
        digests: Default::default(),
    };
    // A directory holds one sweep's results (or one shard's): another sweep's, or another
    // shard's, would mix, and its tables would be replaced. (A whole sweep whose file or base
    // scenario was edited is the same sweep: its cases made before are run again.)
    let old = read_manifest(&out);
    let ours = |p: &Path, o: &Manifest| {
        p.file_name() == manifest_path.file_name()
            && (o.shard, o.of) == (k, n)
            && if shard.is_some() { o.made.fingerprint == manifest.made.fingerprint } else { o.sweep == manifest.sweep }
    };
    match &old {
        Some((p, old)) if !args.overwrite && !ours(p, old) => {
            bail!(
                "{}: this directory holds {} of sweep `{}` (fingerprint {}); give {} of `{}` (fingerprint {}) a \
                 directory of its own, or --overwrite to replace it",
                out.display(),
                if old.of > 1 || p.ends_with(MANIFEST) {
                    format!("shard {}/{}", old.shard, old.of)
                } else {
                    "the results".into()
                },
                old.sweep,
                old.made.fingerprint,
                if shard.is_some() { format!("shard {k}/{n}") } else { "the whole sweep".into() },
                sweep.name,
                sweep.fingerprint
            );
        }
        None if !args.overwrite && ["results.csv", "results.json"].iter().any(|f| out.join(f).exists()) => bail!(
            "{}: holds a sweep's tables but no manifest of this sweep: give `{}` a directory of its own, or --overwrite \
             to replace them",
            out.display(),
            sweep.name
        ),
        _ => {}
    }
    let same = old.filter(|(p, o)| ours(p, o));
    // What the manifest vouches for: the digests of the case files this sweep wrote before.
    let vouched = same.map(|(_, o)| o.digests).unwrap_or_default();
    if args.overwrite {
        for f in [MANIFEST, WHOLE_MANIFEST] {
            let _ = std::fs::remove_file(out.join(f));
        }
    }

    // Resume: a case whose result file holds this very case, made by this sweep file and base
    // scenario and by this build, is done. One made by another build or before an edit is run
    // again, and the user told so: its rows would mix two physics in one table.
    let mut results: Vec<Option<CaseResult>> = vec![None; sweep.cases.len()];
    if !args.fresh {
        let this = lashsim::sweep::Provenance::of(&sweep);
        let mut stale: Vec<(String, lashsim::sweep::Provenance)> = Vec::new();
        for &i in &mine {
            let c = &sweep.cases[i];
            if let Some((r, d)) = read_case(&cases_dir, &c.id)
                && r.case == *c
            {
                match vouched.get(&c.id) {
                    Some(v) if *v == d => {}
                    Some(_) => bail!(
                        "{}: case {} ({}): its file's SHA-256 is {d}, not the {} the sweep's manifest recorded when it \
                         wrote it: it was edited since; run the sweep with --fresh to remake it",
                        cases_dir.join(format!("{}.json", c.id)).display(),
                        c.index,
                        c.id,
                        vouched[&c.id]
                    ),
                    // Finished, but not in the manifest (stopped between the two writes, or made
                    // by another sweep): not vouched for, so run again.
                    None => continue,
                }
                if r.provenance == this {
                    manifest.digests.insert(c.id.clone(), d);
                    results[c.index] = Some(r);
                } else {
                    stale.push((c.id.clone(), r.provenance));
                }
            }
        }
        if let Some((id, made_by)) = stale.first() {
            lashsim_bus::writeln_err(&format!(
                "sweep {}: {} finished case(s) were made by another build or from another version of the sweep file or its \
                 base scenario (case {id}: {made_by}; this run: {this}): running them again",
                sweep.name,
                stale.len()
            ));
        }
    }
    write_atomic(&manifest_path, &(serde_json::to_string_pretty(&manifest)? + "\n"))?;
    let manifest = Mutex::new(manifest);
    let done_before = results.iter().filter(|r| r.is_some()).count();
    let todo: Vec<usize> = mine.iter().copied().filter(|&i| results[i].is_none()).collect();
    let part = match &shard {
        Some((k, n, _)) => format!(", shard {k}/{n} of {} cases", mine.len()),
        None => String::new(),
    };
    lashsim_bus::writeln_err(&format!(
        "sweep {}: {} cases{part}, {} finished before, {} to run on {workers} worker(s); results in {}",
        sweep.name,
        sweep.cases.len(),
        done_before,
        todo.len(),
        out.display()
    ));
    let stop = Arc::new(AtomicBool::new(false));
    {
        let s = stop.clone();
        let _ = ctrlc::set_handler(move || s.store(true, Ordering::SeqCst));
    }
    let bar = indicatif::ProgressBar::new(todo.len() as u64);
    if std::io::IsTerminal::is_terminal(&std::io::stderr()) {
        bar.set_style(
            indicatif::ProgressStyle::with_template("{bar:40} {pos}/{len} cases  {msg}  eta {eta}").expect("template"),
        );
    } else {
        bar.set_draw_target(indicatif::ProgressDrawTarget::hidden());
    }
    let started = Instant::now();
    let pool = rayon::ThreadPoolBuilder::new().num_threads(workers).build().map_err(|e| anyhow!("thread pool: {e}"))?;
    let fresh: Mutex<Vec<CaseResult>> = Mutex::new(Vec::new());
    let rec_dir = out.join("recordings");
    let outcome: Result<()> = pool.install(|| {
        todo.par_iter().with_max_len(1).try_for_each(|&i| -> Result<()> {
            if stop.load(Ordering::SeqCst) {
                return Ok(());
            }
            let c = &sweep.cases[i];
            let rec = sweep.record.then(|| rec_dir.join(format!("{}.mcap", c.id)));
            let (r, scenario) = lashsim::sweep::run_case(&sweep, c, rec.as_deref())?;
            write_atomic(&cases_dir.join(format!("{}.toml", c.id)), &scenario.to_toml())?;
            let json = serde_json::to_string(&r)?;
            write_atomic(&cases_dir.join(format!("{}.json", c.id)), &json)?;
            {
                // The case file first, then the manifest that vouches for it.
                let mut m = manifest.lock().expect("no panics hold it");
                m.digests.insert(c.id.clone(), digest(json.as_bytes()));
                write_atomic(&manifest_path, &(serde_json::to_string_pretty(&*m)? + "\n"))?;
            }
            bar.inc(1);
            bar.set_message(c.describe());
            fresh.lock().expect("no panics hold it").push(r);
            Ok(())
        })
    });
    bar.finish_and_clear();
    outcome?;
    for r in fresh.into_inner().expect("no panics hold it") {
        let i = r.case.index;
        results[i] = Some(r);
    }
    let unfinished = mine.iter().filter(|&&i| results[i].is_none()).count();
    let ran = todo.len() - unfinished;
    let wall = started.elapsed().as_secs_f64();
    lashsim_bus::writeln_err(&format!("sweep {}: ran {ran} case(s) in {wall:.2} s", sweep.name));
    if unfinished > 0 {
        bail!(
            "interrupted: {} of {} cases are finished; run the sweep again to finish the rest",
            mine.len() - unfinished,
            mine.len()
        );
    }
    if let Some((k, n, _)) = shard {
        let mut o = std::io::stdout().lock();
        writeln!(o, "{}", out.join(MANIFEST).display())?;
        lashsim_bus::writeln_err(&format!(
            "shard {k}/{n}: its {} cases are in {}; once every shard has run, `lashsim sweep merge DIR...` \
             writes the sweep's tables",
            mine.len(),
            cases_dir.display()
        ));
        return Ok(());
    }
    let results: Vec<CaseResult> = results.into_iter().map(|r| r.expect("checked")).collect();
    finish(&sweep.axis_names, &results, &out, args.plot, args.check)
}

/// A case's result file in `dir`, if it is there and reads, with its SHA-256.
fn read_case(dir: &Path, id: &str) -> Option<(CaseResult, String)> {
    let text = lashsim_scenario::bounded::read_text(
        &dir.join(format!("{id}.json")),
        "a case file",
        lashsim_scenario::bounded::CONFIG_LIMIT,
    )
    .ok()?;
    let d = digest(text.as_bytes());
    serde_json::from_str::<CaseResult>(&text).ok().map(|r| (r, d))
}

/// The tables, the plots, the worst cases, and the verdict over all cases.
fn finish(axis_names: &[String], results: &[CaseResult], out: &Path, plot_them: bool, check: bool) -> Result<()> {
    write_tables(axis_names, results, out)?;
    if plot_them {
        plot(axis_names, results, &out.join("plots"))?;
    }
    print_table(results)?;
    let failing = results.iter().filter(|r| !r.verdict.holds).count();
    if check && failing > 0 {
        return Err(
            super::Fails(format!("FAILS: {failing} of {} cases (results.csv, column verdict)", results.len())).into()
        );
    }
    Ok(())
}

/// `lashsim sweep merge DIR...`: check that the shards are one sweep's, of one build, and
/// hold each case once, then write the sweep's tables from their case files.
fn merge(args: MergeArgs) -> Result<()> {
    let mut shards: Vec<(PathBuf, Manifest)> = Vec::new();
    for d in &args.dirs {
        let p = d.join(MANIFEST);
        let text =
            lashsim_scenario::bounded::read_text(&p, "a shard's manifest", lashsim_scenario::bounded::CONFIG_LIMIT)
                .map_err(|e| {
                    anyhow!("{e}: is {} a shard's directory (`lashsim sweep FILE --shard K/N`)?", d.display())
                })?;
        let m: Manifest =
            serde_json::from_str(&text).map_err(|e| anyhow!("{}: not a shard's manifest: {e}", p.display()))?;
        if m.shard == 0 || m.shard > m.of || m.assigned.iter().any(|&i| i >= m.cases.len()) {
            bail!("{}: shard {}/{} names cases it cannot have", p.display(), m.shard, m.of);
        }
        shards.push((d.clone(), m));
    }
    let (first_dir, first) = shards[0].clone();
    let name = |d: &Path, m: &Manifest| format!("shard {}/{} ({})", m.shard, m.of, d.display());
    for (d, m) in &shards[1..] {
        if m.made.fingerprint != first.made.fingerprint || m.cases != first.cases {
            bail!(
                "{} is of sweep `{}` (fingerprint {}), {} of sweep `{}` (fingerprint {}): shards of different \
                 sweep files (or of a sweep file or base scenario edited between them) do not merge",
                name(d, m),
                m.sweep,
                m.made.fingerprint,
                name(&first_dir, &first),
                first.sweep,
                first.made.fingerprint
            );
        }
        if (&m.made.version, &m.made.revision) != (&first.made.version, &first.made.revision) {
            bail!(
                "{} was run by lashsim {} (revision {}), {} by lashsim {} (revision {}): shards of different \
                 code versions do not merge; run them again with one build",
                name(d, m),
                m.made.version,
                m.made.revision,
                name(&first_dir, &first),
                first.made.version,
                first.made.revision
            );
        }
        if m.of != first.of {
            bail!(
                "{} is one of {} shards, {} one of {}: give the shards of one split",
                name(d, m),
                m.of,
                name(&first_dir, &first),
                first.of
            );
        }
    }
    // Each case once: from the shard it was dealt to, read from that shard's case file.
    let n = first.cases.len();
    let mut results: Vec<Option<(CaseResult, usize)>> = vec![None; n];
    for (s, (d, m)) in shards.iter().enumerate() {
        for &i in &m.assigned {
            let id = &m.cases[i];
            let Some((r, dg)) = read_case(&d.join("cases"), id).filter(|(r, _)| r.case.id == *id && r.case.index == i)
            else {
                continue;
            };
            match m.digests.get(id) {
                Some(v) if *v == dg => {}
                Some(v) => bail!(
                    "{}: case {i} ({id}): its file's SHA-256 is {dg}, not the {v} {} recorded when it wrote it: it was \
                     edited since; run that shard again to remake it",
                    d.join("cases").join(format!("{id}.json")).display(),
                    name(d, m)
                ),
                None => bail!(
                    "{}: case {i} ({id}): {} does not vouch for it (no digest in its manifest): run that shard again",
                    d.join("cases").join(format!("{id}.json")).display(),
                    name(d, m)
                ),
            }
            if r.provenance != m.made {
                bail!(
                    "case {i} ({id}) in {} was made by {}, the shard by {}: run the shard again to remake it",
                    name(d, m),
                    r.provenance,
                    m.made
                );
            }
            if let Some((_, t)) = &results[i] {
                let (td, tm) = &shards[*t];
                bail!("case {i} ({id}) is in {} and in {}: give each shard once", name(td, tm), name(d, m));
            }
            results[i] = Some((r, s));
        }
    }
    if let Some(i) = results.iter().position(Option::is_none) {
        let id = &first.cases[i];
        let missing = results.iter().filter(|r| r.is_none()).count();
        let owner = shards.iter().find(|(_, m)| m.assigned.contains(&i));
        let why = match owner {
            Some((d, m)) => format!("{} has not finished it (run that shard again to finish it)", name(d, m)),
            None => {
                let k = (1..=first.of)
                    .find(|k| !shards.iter().any(|(_, m)| m.shard == *k))
                    .map_or("?".to_string(), |k| k.to_string());
                format!("its shard is not among the directories given (shard {k}/{} is missing)", first.of)
            }
        };
        bail!("case {i} ({id}) is in no shard's results: {why}; {missing} of {n} cases are missing");
    }
    let results: Vec<CaseResult> = results.into_iter().map(|r| r.expect("checked").0).collect();
    let out = args.out.unwrap_or_else(|| PathBuf::from("sweep-results").join(&first.sweep));
    std::fs::create_dir_all(&out).with_context(|| format!("{}: cannot create the directory", out.display()))?;
    lashsim_bus::writeln_err(&format!(
        "sweep {}: {n} cases merged from {} shards into {}",
        first.sweep,
        shards.len(),
        out.display()
    ));
    finish(&first.axis_names, &results, &out, args.plot, args.check)
}

/// The end of a sweep: the worst cases by utilisation, each with its dynamic and prescriptive
/// verdict, and every failing case.
fn print_table(results: &[CaseResult]) -> Result<()> {
    let mut o = std::io::stdout().lock();
    let worst = |r: &CaseResult| r.lashings.iter().map(|l| l.utilisation).fold(0.0, f64::max);
    // The worst first: a lost cargo, then a parted lashing, then a peak over the criterion,
    // then by the highest utilisation.
    let severity = |r: &CaseResult| match r.verdict.outcome.as_str() {
        "cargo-lost" => 3,
        "lashing-parted" => 2,
        "over-criterion" => 1,
        _ => 0,
    };
    let mut order: Vec<&CaseResult> = results.iter().collect();
    order.sort_by(|a, b| severity(b).cmp(&severity(a)).then(worst(b).total_cmp(&worst(a))));
    let row = |o: &mut dyn Write, r: &CaseResult| -> std::io::Result<()> {
        let l = r.lashings.iter().max_by(|a, b| a.utilisation.total_cmp(&b.utilisation));
        writeln!(
            o,
            "{:<8} {:<44} {:<8} {:>6} {:<15} {:<6} {}",
            r.case.index,
            r.case.describe(),
            l.map_or("-", |l| l.id.as_str()),
            l.map_or("-".into(), |l| format!("{:.0}%", 100.0 * l.utilisation)),
            r.verdict.outcome,
            if r.csm.pass { "holds" } else { "FAILS" },
            r.verdict.line
        )
    };
    writeln!(
        o,
        "\nthe worst cases (a lost cargo, a parted lashing, a peak over the criterion, then the highest utilisation of any lashing against its MSL)"
    )?;
    writeln!(o, "{:<8} {:<44} {:<8} {:>6} {:<15} {:<6} verdict", "case", "axes", "lashing", "util", "dynamic", "Code")?;
    for r in order.iter().take(5) {
        row(&mut o, r)?;
    }
    let failing: Vec<&&CaseResult> = order.iter().filter(|r| !r.verdict.holds).collect();
    let code_failing = results.iter().filter(|r| !r.csm.pass).count();
    writeln!(
        o,
        "\n{} of {} cases fail dynamically, {} by the prescriptive check (docs/verdict.md: why they can differ)",
        failing.len(),
        results.len(),
        code_failing
    )?;
    if !failing.is_empty() {
        writeln!(o, "failing cases")?;
        for r in failing.iter().take(50) {
            row(&mut o, r)?;
        }
        if failing.len() > 50 {
            writeln!(o, "... and {} more (results.csv)", failing.len() - 50)?;
        }
    }
    Ok(())
}

/// results.csv and results.json (one row per case), and the sea-state statistics when an
/// axis varies a seed.
fn write_tables(axis_names: &[String], results: &[CaseResult], out: &Path) -> Result<()> {
    let mut csv = String::new();
    let mut head: Vec<String> = vec!["case".into(), "id".into()];
    head.extend(axis_names.iter().cloned());
    // Every lashing of any case (cases may differ in their number of lashings).
    let mut ids: Vec<String> = Vec::new();
    for r in results {
        for l in &r.lashings {
            if !ids.contains(&l.id) {
                ids.push(l.id.clone());
            }
        }
    }
    for id in &ids {
        for f in ["peak_kN", "mean_kN", "utilisation", "run_max_kN"] {
            head.push(format!("{id}_{f}"));
        }
    }
    head.extend(
        [
            "trestle_peak_kN",
            "suspension_peak_kN",
            "csm_method",
            "csm_pass",
            "csm_worst",
            "csm_worst_margin",
            "csm_unit",
            "statistics_from_s",
            "verdict",
            "outcome",
            "events",
            "first_failure_s",
        ]
        .map(String::from),
    );
    csv.push_str(&head.join(","));
    csv.push('\n');
    for r in results {
        let mut row: Vec<String> = vec![r.case.index.to_string(), r.case.id.clone()];
        row.extend(r.case.axes.iter().map(|a| a.label.clone()));
        for id in &ids {
            match r.lashings.iter().find(|l| &l.id == id) {
                Some(l) => {
                    row.push(format!("{}", l.peak_kn));
                    row.push(format!("{}", l.mean_kn));
                    row.push(format!("{}", l.utilisation));
                    row.push(format!("{}", l.run_max_kn));
                }
                None => row.extend([String::new(), String::new(), String::new(), String::new()]),
            }
        }
        row.push(format!("{}", r.trestle_peak_kn));
        row.push(format!("{}", r.suspension_peak_kn));
        row.push(r.csm.method.clone());
        row.push(r.csm.pass.to_string());
        row.push(format!("\"{}\"", r.csm.worst));
        row.push(format!("{}", r.csm.worst_margin));
        row.push(r.csm.worst_unit.clone());
        row.push(format!("{}", r.statistics_from_s));
        row.push(if r.verdict.holds { "holds".into() } else { "fails".into() });
        row.push(r.verdict.outcome.clone());
        row.push(r.verdict.events.to_string());
        row.push(r.verdict.first_failure_s.map_or(String::new(), |t| format!("{t}")));
        csv.push_str(&row.join(","));
        csv.push('\n');
    }
    write_atomic(&out.join("results.csv"), &csv)?;
    write_atomic(&out.join("results.json"), &(serde_json::to_string_pretty(results)? + "\n"))?;
    let mut o = std::io::stdout().lock();
    writeln!(o, "{}", out.join("results.csv").display())?;
    writeln!(o, "{}", out.join("results.json").display())?;
    if let Some(seed_axis) = axis_names.iter().find(|a| a.ends_with("seed")) {
        let stats = sea_state_stats(results, seed_axis);
        let mut s = String::from(
            "group,seeds,duration_s,lashing,peaks,max_kN,mean_highest_third_kN,mean_highest_thousandth_kN,msl_kN,p_exceed_observed,p_exceed_rayleigh,p_part_per_hour,p_part_per_hour_low95,p_part_per_hour_high95,p_lost_per_hour,p_lost_per_hour_low95,p_lost_per_hour_high95\n",
        );
        for g in &stats {
            for l in &g.lashings {
                s.push_str(&format!(
                    "\"{}\",{},{},{},{},{},{},{},{},{},{:e},{},{},{},{},{},{}\n",
                    g.group,
                    g.seeds,
                    g.duration_s,
                    l.id,
                    l.peaks,
                    l.max_kn,
                    l.mean_highest_third_kn,
                    l.mean_highest_thousandth_kn,
                    l.msl_kn,
                    l.p_exceed_observed,
                    l.p_exceed_rayleigh,
                    g.risk.lashing_parts.p,
                    g.risk.lashing_parts.low,
                    g.risk.lashing_parts.high,
                    g.risk.cargo_lost.p,
                    g.risk.cargo_lost.low,
                    g.risk.cargo_lost.high
                ));
            }
        }
        write_atomic(&out.join("statistics.csv"), &s)?;
        write_atomic(&out.join("statistics.json"), &(serde_json::to_string_pretty(&stats)? + "\n"))?;
        writeln!(o, "{}", out.join("statistics.csv").display())?;
    }
    Ok(())
}

/// Each axis against every lashing's peak (the largest over the other axes), port and
/// starboard in two panels, like the paper's Figures 18-22.
fn plot(axis_names: &[String], results: &[CaseResult], dir: &Path) -> Result<()> {
    use lashsim::plot::{Panel, Series};
    std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create the directory", dir.display()))?;
    let Some(first) = results.first() else { return Ok(()) };
    for (a, axis) in axis_names.iter().enumerate() {
        // x: the axis value (its label's number, else its position).
        let mut labels: Vec<String> = Vec::new();
        for r in results {
            let l = &r.case.axes[a].label;
            if !labels.contains(l) {
                labels.push(l.clone());
            }
        }
        let x_of = |label: &str| -> f64 {
            let v = results.iter().find(|r| r.case.axes[a].label == label).and_then(|r| r.case.axes[a].number);
            v.unwrap_or_else(|| labels.iter().position(|l| l == label).unwrap_or(0) as f64 + 1.0)
        };
        // (id, side, points) per lashing.
        type Peaks = (String, String, Vec<(f64, f64)>);
        let series: Vec<Peaks> = first
            .lashings
            .iter()
            .enumerate()
            .map(|(i, l)| {
                let pts = labels
                    .iter()
                    .map(|lab| {
                        let peak = results
                            .iter()
                            .filter(|r| &r.case.axes[a].label == lab)
                            .map(|r| r.lashings[i].peak_kn)
                            .fold(0.0, f64::max);
                        (x_of(lab), peak)
                    })
                    .collect();
                (l.id.clone(), l.side.clone(), pts)
            })
            .collect();
        let msl = first.lashings.first().map(|l| l.msl_kn);
        let unit = [("_s", " (s)"), ("_deg", " (deg)"), ("_m", " (m)"), ("_kn", " (kn)"), ("_l", " (L)")]
            .iter()
            .find(|(suffix, _)| axis.ends_with(suffix))
            .map_or("", |(_, u)| u);
        let panel = |side: &str| Panel {
            title: format!("Peak lashing tension against {axis} ({side})"),
            x_label: format!("{axis}{unit}"),
            y_label: "peak tension (kN)".into(),
            series: series
                .iter()
                .filter(|s| s.1 == side)
                .map(|s| Series { label: s.0.clone(), points: &s.2 })
                .collect(),
            hlines: msl.map(|m| vec![(m, format!("MSL {m:.1} kN"))]).unwrap_or_default(),
            vlines: vec![],
        };
        let slug: String = axis.chars().map(|c| if c.is_ascii_alphanumeric() { c } else { '-' }).collect();
        for ext in ["png", "svg"] {
            let p = dir.join(format!("{slug}.{ext}"));
            lashsim::plot::line_panels(&p, &[panel("port"), panel("starboard")])?;
            writeln!(std::io::stdout(), "{}", p.display())?;
        }
    }
    Ok(())
}
