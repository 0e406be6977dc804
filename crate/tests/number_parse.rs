//! The number fast path (`units::fast_decimal`, Clinger's exact case) against the general
//! reader (`str::parse` after the decimal-comma rule) and against `str::parse` itself: the same
//! `f64` bit for bit (negative zero included) and the same rejection, for texts of the log
//! grammar and near it (signs, long digit runs, both separators, exponents, junk). The wasm
//! build's `str::parse` through serde_json (`float_parse::parse_f64_via_json`) against
//! `str::parse`: the same `f64` bit for bit and the same failures, for those texts, for every
//! `f64` written short and long, and for digit runs at the rounding boundaries and the range's
//! ends.

#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use shieldpose::pipeline::float_parse::parse_f64_via_json;
use shieldpose::pipeline::units::{fast_decimal, parse_number, parse_number_general};

/// A text near the number grammar: sign, integer digits, separator, decimals, exponent, junk.
fn number_text() -> impl Strategy<Value = String> {
    (
        prop::sample::select(vec!["", "-", "+", "--", " "]),
        "[0-9]{0,24}",
        prop::sample::select(vec!["", ".", ",", ".", "..", ",."]),
        "[0-9]{0,24}",
        prop::sample::select(vec!["", "", "", "e5", "E-3", "e", "x", "NaN", "inf"]),
    )
        .prop_map(|(s, i, sep, f, e)| format!("{s}{i}{sep}{f}{e}"))
}

fn same(
    a: &Result<f64, impl PartialEq + std::fmt::Debug>,
    b: &Result<f64, impl PartialEq + std::fmt::Debug>,
) -> bool {
    match (a, b) {
        (Ok(x), Ok(y)) => x.to_bits() == y.to_bits(),
        (Err(x), Err(y)) => format!("{x:?}") == format!("{y:?}"),
        _ => false,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(5000))]

    #[test]
    fn fast_path_is_the_general_reader(s in number_text(), dc in any::<bool>()) {
        let (a, b) = (parse_number(&s, dc), parse_number_general(&s, dc));
        prop_assert!(same(&a, &b), "{s:?} dc={dc}: {a:?} vs {b:?}");
    }

    #[test]
    fn fast_path_is_str_parse(s in number_text()) {
        if let Some(v) = fast_decimal(s.as_bytes(), false) {
            let want: f64 = s.parse().expect("the fast path takes only f64 syntax");
            prop_assert_eq!(v.to_bits(), want.to_bits(), "{}", s);
        }
    }

    /// Any `f64` written with 1 to 17 significant digits in plain notation (as logs do).
    #[test]
    fn written_floats_read_back(
        x in prop_oneof![
            -1e15f64..1e15,
            -1.0f64..1.0,
            (any::<i32>(), -30i32..5).prop_map(|(m, e)| f64::from(m) * 10f64.powi(e)),
        ],
        digits in 1usize..18,
        dc in any::<bool>(),
    ) {
        let s = format!("{:.*}", digits, x);
        let (a, b) = (parse_number(&s, dc), parse_number_general(&s, dc));
        prop_assert!(same(&a, &b), "{s:?}: {a:?} vs {b:?}");
        let s = s.replace('.', ",");
        let (a, b) = (parse_number(&s, dc), parse_number_general(&s, dc));
        prop_assert!(same(&a, &b), "{s:?} dc={dc}: {a:?} vs {b:?}");
    }
}

/// `parse_f64_via_json(s)` is `s.parse::<f64>().ok()`, bit for bit (any NaN for a NaN).
fn json_is_str_parse(s: &str) -> Result<(), String> {
    let (a, b) = (parse_f64_via_json(s), s.parse::<f64>().ok());
    let same = match (a, b) {
        (Some(x), Some(y)) => x.to_bits() == y.to_bits() || (x.is_nan() && y.is_nan()),
        (None, None) => true,
        _ => false,
    };
    if same {
        Ok(())
    } else {
        Err(format!("{s:?}: {a:?} vs {b:?}"))
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(5000))]

    #[test]
    fn json_reader_is_str_parse_near_the_grammar(s in number_text(), e in "([eE][+-]?[0-9]{0,4})?") {
        prop_assert!(json_is_str_parse(&s).is_ok(), "{:?}", json_is_str_parse(&s));
        let s = format!("{s}{e}");
        prop_assert!(json_is_str_parse(&s).is_ok(), "{:?}", json_is_str_parse(&s));
    }

    /// Every `f64` (all bit patterns: subnormals, the extremes) written shortest, with 17 and
    /// with 40 significant digits (the exact neighbourhood of the rounding boundary).
    #[test]
    fn json_reader_reads_every_f64_back(bits in any::<u64>()) {
        let x = f64::from_bits(bits);
        for s in [format!("{x:e}"), format!("{x:.16e}"), format!("{x:.39e}"), format!("{x}")] {
            prop_assert!(json_is_str_parse(&s).is_ok(), "{:?}", json_is_str_parse(&s));
        }
    }

    /// Long digit runs with a point anywhere and any exponent (halfway cases, under- and
    /// overflow).
    #[test]
    fn json_reader_is_str_parse_on_long_digit_runs(
        sign in prop::sample::select(vec!["", "-", "+"]),
        int in "[0-9]{0,40}",
        frac in "[0-9]{0,40}",
        exp in -420i32..420,
    ) {
        for s in [format!("{sign}{int}.{frac}e{exp}"), format!("{sign}{int}{frac}E{exp:+}")] {
            prop_assert!(json_is_str_parse(&s).is_ok(), "{:?}", json_is_str_parse(&s));
        }
    }
}

#[test]
fn json_reader_edge_cases() {
    for s in [
        "inf",
        "-Infinity",
        "+INF",
        "infinity",
        "NaN",
        "-nan",
        "+nan",
        "infin",
        "nana",
        ".5",
        "5.",
        "-.5e3",
        ".",
        "",
        "-",
        "+",
        "e5",
        "1e",
        "1e+",
        "1e-",
        "1e+5",
        "1E-05",
        "00012.50",
        "-0",
        "+0",
        "0e999999999",
        "1e999999999",
        "-1e999999999",
        "1e-999999999",
        "1e400",
        "-1e400",
        "1e-400",
        "-1e-400",
        "4.9406564584124654e-324",
        "2.4703282292062327e-324",
        "2.4703282292062328e-324",
        "1.7976931348623157e308",
        "1.7976931348623158e308",
        "1.7976931348623159e308",
        "179769313486231580793728971405301e276",
        "2.2250738585072011e-308",
        "2.2250738585072012e-308",
        "9007199254740993",
        "9007199254740992.9999999999999999999999999",
        "0x10",
        " 1",
        "1 ",
        "1_000",
        "1,5",
        "--1",
        "+-1",
        "1e5.5",
        "1.5.5",
        "١",
        "１",
    ] {
        assert_eq!(json_is_str_parse(s), Ok(()));
    }
}

#[test]
fn edge_cases() {
    for (s, dc) in [
        ("-0.0", false),
        ("-0", false),
        ("+0,000", true),
        ("9007199254740992", false),
        ("9007199254740993", false),
        ("0.9007199254740993", false),
        ("1234567890123456789", false),
        ("1.0000000000000000000000", false),
        ("0.0000000000000000000001", false),
        ("1.", false),
        (".5", false),
        ("1,5", false),
        ("1,5", true),
        ("1.5", true),
        ("1,5,5", true),
        ("", false),
        ("-", false),
        ("0x10", false),
    ] {
        let (a, b) = (parse_number(s, dc), parse_number_general(s, dc));
        assert!(same(&a, &b), "{s:?} dc={dc}: {a:?} vs {b:?}");
    }
    assert_eq!(
        fast_decimal(b"-0.0", false).map(f64::to_bits),
        Some((-0.0f64).to_bits())
    );
    assert_eq!(fast_decimal(b"0.580235", false), Some(0.580235));
    assert_eq!(fast_decimal(b"-6,1527", true), Some(-6.1527));
    // Past the exact case: left to the general reader.
    assert_eq!(fast_decimal(b"9007199254740993", false), None);
    assert_eq!(fast_decimal(b"1e5", false), None);
}
