//! Log times (formats.md "Reading rules"): ISO 8601 instants or plain decimal seconds, held
//! exactly as integer nanoseconds so that window bounds are decided without rounding.

/// Which kind of time a log uses; both logs of a run must use the same.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TimeKind {
    Iso,
    Numeric,
}

impl TimeKind {
    pub fn as_str(self) -> &'static str {
        match self {
            TimeKind::Iso => "ISO 8601",
            TimeKind::Numeric => "numeric",
        }
    }
}

/// A parsed time: the instant (ns since the Unix epoch, or ns of the numeric value) and the text
/// written back (ISO as read; numeric as a `.` decimal number).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Time {
    pub ns: i64,
    pub kind: TimeKind,
    pub text: String,
}

/// The instant and kind of a trimmed time field, without allocating (see [`parse_time`]).
pub fn parse_time_ns(s: &str, decimal_comma: bool) -> Option<(i64, TimeKind)> {
    parse_time_cached(s, decimal_comma, &mut None)
}

/// The last ISO date and time to the second read (`YYYY-MM-DDTHH:MM:SS`, the first 19 bytes),
/// which a log repeats on row after row (a 10 Hz log ten times): its seconds since the epoch
/// (before the zone) and the days of its date. Both are functions of those bytes alone, so a
/// row that repeats them reads only its fraction and zone, with the very same result.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct IsoCache {
    prefix: [u8; 19],
    days: i64,
    secs: i64,
}

/// [`parse_time_ns`] with the last ISO prefix remembered (see [`IsoCache`]).
pub fn parse_time_cached(
    s: &str,
    decimal_comma: bool,
    cache: &mut Option<IsoCache>,
) -> Option<(i64, TimeKind)> {
    let b = s.as_bytes();
    // An ISO time has `-` at index 4, which no decimal number has: try it first.
    if b.len() >= 19 && b[4] == b'-' {
        let secs = match cache {
            Some(c) if b[..19] == c.prefix => c.secs,
            _ => {
                let days = cache.filter(|c| b[..10] == c.prefix[..10]).map(|c| c.days);
                let (secs, days) = iso_prefix(b, days)?;
                let mut prefix = [0u8; 19];
                prefix.copy_from_slice(&b[..19]);
                *cache = Some(IsoCache { prefix, days, secs });
                secs
            }
        };
        return iso_instant(secs, &b[19..]).map(|ns| (ns, TimeKind::Iso));
    }
    if let Some(ns) = parse_decimal_ns(s, decimal_comma) {
        return Some((ns, TimeKind::Numeric));
    }
    parse_iso(s).map(|ns| (ns, TimeKind::Iso))
}

/// Parses a trimmed time field. `decimal_comma` allows `52961,45` for numeric times.
pub fn parse_time(s: &str, decimal_comma: bool) -> Option<Time> {
    if let Some(ns) = parse_decimal_ns(s, decimal_comma) {
        return Some(Time {
            ns,
            kind: TimeKind::Numeric,
            text: format_ns(ns),
        });
    }
    parse_iso(s).map(|ns| Time {
        ns,
        kind: TimeKind::Iso,
        text: s.to_string(),
    })
}

/// `[+-]digits[.digits]` (or `,` when allowed) as exact nanoseconds; digits past the ninth
/// decimal are rounded half up (the import mapping's scaled reader, in seconds).
fn parse_decimal_ns(s: &str, decimal_comma: bool) -> Option<i64> {
    super::timefmt::parse_decimal_scaled(s, decimal_comma, 9).map(|(ns, _)| ns)
}

/// Nanoseconds as the shortest exact decimal number of seconds (`52961.45`, `12`, `-0.5`).
pub fn format_ns(ns: i64) -> String {
    let neg = ns < 0;
    let a = ns.unsigned_abs();
    let (int, frac) = (a / 1_000_000_000, a % 1_000_000_000);
    let mut out = String::new();
    if neg {
        out.push('-');
    }
    out.push_str(&int.to_string());
    if frac != 0 {
        let f = format!("{frac:09}");
        out.push('.');
        out.push_str(f.trim_end_matches('0'));
    }
    out
}

fn digits(s: &[u8], n: usize) -> Option<i64> {
    if s.len() < n || !s[..n].iter().all(u8::is_ascii_digit) {
        return None;
    }
    Some(s[..n].iter().fold(0i64, |a, b| a * 10 + (b - b'0') as i64))
}

/// Days from 1970-01-01 of a proleptic Gregorian date (H. Hinnant's algorithm).
pub(super) fn days_from_civil(y: i64, m: i64, d: i64) -> i64 {
    let y = if m <= 2 { y - 1 } else { y };
    let era = y.div_euclid(400);
    let yoe = y - era * 400;
    let mp = (m + 9) % 12;
    let doy = (153 * mp + 2) / 5 + d - 1;
    let doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
    era * 146_097 + doe - 719_468
}

pub(super) fn days_in_month(y: i64, m: i64) -> i64 {
    match m {
        2 if (y % 4 == 0 && y % 100 != 0) || y % 400 == 0 => 29,
        2 => 28,
        4 | 6 | 9 | 11 => 30,
        _ => 31,
    }
}

/// The proleptic Gregorian date of a day count from 1970-01-01 (H. Hinnant's algorithm).
pub(super) fn civil_from_days(z: i64) -> (i64, i64, i64) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

/// `YYYY-MM-DD[T| ]HH:MM:SS[.fraction][Z|±HH:MM|±HHMM|±HH]`; zone-less is UTC.
fn parse_iso(s: &str) -> Option<i64> {
    let b = s.as_bytes();
    let (secs, _) = iso_prefix(b, None)?;
    iso_instant(secs, &b[19..])
}

/// The first 19 bytes of an ISO time, `YYYY-MM-DD[T| ]HH:MM:SS`, as seconds since the epoch
/// before the zone, and the days of the date; `days`: those of the date (its first 10 bytes),
/// already known valid.
fn iso_prefix(b: &[u8], days: Option<i64>) -> Option<(i64, i64)> {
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
    Some((days * 86_400 + hour * 3600 + minute * 60 + second, days))
}

/// The instant (ns) of an ISO time from the seconds of its first 19 bytes and the rest
/// (`[.fraction][Z|±HH:MM|±HHMM|±HH]`).
fn iso_instant(secs: i64, b: &[u8]) -> Option<i64> {
    let mut i = 0;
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
    (secs - offset_s)
        .checked_mul(1_000_000_000)?
        .checked_add(frac_ns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numeric_times() {
        let t = parse_time("52961,45", true).unwrap();
        assert_eq!(
            (t.ns, t.kind, t.text.as_str()),
            (52_961_450_000_000, TimeKind::Numeric, "52961.45")
        );
        assert!(parse_time("52961,45", false).is_none());
        assert_eq!(parse_time("-0.5", false).unwrap().text, "-0.5");
        assert_eq!(parse_time("12.000", false).unwrap().text, "12");
        assert!(parse_time("1e5", false).is_none());
    }

    #[test]
    fn iso_times_are_instants() {
        let z = parse_time("2025-09-16T07:45:18.85Z", false).unwrap();
        let off = parse_time("2025-09-16 09:45:18.85+02:00", false).unwrap();
        let plain = parse_time("2025-09-16T07:45:18.850", false).unwrap();
        assert_eq!(z.kind, TimeKind::Iso);
        assert_eq!(z.ns, off.ns);
        assert_eq!(z.ns, plain.ns);
        assert_eq!(off.text, "2025-09-16 09:45:18.85+02:00");
        assert_eq!(parse_time("1970-01-01T00:00:00Z", false).unwrap().ns, 0);
        assert_eq!(
            parse_time("1970-01-01T00:00:00-0130", false).unwrap().ns,
            5_400_000_000_000
        );
        assert!(parse_time("2025-02-29T00:00:00Z", false).is_none());
        assert!(parse_time("2025-09-16T07:45", false).is_none());
        assert!(parse_time("2025-09-16T07:45:00+2", false).is_none());
    }
}
