//! The lashsim scenario file.
//!
//! One TOML file describes a run: the ship, the trailer with its supports and lashings,
//! where it stands, where the ship's motion comes from, and how to integrate and write it.
//! [`Scenario::parse`] refuses bad input with the file, the line and the field and the
//! reason; [`Scenario::build`] turns a valid scenario into a [`lashsim_model::TrailerModel`]
//! and checks that the step suits the stiffest spring.
#![warn(missing_docs)]

pub mod bounded;
mod convert;
mod csm;
mod locate;
mod overrides;
mod schema;
pub mod summary;
mod validate;
pub use validate::{DECK_POINT_MAX_HEIGHT_M, LASHING_MAX_LENGTH_M, MAX_NAME_BYTES, MAX_SUBSTEPS, MAX_TOTAL_SUBSTEPS};

pub use convert::{Built, StatisticsWindow};
pub use schema::*;

use std::fmt;

/// The paper's case (Tables 1 and 5, 0.9 L, main deck), embedded as the default scenario.
pub const PAPER_SCENARIO: &str = include_str!("../../../scenarios/paper.toml");
/// The name used for the embedded scenario in messages.
pub const PAPER_SCENARIO_NAME: &str = "<embedded paper scenario>";

/// A refused scenario: where, which field, and why.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub struct ScenarioError {
    /// The file (or `<embedded paper scenario>`).
    pub file: String,
    /// 1-based line and column, where known.
    pub position: Option<(usize, usize)>,
    /// Dotted path of the field, where known, e.g. `trailer.sections[2].mass_t`.
    pub field: Option<String>,
    /// What is wrong.
    pub reason: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.file)?;
        if let Some((line, col)) = self.position {
            write!(f, ":{line}:{col}")?;
        }
        write!(f, ": ")?;
        if let Some(field) = &self.field {
            write!(f, "`{field}`: ")?;
        }
        write!(f, "{}", self.reason)
    }
}

impl Scenario {
    /// The embedded paper scenario.
    pub fn paper() -> Self {
        Self::parse(PAPER_SCENARIO, PAPER_SCENARIO_NAME, &[]).expect("the embedded scenario is valid")
    }

    /// Parse and validate scenario text. `overrides` are `FIELD=VALUE` pairs (dotted paths,
    /// `lashings[0].pretension_kn=10`) applied before validation, as `--set` does.
    pub fn parse(text: &str, file: &str, overrides: &[String]) -> Result<Self, ScenarioError> {
        let err = |position, field, reason| ScenarioError { file: file.to_string(), position, field, reason };
        let mut scenario: Scenario = toml::from_str(text).map_err(|e| {
            let position = e.span().map(|s| locate::line_col(text, s.start));
            err(position, None, e.message().trim().to_string())
        })?;
        let mut overridden = Vec::new();
        if !overrides.is_empty() {
            let mut table: toml::Table = toml::from_str(text).map_err(|e| err(None, None, e.message().to_string()))?;
            for o in overrides {
                let path = overrides::apply(&mut table, o)
                    .map_err(|reason| err(None, None, format!("--set {o}: {reason}")))?;
                overridden.push(path);
            }
            scenario = toml::Value::Table(table).try_into().map_err(|e: toml::de::Error| {
                // Name the override that broke it: the first that, applied alone, does.
                let culprit = overrides.iter().zip(&overridden).find(|(o, _)| {
                    let Ok(mut t) = toml::from_str::<toml::Table>(text) else { return false };
                    overrides::apply(&mut t, o).is_ok() && toml::Value::Table(t).try_into::<Scenario>().is_err()
                });
                match culprit {
                    Some((o, path)) => err(None, Some(path.clone()), format!("--set {o}: {}", e.message().trim())),
                    None => err(None, None, format!("after --set: {}", e.message().trim())),
                }
            })?;
        }
        if let Err(v) = validate::check(&scenario) {
            let from_set = overridden.iter().any(|p| v.path.starts_with(p.as_str()) || p.starts_with(v.path.as_str()));
            let position = if from_set { None } else { locate::find(text, &v.path) };
            let reason = if from_set { format!("{} (set by --set)", v.reason) } else { v.reason };
            return Err(err(position, Some(v.path), reason));
        }
        Ok(scenario)
    }

    /// Read, parse and validate a scenario file.
    pub fn load(path: &std::path::Path, overrides: &[String]) -> Result<Self, ScenarioError> {
        let file = path.display().to_string();
        let text = bounded::read_text(path, "the scenario", bounded::CONFIG_LIMIT).map_err(|e| ScenarioError {
            file: file.clone(),
            position: None,
            field: None,
            reason: e.strip_prefix(&format!("{file}: ")).unwrap_or(&e).to_string(),
        })?;
        let mut s = Self::parse(&text, &file, overrides)?;
        s.base_dir = path.parent().map(|p| p.to_path_buf());
        Ok(s)
    }

    /// The scenario as TOML text (for `lashsim scenario` and for recordings).
    pub fn to_toml(&self) -> String {
        toml::to_string(self).expect("a scenario always serialises")
    }
}

/// A number for a message ([`lashsim_seakeeping::num`], defined in the lowest crate that
/// prints one, so that the motion CSV's messages use it too).
pub use lashsim_seakeeping::num;

/// A name that becomes part of a file name (a scenario's, a sweep's): letters, digits, `.`,
/// `-` and `_`, not starting with `.`, at most 100 characters, so that no name can lead out
/// of the directory its files go to (`../../etc` is refused).
pub fn check_file_name(field: &str, name: &str) -> Result<(), String> {
    if name.is_empty() {
        return Err(format!("{field}: must not be empty"));
    }
    if name.len() > 100 {
        return Err(format!("{field}: is {} characters long; at most 100", name.len()));
    }
    if name.starts_with('.') {
        return Err(format!("{field}: `{name}` starts with `.`; names become file names and must not"));
    }
    if let Some(c) = name.chars().find(|c| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_'))) {
        return Err(format!(
            "{field}: `{name}` has the character {c:?}; names become file names: use letters, digits, '.', '-' and '_'"
        ));
    }
    Ok(())
}
