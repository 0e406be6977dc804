//! A fast, deterministic hasher for the crate's hash maps on hot paths whose keys come from
//! the crate itself (prism indices, pair of them), not from an adversary: the multiply-rotate
//! word hash of rustc's `FxHasher`. With the standard `RandomState` (SipHash-1-3) the measuring
//! order's passes over the total-station rows of the 104 MB drive took 39–43 ms of wasm CPU on
//! a fresh instance (6.3 ms warm), with this 28–30 ms (3.8 ms warm; docs/performance.md "Round 2
//! session 5"). Only lookups and insertions change speed: every use iterates in an
//! order-independent way or not at all.

use std::collections::{HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// The multiplier of rustc's `FxHasher` (64-bit).
const K: u64 = 0xf135_7aea_2e62_a9c5;

/// Word-at-a-time multiply-rotate hasher.
#[derive(Debug, Default, Clone, Copy)]
pub struct FastHasher {
    hash: u64,
}

impl FastHasher {
    fn add(&mut self, w: u64) {
        self.hash = (self.hash.rotate_left(26) ^ w).wrapping_mul(K);
    }
}

impl Hasher for FastHasher {
    fn write(&mut self, bytes: &[u8]) {
        let mut it = bytes.chunks_exact(8);
        for c in &mut it {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            self.add(u64::from_le_bytes(w));
        }
        let rest = it.remainder();
        if !rest.is_empty() {
            let mut w = [0u8; 8];
            w[..rest.len()].copy_from_slice(rest);
            self.add(u64::from_le_bytes(w) ^ ((rest.len() as u64) << 59));
        }
    }

    fn write_u8(&mut self, i: u8) {
        self.add(u64::from(i));
    }

    fn write_u32(&mut self, i: u32) {
        self.add(u64::from(i));
    }

    fn write_u64(&mut self, i: u64) {
        self.add(i);
    }

    fn write_usize(&mut self, i: usize) {
        self.add(i as u64);
    }

    fn finish(&self) -> u64 {
        // the high bits select hashbrown's group tag: fold the well-mixed high half down too
        self.hash.rotate_left(20)
    }
}

/// A `HashMap` with [`FastHasher`].
pub type FastMap<K, V> = HashMap<K, V, BuildHasherDefault<FastHasher>>;

/// A `HashSet` with [`FastHasher`].
pub type FastSet<T> = HashSet<T, BuildHasherDefault<FastHasher>>;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn maps_small_integers_and_strings() {
        let mut m: FastMap<usize, usize> = FastMap::default();
        for i in 0..10_000 {
            m.insert(i, 2 * i);
        }
        assert_eq!(m.len(), 10_000);
        assert!((0..10_000).all(|i| m.get(&i) == Some(&(2 * i))));
        let mut s: FastSet<&str> = FastSet::default();
        for w in [
            "P1",
            "P2",
            "P10",
            "P1",
            "",
            "a longer name than eight bytes",
        ] {
            s.insert(w);
        }
        assert_eq!(s.len(), 5);
        assert!(s.contains("P10") && !s.contains("P3"));
    }
}
