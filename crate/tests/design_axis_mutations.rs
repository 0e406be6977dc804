//! Mutated real axis files through the fuzz harness (`fuzz/src/harness.rs`, target
//! `design_axis`): numbers replaced by extreme values, attributes and lines dropped, the file
//! cut short. Nothing may panic; every refusal must name a line of the file. Deterministic
//! (a fixed xorshift sequence), so a failure is reproducible.

#[allow(dead_code)]
#[path = "../../fuzz/src/harness.rs"]
mod harness;

use shieldpose::design_axis::DesignAxis;

const FILES: [&str; 4] = [
    "civil3d_a_kolu.xml",
    "aplitop_mdt_spirals.xml",
    "novapoint_sammalniementie.xml",
    "openroads_indot_usft.xml",
];

const VALUES: [&str; 14] = [
    "0", "-0", "1e308", "-1e308", "1e-308", "INF", "NaN", "0.001", "0.999", "-1", "1e15", "", "x",
    "4.9e-324",
];

struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        self.0
    }
    fn below(&mut self, n: usize) -> usize {
        (self.next() % n.max(1) as u64) as usize
    }
}

/// Byte ranges of the numbers in `text`.
fn numbers(text: &str) -> Vec<(usize, usize)> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        if b[i].is_ascii_digit() {
            let s = i;
            while i < b.len() && (b[i].is_ascii_digit() || b[i] == b'.') {
                i += 1;
            }
            out.push((s, i));
        }
        i += 1;
    }
    out
}

#[test]
fn mutated_real_files_never_panic() {
    let dir = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/real/landxml/");
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    let mut refused = 0;
    let mut read = 0;
    for f in FILES {
        let text = std::fs::read_to_string(format!("{dir}{f}")).unwrap();
        let nums = numbers(&text);
        let lines: Vec<&str> = text.split_inclusive('\n').collect();
        for _ in 0..100 {
            let m = match rng.below(4) {
                0 | 1 => {
                    // One to three numbers replaced.
                    let mut t = text.clone();
                    let mut picks: Vec<(usize, usize)> = (0..1 + rng.below(3))
                        .map(|_| nums[rng.below(nums.len())])
                        .collect();
                    picks.sort();
                    picks.dedup();
                    for (s, e) in picks.into_iter().rev() {
                        t.replace_range(s..e, VALUES[rng.below(VALUES.len())]);
                    }
                    t
                }
                2 => {
                    let k = rng.below(lines.len());
                    lines
                        .iter()
                        .enumerate()
                        .filter(|(i, _)| *i != k)
                        .map(|(_, l)| *l)
                        .collect()
                }
                _ => {
                    let mut cut = rng.below(text.len());
                    while !text.is_char_boundary(cut) {
                        cut -= 1;
                    }
                    text[..cut].to_string()
                }
            };
            let r = std::panic::catch_unwind(|| harness::design_axis(m.as_bytes()));
            assert!(r.is_ok(), "{f}: panicked on\n{m}");
            match DesignAxis::parse(m.as_bytes(), f, None) {
                Ok(_) => read += 1,
                Err(e) => {
                    refused += 1;
                    // Lines as an editor counts them: CRLF, lone CR and lone LF each end one.
                    let n = 1
                        + m.matches("\r\n").count()
                        + m.replace("\r\n", "").matches(['\r', '\n']).count();
                    let line = e.line();
                    assert!((1..=n).contains(&line), "{f}: line {line} of {n}: {e}");
                }
            }
        }
    }
    // Both outcomes occur (the mutations are neither all harmless nor all fatal).
    assert!(read > 50 && refused > 50, "{read} read, {refused} refused");
}
