//! The files other languages and tools read, written from the messages' one definition
//! ([`crate::def`]): the `ros2msg` schemas, the C header and the Python ctypes mirrors.
//!
//! The committed copies in `schemas/` are checked against these by a golden test
//! (`crates/messages/tests/generated.rs`); `LASHSIM_BLESS=1 cargo test -p lashsim-messages
//! --test generated` rewrites them after a change to a message.

use crate::def::{FieldDef, Kind, MessageDef, Ty};

/// The sizes the payloads are declared with, as C and Python constants.
pub const CONSTANTS: [(&str, usize); 3] =
    [("MAX_DOF", crate::MAX_DOF), ("MAX_LASHINGS", crate::MAX_LASHINGS), ("MAX_SUPPORTS", crate::MAX_SUPPORTS)];

const GENERATED: &str = "Generated from crates/messages/src/lib.rs (`message!`); do not edit: \
change the definition there and run `LASHSIM_BLESS=1 cargo test -p lashsim-messages --test generated`.";

/// A field's documentation and unit on one line: `Tension, never negative. [N]`.
fn comment(f: &FieldDef) -> String {
    let doc = f.doc.iter().map(|l| l.trim()).collect::<Vec<_>>().join(" ");
    if f.unit.is_empty() { doc } else { format!("{doc} [{}]", f.unit) }
}

fn doc_lines(doc: &[&str]) -> impl Iterator<Item = String> {
    doc.iter().map(|l| l.trim().to_string())
}

fn ros_type(ty: &Ty) -> String {
    match ty {
        Ty::U8 => "uint8".into(),
        Ty::U32 => "uint32".into(),
        Ty::U64 => "uint64".into(),
        Ty::F64 => "float64".into(),
        Ty::Array(t, n, _) => format!("{}[{n}]", ros_type(t)),
        Ty::Struct(d) => d.ros_name(),
    }
}

fn ros_field_type(f: &FieldDef) -> String {
    match (&f.kind, &f.ty) {
        (Kind::Flag, _) => "bool".into(),
        (Kind::Text, _) => "string".into(),
        (Kind::Seq(_), Ty::Array(t, _, _)) => format!("{}[]", ros_type(t)),
        (_, t) => ros_type(t),
    }
}

/// The nested messages of `def`, depth first, each once, dependencies before their users.
fn nested(def: &MessageDef, out: &mut Vec<MessageDef>) {
    for f in &def.fields {
        let mut t = &f.ty;
        while let Ty::Array(e, _, _) = t {
            t = e;
        }
        if let Ty::Struct(d) = t {
            nested(d, out);
            if !out.iter().any(|o| o.name == d.name) {
                out.push(d.clone());
            }
        }
    }
}

/// Every message of `channels` with the messages nested in them, each once, each after the
/// ones it uses: (definition, its topic if it is a channel's payload).
pub fn in_dependency_order<'a>(channels: &[(MessageDef, &'a str)]) -> Vec<(MessageDef, Option<&'a str>)> {
    let mut out: Vec<(MessageDef, Option<&str>)> = Vec::new();
    for (d, topic) in channels {
        let mut deps = Vec::new();
        nested(d, &mut deps);
        for n in deps {
            if !out.iter().any(|(o, _)| o.name == n.name) {
                out.push((n, None));
            }
        }
        out.push((d.clone(), Some(*topic)));
    }
    out
}

fn msg_section(def: &MessageDef, out: &mut String) {
    let width = def
        .fields
        .iter()
        .filter(|f| f.on_wire())
        .map(|f| ros_field_type(f).len() + 1 + f.name.len())
        .max()
        .unwrap_or(0);
    for f in def.fields.iter().filter(|f| f.on_wire()) {
        let decl = format!("{} {}", ros_field_type(f), f.name);
        out.push_str(&format!("{decl:width$}  # {}\n", comment(f)));
    }
}

/// The `ros2msg` schema of a payload: its own fields, then each nested message after a
/// separator line and `MSG: lashsim/<Name>`, as ROS 2 and MCAP readers expect.
pub fn ros2msg(def: &MessageDef) -> String {
    let mut out = String::new();
    let mut doc = doc_lines(&def.doc);
    let first = doc.next().unwrap_or_default();
    out.push_str(&format!("# {} {}: {first}\n", def.ros_name(), def.version().unwrap_or("")));
    for l in doc {
        out.push_str(&format!("# {l}\n"));
    }
    out.push_str(&format!("# {GENERATED}\n"));
    msg_section(def, &mut out);
    let mut deps = Vec::new();
    nested(def, &mut deps);
    for d in deps {
        out.push_str(&"=".repeat(80));
        out.push_str(&format!("\nMSG: {}\n", d.ros_name()));
        for l in doc_lines(&d.doc) {
            out.push_str(&format!("# {l}\n"));
        }
        msg_section(&d, &mut out);
    }
    out
}

/// An array length as C or Python spells it: `MAX_DOF` → `LASHSIM_MAX_DOF` (C).
fn len_expr(n: usize, expr: &str, prefix: &str) -> String {
    if expr.is_empty() {
        return n.to_string();
    }
    expr.split_whitespace()
        .map(|t| if CONSTANTS.iter().any(|(c, _)| *c == t) { format!("{prefix}{t}") } else { t.to_string() })
        .collect::<Vec<_>>()
        .join(" ")
}

fn upper_snake(name: &str) -> String {
    let mut s = String::new();
    for (i, c) in name.chars().enumerate() {
        if c.is_uppercase() && i > 0 {
            s.push('_');
        }
        s.push(c.to_ascii_uppercase());
    }
    s
}

fn c_elem(t: &Ty) -> String {
    match t {
        Ty::U8 => "uint8_t".into(),
        Ty::U32 => "uint32_t".into(),
        Ty::U64 => "uint64_t".into(),
        Ty::F64 => "double".into(),
        Ty::Struct(d) => format!("lashsim_{}", d.name),
        Ty::Array(e, _, _) => c_elem(e),
    }
}

fn c_dims(t: &Ty) -> String {
    match t {
        Ty::Array(e, n, expr) => format!("[{}]{}", len_expr(*n, expr, "LASHSIM_"), c_dims(e)),
        _ => String::new(),
    }
}

fn seq_note(f: &FieldDef) -> String {
    match f.kind {
        Kind::Seq(len) => format!(" The first `{len}` are used."),
        Kind::Flag => " (0 or 1; bool on the wire)".into(),
        Kind::Len => " (On the wire: the length of its sequences.)".into(),
        Kind::Pad => " (Not on the wire.)".into(),
        Kind::Text => " (UTF-8, NUL-padded; a string on the wire.)".into(),
        Kind::Data => String::new(),
    }
}

fn c_struct(def: &MessageDef, out: &mut String) {
    out.push_str("/*");
    for l in doc_lines(&def.doc) {
        out.push_str(&format!(" {l}\n *"));
    }
    out.push_str(&format!(" {} bytes, aligned to {}. */\n", def.size, def.align));
    out.push_str(&format!("typedef struct lashsim_{} {{\n", def.name));
    if def.type_name.is_some() {
        out.push_str(&format!("    LASHSIM_TYPE_NAME(LASHSIM_{}_TYPE_NAME)\n", upper_snake(def.name)));
    }
    for f in &def.fields {
        out.push_str(&format!(
            "    {} {}{}; /* {}{} */\n",
            if f.kind == Kind::Text { "char".into() } else { c_elem(&f.ty) },
            f.name,
            c_dims(&f.ty),
            comment(f).replace("*/", "* /"),
            seq_note(f)
        ));
    }
    out.push_str(&format!("}} lashsim_{};\n\n", def.name));
}

/// The C header for the payloads of `channels` (each a message and its topic): the
/// `repr(C)` layouts, their iceoryx2 type names and topics, and the capacity constants.
pub fn c_header(channels: &[(MessageDef, &str)]) -> String {
    let mut out = String::new();
    out.push_str(
        "/*\n * lashsim message payloads for C and C++ monitors: the shared-memory layouts of the\n \
         * `#[repr(C)]` payloads, published on the iceoryx2 services\n *\n",
    );
    for (d, topic) in channels {
        out.push_str(&format!(
            " *   lashsim/<run>/{topic:<20} lashsim_{:<16} \"{}\"\n",
            d.name,
            d.type_name.unwrap_or("")
        ));
    }
    out.push_str(
        " *\n * and their lossy live copies under lashsim/<run>/live/..., which is where a monitor should\n \
         * subscribe (it can then neither slow the run nor take samples from the recorder). The\n \
         * user header is empty (\"()\"). Open a service with the payload's type name, size and\n \
         * alignment; C++ picks the type name up from IOX2_TYPE_NAME.\n *\n \
         * Memory order is wire order: the fields come in the order of the `.msg` schemas, with\n \
         * sequence lengths and padding added. Units are SI (m, rad, s, N, N m).\n *\n",
    );
    out.push_str(&format!(" * {GENERATED}\n */\n"));
    out.push_str("#ifndef LASHSIM_MESSAGES_H\n#define LASHSIM_MESSAGES_H\n\n#include <stdint.h>\n\n");
    for (c, v) in CONSTANTS {
        out.push_str(&format!("#define LASHSIM_{c} {v}\n"));
    }
    out.push('\n');
    for (d, topic) in channels {
        let n = upper_snake(d.name);
        out.push_str(&format!("#define LASHSIM_{n}_TYPE_NAME \"{}\"\n", d.type_name.unwrap_or("")));
        out.push_str(&format!("#define LASHSIM_{n}_TOPIC \"{topic}\"\n"));
    }
    out.push_str(
        "\n#ifdef __cplusplus\n#define LASHSIM_TYPE_NAME(name) static constexpr const char* IOX2_TYPE_NAME = name;\n\
         #else\n#define LASHSIM_TYPE_NAME(name)\n#endif\n\n",
    );
    for (d, _) in in_dependency_order(channels) {
        c_struct(&d, &mut out);
    }
    out.push_str("#endif /* LASHSIM_MESSAGES_H */\n");
    out
}

fn py_type(t: &Ty) -> String {
    match t {
        Ty::U8 => "ctypes.c_uint8".into(),
        Ty::U32 => "ctypes.c_uint32".into(),
        Ty::U64 => "ctypes.c_uint64".into(),
        Ty::F64 => "ctypes.c_double".into(),
        Ty::Struct(d) => d.name.into(),
        Ty::Array(e, n, expr) => {
            let len = len_expr(*n, expr, "");
            let len = if len.contains(' ') { format!("({len})") } else { len };
            format!("{} * {len}", py_type(e))
        }
    }
}

fn py_class(def: &MessageDef, topic: Option<&str>, out: &mut String) {
    out.push_str(&format!("\n\nclass {}(ctypes.Structure):\n", def.name));
    let doc: Vec<String> = doc_lines(&def.doc).collect();
    out.push_str(&format!("    \"\"\"{}", doc.join("\n    ")));
    out.push_str(&format!("\n\n    {} bytes, aligned to {}.\n    \"\"\"\n\n", def.size, def.align));
    out.push_str("    _fields_ = [\n");
    for f in &def.fields {
        let ty = match (&f.kind, &f.ty) {
            (Kind::Text, Ty::Array(_, n, expr)) => format!("ctypes.c_char * {}", len_expr(*n, expr, "")),
            _ => py_type(&f.ty),
        };
        out.push_str(&format!("        (\"{}\", {ty}),  # {}{}\n", f.name, comment(f), seq_note(f)));
    }
    out.push_str("    ]\n");
    if let (Some(tn), Some(topic)) = (def.type_name, topic) {
        out.push_str(&format!("\n    TOPIC = \"{topic}\"\n"));
        out.push_str(&format!(
            "\n    @staticmethod\n    def type_name() -> str:\n        return \"{tn}\"\n\n    \
             @classmethod\n    def service_name(cls, run: str, live: bool = True) -> str:\n        \
             return f\"lashsim/{{run}}/{{'live/' if live else ''}}{{cls.TOPIC}}\"\n"
        ));
    }
}

/// The Python ctypes mirrors of the payloads of `channels`.
pub fn python(channels: &[(MessageDef, &str)]) -> String {
    let mut out = String::from(
        "\"\"\"ctypes mirrors of lashsim's shared-memory payloads (see ../lashsim_messages.h).\n\n\
         Each payload class names its iceoryx2 type with `type_name()` and its service with\n\
         `service_name(run)`, so that the `iceoryx2` Python package (0.10) opens lashsim's\n\
         services with it:\n\n    \
         service = node.service_builder(iox2.ServiceName.new(Lashings.service_name(run))) \\\n        \
         .publish_subscribe(Lashings).open_or_create()\n\n\
         Memory order is wire order. Units are SI.\n\n",
    );
    out.push_str(GENERATED);
    out.push_str("\n\"\"\"\n\nimport ctypes\n\n");
    for (c, v) in CONSTANTS {
        out.push_str(&format!("{c} = {v}\n"));
    }
    for (d, topic) in in_dependency_order(channels) {
        py_class(&d, topic, &mut out);
    }
    out.push_str(&format!(
        "\n\nCHANNELS = [{}]\n",
        channels.iter().map(|(d, _)| d.name).collect::<Vec<_>>().join(", ")
    ));
    out
}

/// The product's payloads with their topics: every channel of [`crate::CHANNELS`], then the
/// run description.
pub fn payloads() -> Vec<(MessageDef, &'static str)> {
    use crate::{Channel, ForChannel, each_channel};
    struct Defs;
    impl ForChannel for Defs {
        type Output = (MessageDef, &'static str);
        fn run<T: Channel>(&mut self) -> Self::Output {
            (T::def(), T::TOPIC)
        }
    }
    let mut channels = each_channel(&mut Defs);
    channels.push((crate::RunDescriptionMsg::message_def(), crate::DESCRIPTION_TOPIC));
    channels.push((crate::TrailerEventMsg::message_def(), crate::EVENTS_TOPIC));
    channels
}

/// Every generated file of the product's payloads: (path under the repository, contents).
pub fn files() -> Vec<(String, String)> {
    let channels = payloads();
    let mut files: Vec<(String, String)> =
        channels.iter().map(|(d, _)| (format!("schemas/{}.msg", d.name), ros2msg(d))).collect();
    files.push(("schemas/lashsim_messages.h".into(), c_header(&channels)));
    files.push(("schemas/python/lashsim_messages.py".into(), python(&channels)));
    files
}
