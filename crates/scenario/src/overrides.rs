//! `--set FIELD=VALUE`: change one field of a parsed scenario by its dotted path.

use toml::{Table, Value};

/// Apply `path=value` to the table; returns the path. The value is read as a TOML value
/// (number, boolean, array, inline table, quoted string) or else taken as a bare string.
pub(crate) fn apply(root: &mut Table, assignment: &str) -> Result<String, String> {
    let (path, raw) = assignment.split_once('=').ok_or("expected FIELD=VALUE")?;
    let (path, raw) = (path.trim(), raw.trim());
    if path.is_empty() {
        return Err("empty field path".into());
    }
    let value = match toml::from_str::<Table>(&format!("v = {raw}")) {
        Ok(mut t) => t.remove("v").expect("parsed"),
        Err(_) => Value::String(raw.to_string()),
    };
    let segments: Vec<&str> = path.split('.').collect();
    let mut table = root;
    for (n, seg) in segments.iter().enumerate() {
        let last = n + 1 == segments.len();
        let (key, index) = match seg.split_once('[') {
            Some((k, rest)) => {
                let i = rest
                    .strip_suffix(']')
                    .and_then(|s| s.parse::<usize>().ok())
                    .ok_or(format!("bad index in `{seg}`"))?;
                (k, Some(i))
            }
            None => (*seg, None),
        };
        let here = segments[..n].join(".");
        if !table.contains_key(key) {
            if last && index.is_none() {
                // A new key: deserialisation then refuses it if the schema has no such field.
                table.insert(key.to_string(), value);
                return Ok(path.to_string());
            }
            if index.is_none() {
                // An optional table the file leaves out (`[verdict]`): a new one, which
                // deserialisation refuses if the schema has no such table.
                table.insert(key.to_string(), Value::Table(Table::new()));
                table = table.get_mut(key).and_then(Value::as_table_mut).expect("just inserted");
                continue;
            }
            return Err(format!("`{}` has no field `{key}`", if here.is_empty() { "the scenario" } else { &here }));
        }
        let slot = table.get_mut(key).expect("checked");
        let slot = match index {
            Some(i) => {
                let arr = slot.as_array_mut().ok_or(format!("`{key}` is not an array"))?;
                let len = arr.len();
                arr.get_mut(i).ok_or(format!("`{key}` has {len} entries, no index {i}"))?
            }
            None => slot,
        };
        if last {
            *slot = value;
            return Ok(path.to_string());
        }
        table = slot.as_table_mut().ok_or(format!("`{}` is not a table", segments[..=n].join(".")))?;
    }
    unreachable!("the loop returns on the last segment")
}
