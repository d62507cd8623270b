//! The parsers' fuzz targets, one function each, shared by the coverage-guided fuzzers in
//! `fuzz/` (`cargo fuzz run <target>`) and by `src/fuzzing.rs`, which replays every
//! committed corpus file through the same function as an ordinary test. Each target takes
//! arbitrary bytes and must return without panicking, hanging or exhausting memory; a
//! refusal (an `Err`) is a correct outcome.
#![allow(missing_docs)]

use std::ops::ControlFlow;
use std::path::Path;

/// A fuzz target: arbitrary bytes in, nothing out.
pub type Target = fn(&[u8]);

/// The targets by name, as `fuzz/fuzz_targets/<name>.rs` and `fuzz/corpus/<name>/` call them.
pub const TARGETS: [(&str, Target); 7] = [
    ("scenario", scenario),
    ("cargo_unit", cargo_unit),
    ("sweep", sweep),
    ("rao", rao),
    ("motion_csv", motion_csv),
    ("mcap", mcap),
    ("cdr", cdr),
];

/// A scenario's TOML, with `--set` overrides: leading lines of the form `#set FIELD=VALUE`
/// are the overrides, the rest is the file. A valid scenario is built too (model,
/// equilibrium, step check, first motion sample), as every command does.
pub fn scenario(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let overrides: Vec<String> =
        text.lines().map_while(|l| l.strip_prefix("#set ")).map(str::to_string).take(8).collect();
    if let Ok(s) = lashsim_scenario::Scenario::parse(text, "fuzz.toml", &overrides) {
        let _ = s.build("fuzz.toml");
        let _ = s.input_files();
    }
}

/// A cargo-unit file for `lashsim csm`, and the check of each method on it.
pub fn cargo_unit(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(unit) = lashsim_csm::parse_cargo_unit(text) {
        for m in lashsim_csm::Method::ALL {
            let _ = lashsim_csm::check(&unit, m);
        }
    }
}

/// A sweep file: its axes, its case product, and the scenarios of its first cases.
pub fn sweep(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let _ = crate::sweep::Sweep::parse(text, Path::new("fuzz-sweep.toml"), 2);
}

/// A WAMIT `.4` motion-RAO table, and lookups in it.
pub fn rao(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(t) = lashsim_seakeeping::RaoTable::parse(text, "fuzz.4", 1.0) {
        for (w, h) in [(0.3, 0.0), (0.6, 1.0), (1.2, 3.0), (5.0, -2.0)] {
            let _ = t.at(w, h);
        }
    }
}

/// A ship-motion CSV, and samples of the motion it replays.
pub fn motion_csv(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else { return };
    if let Ok(r) = lashsim_seakeeping::Replay::parse(text, "fuzz.csv") {
        let source = lashsim_seakeeping::MotionSource::Replay(std::sync::Arc::new(r));
        for t in [0.0, 0.01, 0.5, 1.0, 10.0] {
            let _ = source.sample(t);
        }
    }
}

/// A recording as `info`, `export` and `plot` read it: the summary, the metadata, the
/// recorded scenario, and every message decoded.
pub fn mcap(data: &[u8]) {
    let Ok(rec) = lashsim_recording::read::Recording::from_bytes(data.to_vec(), Path::new("fuzz.mcap")) else { return };
    let _ = rec.indexed_channels();
    let _ = rec.indexed_span();
    let _ = rec.scenario();
    let _ = rec.lashing_ids();
    let _ = rec.for_each(0, u64::MAX, |m| {
        if let Some(Ok(d)) = m.decode() {
            let mut row = Vec::new();
            crate::fields::values(&d, &mut row);
        }
        Ok(ControlFlow::Continue(()))
    });
}

/// The CDR payload of every message type.
pub fn cdr(data: &[u8]) {
    for topic in lashsim_messages::TOPICS {
        if let Some(Ok(m)) = lashsim_messages::AnyMsg::decode(topic, data) {
            let mut row = Vec::new();
            crate::fields::values(&m, &mut row);
        }
    }
}

/// Every committed fuzz corpus file, and every input a fuzzer once crashed on, through its
/// target (issue 13): the fuzzers' findings stay fixed in every ordinary test run, which
/// replays them fast and fuzzes nothing. (`fuzz/` runs the fuzzers themselves; the figures
/// are in docs/reliability.md.)
#[cfg(test)]
mod corpora {
    use std::path::Path;
    fn files(dir: &Path) -> Vec<std::path::PathBuf> {
        let Ok(rd) = std::fs::read_dir(dir) else { return Vec::new() };
        let mut v: Vec<_> = rd.filter_map(|e| e.ok().map(|e| e.path())).filter(|p| p.is_file()).collect();
        v.sort();
        v
    }

    #[test]
    fn every_corpus_and_regression_input_runs_through_its_target_without_a_panic() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz");
        for (name, target) in super::TARGETS {
            let corpus = files(&root.join("corpus").join(name));
            // A target with nothing to replay would pass without testing anything.
            assert!(!corpus.is_empty(), "fuzz/corpus/{name} is empty");
            let regressions = files(&root.join("regressions").join(name));
            for f in corpus.iter().chain(&regressions) {
                let data = std::fs::read(f).unwrap();
                let r = std::panic::catch_unwind(|| target(&data));
                assert!(r.is_ok(), "{name}: {} panicked", f.display());
            }
            eprintln!("{name}: {} corpus and {} regression inputs", corpus.len(), regressions.len());
        }
    }
}
