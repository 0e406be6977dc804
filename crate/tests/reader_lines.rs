//! The reader's quote-free fast path (`plain_line.rs`: 8 bytes at a time natively, 16 with wasm
//! SIMD) against csv-core, natively and in the wasm build (`make test-wasm` runs this file under
//! Node): each generated line is read as it is and with every field quoted, which csv-core reads
//! (RFC 4180: the same record). Lines of every length from 0 to 100 bytes (so every tail of a
//! 16-byte block), 1 to 40 fields (past the 32 lent without allocation), invalid UTF-8, and a
//! quoted field holding the delimiter at any place (the fast path must hand that line to csv-core).

#[path = "support/records.rs"]
mod support;
use support::records;

#[cfg(target_arch = "wasm32")]
use wasm_bindgen_test::wasm_bindgen_test as test;

/// A small deterministic generator (64-bit LCG, the high bits).
struct Lcg(u64);

impl Lcg {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((self.0 >> 33) % n as u64) as usize
    }
}

/// Field bytes: digits, letters, spaces, tabs, the other delimiters, UTF-8 and stray bytes that
/// make it invalid; never a quote, a line end or the delimiter `d`.
const BYTES: &[u8] = b"0123456789.-+eE0123456789abcXYZ _\t;,|#\xC3\xA9\xE6\x97\xB6\x80\xFF";

/// A data line's text as read and as csv-core reads it (every field quoted), of about `len` + 1
/// bytes.
fn line(g: &mut Lcg, d: u8, len: usize) -> (Vec<u8>, Vec<u8>) {
    let fields = 1 + g.below(40);
    let per = len / fields;
    let quoted_one = (g.below(4) == 0).then(|| g.below(fields));
    let (mut plain, mut quoted) = (Vec::new(), Vec::new());
    for k in 0..fields {
        if k > 0 {
            plain.push(d);
            quoted.push(d);
        }
        let n = per + usize::from(k < len % fields.max(1));
        let mut f: Vec<u8> = (0..n)
            .map(|_| BYTES[g.below(BYTES.len())])
            .filter(|&b| b != d)
            .collect();
        if k == 0 {
            // a data line: not blank, not a comment
            f.insert(0, b'r');
        }
        if quoted_one == Some(k) {
            // a field holding the delimiter, quoted: only csv-core reads this line
            f.insert(f.len() / 2, d);
            plain.push(b'"');
            plain.extend_from_slice(&f);
            plain.push(b'"');
        } else {
            plain.extend_from_slice(&f);
        }
        quoted.push(b'"');
        quoted.extend_from_slice(&f);
        quoted.push(b'"');
    }
    (plain, quoted)
}

#[test]
fn quote_free_lines_read_as_csv_core_reads_them_quoted() {
    let mut g = Lcg(11);
    for d in [b',', b';', b'\t'] {
        let (mut plain, mut quoted) = (Vec::new(), Vec::new());
        for len in 0..=100 {
            for _ in 0..6 {
                let (p, q) = line(&mut g, d, len);
                plain.extend_from_slice(&p);
                plain.push(b'\n');
                quoted.extend_from_slice(&q);
                quoted.push(b'\n');
            }
        }
        let want = records(&quoted, d, quoted.len());
        assert_eq!(want.len(), 101 * 6);
        for chunk in [plain.len(), 4096, 61, 7] {
            let got = records(&plain, d, chunk);
            assert_eq!(got.len(), want.len());
            for (g, w) in got.iter().zip(&want) {
                assert_eq!(g, w, "delimiter {:?}, chunks of {chunk}", d as char);
            }
        }
    }
}
