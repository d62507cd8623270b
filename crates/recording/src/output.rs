//! Where commands write, and the rules that keep what is already recorded from being lost:
//!
//! - no command creates, truncates or overwrites a file before every check has passed
//!   ([`check`] runs them all without touching anything, [`create`] runs them again as it
//!   opens the file);
//! - no command overwrites an existing recording unless it is given `--overwrite`;
//! - no command writes its output over one of its own inputs;
//! - a file being written by another lashsim process (which holds an exclusive lock on it
//!   while it writes) is never opened for writing, even with `--overwrite`.
//!
//! A device or FIFO (`/dev/null`, a pipe) is a sink, not a recording: it may be written to
//! without `--overwrite`.

use std::fs::{File, OpenOptions};
use std::io::BufWriter;
use std::os::unix::fs::{FileTypeExt, MetadataExt};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};

/// Whether two paths name the same file: the same device and inode where both exist, else
/// the same absolute path once their directories are resolved.
pub fn same_file(a: &Path, b: &Path) -> bool {
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => x.dev() == y.dev() && x.ino() == y.ino(),
        (Err(_), Err(_)) => resolved(a).is_some_and(|x| resolved(b).is_some_and(|y| x == y)),
        _ => false,
    }
}

/// The directory `path` is in (`.` for a bare file name).
fn parent_dir(path: &Path) -> PathBuf {
    match path.parent().filter(|d| !d.as_os_str().is_empty()) {
        Some(d) => d.to_path_buf(),
        None => PathBuf::from("."),
    }
}

/// `path` with its existing directory resolved (symbolic links and `..` followed).
fn resolved(path: &Path) -> Option<PathBuf> {
    Some(std::fs::canonicalize(parent_dir(path)).ok()?.join(path.file_name()?))
}

/// The nearest existing ancestor of `path`'s directory (the one a create would write into).
fn existing_dir(path: &Path) -> PathBuf {
    let mut dir = parent_dir(path);
    while !dir.exists() {
        match dir.parent().filter(|d| !d.as_os_str().is_empty()) {
            Some(p) => dir = p.to_path_buf(),
            None => return PathBuf::from("."),
        }
    }
    dir
}

/// Whether this process may create files in `dir` (access(2), as the kernel would decide).
fn writable_dir(dir: &Path) -> bool {
    use std::os::unix::ffi::OsStrExt;
    let Ok(c) = std::ffi::CString::new(dir.as_os_str().as_bytes()) else { return false };
    #[allow(unsafe_code)]
    // SAFETY: access(2) reads the NUL-terminated string it is given and nothing else.
    let r = unsafe { libc::access(c.as_ptr(), libc::W_OK | libc::X_OK) };
    r == 0
}

/// Every check on an output `path` of kind `what` ("recording", "summary", ...), touching
/// nothing: it is not a directory, not one of `inputs`, not an existing regular file unless
/// `overwrite`, not being written by another lashsim process, and its directory can be
/// created or written.
pub fn check(path: &Path, what: &str, overwrite: bool, inputs: &[&Path]) -> Result<()> {
    if path.as_os_str().is_empty() {
        bail!("the {what}'s path is empty");
    }
    refuse_inputs(path, what, inputs)?;
    match std::fs::metadata(path) {
        Ok(m) if m.is_dir() => bail!("{}: is a directory, not a file for the {what}", path.display()),
        Ok(m) if m.is_file() => {
            if !overwrite {
                bail!(
                    "{}: exists; nothing was written. Give --overwrite to replace it, or choose another file",
                    path.display()
                );
            }
            if !writable_dir(&existing_dir(path)) && std::fs::OpenOptions::new().write(true).open(path).is_err() {
                bail!("{}: cannot be written (permission denied)", path.display());
            }
            if locked_by_another(path) {
                bail!(
                    "{}: is being written by another lashsim process (a live run or simulation); \
                     nothing was written",
                    path.display()
                );
            }
        }
        Ok(m) if m.file_type().is_fifo() || m.file_type().is_char_device() => {}
        Ok(_) => bail!("{}: is not a regular file, a FIFO or a character device", path.display()),
        Err(_) => {
            let dir = existing_dir(path);
            if !dir.is_dir() {
                bail!("{}: {} is not a directory", path.display(), dir.display());
            }
            if !writable_dir(&dir) {
                bail!("{}: cannot create it: the directory {} is not writable", path.display(), dir.display());
            }
        }
    }
    Ok(())
}

/// `path` is none of `inputs`.
fn refuse_inputs(path: &Path, what: &str, inputs: &[&Path]) -> Result<()> {
    if let Some(input) = inputs.iter().find(|i| same_file(path, i)) {
        bail!(
            "{}: the {what} would be written over {}, an input of this command: choose another file",
            path.display(),
            input.display()
        );
    }
    Ok(())
}

/// Whether another process holds the writer's lock on `path`.
fn locked_by_another(path: &Path) -> bool {
    let Ok(f) = OpenOptions::new().read(true).open(path) else { return false };
    match f.try_lock() {
        Ok(()) => {
            let _ = f.unlock();
            false
        }
        Err(std::fs::TryLockError::WouldBlock) => true,
        Err(_) => false,
    }
}

/// Create (or, with `overwrite`, replace) the output `path` after [`check`] has passed again:
/// its directory is made, a new file is created exclusively (so that two writers racing for
/// one name cannot both get it), an existing one is locked before it is truncated. A regular
/// file stays locked against every other lashsim writer while it is open; a device or FIFO
/// is a sink, written as it is.
pub fn create(path: &Path, what: &str, overwrite: bool, inputs: &[&Path]) -> Result<File> {
    check(path, what, overwrite, inputs)?;
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).with_context(|| format!("{}: cannot create the directory", dir.display()))?;
    }
    let existing = std::fs::metadata(path).ok();
    let regular = existing.as_ref().is_none_or(|m| m.is_file());
    let file = match existing {
        None => OpenOptions::new().write(true).create_new(true).open(path).map_err(|e| {
            if e.kind() == std::io::ErrorKind::AlreadyExists {
                anyhow!("{}: was created by another process a moment ago; nothing was written", path.display())
            } else {
                anyhow!("{}: cannot create the {what}: {e}", path.display())
            }
        })?,
        Some(_) => OpenOptions::new()
            .write(true)
            .open(path)
            .with_context(|| format!("{}: cannot open the {what} for writing", path.display()))?,
    };
    if regular {
        match file.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => bail!(
                "{}: is being written by another lashsim process (a live run or simulation); nothing was written",
                path.display()
            ),
            Err(std::fs::TryLockError::Error(e)) => bail!("{}: cannot lock the {what}: {e}", path.display()),
        }
        file.set_len(0).with_context(|| format!("{}: cannot truncate the {what}", path.display()))?;
    }
    Ok(file)
}

/// [`create`] behind a large write buffer.
pub fn create_buffered(path: &Path, what: &str, overwrite: bool, inputs: &[&Path]) -> Result<BufWriter<File>> {
    Ok(BufWriter::with_capacity(1 << 20, create(path, what, overwrite, inputs)?))
}

/// Write `text` to `path` all at once: into a temporary file beside it, renamed over it when
/// complete, so that a failure leaves the old file (or none) and never half a file. The
/// directory must exist.
pub fn write_atomic(path: &Path, text: &[u8], inputs: &[&Path]) -> Result<()> {
    refuse_inputs(path, "output", inputs)?;
    let mut tmp = path.as_os_str().to_owned();
    tmp.push(format!(".partial-{}", std::process::id()));
    let tmp = PathBuf::from(tmp);
    if let Err(e) = std::fs::write(&tmp, text) {
        let _ = std::fs::remove_file(&tmp);
        return Err(anyhow!("{}: cannot write: {e} (nothing was replaced)", path.display()));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        anyhow!("{}: cannot write: {e} (nothing was replaced)", path.display())
    })
}

pub use lashsim_scenario::check_file_name;
