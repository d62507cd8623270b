//! Issue 16: `docs/model.md` maps every equation of the paper to the function that
//! implements it. This test reads that table and fails if a function it names does not exist
//! in `crates/model/src`, so the table cannot point at a function renamed or removed.

use std::path::Path;

/// Every `Type::function` or `module::function` in the table's last column.
fn named_functions(doc: &str) -> Vec<String> {
    let start = doc.find("## Each equation and its function").expect("the equation table in docs/model.md");
    let table = &doc[start..];
    let end = table[3..].find("\n## ").map_or(table.len(), |e| e + 3);
    let mut names = Vec::new();
    for row in table[..end].lines().filter(|l| l.starts_with("| (")) {
        let last = row.trim_end_matches('|').rsplit('|').next().unwrap();
        for part in last.split('`').skip(1).step_by(2) {
            if part.contains("::") {
                names.push(part.to_string());
            }
        }
    }
    names
}

#[test]
fn every_function_the_equation_table_names_exists() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let doc = std::fs::read_to_string(root.join("../../docs/model.md")).unwrap();
    let mut source = String::new();
    for e in std::fs::read_dir(root.join("src")).unwrap() {
        source.push_str(&std::fs::read_to_string(e.unwrap().path()).unwrap());
    }
    let names = named_functions(&doc);
    assert!(names.len() >= 12, "the table names {} functions: {names:?}", names.len());
    let missing = missing_in(&source, &names);
    assert!(missing.is_empty(), "docs/model.md names functions that do not exist: {missing:?}");
    // And the check can fail: a name the source does not define is reported.
    let wrong = vec!["equations::eq99_no_such_equation".to_string(), "laws::lashing_tension".to_string()];
    assert_eq!(missing_in(&source, &wrong), ["equations::eq99_no_such_equation"]);
}

/// The names whose function `source` does not define.
fn missing_in<'a>(source: &str, names: &'a [String]) -> Vec<&'a str> {
    names
        .iter()
        .filter(|n| {
            let f = n.rsplit("::").next().unwrap();
            !(source.contains(&format!("fn {f}(")) || source.contains(&format!("fn {f}<")))
        })
        .map(String::as_str)
        .collect()
}
