//! A parsed design axis as compact bytes: what the app's cold wasm module (which reads LandXML
//! and point tables, formats.md 1.1 "Design axis") hands to the hot module that solves the run
//! and projects each cycle on the axis (docs/performance.md "the lazy module").
//!
//! The bytes hold the axis's defining data, not its file text: for LandXML the alignment's
//! start station and placed elements, the station equations, the profile's PVIs with their
//! curves, the unit, names and warnings; for a point table its rows. Decoding rebuilds the
//! derived parts (element offsets, bounding tree, profile grades and curves) with the same
//! constructors the readers use, so the decoded axis equals the parsed one (`PartialEq`, every
//! float bit for bit: `f64::to_le_bytes`).
//!
//! Layout (little endian): `b"SPAX"`, version `u8` (1), kind `u8` (1 LandXML, 2 point table),
//! then the fields in the order of [`encode`]. A string is `u32` length + UTF-8; a list is `u32`
//! count + items; an option is `u8` 0/1 + value.

use super::alignment::{Alignment, Element, ElementKind};
use super::landxml::{AxisWarning, LandXmlAxis};
use super::point_table::PointTable;
use super::profile::{Profile, Pvi, VerticalCurve};
use super::stations::StationEquations;
use super::units::LinearUnit;
use super::DesignAxis;
use crate::messages::{Message, Param};
use thiserror::Error;

const MAGIC: &[u8; 4] = b"SPAX";
const VERSION: u8 = 1;

/// Bytes that are not an encoded axis (a programming error between the two modules, or bytes
/// from another version of the app).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum GeometryError {
    #[error("encoded design axis: not an axis (no SPAX header)")]
    Magic,
    #[error("encoded design axis: version {0}, expected {VERSION}")]
    Version(u8),
    #[error("encoded design axis: cut off at byte {0}")]
    Truncated(usize),
    #[error("encoded design axis: bad {what} tag {tag} at byte {at}")]
    Tag {
        what: &'static str,
        tag: u8,
        at: usize,
    },
    #[error("encoded design axis: a text is not UTF-8 at byte {0}")]
    Utf8(usize),
    #[error("encoded design axis: {0} bytes after the end")]
    Trailing(usize),
    #[error("encoded design axis: {0}")]
    Invalid(String),
}

/// The axis as bytes (see the module doc).
pub fn encode(axis: &DesignAxis) -> Vec<u8> {
    let mut w = Writer(Vec::with_capacity(256));
    w.0.extend_from_slice(MAGIC);
    w.u8(VERSION);
    match axis {
        DesignAxis::Elements(a) => {
            w.u8(1);
            w.str(&a.path);
            w.str(&a.name);
            w.u8(unit_tag(a.unit));
            w.f64(a.alignment.start_station());
            w.len(a.alignment.elements().len());
            for e in a.alignment.elements() {
                w.u8(match e.kind {
                    ElementKind::Line => 0,
                    ElementKind::Arc => 1,
                    ElementKind::Spiral => 2,
                });
                for v in [
                    e.start[0], e.start[1], e.azimuth, e.length, e.k_start, e.k_end,
                ] {
                    w.f64(v);
                }
            }
            match &a.profile {
                None => w.u8(0),
                Some(p) => {
                    w.u8(1);
                    w.len(p.pvis().len());
                    for v in p.pvis() {
                        w.f64(v.station);
                        w.f64(v.elevation);
                        match v.curve {
                            VerticalCurve::None => w.u8(0),
                            VerticalCurve::Parabola { length } => {
                                w.u8(1);
                                w.f64(length);
                            }
                            VerticalCurve::Circle { radius, length } => {
                                w.u8(2);
                                w.opt_f64(radius);
                                w.opt_f64(length);
                            }
                        }
                    }
                }
            }
            w.len(a.stations.equations().len());
            for &(si, sa) in a.stations.equations() {
                w.f64(si);
                w.f64(sa);
            }
            w.len(a.warnings.len());
            for x in &a.warnings {
                w.str(&x.path);
                w.u64(x.line as u64);
                w.str(&x.reason);
                w.message(&x.message);
            }
        }
        DesignAxis::Table(t) => {
            w.u8(2);
            w.len(t.rows().len());
            for r in t.rows() {
                for v in r {
                    w.f64(*v);
                }
            }
        }
    }
    w.0
}

/// The axis back from [`encode`]'s bytes.
pub fn decode(bytes: &[u8]) -> Result<DesignAxis, GeometryError> {
    let mut r = Reader { b: bytes, at: 0 };
    if r.take(4).ok() != Some(MAGIC.as_slice()) {
        return Err(GeometryError::Magic);
    }
    let v = r.u8()?;
    if v != VERSION {
        return Err(GeometryError::Version(v));
    }
    let at = r.at;
    let axis = match r.u8()? {
        1 => {
            let path = r.str()?;
            let name = r.str()?;
            let unit = unit_of(&mut r)?;
            let sta_start = r.f64()?;
            let n = r.len(49)?;
            let mut elements = Vec::with_capacity(n);
            for _ in 0..n {
                let at = r.at;
                let kind = match r.u8()? {
                    0 => ElementKind::Line,
                    1 => ElementKind::Arc,
                    2 => ElementKind::Spiral,
                    tag => {
                        return Err(GeometryError::Tag {
                            what: "element",
                            tag,
                            at,
                        })
                    }
                };
                let (start, azimuth) = ([r.f64()?, r.f64()?], r.f64()?);
                let (length, k_start, k_end) = (r.f64()?, r.f64()?, r.f64()?);
                elements.push(Element {
                    kind,
                    start,
                    azimuth,
                    length,
                    k_start,
                    k_end,
                });
            }
            let alignment = Alignment::new(sta_start, elements)
                .map_err(|e| GeometryError::Invalid(e.to_string()))?;
            let profile = match r.flag()? {
                false => None,
                true => {
                    let n = r.len(17)?;
                    let mut pvis = Vec::with_capacity(n);
                    for _ in 0..n {
                        let (station, elevation) = (r.f64()?, r.f64()?);
                        let at = r.at;
                        let curve = match r.u8()? {
                            0 => VerticalCurve::None,
                            1 => VerticalCurve::Parabola { length: r.f64()? },
                            2 => VerticalCurve::Circle {
                                radius: r.opt_f64()?,
                                length: r.opt_f64()?,
                            },
                            tag => {
                                return Err(GeometryError::Tag {
                                    what: "curve",
                                    tag,
                                    at,
                                })
                            }
                        };
                        pvis.push(Pvi {
                            station,
                            elevation,
                            curve,
                        });
                    }
                    Some(Profile::new(pvis).map_err(|e| GeometryError::Invalid(e.to_string()))?)
                }
            };
            let n = r.len(16)?;
            let mut eqs = Vec::with_capacity(n);
            for _ in 0..n {
                eqs.push((r.f64()?, r.f64()?));
            }
            let stations = StationEquations::new(eqs).map_err(|i| {
                GeometryError::Invalid(format!("station equation {i} not increasing"))
            })?;
            let n = r.len(17)?;
            let mut warnings = Vec::with_capacity(n);
            for _ in 0..n {
                let path = r.str()?;
                let line = r.u64()? as usize;
                let reason = r.str()?;
                let message = r.message(0)?;
                warnings.push(AxisWarning {
                    path,
                    line,
                    reason,
                    message,
                });
            }
            DesignAxis::Elements(LandXmlAxis {
                path,
                name,
                unit,
                alignment,
                profile,
                stations,
                warnings,
            })
        }
        2 => {
            let n = r.len(32)?;
            let mut rows = Vec::with_capacity(n);
            for _ in 0..n {
                rows.push([r.f64()?, r.f64()?, r.f64()?, r.f64()?]);
            }
            let t = PointTable::from_rows(rows)
                .map_err(|(i, e)| GeometryError::Invalid(format!("point-table row {i}: {e}")))?;
            DesignAxis::Table(t)
        }
        tag => {
            return Err(GeometryError::Tag {
                what: "axis kind",
                tag,
                at,
            })
        }
    };
    match r.b.len() - r.at {
        0 => Ok(axis),
        n => Err(GeometryError::Trailing(n)),
    }
}

const UNITS: [LinearUnit; 6] = [
    LinearUnit::Meter,
    LinearUnit::Millimeter,
    LinearUnit::Centimeter,
    LinearUnit::Kilometer,
    LinearUnit::Foot,
    LinearUnit::UsSurveyFoot,
];

fn unit_tag(u: LinearUnit) -> u8 {
    UNITS.iter().position(|&x| x == u).unwrap_or(0) as u8
}

fn unit_of(r: &mut Reader) -> Result<LinearUnit, GeometryError> {
    let at = r.at;
    let tag = r.u8()?;
    UNITS.get(tag as usize).copied().ok_or(GeometryError::Tag {
        what: "unit",
        tag,
        at,
    })
}

struct Writer(Vec<u8>);

impl Writer {
    fn u8(&mut self, v: u8) {
        self.0.push(v);
    }
    fn u64(&mut self, v: u64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn len(&mut self, n: usize) {
        self.0.extend_from_slice(&(n as u32).to_le_bytes());
    }
    fn f64(&mut self, v: f64) {
        self.0.extend_from_slice(&v.to_le_bytes());
    }
    fn opt_f64(&mut self, v: Option<f64>) {
        match v {
            None => self.u8(0),
            Some(v) => {
                self.u8(1);
                self.f64(v);
            }
        }
    }
    fn str(&mut self, s: &str) {
        self.len(s.len());
        self.0.extend_from_slice(s.as_bytes());
    }
    fn message(&mut self, m: &Message) {
        self.str(&m.code);
        self.len(m.params.len());
        for (k, v) in &m.params {
            self.str(k);
            match v {
                Param::Num(x) => {
                    self.u8(0);
                    self.f64(*x);
                }
                Param::Text(t) => {
                    self.u8(1);
                    self.str(t);
                }
                Param::Msg(m) => {
                    self.u8(2);
                    self.message(m);
                }
                Param::List(ms) => {
                    self.u8(3);
                    self.len(ms.len());
                    for m in ms {
                        self.message(m);
                    }
                }
            }
        }
    }
}

struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

/// Deepest nesting of messages in a warning's parameters.
const MAX_DEPTH: usize = 16;

impl<'a> Reader<'a> {
    fn take(&mut self, n: usize) -> Result<&'a [u8], GeometryError> {
        let end = self.at.checked_add(n).filter(|&e| e <= self.b.len());
        let end = end.ok_or(GeometryError::Truncated(self.b.len()))?;
        let s = &self.b[self.at..end];
        self.at = end;
        Ok(s)
    }
    fn arr<const N: usize>(&mut self) -> Result<[u8; N], GeometryError> {
        let mut a = [0; N];
        a.copy_from_slice(self.take(N)?);
        Ok(a)
    }
    fn u8(&mut self) -> Result<u8, GeometryError> {
        Ok(self.take(1)?[0])
    }
    fn flag(&mut self) -> Result<bool, GeometryError> {
        let at = self.at;
        match self.u8()? {
            0 => Ok(false),
            1 => Ok(true),
            tag => Err(GeometryError::Tag {
                what: "option",
                tag,
                at,
            }),
        }
    }
    fn u64(&mut self) -> Result<u64, GeometryError> {
        Ok(u64::from_le_bytes(self.arr()?))
    }
    /// A count of items of at least `min_bytes` each (bounded by what is left, so that a bad
    /// count cannot ask for a huge allocation).
    fn len(&mut self, min_bytes: usize) -> Result<usize, GeometryError> {
        let n = u32::from_le_bytes(self.arr()?) as usize;
        if n.saturating_mul(min_bytes) > self.b.len() - self.at {
            return Err(GeometryError::Truncated(self.b.len()));
        }
        Ok(n)
    }
    fn f64(&mut self) -> Result<f64, GeometryError> {
        Ok(f64::from_le_bytes(self.arr()?))
    }
    fn opt_f64(&mut self) -> Result<Option<f64>, GeometryError> {
        Ok(if self.flag()? {
            Some(self.f64()?)
        } else {
            None
        })
    }
    fn str(&mut self) -> Result<String, GeometryError> {
        let n = self.len(1)?;
        let at = self.at;
        let s = self.take(n)?;
        String::from_utf8(s.to_vec()).map_err(|_| GeometryError::Utf8(at))
    }
    fn message(&mut self, depth: usize) -> Result<Message, GeometryError> {
        if depth > MAX_DEPTH {
            return Err(GeometryError::Invalid("messages nested too deep".into()));
        }
        let mut m = Message::new(&self.str()?);
        let n = self.len(6)?;
        for _ in 0..n {
            let k = self.str()?;
            let at = self.at;
            let v = match self.u8()? {
                0 => Param::Num(self.f64()?),
                1 => Param::Text(self.str()?),
                2 => Param::Msg(Box::new(self.message(depth + 1)?)),
                3 => {
                    let n = self.len(8)?;
                    let mut ms = Vec::with_capacity(n);
                    for _ in 0..n {
                        ms.push(self.message(depth + 1)?);
                    }
                    Param::List(ms)
                }
                tag => {
                    return Err(GeometryError::Tag {
                        what: "parameter",
                        tag,
                        at,
                    })
                }
            };
            m.params.insert(k, v);
        }
        Ok(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_bad_header_and_cut_bytes_are_errors() {
        assert_eq!(decode(b"NOPE\x01\x02"), Err(GeometryError::Magic));
        assert_eq!(decode(b"SPAX\x07"), Err(GeometryError::Version(7)));
        let t = PointTable::from_rows(vec![[0.0, 0.0, 0.0, 0.0], [10.0, 10.0, 0.0, 1.0]]).unwrap();
        let b = encode(&DesignAxis::Table(t.clone()));
        // 4 magic + version + kind + count + 2 rows of 4 f64
        assert_eq!(b.len(), 4 + 1 + 1 + 4 + 2 * 32);
        assert_eq!(decode(&b), Ok(DesignAxis::Table(t)));
        for cut in 0..b.len() {
            assert!(decode(&b[..cut]).is_err(), "cut at {cut}");
        }
        let mut extra = b.clone();
        extra.push(0);
        assert_eq!(decode(&extra), Err(GeometryError::Trailing(1)));
        let mut bad = b;
        bad[5] = 9;
        assert!(matches!(
            decode(&bad),
            Err(GeometryError::Tag { tag: 9, .. })
        ));
        // a warning's message with every kind of parameter survives the trip
        let m = Message::new("axis.kink")
            .with("deg", 12.5)
            .with("file", "a.xml")
            .with("why", Message::new("x").with("n", 1.0))
            .with(
                "list",
                Param::List(vec![Message::new("a"), Message::new("b").with("t", "u")]),
            );
        let mut w = Writer(Vec::new());
        w.message(&m);
        let mut r = Reader { b: &w.0, at: 0 };
        assert_eq!(r.message(0), Ok(m));
        assert_eq!(r.at, w.0.len());
        bad[5] = 9;
        assert!(matches!(
            decode(&bad),
            Err(GeometryError::Tag { tag: 9, .. })
        ));
    }
}
