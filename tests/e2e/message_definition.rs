//! Issue 15: adding a field to a message is a change in one place. A test-only copy of the
//! lashings message with one field more (`temperature`, in K, between `utilisation` and
//! `slack`) is defined with `message!` and nothing else, and every product of the definition
//! follows it: the CDR encoding (decoded by Rust and by the third-party `mcap_ros2` reader from
//! the generated `.msg`), the CSV header and row, the `echo` line, and the C header and Python
//! mirror (each reading the payload's bytes as a subscriber in shared memory would).
#![allow(unsafe_code)]

use crate::common;

use lashsim_messages::{Message, Wire, generate};

lashsim_messages::message! {
    /// One lashing, with a temperature.
    #[message(name = "TestLashing")]
    pub struct TestLashing {
        /// Tension, never negative.
        pub tension: f64 => data["N"],
        /// Force of the lashing on the trailer.
        pub force: [f64; 3] => data["N", names = &["force_x", "force_y", "force_z"]],
        /// Length.
        pub length: f64 => data["m"],
        /// Elongation L - L0.
        pub elongation: f64 => data["m"],
        /// Tension / MSL.
        pub utilisation: f64 => data["1"],
        /// The field this test adds.
        pub temperature: f64 => data["K"],
        /// 1 while slack.
        pub slack: u8 => flag,
        /// Padding, zero.
        pub reserved: [u8; 7] => pad,
        /// Moment of the lashing on the trailer.
        pub moment: [f64; 3] => data["N m", names = &["moment_x", "moment_y", "moment_z"]],
    }
}

lashsim_messages::message! {
    /// Every lashing, with temperatures.
    #[message(name = "TestLashings", type_name = "lashsim::TestLashings::v1")]
    pub struct TestLashings {
        /// Exchange step index.
        pub step: u64 => data,
        /// Simulated time.
        pub t: f64 => data["s", names = &["time"]],
        /// Number of lashings used.
        pub count: u32 => len,
        /// Padding, zero.
        pub reserved: u32 => pad,
        /// One per lashing.
        pub lashings: [TestLashing; 4] => seq(count),
    }
}

fn sample() -> TestLashings {
    let mut m = TestLashings::ZERO;
    m.step = 7;
    m.t = 0.07;
    m.count = 2;
    for (i, l) in m.lashings[..2].iter_mut().enumerate() {
        l.tension = 1000.0 * (i + 1) as f64;
        l.force = [1.0, -2.0, 3.0 + i as f64];
        l.utilisation = 0.25 * (i + 1) as f64;
        l.temperature = 293.15 + i as f64;
        l.slack = i as u8;
        l.moment = [10.0, 20.0, 30.0];
    }
    m
}

/// The payload's bytes as they lie in shared memory.
fn bytes(m: &TestLashings) -> Vec<u8> {
    // SAFETY: `TestLashings` is `repr(C)` plain data with explicit padding fields (no
    // implicit padding: the C and Python checks below would show it as an offset mismatch),
    // so all of its bytes are initialised.
    unsafe { std::slice::from_raw_parts(m as *const TestLashings as *const u8, size_of::<TestLashings>()).to_vec() }
}

struct Ids;
impl lashsim_messages::Labels for Ids {
    fn entry(&self, seq: &str, i: usize) -> (String, Option<String>) {
        match seq {
            "lashings" => (format!("L{}", i + 1), None),
            _ => lashsim_messages::def::Generic.entry(seq, i),
        }
    }
}

#[test]
fn the_added_field_follows_in_cdr_csv_and_echo() {
    let m = sample();
    // CDR: decoded bit for bit, and 8 bytes longer per lashing than without the field.
    let cdr = m.to_cdr();
    assert_eq!(TestLashings::read_cdr(&cdr).unwrap(), m);
    let mut without = lashsim_messages::LashingsMsg::new(0, &lashsim_model::Outputs::default());
    without.count = 2;
    assert_eq!(cdr.len() - without.to_cdr().len(), 2 * 8, "one float64 per used lashing");
    // CSV and echo: the column is there, named by the lashing's id, with its unit and value.
    let names = m.column_names(&Ids);
    let values = m.column_values();
    assert_eq!(names.len(), values.len());
    let at = names.iter().position(|n| n == "L2_temperature_K").expect("a column for the new field");
    assert_eq!(values[at], 294.15);
    assert_eq!(names[at - 1], "L2_utilisation_1");
    assert_eq!(names[at + 1], "L2_slack_bool");
    let mut row = String::new();
    lashsim::fields::csv_row(&values, &mut row);
    assert_eq!(row.split(',').nth(at), Some("294.15"));
    let line = lashsim::fields::echo_line(&names, &values);
    assert!(line.starts_with("step=7 time_s=0.07 L1_tension_N=1000 "), "{line}");
    assert!(line.contains(" L1_temperature_K=293.15 ") && line.contains(" L2_temperature_K=294.15 "), "{line}");
}

#[test]
fn the_added_field_follows_in_msg_c_and_python() {
    let m = sample();
    let def = TestLashings::def();
    let channels = [(def.clone(), "test/lashings")];
    let dir = std::env::temp_dir().join(format!("lashsim-msgdef-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("payload.bin"), bytes(&m)).unwrap();
    std::fs::write(dir.join("payload.cdr"), m.to_cdr()).unwrap();

    // .msg: the field is declared where it is on the wire, and a third-party reader decodes
    // the Rust encoding with it.
    let msg = generate::ros2msg(&def);
    assert!(msg.contains("float64 utilisation  # Tension / MSL. [1]\nfloat64 temperature  # The field this test adds. [K]\nbool slack"), "{msg}");
    std::fs::write(dir.join("TestLashings.msg"), &msg).unwrap();
    let python = common::python();
    let decode = "import sys\nfrom mcap_ros2._dynamic import generate_dynamic\n\
        d = generate_dynamic('lashsim/msg/TestLashings', open(sys.argv[1] + '/TestLashings.msg').read())\n\
        m = d['lashsim/msg/TestLashings'](open(sys.argv[1] + '/payload.cdr', 'rb').read())\n\
        print(' '.join(repr(l.temperature) for l in m.lashings), m.lashings[1].slack, m.lashings[1].moment[2])\n";
    let out = std::process::Command::new(&python).args(["-c", decode]).arg(&dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "293.15 294.15 True 30.0");

    // C: the generated header lays the payload out as Rust does; a C program reading the
    // shared-memory bytes finds the new field.
    std::fs::write(dir.join("test_messages.h"), generate::c_header(&channels)).unwrap();
    let program = "#include <stdio.h>\n#include <stddef.h>\n#include \"test_messages.h\"\n\
        int main(int argc, char** argv) {\n  lashsim_TestLashings m;\n  FILE* f = fopen(argv[1], \"rb\");\n\
        if (!f || fread(&m, sizeof m, 1, f) != 1) return 2;\n\
        printf(\"%zu %zu %zu %.2f %.2f %u\\n\", sizeof(lashsim_TestLashings), offsetof(lashsim_TestLashing, temperature), \
        offsetof(lashsim_TestLashing, moment), m.lashings[0].temperature, m.lashings[1].temperature, (unsigned)m.count);\n  return 0;\n}\n";
    std::fs::write(dir.join("read.c"), program).unwrap();
    let exe = dir.join("read");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".into());
    let build = std::process::Command::new(cc)
        .args(["-std=c11", "-Wall", "-Werror", "-o"])
        .arg(&exe)
        .arg(dir.join("read.c"))
        .output()
        .expect("a C compiler (cc)");
    assert!(build.status.success(), "{}", String::from_utf8_lossy(&build.stderr));
    let out = std::process::Command::new(&exe).arg(dir.join("payload.bin")).output().unwrap();
    assert!(out.status.success());
    let temperature = std::mem::offset_of!(TestLashing, temperature);
    let moment = std::mem::offset_of!(TestLashing, moment);
    let want = format!("{} {temperature} {moment} 293.15 294.15 2", size_of::<TestLashings>());
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), want);

    // Python: the generated ctypes mirror reads the same bytes.
    std::fs::write(dir.join("test_messages.py"), generate::python(&channels)).unwrap();
    let read = "import ctypes, sys\nsys.path.insert(0, sys.argv[1])\nimport test_messages as t\n\
        m = t.TestLashings.from_buffer_copy(open(sys.argv[1] + '/payload.bin', 'rb').read())\n\
        print(ctypes.sizeof(t.TestLashings), t.TestLashing.temperature.offset, t.TestLashing.moment.offset, \
        '%.2f %.2f' % (m.lashings[0].temperature, m.lashings[1].temperature), m.count, t.TestLashings.type_name())\n";
    let out = std::process::Command::new(&python).args(["-c", read]).arg(&dir).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), format!("{want} lashsim::TestLashings::v1"));
    let _ = std::fs::remove_dir_all(&dir);
}
