//! One sort for the crate's orderings outside the solver's hot loop (the columns of a header, the
//! cycles by start, the rings by chainage, the medians of the ring table and of the measuring
//! order's time gaps): each sorts the indices of its items by a `u64` key through
//! [`order_by`], so the wasm holds one instance of the standard library's sort instead of one
//! per element type and comparison (docs/performance.md "Round 2 session 4: the first load").
//!
//! The keys keep the order of the values they stand for: [`f64_key`] is [`f64::total_cmp`]'s
//! order, [`i64_key`] the integers' order. Equal keys keep their items' original order (the
//! index is the second part of the sorted pair), so [`order_by`] is a stable sort.

/// A key whose order is [`f64::total_cmp`]'s: −NaN < −∞ < … < −0 < +0 < … < +∞ < +NaN.
pub fn f64_key(x: f64) -> u64 {
    let b = x.to_bits();
    if b >> 63 == 1 {
        !b
    } else {
        b | (1 << 63)
    }
}

/// A key whose order is the integers' order.
pub fn i64_key(x: i64) -> u64 {
    (x as u64) ^ (1 << 63)
}

/// The indices `0..n` in the order of `key(i)`; equal keys in index order (stable).
pub fn order_by(n: usize, key: impl Fn(usize) -> u64) -> Vec<usize> {
    let mut pairs: Vec<(u64, usize)> = (0..n).map(|i| (key(i), i)).collect();
    sort_pairs(&mut pairs);
    pairs.into_iter().map(|(_, i)| i).collect()
}

/// The one sort: the pairs are distinct (distinct indices), so an unstable sort gives the one
/// order by (key, index).
#[inline(never)]
fn sort_pairs(pairs: &mut [(u64, usize)]) {
    pairs.sort_unstable();
}

/// `items` sorted by `key`, stable (as `sort_by_key` with the value the key stands for).
pub fn sorted_by_key<T>(items: Vec<T>, key: impl Fn(&T) -> u64) -> Vec<T> {
    let order = order_by(items.len(), |i| key(&items[i]));
    let mut slots: Vec<Option<T>> = items.into_iter().map(Some).collect();
    // `order` is a permutation of the indices: every slot is taken once
    order.iter().filter_map(|&i| slots[i].take()).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};

    /// Floats of every kind: signed zeros, infinities, NaNs of both signs and payloads,
    /// subnormals, the extremes, and repeats.
    fn floats(rng: &mut rand::rngs::StdRng, n: usize) -> Vec<f64> {
        let special = [
            0.0,
            -0.0,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
            -f64::NAN,
            f64::from_bits(0x7ff0_0000_0000_0001),
            f64::from_bits(0xfff8_0000_0000_0007),
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            f64::MAX,
            f64::MIN,
            1.5,
            -1.5,
        ];
        (0..n)
            .map(|_| match rng.random_range(0..4) {
                0 => special[rng.random_range(0..special.len())],
                1 => f64::from_bits(rng.random::<u64>()),
                2 => rng.random_range(-3..=3) as f64 * 0.5,
                _ => rng.random_range(-1e6..1e6),
            })
            .collect()
    }

    #[test]
    fn f64_order_is_total_cmp() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(7);
        for n in [0, 1, 2, 3, 17, 200, 1000] {
            let v = floats(&mut rng, n);
            // the truth: std's stable sort of the indices by total_cmp
            let mut want: Vec<usize> = (0..n).collect();
            want.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
            assert_eq!(order_by(n, |i| f64_key(v[i])), want, "n = {n}");
            for a in &v {
                for b in v.iter().take(40) {
                    assert_eq!(f64_key(*a).cmp(&f64_key(*b)), a.total_cmp(b));
                }
            }
        }
    }

    #[test]
    fn i64_order_is_the_integers() {
        let mut rng = rand::rngs::StdRng::seed_from_u64(11);
        let mut v: Vec<i64> = (0..500)
            .map(|k| match k % 3 {
                0 => rng.random(),
                1 => rng.random_range(-5..5),
                _ => [i64::MIN, i64::MAX, 0, -1][rng.random_range(0..4)],
            })
            .collect();
        let mut want: Vec<usize> = (0..v.len()).collect();
        want.sort_by_key(|&i| v[i]);
        assert_eq!(order_by(v.len(), |i| i64_key(v[i])), want);
        let got: Vec<i64> = order_by(v.len(), |i| i64_key(v[i]))
            .into_iter()
            .map(|i| v[i])
            .collect();
        v.sort_unstable();
        assert_eq!(got, v);
    }

    #[test]
    fn sorted_by_key_is_stable() {
        // (key, tag): equal keys keep their input order, as sort_by_key does
        let items: Vec<(u32, char)> =
            vec![(3, 'a'), (1, 'b'), (3, 'c'), (0, 'd'), (1, 'e'), (3, 'f')];
        let mut want = items.clone();
        want.sort_by_key(|x| x.0);
        assert_eq!(sorted_by_key(items, |x| u64::from(x.0)), want);
        assert_eq!(want.iter().map(|x| x.1).collect::<String>(), "dbeacf");
        assert!(sorted_by_key(Vec::<u8>::new(), |&x| u64::from(x)).is_empty());
    }
}
