//! Column names compared ignoring case (formats.md "Reading rules": "matched case-insensitively
//! after trimming") without Unicode's case tables, which `str::to_lowercase` brings into the web
//! app's first load (≈ 11 KB gzip, docs/performance.md "Round 2 session 5: the first load"):
//! the letters of the scripts a log's header is written in — ASCII, Latin-1 (`Höhe`, `HÖHE`),
//! Greek and the basic Cyrillic letters — fold to lower case exactly as `char::to_lowercase`
//! folds them (a unit test compares every one); every other character must be the same
//! (Chinese names have no case).

/// `c` in lower case, for the letters above; any other character as it is.
fn fold(c: char) -> char {
    let shift = |k: u32| char::from_u32(c as u32 + k).unwrap_or(c);
    match c {
        'A'..='Z' => shift(32),
        // Latin-1 capitals, without the multiplication sign
        'À'..='Þ' if c != '×' => shift(32),
        // Greek capitals (U+03A2 is unassigned); the final sigma folds like sigma, as
        // `str::to_lowercase` writes either one for a capital sigma
        'Α'..='Ω' if c != '\u{3A2}' => shift(32),
        'ς' => 'σ',
        // Cyrillic: А–Я, then Ѐ–Џ
        'А'..='Я' => shift(32),
        'Ѐ'..='Џ' => shift(80),
        _ => c,
    }
}

/// Whether two column names are the same ignoring case.
pub fn same_name(a: &str, b: &str) -> bool {
    a.chars().map(fold).eq(b.chars().map(fold))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every letter folded here folds as `char::to_lowercase` folds it, and the folded ranges
    /// hold every letter of them that has a one-character lower case.
    #[test]
    fn folds_as_unicode_does_in_its_ranges() {
        let ranges = ['A'..='Z', 'À'..='Þ', 'Α'..='Ω', 'А'..='Я', 'Ѐ'..='Џ'];
        for c in ranges.into_iter().flatten() {
            let lower: Vec<char> = c.to_lowercase().collect();
            if lower.len() == 1 && lower[0] != c {
                assert_eq!(fold(c), lower[0], "{c}");
            } else {
                assert_eq!(fold(c), c, "{c}");
            }
        }
        // lower case letters and everything else stay
        for c in ['a', 'é', 'σ', 'я', 'ё', '×', '1', '_', '时', '间', 'ß', 'İ'] {
            assert_eq!(fold(c), c, "{c}");
        }
        assert_eq!(fold('ς'), 'σ');
    }

    #[test]
    fn names_match_as_str_to_lowercase_matches_them() {
        let pairs = [
            ("Höhe", "HÖHE"),
            ("ZEIT", "zeit"),
            ("Élévation", "ÉLÉVATION"),
            ("ΣΤΑΘΜΟΣ", "σταθμος"),
            ("ΣΤΑΘΜΟΣ", "σταθμοσ"),
            ("Время", "ВРЕМЯ"),
            ("时间", "时间"),
        ];
        for (a, b) in pairs {
            assert!(same_name(a, b), "{a} {b}");
        }
        for (a, b) in [
            ("Höhe", "Hohe"),
            ("时间", "時間"),
            ("time", "time "),
            ("x", "xx"),
        ] {
            assert!(!same_name(a, b), "{a} {b}");
            assert_ne!(a.to_lowercase(), b.to_lowercase());
        }
    }
}
