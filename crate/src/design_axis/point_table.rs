//! The `chainage,x,y,z` point table: a polyline densified by the design software, interpolated
//! linearly in plan and in z.
//!
//! Reading follows the common CSV rules: optional BOM, LF or CRLF, blank and `#` lines skipped,
//! header names matched case-insensitively after trimming, delimiter `,` `;` or tab detected from
//! the header, decimal comma only with `;` or tab. Any bad row makes the table invalid.

use super::alignment::{frame, normalize_azimuth};
use super::lines::{lines_inclusive, LineIndex};
use super::projection::{hdev_gradient, AxisPoint};
use super::DesignAxisError;
#[allow(unused_imports)]
use crate::fm::Libm;
use thiserror::Error;

/// What is wrong with a point table (the location is added by [`DesignAxisError`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum PointTableError {
    /// The file is not UTF-8.
    #[error("the file is not valid UTF-8")]
    NotUtf8,
    /// No header line.
    #[error("no header line")]
    NoHeader,
    /// A required column is absent from the header.
    #[error("missing column '{0}' in the header")]
    MissingColumn(&'static str),
    /// A column appears twice in the header.
    #[error("column '{0}' appears twice in the header")]
    DuplicateColumn(String),
    /// A required field is empty or absent.
    #[error("missing field '{0}'")]
    MissingField(String),
    /// A field is not a finite number.
    #[error("field '{column}': bad number '{text}'")]
    BadNumber { column: String, text: String },
    /// More fields than the header.
    #[error("more fields than the header")]
    TooManyFields,
    /// Chainage not strictly increasing.
    #[error("chainage {0} does not increase")]
    NotIncreasing(f64),
    /// Two consecutive rows at the same plan position.
    #[error("zero-length segment in plan")]
    ZeroSegment,
    /// Fewer than two rows.
    #[error("the table needs at least two rows, found {0}")]
    TooFewRows(usize),
    /// A line longer than 1 MiB (formats.md "Reading rules").
    #[error("line longer than 1 MiB")]
    LineTooLong,
    /// The CSV reader failed.
    #[error("{0}")]
    Csv(String),
}

/// A design axis given as a point table.
#[derive(Debug, Clone, PartialEq)]
pub struct PointTable {
    /// Rows (chainage, x, y, z), chainage strictly increasing.
    rows: Vec<[f64; 4]>,
}

const COLUMNS: [&str; 4] = ["chainage", "x", "y", "z"];

fn is_skipped(line: &str) -> bool {
    let t = line.trim();
    t.is_empty() || t.starts_with('#')
}

/// Longest accepted line, bytes without its line end.
const MAX_LINE: usize = 1 << 20;

/// At most 60 characters of a quoted field, then `…` (formats.md "Reading rules").
fn cut(s: &str) -> String {
    match s.char_indices().nth(60) {
        Some((k, _)) => format!("{}…", &s[..k]),
        None => s.to_string(),
    }
}

/// Parses a field; decimal comma allowed when `comma` is true.
fn parse_number(text: &str, comma: bool) -> Option<f64> {
    let v = if comma && text.contains(',') {
        text.replacen(',', ".", 1).parse::<f64>().ok()?
    } else {
        text.parse::<f64>().ok()?
    };
    v.is_finite().then_some(v)
}

impl PointTable {
    /// A table from rows (chainage, x, y, z); `Err((row index, reason))` when invalid.
    pub fn from_rows(rows: Vec<[f64; 4]>) -> Result<Self, (usize, PointTableError)> {
        if rows.len() < 2 {
            return Err((rows.len(), PointTableError::TooFewRows(rows.len())));
        }
        for (i, r) in rows.iter().enumerate() {
            if let Some(v) = r.iter().find(|v| !v.is_finite()) {
                return Err((
                    i,
                    PointTableError::BadNumber {
                        column: "?".into(),
                        text: v.to_string(),
                    },
                ));
            }
            if i > 0 {
                let q = &rows[i - 1];
                if r[0] <= q[0] {
                    return Err((i, PointTableError::NotIncreasing(r[0])));
                }
                if r[1] == q[1] && r[2] == q[2] {
                    return Err((i, PointTableError::ZeroSegment));
                }
            }
        }
        Ok(PointTable { rows })
    }

    /// Reads a table from CSV bytes (metres). `path` is only used in error messages.
    pub fn parse(bytes: &[u8], path: &str) -> Result<Self, DesignAxisError> {
        Self::parse_in(bytes, path, 1.0)
    }

    /// Reads a table whose values are in a unit of `metres_per_unit` metres (the project's
    /// `design_axis.linear_unit`); they are converted to metres.
    pub fn parse_in(
        bytes: &[u8],
        path: &str,
        metres_per_unit: f64,
    ) -> Result<Self, DesignAxisError> {
        let err = |line: usize, reason| DesignAxisError::PointTable {
            path: path.into(),
            line,
            reason,
        };
        let text = std::str::from_utf8(bytes).map_err(|e| {
            err(
                LineIndex::new(bytes).line(e.valid_up_to()),
                PointTableError::NotUtf8,
            )
        })?;
        let text = text.strip_prefix('\u{feff}').unwrap_or(text);
        let all_lines = lines_inclusive(text);
        if let Some(k) = all_lines
            .iter()
            .position(|l| l.trim_end_matches(['\r', '\n']).len() > MAX_LINE)
        {
            return Err(err(k + 1, PointTableError::LineTooLong));
        }
        let header = all_lines
            .iter()
            .find(|l| !is_skipped(l))
            .ok_or_else(|| err(1, PointTableError::NoHeader))?;
        let count = |c: char| header.matches(c).count();
        let delim = [(b'\t', count('\t')), (b';', count(';')), (b',', count(','))]
            .into_iter()
            .max_by_key(|&(d, n)| (n, d == b','))
            .map_or(b',', |(d, n)| if n == 0 { b',' } else { d });
        let comma = delim != b',';
        // Comment lines are blanked (keeping their line ends) so that the reader's line
        // numbers stay physical; lines end at LF, CRLF or a lone CR, as an editor counts them.
        let cleaned: String = all_lines
            .iter()
            .map(|l| {
                if l.trim_start().starts_with('#') {
                    &l[l.trim_end_matches(['\r', '\n']).len()..]
                } else {
                    l
                }
            })
            .collect();
        let mut reader = csv::ReaderBuilder::new()
            .has_headers(false)
            .delimiter(delim)
            .flexible(true)
            .trim(csv::Trim::All)
            .from_reader(cleaned.as_bytes());
        let index = LineIndex::new(cleaned.as_bytes());
        // The reader reports the end of the previous record: skip the line ends after it.
        let line_at = |byte: u64| {
            let mut b = byte as usize;
            while matches!(cleaned.as_bytes().get(b), Some(b'\n' | b'\r')) {
                b += 1;
            }
            index.line(b)
        };
        let mut cols: Option<([usize; 4], Vec<String>)> = None;
        let mut rows = Vec::new();
        let mut lines = Vec::new();
        let mut last_line = 1;
        for rec in reader.records() {
            let rec = rec.map_err(|e| {
                let line = e.position().map_or(last_line, |p| line_at(p.byte()));
                err(line, PointTableError::Csv(e.to_string()))
            })?;
            let line = rec.position().map_or(last_line, |p| line_at(p.byte()));
            last_line = line;
            if rec.iter().all(|f| f.is_empty()) {
                continue;
            }
            let Some((idx, names)) = &cols else {
                let names: Vec<String> = rec.iter().map(|f| f.to_string()).collect();
                let mut idx = [0usize; 4];
                for (k, want) in COLUMNS.iter().enumerate() {
                    let found: Vec<usize> = names
                        .iter()
                        .enumerate()
                        .filter(|(_, n)| n.eq_ignore_ascii_case(want))
                        .map(|(i, _)| i)
                        .collect();
                    match found.as_slice() {
                        [] => return Err(err(line, PointTableError::MissingColumn(want))),
                        [i] => idx[k] = *i,
                        _ => {
                            return Err(err(
                                line,
                                PointTableError::DuplicateColumn(want.to_string()),
                            ))
                        }
                    }
                }
                cols = Some((idx, names));
                continue;
            };
            if rec.len() > names.len() {
                return Err(err(line, PointTableError::TooManyFields));
            }
            let mut row = [0.0; 4];
            for (k, &i) in idx.iter().enumerate() {
                let f = rec.get(i).unwrap_or("");
                if f.is_empty() {
                    return Err(err(line, PointTableError::MissingField(names[i].clone())));
                }
                row[k] = parse_number(f, comma).ok_or_else(|| {
                    err(
                        line,
                        PointTableError::BadNumber {
                            column: names[i].clone(),
                            text: cut(f),
                        },
                    )
                })?;
            }
            rows.push(row.map(|v| v * metres_per_unit));
            lines.push(line);
        }
        if cols.is_none() {
            return Err(err(1, PointTableError::NoHeader));
        }
        PointTable::from_rows(rows)
            .map_err(|(i, r)| err(lines.get(i).copied().unwrap_or(last_line), r))
    }

    /// The rows (chainage, x, y, z).
    pub fn rows(&self) -> &[[f64; 4]] {
        &self.rows
    }

    /// First chainage.
    pub fn start_chainage(&self) -> f64 {
        self.rows[0][0]
    }

    /// Last chainage.
    pub fn end_chainage(&self) -> f64 {
        self.rows[self.rows.len() - 1][0]
    }

    /// (x, y, z, azimuth, grade) at a chainage, linear on its segment (end segments extended).
    pub fn evaluate(&self, c: f64) -> (f64, f64, f64, f64, f64) {
        let n = self.rows.len();
        let i = self.rows.partition_point(|r| r[0] <= c).clamp(1, n - 1) - 1;
        let (a, b) = (&self.rows[i], &self.rows[i + 1]);
        let t = (c - a[0]) / (b[0] - a[0]);
        let az = normalize_azimuth((b[2] - a[2]).l_atan2(b[1] - a[1]));
        (
            a[1] + t * (b[1] - a[1]),
            a[2] + t * (b[2] - a[2]),
            a[3] + t * (b[3] - a[3]),
            az,
            (b[3] - a[3]) / (b[0] - a[0]),
        )
    }

    /// Projects a point onto the polyline (closest point in plan). `None` when the closest
    /// point is the first or last row with the foot beyond it.
    pub fn project(&self, p: [f64; 3]) -> Option<AxisPoint> {
        let n = self.rows.len();
        // (distance², segment, raw parameter, clamped parameter)
        let mut best = (f64::INFINITY, 0usize, 0.0f64, 0.0f64);
        for i in 0..n - 1 {
            let (a, b) = (&self.rows[i], &self.rows[i + 1]);
            let (dx, dy) = (b[1] - a[1], b[2] - a[2]);
            let t = ((p[0] - a[1]) * dx + (p[1] - a[2]) * dy) / (dx * dx + dy * dy);
            let tc = t.clamp(0.0, 1.0);
            let d2 = (a[1] + tc * dx - p[0]).powi(2) + (a[2] + tc * dy - p[1]).powi(2);
            // Prefer an interior foot over a clamped one at equal distance.
            if d2 < best.0 || (d2 == best.0 && t == tc && best.2 != best.3) {
                best = (d2, i, t, tc);
            }
        }
        let (_, i, t, tc) = best;
        let eps = 1e-12;
        if (i == 0 && t < -eps) || (i == n - 2 && t > 1.0 + eps) {
            return None;
        }
        let (a, b) = (&self.rows[i], &self.rows[i + 1]);
        let seg_az = (b[2] - a[2]).l_atan2(b[1] - a[1]);
        let chainage = a[0] + tc * (b[0] - a[0]);
        let z = a[3] + tc * (b[3] - a[3]);
        let fx = a[1] + tc * (b[1] - a[1]);
        let fy = a[2] + tc * (b[2] - a[2]);
        let (rx, ry) = (p[0] - fx, p[1] - fy);
        let v = if tc <= 0.0 { i } else { i + 1 };
        if t == tc || v == 0 || v == n - 1 {
            let (tan, nrm) = frame(seg_az);
            let seg_len = (b[1] - a[1]).l_hypot(b[2] - a[2]);
            let g = (b[3] - a[3]) / seg_len;
            return Some(AxisPoint {
                chainage,
                hdev_m: rx * nrm[0] + ry * nrm[1],
                vdev_m: Some(p[2] - z),
                grad_hdev: hdev_gradient(seg_az),
                grad_vdev: Some([-g * tan[0], -g * tan[1], 1.0]),
            });
        }
        // Foot at an interior vertex: the side is taken from the bisector of the two segments.
        let (p0, p1, p2) = (&self.rows[v - 1], &self.rows[v], &self.rows[v + 1]);
        let az1 = (p1[2] - p0[2]).l_atan2(p1[1] - p0[1]);
        let az2 = (p2[2] - p1[2]).l_atan2(p2[1] - p1[1]);
        let (_, n1) = frame(az1);
        let (_, n2) = frame(az2);
        let side = rx * (n1[0] + n2[0]) + ry * (n1[1] + n2[1]);
        let dist = rx.l_hypot(ry);
        let sign = if side < 0.0 { -1.0 } else { 1.0 };
        let grad_hdev = if dist > 0.0 {
            [sign * rx / dist, sign * ry / dist, 0.0]
        } else {
            let (bx, by) = (n1[0] + n2[0], n1[1] + n2[1]);
            let l = bx.l_hypot(by);
            [bx / l, by / l, 0.0]
        };
        Some(AxisPoint {
            chainage: p1[0],
            hdev_m: sign * dist,
            vdev_m: Some(p[2] - p1[3]),
            grad_hdev,
            grad_vdev: Some([0.0, 0.0, 1.0]),
        })
    }
}
