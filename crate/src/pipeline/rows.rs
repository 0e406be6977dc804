//! Row checks of the two logs (formats.md "Reading rules", "Total-station log", "Inclinometer
//! log", "Import mapping"): each data row becomes an accepted record or a [`Rejection`] naming
//! the offending column as the file spells it. The columns are resolved once from the header
//! through the log's [`LogMapping`] (the default column names are the default mapping).

use super::columns::{first_of, get, reject_at, Columns, RoleCols};
use super::error::PipelineError;
use super::import::{LogKind, LogMapping};
use super::incl_rows::angle;
pub use super::incl_rows::{InclRow, InclRows};
use super::reader::{Fields, Header, RawRow};
pub use super::reason::{Reason, Rejection};
use super::time::{format_ns, Time, TimeKind};
use super::timefmt::{format_iso, Parsed, TimeState};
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
    pub(super) fn check_time(&self, p: &Parsed, raw: &str, column: &str) -> Result<(), Rejection> {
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

    pub(super) fn accept(&mut self, ns: i64, kind: TimeKind) {
        self.kind = Some(kind);
        self.last_ns = Some(ns);
        self.accepted += 1;
    }

    pub(super) fn reject(&mut self, line: u64, r: Rejection) {
        self.rejections.push(Rejection { line, ..r });
    }

    /// Reads a time text with the log's rules, remembering whether any matched.
    pub(super) fn read_time(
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
    /// The optional `ring` column (`docs/steering.md` "Rings"): the ring being built; empty
    /// when the field is empty or the log has no such column.
    pub ring: Option<String>,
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
            &["cycle", "ring", "station_x", "station_y", "station_z"],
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
        // An empty or absent ring field is no ring (the ring in progress carries on).
        let ring = self
            .cols
            .optional("ring")
            .and_then(|c| fields.get(c.idx[0]))
            .filter(|f| !f.is_empty())
            .map(|f| f.to_string());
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
            ring,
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
