//! Numbers and units of the logs (formats.md "Reading rules", "Import mapping" units): a field
//! is read in the file's unit and converted to metres or degrees on reading.
//!
//! A unit whose factor is a terminating decimal (`mm`, `ft` = 0.3048 m, `gon` = 0.9°) is
//! converted exactly on the decimal text and rounded to `f64` once, so `28176007.7` mm reads as
//! the very `f64` of `28176.0077` m; the other factors (`usft` = 1200/3937 m, radians, `dms`)
//! are applied in floating point.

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
            LengthUnit::Mm => scaled(s, decimal_comma, 1, -3),
            LengthUnit::Ft => scaled(s, decimal_comma, 3048, -4),
            LengthUnit::Usft => Ok(parse_number(s, decimal_comma)? * 1200.0 / 3937.0),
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
            AngleUnit::Gon => scaled(s, decimal_comma, 9, -1),
            AngleUnit::Rad => Ok(parse_number(s, decimal_comma)? * deg_per_rad),
            AngleUnit::Mrad => Ok(parse_number(s, decimal_comma)? * 1e-3 * deg_per_rad),
            AngleUnit::Urad => Ok(parse_number(s, decimal_comma)? * 1e-6 * deg_per_rad),
            AngleUnit::Dms => dms(s, decimal_comma),
        }
    }
}

/// A number field: `f64` syntax (`,` for `.` when the decimal comma is allowed), finite.
pub fn parse_number(s: &str, decimal_comma: bool) -> Result<f64, Reason> {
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
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        Ok(_) => Err(Reason::non_finite(s)),
        Err(_) => Err(Reason::number(s)),
    }
}

/// `s · num · 10^exp`, exact on the decimal digits and rounded once (see the module doc).
fn scaled(s: &str, decimal_comma: bool, num: u128, exp: i32) -> Result<f64, Reason> {
    let v = parse_number(s, decimal_comma)?;
    let t = s.trim_start_matches(['+', '-']);
    let neg = s.starts_with('-');
    let (body, e) = match t.find(['e', 'E']) {
        Some(i) => match t[i + 1..].parse::<i32>() {
            Ok(e) => (&t[..i], e),
            Err(_) => return Ok(v * num as f64 * 10f64.powi(exp)),
        },
        None => (t, 0),
    };
    let mut mant: u128 = 0;
    let mut frac_digits = 0i32;
    let mut seen_sep = false;
    for b in body.bytes() {
        match b {
            b'0'..=b'9' => {
                match mant
                    .checked_mul(10)
                    .and_then(|m| m.checked_add((b - b'0') as u128))
                {
                    Some(m) if m < 1u128 << 100 => mant = m,
                    _ => return Ok(v * num as f64 * 10f64.powi(exp)),
                }
                if seen_sep {
                    frac_digits += 1;
                }
            }
            b'.' | b',' if !seen_sep => seen_sep = true,
            _ => return Ok(v * num as f64 * 10f64.powi(exp)),
        }
    }
    let mant = mant * num;
    let text = format!(
        "{}{mant}e{}",
        if neg { "-" } else { "" },
        e - frac_digits + exp
    );
    text.parse::<f64>()
        .ok()
        .filter(|x| x.is_finite())
        .ok_or_else(|| Reason::non_finite(s))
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
    let two = |k: usize| -> f64 {
        let digit = |i: usize| f.as_bytes().get(i).map_or(0.0, |b| (b - b'0') as f64);
        digit(k) * 10.0 + digit(k + 1)
    };
    let (m, sec_int) = (two(0), two(2));
    let sec_frac = if f.len() > 4 {
        format!("0.{}", &f[4..]).parse::<f64>().map_err(|_| bad())?
    } else {
        0.0
    };
    if m >= 60.0 || sec_int >= 60.0 {
        return Err(bad());
    }
    let deg = if d.is_empty() {
        0.0
    } else {
        d.parse::<f64>().map_err(|_| bad())?
    };
    let v = deg + m / 60.0 + (sec_int + sec_frac) / 3600.0;
    Ok(if neg { -v } else { v })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_decimal_units() {
        assert_eq!(
            LengthUnit::Mm.read("28176007.7", false).unwrap(),
            28176.0077
        );
        assert_eq!(LengthUnit::Ft.read("10", false).unwrap(), 3.048);
        assert_eq!(LengthUnit::Mm.read("-1,5", true).unwrap(), -0.0015);
        assert_eq!(AngleUnit::Gon.read("100", false).unwrap(), 90.0);
        assert_eq!(AngleUnit::Gon.read("1.5e2", false).unwrap(), 135.0);
        assert!(LengthUnit::Mm.read("x", false).is_err());
    }

    #[test]
    fn dms_rules() {
        assert_eq!(AngleUnit::Dms.read("12.3000", false).unwrap(), 12.5);
        assert_eq!(AngleUnit::Dms.read("-0.3", false).unwrap(), -0.5);
        let v = AngleUnit::Dms.read("10.203045", false).unwrap();
        assert!((v - (10.0 + 20.0 / 60.0 + 30.45 / 3600.0)).abs() < 1e-12);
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
