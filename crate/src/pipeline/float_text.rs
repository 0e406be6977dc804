//! Numbers in the written CSVs (formats.md "Written files": the shortest decimal text that
//! reads back as the same `f64`, never in exponent notation), as `{}` writes them, but with
//! `ryu` finding the digits natively (several times faster than `core::fmt`'s Grisu with its
//! Dragon4 fallback; the wasm build keeps `{}`, see [`push_f64`]). Both find the shortest digits that round-trip, closest to the value
//! when several are that short; only the layout differs: `ryu` writes `1e-7`, `1.0` and
//! `-0.0` where `{}` writes `0.0000001`, `1` and `-0`, so the digits and the decimal point's
//! position are taken from `ryu`'s text and laid out as `{}` does
//! (`tests/float_text.rs` checks the two against each other over all kinds of `f64`).

use std::fmt::Write;

/// Whether `|v|` could lie exactly halfway between two decimals of the digits written, i.e.
/// be an integer ending in 5 once multiplied by `10^decimals` (`decimals`: the written digits'
/// decimals plus one). There the two round differently (`ryu` to the even digit, `{}` up), so
/// `{}` writes it. With `|v| = m · 2^e`, `m` odd, `|v| · 10^decimals = m · 5^decimals ·
/// 2^(e + decimals)` is odd only when `e + decimals = 0`: that test lets no tie through, and
/// it holds only for values with few binary fraction digits (`0.625`, `2^-25`), rarely.
#[cfg(not(target_arch = "wasm32"))]
fn may_be_tie(v: f64, decimals: i32) -> bool {
    let bits = v.to_bits();
    let (field, frac) = ((bits >> 52) & 0x7ff, bits & ((1 << 52) - 1));
    let (m, e) = if field == 0 {
        (frac, -1074)
    } else {
        (frac | 1 << 52, field as i32 - 1075)
    };
    if m == 0 {
        return true;
    }
    e + m.trailing_zeros() as i32 + decimals == 0
}

/// Appends `v` exactly as `write!(out, "{v}")` does: in the wasm build by `{}` itself (`ryu`
/// would add 13 KB gzip to the app's module, whose results are typed arrays; the CSVs are
/// made for the downloads only).
#[cfg(target_arch = "wasm32")]
pub fn push_f64(out: &mut String, v: f64) {
    let _ = write!(out, "{v}");
}

/// Appends `v` exactly as `write!(out, "{v}")` does.
#[cfg(not(target_arch = "wasm32"))]
pub fn push_f64(out: &mut String, v: f64) {
    if v == 0.0 || !v.is_finite() {
        let _ = write!(out, "{v}");
        return;
    }
    let mut buf = ryu::Buffer::new();
    let t = buf.format_finite(v);
    let s = t.as_bytes();
    if !s.contains(&b'e') {
        // For 1e-5 <= |v| < 1e16 `ryu` writes what `{}` writes, but for a `.0` after an
        // integer: `1200.0`, `12.34`, `0.00012`.
        let dot = s.iter().position(|&b| b == b'.').unwrap_or(s.len());
        let (keep, decimals) = if &s[dot..] == b".0" {
            let zeros = s[..dot].iter().rev().take_while(|&&b| b == b'0').count();
            (dot, 1 - zeros as i32)
        } else {
            (s.len(), (s.len() - dot) as i32)
        };
        if may_be_tie(v, decimals) {
            let _ = write!(out, "{v}");
        } else {
            out.push_str(&t[..keep]);
        }
        return;
    }
    // The significant digits and `point`: |v| is `0.DIGITS × 10^point`.
    let mut digits = [0u8; 20];
    let (mut n, mut leading, mut int_len) = (0usize, 0i32, 0i32);
    let (mut i, mut dot) = (usize::from(v < 0.0), false);
    while let Some(&b) = s.get(i) {
        match b {
            b'0'..=b'9' => {
                int_len += i32::from(!dot);
                if n == 0 && b == b'0' {
                    leading += 1;
                } else if n < digits.len() {
                    digits[n] = b;
                    n += 1;
                }
            }
            b'.' => dot = true,
            _ => break,
        }
        i += 1;
    }
    // The exponent after the `e`.
    let mut exp = 0i32;
    if s.get(i) == Some(&b'e') {
        let neg = s.get(i + 1) == Some(&b'-');
        for &b in &s[i + 1 + usize::from(neg)..] {
            exp = exp * 10 + i32::from(b - b'0');
        }
        if neg {
            exp = -exp;
        }
    }
    while n > 1 && digits[n - 1] == b'0' {
        n -= 1;
    }
    let point = int_len - leading + exp;
    // The text in `text`, when it is at most 40 bytes long (else, rarely, `{}` writes it).
    let mut text = [b'0'; 40];
    let sign = usize::from(v < 0.0);
    let len = if point <= 0 {
        sign + 2 + (-point) as usize + n
    } else {
        sign + n.max(point as usize) + usize::from((point as usize) < n)
    };
    if len > text.len() || may_be_tie(v, n as i32 - point + 1) {
        let _ = write!(out, "{v}");
        return;
    }
    if sign == 1 {
        text[0] = b'-';
    }
    if point <= 0 {
        // `0.000DIGITS` (the zeros are there already).
        text[sign + 1] = b'.';
        text[len - n..len].copy_from_slice(&digits[..n]);
    } else if (point as usize) < n {
        let p = point as usize;
        text[sign..sign + p].copy_from_slice(&digits[..p]);
        text[sign + p] = b'.';
        text[sign + p + 1..len].copy_from_slice(&digits[p..n]);
    } else {
        // `DIGITS000`.
        text[sign..sign + n].copy_from_slice(&digits[..n]);
    }
    out.push_str(std::str::from_utf8(&text[..len]).unwrap_or(""));
}
