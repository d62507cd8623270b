//! Finding the line of a field in scenario text, for error messages.

use toml::de::{DeTable, DeValue};

/// 1-based line and column of a byte offset.
pub(crate) fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, col)
}

/// Position of the value at a dotted path such as `trailer.sections[2].mass_t`, or of the
/// deepest part of the path that exists.
pub(crate) fn find(text: &str, path: &str) -> Option<(usize, usize)> {
    let root = DeTable::parse(text).ok()?;
    let mut span: Option<std::ops::Range<usize>> = None;
    let mut table: Option<&DeTable<'_>> = Some(root.get_ref());
    let mut value: Option<&DeValue<'_>> = None;
    for seg in path.split('.') {
        let (key, index) = match seg.split_once('[') {
            Some((k, rest)) => (k, rest.trim_end_matches(']').parse::<usize>().ok()),
            None => (seg, None),
        };
        let t = match (table, value) {
            (Some(t), _) => t,
            (None, Some(v)) => v.as_table()?,
            _ => return span.map(|s| line_col(text, s.start)),
        };
        let Some(item) = t.get(key) else { return span.map(|s| line_col(text, s.start)) };
        span = Some(item.span());
        let mut v = item.get_ref();
        if let Some(i) = index {
            let Some(elem) = v.as_array().and_then(|a| a.get(i)) else { return span.map(|s| line_col(text, s.start)) };
            span = Some(elem.span());
            v = elem.get_ref();
        }
        table = None;
        value = Some(v);
    }
    span.map(|s| line_col(text, s.start))
}

/// Position of a field in a file on disk, if the file can be read.
pub(crate) fn find_in_file(file: &str, path: &str) -> Option<(usize, usize)> {
    let text = if file == crate::PAPER_SCENARIO_NAME {
        crate::PAPER_SCENARIO.to_string()
    } else {
        crate::bounded::read_text(std::path::Path::new(file), "the scenario", crate::bounded::CONFIG_LIMIT).ok()?
    };
    find(&text, path)
}
