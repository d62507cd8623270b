//! A minimal writer of ROS 2 CDR (XCDR1, little endian), the `cdr` message encoding of MCAP.
//!
//! The payload starts with the 4-byte encapsulation header `00 01 00 00` (CDR_LE); every
//! primitive is aligned to its own size, counted from the first byte after the header;
//! sequences are a `uint32` length followed by their elements; fixed arrays are their elements.

/// Builds one CDR payload.
#[derive(Debug)]
pub struct CdrWriter {
    buf: Vec<u8>,
}

impl Default for CdrWriter {
    fn default() -> Self {
        Self::new()
    }
}

impl CdrWriter {
    /// An empty payload with its encapsulation header.
    pub fn new() -> Self {
        Self { buf: vec![0x00, 0x01, 0x00, 0x00] }
    }
    /// Empty the payload back to its encapsulation header, keeping the allocation.
    pub fn clear(&mut self) {
        self.buf.truncate(4);
    }
    /// The payload so far.
    pub fn as_bytes(&self) -> &[u8] {
        &self.buf
    }
    fn align(&mut self, n: usize) {
        let pos = self.buf.len() - 4;
        let pad = (n - pos % n) % n;
        self.buf.resize(self.buf.len() + pad, 0);
    }
    /// `uint64`.
    pub fn u64(&mut self, x: u64) {
        self.align(8);
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    /// `uint32`.
    pub fn u32(&mut self, x: u32) {
        self.align(4);
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    /// `float64`.
    pub fn f64(&mut self, x: f64) {
        self.align(8);
        self.buf.extend_from_slice(&x.to_le_bytes());
    }
    /// `bool`.
    pub fn bool(&mut self, x: bool) {
        self.buf.push(x as u8);
    }
    /// `uint8`.
    pub fn u8(&mut self, x: u8) {
        self.buf.push(x);
    }
    /// `string`: a `uint32` length counting the terminating NUL, the bytes, the NUL.
    pub fn string(&mut self, s: &str) {
        self.u32(s.len() as u32 + 1);
        self.buf.extend_from_slice(s.as_bytes());
        self.buf.push(0);
    }
    /// `float64[N]`.
    pub fn f64s(&mut self, xs: &[f64]) {
        if xs.is_empty() {
            return;
        }
        // Aligned once, every further element is aligned too.
        self.align(8);
        if cfg!(target_endian = "little") {
            // CDR_LE is the machine's own layout: one copy.
            self.buf.extend_from_slice(bytemuck::cast_slice(xs));
        } else {
            for &x in xs {
                self.buf.extend_from_slice(&x.to_le_bytes());
            }
        }
    }
    /// `float64[]`.
    pub fn seq_f64(&mut self, xs: &[f64]) {
        self.u32(xs.len() as u32);
        self.f64s(xs);
    }
    /// The finished payload.
    pub fn finish(self) -> Vec<u8> {
        self.buf
    }
}

/// Why a payload could not be decoded.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum CdrError {
    /// It does not start with the CDR little-endian encapsulation header.
    #[error("not a little-endian CDR payload (header {0:02x?})")]
    Header(Vec<u8>),
    /// It ends before the field.
    #[error("the payload ends inside `{field}` (at byte {at} of {len})")]
    Short {
        /// The field being read.
        field: &'static str,
        /// Where.
        at: usize,
        /// The payload's length.
        len: usize,
    },
    /// A sequence is longer than the message type can hold.
    #[error("`{field}` holds {n} elements, more than the {max} a message carries")]
    TooLong {
        /// The sequence.
        field: &'static str,
        /// Its length.
        n: usize,
        /// The capacity.
        max: usize,
    },
    /// Two sequences that share one length (`q` and `v`) have different lengths.
    #[error("`{field}` holds {n} elements where the message's other sequence of the same length holds {expected}")]
    LengthMismatch {
        /// The sequence.
        field: &'static str,
        /// Its length.
        n: usize,
        /// The length of the earlier one.
        expected: usize,
    },
}

/// Reads one CDR payload written by [`CdrWriter`].
#[derive(Debug)]
pub struct CdrReader<'a> {
    buf: &'a [u8],
    pos: usize,
}

impl<'a> CdrReader<'a> {
    /// Check the encapsulation header.
    pub fn new(buf: &'a [u8]) -> Result<Self, CdrError> {
        if buf.len() < 4 || buf[..2] != [0x00, 0x01] {
            return Err(CdrError::Header(buf[..buf.len().min(4)].to_vec()));
        }
        Ok(Self { buf, pos: 4 })
    }
    fn take(&mut self, n: usize, align: usize, field: &'static str) -> Result<&'a [u8], CdrError> {
        let rel = self.pos - 4;
        let start = self.pos + (align - rel % align) % align;
        let end = start + n;
        if end > self.buf.len() {
            return Err(CdrError::Short { field, at: start, len: self.buf.len() });
        }
        self.pos = end;
        Ok(&self.buf[start..end])
    }
    /// `uint64`.
    pub fn u64(&mut self, field: &'static str) -> Result<u64, CdrError> {
        Ok(u64::from_le_bytes(self.take(8, 8, field)?.try_into().expect("8 bytes")))
    }
    /// `uint32`.
    pub fn u32(&mut self, field: &'static str) -> Result<u32, CdrError> {
        Ok(u32::from_le_bytes(self.take(4, 4, field)?.try_into().expect("4 bytes")))
    }
    /// `float64`.
    pub fn f64(&mut self, field: &'static str) -> Result<f64, CdrError> {
        Ok(f64::from_le_bytes(self.take(8, 8, field)?.try_into().expect("8 bytes")))
    }
    /// `bool`.
    pub fn bool(&mut self, field: &'static str) -> Result<bool, CdrError> {
        Ok(self.take(1, 1, field)?[0] != 0)
    }
    /// `string` into a NUL-padded field, which must hold it with its NUL.
    pub fn string(&mut self, out: &mut [u8], field: &'static str) -> Result<(), CdrError> {
        let n = self.u32(field)? as usize;
        if n > out.len() {
            return Err(CdrError::TooLong { field, n, max: out.len() });
        }
        let bytes = self.take(n, 1, field)?;
        let text = bytes.strip_suffix(&[0]).unwrap_or(bytes);
        out.fill(0);
        out[..text.len()].copy_from_slice(text);
        Ok(())
    }
    /// `uint8`.
    pub fn u8(&mut self, field: &'static str) -> Result<u8, CdrError> {
        Ok(self.take(1, 1, field)?[0])
    }
    /// `float64[N]` into `out`.
    pub fn f64s(&mut self, out: &mut [f64], field: &'static str) -> Result<(), CdrError> {
        if out.is_empty() {
            return Ok(());
        }
        // Aligned once, the elements follow one another: one bounds check for all of them.
        let bytes = self.take(8 * out.len(), 8, field)?;
        for (x, b) in out.iter_mut().zip(bytes.chunks_exact(8)) {
            *x = f64::from_le_bytes(b.try_into().expect("8 bytes"));
        }
        Ok(())
    }
    /// A sequence's length, checked against the capacity.
    pub fn len(&mut self, max: usize, field: &'static str) -> Result<usize, CdrError> {
        let n = self.u32(field)? as usize;
        if n > max {
            return Err(CdrError::TooLong { field, n, max });
        }
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn alignment_counts_from_after_the_header() {
        let mut w = CdrWriter::new();
        w.bool(true);
        w.f64(1.0);
        let b = w.finish();
        // header (4) + bool (1) + 7 padding + f64 (8)
        assert_eq!(b.len(), 20);
        assert_eq!(&b[..5], &[0, 1, 0, 0, 1]);
        assert_eq!(&b[12..], &1.0f64.to_le_bytes());
    }

    #[test]
    fn reader_reads_what_the_writer_wrote() {
        let mut w = CdrWriter::new();
        w.bool(true);
        w.f64(2.5);
        w.u32(7);
        w.seq_f64(&[1.0, -3.0]);
        let b = w.finish();
        let mut r = CdrReader::new(&b).unwrap();
        assert!(r.bool("a").unwrap());
        assert_eq!(r.f64("b").unwrap(), 2.5);
        assert_eq!(r.u32("c").unwrap(), 7);
        let n = r.len(4, "d").unwrap();
        let mut xs = vec![0.0; n];
        r.f64s(&mut xs, "d").unwrap();
        assert_eq!(xs, [1.0, -3.0]);
        assert!(matches!(r.f64("e"), Err(CdrError::Short { .. })));
        assert!(matches!(CdrReader::new(&[1, 2]), Err(CdrError::Header(_))));
    }
}
