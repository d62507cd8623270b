//! The README's figures that a test can measure, measured, so that they cannot drift from
//! the product again (issue 16): the size of the default run's recording.

use crate::common;

use crate::common::lashsim;

/// The README says "A 300 s run of the default scenario is X MB (Y MB per simulated hour)".
/// A recording of the default scenario made here must be that size within 1 % (the
/// recording's own size, not a formula: compression and chunking are in it).
#[test]
fn the_readme_recording_size_is_the_size_of_a_recording() {
    let readme = include_str!("../../README.md").replace('\n', " ");
    let after = readme.split("A 300 s run of the default scenario is ").nth(1).expect("the README's sentence");
    let mb_run: f64 = after.split(" MB").next().unwrap().trim().parse().expect("a size in MB");
    let per_hour: f64 = after
        .split('(')
        .nth(1)
        .and_then(|x| x.split(" MB per simulated hour").next())
        .and_then(|x| x.trim().parse().ok())
        .expect("a size per simulated hour");
    let path = common::tmp_in("readme", "default.mcap");
    let _ = std::fs::remove_file(&path);
    let out = lashsim().args(["simulate", "--out"]).arg(&path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let bytes = std::fs::metadata(&path).unwrap().len() as f64;
    let measured = bytes / 1e6;
    assert!((measured - mb_run).abs() <= 0.01 * mb_run, "README: {mb_run} MB; a recording: {measured:.2} MB");
    // Per simulated hour: the 300 s run's bytes per step, 360 000 steps.
    let steps = 30_001.0;
    let hour = bytes / steps * 360_000.0 / 1e6;
    assert!((hour - per_hour).abs() <= 0.01 * per_hour, "README: {per_hour} MB/h; a recording: {hour:.0} MB/h");
}

/// The README says the 3D scene "costs X MB per simulated hour, Y % of the file": the
/// difference between a recording of the default scenario with the scene and one without,
/// made here, within 2 %.
#[test]
fn the_readme_scene_cost_is_the_cost_of_the_scene() {
    let readme = include_str!("../../README.md").replace('\n', " ");
    let after = readme.split("at 10 Hz it costs ").nth(1).expect("the README's sentence on the scene's cost");
    let per_hour: f64 = after.split(" MB per simulated hour").next().unwrap().trim().parse().expect("MB per hour");
    let share: f64 = after
        .split("per simulated hour, ")
        .nth(1)
        .and_then(|x| x.split(" %").next())
        .and_then(|x| x.trim().parse().ok())
        .expect("a share of the file");
    let size = |extra: &[&str]| -> f64 {
        let path = common::tmp_in("readme", &format!("scene{}.mcap", extra.len()));
        let _ = std::fs::remove_file(&path);
        let out = lashsim().arg("simulate").args(extra).arg("--out").arg(&path).output().unwrap();
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        std::fs::metadata(&path).unwrap().len() as f64
    };
    let (with, without) = (size(&[]), size(&["--set", "output.scene=false"]));
    let hour = (with - without) / 30_001.0 * 360_000.0 / 1e6;
    assert!((hour - per_hour).abs() <= 0.02 * per_hour, "README: {per_hour} MB/h; measured {hour:.1} MB/h");
    let measured_share = 100.0 * (with - without) / with;
    assert!((measured_share - share).abs() <= 0.2, "README: {share} %; measured {measured_share:.1} %");
}
