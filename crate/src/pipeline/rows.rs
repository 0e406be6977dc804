//! Row checks of the two logs (formats.md "Reading rules", "Total-station log", "Inclinometer
//! log", "Import mapping"): each data row becomes an accepted record or a [`Rejection`] naming
//! the offending column as the file spells it. The columns are resolved once from the header
//! through the log's [`LogMapping`] (the default column names are the default mapping).

use super::error::PipelineError;
use super::import::{ColumnSel, LogKind, LogMapping};
use super::nivel;
use super::reader::{Fields, Header, RawRow};
pub use super::reason::{Reason, Rejection};
use super::time::{format_ns, Time, TimeKind};
use super::timefmt::{format_iso, Parsed, TimeState};
use super::units::{parse_number, AngleUnit};
use crate::polar::{PolarObservation, PolarSetup};
use nalgebra::Vector3;

/// The per-file order check and accounting.
#[derive(Debug, Clone, Default)]
pub struct FileState {
    pub kind: Option<TimeKind>,
    pub last_ns: Option<i64>,
    pub read: usize,
    pub accepted: usize,
    pub rejections: Vec<Rejection>,
    pub time: TimeState,
    /// Whether any row's time could be read, and the first texts that could not.
    pub time_read: bool,
    pub time_failures: Vec<String>,
}

impl FileState {
    /// Time kind and order: equal times are fine, earlier than the last accepted row is not.
    fn check_time(&self, p: &Parsed, raw: &str, column: &str) -> Result<(), Rejection> {
        if let Some(k) = self.kind {
            if k != p.kind {
                return Err(reject_at(
                    column,
                    Reason::TimeKind {
                        kind: p.kind.as_str(),
                        log: k.as_str(),
                        raw: super::reader::quote_field(raw),
                    },
                ));
            }
        }
        match self.last_ns {
            Some(last) if p.ns < last => Err(reject_at(
                column,
                Reason::Earlier(super::reader::quote_field(raw)),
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

    /// Reads a time text with the log's rules, remembering whether any matched.
    fn read_time(
        &mut self,
        m: &LogMapping,
        text: &str,
        dc: bool,
        col: &str,
    ) -> Result<Parsed, Rejection> {
        match m.time.read(text, dc, &mut self.time) {
            Some(p) => {
                self.time_read = true;
                Ok(p)
            }
            None => {
                if self.time_failures.len() < 3 {
                    self.time_failures.push(super::reader::quote_field(text));
                }
                Err(reject_at(col, Reason::time(text)))
            }
        }
    }
}

fn reject_at(column: &str, reason: Reason) -> Rejection {
    Rejection {
        line: 0,
        column: column.to_string(),
        reason,
    }
}

/// One role's column(s): indices and names as the file spells them.
#[derive(Debug, Clone)]
struct RoleCols {
    role: &'static str,
    idx: Vec<usize>,
    name: String,
}

/// Column positions of a log, resolved from its header and mapping.
#[derive(Debug, Clone)]
struct Columns {
    /// The required roles, sorted by column: checked in header order so that the first bad
    /// field is named.
    required: Vec<RoleCols>,
    optional: Vec<RoleCols>,
    /// The header's width (`None` without a header).
    width: Option<usize>,
}

impl Columns {
    fn new(
        file: &str,
        h: &Header,
        m: &LogMapping,
        kind: LogKind,
        optional: &[&'static str],
    ) -> Result<Self, PipelineError> {
        let mut required = Vec::new();
        for &role in m.required(kind) {
            match resolve(file, h, m, role)? {
                Some(c) => required.push(c),
                None => {
                    return Err(PipelineError::MissingColumn {
                        file: file.to_string(),
                        line: h.line,
                        column: role.to_string(),
                        role: None,
                        header: h.names.clone(),
                    })
                }
            }
        }
        required.sort_by_key(|c| c.idx[0]);
        let mut opt = Vec::new();
        for &role in optional {
            if let Some(c) = resolve(file, h, m, role)? {
                opt.push(c);
            }
        }
        Ok(Columns {
            required,
            optional: opt,
            width: h.present.then_some(h.names.len()),
        })
    }

    /// The time field's text of a row whose fields were read (the joined text when joined).
    fn time_text<'a>(&self, fields: &'a [&'a str], joined: &'a str) -> &'a str {
        match self.required.iter().find(|c| c.role == "time") {
            Some(c) if c.idx.len() > 1 => joined,
            Some(c) => fields.get(c.idx[0]).copied().unwrap_or(""),
            None => "",
        }
    }

    /// The column index of a required role (`usize::MAX` when it has none).
    fn index_of(&self, role: &str) -> usize {
        self.required
            .iter()
            .find(|c| c.role == role)
            .map_or(usize::MAX, |c| c.idx[0])
    }

    fn index_of_name(&self, name: &str) -> usize {
        self.required
            .iter()
            .find(|c| c.name == name)
            .map_or(usize::MAX, |c| c.idx[0])
    }

    fn role_of_name(&self, name: &str) -> &'static str {
        self.required
            .iter()
            .find(|c| c.name == name)
            .map_or("-", |c| c.role)
    }

    fn optional(&self, role: &str) -> Option<&RoleCols> {
        self.optional.iter().find(|c| c.role == role)
    }

    fn role_name(&self, role: &str) -> &str {
        self.required
            .iter()
            .find(|c| c.role == role)
            .map_or("-", |c| c.name.as_str())
    }

    /// Whole-row checks, then the required fields in column order; `parse(role, text, column)`.
    fn fields<'b>(
        &self,
        fields: Fields<'b>,
        joined: &mut String,
        mut parse: impl FnMut(&'static str, &str, &str) -> Result<(), Rejection>,
    ) -> Result<&'b [&'b str], Rejection> {
        let fields = fields.map_err(|e| reject_at("-", e.into()))?;
        if let Some(w) = self.width {
            if fields.len() > w {
                return Err(reject_at(
                    "-",
                    Reason::TooManyFields {
                        got: fields.len(),
                        header: w,
                    },
                ));
            }
        }
        for c in &self.required {
            let text = get(fields, c)?;
            if c.idx.len() > 1 {
                joined.clear();
                joined.push_str(text);
                for &i in &c.idx[1..] {
                    let more = field(fields, i, c.role, &c.name)
                        .map_err(|r| reject_at(&c.name, r.reason))?;
                    joined.push(' ');
                    joined.push_str(more);
                }
                parse(c.role, joined, &c.name)?;
            } else {
                parse(c.role, text, &c.name)?;
            }
        }
        Ok(fields)
    }
}

/// Of two rejections of one row, the one whose column comes first in the header.
fn first_of(cols: &Columns, a: (&str, Rejection), b: (&str, Rejection)) -> Rejection {
    if cols.index_of(a.0) <= cols.index_of(b.0) {
        a.1
    } else {
        b.1
    }
}

fn get<'a>(fields: &[&'a str], c: &RoleCols) -> Result<&'a str, Rejection> {
    field(fields, c.idx[0], c.role, &c.name)
}

fn field<'a>(
    fields: &[&'a str],
    idx: usize,
    role: &'static str,
    name: &str,
) -> Result<&'a str, Rejection> {
    match fields.get(idx) {
        None => Err(reject_at(name, Reason::Missing(role))),
        Some(&"") => Err(reject_at(name, Reason::Empty(role))),
        Some(f) => Ok(f),
    }
}

/// A role's columns in this header: mapped, or by its default name (`None`: absent).
fn resolve(
    file: &str,
    h: &Header,
    m: &LogMapping,
    role: &'static str,
) -> Result<Option<RoleCols>, PipelineError> {
    let missing = |column: String| PipelineError::MissingColumn {
        file: file.to_string(),
        line: h.line,
        column,
        role: Some(role),
        header: h.names.clone(),
    };
    let Some(sels) = m.columns.get(role) else {
        if !h.present {
            return Ok(None);
        }
        return Ok(h.find(role).map(|i| RoleCols {
            role,
            idx: vec![i],
            name: h.column_name(i),
        }));
    };
    let mut idx = Vec::new();
    for s in sels {
        let i = match s {
            ColumnSel::Name(n) => h.find(n).ok_or_else(|| missing(n.clone()))?,
            ColumnSel::Number(n) => {
                let i = (*n as usize).saturating_sub(1);
                if h.present && i >= h.names.len() {
                    return Err(missing(n.to_string()));
                }
                i
            }
        };
        idx.push(i);
    }
    Ok(Some(RoleCols {
        role,
        name: h.column_name(idx[0]),
        idx,
    }))
}

/// A polar total-station log's reduction: the setup, and the project's station.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PolarReading {
    pub setup: PolarSetup,
    pub station: Option<Vector3<f64>>,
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
    /// The polar observation the point was reduced from (polar logs).
    pub polar: Option<PolarObservation>,
}

/// Reads total-station rows against a header.
#[derive(Debug, Clone)]
pub struct TsRows {
    cols: Columns,
    map: LogMapping,
    decimal_comma: bool,
    use_station: bool,
    polar: Option<PolarReading>,
    joined: std::cell::RefCell<String>,
}

impl TsRows {
    /// `use_station`: read `station_*` columns (polar precision); `polar`: the mapping reads
    /// polar observations.
    pub fn new(
        file: &str,
        h: &Header,
        map: &LogMapping,
        use_station: bool,
        polar: Option<PolarReading>,
    ) -> Result<Self, PipelineError> {
        let cols = Columns::new(
            file,
            h,
            map,
            LogKind::TotalStation,
            &["cycle", "station_x", "station_y", "station_z"],
        )?;
        let stations = ["station_x", "station_y", "station_z"]
            .iter()
            .all(|r| cols.optional(r).is_some());
        if let Some(p) = &polar {
            if p.station.is_none() && !stations {
                return Err(PipelineError::NoStation {
                    file: file.to_string(),
                    line: h.line,
                    header: h.names.clone(),
                });
            }
        }
        Ok(TsRows {
            cols,
            map: map.clone(),
            decimal_comma: h.dialect.decimal_comma,
            use_station: (use_station || polar.is_some()) && stations,
            polar,
            joined: Default::default(),
        })
    }

    /// Checks one row; `prism_index` maps a point name to its calibration prism.
    pub fn read(
        &self,
        state: &mut FileState,
        row: &RawRow,
        prism_index: &dyn Fn(&str) -> Option<usize>,
    ) -> Option<TsRow> {
        let fields: Result<Vec<&str>, _> = row
            .fields
            .as_ref()
            .map(|f| f.iter().map(String::as_str).collect())
            .map_err(|e| *e);
        let fields = match &fields {
            Ok(v) => Ok(v.as_slice()),
            Err(e) => Err(*e),
        };
        self.read_fields(state, row.line, fields, prism_index)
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

    fn length(&self, text: &str, col: &str) -> Result<f64, Rejection> {
        self.map
            .length
            .read(text, self.decimal_comma)
            .map_err(|e| reject_at(col, e))
    }

    fn parse(
        &self,
        state: &mut FileState,
        line: u64,
        fields: Fields<'_>,
        prism_index: &dyn Fn(&str) -> Option<usize>,
    ) -> Result<TsRow, Rejection> {
        let dc = self.decimal_comma;
        let mut time = None;
        let mut point = String::new();
        let (mut xyz, mut obs) = ([0.0; 3], [0.0; 3]);
        let mut joined = self.joined.borrow_mut();
        let fields = self.cols.fields(fields, &mut joined, |role, text, col| {
            match role {
                "time" => {
                    let p = state.read_time(&self.map, text, dc, col)?;
                    time = Some((p, self.time_text(&p, text), text.to_string()));
                }
                "point" => point = text.to_string(),
                "x" => xyz[0] = self.length(text, col)?,
                "y" => xyz[1] = self.length(text, col)?,
                "z" => xyz[2] = self.length(text, col)?,
                "hz" => obs[0] = angle(self.map.angle, text, dc, col)?,
                "v" => obs[1] = angle(self.map.angle, text, dc, col)?,
                _ => obs[2] = self.length(text, col)?,
            }
            Ok(())
        })?;
        let station = if self.use_station {
            let cols: Vec<&RoleCols> = ["station_x", "station_y", "station_z"]
                .iter()
                .filter_map(|r| self.cols.optional(r))
                .collect();
            if cols
                .iter()
                .all(|c| fields.get(c.idx[0]).is_some_and(|f| !f.is_empty()))
            {
                let mut s = [0.0; 3];
                for (k, c) in cols.iter().enumerate() {
                    s[k] = self.length(fields[c.idx[0]], &c.name)?;
                }
                Some(Vector3::from(s))
            } else {
                None
            }
        } else {
            None
        };
        let cycle = match self.cols.optional("cycle") {
            Some(c) => Some(get(fields, c)?.to_string()),
            None => None,
        };
        let (p, text, raw) = time.ok_or_else(|| reject_at("-", Reason::time("")))?;
        let prism = prism_index(&point).ok_or_else(|| {
            reject_at(
                self.cols.role_name("point"),
                Reason::UnknownPrism(super::reader::quote_field(&point)),
            )
        });
        let order = state.check_time(&p, &raw, self.cols.role_name("time"));
        // Both bad: the first in header order is named.
        let prism = match (prism, order) {
            (Err(a), Err(b)) => {
                return Err(first_of(&self.cols, ("point", a), ("time", b)));
            }
            (Err(a), _) | (_, Err(a)) => return Err(a),
            (Ok(k), Ok(())) => k,
        };
        let (xyz, polar) = match &self.polar {
            None => (Vector3::from(xyz), None),
            Some(pr) => {
                let s = station
                    .or(pr.station)
                    .ok_or_else(|| reject_at("-", Reason::NoStation))?;
                let o = pr.setup.observation(obs[0], obs[1], obs[2]);
                (pr.setup.coordinates(&s, &o), Some(o))
            }
        };
        Ok(TsRow {
            line,
            time: Time {
                ns: p.ns,
                kind: p.kind,
                text,
            },
            point,
            prism,
            xyz,
            cycle,
            station,
            polar,
        })
    }

    /// The time as written: as read for an `auto` ISO time, else ISO in `time.zone` (mapped
    /// times) or a decimal number (numeric times).
    fn time_text(&self, p: &Parsed, raw: &str) -> String {
        match p.kind {
            TimeKind::Numeric => format_ns(p.ns),
            TimeKind::Iso if self.map.time.rewrites() => {
                format_iso(p.ns, self.map.time.zone_s, p.frac_digits)
            }
            TimeKind::Iso => raw.to_string(),
        }
    }
}

fn angle(unit: AngleUnit, text: &str, dc: bool, col: &str) -> Result<f64, Rejection> {
    unit.read(text, dc).map_err(|e| reject_at(col, e))
}

/// An accepted inclinometer sample: time (ns) and `(pitch, roll)` readings in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InclRow {
    pub ns: i64,
    pub kind: TimeKind,
    pub reading: [f64; 2],
}

/// Reads inclinometer rows against a header.
#[derive(Debug, Clone)]
pub struct InclRows {
    cols: Option<Columns>,
    map: LogMapping,
    decimal_comma: bool,
    range_deg: f64,
    /// `ax`, `ay`, `az` mapped instead of `pitch`, `roll`.
    accelerations: bool,
    /// The Nivel node read (the first one seen when the mapping names none).
    node: std::cell::RefCell<Option<String>>,
    joined: std::cell::RefCell<String>,
}

impl InclRows {
    pub fn new(
        file: &str,
        h: &Header,
        map: &LogMapping,
        range_deg: f64,
    ) -> Result<Self, PipelineError> {
        let cols = if map.nivel {
            None
        } else {
            Some(Columns::new(file, h, map, LogKind::Inclinometer, &[])?)
        };
        Ok(InclRows {
            cols,
            map: map.clone(),
            decimal_comma: h.dialect.decimal_comma,
            range_deg,
            accelerations: map.accelerations(),
            node: std::cell::RefCell::new(map.node.clone()),
            joined: Default::default(),
        })
    }

    pub fn read(&self, state: &mut FileState, row: &RawRow) -> Option<InclRow> {
        let fields: Result<Vec<&str>, _> = row
            .fields
            .as_ref()
            .map(|f| f.iter().map(String::as_str).collect())
            .map_err(|e| *e);
        let fields = match &fields {
            Ok(v) => Ok(v.as_slice()),
            Err(e) => Err(*e),
        };
        self.read_fields(state, row.line, fields)
    }

    /// [`InclRows::read`] on lent fields: no allocation for a good row. A Nivel line of
    /// another node, or without a response, is skipped like a comment line (`None`, not read).
    pub fn read_fields(
        &self,
        state: &mut FileState,
        line: u64,
        fields: Fields<'_>,
    ) -> Option<InclRow> {
        let r = match &self.cols {
            Some(cols) => {
                state.read += 1;
                self.parse_csv(cols, state, fields)
            }
            None => {
                let text = match fields {
                    Ok(f) => f.first().copied().unwrap_or(""),
                    Err(e) => {
                        state.read += 1;
                        state.reject(line, reject_at("-", e.into()));
                        return None;
                    }
                };
                let (time, resp) = nivel::split(text)?;
                {
                    let mut node = self.node.borrow_mut();
                    match node.as_deref() {
                        Some(n) if n != resp.node => return None,
                        Some(_) => {}
                        None => *node = Some(resp.node.to_string()),
                    }
                }
                state.read += 1;
                self.parse_nivel(state, time, &resp)
            }
        };
        match r {
            Ok((p, reading)) => {
                state.accept(p.ns, p.kind);
                Some(InclRow {
                    ns: p.ns,
                    kind: p.kind,
                    reading,
                })
            }
            Err(e) => {
                state.reject(line, e);
                None
            }
        }
    }

    fn parse_csv(
        &self,
        cols: &Columns,
        state: &mut FileState,
        fields: Fields<'_>,
    ) -> Result<(Parsed, [f64; 2]), Rejection> {
        let dc = self.decimal_comma;
        let mut time = None;
        let mut v = [0.0; 3];
        let mut joined = self.joined.borrow_mut();
        let fields = cols.fields(fields, &mut joined, |role, text, col| {
            match role {
                "time" => time = Some(state.read_time(&self.map, text, dc, col)?),
                "pitch" => v[0] = angle(self.map.angle, text, dc, col)?,
                "roll" => v[1] = angle(self.map.angle, text, dc, col)?,
                "ax" => v[0] = parse_number(text, dc).map_err(|e| reject_at(col, e))?,
                "ay" => v[1] = parse_number(text, dc).map_err(|e| reject_at(col, e))?,
                _ => v[2] = parse_number(text, dc).map_err(|e| reject_at(col, e))?,
            }
            Ok(())
        })?;
        let p = time.ok_or_else(|| reject_at("-", Reason::time("")))?;
        let (first, second) = if self.accelerations {
            ("ax", "ay")
        } else {
            ("pitch", "roll")
        };
        let mut names = [cols.role_name(first), cols.role_name(second)];
        let reading = if self.accelerations {
            let n = (v[0] * v[0] + v[1] * v[1] + v[2] * v[2]).sqrt();
            if !(n > 0.0 && n.is_finite()) {
                return Err(reject_at(names[0], Reason::ZeroAcceleration));
            }
            [
                (v[0] / n).clamp(-1.0, 1.0).asin().to_degrees(),
                (v[1] / n).clamp(-1.0, 1.0).asin().to_degrees(),
            ]
        } else {
            [v[0], v[1]]
        };
        let reading = self.adapt(reading, &mut names);
        let range = self.check_range(reading, names);
        let raw = cols.time_text(fields, &joined);
        let order = state.check_time(&p, raw, cols.role_name("time"));
        match (range, order) {
            (Err((role, a)), Err(b)) => return Err(first_of(cols, (role, a), ("time", b))),
            (Err((_, a)), _) | (_, Err(a)) => return Err(a),
            _ => {}
        }
        Ok((p, reading))
    }

    fn parse_nivel(
        &self,
        state: &mut FileState,
        time: &str,
        resp: &nivel::Response<'_>,
    ) -> Result<(Parsed, [f64; 2]), Rejection> {
        let dc = self.decimal_comma;
        let p = state.read_time(&self.map, time, dc, "1")?;
        let mut names = ["X", "Y"];
        let (x, y) = resp.readings().map_err(|e| reject_at("-", e))?;
        let x = angle(self.map.angle, x, false, "X")?;
        let y = angle(self.map.angle, y, false, "Y")?;
        let reading = self.adapt([x, y], &mut names);
        self.check_range(reading, names).map_err(|e| e.1)?;
        state.check_time(&p, time, "1")?;
        Ok((p, reading))
    }

    /// The sensor's axes to the shield's: first the swap, then the signs.
    fn adapt(&self, r: [f64; 2], names: &mut [&str; 2]) -> [f64; 2] {
        let r = if self.map.swap_axes {
            names.swap(0, 1);
            [r[1], r[0]]
        } else {
            r
        };
        [r[0] * self.map.pitch_sign, r[1] * self.map.roll_sign]
    }

    /// The first reading beyond the range (with the role of its column).
    fn check_range(&self, r: [f64; 2], names: [&str; 2]) -> Result<(), (&'static str, Rejection)> {
        let mut bad: Vec<(usize, &str)> = (0..2)
            .filter(|&k| r[k].abs() > self.range_deg)
            .map(|k| (k, names[k]))
            .collect();
        if let Some(cols) = &self.cols {
            bad.sort_by_key(|(_, n)| cols.index_of_name(n));
        }
        match bad.first() {
            Some(&(_, name)) => Err((
                self.cols.as_ref().map_or("-", |c| c.role_of_name(name)),
                reject_at(name, Reason::OutsideRange(self.range_deg)),
            )),
            None => Ok(()),
        }
    }
}
