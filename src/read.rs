//! Reading recordings back: the file is memory-mapped, so that only the pages a reader
//! touches are read (the summary of a long recording is at its end).

use std::path::Path;

use anyhow::{Context, Result};

/// A recording mapped into memory.
pub fn map(path: &Path) -> Result<memmap2::Mmap> {
    let f = std::fs::File::open(path).with_context(|| format!("{}: cannot open the recording", path.display()))?;
    #[allow(unsafe_code)]
    // SAFETY: the map is read-only. Another process truncating the file while it is mapped
    // would fault on access; lashsim's readers open finished recordings, and the one it may
    // read while it grows (a live run) is read through the file, not the map.
    let m = unsafe { memmap2::Mmap::map(&f) }.with_context(|| format!("{}: cannot map the recording", path.display()))?;
    Ok(m)
}
