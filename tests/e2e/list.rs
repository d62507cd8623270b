//! `lashsim list` (issue 15): a live run with its three nodes, its services and its rate, and
//! the stale remains of one whose processes were all killed with SIGKILL.

use crate::common;

use crate::common::{Launch, lashsim};
use serde_json::Value;

fn list(run: &str) -> Option<Value> {
    let out = lashsim().args(["list", "--json", "--rate-window", "1"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    v.as_array().unwrap().iter().find(|r| r["run"] == run).cloned()
}

#[test]
fn list_shows_a_live_run_and_the_stale_remains_of_a_killed_one() {
    let _bus = common::serial();
    let run = format!("list-{}", std::process::id());
    let out = common::tmp_in("list", "run.mcap");
    let _ = std::fs::remove_file(&out);
    // Held at step 200 (and killed when the test ends, also when it fails half-way).
    let held = Launch::held(&run, "120", &out, 200, None, &[]);

    let r = list(&run).expect("the live run is listed");
    assert_eq!(r["state"], "live", "{r:#}");
    let mut names: Vec<&str> = r["nodes"].as_array().unwrap().iter().map(|n| n["name"].as_str().unwrap()).collect();
    names.dedup();
    for node in ["lashsim-ship-motion", "lashsim-trailer-dynamics", "lashsim-recorder"] {
        assert!(names.contains(&node), "{node} missing from {names:?}");
    }
    assert!(r["nodes"].as_array().unwrap().iter().all(|n| n["state"] == "alive" && n["pid"].as_i64().unwrap() > 0));
    let service = |topic: &str| {
        r["services"].as_array().unwrap().iter().find(|s| s["name"] == format!("lashsim/{run}/{topic}")).cloned()
    };
    // The reliable channels: one publisher each; the trailer node and the recorder on the
    // ship's motion, the recorder on each trailer output. And their live copies.
    let ship = service("ship/motion").expect("ship/motion");
    assert_eq!((ship["publishers"].as_u64(), ship["subscribers"].as_u64()), (Some(1), Some(2)), "{ship:#}");
    for topic in ["trailer/state", "trailer/lashings", "trailer/supports"] {
        let s = service(topic).unwrap_or_else(|| panic!("{topic}"));
        assert_eq!((s["publishers"].as_u64(), s["subscribers"].as_u64()), (Some(1), Some(1)), "{s:#}");
        assert!(service(&format!("live/{topic}")).is_some(), "live/{topic}");
    }
    // Held, the run publishes nothing over the rate window: 0 steps and 0 simulated seconds
    // per wall second, whatever the host's speed. (The rate of a running run is a figure:
    // `cargo bench --bench cosim` measures it.)
    assert_eq!((r["steps_per_s"].as_f64(), r["realtime_factor"].as_f64()), (Some(0.0), Some(0.0)), "{r:#}");

    // Every process of the run killed at once, the launcher too, so that nobody cleans up.
    let pids = std::process::Command::new("pgrep").args(["-f", &format!("run {run}")]).output().unwrap();
    let pids: Vec<String> = String::from_utf8_lossy(&pids.stdout).split_whitespace().map(String::from).collect();
    assert!(pids.len() >= 4, "launcher and three nodes: {pids:?}");
    std::process::Command::new("kill").arg("-KILL").args(&pids).status().unwrap();
    let _ = held.finish();
    common::none_left(&format!("run {run}"));

    let r = list(&run).expect("the killed run's remains are listed");
    assert_eq!(r["state"], "stale", "{r:#}");
    assert!(r["nodes"].as_array().unwrap().iter().all(|n| n["state"] == "dead"), "{r:#}");
    // The cleanup `launch` does at its start removes them.
    lashsim_bus::clean_dead_nodes();
    let left = list(&run);
    assert!(left.is_none(), "still listed after the cleanup: {left:#?}");
}
