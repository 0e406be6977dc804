//! Little-endian byte records: the one writer and reader of the binary messages the core hands
//! between its two wasm modules (a parsed design axis, `design_axis::encoding`) and between the
//! two workers of a run (the cycle jobs, `pipeline::run::job_codec`). Numbers are their IEEE /
//! two's-complement bytes (`to_le_bytes`, so floats cross bit for bit), a string is a `u32`
//! length + UTF-8, a flag is one byte 0/1.

use thiserror::Error;

/// Bytes that do not hold what the reader expects at `at`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ByteError {
    #[error("cut short at byte {at}")]
    Truncated { at: usize },
    #[error("unknown {what} tag {tag} at byte {at}")]
    Tag {
        what: &'static str,
        tag: u8,
        at: usize,
    },
    #[error("a text at byte {at} is not UTF-8")]
    Utf8 { at: usize },
}

/// Appends records to a growing buffer.
#[derive(Debug, Default)]
pub struct ByteWriter {
    pub buf: Vec<u8>,
}

impl ByteWriter {
    pub fn with_capacity(n: usize) -> Self {
        ByteWriter {
            buf: Vec::with_capacity(n),
        }
    }
    pub fn u8(&mut self, v: u8) {
        self.buf.push(v);
    }
    pub fn flag(&mut self, v: bool) {
        self.u8(u8::from(v));
    }
    /// A count or length (saturating at `u32::MAX`).
    pub fn u32(&mut self, v: usize) {
        self.buf
            .extend_from_slice(&u32::try_from(v).unwrap_or(u32::MAX).to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn i64(&mut self, v: i64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn f64(&mut self, v: f64) {
        self.buf.extend_from_slice(&v.to_le_bytes());
    }
    pub fn opt_f64(&mut self, v: Option<f64>) {
        self.flag(v.is_some());
        if let Some(v) = v {
            self.f64(v);
        }
    }
    pub fn str(&mut self, s: &str) {
        self.u32(s.len());
        self.buf.extend_from_slice(s.as_bytes());
    }
    pub fn opt_str(&mut self, s: Option<&str>) {
        self.flag(s.is_some());
        if let Some(s) = s {
            self.str(s);
        }
    }
}

/// Reads records in order from `b`, `at` being the next byte.
#[derive(Debug)]
pub struct ByteReader<'a> {
    pub b: &'a [u8],
    pub at: usize,
}

impl<'a> ByteReader<'a> {
    pub fn new(b: &'a [u8]) -> Self {
        ByteReader { b, at: 0 }
    }
    /// Bytes not read yet.
    pub fn left(&self) -> usize {
        self.b.len() - self.at
    }
    pub fn take(&mut self, n: usize) -> Result<&'a [u8], ByteError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.b.len());
        let end = end.ok_or(ByteError::Truncated { at: self.b.len() })?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn arr<const N: usize>(&mut self) -> Result<[u8; N], ByteError> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    pub fn u8(&mut self) -> Result<u8, ByteError> {
        Ok(self.take(1)?[0])
    }
    /// A flag byte; any other value than 0 or 1 is a bad `what` tag.
    pub fn flag(&mut self, what: &'static str) -> Result<bool, ByteError> {
        let at = self.at;
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            tag => Err(ByteError::Tag { what, tag, at }),
        }
    }
    pub fn u32(&mut self) -> Result<usize, ByteError> {
        Ok(u32::from_le_bytes(self.arr()?) as usize)
    }
    /// A count of items of at least `min_bytes` each, bounded by what is left (so that a bad
    /// count cannot ask for a huge allocation).
    pub fn count(&mut self, min_bytes: usize) -> Result<usize, ByteError> {
        let n = self.u32()?;
        if n.saturating_mul(min_bytes) > self.left() {
            return Err(ByteError::Truncated { at: self.b.len() });
        }
        Ok(n)
    }
    pub fn u64(&mut self) -> Result<u64, ByteError> {
        Ok(u64::from_le_bytes(self.arr()?))
    }
    pub fn i64(&mut self) -> Result<i64, ByteError> {
        Ok(i64::from_le_bytes(self.arr()?))
    }
    pub fn f64(&mut self) -> Result<f64, ByteError> {
        Ok(f64::from_le_bytes(self.arr()?))
    }
    pub fn opt_f64(&mut self, what: &'static str) -> Result<Option<f64>, ByteError> {
        Ok(if self.flag(what)? {
            Some(self.f64()?)
        } else {
            None
        })
    }
    pub fn str(&mut self) -> Result<String, ByteError> {
        let n = self.count(1)?;
        let at = self.at;
        let s = self.take(n)?;
        String::from_utf8(s.to_vec()).map_err(|_| ByteError::Utf8 { at })
    }
    pub fn opt_str(&mut self, what: &'static str) -> Result<Option<String>, ByteError> {
        Ok(if self.flag(what)? {
            Some(self.str()?)
        } else {
            None
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_record_reads_back_bit_for_bit() {
        let mut w = ByteWriter::default();
        w.u8(7);
        w.flag(true);
        w.u32(70_000);
        w.u64(u64::MAX - 3);
        w.i64(-5);
        w.f64(-0.0);
        w.opt_f64(Some(f64::MIN_POSITIVE / 4.0));
        w.opt_f64(None);
        w.str("环 12");
        w.opt_str(None);
        // written by hand: 1 + 1 + 4 + 8 + 8 + 8 + 9 + 1 + (4 + 6) + 1 bytes
        assert_eq!(w.buf.len(), 51);
        assert_eq!(&w.buf[2..6], &[0x70, 0x11, 0x01, 0x00]);
        let mut r = ByteReader::new(&w.buf);
        assert_eq!(r.u8(), Ok(7));
        assert_eq!(r.flag("flag"), Ok(true));
        assert_eq!(r.u32(), Ok(70_000));
        assert_eq!(r.u64(), Ok(u64::MAX - 3));
        assert_eq!(r.i64(), Ok(-5));
        assert_eq!(r.f64().map(f64::to_bits), Ok((-0.0f64).to_bits()));
        assert_eq!(r.opt_f64("o"), Ok(Some(f64::MIN_POSITIVE / 4.0)));
        assert_eq!(r.opt_f64("o"), Ok(None));
        assert_eq!(r.str().as_deref(), Ok("环 12"));
        assert_eq!(r.opt_str("o"), Ok(None));
        assert_eq!(r.left(), 0);
        assert_eq!(r.u8(), Err(ByteError::Truncated { at: 51 }));
    }

    #[test]
    fn bad_bytes_are_errors_at_their_position() {
        let mut r = ByteReader::new(&[1, 2]);
        assert_eq!(r.u8(), Ok(1));
        assert_eq!(
            r.flag("option"),
            Err(ByteError::Tag {
                what: "option",
                tag: 2,
                at: 1
            })
        );
        // a count of 1000 8-byte items in 4 bytes: refused before any allocation
        let mut r = ByteReader::new(&[0xe8, 0x03, 0, 0]);
        assert_eq!(r.count(8), Err(ByteError::Truncated { at: 4 }));
        let mut r = ByteReader::new(&[2, 0, 0, 0, 0xff, 0xfe]);
        assert_eq!(r.str(), Err(ByteError::Utf8 { at: 4 }));
    }
}
