//! The `lashsim` command line at the process boundary.

use crate::common;

use crate::common::lashsim;

fn tmp(name: &str) -> std::path::PathBuf {
    common::tmp_in("cli", name)
}

#[test]
fn simulate_writes_a_summary_json() {
    let path = tmp("summary.json");
    let out = lashsim().args(["simulate", "--duration", "2", "--summary-json"]).arg(&path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("L1") && stdout.contains("trestle"), "{stdout}");
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    assert_eq!(v["duration_s"].as_f64(), Some(2.0));
    assert_eq!(v["steps"].as_u64(), Some(200));
    let lashings = v["lashings"].as_array().unwrap();
    assert_eq!(lashings.len(), 8);
    for l in lashings {
        for k in ["peak", "mean", "final"] {
            assert!(l["tension_kn"][k].as_f64().unwrap() >= 0.0);
        }
        assert!((l["msl_kn"].as_f64().unwrap() - 98.1).abs() < 1e-9);
        assert!(["port", "starboard"].contains(&l["side"].as_str().unwrap()));
    }
    assert_eq!(lashings[0]["id"], "L1");
    let supports = v["supports"].as_array().unwrap();
    assert_eq!(supports.len(), 2);
    // The two supports carry the 30 t trailer: their mean reactions add up to about its weight
    // (the lashings add a little downward pull and the ship's heave is zero).
    let total: f64 = supports.iter().map(|s| s["reaction_kn"]["mean"].as_f64().unwrap()).sum();
    assert!(total > 0.95 * 30.0 * 9.81 && total < 1.2 * 30.0 * 9.81, "{total}");
}

#[test]
fn no_arguments_launches_the_default_co_simulation() {
    let _bus = common::shared();
    let dir = tmp("no-args");
    std::fs::create_dir_all(&dir).unwrap();
    let out = lashsim().current_dir(&dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("complete: 30000 steps (300.0 s simulated)"), "{err}");
    let files: Vec<_> = std::fs::read_dir(dir.join("recordings")).unwrap().collect();
    assert_eq!(files.len(), 1);
    let name = files[0].as_ref().unwrap().file_name().into_string().unwrap();
    assert!(name.starts_with("paper-0.9L-main-deck-run-") && name.ends_with(".mcap"), "{name}");
}

#[test]
fn scenario_prints_the_embedded_default() {
    let out = lashsim().arg("scenario").output().unwrap();
    assert!(out.status.success());
    let shipped = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml")).unwrap();
    assert_eq!(String::from_utf8(out.stdout).unwrap(), shipped);
}

#[test]
fn set_overrides_a_field() {
    let path = tmp("set.json");
    let out = lashsim()
        .args(["simulate", "--duration", "1", "--set", "lashings[0].pretension_kn=20", "--summary-json"])
        .arg(&path)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(&path).unwrap()).unwrap();
    // With the ship still at the start, L1 begins at its pretension of 20 kN.
    assert!(v["lashings"][0]["tension_kn"]["peak"].as_f64().unwrap() >= 20.0 - 1e-6);
}

#[test]
fn bad_input_is_a_clear_error_not_a_panic() {
    let missing = lashsim().args(["simulate", "no-such-file.toml"]).output().unwrap();
    assert!(!missing.status.success());
    let err = String::from_utf8_lossy(&missing.stderr);
    assert!(err.contains("no-such-file.toml") && err.contains("cannot read"), "{err}");

    let bad = tmp("bad.toml");
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml")).unwrap();
    std::fs::write(&bad, text.replacen("mass_t = 2.5", "mass_t = 0", 1)).unwrap();
    let out = lashsim().arg("simulate").arg(&bad).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("bad.toml:") && err.contains("trailer.sections[1].mass_t") && err.contains("must be positive"),
        "{err}"
    );
    assert!(!err.contains("panicked"), "{err}");

    let out = lashsim().args(["simulate", "--summary-json", "/nonexistent-dir/x.json"]).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot write the summary"));
}

#[test]
fn a_trailer_that_breaks_loose_stops_with_the_time_and_coordinate() {
    // No lashings, little friction and a 15° heel: the trailer slides off to starboard.
    let loose = |extra: &[&str]| {
        lashsim()
            .args([
                "simulate",
                "--duration",
                "60",
                "--set",
                "lashings=[]",
                "--set",
                "motion={ static = { heel_deg = 15.0, ramp_s = 2.0 } }",
            ])
            .args([
                "--set",
                "trailer.supports[0].friction_coefficient=0.05",
                "--set",
                "trailer.supports[1].friction_coefficient=0.05",
            ])
            .args(extra)
            .output()
            .unwrap()
    };
    // By default the cargo counts as lost once it has moved 0.2 m: the run stops there, and
    // says so in its verdict.
    let out = loose(&["--check"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(out.status.code(), Some(1), "{stdout}");
    assert!(stdout.contains("the cargo was lost at"), "{stdout}");
    assert!(stdout.contains("FAILS: msl criterion, cargo lost: it moved 0.2"), "{stdout}");
    // With the cargo's limit at the runaway limit, the runaway check stops it, as an error.
    let out = loose(&["--set", "verdict.max_displacement_m=1.0"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("ran away at t ="), "{err}");
    assert!(err.contains("chassis y"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn csm_json_has_forces_and_checks() {
    let out = lashsim().args(["csm", "--method", "paper", "--json"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    for k in ["x", "y", "z"] {
        assert!(v["forces_kn"][k].as_f64().is_some());
    }
    assert!((v["forces_kn"]["y"].as_f64().unwrap() - 237.18).abs() < 1e-9);
    let checks = v["checks"].as_array().unwrap();
    assert_eq!(checks.len(), 6);
    for c in checks {
        for k in ["check", "side", "unit"] {
            assert!(c[k].is_string(), "{k}");
        }
        for k in ["demand", "capacity"] {
            assert!(c[k].is_f64(), "{k}");
        }
        assert!(c["ok"].is_boolean());
        assert!(!c["lashings"].as_array().unwrap().is_empty());
    }
}

#[test]
fn csm_reads_cargo_unit_files_and_refuses_bad_arguments() {
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cargo-unit.toml");
    let out = lashsim().args(["csm", example, "--method", "alternative"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains("Annex 13 §7.3"));
    let out = lashsim().args(["csm", example, "--deck", "main"]).output().unwrap();
    assert!(!out.status.success());
    let out = lashsim().args(["csm", "--deck", "poop"]).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("no deck named `poop`") && !err.contains("panicked"), "{err}");
}

/// Issue 14: `--tables printed` reads each factor from the Code's table and says which entry;
/// `--print-tables` prints the table it reads, whose μ = 0.3 row of f is, by hand,
/// 0.3·sin α + cos α to two decimals (e.g. α 40°: 0.192836 + 0.766044 = 0.958880, 0.96); a
/// way that is not one, a friction the tables lack and the paper's convention are refused.
#[test]
fn csm_reads_the_codes_printed_tables_on_request() {
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/cargo-unit.toml");
    let out = lashsim().args(["csm", example, "--tables", "printed"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("nearest tabular α and β (Annex 13 §7.3.4)"), "{text}");
    assert!(text.contains("table f at μ 0.3, α 30°") && text.contains("α 35° read at 40°, half-way"), "{text}");
    let json = lashsim().args(["csm", example, "--tables", "interpolated", "--json"]).output().unwrap();
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    assert_eq!(v["tables"], "interpolated");

    let out = lashsim().args(["csm", "--print-tables"]).output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8_lossy(&out.stdout);
    let row = text.lines().find(|l| l.trim_start().starts_with("0.3 ")).unwrap();
    assert_eq!(
        row.split_whitespace().collect::<Vec<_>>(),
        ["0.3", "0.72", "0.84", "0.93", "1.00", "1.04", "1.04", "1.02", "0.96", "0.87", "0.76", "0.62", "0.47", "0.30"],
        "{row}"
    );

    let odd = tmp("odd-friction.toml");
    let text = std::fs::read_to_string(example).unwrap();
    std::fs::write(&odd, text.replacen("friction_coefficient = 0.3", "friction_coefficient = 0.35", 1)).unwrap();
    let odd = odd.display().to_string();
    for (args, says) in [
        (vec!["csm", "--tables", "rounded"], "rounded"),
        (vec!["csm", "--tables", "printed", "--method", "paper"], "paper's convention"),
        (vec!["csm", &odd, "--tables", "printed"], "--tables printed: `cargo.friction_coefficient`"),
        (vec!["csm", "--print-tables", "--method", "paper"], "cannot be used with"),
    ] {
        let out = lashsim().args(&args).output().unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success() && err.contains(says) && !err.contains("panicked"), "{args:?}: {err}");
    }
}

#[test]
fn motion_writes_csv_and_a_figure_and_the_csv_replays() {
    let csv = tmp("motion.csv");
    let png = tmp("motion.png");
    let out =
        lashsim().args(["motion", "--duration", "30", "--csv"]).arg(&csv).arg("--plot").arg(&png).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(stdout.contains("encounter period 9.25"), "{stdout}");
    let bytes = std::fs::read(&png).unwrap();
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n");
    assert!(bytes.len() > 20_000, "the figure has content");
    // The CSV is the replay format: a scenario can sail it.
    let text = std::fs::read_to_string(&csv).unwrap();
    assert_eq!(text.lines().count(), 3002);
    let replay = lashsim_seakeeping::Replay::parse(&text, "motion.csv").unwrap();
    assert_eq!(replay.span(), (0.0, 30.0));
    let scenario = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/paper.toml")).unwrap();
    let start = scenario.find("[motion.regular-wave]").unwrap();
    let end = scenario[start..].find("\n\n").unwrap() + start;
    let replayed = format!("{}[motion.csv]\nfile = \"motion.csv\"\n{}", &scenario[..start], &scenario[end..]);
    let path = tmp("replayed.toml");
    std::fs::write(&path, replayed).unwrap();
    let out = lashsim().args(["simulate", "--duration", "30"]).arg(&path).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = lashsim().args(["simulate", "--duration", "31"]).arg(&path).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("covers only 30.000 s"));
}

/// Issue 15: one ship-motion CSV dialect. `lashsim export` of a recording and `lashsim motion
/// --csv` of the same scenario write the same header, and the same bytes for the same samples;
/// every number reads back to the very `f64` recorded (shortest round-trip text, exponent form
/// for the tiny ones instead of long plain decimals); and the exported file replays through
/// `[motion.csv]` as it is, its samples coming back unchanged.
#[test]
fn export_and_motion_write_one_ship_motion_dialect_that_replays() {
    let rec = tmp("dialect.mcap");
    let _ = std::fs::remove_file(&rec);
    let out = lashsim().args(["simulate", "--duration", "5", "--out"]).arg(&rec).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let dir = tmp("dialect-csv");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(lashsim().arg("export").arg(&rec).arg("--csv").arg(&dir).output().unwrap().status.success());
    let exported = std::fs::read_to_string(dir.join("ship_motion.csv")).unwrap();
    let motion_csv = tmp("dialect-motion.csv");
    let _ = std::fs::remove_file(&motion_csv);
    assert!(lashsim().args(["motion", "--duration", "5", "--csv"]).arg(&motion_csv).output().unwrap().status.success());
    let written = std::fs::read_to_string(&motion_csv).unwrap();
    assert_eq!(exported.lines().next(), written.lines().next(), "one header");
    assert_eq!(exported, written, "the same samples, the same bytes");

    // Every number is the recorded f64, bit for bit, and none is a long run of zeros.
    let recording = lashsim_recording::read::Recording::open(&rec).unwrap();
    let mut recorded = Vec::new();
    recording
        .for_each(0, u64::MAX, |m| {
            if let Some(Ok(lashsim_messages::AnyMsg::Ship(s))) = m.decode() {
                recorded.push(s);
            }
            Ok(std::ops::ControlFlow::Continue(()))
        })
        .unwrap();
    assert_eq!(recorded.len(), 501);
    for (line, s) in exported.lines().skip(1).zip(&recorded) {
        assert!(!line.contains("0.0000"), "{line}");
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let want: Vec<f64> = [s.step as f64, s.t]
            .into_iter()
            .chain(s.disp)
            .chain(s.vel)
            .chain(s.acc)
            .chain([s.wave_elevation])
            .collect();
        assert_eq!(
            v.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
            want.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
        );
    }
    // Replayed, the samples come back: the spline passes through its knots, and the file
    // gives every rate and acceleration.
    let replay = lashsim_seakeeping::Replay::parse(&exported, "ship_motion.csv").unwrap();
    for s in recorded.iter().step_by(50) {
        let m = replay.sample(s.t);
        for i in 0..6 {
            for (got, want) in [(m.disp[i], s.disp[i]), (m.vel[i], s.vel[i]), (m.acc[i], s.acc[i])] {
                assert!((got - want).abs() <= 1e-12 * (1.0 + want.abs()), "t {}: {got} vs {want}", s.t);
            }
        }
    }
}

/// `motion --csv -` writes the CSV to standard output (the summary to standard error), as a
/// user piping it expects; it once wrote a file named `-`.
#[test]
fn motion_csv_dash_is_standard_output() {
    let dir = tmp("dash");
    std::fs::create_dir_all(&dir).unwrap();
    let out = lashsim().current_dir(&dir).args(["motion", "--csv", "-", "--duration", "2"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 202);
    assert_eq!(lashsim_seakeeping::Replay::parse(&text, "stdout").unwrap().span(), (0.0, 2.0));
    assert!(String::from_utf8_lossy(&out.stderr).contains("encounter period 9.254 s"));
    assert!(!dir.join("-").exists());
}
