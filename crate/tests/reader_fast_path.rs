//! The reader's quote-free fast path (a line without `"` is cut at its delimiter without
//! csv-core) against csv-core itself: the same line with every field quoted goes through
//! csv-core, and RFC 4180 says both are the same record. Fields, their count (also past the 32
//! lent without allocation), trimming and the invalid-UTF-8 rejection must agree for every
//! delimiter and chunk size.

#![cfg(not(target_arch = "wasm32"))]

use proptest::prelude::*;
#[path = "support/records.rs"]
mod support;
use shieldpose::pipeline::LineError;
use support::records;

/// A field's bytes: digits, letters, spaces, tabs, the other delimiters, UTF-8 and stray bytes
/// that make it invalid, but never a quote, a line end or the delimiter.
fn field(d: u8) -> impl Strategy<Value = Vec<u8>> {
    let byte = prop_oneof![
        4 => prop::sample::select(b"0123456789.-+eE".to_vec()),
        2 => prop::sample::select(b"abcXYZ _\t;,|#".to_vec()),
        1 => prop::sample::select(vec![0xC3u8, 0xA9, 0xE6, 0x97, 0xB6, 0x80, 0xFF]),
    ];
    prop::collection::vec(byte, 0..12)
        .prop_map(move |v| v.into_iter().filter(|&b| b != d).collect())
}

fn line(fields: &[Vec<u8>], d: u8, quoted: bool) -> Vec<u8> {
    let mut l = Vec::new();
    for (k, f) in fields.iter().enumerate() {
        if k > 0 {
            l.push(d);
        }
        if quoted {
            l.push(b'"');
        }
        l.extend_from_slice(f);
        if quoted {
            l.push(b'"');
        }
    }
    l
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn plain_lines_read_as_csv_core_reads_them_quoted(
        d in prop::sample::select(vec![b',', b';', b'\t']),
        rows in prop::collection::vec(
            prop::collection::vec(field(0), 1..40), 1..6),
        chunk in 1usize..64,
        crlf in any::<bool>(),
    ) {
        let rows: Vec<Vec<Vec<u8>>> = rows
            .into_iter()
            .map(|r| r.into_iter().map(|f| f.into_iter().filter(|&b| b != d).collect()).collect())
            .collect();
        let end: &[u8] = if crlf { b"\r\n" } else { b"\n" };
        let (mut plain, mut quoted) = (Vec::new(), Vec::new());
        let mut kept = 0;
        for r in &rows {
            let p = line(r, d, false);
            // Blank and comment lines are skipped unquoted but not quoted: leave them out.
            if p.first().is_none_or(|&b| b == b'#') || p.iter().all(u8::is_ascii_whitespace) {
                continue;
            }
            kept += 1;
            plain.extend_from_slice(&p);
            plain.extend_from_slice(end);
            quoted.extend_from_slice(&line(r, d, true));
            quoted.extend_from_slice(end);
        }
        let a = records(&plain, d, chunk);
        let b = records(&quoted, d, 1 << 20);
        prop_assert_eq!(a.len(), kept);
        prop_assert_eq!(a, b);
    }
}

#[test]
fn many_fields_invalid_utf8_and_trimming() {
    let wide: Vec<String> = (0..40).map(|k| format!(" {k} ")).collect();
    let text = format!("{}\n", wide.join(","));
    let r = records(text.as_bytes(), b',', 7);
    let want: Vec<String> = (0..40).map(|k| k.to_string()).collect();
    assert_eq!(r, vec![(1, Ok(want))]);
    // An ASCII delimiter between the two bytes of `é` makes both fields invalid.
    let r = records(b"1,2\n\xC3,\xA9\n\xC3\xA9 ,3\n", b',', 2);
    assert_eq!(
        r,
        vec![
            (1, Ok(vec!["1".to_string(), "2".to_string()])),
            (2, Err(LineError::InvalidUtf8)),
            (3, Ok(vec!["é".to_string(), "3".to_string()])),
        ]
    );
}
