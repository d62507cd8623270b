//! One definition per message: the [`message!`](crate::message) macro turns one list of
//! fields, each with its documentation and SI unit, into
//! - the `#[repr(C)]`, `ZeroCopySend` payload that crosses shared memory;
//! - its ROS 2 CDR encoding and decoding ([`Wire::write`], [`Wire::read`]);
//! - a field walk that serves CSV headers and values and `echo` lines ([`Wire::columns`],
//!   [`Wire::values`]);
//! - a description of the layout ([`MessageDef`]) from which [`crate::generate`] writes the
//!   `.msg` schemas, the C header and the Python ctypes mirrors.
//!
//! Memory order is wire order by construction: the wire walks the fields in the order the
//! struct declares them. A field is one of five kinds:
//! - `data`: on the wire as in memory (`u64`, `u32`, `u8`, `f64`, fixed arrays of them, or a
//!   nested message);
//! - `flag`: a `u8` in memory (0 or 1), a `bool` on the wire;
//! - `seq(len)`: a fixed array in memory of which the first `len` entries (another field of
//!   the message, of kind `len`) are on the wire, as a sequence `T[]`;
//! - `len`: a sequence's length, a `u32` in memory; on the wire it is the sequence's length
//!   prefix, not a field of its own (several sequences may share one length);
//! - `pad`: padding, zero, in memory only;
//! - `text`: UTF-8 text in a `[u8; N]`, NUL-padded (so at most N − 1 bytes, and always
//!   NUL-terminated for C), a `string` on the wire; it has no CSV column.

use crate::cdr::{CdrError, CdrReader, CdrWriter};

/// A field's type in memory.
#[derive(Debug, Clone, PartialEq)]
pub enum Ty {
    /// `u8`.
    U8,
    /// `u32`.
    U32,
    /// `u64`.
    U64,
    /// `f64`.
    F64,
    /// A fixed array: element type, length and the length as the source spells it
    /// (`MAX_DOF`, `6`).
    Array(Box<Ty>, usize, &'static str),
    /// A nested message.
    Struct(MessageDef),
}

/// A field's kind (the module documentation lists them).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// On the wire as in memory.
    Data,
    /// `u8` in memory, `bool` on the wire.
    Flag,
    /// The used entries of a fixed array, on the wire as a sequence of the given length field.
    Seq(&'static str),
    /// A sequence's length: memory only.
    Len,
    /// Padding: memory only, zero.
    Pad,
    /// Text: a NUL-padded `[u8; N]` in memory, a `string` on the wire.
    Text,
}

/// One field of a message.
#[derive(Debug, Clone, PartialEq)]
pub struct FieldDef {
    /// Its name, the same in Rust, on the wire, in C and in Python.
    pub name: &'static str,
    /// Its documentation, one line per `///` line.
    pub doc: Vec<&'static str>,
    /// Its SI unit (`N`, `m/s^2`, `N m`, `1` for a ratio), empty for a count or an index.
    pub unit: &'static str,
    /// Column names of its elements, replacing `<name>_<i>` (and its name, for a scalar).
    pub names: &'static [&'static str],
    /// Units of its elements, where they differ (ship displacement: m then rad).
    pub units: &'static [&'static str],
    /// Its type in memory (for a sequence: the whole fixed array).
    pub ty: Ty,
    /// Its kind.
    pub kind: Kind,
    /// Byte offset in the `repr(C)` payload.
    pub offset: usize,
    /// Size in bytes.
    pub size: usize,
}

impl FieldDef {
    /// Whether the field is on the wire (and in the `.msg`).
    pub fn on_wire(&self) -> bool {
        matches!(self.kind, Kind::Data | Kind::Flag | Kind::Seq(_) | Kind::Text)
    }
}

/// One message's layout.
#[derive(Debug, Clone, PartialEq)]
pub struct MessageDef {
    /// Its name without package, e.g. `Lashings` (C `lashsim_Lashings`, Python `Lashings`).
    pub name: &'static str,
    /// The Rust type, e.g. `LashingsMsg`.
    pub rust: &'static str,
    /// Its iceoryx2 type name (`lashsim::Lashings::v2`) if it is a payload of its own; a
    /// message nested in another has none.
    pub type_name: Option<&'static str>,
    /// Its documentation, one line per `///` line.
    pub doc: Vec<&'static str>,
    /// Size of the payload, bytes.
    pub size: usize,
    /// Its alignment, bytes.
    pub align: usize,
    /// Its fields in declaration order, which is memory order and wire order.
    pub fields: Vec<FieldDef>,
}

impl MessageDef {
    /// The ROS 2 type name: `lashsim/msg/Lashings` for a payload, `lashsim/Lashing` for a
    /// nested message (as the `.msg` files spell their dependencies).
    pub fn ros_name(&self) -> String {
        match self.type_name {
            Some(_) => format!("lashsim/msg/{}", self.name),
            None => format!("lashsim/{}", self.name),
        }
    }
    /// The version in the type name (`2` for `lashsim::Lashings::v2`).
    pub fn version(&self) -> Option<&'static str> {
        self.type_name?.rsplit("::").next()
    }
}

/// Names the entries of a message's sequences: the lashing ids, support names and coordinate
/// names of a run. [`Wire::columns`] asks it for every sequence entry.
pub trait Labels {
    /// Entry `i` of sequence `seq` (a field name: `lashings`, `supports`, `q`, `v`,
    /// `anchors`): its name, and for a sequence of numbers its unit when it is not the
    /// field's (a coordinate is in m or rad).
    fn entry(&self, seq: &str, i: usize) -> (String, Option<String>);
}

/// Generic names: `lashings0`, `q3`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Generic;

impl Labels for Generic {
    fn entry(&self, seq: &str, i: usize) -> (String, Option<String>) {
        (format!("{seq}{i}"), None)
    }
}

/// How a field is named in columns: the part [`Wire::columns`] needs of its [`FieldDef`].
#[derive(Debug, Clone, Copy)]
pub struct Column<'a> {
    /// Prefix (an entry's name), may be empty.
    pub prefix: &'a str,
    /// The field's name.
    pub name: &'a str,
    /// Its unit.
    pub unit: &'a str,
    /// Element names.
    pub names: &'a [&'a str],
    /// Element units.
    pub units: &'a [&'a str],
}

/// A unit as a column-name suffix: `m/s^2` → `m_per_s2`, `N m` → `Nm`.
pub fn unit_slug(unit: &str) -> String {
    unit.replace(' ', "").replace('/', "_per_").replace('^', "")
}

/// `prefix_name_unit`, leaving out the empty parts.
pub fn column_name(prefix: &str, name: &str, unit: &str) -> String {
    let unit = unit_slug(unit);
    [prefix, name, &unit].iter().filter(|s| !s.is_empty()).copied().collect::<Vec<_>>().join("_")
}

/// A type that crosses the wire: a primitive, a fixed array of them, or a message.
pub trait Wire: Copy {
    /// The all-zero value (every message starts from it, so unused capacity is zero).
    const ZERO: Self;
    /// Its type.
    fn ty() -> Ty;
    /// Append its CDR encoding.
    fn write(&self, w: &mut CdrWriter);
    /// Read it back from CDR.
    fn read(&mut self, r: &mut CdrReader, field: &'static str) -> Result<(), CdrError>;
    /// Append its values, in column order (integers and flags as numbers).
    fn values(&self, out: &mut Vec<f64>);
    /// Append the CDR encoding of consecutive values (an array, a sequence's entries): one
    /// after another, or in one copy where the type allows it (`f64`).
    fn write_all(xs: &[Self], w: &mut CdrWriter) {
        for x in xs {
            x.write(w);
        }
    }
    /// Read consecutive values back, as [`Wire::write_all`] wrote them.
    fn read_all(xs: &mut [Self], r: &mut CdrReader, field: &'static str) -> Result<(), CdrError> {
        for x in xs {
            x.read(r, field)?;
        }
        Ok(())
    }
    /// Append its column names (a sequence in it sized as in `self`).
    fn columns(&self, c: Column, labels: &dyn Labels, out: &mut Vec<String>);
}

macro_rules! scalar {
    ($t:ty, $ty:ident, $w:ident $(, $all:ident)?) => {
        impl Wire for $t {
            const ZERO: Self = 0 as $t;
            fn ty() -> Ty {
                Ty::$ty
            }
            fn write(&self, w: &mut CdrWriter) {
                w.$w(*self);
            }
            fn read(&mut self, r: &mut CdrReader, field: &'static str) -> Result<(), CdrError> {
                *self = r.$w(field)?;
                Ok(())
            }
            fn values(&self, out: &mut Vec<f64>) {
                out.push(*self as f64);
            }
            fn columns(&self, c: Column, _: &dyn Labels, out: &mut Vec<String>) {
                out.push(column_name(c.prefix, c.names.first().unwrap_or(&c.name), c.unit));
            }
            scalar_all!($($all)?);
        }
    };
}
macro_rules! scalar_all {
    () => {};
    (f64) => {
        fn write_all(xs: &[Self], w: &mut CdrWriter) {
            w.f64s(xs);
        }
        fn read_all(xs: &mut [Self], r: &mut CdrReader, field: &'static str) -> Result<(), CdrError> {
            r.f64s(xs, field)
        }
    };
}
scalar!(u8, U8, u8);
scalar!(u32, U32, u32);
scalar!(u64, U64, u64);
scalar!(f64, F64, f64, f64);

impl<T: Wire, const N: usize> Wire for [T; N] {
    const ZERO: Self = [T::ZERO; N];
    fn ty() -> Ty {
        Ty::Array(Box::new(T::ty()), N, "")
    }
    fn write(&self, w: &mut CdrWriter) {
        T::write_all(self, w);
    }
    fn read(&mut self, r: &mut CdrReader, field: &'static str) -> Result<(), CdrError> {
        T::read_all(self, r, field)
    }
    fn values(&self, out: &mut Vec<f64>) {
        for x in self {
            x.values(out);
        }
    }
    fn columns(&self, c: Column, labels: &dyn Labels, out: &mut Vec<String>) {
        for (i, x) in self.iter().enumerate() {
            let indexed;
            let name = match c.names.get(i) {
                Some(n) => *n,
                None => {
                    indexed = format!("{}_{i}", c.name);
                    &indexed
                }
            };
            let unit = c.units.get(i).copied().unwrap_or(c.unit);
            x.columns(Column { name, unit, names: &[], units: &[], ..c }, labels, out);
        }
    }
}

/// A payload of its own: what a channel carries.
pub trait Message: Wire + std::fmt::Debug + 'static {
    /// Its layout.
    fn def() -> MessageDef;
    /// The ROS 2 type name, e.g. `lashsim/msg/Lashings`.
    const SCHEMA_NAME: &'static str;
    /// The iceoryx2 type name, e.g. `lashsim::Lashings::v2`.
    const TYPE_NAME: &'static str;
    /// The `ros2msg` definition, generated from [`Message::def`] (and committed as
    /// `schemas/<Name>.msg`).
    fn schema() -> &'static str;
    /// Append the CDR encoding's fields to `w` (which holds the encapsulation header).
    fn write_cdr(&self, w: &mut CdrWriter) {
        self.write(w);
    }
    /// The CDR encoding, with its 4-byte encapsulation header.
    fn to_cdr(&self) -> Vec<u8> {
        let mut w = CdrWriter::new();
        self.write_cdr(&mut w);
        w.finish()
    }
    /// Decode a payload written by [`Message::write_cdr`]: the message is bit for bit the one
    /// that was encoded (unused capacity is zero, as messages are built).
    fn read_cdr(bytes: &[u8]) -> Result<Self, CdrError> {
        let mut r = CdrReader::new(bytes)?;
        let mut m = Self::ZERO;
        m.read(&mut r, "")?;
        Ok(m)
    }
    /// The column names of this message's fields (its sequences sized as in `self`), with
    /// their units: the CSV header and the names in an `echo` line, in [`Wire::values`] order.
    fn column_names(&self, labels: &dyn Labels) -> Vec<String> {
        let mut out = Vec::new();
        self.columns(Column { prefix: "", name: "", unit: "", names: &[], units: &[] }, labels, &mut out);
        out
    }
    /// The values in [`Message::column_names`] order.
    fn column_values(&self) -> Vec<f64> {
        let mut out = Vec::new();
        self.values(&mut out);
        out
    }
}

/// The columns of the used entries of a sequence: each entry is named by `labels` and its
/// fields follow (`L1_tension_N`), or, for a sequence of numbers, the entry is the column
/// (`chassis_x_m`).
#[doc(hidden)]
pub fn seq_columns<T: Wire>(
    entries: &[T],
    c: Column,
    labels: &dyn Labels,
    out: &mut Vec<String>,
    field: &str,
    unit: &str,
) {
    for (i, x) in entries.iter().enumerate() {
        let (name, entry_unit) = labels.entry(field, i);
        let prefix = column_name(c.prefix, &name, "");
        let unit = entry_unit.as_deref().unwrap_or(unit);
        x.columns(Column { prefix: &prefix, name: "", unit, names: &[], units: &[] }, labels, out);
    }
}

/// The lengths a message's sequences have been read with, so that two sequences that share
/// one length field (`q` and `v`) must agree.
#[doc(hidden)]
#[derive(Debug, Default)]
pub struct Lengths {
    // A message has few length fields: a fixed table, so that decoding allocates nothing.
    seen: [(&'static str, usize); 8],
    used: usize,
}

impl Lengths {
    /// Record that sequence `field` has `n` entries by length field `len`.
    pub fn check(&mut self, len: &'static str, n: usize, field: &'static str) -> Result<(), CdrError> {
        match self.seen[..self.used].iter().find(|(l, _)| *l == len) {
            Some(&(_, m)) if m != n => Err(CdrError::LengthMismatch { field, n, expected: m }),
            Some(_) => Ok(()),
            None => {
                // More length fields than the table holds are not checked against each other.
                if self.used < self.seen.len() {
                    self.seen[self.used] = (len, n);
                    self.used += 1;
                }
                Ok(())
            }
        }
    }
}

/// The text in a NUL-padded `text` field (up to its first NUL; invalid UTF-8 is cut at the
/// first bad byte).
pub fn text(bytes: &[u8]) -> &str {
    let end = bytes.iter().position(|&b| b == 0).unwrap_or(bytes.len());
    match std::str::from_utf8(&bytes[..end]) {
        Ok(s) => s,
        Err(e) => std::str::from_utf8(&bytes[..e.valid_up_to()]).unwrap_or_default(),
    }
}

/// Put `s` into a NUL-padded `text` field, cut at a character boundary to leave room for
/// the terminating NUL. Returns whether it fitted whole.
pub fn set_text(field: &mut [u8], s: &str) -> bool {
    let mut n = s.len().min(field.len().saturating_sub(1));
    while !s.is_char_boundary(n) {
        n -= 1;
    }
    field.fill(0);
    field[..n].copy_from_slice(&s.as_bytes()[..n]);
    n == s.len()
}

/// The length expression of a fixed-array type as the source spells it: `MAX_DOF` from
/// `[f64; MAX_DOF]`.
#[doc(hidden)]
pub fn array_len_expr(ty: &'static str) -> &'static str {
    match (ty.rfind(';'), ty.rfind(']')) {
        (Some(a), Some(b)) if a < b => ty[a + 1..b].trim(),
        _ => "",
    }
}

/// Defines a message: the payload struct and its [`Wire`] implementation, and, given a
/// `type_name`, its [`Message`] implementation. See the [module documentation](crate::def).
///
/// ```
/// lashsim_messages::message! {
///     /// A reading.
///     #[message(name = "Reading", type_name = "example::Reading::v1")]
///     pub struct ReadingMsg {
///         /// Exchange step index.
///         pub step: u64 => data,
///         /// Simulated time.
///         pub t: f64 => data["s", names = &["time"]],
///         /// Number of values used.
///         pub count: u32 => len,
///         /// Padding.
///         pub reserved: u32 => pad,
///         /// The values.
///         pub values: [f64; 4] => seq(count)["N"],
///     }
/// }
/// use lashsim_messages::Message;
/// let mut m = <ReadingMsg as lashsim_messages::Wire>::ZERO;
/// m.count = 2;
/// m.values[1] = 3.5;
/// assert_eq!(ReadingMsg::read_cdr(&m.to_cdr()).unwrap(), m);
/// assert!(ReadingMsg::schema().contains("float64[] values"));
/// ```
#[macro_export]
macro_rules! message {
    (
        $(#[doc = $doc:literal])*
        #[message(name = $name:literal $(, type_name = $type_name:literal)?)]
        $vis:vis struct $ty:ident {
            $(
                $(#[doc = $fdoc:literal])*
                $fvis:vis $field:ident : $fty:ty => $kind:ident $(($len:ident))?
                    $([$($unit:literal)? $(, names = $names:expr)? $(, units = $units:expr)?])?
            ),* $(,)?
        }
    ) => {
        $(#[doc = $doc])*
        #[derive(Debug, Clone, Copy, PartialEq)]
        #[repr(C)]
        $vis struct $ty {
            $(
                $(#[doc = $fdoc])*
                $($(#[doc = ""] #[doc = concat!("Unit: `", $unit, "`.")])?)?
                $fvis $field: $fty,
            )*
        }

        // SAFETY: the struct is `repr(C)` plain data (every field is ZeroCopySend, which the
        // body checks), and `schemas/` mirrors its layout under this type name, which
        // tests/e2e/layout.rs holds to it.
        #[allow(unsafe_code)]
        unsafe impl $crate::ZeroCopySend for $ty {
            $(unsafe fn type_name() -> &'static str {
                $type_name
            })?
            fn __is_zero_copy_send(&self) {
                $($crate::ZeroCopySend::__is_zero_copy_send(&self.$field);)*
            }
        }

        impl $crate::Wire for $ty {
            const ZERO: Self = Self { $($field: <$fty as $crate::Wire>::ZERO),* };
            fn ty() -> $crate::def::Ty {
                $crate::def::Ty::Struct(<Self>::message_def())
            }
            fn write(&self, w: &mut $crate::CdrWriter) {
                $($crate::message!(@write $kind $(($len))? self w $field);)*
            }
            fn read(&mut self, r: &mut $crate::CdrReader, _: &'static str) -> Result<(), $crate::CdrError> {
                #[allow(unused_mut, unused_variables)]
                let mut lengths = $crate::def::Lengths::default();
                $($crate::message!(@read $kind $(($len))? self r lengths $field);)*
                Ok(())
            }
            fn values(&self, out: &mut Vec<f64>) {
                let _ = &out;
                $($crate::message!(@values $kind $(($len))? self out $field);)*
            }
            fn columns(&self, c: $crate::def::Column, labels: &dyn $crate::def::Labels, out: &mut Vec<String>) {
                let _ = (&c, &labels, &out);
                $(
                    $crate::message!(@columns $kind $(($len))? self, c, labels, out, $field,
                        $crate::message!(@unit $($($unit)?)?),
                        $crate::message!(@names $($($names)?)?),
                        $crate::message!(@names $($($units)?)?));
                )*
            }
        }

        impl $ty {
            /// This message's layout, from its one definition.
            pub fn message_def() -> $crate::def::MessageDef {
                $crate::def::MessageDef {
                    name: $name,
                    rust: stringify!($ty),
                    type_name: $crate::message!(@option $($type_name)?),
                    doc: vec![$($doc),*],
                    size: ::core::mem::size_of::<Self>(),
                    align: ::core::mem::align_of::<Self>(),
                    fields: vec![$(
                        $crate::def::FieldDef {
                            name: stringify!($field),
                            doc: vec![$($fdoc),*],
                            unit: $crate::message!(@unit $($($unit)?)?),
                            names: $crate::message!(@names $($($names)?)?),
                            units: $crate::message!(@names $($($units)?)?),
                            ty: match <$fty as $crate::Wire>::ty() {
                                $crate::def::Ty::Array(t, n, _) =>
                                    $crate::def::Ty::Array(t, n, $crate::def::array_len_expr(stringify!($fty))),
                                t => t,
                            },
                            kind: $crate::message!(@kind $kind $(($len))?),
                            offset: ::core::mem::offset_of!(Self, $field),
                            size: ::core::mem::size_of::<$fty>(),
                        }
                    ),*],
                }
            }
        }

        $($crate::message!(@message $ty $name $type_name);)?
    };

    (@message $ty:ident $name:literal $type_name:literal) => {
        impl $crate::Message for $ty {
            const SCHEMA_NAME: &'static str = concat!("lashsim/msg/", $name);
            const TYPE_NAME: &'static str = $type_name;
            fn def() -> $crate::def::MessageDef {
                Self::message_def()
            }
            fn schema() -> &'static str {
                static SCHEMA: ::std::sync::OnceLock<String> = ::std::sync::OnceLock::new();
                SCHEMA.get_or_init(|| $crate::generate::ros2msg(&Self::message_def()))
            }
        }
    };

    (@option) => { None };
    (@option $x:literal) => { Some($x) };
    (@unit) => { "" };
    (@unit $u:literal) => { $u };
    (@names) => { &[] };
    (@names $n:expr) => { $n };
    (@kind data) => { $crate::def::Kind::Data };
    (@kind flag) => { $crate::def::Kind::Flag };
    (@kind pad) => { $crate::def::Kind::Pad };
    (@kind len) => { $crate::def::Kind::Len };
    (@kind seq ($len:ident)) => { $crate::def::Kind::Seq(stringify!($len)) };
    (@kind text) => { $crate::def::Kind::Text };

    (@write data $s:ident $w:ident $f:ident) => { $crate::Wire::write(&$s.$f, $w) };
    (@write flag $s:ident $w:ident $f:ident) => { $w.bool($s.$f != 0) };
    (@write pad $s:ident $w:ident $f:ident) => {};
    (@write text $s:ident $w:ident $f:ident) => { $w.string($crate::def::text(&$s.$f)) };
    (@write len $s:ident $w:ident $f:ident) => {};
    (@write seq ($len:ident) $s:ident $w:ident $f:ident) => {{
        let n = ($s.$len as usize).min($s.$f.len());
        $w.u32(n as u32);
        $crate::Wire::write_all(&$s.$f[..n], $w);
    }};

    (@read data $s:ident $r:ident $l:ident $f:ident) => { $crate::Wire::read(&mut $s.$f, $r, stringify!($f))? };
    (@read flag $s:ident $r:ident $l:ident $f:ident) => { $s.$f = $r.bool(stringify!($f))? as u8 };
    (@read pad $s:ident $r:ident $l:ident $f:ident) => {};
    (@read text $s:ident $r:ident $l:ident $f:ident) => { $r.string(&mut $s.$f, stringify!($f))? };
    (@read len $s:ident $r:ident $l:ident $f:ident) => {};
    (@read seq ($len:ident) $s:ident $r:ident $l:ident $f:ident) => {{
        let n = $r.len($s.$f.len(), stringify!($f))?;
        $l.check(stringify!($len), n, stringify!($f))?;
        $s.$len = n as _;
        $crate::Wire::read_all(&mut $s.$f[..n], $r, stringify!($f))?;
    }};

    (@values data $s:ident $o:ident $f:ident) => { $crate::Wire::values(&$s.$f, $o) };
    (@values flag $s:ident $o:ident $f:ident) => { $o.push(($s.$f != 0) as u8 as f64) };
    (@values pad $s:ident $o:ident $f:ident) => {};
    (@values text $s:ident $o:ident $f:ident) => {};
    (@values len $s:ident $o:ident $f:ident) => {};
    (@values seq ($len:ident) $s:ident $o:ident $f:ident) => {{
        let n = ($s.$len as usize).min($s.$f.len());
        for x in &$s.$f[..n] {
            $crate::Wire::values(x, $o);
        }
    }};

    (@columns data $s:ident, $c:ident, $l:ident, $o:ident, $f:ident, $unit:expr, $names:expr, $units:expr) => {
        $crate::Wire::columns(&$s.$f,
            $crate::def::Column { prefix: $c.prefix, name: stringify!($f), unit: $unit, names: $names, units: $units },
            $l, $o)
    };
    (@columns flag $s:ident, $c:ident, $l:ident, $o:ident, $f:ident, $unit:expr, $names:expr, $units:expr) => {
        $o.push($crate::def::column_name($c.prefix, stringify!($f), if $unit.is_empty() { "bool" } else { $unit }))
    };
    (@columns pad $s:ident, $c:ident, $l:ident, $o:ident, $f:ident, $unit:expr, $names:expr, $units:expr) => {};
    (@columns text $s:ident, $c:ident, $l:ident, $o:ident, $f:ident, $unit:expr, $names:expr, $units:expr) => {};
    (@columns len $s:ident, $c:ident, $l:ident, $o:ident, $f:ident, $unit:expr, $names:expr, $units:expr) => {};
    (@columns seq ($len:ident) $s:ident, $c:ident, $l:ident, $o:ident, $f:ident, $unit:expr, $names:expr, $units:expr) => {{
        let n = ($s.$len as usize).min($s.$f.len());
        $crate::def::seq_columns(&$s.$f[..n], $c, $l, $o, stringify!($f), $unit)
    }};
}
