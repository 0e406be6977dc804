//! Inclinometer rows (formats.md "Inclinometer log", "Import mapping"): pitch and roll, or
//! accelerations, in the mapping's angle unit; the `nivel` format; the axis swap and signs; the
//! `inclinometer.range_deg` check.

use super::columns::{first_of, reject_at, Columns};
use super::error::PipelineError;
use super::import::{LogKind, LogMapping};
use super::nivel;
use super::reader::{Fields, Header, RawRow};
use super::reason::{Reason, Rejection};
use super::rows::FileState;
use super::time::TimeKind;
use super::timefmt::Parsed;
use super::units::{parse_number, AngleUnit};

pub(super) fn angle(unit: AngleUnit, text: &str, dc: bool, col: &str) -> Result<f64, Rejection> {
    unit.read(text, dc).map_err(|e| reject_at(col, e))
}

/// An accepted inclinometer sample: time (ns) and `(pitch, roll)` readings in degrees.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct InclRow {
    pub ns: i64,
    pub kind: TimeKind,
    pub reading: [f64; 2],
}

/// What a required column of an inclinometer row holds (its role, resolved once).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Slot {
    Time,
    /// `pitch`, `roll`, or `ax`, `ay`, `az`: the index into the row's values.
    Angle(usize),
    Acceleration(usize),
}

/// Reads inclinometer rows against a header.
#[derive(Debug, Clone)]
pub struct InclRows {
    cols: Option<Columns>,
    /// The slot of each of `cols.required`.
    slots: Vec<Slot>,
    /// The column names of the two readings' roles (`pitch`, `roll` or `ax`, `ay`) and of
    /// the time.
    names: [String; 2],
    time_name: String,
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
        let slots = cols.as_ref().map_or(Vec::new(), |c| {
            c.required
                .iter()
                .map(|r| match r.role {
                    "time" => Slot::Time,
                    "pitch" => Slot::Angle(0),
                    "roll" => Slot::Angle(1),
                    "ax" => Slot::Acceleration(0),
                    "ay" => Slot::Acceleration(1),
                    _ => Slot::Acceleration(2),
                })
                .collect()
        });
        let roles = if map.accelerations() {
            ["ax", "ay"]
        } else {
            ["pitch", "roll"]
        };
        let name = |role| cols.as_ref().map_or("-", |c| c.role_name(role)).to_string();
        Ok(InclRows {
            names: roles.map(name),
            time_name: name("time"),
            slots,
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
        let fields = cols.fields_at(fields, &mut joined, |k, text, col| {
            match self.slots[k] {
                Slot::Time => time = Some(state.read_time(&self.map, text, dc, col)?),
                Slot::Angle(i) => v[i] = angle(self.map.angle, text, dc, col)?,
                Slot::Acceleration(i) => {
                    v[i] = parse_number(text, dc).map_err(|e| reject_at(col, e))?
                }
            }
            Ok(())
        })?;
        let p = time.ok_or_else(|| reject_at("-", Reason::time("")))?;
        let mut names = [self.names[0].as_str(), self.names[1].as_str()];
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
        let order = state.check_time(&p, raw, &self.time_name);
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
        // The usual row: both within (a NaN is not beyond it either, below).
        if r[0].abs() <= self.range_deg && r[1].abs() <= self.range_deg {
            return Ok(());
        }
        let mut bad: Vec<(usize, &str)> = (0..2)
            .filter(|&k| r[k].abs() > self.range_deg)
            .map(|k| (k, names[k]))
            .collect();
        // In header order: at most two readings, so a swap (a stable sort here would be the
        // only instance of the standard library's stable sort in the app's wasm, about 5 KB gzip).
        if let (Some(cols), [a, b]) = (&self.cols, bad.as_mut_slice()) {
            if cols.index_of_name(b.1) < cols.index_of_name(a.1) {
                std::mem::swap(a, b);
            }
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
