//! `float_text::push_f64` (ryu's digits laid out as `{}` lays them out) against `{}` itself,
//! byte for byte: random bit patterns (so every exponent, subnormals included), values of the
//! sizes the results have (coordinates, millimetres, degrees, tiny sigmas), integers, powers of
//! ten and the edges (±0, the smallest subnormal, `MIN_POSITIVE`, `MAX`, NaN, ±inf).

#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use shieldpose::pipeline::float_text::push_f64;

fn check(v: f64) -> Result<(), TestCaseError> {
    let mut got = String::from("x,");
    push_f64(&mut got, v);
    prop_assert_eq!(&got[2..], format!("{v}"), "bits {:#x}", v.to_bits());
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(100_000))]

    #[test]
    fn any_bits(bits in any::<u64>()) {
        check(f64::from_bits(bits))?;
    }

    #[test]
    fn result_sized(v in prop_oneof![
        -1e5f64..1e5,
        -1.0f64..1.0,
        -1e-6f64..1e-6,
        (any::<i64>(), -25i32..25).prop_map(|(m, e)| (m >> 11) as f64 * 10f64.powi(e)),
    ]) {
        check(v)?;
    }
}

#[test]
fn edges() {
    let mut cases = vec![
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.1,
        0.3,
        1e-7,
        1e16,
        1e21,
        1e22,
        1e23,
        123456789012345680.0,
        5e-324,
        -5e-324,
        f64::MIN_POSITIVE,
        f64::MAX,
        f64::MIN,
        f64::EPSILON,
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        28176.0419,
        0.580235,
        9007199254740993.0,
    ];
    for e in -330..310 {
        cases.push(10f64.powi(e));
        cases.push(-(2f64.powi(e.clamp(-1074, 1023))));
    }
    for k in 0..2000 {
        cases.push(k as f64 * 0.001);
        cases.push(f64::from_bits(k));
        cases.push(f64::from_bits(f64::MAX.to_bits() - k));
    }
    for v in cases {
        check(v).unwrap();
    }
}
