//! Property test (issue 6): lashsim's recording reader — the one `info`, `export`, `plot`
//! and `replay` use — over random truncations and byte flips of a real recording. It may
//! warn and it may read less, but it never panics, and what it does return decodes or is
//! refused with an error.

use std::ops::ControlFlow;
use std::sync::OnceLock;

use proptest::prelude::*;

fn recording() -> &'static [u8] {
    static BYTES: OnceLock<Vec<u8>> = OnceLock::new();
    BYTES.get_or_init(|| simulate("3"))
}

fn simulate(duration: &str) -> Vec<u8> {
    {
        let path = std::env::temp_dir().join(format!("lashsim-damage-{}-{duration}.mcap", std::process::id()));
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_lashsim"))
            .args(["simulate", "--duration", duration, "--out"])
            .arg(&path)
            .output()
            .unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let b = std::fs::read(&path).unwrap();
        let _ = std::fs::remove_file(&path);
        b
    }
}

fn read_all(bytes: &[u8], tag: &str) -> (usize, usize) {
    let path = std::env::temp_dir().join(format!("lashsim-damage-{}-{tag}.mcap", std::process::id()));
    std::fs::write(&path, bytes).unwrap();
    let (mut ok, mut refused) = (0, 0);
    if let Ok(rec) = lashsim_recording::read::Recording::open(&path) {
        let _ = rec.indexed_channels();
        let _ = lashsim::fields::Labels::new(rec.scenario().as_ref(), rec.lashing_ids());
        let _ = rec.for_each(0, u64::MAX, |m| {
            match m.decode() {
                Some(Ok(d)) => {
                    let mut v = Vec::new();
                    lashsim::fields::values(&d, &mut v);
                    let _ = lashsim::fields::header(&d, &lashsim::fields::Labels::default());
                    ok += 1;
                }
                Some(Err(_)) => refused += 1,
                None => {}
            }
            Ok(ControlFlow::Continue(()))
        });
    }
    let _ = std::fs::remove_file(&path);
    (ok, refused)
}

#[test]
fn the_whole_recording_reads_completely() {
    let (ok, refused) = read_all(recording(), "whole");
    assert_eq!((ok, refused), (4 * 301, 0));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn truncation_never_panics(cut in 0.0f64..1.0) {
        let b = recording();
        let n = (cut * b.len() as f64) as usize;
        let (ok, _) = read_all(&b[..n], "cut");
        prop_assert!(ok <= 4 * 301);
    }

    #[test]
    fn byte_flips_never_panic(flips in proptest::collection::vec((0.0f64..1.0, 0u8..8), 1..8)) {
        let mut b = recording().to_vec();
        for (at, bit) in flips {
            let i = ((at * b.len() as f64) as usize).min(b.len() - 1);
            b[i] ^= 1 << bit;
        }
        let _ = read_all(&b, "flip");
    }
}

/// `--from` seeks with the chunk index: with the first chunks destroyed, a read that starts
/// later never touches them (no warning), while a read from the start reports them.
#[test]
fn a_late_start_does_not_read_the_early_chunks() {
    // 12 s: three chunks of 500 steps and a last one.
    let mut b = simulate("12");
    // Just after the header, metadata and attachment: inside the first chunk.
    let first = lashsim_chunk_offset(&b);
    for x in &mut b[first + 40..first + 240] {
        *x = 0x5a;
    }
    let path = std::env::temp_dir().join(format!("lashsim-damage-{}-early.mcap", std::process::id()));
    std::fs::write(&path, &b).unwrap();
    let rec = lashsim_recording::read::Recording::open(&path).unwrap();
    assert!(rec.indexed(), "the summary is intact");
    let (mut late, mut scenes) = (0, 0);
    let w = rec
        .for_each(10_000_000_000, u64::MAX, |m| {
            if m.topic.contains("/scene/") {
                scenes += 1
            } else {
                late += 1
            }
            Ok(ControlFlow::Continue(()))
        })
        .unwrap();
    assert!(w.is_empty(), "{w:?}");
    assert_eq!(late, 4 * 201, "steps 1000 to 1200");
    assert_eq!(scenes, 2 * 21, "a scene every tenth step, 1000 to 1200");
    let w = rec.for_each(0, u64::MAX, |_| Ok(ControlFlow::Continue(()))).unwrap();
    assert!(w.iter().any(|w| w.contains("chunk at byte")), "{w:?}");
    let _ = std::fs::remove_file(&path);
}

fn lashsim_chunk_offset(b: &[u8]) -> usize {
    let s = mcap::Summary::read(b).unwrap().unwrap();
    s.chunk_indexes.iter().map(|c| c.chunk_start_offset).min().unwrap() as usize
}
