//! `lashsim layout`: a Foxglove layout for a run, a recording's or a live one's. Foxglove
//! names a panel's data by topic, and a run's topics carry its id (`lashsim/<run>/...`), so a
//! layout is made for its run: the 3D scene, roll and pitch, every lashing's tension (each
//! labelled with its MSL) and utilisation (1 = the MSL), the support reactions, and the run's
//! events. `docs/foxglove-layout.json` is the one for the sample recording (run `sample`).

use std::path::PathBuf;

use anyhow::{Result, bail};
use serde_json::{Value, json};

/// Arguments of `lashsim layout`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A recording: the layout of its run.
    pub file: Option<PathBuf>,
    /// A live run: the layout of this run id.
    #[arg(long, conflicts_with = "file")]
    pub run: Option<String>,
}

/// What a layout names: the run and its lashings and supports.
#[derive(Debug, Clone)]
pub struct RunNames {
    /// Run id.
    pub run: String,
    /// Lashing ids and MSLs (N), in message order.
    pub lashings: Vec<(String, f64)>,
    /// Support names, in message order.
    pub supports: Vec<String>,
}

impl RunNames {
    /// From a trailer model.
    pub fn of(run: &str, model: &lashsim_model::TrailerModel) -> Self {
        let p = model.params();
        Self {
            run: run.to_string(),
            lashings: p.lashings.iter().map(|l| (l.id.clone(), l.msl)).collect(),
            supports: p.supports.iter().map(|s| s.name.clone()).collect(),
        }
    }

    /// From a run description.
    pub fn from_description(d: &lashsim_messages::RunDescriptionMsg) -> Self {
        use lashsim_messages::def::text;
        Self {
            run: text(&d.run_id).to_string(),
            lashings: d.lashings[..d.n_lashings as usize].iter().map(|l| (text(&l.id).to_string(), l.msl)).collect(),
            supports: d.supports[..d.n_supports as usize].iter().map(|s| text(&s.name).to_string()).collect(),
        }
    }
}

/// A message path on a run's topic: Foxglove takes a topic with characters outside `[A-Za-z0-9_/]`
/// (a run id's `-`) in double quotes.
fn path(run: &str, topic: &str, field: &str) -> String {
    format!("\"lashsim/{run}/{topic}\".{field}")
}

fn series(value: String, label: String) -> Value {
    json!({ "value": value, "enabled": true, "timestampMethod": "receiveTime", "label": label })
}

fn plot(title: &str, paths: Vec<Value>, extra: Value) -> Value {
    let mut p = json!({
        "title": title,
        "paths": paths,
        "showXAxisLabels": true,
        "showYAxisLabels": true,
        "showLegend": true,
        "legendDisplay": "floating",
        "isSynced": true,
        "xAxisVal": "timestamp",
        "sidebarDimension": 240
    });
    if let (Some(p), Some(e)) = (p.as_object_mut(), extra.as_object()) {
        p.extend(e.clone());
    }
    p
}

/// The layout of a run.
pub fn layout(n: &RunNames) -> Value {
    let run = &n.run;
    let scene = |t: &str| format!("lashsim/{run}/{t}");
    let three_d = json!({
        "cameraState": {
            "perspective": true, "distance": 28.0, "phi": 62.0, "thetaOffset": 35.0,
            "targetOffset": [5.0, 0.0, 0.0], "target": [0.0, 0.0, 0.0], "targetOrientation": [0.0, 0.0, 0.0, 1.0],
            "fovy": 45.0, "near": 0.5, "far": 5000.0
        },
        "followMode": "follow-none",
        "followTf": lashsim_recording::scene::WORLD,
        "scene": { "enableStats": false, "backgroundColor": "#1c2330", "labelScaleFactor": 1.0 },
        "transforms": { "showLabel": false, "axisScale": 0.6 },
        "topics": {
            scene(lashsim_recording::scene::ENTITIES_TOPIC): { "visible": true },
            scene(lashsim_recording::scene::TRANSFORMS_TOPIC): { "visible": true }
        },
        "layers": {
            "grid": {
                "layerId": "foxglove.Grid", "visible": true, "frameLocked": true,
                "frameId": lashsim_recording::scene::WORLD, "size": 60, "divisions": 30, "lineWidth": 1,
                "color": "#248eff40", "position": [0, 0, -8], "rotation": [0, 0, 0]
            }
        },
        "publish": { "type": "point" },
        "imageMode": {}
    });
    let motion = plot(
        "Ship roll and pitch, rad",
        vec![
            series(path(run, "ship/motion", "disp[3]"), "roll, rad".into()),
            series(path(run, "ship/motion", "disp[4]"), "pitch, rad".into()),
        ],
        json!({}),
    );
    let tensions = plot(
        "Lashing tension, N (MSL in each label)",
        n.lashings
            .iter()
            .enumerate()
            .map(|(i, (id, msl))| {
                series(
                    path(run, "trailer/lashings", &format!("lashings[{i}].tension")),
                    format!("{id} (MSL {:.1} kN)", msl / 1e3),
                )
            })
            .collect(),
        json!({ "minYValue": 0.0 }),
    );
    let utilisation = plot(
        "Lashing utilisation T / MSL (top of the axis: the MSL)",
        n.lashings
            .iter()
            .enumerate()
            .map(|(i, (id, _))| {
                series(path(run, "trailer/lashings", &format!("lashings[{i}].utilisation")), id.clone())
            })
            .collect(),
        json!({ "minYValue": 0.0, "maxYValue": 1.0 }),
    );
    let supports = plot(
        "Support reactions, N",
        n.supports
            .iter()
            .enumerate()
            .flat_map(|(i, s)| {
                [("port_normal", "port"), ("starboard_normal", "starboard")].map(|(f, side)| {
                    series(path(run, "trailer/supports", &format!("supports[{i}].{f}")), format!("{s} {side}"))
                })
            })
            .collect(),
        json!({ "minYValue": 0.0 }),
    );
    let events = json!({
        "topicPath": format!("\"lashsim/{run}/{}\"", lashsim_messages::EVENTS_TOPIC),
        "diffEnabled": false, "diffMethod": "custom", "diffTopicPath": "", "showFullMessageForDiff": false,
        "expansion": "all"
    });
    json!({
        "configById": {
            "3D!lashsim": three_d,
            "Plot!motion": motion,
            "Plot!tension": tensions,
            "Plot!utilisation": utilisation,
            "Plot!supports": supports,
            "RawMessages!events": events
        },
        "globalVariables": {},
        "userNodes": {},
        "playbackConfig": { "speed": 1.0 },
        "layout": {
            "direction": "row",
            "splitPercentage": 50,
            "first": {
                "direction": "column",
                "splitPercentage": 70,
                "first": "3D!lashsim",
                "second": "Plot!motion"
            },
            "second": {
                "direction": "column",
                "splitPercentage": 75,
                "first": {
                    "direction": "column",
                    "first": { "direction": "column", "first": "Plot!tension", "second": "Plot!utilisation" },
                    "second": "Plot!supports",
                    "splitPercentage": 67
                },
                "second": "RawMessages!events"
            }
        }
    })
}

/// `lashsim layout`.
pub fn run(args: Args) -> Result<()> {
    let names = match (&args.file, &args.run) {
        (Some(f), _) => {
            let rec = lashsim_recording::read::Recording::open(f)?;
            let Some(run) = rec.run_id().map(String::from) else {
                bail!("{}: no run id recorded (not a lashsim recording?)", f.display())
            };
            match rec.scenario().and_then(|s| lashsim_model::TrailerModel::new(s.trailer_params()).ok()) {
                Some(model) => RunNames::of(&run, &model),
                None => {
                    bail!("{}: no readable scenario recorded: the layout names its lashings and supports", f.display())
                }
            }
        }
        (None, Some(run)) => {
            use iceoryx2::prelude::*;
            let node = lashsim_bus::make_node::<ipc::Service>("lashsim-layout")?;
            match lashsim_bus::read_description(&node, run, std::time::Duration::from_secs(2)) {
                Some(d) => RunNames::from_description(&d),
                None => bail!("run `{run}` publishes no description (is it live? `lashsim list`)"),
            }
        }
        (None, None) => bail!("name a recording (lashsim layout FILE.mcap) or a live run (lashsim layout --run ID)"),
    };
    let mut o = std::io::stdout().lock();
    serde_json::to_writer_pretty(&mut o, &layout(&names))?;
    std::io::Write::write_all(&mut o, b"\n")?;
    Ok(())
}
