//! Numbers and units of the logs (formats.md "Reading rules", "Import mapping" units): a field
//! is read in the file's unit and converted to metres or degrees on reading.
//!
//! A unit whose factor is rational (`mm`, `ft` = 0.3048 m, `usft` = 1200/3937 m, `gon` = 0.9°,
//! and `dms` = (3600 d + 60 m + s)/3600) is converted on the decimal text with integer
//! arithmetic to 40 significant digits and rounded to `f64` once, so `28176007.7` mm reads as
//! the very `f64` of `28176.0077` m. Radian units (an irrational factor) are converted in
//! floating point.

use super::reason::Reason;

/// `length_unit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum LengthUnit {
    #[default]
    M,
    Mm,
    Ft,
    Usft,
}

/// `angle_unit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum AngleUnit {
    #[default]
    Deg,
    Gon,
    Rad,
    Mrad,
    Urad,
    Dms,
}

impl LengthUnit {
    pub const NAMES: &'static str = "m, mm, ft, usft";

    pub fn parse(s: &str) -> Option<LengthUnit> {
        Some(match s {
            "m" => LengthUnit::M,
            "mm" => LengthUnit::Mm,
            "ft" => LengthUnit::Ft,
            "usft" => LengthUnit::Usft,
            _ => return None,
        })
    }

    /// A field in this unit, in metres.
    pub fn read(self, s: &str, decimal_comma: bool) -> Result<f64, Reason> {
        match self {
            LengthUnit::M => parse_number(s, decimal_comma),
            LengthUnit::Mm => scaled(s, decimal_comma, 1, 1000),
            LengthUnit::Ft => scaled(s, decimal_comma, 3048, 10_000),
            LengthUnit::Usft => scaled(s, decimal_comma, 1200, 3937),
        }
    }
}

impl AngleUnit {
    pub const NAMES: &'static str = "deg, gon, rad, mrad, urad, dms";

    pub fn parse(s: &str) -> Option<AngleUnit> {
        Some(match s {
            "deg" => AngleUnit::Deg,
            "gon" => AngleUnit::Gon,
            "rad" => AngleUnit::Rad,
            "mrad" => AngleUnit::Mrad,
            "urad" => AngleUnit::Urad,
            "dms" => AngleUnit::Dms,
            _ => return None,
        })
    }

    /// A field in this unit, in degrees.
    pub fn read(self, s: &str, decimal_comma: bool) -> Result<f64, Reason> {
        let deg_per_rad = 180.0 / std::f64::consts::PI;
        match self {
            AngleUnit::Deg => parse_number(s, decimal_comma),
            AngleUnit::Gon => scaled(s, decimal_comma, 9, 10),
            AngleUnit::Rad => Ok(parse_number(s, decimal_comma)? * deg_per_rad),
            AngleUnit::Mrad => Ok(parse_number(s, decimal_comma)? * 1e-3 * deg_per_rad),
            AngleUnit::Urad => Ok(parse_number(s, decimal_comma)? * 1e-6 * deg_per_rad),
            AngleUnit::Dms => dms(s, decimal_comma),
        }
    }
}

/// A number field: `f64` syntax (`,` for `.` when the decimal comma is allowed), finite.
pub fn parse_number(s: &str, decimal_comma: bool) -> Result<f64, Reason> {
    match fast_decimal(s.as_bytes(), decimal_comma) {
        Some(v) => Ok(v),
        None => parse_number_general(s, decimal_comma),
    }
}

/// `10^k` for `k <= 22`: all exact in `f64`.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// The common case of a log's number, `[+-]digits[.digits]` (`,` too with the decimal comma)
/// with at most 19 digits whose value is at most 2^53 (so at most 19 decimals), by Clinger's
/// fast path: the integer of the digits and `10^decimals` are both exact `f64`s, so their
/// IEEE quotient is the correctly rounded value of the text, as `str::parse` gives it (which
/// rounds correctly too). `None` for anything else ([`parse_number_general`] reads it).
pub fn fast_decimal(s: &[u8], decimal_comma: bool) -> Option<f64> {
    let (neg, digits) = match s.first()? {
        b'-' => (true, &s[1..]),
        b'+' => (false, &s[1..]),
        _ => (false, s),
    };
    if digits.len() > 20 {
        return None;
    }
    let (mut mant, mut sep) = (0u64, None);
    for (i, &b) in digits.iter().enumerate() {
        let v = b.wrapping_sub(b'0');
        if v < 10 {
            mant = mant.wrapping_mul(10).wrapping_add(u64::from(v));
        } else if sep.is_none() && (b == b'.' || (decimal_comma && b == b',')) {
            sep = Some(i);
        } else {
            return None;
        }
    }
    let decimals = match sep {
        // At most 19 digits: no overflow (< 10^19 < 2^64).
        None if digits.is_empty() || digits.len() > 19 => return None,
        None => 0,
        // Digits on both sides of the separator.
        Some(i) if i == 0 || i + 1 == digits.len() => return None,
        Some(i) => digits.len() - i - 1,
    };
    if mant > 1 << 53 {
        return None;
    }
    // At most 19 decimals, so `POW10` has it.
    let v = mant as f64 / POW10[decimals];
    Some(if neg { -v } else { v })
}

/// [`parse_number`] without the fast path: `str::parse` on the text (its decimal comma
/// replaced).
pub fn parse_number_general(s: &str, decimal_comma: bool) -> Result<f64, Reason> {
    let mut fixed = [0u8; 64];
    let t = if decimal_comma && s.contains(',') && !s.contains('.') {
        if s.len() <= fixed.len() {
            // `,` -> `.` (the first one) without allocating.
            let b = &mut fixed[..s.len()];
            b.copy_from_slice(s.as_bytes());
            if let Some(i) = b.iter().position(|&c| c == b',') {
                b[i] = b'.';
            }
            std::str::from_utf8(&fixed[..s.len()]).unwrap_or(s)
        } else {
            return parse_plain(&s.replacen(',', ".", 1), s);
        }
    } else {
        s
    };
    parse_plain(t, s)
}

fn parse_plain(t: &str, s: &str) -> Result<f64, Reason> {
    match super::float_parse::parse_f64(t) {
        Some(v) if v.is_finite() => Ok(v),
        Some(_) => Err(Reason::non_finite(s)),
        None => Err(Reason::number(s)),
    }
}

/// A decimal text as `(negative, mantissa, exponent)`: `-12.5e3` is `(true, 125, 2)`.
fn decimal_parts(s: &str) -> Option<(bool, u128, i32)> {
    let neg = s.starts_with('-');
    let t = s.trim_start_matches(['+', '-']);
    let (body, e) = match t.find(['e', 'E']) {
        Some(i) => (&t[..i], t[i + 1..].parse::<i32>().ok()?),
        None => (t, 0),
    };
    let mut mant: u128 = 0;
    let mut frac_digits = 0i32;
    let mut seen_sep = false;
    // Digits beyond the 30th significant one are dropped (a relative 1e-30, far below the
    // f64 resolution).
    let mut dropped = 0i32;
    for b in body.bytes() {
        match b {
            b'0'..=b'9' => {
                if mant >= 10u128.pow(29) {
                    dropped += i32::from(!seen_sep);
                    continue;
                }
                mant = mant * 10 + (b - b'0') as u128;
                if seen_sep {
                    frac_digits += 1;
                }
            }
            b'.' | b',' if !seen_sep => seen_sep = true,
            _ => return None,
        }
    }
    Some((neg, mant, e.checked_sub(frac_digits)?.checked_add(dropped)?))
}

/// `±mant · 10^exp · num / den` to 40 significant digits by long division, rounded to `f64`
/// once (`None` on overflow).
fn rational(neg: bool, mant: u128, exp: i32, num: u128, den: u128) -> Option<f64> {
    rational_with(neg, mant, exp, num, den, true)
}

/// [`rational`]; `exact_fast`: when the quotient's decimal ends within the digits, its integer
/// of digits is at most 2^53 and its power of ten at most 22 (Clinger's exact case, as
/// [`fast_decimal`] for a text), the one correctly rounded `f64` multiplication or division
/// instead of the decimal text and a float parse (the same `f64`: both round the exact value
/// once; the unit tests compare the two).
fn rational_with(
    neg: bool,
    mant: u128,
    exp: i32,
    num: u128,
    den: u128,
    exact_fast: bool,
) -> Option<f64> {
    let n = mant.checked_mul(num)?;
    let (q, mut r) = (n / den, n % den);
    if exact_fast {
        // the digits of an exact quotient, as an integer: q, then up to 22 decimals
        let (mut digits, mut rr, mut decimals) = (q, r, 0i32);
        while rr != 0 && decimals < 22 && digits <= 1 << 53 {
            rr *= 10;
            digits = digits * 10 + rr / den;
            rr %= den;
            decimals += 1;
        }
        let e = exp - decimals;
        if rr == 0 && digits <= 1 << 53 && (-22..=22).contains(&e) {
            let m = digits as f64;
            let v = if e >= 0 {
                m * POW10[e as usize]
            } else {
                m / POW10[(-e) as usize]
            };
            return Some(if neg { -v } else { v });
        }
    }
    let mut text = String::with_capacity(64);
    if neg {
        text.push('-');
    }
    text.push_str(&q.to_string());
    text.push('.');
    let mut sig = if q == 0 { 0 } else { text.len() };
    let mut frac = 0;
    while sig < 40 && r != 0 && frac < 400 {
        r *= 10;
        let d = r / den;
        r %= den;
        text.push((b'0' + d as u8) as char);
        frac += 1;
        if sig > 0 || d != 0 {
            sig += 1;
        }
    }
    text.push('e');
    text.push_str(&exp.to_string());
    super::float_parse::parse_f64(&text)
}

/// `s · num / den`, exact on the decimal digits and rounded once (see the module doc).
fn scaled(s: &str, decimal_comma: bool, num: u128, den: u128) -> Result<f64, Reason> {
    let v = parse_number(s, decimal_comma)?;
    let exact = decimal_parts(s).and_then(|(neg, m, e)| rational(neg, m, e, num, den));
    match exact {
        Some(x) if x.is_finite() => Ok(x),
        Some(_) => Err(Reason::non_finite(s)),
        None => Ok(v * num as f64 / den as f64),
    }
}

/// Packed `[-]ddd.mmss[s…]`: degrees, two digits of minutes, two of seconds, then decimals of
/// seconds; minutes or seconds of 60 or more are rejected; the sign applies to the whole value.
fn dms(s: &str, decimal_comma: bool) -> Result<f64, Reason> {
    parse_number(s, decimal_comma)?;
    let (neg, t) = match s.as_bytes().first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    };
    let (d, f) = match t.find(['.', ',']) {
        Some(i) => (&t[..i], &t[i + 1..]),
        None => (t, ""),
    };
    let bad = || Reason::Dms(super::reader::quote_field(s));
    if !d.bytes().all(|b| b.is_ascii_digit()) || !f.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    let digit = |i: usize| f.as_bytes().get(i).map_or(0, |b| (b - b'0') as u128);
    let (m, sec) = (digit(0) * 10 + digit(1), digit(2) * 10 + digit(3));
    if m >= 60 || sec >= 60 {
        return Err(bad());
    }
    // (3600 d + 60 m + s.fff) / 3600, exactly on the digits.
    let rest = f.get(4..).unwrap_or("");
    let scale = 10u128.checked_pow(rest.len() as u32).ok_or_else(bad)?;
    let deg: u128 = if d.is_empty() {
        0
    } else {
        d.parse().map_err(|_| bad())?
    };
    let rest_v: u128 = if rest.is_empty() {
        0
    } else {
        rest.parse().map_err(|_| bad())?
    };
    let numerator = deg
        .checked_mul(3600)
        .and_then(|x| x.checked_add(m * 60 + sec))
        .and_then(|x| x.checked_mul(scale))
        .and_then(|x| x.checked_add(rest_v))
        .filter(|&x| x < 1u128 << 100)
        .ok_or_else(bad)?;
    rational(neg, numerator, -(rest.len() as i32), 1, 3600).ok_or_else(bad)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exact case of [`rational_with`] gives the `f64` of the decimal text and its parse,
    /// for every unit factor, over mantissas of 0 to 30 digits and exponents of ±30.
    #[test]
    fn exact_fast_rational_is_the_text_path() {
        let mut x = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        for _ in 0..100_000 {
            let digits = (next() % 31) as u32;
            let mant = (u128::from(next()) << 64 | u128::from(next())) % 10u128.pow(digits).max(1);
            let exp = (next() % 61) as i32 - 30;
            let neg = next() % 2 == 0;
            for (num, den) in [(1, 1000), (3048, 10_000), (1200, 3937), (9, 10), (1, 3600)] {
                let a = rational_with(neg, mant, exp, num, den, true);
                let b = rational_with(neg, mant, exp, num, den, false);
                assert_eq!(
                    a.map(f64::to_bits),
                    b.map(f64::to_bits),
                    "{neg} {mant}e{exp} · {num}/{den}"
                );
            }
        }
    }

    #[test]
    fn exact_decimal_units() {
        assert_eq!(
            LengthUnit::Mm.read("28176007.7", false).unwrap(),
            28176.0077
        );
        assert_eq!(LengthUnit::Ft.read("10", false).unwrap(), 3.048);
        let long = format!("28176007.7{}", "0".repeat(40));
        assert_eq!(LengthUnit::Mm.read(&long, false).unwrap(), 28176.0077);
        assert_eq!(
            LengthUnit::Mm
                .read("1234567890123456789012345678901234e-3", false)
                .unwrap(),
            1234567890123456789012345678.901234
        );
        assert_eq!(LengthUnit::Mm.read("-1,5", true).unwrap(), -0.0015);
        assert_eq!(AngleUnit::Gon.read("100", false).unwrap(), 90.0);
        assert_eq!(AngleUnit::Gon.read("1.5e2", false).unwrap(), 135.0);
        assert!(LengthUnit::Mm.read("x", false).is_err());
    }

    #[test]
    fn dms_rules() {
        assert_eq!(AngleUnit::Dms.read("12.3000", false).unwrap(), 12.5);
        assert_eq!(AngleUnit::Dms.read("-0.3", false).unwrap(), -0.5);
        assert_eq!(AngleUnit::Dms.read("0.361008", false).unwrap(), 0.6028);
        let v = AngleUnit::Dms.read("10.203045", false).unwrap();
        assert!((v - (10.0 + 20.0 / 60.0 + 30.45 / 3600.0)).abs() < 1e-12);
        assert_eq!(LengthUnit::Usft.read("3937", false).unwrap(), 1200.0);
        assert!(matches!(
            AngleUnit::Dms.read("10.6000", false),
            Err(Reason::Dms(_))
        ));
        assert!(matches!(
            AngleUnit::Dms.read("10.0060", false),
            Err(Reason::Dms(_))
        ));
    }
}
