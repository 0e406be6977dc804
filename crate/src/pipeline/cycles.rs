//! Observation cycles of a total-station log without a `cycle` column (formats.md 1.1
//! "Observation cycles"): the *measuring order* — given by the project's `cycles.order` or
//! learned from the log ([`learn_order`]) — and the rules that split the accepted rows into
//! cycles ([`cycle_starts`]).
//!
//! Everything here is pure and generic over the point type `P` (a prism index in the pipeline,
//! a point name for `shieldpose inspect`); a row is `(point, time in ns)` and the rows are the
//! log's *accepted* rows in file order (rejected rows do not exist for these rules).
//!
//! ```
//! use shieldpose::pipeline::cycles::{cycle_starts, learn_order};
//! let s = 1_000_000_000i64; // ns
//! // Two full cycles P1 P2 P3 (4 s apart, 20 s pause), then one without P1.
//! let rows = [("P1", 0), ("P2", 4 * s), ("P3", 8 * s),
//!             ("P1", 28 * s), ("P2", 32 * s), ("P3", 36 * s),
//!             ("P2", 60 * s), ("P3", 64 * s)];
//! let order = learn_order(&rows, 120 * s).unwrap();
//! assert_eq!(order, ["P1", "P2", "P3"]);
//! assert_eq!(cycle_starts(&rows, 120 * s, Some(&order)), [0, 3, 6]);
//! ```

use crate::fast_hash::{FastMap, FastSet};
use std::hash::Hash;

/// Per ordered pair (a, b) of consecutive accepted rows within `max_gap_ns`: how often b
/// follows a, and the index of its first occurrence.
fn pair_counts<P: Eq + Hash>(
    rows: &[(P, i64)],
    max_gap_ns: i64,
) -> FastMap<(&P, &P), (usize, usize)> {
    let mut counts: FastMap<(&P, &P), (usize, usize)> = FastMap::default();
    for (i, w) in rows.windows(2).enumerate() {
        if w[1].1.saturating_sub(w[0].1) <= max_gap_ns {
            counts.entry((&w[0].0, &w[1].0)).or_insert((0, i)).0 += 1;
        }
    }
    counts
}

/// Twice the median (exact: the median of an even count is the mean of the two middle values).
fn twice_median(v: &[i64]) -> i128 {
    let o = crate::order::order_by(v.len(), |i| crate::order::i64_key(v[i]));
    let n = v.len();
    if n % 2 == 1 {
        2 * i128::from(v[o[n / 2]])
    } else {
        i128::from(v[o[n / 2 - 1]]) + i128::from(v[o[n / 2]])
    }
}

/// The measuring order learned from a log (formats.md 1.1 "Observation cycles"), or `None`
/// when the log has no round.
///
/// Each point's successor is the point that most often follows it in the next accepted row
/// within `max_gap_ns` (a gap of exactly `max_gap_ns` is within; ties: the pair seen first). A
/// point followed by itself counts like any other pair. When these successors form one round
/// through all the points of the log (no point its own successor, none without a successor),
/// the order is that round, started after the step whose median time gap (over the step's
/// occurrences within `max_gap_ns`) is the largest — the pause between cycles; ties: the first
/// such step counted from the log's first point.
///
/// `rows`: `(point, time ns)` of the accepted rows in file order.
pub fn learn_order<P: Clone + Eq + Hash>(rows: &[(P, i64)], max_gap_ns: i64) -> Option<Vec<P>> {
    let first = &rows.first()?.0;
    let counts = pair_counts(rows, max_gap_ns);
    // Successor of each point: the most frequent follower, ties to the pair seen first.
    let mut succ: FastMap<&P, (&P, usize, usize)> = FastMap::default();
    for (&(a, b), &(n, at)) in &counts {
        match succ.get(a) {
            Some(&(_, m, first_at)) if m > n || (m == n && first_at < at) => {}
            _ => {
                succ.insert(a, (b, n, at));
            }
        }
    }
    let mut points: Vec<&P> = Vec::new();
    {
        let mut seen = FastSet::default();
        for (p, _) in rows {
            if seen.insert(p) {
                points.push(p);
            }
        }
    }
    // The round from the log's first point: it must visit every point once and come back.
    let n = points.len();
    let mut walk: Vec<&P> = Vec::with_capacity(n);
    let mut visited = FastSet::default();
    let mut p = first;
    for _ in 0..n {
        if !visited.insert(p) {
            return None;
        }
        walk.push(p);
        p = succ.get(p)?.0;
    }
    if p != first || walk.len() != n || n < 2 {
        return None;
    }
    // The time gaps of each step of the round (a -> succ(a)), in walk order.
    let step: FastMap<&P, usize> = walk.iter().enumerate().map(|(i, &a)| (a, i)).collect();
    let mut gaps: Vec<Vec<i64>> = vec![Vec::new(); n];
    for w in rows.windows(2) {
        let dt = w[1].1.saturating_sub(w[0].1);
        if dt <= max_gap_ns {
            if let Some(&i) = step.get(&w[0].0) {
                if walk[(i + 1) % n] == &w[1].0 {
                    gaps[i].push(dt);
                }
            }
        }
    }
    let mut best: Option<(usize, i128)> = None;
    for (i, g) in gaps.iter().enumerate() {
        let m = twice_median(g);
        if best.is_none_or(|(_, b)| m > b) {
            best = Some((i, m));
        }
    }
    let start = best.map_or(0, |(i, _)| i + 1);
    Some((0..n).map(|k| walk[(start + k) % n].clone()).collect())
}

/// A given order (`cycles.order`) completed with the log's other points in order of first
/// appearance (a point listed twice keeps its first place).
pub fn complete_order<P: Clone + Eq + Hash>(given: &[P], rows: &[(P, i64)]) -> Vec<P> {
    let mut seen = FastSet::default();
    let mut order = Vec::new();
    for p in given.iter().chain(rows.iter().map(|(p, _)| p)) {
        if seen.insert(p) {
            order.push(p.clone());
        }
    }
    order
}

/// The measuring order a run splits by: `given` (completed by [`complete_order`]) when the
/// project has `cycles.order`, else the learned one ([`learn_order`]); `None` — version 1's
/// rule — when `repeat` (`"cycles": {"split": "repeat"}`) or when the log has no round.
pub fn measuring_order<P: Clone + Eq + Hash>(
    rows: &[(P, i64)],
    max_gap_ns: i64,
    given: Option<&[P]>,
    repeat: bool,
) -> Option<Vec<P>> {
    if repeat {
        return None;
    }
    match given {
        Some(g) => Some(complete_order(g, rows)),
        None => learn_order(rows, max_gap_ns),
    }
}

/// The index of each cycle's first row. A new cycle starts at the first row, at a row more
/// than `max_gap_ns` after the previous accepted row, and
/// - with a measuring order: at a row whose point does not come after the previous row's point
///   in it (the same point again, or one earlier in the order);
/// - without (`None`, version 1's rule): at a row whose point the current cycle already has.
///
/// A point missing from `order` counts as coming after every listed point (in the pipeline the
/// order always holds every point of the log).
pub fn cycle_starts<P: Eq + Hash>(
    rows: &[(P, i64)],
    max_gap_ns: i64,
    order: Option<&[P]>,
) -> Vec<usize> {
    let mut starts = Vec::new();
    if rows.is_empty() {
        return starts;
    }
    starts.push(0);
    match order {
        Some(order) => {
            let pos: FastMap<&P, usize> = order.iter().enumerate().map(|(i, p)| (p, i)).collect();
            let at = |p: &P| pos.get(p).copied().unwrap_or(order.len());
            for (i, w) in rows.windows(2).enumerate() {
                if w[1].1.saturating_sub(w[0].1) > max_gap_ns || at(&w[1].0) <= at(&w[0].0) {
                    starts.push(i + 1);
                }
            }
        }
        None => {
            let mut current: Vec<&P> = vec![&rows[0].0];
            for (i, w) in rows.windows(2).enumerate() {
                if w[1].1.saturating_sub(w[0].1) > max_gap_ns || current.contains(&&w[1].0) {
                    starts.push(i + 1);
                    current.clear();
                }
                current.push(&w[1].0);
            }
        }
    }
    starts
}

#[cfg(test)]
mod tests {
    use super::*;

    const S: i64 = 1_000_000_000;

    fn rows(spec: &[(&'static str, i64)]) -> Vec<(&'static str, i64)> {
        spec.iter().map(|&(p, t)| (p, t * S)).collect()
    }

    #[test]
    fn twice_median_exact() {
        assert_eq!(twice_median(&[5, 1, 3]), 6);
        assert_eq!(twice_median(&[4, 1, 3, 10]), 7);
        assert_eq!(
            twice_median(&[i64::MAX, i64::MAX]),
            2 * i128::from(i64::MAX)
        );
    }

    #[test]
    fn round_and_its_start() {
        // P2 P3 P1 measured in turn, the pause after P1: the order starts at P2 although the
        // log starts at P3.
        let r = rows(&[
            ("P3", 0),
            ("P1", 3),
            ("P2", 30),
            ("P3", 33),
            ("P1", 36),
            ("P2", 60),
            ("P3", 63),
        ]);
        assert_eq!(learn_order(&r, 120 * S).unwrap(), ["P2", "P3", "P1"]);
        assert_eq!(
            cycle_starts(&r, 120 * S, Some(&["P2", "P3", "P1"])),
            [0, 2, 5]
        );
        // v1's rule on the same rows.
        assert_eq!(cycle_starts(&r, 120 * S, None), [0, 3, 6]);
    }

    #[test]
    fn no_round() {
        // A point without a successor (P3 only ever before a gap).
        let r = rows(&[("P1", 0), ("P2", 5), ("P1", 10), ("P2", 15), ("P3", 200)]);
        assert_eq!(learn_order(&r, 120 * S), None);
        // A point its own most frequent successor.
        let r = rows(&[
            ("P1", 0),
            ("P1", 1),
            ("P2", 2),
            ("P1", 10),
            ("P1", 11),
            ("P2", 12),
        ]);
        assert_eq!(learn_order(&r, 120 * S), None);
        // Two rounds (P1 <-> P2, P3 <-> P4) are not one round through all points.
        let r = rows(&[
            ("P1", 0),
            ("P2", 1),
            ("P1", 2),
            ("P3", 3),
            ("P4", 4),
            ("P3", 5),
            ("P4", 6),
            ("P3", 7),
        ]);
        assert_eq!(learn_order(&r, 120 * S), None);
        // One point, and no rows.
        assert_eq!(learn_order(&rows(&[("P1", 0), ("P1", 1)]), 120 * S), None);
        assert_eq!(learn_order::<&str>(&[], 120 * S), None);
    }

    #[test]
    fn successor_ties_go_to_the_pair_seen_first() {
        // P1 is followed by P2 once and by P3 once; P1 -> P3 is seen first.
        let r = rows(&[
            ("P1", 0),
            ("P3", 1),
            ("P2", 2),
            ("P1", 10),
            ("P2", 11),
            ("P3", 12),
            ("P2", 13),
            ("P1", 20),
        ]);
        // Successors: P1 -> P3 (tie, first), P3 -> P2 (2), P2 -> P1 (2 vs P3 once).
        assert_eq!(learn_order(&r, 120 * S).unwrap(), ["P1", "P3", "P2"]);
    }

    #[test]
    fn exactly_max_gap_is_within() {
        let r = rows(&[("A", 0), ("B", 1), ("A", 121), ("B", 122)]);
        assert_eq!(learn_order(&r, 120 * S).unwrap(), ["A", "B"]);
        let r = rows(&[("A", 0), ("B", 1), ("A", 122), ("B", 123)]);
        assert_eq!(learn_order(&r, 120 * S), None);
        assert_eq!(cycle_starts(&r, 120 * S, Some(&["A", "B"])), [0, 2]);
    }

    #[test]
    fn given_order_completed_by_first_appearance() {
        let r = rows(&[("P4", 0), ("P1", 1), ("P3", 2), ("P2", 3)]);
        assert_eq!(complete_order(&["P3", "P2"], &r), ["P3", "P2", "P4", "P1"]);
        assert_eq!(measuring_order(&r, S, Some(&["P3", "P2"]), true), None);
        assert_eq!(measuring_order(&r, 120 * S, None, false), None);
        assert_eq!(
            cycle_starts(&r, 120 * S, Some(&["P3", "P2", "P4", "P1"])),
            [0, 2]
        );
    }
}
