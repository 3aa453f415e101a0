//! The binary encoding of a simulation's changing state, for snapshots (`saltus run
//! --checkpoint-every`, `--resume`).
//!
//! A snapshot is restored into a world freshly built from the same case, so it holds only what
//! changes during a run: each type writes its changing fields in a fixed order ([`Persist::put`])
//! and reads them back in place ([`Persist::get`]), leaving what the case fixes (grids, laws,
//! buffers) as the build made it. Numbers are little-endian; f64 as its bits, so a restored run
//! continues to the bit. Every read checks that the bytes are there: a truncated snapshot is an
//! error, never a panic.

use crate::math::Vec3;
use std::collections::VecDeque;

/// Bytes being written.
#[derive(Default)]
pub struct Writer(pub Vec<u8>);

impl Writer {
    pub fn u64(&mut self, x: u64) {
        self.0.extend_from_slice(&x.to_le_bytes());
    }
    pub fn f64(&mut self, x: f64) {
        self.u64(x.to_bits());
    }
    /// A section tag: a reader that finds another tag names both, which tells a corrupt or
    /// mismatched snapshot from a short one.
    pub fn tag(&mut self, name: &str) {
        self.u64(name.len() as u64);
        self.0.extend_from_slice(name.as_bytes());
    }
}

/// Bytes being read.
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, at: 0 }
    }

    fn take(&mut self, n: usize) -> Result<&'a [u8], String> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.bytes.len());
        let end = end.ok_or_else(|| format!("the snapshot ends early (byte {} of {})", self.at, self.bytes.len()))?;
        let s = &self.bytes[self.at..end];
        self.at = end;
        Ok(s)
    }

    pub fn u64(&mut self) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.take(8)?.try_into().expect("eight bytes")))
    }

    pub fn f64(&mut self) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64()?))
    }

    /// A length that must fit what is left of the snapshot at `unit` bytes an item.
    pub fn len(&mut self, unit: usize) -> Result<usize, String> {
        let n = self.u64()?;
        let left = (self.bytes.len() - self.at) as u64;
        if n.saturating_mul(unit.max(1) as u64) > left {
            return Err(format!("the snapshot claims {n} items at byte {} but holds only {left} bytes more", self.at));
        }
        Ok(n as usize)
    }

    pub fn tag(&mut self, name: &str) -> Result<(), String> {
        let at = self.at;
        let n = self.len(1)?;
        let found = self.take(n)?;
        if found != name.as_bytes() {
            return Err(format!(
                "the snapshot holds '{}' at byte {at} where '{name}' belongs: it was written by another case or is corrupt",
                String::from_utf8_lossy(found)
            ));
        }
        Ok(())
    }

    /// Whether every byte was read.
    pub fn finished(&self) -> bool {
        self.at == self.bytes.len()
    }
}

/// A value whose changing state a snapshot holds.
pub trait Persist {
    fn put(&self, w: &mut Writer);
    /// Reads the state back into `self`.
    fn get(&mut self, r: &mut Reader) -> Result<(), String>;
}

impl Persist for f64 {
    fn put(&self, w: &mut Writer) {
        w.f64(*self);
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        *self = r.f64()?;
        Ok(())
    }
}

impl Persist for u64 {
    fn put(&self, w: &mut Writer) {
        w.u64(*self);
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        *self = r.u64()?;
        Ok(())
    }
}

/// Narrower integers travel as u64 and are range-checked on the way back.
macro_rules! persist_as_u64 {
    ($($t:ty),*) => {$(
        impl Persist for $t {
            fn put(&self, w: &mut Writer) {
                w.u64(*self as u64);
            }
            fn get(&mut self, r: &mut Reader) -> Result<(), String> {
                let x = r.u64()?;
                *self = <$t>::try_from(x).map_err(|_| format!("{x} does not fit a {}", stringify!($t)))?;
                Ok(())
            }
        }
    )*};
}
persist_as_u64!(u8, u32, usize);

impl Persist for i64 {
    fn put(&self, w: &mut Writer) {
        w.u64(*self as u64);
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        *self = r.u64()? as i64;
        Ok(())
    }
}

impl Persist for bool {
    fn put(&self, w: &mut Writer) {
        w.u64(*self as u64);
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        *self = match r.u64()? {
            0 => false,
            1 => true,
            x => return Err(format!("{x} is not a flag (0 or 1)")),
        };
        Ok(())
    }
}

impl Persist for Vec3 {
    fn put(&self, w: &mut Writer) {
        self.iter().for_each(|c| w.f64(*c));
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        for c in self.iter_mut() {
            *c = r.f64()?;
        }
        Ok(())
    }
}

impl<T: Persist, const N: usize> Persist for [T; N] {
    fn put(&self, w: &mut Writer) {
        self.iter().for_each(|x| x.put(w));
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        self.iter_mut().try_for_each(|x| x.get(r))
    }
}

impl<A: Persist, B: Persist> Persist for (A, B) {
    fn put(&self, w: &mut Writer) {
        self.0.put(w);
        self.1.put(w);
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        self.0.get(r)?;
        self.1.get(r)
    }
}

impl<T: Persist + Default> Persist for Option<T> {
    fn put(&self, w: &mut Writer) {
        self.is_some().put(w);
        if let Some(x) = self {
            x.put(w);
        }
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        let mut some = false;
        some.get(r)?;
        *self = if some {
            let mut x = T::default();
            x.get(r)?;
            Some(x)
        } else {
            None
        };
        Ok(())
    }
}

fn put_all<'a, T: Persist + 'a>(w: &mut Writer, len: usize, items: impl Iterator<Item = &'a T>) {
    w.u64(len as u64);
    items.for_each(|x| x.put(w));
}

impl<T: Persist + Default> Persist for Vec<T> {
    fn put(&self, w: &mut Writer) {
        put_all(w, self.len(), self.iter());
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        let n = r.len(8)?;
        self.clear();
        self.resize_with(n, T::default);
        self.iter_mut().try_for_each(|x| x.get(r))
    }
}

impl<T: Persist + Default> Persist for VecDeque<T> {
    fn put(&self, w: &mut Writer) {
        put_all(w, self.len(), self.iter());
    }
    fn get(&mut self, r: &mut Reader) -> Result<(), String> {
        let mut items: Vec<T> = Vec::new();
        items.get(r)?;
        *self = items.into();
        Ok(())
    }
}

/// `Persist` for a struct from the fields that change, in order (used where the fields are
/// visible: the type's own module).
#[macro_export]
macro_rules! persist_fields {
    ($t:ty { $($f:tt),* $(,)? }) => {
        impl $crate::persist::Persist for $t {
            fn put(&self, w: &mut $crate::persist::Writer) {
                $( $crate::persist::Persist::put(&self.$f, w); )*
            }
            fn get(&mut self, r: &mut $crate::persist::Reader) -> Result<(), String> {
                $( $crate::persist::Persist::get(&mut self.$f, r)?; )*
                Ok(())
            }
        }
    };
}

/// FNV-1a, 64 bits: the digest of a case and the checksum of a snapshot's body. Not
/// cryptographic: it tells a changed or damaged file from the one written, nothing more.
pub fn fnv1a(bytes: &[u8]) -> u64 {
    bytes.iter().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ *b as u64).wrapping_mul(0x100_0000_01b3))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default, Debug, PartialEq)]
    struct Sample {
        a: f64,
        b: Vec<Vec3>,
        c: Option<(u32, bool)>,
        d: VecDeque<Vec3>,
        e: [f64; 2],
    }
    persist_fields!(Sample { a, b, c, d, e });

    fn sample() -> Sample {
        Sample {
            a: -0.1 + 1e-17,
            b: vec![Vec3::new(1.0 / 3.0, f64::MIN_POSITIVE, -0.0)],
            c: Some((7, true)),
            d: [Vec3::new(f64::MAX, 2.0, 3.0)].into(),
            e: [f64::INFINITY, 1e-300],
        }
    }

    #[test]
    fn every_value_reads_back_to_the_bit() {
        let mut w = Writer::default();
        sample().put(&mut w);
        let mut back = Sample::default();
        let mut r = Reader::new(&w.0);
        back.get(&mut r).unwrap();
        assert!(r.finished());
        assert_eq!(back, sample());
        assert_eq!(back.b[0].z.to_bits(), (-0.0f64).to_bits(), "the sign of zero survives");
    }

    #[test]
    fn a_truncated_or_retagged_snapshot_is_an_error_at_every_cut() {
        let mut w = Writer::default();
        w.tag("grains");
        sample().put(&mut w);
        for cut in 0..w.0.len() {
            let mut r = Reader::new(&w.0[..cut]);
            let mut back = Sample::default();
            assert!(r.tag("grains").and_then(|_| back.get(&mut r)).is_err(), "cut at {cut}");
        }
        let e = Reader::new(&w.0).tag("flow").unwrap_err();
        assert!(e.contains("'grains'") && e.contains("'flow'"), "{e}");
    }

    #[test]
    fn fnv1a_matches_its_published_test_vectors() {
        // From the FNV reference test suite (Fowler, Noll, Vo).
        assert_eq!(fnv1a(b""), 0xcbf29ce484222325);
        assert_eq!(fnv1a(b"a"), 0xaf63dc4c8601ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x85944171f73967e8);
    }
}
