//! Little-endian encoding of the checkpoint payload: a writer that also
//! hashes what it writes, and a reader that checks every length against the
//! bytes that are left before it allocates.

use super::fingerprint::Fnv;
use glam::Vec3;
use std::io::{self, Write};

/// Writes little-endian values to `inner`, counting and hashing the bytes.
pub struct Encoder<W: Write> {
    inner: W,
    pub len: u64,
    pub hash: Fnv,
}

impl<W: Write> Encoder<W> {
    pub fn new(inner: W) -> Self {
        Encoder { inner, len: 0, hash: Fnv::new() }
    }
    #[cfg(test)]
    pub fn into_inner(self) -> W {
        self.inner
    }
    pub fn bytes(&mut self, b: &[u8]) -> io::Result<()> {
        self.len += b.len() as u64;
        self.hash.write(b);
        self.inner.write_all(b)
    }
    pub fn u8(&mut self, x: u8) -> io::Result<()> {
        self.bytes(&[x])
    }
    pub fn u32(&mut self, x: u32) -> io::Result<()> {
        self.bytes(&x.to_le_bytes())
    }
    pub fn u64(&mut self, x: u64) -> io::Result<()> {
        self.bytes(&x.to_le_bytes())
    }
    pub fn f64(&mut self, x: f64) -> io::Result<()> {
        self.bytes(&x.to_le_bytes())
    }
    /// A length-prefixed UTF-8 string.
    pub fn str(&mut self, s: &str) -> io::Result<()> {
        self.u64(s.len() as u64)?;
        self.bytes(s.as_bytes())
    }
    /// The components of the vectors (their count is written separately).
    pub fn vec3s(&mut self, v: &[Vec3]) -> io::Result<()> {
        for p in v {
            for x in p.to_array() {
                self.bytes(&x.to_le_bytes())?;
            }
        }
        Ok(())
    }
}

/// Why bytes could not be decoded.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DecodeError {
    /// The data ends too early, reading `what`.
    Truncated { what: &'static str },
    Invalid(String),
}

/// Reads little-endian values from a byte slice.
pub struct Decoder<'a> {
    bytes: &'a [u8],
    pub pos: usize,
}

impl<'a> Decoder<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Decoder { bytes, pos: 0 }
    }
    pub fn remaining(&self) -> usize {
        self.bytes.len() - self.pos
    }
    pub fn take(&mut self, n: usize, what: &'static str) -> Result<&'a [u8], DecodeError> {
        if n > self.remaining() {
            return Err(DecodeError::Truncated { what });
        }
        let s = &self.bytes[self.pos..self.pos + n];
        self.pos += n;
        Ok(s)
    }
    fn array<const N: usize>(&mut self, what: &'static str) -> Result<[u8; N], DecodeError> {
        let mut a = [0u8; N];
        a.copy_from_slice(self.take(N, what)?);
        Ok(a)
    }
    pub fn u8(&mut self, what: &'static str) -> Result<u8, DecodeError> {
        Ok(self.array::<1>(what)?[0])
    }
    pub fn u32(&mut self, what: &'static str) -> Result<u32, DecodeError> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
    pub fn u64(&mut self, what: &'static str) -> Result<u64, DecodeError> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
    pub fn f64(&mut self, what: &'static str) -> Result<f64, DecodeError> {
        Ok(f64::from_le_bytes(self.array(what)?))
    }
    /// A count of items of `size` bytes each that must fit in what is left.
    pub fn count(&mut self, size: usize, what: &'static str) -> Result<usize, DecodeError> {
        let n = self.u64(what)?;
        match usize::try_from(n).ok().and_then(|n| n.checked_mul(size.max(1)).map(|b| (n, b))) {
            Some((n, bytes)) if bytes <= self.remaining() => Ok(n),
            _ => Err(DecodeError::Truncated { what }),
        }
    }
    pub fn str(&mut self, what: &'static str) -> Result<String, DecodeError> {
        let n = self.count(1, what)?;
        let b = self.take(n, what)?;
        String::from_utf8(b.to_vec()).map_err(|_| DecodeError::Invalid(format!("{what} is not UTF-8 text")))
    }
    pub fn vec3s(&mut self, n: usize, what: &'static str) -> Result<Vec<Vec3>, DecodeError> {
        let b = self.take(n.checked_mul(12).ok_or(DecodeError::Truncated { what })?, what)?;
        Ok(b.chunks_exact(12)
            .map(|c| {
                let f = |k: usize| f32::from_le_bytes([c[k], c[k + 1], c[k + 2], c[k + 3]]);
                Vec3::new(f(0), f(4), f(8))
            })
            .collect())
    }
}
