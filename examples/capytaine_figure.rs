//! Draws the built-in ship response beside Capytaine's, mode by mode, against λ/L:
//! `docs/figures/capytaine-<heading>.png`. Run with
//! `cargo run --release --example capytaine_figure`; `docs/ship-motion.md` shows the figures
//! and `src/capytaine.rs` holds the same numbers to their tolerances.

use std::path::Path;

use lashsim::capytaine::{Row, compare};
use lashsim::plot::{Panel, Series, line_panels};

fn main() -> anyhow::Result<()> {
    let rows = compare();
    let out = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/figures");
    std::fs::create_dir_all(&out)?;
    let units = [("heave", "m²"), ("pitch", "m³"), ("sway", "m²"), ("roll", "m³"), ("sway RAO", "m/m")];
    for beta in [90.0, 135.0, 180.0] {
        let curve = |mode: &str, pick: fn(&Row) -> f64| -> Vec<(f64, f64)> {
            rows.iter().filter(|r| r.mode == mode && r.beta == beta).map(|r| (r.lambda_over_l, pick(r))).collect()
        };
        let mut data = Vec::new();
        for (mode, unit) in units {
            let (b, c) = (curve(mode, |r| r.builtin), curve(mode, |r| r.capytaine));
            if c.iter().any(|p| p.1 > 1e-6) {
                data.push((mode, unit, b, c));
            }
        }
        let panels: Vec<Panel> = data
            .iter()
            .map(|(mode, unit, b, c)| Panel {
                title: format!("{mode}, WAMIT β = {beta}° (lashsim μ = {}°), zero speed", (360.0 - beta) % 360.0),
                x_label: "wavelength / ship length".into(),
                y_label: if *mode == "sway RAO" {
                    "m per m of wave amplitude".into()
                } else {
                    format!("force / ρg per m of wave, {unit}")
                },
                series: vec![
                    Series { label: "built-in model".into(), points: b },
                    Series { label: "Capytaine".into(), points: c },
                ],
                hlines: Vec::new(),
                vlines: Vec::new(),
            })
            .collect();
        let path = out.join(format!("capytaine-beta-{beta:.0}.png"));
        line_panels(&path, &panels)?;
        println!("{}", path.display());
    }
    Ok(())
}
