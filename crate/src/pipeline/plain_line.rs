//! A line without quotes cut at its ASCII delimiter (the reader's fast path, formats.md
//! "Reading rules for every CSV"): the same trimmed fields that csv-core's tokenizer and the
//! reader's `emit` give for it, found in one pass over 8 bytes at a time (SWAR byte equality;
//! in the wasm build 16 at a time, wasm SIMD) and lent without copying. Lines with a quote go to csv-core (`ChunkedCsv`).

use super::reader::{trim, Fields, Header, LineError};

/// Bytes of `w` equal to `b`: the high bit of each such byte set, exactly (no carry crosses a
/// byte: `(x & 0x7f) + 0x7f` is at most `0xfe`).
fn eq_mask(w: u64, b: u8) -> u64 {
    const LO: u64 = 0x0101_0101_0101_0101;
    const HI: u64 = 0x8080_8080_8080_8080;
    let x = w ^ (LO * u64::from(b));
    !(((x & !HI) + !HI) | x) & HI
}

/// A line's 8-byte word at `i` (little-endian: byte `i + k` in bits `8k..8k + 8`).
fn word(text: &[u8], i: usize) -> u64 {
    let mut b = [0u8; 8];
    b.copy_from_slice(&text[i..i + 8]);
    u64::from_le_bytes(b)
}

/// Lends a line without quotes cut at the ASCII delimiter `d` as trimmed `&str`s: what
/// csv-core and [`emit`] make of it (csv-core keeps every byte but the delimiters, and a line cut
/// at ASCII bytes is valid UTF-8 exactly when every field is), in one pass over 8 bytes at a
/// time (16 with wasm SIMD: a line of the 104 MB drive's inclinometer log is ≈ 40 bytes) and
/// without copying. `false` (nothing lent) when the line has a quote.
pub(super) fn split_plain(
    header: &Header,
    line: u64,
    text: &[u8],
    d: u8,
    on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>),
) -> bool {
    // The delimiters' positions (the first 32).
    let mut ends = [0u32; 33];
    let mut n = 0;
    let len = text.len();
    #[cfg(all(target_arch = "wasm32", target_feature = "simd128"))]
    if len >= 16 {
        // 16 bytes at a time (wasm SIMD): the quote and delimiter bytes of a block as bit masks.
        use core::arch::wasm32::{u8x16, u8x16_bitmask, u8x16_eq, u8x16_splat};
        let (q, dv) = (u8x16_splat(b'"'), u8x16_splat(d));
        let masks = |i: usize| {
            let b = &text[i..i + 16];
            let v = u8x16(
                b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9], b[10], b[11], b[12],
                b[13], b[14], b[15],
            );
            (
                u8x16_bitmask(u8x16_eq(v, q)),
                u8x16_bitmask(u8x16_eq(v, dv)),
            )
        };
        let mut block = |i: usize, keep: u16| {
            let (qm, dm) = masks(i);
            if qm & keep != 0 {
                return false;
            }
            let mut m = dm & keep;
            while m != 0 {
                if n < 32 {
                    ends[n] = (i + m.trailing_zeros() as usize) as u32;
                }
                n += 1;
                m &= m - 1;
            }
            true
        };
        let mut i = 0;
        while i + 16 <= len {
            if !block(i, u16::MAX) {
                return false;
            }
            i += 16;
        }
        // The last bytes: the line's last block, without the bytes already scanned.
        if i < len && !block(len - 16, u16::MAX << (16 - (len - i))) {
            return false;
        }
        return lend(header, line, text, d, &mut ends, n, on_rec);
    }
    // `keep`: the bytes of the word not seen yet (high bits of their byte set).
    let mut scan = |w: u64, at: usize, keep: u64| {
        if eq_mask(w, b'"') & keep != 0 {
            return false;
        }
        let mut m = eq_mask(w, d) & keep;
        while m != 0 {
            if n < 32 {
                ends[n] = (at + (m.trailing_zeros() / 8) as usize) as u32;
            }
            n += 1;
            m &= m - 1;
        }
        true
    };
    const ALL: u64 = 0x8080_8080_8080_8080;
    if len >= 8 {
        let mut i = 0;
        while i + 8 <= len {
            if !scan(word(text, i), i, ALL) {
                return false;
            }
            i += 8;
        }
        // The last bytes: the line's last word, without the bytes already scanned.
        if i < len && !scan(word(text, len - 8), len - 8, ALL << (8 * (8 - (len - i)))) {
            return false;
        }
    } else {
        let mut b = [0u8; 8];
        b[..len].copy_from_slice(text);
        if !scan(u64::from_le_bytes(b), 0, ALL) {
            return false;
        }
    }
    lend(header, line, text, d, &mut ends, n, on_rec)
}

/// Lends the fields of a quote-free line whose first `n` delimiters (at most 32 recorded) are
/// at `ends`; `true`.
fn lend(
    header: &Header,
    line: u64,
    text: &[u8],
    d: u8,
    ends: &mut [u32; 33],
    n: usize,
    on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>),
) -> bool {
    let len = text.len();
    let Ok(t) = std::str::from_utf8(text) else {
        on_rec(header, line, Err(LineError::InvalidUtf8));
        return true;
    };
    if n >= 32 || len > u32::MAX as usize {
        // More than 32 fields: all of them in a vector.
        let v: Vec<&str> = t.split(d as char).map(trim).collect();
        on_rec(header, line, Ok(&v));
        return true;
    }
    ends[n] = len as u32;
    let ends = &ends[..=n];
    if ends.len() <= 8 {
        lend_fields::<8>(header, line, t, ends, on_rec);
    } else {
        lend_fields::<32>(header, line, t, ends, on_rec);
    }
    true
}

/// The fields of `t` that end at `ends` (each after the previous end's delimiter), trimmed,
/// lent from an array of `N >= ends.len()`.
fn lend_fields<const N: usize>(
    header: &Header,
    line: u64,
    t: &str,
    ends: &[u32],
    on_rec: &mut dyn FnMut(&Header, u64, Fields<'_>),
) {
    let mut buf = [""; N];
    let mut start = 0;
    for (f, &e) in buf.iter_mut().zip(ends) {
        *f = trim(t.get(start..e as usize).unwrap_or(""));
        start = e as usize + 1;
    }
    on_rec(header, line, Ok(&buf[..ends.len()]));
}
