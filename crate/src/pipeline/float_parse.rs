//! `str::parse::<f64>` for the readers' general path (`units.rs`, `rings.rs`, `export.rs`), without
//! core's float parser in the wasm build: the web app's hot module reads the project file with
//! serde_json's correctly rounded reader (`float_roundtrip`) anyway, and core's would be a second
//! one (its 128-bit power table alone is 10.4 KB that does not compress; docs/performance.md
//! "Round 2 session 5: the first load"). Natively it is `str::parse`. In wasm the text is checked
//! against Rust's float syntax, written as a JSON number and read by serde_json: both round
//! correctly, so every text gives the same `f64` and the same rejection (`tests/number_parse.rs`
//! compares [`parse_f64_via_json`] with `str::parse`).

/// `t.parse::<f64>().ok()`.
#[cfg(not(target_arch = "wasm32"))]
pub fn parse_f64(t: &str) -> Option<f64> {
    t.parse::<f64>().ok()
}

/// `t.parse::<f64>().ok()`, through serde_json's reader (see the module doc).
#[cfg(target_arch = "wasm32")]
pub fn parse_f64(t: &str) -> Option<f64> {
    parse_f64_via_json(t)
}

/// What `str::parse::<f64>` gives for `t`, read by serde_json: Rust's syntax is an optional sign,
/// then `inf`, `infinity` or `nan` in any case, or digits with an optional `.` (at least one digit
/// on either side) and an optional exponent `e`/`E`, sign, digits. `None` where `str::parse`
/// fails; beyond the `f64` range `±inf`, as `str::parse` gives.
pub fn parse_f64_via_json(t: &str) -> Option<f64> {
    let (neg, body) = match t.as_bytes().first() {
        Some(b'-') => (true, &t[1..]),
        Some(b'+') => (false, &t[1..]),
        _ => (false, t),
    };
    let signed = |v: f64| if neg { -v } else { v };
    if body.eq_ignore_ascii_case("inf") || body.eq_ignore_ascii_case("infinity") {
        return Some(signed(f64::INFINITY));
    }
    if body.eq_ignore_ascii_case("nan") {
        return Some(f64::NAN);
    }
    let (mantissa, exp) = match body.find(['e', 'E']) {
        Some(i) => (&body[..i], Some(&body[i + 1..])),
        None => (body, None),
    };
    let (int, frac) = match mantissa.find('.') {
        Some(i) => (&mantissa[..i], &mantissa[i + 1..]),
        None => (mantissa, ""),
    };
    let digits = |s: &str| s.bytes().all(|b| b.is_ascii_digit());
    if int.len() + frac.len() == 0 || !digits(int) || !digits(frac) {
        return None;
    }
    let mut json = String::with_capacity(t.len() + 2);
    if neg {
        json.push('-');
    }
    let int = int.trim_start_matches('0');
    json.push_str(if int.is_empty() { "0" } else { int });
    if !frac.is_empty() {
        json.push('.');
        json.push_str(frac);
    }
    if let Some(e) = exp {
        let e_digits = e.strip_prefix(['+', '-']).unwrap_or(e);
        if e_digits.is_empty() || !digits(e_digits) {
            return None;
        }
        json.push('e');
        json.push_str(e);
    }
    // the syntax is JSON's now: serde_json fails only beyond the range of `f64`
    Some(serde_json::from_str::<f64>(&json).unwrap_or(signed(f64::INFINITY)))
}
