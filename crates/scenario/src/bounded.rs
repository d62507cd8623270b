//! Reads of text inputs that are always bounded: a regular file (or standard input) of at most
//! a documented size. `/dev/zero`, `/dev/urandom`, a FIFO or a directory given where a file is
//! expected is refused at once, never read without end (docs/reliability.md, "Bounded reads").

use std::io::Read as _;
use std::path::Path;

/// The largest configuration text read: a scenario, a cargo unit, a sweep file, a zenoh
/// configuration, a sweep's case file or manifest, the resolved run a node takes on standard
/// input. The paper's scenario is 9 kB; a sweep of 10 000 cases' manifest is under 2 MB.
pub const CONFIG_LIMIT: u64 = 16 << 20;
/// The largest data text read: an RAO table or a motion CSV. A motion CSV of one hour at
/// 100 Hz with heave, roll and pitch is about 30 MB.
pub const DATA_LIMIT: u64 = 256 << 20;

/// The text of the file at `path`, `what` it is for messages (e.g. "the scenario"), if it is a
/// regular file of at most `limit` bytes of UTF-8. The error names the file and the reason.
pub fn read_text(path: &Path, what: &str, limit: u64) -> Result<String, String> {
    use std::os::unix::fs::OpenOptionsExt as _;
    let p = path.display();
    // Looked at before it is opened (opening a FIFO waits for its writer), and opened so that
    // it cannot wait either (no effect on a regular file), then looked at again.
    let refuse = |m: &std::fs::Metadata| -> Result<(), String> {
        if m.is_file() {
            return Ok(());
        }
        let kind = if m.is_dir() { "a directory" } else { "not a regular file (a FIFO, socket or device)" };
        Err(format!("{p}: is {kind}; {what} is read from a regular file"))
    };
    refuse(&std::fs::metadata(path).map_err(|e| format!("{p}: cannot read {what}: {e}"))?)?;
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK)
        .open(path)
        .map_err(|e| format!("{p}: cannot read {what}: {e}"))?;
    let m = file.metadata().map_err(|e| format!("{p}: cannot read {what}: {e}"))?;
    refuse(&m)?;
    if m.len() > limit {
        return Err(format!("{p}: {} bytes: {what} is at most {} bytes", m.len(), limit));
    }
    read_to_limit(file, &p.to_string(), what, limit)
}

/// All of `r` as UTF-8 text, if it ends within `limit` bytes.
pub fn read_to_limit(r: impl std::io::Read, name: &str, what: &str, limit: u64) -> Result<String, String> {
    let mut bytes = Vec::new();
    r.take(limit + 1).read_to_end(&mut bytes).map_err(|e| format!("{name}: cannot read {what}: {e}"))?;
    if bytes.len() as u64 > limit {
        return Err(format!("{name}: more than {limit} bytes: {what} is at most {limit} bytes"));
    }
    String::from_utf8(bytes)
        .map_err(|e| format!("{name}: {what} is not UTF-8 text (byte {} is not valid)", e.utf8_error().valid_up_to()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_directories_and_long_files_are_refused_by_name() {
        for dev in ["/dev/zero", "/dev/urandom", "/dev/null"] {
            let e = read_text(Path::new(dev), "the scenario", CONFIG_LIMIT).unwrap_err();
            assert!(e.starts_with(dev) && e.contains("not a regular file"), "{e}");
        }
        let e = read_text(Path::new("/"), "the scenario", CONFIG_LIMIT).unwrap_err();
        assert!(e.contains("is a directory"), "{e}");
        let dir = std::env::temp_dir().join(format!("lashsim-bounded-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("long.toml");
        std::fs::write(&f, "x".repeat(101)).unwrap();
        let e = read_text(&f, "the scenario", 100).unwrap_err();
        assert!(e.contains("101 bytes: the scenario is at most 100 bytes"), "{e}");
        assert_eq!(read_text(&f, "the scenario", 101).unwrap().len(), 101);
        std::fs::write(&f, [b'a', 0xff, b'b']).unwrap();
        let e = read_text(&f, "the scenario", 100).unwrap_err();
        assert!(e.contains("not UTF-8 text (byte 1"), "{e}");
        let e = read_to_limit(std::io::repeat(0), "standard input", "the resolved run", 1000).unwrap_err();
        assert!(e.contains("more than 1000 bytes"), "{e}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}
