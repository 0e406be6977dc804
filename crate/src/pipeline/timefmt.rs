//! Mapped log times (formats.md "Import mapping", `time`): `auto` (ISO 8601 or numeric seconds),
//! `unix_s`, `unix_ms`, or a pattern of `%Y %m %d %H %M %S %.f %z %%` and literal text;
//! `time.zone` for zone-less times; `time.date` and the day rollover for time-of-day logs.
//! Instants stay exact integer nanoseconds; a mapped time is written back as ISO 8601 in the
//! offset of `time.zone` with as many fraction digits as the source ("Written files").
//!
//! The patterns are matched here rather than by `jiff`/`time` format descriptions: the rules
//! (numbers with optional leading zeros, an optional `.` or `,` fraction, the rollover) are
//! ShieldPose's, and the calendar arithmetic is two small functions of `time.rs`.

use super::time::{days_from_civil, days_in_month, parse_time_cached, IsoCache, TimeKind};

/// One element of a time pattern.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Tok {
    Year,
    Month,
    Day,
    Hour,
    Minute,
    Second,
    /// `%.f`: an optional `.` or `,` and fraction digits.
    Frac,
    /// `%z`: `Z`, `±HH:MM` or `±HHMM`.
    Zone,
    Lit(char),
}

/// `time.format`.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum TimeFormat {
    #[default]
    Auto,
    UnixS,
    UnixMs,
    Pattern(Vec<Tok>),
}

/// What is wrong with a `time.format` pattern (formats.md "Import mapping"); `format` is the
/// pattern as given.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum TimeFormatError {
    /// A `%` directive that is not one of the accepted ones (`directive` without its `%`).
    #[error("unknown time format '{format}': '%{directive}' is not one of %Y %m %d %H %M %S %.f %z %% (or auto, unix_s, unix_ms)")]
    UnknownDirective { format: String, directive: String },
    /// A date with only some of `%Y %m %d`.
    #[error("time format '{format}': a date needs all of %Y, %m and %d")]
    PartialDate { format: String },
    /// Neither a date nor an hour.
    #[error("time format '{format}': needs a date (%Y %m %d) or a time of day (%H)")]
    NoDateOrHour { format: String },
}

impl TimeFormat {
    /// Parses `time.format`; the error says what is wrong.
    pub fn parse(s: &str) -> Result<TimeFormat, TimeFormatError> {
        match s {
            "auto" => return Ok(TimeFormat::Auto),
            "unix_s" => return Ok(TimeFormat::UnixS),
            "unix_ms" => return Ok(TimeFormat::UnixMs),
            _ => {}
        }
        let mut toks = Vec::new();
        let mut it = s.chars();
        while let Some(c) = it.next() {
            if c != '%' {
                toks.push(Tok::Lit(c));
                continue;
            }
            toks.push(match it.next() {
                Some('Y') => Tok::Year,
                Some('m') => Tok::Month,
                Some('d') => Tok::Day,
                Some('H') => Tok::Hour,
                Some('M') => Tok::Minute,
                Some('S') => Tok::Second,
                Some('z') => Tok::Zone,
                Some('%') => Tok::Lit('%'),
                Some('.') if it.next() == Some('f') => Tok::Frac,
                other => {
                    return Err(TimeFormatError::UnknownDirective {
                        format: s.to_string(),
                        directive: other.map(String::from).unwrap_or_default(),
                    })
                }
            });
        }
        let has = |t: Tok| toks.contains(&t);
        let date = [Tok::Year, Tok::Month, Tok::Day].map(has);
        if date.iter().any(|&d| d) && !date.iter().all(|&d| d) {
            return Err(TimeFormatError::PartialDate {
                format: s.to_string(),
            });
        }
        if !date[0] && !has(Tok::Hour) {
            return Err(TimeFormatError::NoDateOrHour {
                format: s.to_string(),
            });
        }
        Ok(TimeFormat::Pattern(toks))
    }

    /// A pattern of a time of day only (no `%Y %m %d`).
    pub fn time_of_day(&self) -> bool {
        matches!(self, TimeFormat::Pattern(t) if !t.contains(&Tok::Year))
    }
}

impl std::fmt::Display for TimeFormat {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let toks = match self {
            TimeFormat::Auto => return f.write_str("auto"),
            TimeFormat::UnixS => return f.write_str("unix_s"),
            TimeFormat::UnixMs => return f.write_str("unix_ms"),
            TimeFormat::Pattern(t) => t,
        };
        for t in toks {
            match t {
                Tok::Year => f.write_str("%Y")?,
                Tok::Month => f.write_str("%m")?,
                Tok::Day => f.write_str("%d")?,
                Tok::Hour => f.write_str("%H")?,
                Tok::Minute => f.write_str("%M")?,
                Tok::Second => f.write_str("%S")?,
                Tok::Frac => f.write_str("%.f")?,
                Tok::Zone => f.write_str("%z")?,
                Tok::Lit('%') => f.write_str("%%")?,
                Tok::Lit(c) => write!(f, "{c}")?,
            }
        }
        Ok(())
    }
}

/// Parses a zone offset `Z`, `±HH:MM` or `±HHMM` to seconds east of UTC.
pub fn parse_zone(s: &str) -> Option<i64> {
    let b = s.as_bytes();
    let (sign, rest) = match b.first()? {
        b'Z' | b'z' if b.len() == 1 => return Some(0),
        b'+' => (1, &b[1..]),
        b'-' => (-1, &b[1..]),
        _ => return None,
    };
    let d = |i: usize| {
        rest.get(i)
            .filter(|c| c.is_ascii_digit())
            .map(|c| (c - b'0') as i64)
    };
    let (h, m) = match rest.len() {
        5 if rest[2] == b':' => (d(0)? * 10 + d(1)?, d(3)? * 10 + d(4)?),
        4 => (d(0)? * 10 + d(1)?, d(2)? * 10 + d(3)?),
        _ => return None,
    };
    (h <= 23 && m <= 59).then_some(sign * (h * 3600 + m * 60))
}

/// A parsed mapped time: the instant (or numeric ns), its kind, and the fraction digits of the
/// source (for the written text).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Parsed {
    pub ns: i64,
    pub kind: TimeKind,
    pub frac_digits: u8,
}

/// How one log's times are read (a checked `import.*.time` plus the joined-columns flag).
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct TimeRules {
    pub format: TimeFormat,
    /// Offset of zone-less times, seconds east of UTC.
    pub zone_s: i64,
    /// `time.date` as days since 1970-01-01.
    pub date_days: Option<i64>,
    /// Two columns joined with a space.
    pub joined: bool,
}

impl TimeRules {
    /// Whether times are written as ISO in `time.zone` (else as read / as numbers).
    pub fn rewrites(&self) -> bool {
        self.format != TimeFormat::Auto || self.joined || self.date_days.is_some()
    }

    /// Whether every rule is the default one (`auto`, UTC).
    pub fn is_default(&self) -> bool {
        *self == TimeRules::default()
    }
}

/// The per-file state of time reading: the ISO date cache and the rollover of time-of-day logs.
#[derive(Debug, Clone, Copy, Default)]
pub struct TimeState {
    pub iso_date: Option<IsoCache>,
    /// The previous time of day read (ns) and the days added so far.
    pub tod: Option<i64>,
    pub day: i64,
}

impl TimeRules {
    /// Reads a trimmed time text.
    pub fn read(&self, s: &str, decimal_comma: bool, st: &mut TimeState) -> Option<Parsed> {
        match &self.format {
            TimeFormat::Auto => {
                let (ns, kind) = parse_time_cached(s, decimal_comma, &mut st.iso_date)?;
                let ns = if kind == TimeKind::Iso && self.zone_s != 0 && !iso_has_zone(s) {
                    ns.checked_sub(self.zone_s * 1_000_000_000)?
                } else {
                    ns
                };
                Some(Parsed {
                    ns,
                    kind,
                    frac_digits: frac_digits_iso(s),
                })
            }
            TimeFormat::UnixS | TimeFormat::UnixMs => {
                let unit_exp = if self.format == TimeFormat::UnixS {
                    9
                } else {
                    6
                };
                let (ns, digits) = parse_decimal_scaled(s, decimal_comma, unit_exp)?;
                let extra = if unit_exp == 6 { 3 } else { 0 };
                Some(Parsed {
                    ns,
                    kind: TimeKind::Iso,
                    frac_digits: (digits + extra).min(9),
                })
            }
            TimeFormat::Pattern(toks) => self.read_pattern(toks, s, st),
        }
    }

    fn read_pattern(&self, toks: &[Tok], s: &str, st: &mut TimeState) -> Option<Parsed> {
        let b = s.as_bytes();
        let mut i = 0;
        let (mut y, mut mo, mut d) = (None, None, None);
        let (mut h, mut mi, mut sec) = (0i64, 0i64, 0i64);
        let (mut frac_ns, mut frac_digits) = (0i64, 0u8);
        let mut zone = None;
        let num = |i: &mut usize, max: usize| -> Option<i64> {
            let start = *i;
            while *i < b.len() && *i - start < max && b[*i].is_ascii_digit() {
                *i += 1;
            }
            (*i > start).then(|| {
                b[start..*i]
                    .iter()
                    .fold(0i64, |a, c| a * 10 + (c - b'0') as i64)
            })
        };
        for t in toks {
            match t {
                Tok::Year => y = Some(num(&mut i, 4)?),
                Tok::Month => mo = Some(num(&mut i, 2)?),
                Tok::Day => d = Some(num(&mut i, 2)?),
                Tok::Hour => h = num(&mut i, 2)?,
                Tok::Minute => mi = num(&mut i, 2)?,
                Tok::Second => sec = num(&mut i, 2)?,
                Tok::Frac => {
                    if i + 1 < b.len() && matches!(b[i], b'.' | b',') && b[i + 1].is_ascii_digit() {
                        i += 1;
                        let mut scale = 100_000_000i64;
                        while i < b.len() && b[i].is_ascii_digit() {
                            if frac_digits < 9 {
                                frac_ns += (b[i] - b'0') as i64 * scale;
                                scale /= 10;
                            }
                            frac_digits = frac_digits.saturating_add(1);
                            i += 1;
                        }
                    }
                }
                Tok::Zone => {
                    let rest = &s[i..];
                    let n = if rest.starts_with(['Z', 'z']) {
                        1
                    } else if rest.len() >= 6 && rest.as_bytes()[3] == b':' {
                        6
                    } else {
                        5
                    };
                    zone = Some(parse_zone(rest.get(..n)?)?);
                    i += n;
                }
                Tok::Lit(c) => {
                    let rest = s.get(i..)?;
                    if !rest.starts_with(*c) {
                        return None;
                    }
                    i += c.len_utf8();
                }
            }
        }
        if i != b.len() || h > 23 || mi > 59 || sec > 59 {
            return None;
        }
        let tod_ns = ((h * 60 + mi) * 60 + sec) * 1_000_000_000 + frac_ns;
        let days = match (y, mo, d) {
            (Some(y), Some(mo), Some(d)) => {
                if !(1..=12).contains(&mo) || d < 1 || d > days_in_month(y, mo) {
                    return None;
                }
                Some(days_from_civil(y, mo, d))
            }
            _ => {
                // A time of day: the day advances when it goes back by more than 12 hours.
                if let Some(prev) = st.tod {
                    if prev - tod_ns > 12 * 3_600_000_000_000 {
                        st.day += 1;
                    }
                }
                st.tod = Some(tod_ns);
                self.date_days.map(|d| d + st.day)
            }
        };
        let offset = zone.unwrap_or(self.zone_s);
        let (ns, kind) = match days {
            Some(days) => (
                (days * 86_400 - offset)
                    .checked_mul(1_000_000_000)?
                    .checked_add(tod_ns)?,
                TimeKind::Iso,
            ),
            None => (st.day * 86_400_000_000_000 + tod_ns, TimeKind::Numeric),
        };
        Some(Parsed {
            ns,
            kind,
            frac_digits: frac_digits.min(9),
        })
    }
}

/// Whether an ISO text carries a zone (anything after the seconds and their fraction).
fn iso_has_zone(s: &str) -> bool {
    let b = s.as_bytes();
    let mut i = 19.min(b.len());
    if i < b.len() && matches!(b[i], b'.' | b',') {
        i += 1;
        while i < b.len() && b[i].is_ascii_digit() {
            i += 1;
        }
    }
    i < b.len()
}

fn frac_digits_iso(s: &str) -> u8 {
    let b = s.as_bytes();
    if b.len() > 20 && matches!(b[19], b'.' | b',') {
        b[20..].iter().take_while(|c| c.is_ascii_digit()).count() as u8
    } else {
        0
    }
}

/// `[+-]digits[.digits]` in units of `10^-unit_exp` seconds as exact nanoseconds (digits past
/// the nanosecond rounded half up), and the count of fraction digits.
pub fn parse_decimal_scaled(s: &str, decimal_comma: bool, unit_exp: u32) -> Option<(i64, u8)> {
    let (neg, body) = match s.as_bytes().first()? {
        b'-' => (true, &s[1..]),
        b'+' => (false, &s[1..]),
        _ => (false, s),
    };
    let sep = body.find(|c| c == '.' || (decimal_comma && c == ','));
    let (int, frac) = match sep {
        Some(i) => (&body[..i], &body[i + 1..]),
        None => (body, ""),
    };
    if (int.is_empty() && frac.is_empty())
        || !int.bytes().all(|b| b.is_ascii_digit())
        || !frac.bytes().all(|b| b.is_ascii_digit())
    {
        return None;
    }
    let mut ns: i64 = 0;
    for b in int.bytes() {
        ns = ns.checked_mul(10)?.checked_add((b - b'0') as i64)?;
    }
    ns = ns.checked_mul(10i64.pow(unit_exp))?;
    let mut scale = 10i64.pow(unit_exp) / 10;
    let mut round = false;
    for (k, b) in frac.bytes().enumerate() {
        if (k as u32) < unit_exp {
            ns = ns.checked_add((b - b'0') as i64 * scale)?;
            scale /= 10;
        } else {
            round = b >= b'5';
            break;
        }
    }
    if round {
        ns = ns.checked_add(1)?;
    }
    Some((if neg { -ns } else { ns }, frac.len().min(255) as u8))
}

/// An instant as ISO 8601 `YYYY-MM-DDTHH:MM:SS[.fraction]±HH:MM` (`Z` for offset 0) in the
/// given offset, with `frac_digits` fraction digits.
pub fn format_iso(ns: i64, offset_s: i64, frac_digits: u8) -> String {
    let local = ns as i128 + offset_s as i128 * 1_000_000_000;
    let secs = local.div_euclid(1_000_000_000) as i64;
    let frac = local.rem_euclid(1_000_000_000) as i64;
    let (days, sod) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let (y, m, d) = super::time::civil_from_days(days);
    let mut out = format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}",
        sod / 3600,
        sod / 60 % 60,
        sod % 60
    );
    if frac_digits > 0 {
        let f = format!("{frac:09}");
        out.push('.');
        out.push_str(&f[..frac_digits.min(9) as usize]);
    }
    if offset_s == 0 {
        out.push('Z');
    } else {
        let a = offset_s.abs();
        out.push_str(&format!(
            "{}{:02}:{:02}",
            if offset_s < 0 { '-' } else { '+' },
            a / 3600,
            a / 60 % 60
        ));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rules(f: &str, zone: &str, date: Option<(i64, i64, i64)>) -> TimeRules {
        TimeRules {
            format: TimeFormat::parse(f).unwrap(),
            zone_s: parse_zone(zone).unwrap(),
            date_days: date.map(|(y, m, d)| days_from_civil(y, m, d)),
            joined: false,
        }
    }

    #[test]
    fn patterns_and_zones() {
        let r = rules("%d.%m.%Y %H:%M:%S%.f", "+01:00", None);
        let mut st = TimeState::default();
        let p = r.read("16.9.2025 8:45:18,85", false, &mut st).unwrap();
        // 2025-09-16T07:45:18.85Z
        let want = (days_from_civil(2025, 9, 16) * 86_400 + 7 * 3600 + 45 * 60 + 18)
            * 1_000_000_000
            + 850_000_000;
        assert_eq!((p.ns, p.frac_digits), (want, 2));
        assert_eq!(format_iso(p.ns, 3600, 2), "2025-09-16T08:45:18.85+01:00");
        let p = r.read("16.09.2025 07:45:18Z", false, &mut st);
        assert!(p.is_none(), "no %z in the pattern");
        let r = rules("%Y%m%d%H%M%S%z", "Z", None);
        let p = r.read("20250916094518+0200", false, &mut st).unwrap();
        assert_eq!(p.ns, want - 850_000_000);
        assert_eq!(format_iso(p.ns, 0, 0), "2025-09-16T07:45:18Z");
        assert!(TimeFormat::parse("%Y-%m %H").is_err());
        assert!(TimeFormat::parse("%q").is_err());
        assert!(TimeFormat::parse("%M:%S").is_err());
    }

    #[test]
    fn time_of_day_rollover() {
        let r = rules("%H:%M:%S", "Z", Some((2025, 12, 31)));
        let mut st = TimeState::default();
        let t: Vec<i64> = ["23:59:58", "23:59:59", "00:00:01", "11:00:00", "00:00:02"]
            .iter()
            .map(|s| r.read(s, false, &mut st).unwrap().ns / 1_000_000_000)
            .collect();
        let d0 = days_from_civil(2025, 12, 31) * 86_400;
        assert_eq!(
            t,
            [
                d0 + 86_398,
                d0 + 86_399,
                d0 + 86_401,
                d0 + 86_400 + 39_600,
                d0 + 86_400 + 2
            ]
        );
        assert_eq!(
            format_iso(t[2] * 1_000_000_000, 0, 0),
            "2026-01-01T00:00:01Z"
        );
    }

    #[test]
    fn unix_times() {
        let r = rules("unix_ms", "Z", None);
        let p = r
            .read("1758008718850", false, &mut TimeState::default())
            .unwrap();
        assert_eq!(p.ns, 1_758_008_718_850_000_000);
        assert_eq!(
            format_iso(p.ns, 0, p.frac_digits),
            "2025-09-16T07:45:18.850Z"
        );
        let r = rules("unix_s", "-05:30", None);
        let p = r
            .read("1758008718.85", false, &mut TimeState::default())
            .unwrap();
        assert_eq!(
            format_iso(p.ns, r.zone_s, p.frac_digits),
            "2025-09-16T02:15:18.85-05:30"
        );
    }
}
