//! Every committed fuzz corpus file, and every input a fuzzer once crashed on, through its
//! target (issue 13): the fuzzers' findings stay fixed in every ordinary test run, which
//! replays them fast and fuzzes nothing. (`fuzz/` runs the fuzzers themselves; the figures
//! are in docs/reliability.md.)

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
    for (name, target) in lashsim::fuzzing::TARGETS {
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
