//! The `nivel` inclinometer format (formats.md "Import mapping"): each line is a time, then a
//! Leica Nivel210/220 response `C1N1 X:+0.339 Y:-1.575 T:+10.5` (the sensor's answer to
//! `N0C0 G A`, as a datalogger writes it: spaces may follow the colons). The time is the text
//! before the `C<digit>N<digit>` token, trimmed of spaces and of one trailing `,`, `;` or tab.
//!
//! A reading the sensor cannot give as a number (an over-range flag in place of the digits,
//! e.g. `X:+OVER` or `X:>1.51`) is rejected as flagged out of range.

use super::reader::quote_field;
use super::reason::Reason;

/// A response: its node (`C1N1`) and the texts of X and Y.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Response<'a> {
    pub node: &'a str,
    pub x: Option<&'a str>,
    pub y: Option<&'a str>,
    /// The whole response (for messages).
    pub text: &'a str,
}

/// The `C<digit>N<digit>` token's position (a token followed by a space or the end).
fn token(b: &[u8]) -> Option<usize> {
    (0..b.len().saturating_sub(3)).find(|&i| {
        b[i] == b'C'
            && b[i + 1].is_ascii_digit()
            && b[i + 2] == b'N'
            && b[i + 3].is_ascii_digit()
            && (i == 0 || !b[i - 1].is_ascii_alphanumeric())
            && b.get(i + 4).is_none_or(|c| c.is_ascii_whitespace())
    })
}

/// Splits a line into its time text and response; `None` for a line without a response.
pub fn split(line: &str) -> Option<(&str, Response<'_>)> {
    let i = token(line.as_bytes())?;
    let mut time = line[..i].trim_end_matches(' ');
    if let Some(t) = time.strip_suffix([',', ';', '\t']) {
        time = t;
    }
    let time = time.trim_matches(' ');
    let rest = &line[i..];
    let value = |key: &str| -> Option<&str> {
        let k = rest.find(key)?;
        let v = rest[k + key.len()..].trim_start();
        Some(v.split_ascii_whitespace().next().unwrap_or(""))
    };
    Some((
        time,
        Response {
            node: &line[i..i + 4],
            x: value("X:"),
            y: value("Y:"),
            text: rest.trim_end(),
        },
    ))
}

impl<'a> Response<'a> {
    /// The X and Y texts, or why they cannot be read.
    pub fn readings(&self) -> Result<(&'a str, &'a str), Reason> {
        let (Some(x), Some(y)) = (self.x, self.y) else {
            return Err(Reason::Nivel(quote_field(self.text)));
        };
        for v in [x, y] {
            let numeric = !v.is_empty()
                && v.bytes()
                    .all(|c| c.is_ascii_digit() || matches!(c, b'+' | b'-' | b'.'))
                && v.bytes().any(|c| c.is_ascii_digit());
            if !numeric {
                return Err(Reason::SensorRange(quote_field(v)));
            }
        }
        Ok((x, y))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn responses() {
        let (t, r) = split("2024-03-01 10:00:00.5; C1N1 X:+0.339 Y:-1.575 T:+10.5").unwrap();
        assert_eq!(t, "2024-03-01 10:00:00.5");
        assert_eq!(
            (r.node, r.readings().unwrap()),
            ("C1N1", ("+0.339", "-1.575"))
        );
        let (t, r) = split("12:00:01\tC5N7 X: -12.43 Y: 587.54 T: 23.3").unwrap();
        assert_eq!((t, r.node), ("12:00:01", "C5N7"));
        assert_eq!(r.readings().unwrap(), ("-12.43", "587.54"));
        assert!(split("2024-03-01 10:00:00 no answer").is_none());
        let (_, r) = split("1 C1N2 X:+OVER Y:+0.1 T:+1").unwrap();
        assert!(matches!(r.readings(), Err(Reason::SensorRange(_))));
        let (_, r) = split("1 C1N2 T:+1").unwrap();
        assert!(matches!(r.readings(), Err(Reason::Nivel(_))));
    }
}
