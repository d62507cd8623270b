//! `lashsim csm`: the prescriptive Cargo Securing Manual check.

use std::io::Write;
use std::path::PathBuf;

use anyhow::{Result, anyhow};
use lashsim_csm::{CargoUnit, Check, Method, Report};
use lashsim_scenario::{PAPER_SCENARIO, PAPER_SCENARIO_NAME, Scenario};

/// Arguments of `lashsim csm`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// A scenario file or a cargo-unit file (see examples/cargo-unit.toml); the embedded paper
    /// scenario if omitted.
    pub file: Option<PathBuf>,
    /// Which calculation: the Code's advanced (§7.2) or alternative (§7.3) method, or the
    /// paper's simplified convention (Tables 2–4).
    #[arg(long, default_value = "advanced", value_parser = named::<Method>(Method::ALL.map(Method::name)))]
    pub method: Method,
    /// Check the trailer on another deck of the scenario's ship (scenario files only).
    #[arg(long)]
    pub deck: Option<String>,
    /// How the lashings' sliding factors are taken: `exact` formulae, or the Code's table to
    /// its printed two decimals, read at the nearest tabular angles (`printed`, as an
    /// approved manual computed by hand reads it, Annex 13 §7.3.4) or interpolated between
    /// them (`interpolated`). Default: the file's `tables` (`csm.tables`), else `exact`.
    #[arg(long, value_parser = named::<lashsim_csm::Tables>(lashsim_csm::Tables::ALL.map(lashsim_csm::Tables::name)))]
    pub tables: Option<lashsim_csm::Tables>,
    /// Print the tables of f, f_y and f_x that `--tables printed` reads, in the Code's layout,
    /// and exit.
    #[arg(long, conflicts_with_all = ["file", "method", "deck", "json", "check", "tables"])]
    pub print_tables: bool,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Make the verdict the exit status: 0 when every balance holds, 1 when one fails, 2 for
    /// bad input. Without it the exit status is 0 whenever the check could be made.
    #[arg(long)]
    pub check: bool,
}

/// A flag that takes one of `names`, listed in `--help` and in the error for another, parsed
/// by the value's own `FromStr` (`--method`, `--tables`).
fn named<T>(names: impl IntoIterator<Item = &'static str>) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: std::str::FromStr<Err = String> + Clone + Send + Sync + 'static,
{
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(names).try_map(|s| s.parse::<T>())
}

/// Load the unit from a scenario or cargo-unit file.
pub fn load_unit(file: Option<&std::path::Path>, deck: Option<&str>, method: Method) -> Result<CargoUnit> {
    let (text, name) = match file {
        Some(p) => (
            lashsim_scenario::bounded::read_text(p, "a cargo unit", lashsim_scenario::bounded::CONFIG_LIMIT)
                .map_err(|e| anyhow::anyhow!("{e}"))?,
            p.display().to_string(),
        ),
        None => (PAPER_SCENARIO.to_string(), PAPER_SCENARIO_NAME.to_string()),
    };
    let table: toml::Table = toml::from_str(&text).map_err(|e| anyhow!("{name}: {}", e.message().trim()))?;
    if table.contains_key("trailer") {
        let scenario = Scenario::parse(&text, &name, &[])?;
        Ok(scenario.cargo_unit(&name, deck, method)?)
    } else if table.contains_key("cargo") {
        if deck.is_some() {
            return Err(anyhow!(
                "{name}: --deck applies to scenario files; a cargo-unit file gives its [stowage] level"
            ));
        }
        lashsim_csm::parse_cargo_unit(&text).map_err(|e| anyhow!("{name}: {e}"))
    } else {
        Err(anyhow!("{name}: neither a scenario (no [trailer]) nor a cargo-unit file (no [cargo])"))
    }
}

/// Run the check and print it.
pub fn run(args: Args) -> Result<()> {
    if args.print_tables {
        let mut o = std::io::stdout().lock();
        lashsim_csm::factors::print_tables(&mut o)?;
        return Ok(o.flush()?);
    }
    let method = args.method;
    let mut unit = load_unit(args.file.as_deref(), args.deck.as_deref(), method)?;
    if let Some(t) = args.tables {
        unit.tables = t;
        lashsim_csm::validate(&unit).map_err(|e| anyhow!("{}: --tables {t}: {e}", unit.name))?;
    }
    let report = lashsim_csm::check(&unit, method).map_err(|e| anyhow!("{}: {e}", unit.name))?;
    let mut o = std::io::stdout().lock();
    if args.json {
        serde_json::to_writer_pretty(&mut o, &report)?;
        writeln!(o)?;
    } else {
        print_report(&mut o, &unit, &report)?;
    }
    drop(o);
    if args.check && !report.all_ok() {
        let failing: Vec<String> =
            report.checks.iter().filter(|c| !c.ok).map(|c| format!("{} ({})", c.check, c.side)).collect();
        return Err(super::Fails(format!("FAILS: {}", failing.join(", "))).into());
    }
    Ok(())
}

fn print_report(o: &mut impl Write, u: &CargoUnit, r: &Report) -> std::io::Result<()> {
    let clause = r.method.rules().title;
    writeln!(o, "Cargo Securing Manual check: {clause}")?;
    if r.tables != lashsim_csm::Tables::Exact {
        writeln!(o, "factors  {}", r.tables.describe())?;
    }
    writeln!(
        o,
        "unit   {}: {:.1} t, μ {:.2}, CG {:.2} m above the deck (a), {:.2} m from the tipping axis (b)",
        u.name, u.cargo.mass_t, u.cargo.friction, u.cargo.cg_height_m, u.cargo.tipping_lever_m
    )?;
    writeln!(
        o,
        "ship   L {} m, B {} m, GM {} m (B/GM {:.3}), {} kn; {} at {:.3} L{}",
        u.ship.length_m,
        u.ship.breadth_m,
        u.ship.gm_m,
        r.loads.b_over_gm,
        u.ship.speed_kn,
        u.stowage.level.name(),
        u.stowage.x_over_l,
        if u.stowage.weather_exposed { ", exposed to the weather" } else { "" }
    )?;
    writeln!(o)?;
    writeln!(o, "table look-ups (linear interpolation)")?;
    for i in &r.interpolations {
        writeln!(
            o,
            "  {:<34} at {:>8.3}: ({}, {}) .. ({}, {}) -> {:.4}",
            i.what, i.at, i.between[0].0, i.between[0].1, i.between[1].0, i.between[1].1, i.value
        )?;
    }
    let l = &r.loads;
    writeln!(o)?;
    writeln!(o, "{:<36} {:>9} {:>9} {:>9}", "accelerations, m/s²", "x", "y", "z")?;
    writeln!(o, "{:<36} {:>9.3} {:>9.3} {:>9.3}", "  basic (Table 6)", l.basic[0], l.basic[1], l.basic[2])?;
    if let Some(f) = l.length_speed_factor {
        writeln!(o, "  × length–speed factor (Table 7)    {f:>9.4} on x, y and z")?;
    }
    writeln!(
        o,
        "  × B/GM factor (Table 8)            {:>9.4} on y{}",
        l.b_gm_factor,
        if r.method.rules().accelerations == lashsim_csm::Accelerations::Paper { " and z" } else { "" }
    )?;
    writeln!(o, "{:<36} {:>9.3} {:>9.3} {:>9.3}", "  corrected", l.corrected[0], l.corrected[1], l.corrected[2])?;
    writeln!(o, "{:<36} {:>9} {:>9} {:>9}", "forces, kN", "F_x", "F_y", "F_z")?;
    writeln!(o, "{:<36} {:>9.2} {:>9.2} {:>9.2}", "  inertia m·a", l.inertia_kn[0], l.inertia_kn[1], l.inertia_kn[2])?;
    writeln!(o, "{:<36} {:>9.2} {:>9.2}", "  wind, 1 kN/m²", l.wind_kn[0], l.wind_kn[1])?;
    writeln!(o, "{:<36} {:>9.2} {:>9.2}", "  sea sloshing, 1 kN/m² up to 2 m", l.sloshing_kn[0], l.sloshing_kn[1])?;
    writeln!(o, "{:<36} {:>9.2} {:>9.2} {:>9.2}", "  total", r.forces_kn.x, r.forces_kn.y, r.forces_kn.z)?;
    writeln!(o)?;
    writeln!(
        o,
        "{:<22} {:<10} {:>10} {:>10} {:>10} {:>10} {:>10}  verdict",
        "balance", "side", "demand", "friction", "lashings", "capacity", "margin"
    )?;
    let row = |o: &mut dyn Write, c: &Check| -> std::io::Result<()> {
        writeln!(
            o,
            "{:<22} {:<10} {:>10.1} {:>10.1} {:>10.1} {:>10.1} {:>+10.1}  {} {}",
            c.check,
            c.side,
            c.demand,
            c.friction,
            c.lashing_total,
            c.capacity,
            c.margin,
            c.unit,
            if c.ok { "holds" } else { "FAILS" }
        )?;
        writeln!(o, "    {}", c.clause)?;
        for t in &c.lashings {
            let mut why = t.excluded_because.as_deref().map(|w| format!("  (not counted: {w})")).unwrap_or_default();
            if let Some(e) = &t.table {
                why = format!("  {e}{why}");
            }
            writeln!(
                o,
                "    {:<8} CS {:>7.2} × {:<3} {:>6.3} = {:>8.2}{why}",
                t.id, t.cs_kn, t.factor_name, t.factor, t.term
            )?;
        }
        Ok(())
    };
    for c in &r.checks {
        row(o, c)?;
    }
    writeln!(
        o,
        "  (transverse: the side whose lashings hold, pushed towards the other; longitudinal: the direction pushed)"
    )?;
    writeln!(o)?;
    for c in &r.rule_of_thumb {
        writeln!(
            o,
            "rule of thumb (§5)     {:<10} MSL {:>8.1} kN vs weight {:>8.1} kN: {}",
            c.side,
            c.capacity,
            c.demand,
            if c.ok { "holds" } else { "FAILS" }
        )?;
    }
    for w in &r.warnings {
        writeln!(o, "warning: {w}")?;
    }
    for n in &r.notes {
        writeln!(o, "note: {n}")?;
    }
    writeln!(o, "\n{}", if r.all_ok() { "every balance holds" } else { "at least one balance FAILS" })?;
    Ok(())
}
