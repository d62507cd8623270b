//! The C header `schemas/lashsim_messages.h` against the Rust payload types (issue 6): a C
//! program built with the system compiler prints every size, alignment and field offset,
//! and each must equal Rust's. The Python ctypes mirrors are checked the same way.

use crate::common;

use std::collections::BTreeMap;
use std::mem::{align_of, offset_of, size_of};

use lashsim_messages::def::MessageDef;
use lashsim_messages::{LashingMsg, LashingsMsg, generate};

/// Every payload's and nested message's definition, each once.
fn defs() -> Vec<MessageDef> {
    generate::in_dependency_order(&generate::payloads()).into_iter().map(|(d, _)| d).collect()
}

/// (C type, field or "", size or offset, alignment), from the Rust side: `size_of`,
/// `align_of` and `offset_of!` of the Rust types, which the message definitions record.
fn rust_layout() -> BTreeMap<String, usize> {
    let mut m = BTreeMap::new();
    for d in defs() {
        let c = format!("lashsim_{}", d.name);
        m.insert(format!("{c} size"), d.size);
        m.insert(format!("{c} align"), d.align);
        for f in &d.fields {
            m.insert(format!("{c}.{}", f.name), f.offset);
        }
    }
    // The definitions' figures are the compiler's own: spot-check one against it directly.
    assert_eq!(m["lashsim_Lashing.moment"], offset_of!(LashingMsg, moment));
    assert_eq!(m["lashsim_Lashings size"], size_of::<LashingsMsg>());
    assert_eq!(m["lashsim_Lashings align"], align_of::<LashingsMsg>());
    m
}

fn c_program(layout: &BTreeMap<String, usize>) -> String {
    let mut s = String::from(
        "#include <stdio.h>\n#include <stddef.h>\n#include <stdalign.h>\n#include \"lashsim_messages.h\"\nint main(void) {\n",
    );
    for key in layout.keys() {
        let expr = if let Some(t) = key.strip_suffix(" size") {
            format!("sizeof({t})")
        } else if let Some(t) = key.strip_suffix(" align") {
            format!("alignof({t})")
        } else {
            let (t, f) = key.split_once('.').unwrap();
            format!("offsetof({t}, {f})")
        };
        s.push_str(&format!("    printf(\"%s=%zu\\n\", \"{key}\", (size_t)({expr}));\n"));
    }
    s.push_str("    return 0;\n}\n");
    s
}

fn parse(out: &[u8]) -> BTreeMap<String, usize> {
    String::from_utf8_lossy(out)
        .lines()
        .filter_map(|l| l.split_once('='))
        .map(|(k, v)| (k.to_string(), v.trim().parse().unwrap()))
        .collect()
}

#[test]
fn the_c_header_matches_the_rust_layouts() {
    let rust = rust_layout();
    let dir = std::env::temp_dir().join(format!("lashsim-layout-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let src = dir.join("layout.c");
    std::fs::write(&src, c_program(&rust)).unwrap();
    let exe = dir.join("layout");
    let schemas = concat!(env!("CARGO_MANIFEST_DIR"), "/schemas");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let build = std::process::Command::new(&cc)
        .args(["-std=c11", "-Wall", "-Werror", "-I", schemas, "-o"])
        .arg(&exe)
        .arg(&src)
        .output()
        .expect("a C compiler (cc)");
    assert!(build.status.success(), "{}", String::from_utf8_lossy(&build.stderr));
    let out = std::process::Command::new(&exe).output().unwrap();
    let c = parse(&out.stdout);
    assert_eq!(c.len(), rust.len());
    for (k, v) in &rust {
        assert_eq!(c.get(k), Some(v), "{k}: C says {:?}, Rust {v}", c.get(k));
    }
    println!("{} sizes, alignments and offsets agree between C and Rust", rust.len());
}

#[test]
fn the_python_mirrors_match_the_rust_layouts() {
    let python = common::python();
    let rust = rust_layout();
    let mut script =
        String::from("import ctypes, sys\nsys.path.insert(0, sys.argv[1])\nimport lashsim_messages as m\n");
    for key in rust.keys() {
        let expr = if let Some(t) = key.strip_suffix(" size") {
            format!("ctypes.sizeof(m.{})", t.trim_start_matches("lashsim_"))
        } else if let Some(t) = key.strip_suffix(" align") {
            format!("ctypes.alignment(m.{})", t.trim_start_matches("lashsim_"))
        } else {
            let (t, f) = key.split_once('.').unwrap();
            format!("m.{}.{f}.offset", t.trim_start_matches("lashsim_"))
        };
        script.push_str(&format!("print('{key}=' + str({expr}))\n"));
    }
    let out = std::process::Command::new(python)
        .args(["-c", &script, concat!(env!("CARGO_MANIFEST_DIR"), "/schemas/python")])
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(parse(&out.stdout), rust);
}

/// Issue 15: the memory order of every payload is its wire order. Each `.msg` section's
/// fields, in the order the file gives them (the CDR order), must appear in the same order
/// among the `repr(C)` struct's fields sorted by offset (the struct may add counts and
/// padding the `.msg` does not have). v1 of the lashing put `slack` after `moment` in memory
/// and before it on the wire, and a subscriber written from `Lashings.msg` read wrong values.
#[test]
fn memory_order_is_wire_order() {
    let rust = rust_layout();
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/schemas");
    let mut checked = 0;
    for (file, top) in [
        ("ShipMotion.msg", "lashsim_ShipMotion"),
        ("TrailerState.msg", "lashsim_TrailerState"),
        ("Lashings.msg", "lashsim_Lashings"),
        ("Supports.msg", "lashsim_Supports"),
        ("RunDescription.msg", "lashsim_RunDescription"),
        ("TrailerEvent.msg", "lashsim_TrailerEvent"),
    ] {
        let text = std::fs::read_to_string(format!("{dir}/{file}")).unwrap();
        let mut sections: Vec<(String, Vec<String>)> = vec![(top.to_string(), Vec::new())];
        for line in text.lines().map(str::trim) {
            if let Some(t) = line.strip_prefix("MSG: lashsim/") {
                sections.push((format!("lashsim_{t}"), Vec::new()));
            } else if !(line.is_empty() || line.starts_with('#') || line.starts_with('=')) {
                let name = line.split_whitespace().nth(1).unwrap().to_string();
                sections.last_mut().unwrap().1.push(name);
            }
        }
        for (ty, wire) in sections {
            let mut memory: Vec<(usize, String)> = rust
                .iter()
                .filter_map(|(k, v)| k.strip_prefix(&format!("{ty}.")).map(|f| (*v, f.to_string())))
                .collect();
            memory.sort();
            let memory: Vec<String> = memory.into_iter().map(|(_, f)| f).filter(|f| wire.contains(f)).collect();
            assert_eq!(memory, wire, "{ty}: memory order against {file}");
            checked += 1;
        }
    }
    assert_eq!(checked, defs().len());
}
