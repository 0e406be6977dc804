//! Property of the learned measuring order (formats.md 1.1 "Observation cycles"), on the pure
//! core functions: a log of cycles measured in any order of 3–7 prisms, with short steps inside
//! a cycle and a longer pause between cycles, from which at most one row per cycle is missing
//! (in fewer than a third of the cycles), gives back exactly the cycles it was built from — the
//! learned order is the true one and every cycle holds its own remaining rows, no more.
// Host only (proptest is a host dev-dependency; `wasm-pack test` builds every test target).
#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use shieldpose::pipeline::cycles::{cycle_starts, learn_order};

const S: i64 = 1_000_000_000;

prop_compose! {
    /// (measuring order, per cycle: the prism missing, or none; step gaps, ms).
    fn arb_log()(n in 3usize..8, cycles in 6usize..40)
               (order in Just((0..n).collect::<Vec<usize>>()).prop_shuffle(),
                missing in proptest::collection::vec(proptest::option::weighted(0.2, 0..n), cycles),
                steps in proptest::collection::vec(3_000i64..6_000, n * cycles),
                pauses in proptest::collection::vec(15_000i64..25_000, cycles))
               -> (Vec<usize>, Vec<Option<usize>>, Vec<i64>, Vec<i64>) {
        (order, missing, steps, pauses)
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn missing_rows_change_only_their_own_cycle((order, missing, steps, pauses) in arb_log()) {
        let (n, cycles) = (order.len(), missing.len());
        let deleted = missing.iter().flatten().count();
        prop_assume!(3 * deleted < cycles - 1);
        // Rows (prism, ns) and the index of each cycle's first remaining row.
        let (mut rows, mut want) = (Vec::new(), Vec::new());
        let mut t = 0i64;
        for k in 0..cycles {
            want.push(rows.len());
            for (j, &p) in order.iter().enumerate() {
                if missing[k] != Some(j) {
                    rows.push((p, t * 1_000_000));
                }
                t += if j + 1 < n { steps[k * n + j] } else { pauses[k] };
            }
        }
        prop_assert_eq!(learn_order(&rows, 120 * S), Some(order.clone()));
        prop_assert_eq!(cycle_starts(&rows, 120 * S, Some(&order)), want);
    }
}
