//! Row checks of the two logs (formats.md "Reading rules", "Total-station log", "Inclinometer
//! log"): each data row becomes an accepted record or a [`Rejection`] naming the offending column.

use super::error::PipelineError;
use super::reader::{Fields, Header, RawRow};
use super::time::{parse_time, parse_time_cached, Time, TimeKind};
use nalgebra::Vector3;

/// A rejected row: `PATH:LINE:COLUMN: REASON` on stderr.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Rejection {
    pub line: u64,
    /// The header name as spelled, or `-` for a whole-row problem.
    pub column: String,
    pub reason: String,
}

/// The per-file order check and accounting.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct FileState {
    pub kind: Option<TimeKind>,
    pub last_ns: Option<i64>,
    pub read: usize,
    pub accepted: usize,
    pub rejections: Vec<Rejection>,
}

impl FileState {
    /// Time kind and order: equal times are fine, earlier than the last accepted row is not.
    fn check_time(
        &self,
        ns: i64,
        kind: TimeKind,
        raw: &str,
        column: &str,
    ) -> Result<(), Rejection> {
        if let Some(k) = self.kind {
            if k != kind {
                return Err(reject_at(
                    column,
                    format!(
                        "{} time {raw} in a log of {} times",
                        kind.as_str(),
                        k.as_str()
                    ),
                ));
            }
        }
        match self.last_ns {
            Some(last) if ns < last => Err(reject_at(
                column,
                format!("time {raw} is earlier than the previous accepted row"),
            )),
            _ => Ok(()),
        }
    }

    fn accept(&mut self, ns: i64, kind: TimeKind) {
        self.kind = Some(kind);
        self.last_ns = Some(ns);
        self.accepted += 1;
    }

    fn reject(&mut self, line: u64, r: Rejection) {
        self.rejections.push(Rejection { line, ..r });
    }
}

fn reject_at(column: &str, reason: String) -> Rejection {
    Rejection {
        line: 0,
        column: column.to_string(),
        reason,
    }
}

/// Why a number field is bad.
fn parse_number(s: &str, decimal_comma: bool) -> Result<f64, String> {
    let mut fixed = [0u8; 64];
    let t = if decimal_comma && s.contains(',') && !s.contains('.') {
        if s.len() <= fixed.len() {
            // `,` -> `.` (the first one) without allocating.
            let b = &mut fixed[..s.len()];
            b.copy_from_slice(s.as_bytes());
            if let Some(i) = b.iter().position(|&c| c == b',') {
                b[i] = b'.';
            }
            std::str::from_utf8(&fixed[..s.len()]).unwrap_or(s)
        } else {
            return parse_plain(&s.replacen(',', ".", 1), s);
        }
    } else {
        s
    };
    parse_plain(t, s)
}

fn parse_plain(t: &str, s: &str) -> Result<f64, String> {
    // A finite value can only come from digits, signs, `.` and an exponent (the other
    // spellings `f64` accepts are inf, infinity and nan): no character scan is needed.
    match t.parse::<f64>() {
        Ok(v) if v.is_finite() => {
            debug_assert!(t
                .bytes()
                .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E')));
            Ok(v)
        }
        Ok(_) => Err(format!("non-finite value '{s}'")),
        Err(_) => Err(format!("unparsable number '{s}'")),
    }
}

/// Column positions of a log, resolved from its header.
#[derive(Debug, Clone)]
struct Columns {
    /// (role, index) sorted by index: checked in header order so the first bad field is named.
    required: Vec<(usize, usize)>,
    names: Vec<String>,
    width: usize,
}

impl Columns {
    fn new(file: &str, h: &Header, required: &[&str]) -> Result<Self, PipelineError> {
        let mut req = Vec::new();
        for (role, name) in required.iter().enumerate() {
            let idx = h.find(name).ok_or_else(|| PipelineError::MissingColumn {
                file: file.to_string(),
                line: h.line,
                column: name.to_string(),
            })?;
            req.push((role, idx));
        }
        req.sort_by_key(|&(_, i)| i);
        Ok(Columns {
            required: req,
            names: h.names.clone(),
            width: h.names.len(),
        })
    }

    fn get<'a>(&self, fields: &[&'a str], idx: usize, what: &str) -> Result<&'a str, Rejection> {
        match fields.get(idx) {
            None => Err(reject_at(&self.names[idx], format!("missing field {what}"))),
            Some(&"") => Err(reject_at(
                &self.names[idx],
                format!("missing field {what} (empty)"),
            )),
            Some(f) => Ok(f),
        }
    }

    /// Whole-row checks, then the required fields in header order; `parse(role, text, column)`.
    fn fields<'a, 'b>(
        &self,
        fields: Fields<'b>,
        roles: &[&str],
        mut parse: impl FnMut(usize, &'b str, &str) -> Result<(), Rejection>,
    ) -> Result<&'b [&'b str], Rejection> {
        let fields = fields.ok_or_else(|| reject_at("-", "row is not valid UTF-8".into()))?;
        if fields.len() > self.width {
            return Err(reject_at(
                "-",
                format!("row has {} fields, the header {}", fields.len(), self.width),
            ));
        }
        for &(role, idx) in &self.required {
            let text = self.get(fields, idx, roles[role])?;
            parse(role, text, &self.names[idx])?;
        }
        Ok(fields)
    }
}

/// An accepted total-station row.
#[derive(Debug, Clone, PartialEq)]
pub struct TsRow {
    pub line: u64,
    pub time: Time,
    pub point: String,
    /// Index into the calibration's prisms.
    pub prism: usize,
    pub xyz: Vector3<f64>,
    pub cycle: Option<String>,
    pub station: Option<Vector3<f64>>,
}

const TS_ROLES: [&str; 5] = ["time", "point", "x", "y", "z"];

/// Reads total-station rows against a header.
#[derive(Debug, Clone)]
pub struct TsRows {
    cols: Columns,
    cycle: Option<usize>,
    station: Option<[usize; 3]>,
    decimal_comma: bool,
}

impl TsRows {
    /// `use_station`: read `station_*` columns (polar precision).
    pub fn new(file: &str, h: &Header, use_station: bool) -> Result<Self, PipelineError> {
        let station = match (
            h.find("station_x"),
            h.find("station_y"),
            h.find("station_z"),
        ) {
            (Some(a), Some(b), Some(c)) if use_station => Some([a, b, c]),
            _ => None,
        };
        Ok(TsRows {
            cols: Columns::new(file, h, &TS_ROLES)?,
            cycle: h.find("cycle"),
            station,
            decimal_comma: h.dialect.decimal_comma,
        })
    }

    /// Checks one row; `prism_index` maps a point name to its calibration prism.
    pub fn read(
        &self,
        state: &mut FileState,
        row: &RawRow,
        prism_index: &dyn Fn(&str) -> Option<usize>,
    ) -> Option<TsRow> {
        let fields: Option<Vec<&str>> = row
            .fields
            .as_ref()
            .map(|f| f.iter().map(String::as_str).collect());
        self.read_fields(state, row.line, fields.as_deref(), prism_index)
    }

    /// [`TsRows::read`] on lent fields (see [`super::ChunkedCsv::push_records`]).
    pub fn read_fields(
        &self,
        state: &mut FileState,
        line: u64,
        fields: Fields<'_>,
        prism_index: &dyn Fn(&str) -> Option<usize>,
    ) -> Option<TsRow> {
        state.read += 1;
        match self.parse(state, line, fields, prism_index) {
            Ok(r) => {
                state.accept(r.time.ns, r.time.kind);
                Some(r)
            }
            Err(e) => {
                state.reject(line, e);
                None
            }
        }
    }

    fn parse(
        &self,
        state: &FileState,
        line: u64,
        fields: Fields<'_>,
        prism_index: &dyn Fn(&str) -> Option<usize>,
    ) -> Result<TsRow, Rejection> {
        let dc = self.decimal_comma;
        let (mut time, mut point, mut xyz) = (None, "", [0.0; 3]);
        let fields = self.cols.fields(fields, &TS_ROLES, |role, text, col| {
            match role {
                0 => {
                    time = Some((
                        parse_time(text, dc)
                            .ok_or_else(|| reject_at(col, format!("unparsable time '{text}'")))?,
                        text,
                        col.to_string(),
                    ))
                }
                1 => point = text,
                k => xyz[k - 2] = parse_number(text, dc).map_err(|e| reject_at(col, e))?,
            }
            Ok(())
        })?;
        let station = match self.station {
            Some(idx)
                if idx
                    .iter()
                    .all(|&i| fields.get(i).is_some_and(|f| !f.is_empty())) =>
            {
                let mut s = [0.0; 3];
                for (k, &i) in idx.iter().enumerate() {
                    s[k] = parse_number(fields[i], dc)
                        .map_err(|e| reject_at(&self.cols.names[i], e))?;
                }
                Some(Vector3::from(s))
            }
            _ => None,
        };
        let cycle = match self.cycle {
            Some(i) => Some(self.cols.get(fields, i, "cycle")?.to_string()),
            None => None,
        };
        let (time, raw, tcol) = time.ok_or_else(|| reject_at("-", "no time".into()))?;
        let point_col = &self.cols.names[self
            .cols
            .required
            .iter()
            .find(|r| r.0 == 1)
            .map_or(0, |r| r.1)];
        let prism = prism_index(point)
            .ok_or_else(|| reject_at(point_col, format!("unknown prism '{point}'")))?;
        state.check_time(time.ns, time.kind, raw, &tcol)?;
        Ok(TsRow {
            line,
            time,
            point: point.to_string(),
            prism,
            xyz: Vector3::from(xyz),
            cycle,
            station,
        })
    }
}

/// An accepted inclinometer sample: time (ns) and `(pitch, roll)` readings in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InclRow {
    pub ns: i64,
    pub kind: TimeKind,
    pub reading: [f64; 2],
}

const INCL_ROLES: [&str; 3] = ["time", "pitch", "roll"];

/// Reads inclinometer rows against a header.
#[derive(Debug, Clone)]
pub struct InclRows {
    cols: Columns,
    decimal_comma: bool,
    /// The last ISO date and its days (see `parse_time_cached`).
    date: std::cell::Cell<Option<([u8; 10], i64)>>,
}

impl InclRows {
    pub fn new(file: &str, h: &Header) -> Result<Self, PipelineError> {
        Ok(InclRows {
            cols: Columns::new(file, h, &INCL_ROLES)?,
            decimal_comma: h.dialect.decimal_comma,
            date: Default::default(),
        })
    }

    pub fn read(&self, state: &mut FileState, row: &RawRow) -> Option<InclRow> {
        let fields: Option<Vec<&str>> = row
            .fields
            .as_ref()
            .map(|f| f.iter().map(String::as_str).collect());
        self.read_fields(state, row.line, fields.as_deref())
    }

    /// [`InclRows::read`] on lent fields: no allocation for a good row.
    pub fn read_fields(
        &self,
        state: &mut FileState,
        line: u64,
        fields: Fields<'_>,
    ) -> Option<InclRow> {
        state.read += 1;
        let dc = self.decimal_comma;
        let mut time = None;
        let mut reading = [0.0; 2];
        let r = self
            .cols
            .fields(fields, &INCL_ROLES, |role, text, col| {
                match role {
                    0 => {
                        time = Some((
                            self.parse_time(text, dc).ok_or_else(|| {
                                reject_at(col, format!("unparsable time '{text}'"))
                            })?,
                            text,
                        ))
                    }
                    k => reading[k - 1] = parse_number(text, dc).map_err(|e| reject_at(col, e))?,
                }
                Ok(())
            })
            .and_then(|_| {
                let ((ns, kind), raw) = time
                    .take()
                    .ok_or_else(|| reject_at("-", "no time".into()))?;
                state.check_time(ns, kind, raw, self.time_column())?;
                Ok((ns, kind))
            });
        match r {
            Ok((ns, kind)) => {
                state.accept(ns, kind);
                Some(InclRow { ns, kind, reading })
            }
            Err(e) => {
                state.reject(line, e);
                None
            }
        }
    }

    fn parse_time(&self, text: &str, dc: bool) -> Option<(i64, TimeKind)> {
        let mut d = self.date.get();
        let r = parse_time_cached(text, dc, &mut d);
        self.date.set(d);
        r
    }

    fn time_column(&self) -> &str {
        &self.cols.names[self
            .cols
            .required
            .iter()
            .find(|r| r.0 == 0)
            .map_or(0, |r| r.1)]
    }
}
