//! The rings file `ring,chainage_m` (`docs/steering.md` "Ring table"): the CSV reading rules of
//! formats.md (BOM, comments, blank lines, delimiter from the header, decimal comma with `;` or
//! tab), but like a design axis it is never read in part: any bad row stops the run with
//! `PATH:LINE:COLUMN: REASON`.

use super::{ChunkedCsv, Fields, Header, LineError, Reason};
use crate::steering::rings::Ring;
use thiserror::Error;

/// Why a rings file cannot be used (typed: `rings.*` messages, `crate::messages::errors`).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RingsError {
    #[error("{path}:1: no header line")]
    NoHeader { path: String },
    #[error("{path}:{line}: header has no '{column}' column")]
    MissingColumn {
        path: String,
        line: u64,
        column: String,
    },
    #[error("{path}:{line}:{column}: {reason}")]
    Row {
        path: String,
        line: u64,
        column: String,
        reason: RingReason,
    },
    #[error("{path}: no rings")]
    Empty { path: String },
}

/// What is wrong with a row of the rings file.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum RingReason {
    /// A reason a log's row has too: the line cannot be split into fields, or the chainage is
    /// not a (finite) number.
    #[error("{0}")]
    Field(Reason),
    /// The header line itself cannot be split.
    #[error("header: {0}")]
    Header(LineError),
    #[error("missing field")]
    Missing,
    /// Two rings at one chainage (the other's name and line).
    #[error("ring {name} has the chainage of ring {other} (line {other_line}): {chainage_m}")]
    SameChainage {
        name: String,
        other: String,
        other_line: u64,
        chainage_m: f64,
    },
}

/// A chainage field: a finite number, `,` as decimal point only with `;` or tab delimiters.
fn parse_number(s: &str, decimal_comma: bool) -> Result<f64, RingReason> {
    let t = if decimal_comma && s.contains(',') && !s.contains('.') {
        s.replacen(',', ".", 1)
    } else {
        s.to_string()
    };
    let plain = t
        .bytes()
        .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'));
    match super::float_parse::parse_f64(&t) {
        Some(v) if v.is_finite() && plain => Ok(v),
        Some(_) if plain => Err(RingReason::Field(Reason::NonFinite(s.to_string()))),
        _ => Err(RingReason::Field(Reason::number(s))),
    }
}

/// Reads a rings file. `path` is only used in messages. Equal chainages are an error (at the
/// later row).
pub fn parse_rings(bytes: &[u8], path: &str) -> Result<Vec<Ring>, RingsError> {
    let mut csv = ChunkedCsv::new();
    let mut rings: Vec<(u64, Ring)> = Vec::new();
    let mut error: Option<RingsError> = None;
    let mut cols: Option<(usize, usize)> = None;
    let mut on = |h: &Header, line: u64, fields: Fields<'_>| {
        if error.is_some() {
            return;
        }
        let (ri, ci) = match cols {
            Some(c) => c,
            None => match (h.find("ring"), h.find("chainage_m")) {
                (Some(r), Some(c)) => *cols.insert((r, c)),
                (r, _) => {
                    error = Some(RingsError::MissingColumn {
                        path: path.into(),
                        line: h.line,
                        column: if r.is_none() { "ring" } else { "chainage_m" }.into(),
                    });
                    return;
                }
            },
        };
        let row_err = |column: &str, reason: RingReason| RingsError::Row {
            path: path.into(),
            line,
            column: column.into(),
            reason,
        };
        let fields = match fields {
            Ok(f) => f,
            Err(e) => {
                error = Some(row_err("-", RingReason::Field(Reason::Line(e))));
                return;
            }
        };
        let get = |i: usize| fields.get(i).copied().filter(|s| !s.is_empty());
        // The first bad field in header order is named.
        let mut order = [(ri, true), (ci, false)];
        if ci < ri {
            order.swap(0, 1);
        }
        let mut name = None;
        let mut chainage = None;
        for (i, is_ring) in order {
            let column = h.names[i].as_str();
            let Some(v) = get(i) else {
                error = Some(row_err(column, RingReason::Missing));
                return;
            };
            if is_ring {
                name = Some(v.to_string());
            } else {
                match parse_number(v, h.dialect.decimal_comma) {
                    Ok(c) => chainage = Some(c),
                    Err(reason) => {
                        error = Some(row_err(column, reason));
                        return;
                    }
                }
            }
        }
        let (Some(name), Some(chainage_m)) = (name, chainage) else {
            return;
        };
        if let Some((l, r)) = rings.iter().find(|(_, r)| r.chainage_m == chainage_m) {
            error = Some(row_err(
                h.names[ci].as_str(),
                RingReason::SameChainage {
                    name,
                    other: r.name.clone(),
                    other_line: *l,
                    chainage_m,
                },
            ));
            return;
        }
        rings.push((line, Ring { name, chainage_m }));
    };
    let read = csv
        .push_records(bytes, &mut on)
        .and_then(|_| csv.finish_records(&mut on));
    if let Some(e) = error {
        return Err(e);
    }
    if let Err(e) = read {
        return Err(RingsError::Row {
            path: path.into(),
            line: e.line,
            column: "-".into(),
            reason: RingReason::Header(e.reason),
        });
    }
    match csv.header() {
        None => Err(RingsError::NoHeader { path: path.into() }),
        Some(h) if cols.is_none() => {
            // A header without rows: its columns are still checked.
            for c in ["ring", "chainage_m"] {
                if h.find(c).is_none() {
                    return Err(RingsError::MissingColumn {
                        path: path.into(),
                        line: h.line,
                        column: c.into(),
                    });
                }
            }
            Err(RingsError::Empty { path: path.into() })
        }
        Some(_) => Ok(rings.into_iter().map(|(_, r)| r).collect()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_and_locates_errors() {
        let r = parse_rings(
            b"\xef\xbb\xbf# rings\nRing;Chainage_m\n\n120;2001,5\r\n121;2003\n",
            "r.csv",
        )
        .unwrap();
        assert_eq!(r.len(), 2);
        assert_eq!((r[0].name.as_str(), r[0].chainage_m), ("120", 2001.5));
        assert_eq!(r[1].chainage_m, 2003.0);
        let e = parse_rings(b"ring,chainage_m\n1,10\n2,x\n", "r.csv").unwrap_err();
        assert_eq!(e.to_string(), "r.csv:3:chainage_m: unparsable number 'x'");
        let e = parse_rings(b"ring,chainage_m\n1,10\n,11\n", "r.csv").unwrap_err();
        assert_eq!(e.to_string(), "r.csv:3:ring: missing field");
        // both fields bad: the first in header order is named, whichever column comes first
        let e = parse_rings(b"ring,chainage_m\n,x\n", "r.csv").unwrap_err();
        assert_eq!(e.to_string(), "r.csv:2:ring: missing field");
        let e = parse_rings(b"chainage_m,ring\nx,\n", "r.csv").unwrap_err();
        assert_eq!(e.to_string(), "r.csv:2:chainage_m: unparsable number 'x'");
        let e = parse_rings(b"ring,chainage\n1,10\n", "r.csv").unwrap_err();
        assert_eq!(e.to_string(), "r.csv:1: header has no 'chainage_m' column");
        let e = parse_rings(b"ring,chainage_m\n1,10\n2,10\n", "r.csv").unwrap_err();
        assert!(
            e.to_string()
                .starts_with("r.csv:3:chainage_m: ring 2 has the chainage of ring 1 (line 2)"),
            "{e}"
        );
        assert!(matches!(
            parse_rings(b"ring,chainage_m\n", "r.csv"),
            Err(RingsError::Empty { .. })
        ));
        assert!(matches!(
            parse_rings(b"", "r.csv"),
            Err(RingsError::NoHeader { .. })
        ));
    }
}
