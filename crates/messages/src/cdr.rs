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
    /// `float64[N]`.
    pub fn f64s(&mut self, xs: &[f64]) {
        if xs.is_empty() {
            return;
        }
        // Aligned once, every further element is aligned too.
        self.align(8);
        self.buf.reserve(8 * xs.len());
        for &x in xs {
            self.buf.extend_from_slice(&x.to_le_bytes());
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
}
