//! The ISO time reader's prefix cache (`time::IsoCache`: a row that repeats the last row's
//! `YYYY-MM-DDTHH:MM:SS` reads only its fraction and zone) against the reader before it, kept
//! here verbatim as the reference: for sequences of times that share dates and seconds, with
//! fractions, zones, invalid dates and junk, the cached reader (through `TimeRules::read`, as
//! the logs use it) and the uncached one give what the old reader gives.

#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
use shieldpose::pipeline::parse_time_ns;
use shieldpose::pipeline::timefmt::{parse_decimal_scaled, TimeRules, TimeState};
use shieldpose::pipeline::TimeKind;

/// The reader before the cache (`parse_time_cached` without its cache): ISO first when index
/// 4 is `-`, else a decimal number, else ISO.
fn old_parse(s: &str, dc: bool) -> Option<(i64, TimeKind)> {
    let b = s.as_bytes();
    if b.len() >= 19 && b[4] == b'-' {
        return parse_iso_with(s, None).map(|(ns, _)| (ns, TimeKind::Iso));
    }
    if let Some((ns, _)) = parse_decimal_scaled(s, dc, 9) {
        return Some((ns, TimeKind::Numeric));
    }
    parse_iso_with(s, None).map(|(ns, _)| (ns, TimeKind::Iso))
}

// ---- the old reader, verbatim ----
fn digits(s: &[u8], n: usize) -> Option<i64> {
    if s.len() < n || !s[..n].iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(s[..n].iter().fold(0i64, |a, b| a * 10 + (b - b'0') as i64))
}
fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}
fn days_in_month(y: i64, m: i64) -> i64 {
    match m {
        2 if (y % 4 == 0 && y % 100 != 0) || y % 400 == 0 => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}
fn parse_iso_with(s: &str, days: Option<i64>) -> Option<(i64, i64)> {
    let b = s.as_bytes();
    if b.len() < 19
        || b[4] != b'-'
        || b[7] != b'-'
        || !matches!(b[10], b'T' | b't' | b' ')
        || b[13] != b':'
        || b[16] != b':'
    {
        return None;
    }
    let days = match days {
        Some(d) => d,
        None => {
            let year = digits(b, 4)?;
            let (month, day) = (digits(&b[5..], 2)?, digits(&b[8..], 2)?);
            if !(1..=12).contains(&month) || day < 1 || day > days_in_month(year, month) {
                return None;
            }
            days_from_civil(year, month, day)
        }
    };
    let (hour, minute, second) = (
        digits(&b[11..], 2)?,
        digits(&b[14..], 2)?,
        digits(&b[17..], 2)?,
    );
    if hour > 23 || minute > 59 || second > 59 {
        return None;
    }
    let mut i = 19;
    let mut frac_ns = 0i64;
    if i < b.len() && (b[i] == b'.' || b[i] == b',') {
        i += 1;
        let start = i;
        let mut scale = 100_000_000i64;
        while i < b.len() && b[i].is_ascii_digit() {
            frac_ns += (b[i] - b'0') as i64 * scale;
            scale /= 10;
            i += 1;
        }
        if i == start {
            return None;
        }
    }
    let offset_s = match &b[i..] {
        [] => 0,
        [b'Z' | b'z'] => 0,
        [sign @ (b'+' | b'-'), rest @ ..] => {
            let (h, m) = match rest {
                [_, _] => (digits(rest, 2)?, 0),
                [_, _, b':', _, _] => (digits(rest, 2)?, digits(&rest[3..], 2)?),
                [_, _, _, _] => (digits(rest, 2)?, digits(&rest[2..], 2)?),
                _ => return None,
            };
            if h > 23 || m > 59 {
                return None;
            }
            let o = h * 3600 + m * 60;
            if *sign == b'-' {
                -o
            } else {
                o
            }
        }
        _ => return None,
    };
    let secs = days * 86_400 + hour * 3600 + minute * 60 + second - offset_s;
    Some((secs.checked_mul(1_000_000_000)?.checked_add(frac_ns)?, days))
}

// ---- end of the old reader ----

/// A time text: mostly valid ISO times near each other (so prefixes repeat), some broken.
fn time_text() -> impl Strategy<Value = String> {
    (
        prop::sample::select(vec![
            "2025-09-16",
            "2025-09-17",
            "2024-02-29",
            "2025-02-29",
            "1970-01-01",
            "2025-13-01",
            "20x5-09-16",
        ]),
        prop::sample::select(vec!["T", " ", "t", "_"]),
        prop::sample::select(vec![
            "07:45:00", "07:45:01", "23:59:59", "24:00:00", "07:60:00", "7:45:00",
        ]),
        prop::sample::select(vec![
            "",
            ".",
            ".0",
            ".85",
            ",5",
            ".123456789",
            ".1234567891234",
            ".x",
        ]),
        prop::sample::select(vec![
            "", "Z", "z", "+02:00", "-0130", "+05", "+2", "+24:00", "Zx", " ",
        ]),
    )
        .prop_map(|(d, t, h, f, z)| format!("{d}{t}{h}{f}{z}"))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(500))]

    #[test]
    fn cached_reader_is_the_old_reader(
        texts in prop::collection::vec(
            prop_oneof![8 => time_text(), 1 => "[0-9.,:-]{0,22}"], 1..40),
        dc in any::<bool>(),
    ) {
        let rules = TimeRules::default();
        let mut st = TimeState::default();
        for s in &texts {
            let want = old_parse(s, dc);
            let got = rules.read(s, dc, &mut st).map(|p| (p.ns, p.kind));
            prop_assert_eq!(got, want, "{:?}", s);
            prop_assert_eq!(parse_time_ns(s, dc), want, "{:?}", s);
        }
    }
}

#[test]
fn repeated_seconds_with_new_fractions_and_zones() {
    let rules = TimeRules::default();
    let mut st = TimeState::default();
    for s in [
        "2025-09-16T07:45:00.0Z",
        "2025-09-16T07:45:00.1Z",
        "2025-09-16T07:45:00.2+01:00",
        "2025-09-16T07:45:00.x",
        "2025-09-16T07:45:00",
        "2025-09-16T07:45:01.0Z",
        "2025-09-16 07:45:01.5",
    ] {
        let got = rules.read(s, false, &mut st).map(|p| p.ns);
        assert_eq!(got, old_parse(s, false).map(|p| p.0), "{s}");
    }
    let t0 = rules
        .read("2025-09-16T07:45:00.1Z", false, &mut st)
        .map(|p| p.ns);
    // 2025-09-16 is day 20347 of the epoch.
    assert_eq!(
        t0,
        Some((20_347 * 86_400 + 7 * 3600 + 45 * 60) * 1_000_000_000 + 100_000_000)
    );
}
