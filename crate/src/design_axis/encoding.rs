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
use crate::le_bytes::{ByteError, ByteReader, ByteWriter};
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

impl From<ByteError> for GeometryError {
    fn from(e: ByteError) -> Self {
        match e {
            ByteError::Truncated { at } => GeometryError::Truncated(at),
            ByteError::Tag { what, tag, at } => GeometryError::Tag { what, tag, at },
            ByteError::Utf8 { at } => GeometryError::Utf8(at),
        }
    }
}

/// The axis as bytes (see the module doc).
pub fn encode(axis: &DesignAxis) -> Vec<u8> {
    let mut w = Writer(ByteWriter::with_capacity(256));
    w.buf.extend_from_slice(MAGIC);
    w.u8(VERSION);
    match axis {
        DesignAxis::Elements(a) => {
            w.u8(1);
            w.str(&a.path);
            w.str(&a.name);
            w.u8(unit_tag(a.unit));
            w.f64(a.alignment.start_station());
            w.u32(a.alignment.elements().len());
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
                    w.u32(p.pvis().len());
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
            w.u32(a.stations.equations().len());
            for &(si, sa) in a.stations.equations() {
                w.f64(si);
                w.f64(sa);
            }
            w.u32(a.warnings.len());
            for x in &a.warnings {
                w.str(&x.path);
                w.u64(x.line as u64);
                w.str(&x.reason);
                w.message(&x.message);
            }
        }
        DesignAxis::Table(t) => {
            w.u8(2);
            w.u32(t.rows().len());
            for r in t.rows() {
                for v in r {
                    w.f64(*v);
                }
            }
        }
    }
    w.0.buf
}

/// The axis back from [`encode`]'s bytes.
pub fn decode(bytes: &[u8]) -> Result<DesignAxis, GeometryError> {
    let mut r = Reader(ByteReader::new(bytes));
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
            let n = r.count(49)?;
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
            let profile = match r.flag("option")? {
                false => None,
                true => {
                    let n = r.count(17)?;
                    let mut pvis = Vec::with_capacity(n);
                    for _ in 0..n {
                        let (station, elevation) = (r.f64()?, r.f64()?);
                        let at = r.at;
                        let curve = match r.u8()? {
                            0 => VerticalCurve::None,
                            1 => VerticalCurve::Parabola { length: r.f64()? },
                            2 => VerticalCurve::Circle {
                                radius: r.opt_f64("option")?,
                                length: r.opt_f64("option")?,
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
            let n = r.count(16)?;
            let mut eqs = Vec::with_capacity(n);
            for _ in 0..n {
                eqs.push((r.f64()?, r.f64()?));
            }
            let stations = StationEquations::new(eqs).map_err(|i| {
                GeometryError::Invalid(format!("station equation {i} not increasing"))
            })?;
            let n = r.count(17)?;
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
            let n = r.count(32)?;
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
    match r.left() {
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

/// [`ByteWriter`] with this format's messages.
struct Writer(ByteWriter);

impl std::ops::Deref for Writer {
    type Target = ByteWriter;
    fn deref(&self) -> &ByteWriter {
        &self.0
    }
}
impl std::ops::DerefMut for Writer {
    fn deref_mut(&mut self) -> &mut ByteWriter {
        &mut self.0
    }
}

impl Writer {
    fn message(&mut self, m: &Message) {
        self.str(&m.code);
        self.u32(m.params.len());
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
                    self.u32(ms.len());
                    for m in ms {
                        self.message(m);
                    }
                }
            }
        }
    }
}

/// [`ByteReader`] with this format's messages.
struct Reader<'a>(ByteReader<'a>);

impl<'a> std::ops::Deref for Reader<'a> {
    type Target = ByteReader<'a>;
    fn deref(&self) -> &ByteReader<'a> {
        &self.0
    }
}
impl std::ops::DerefMut for Reader<'_> {
    fn deref_mut(&mut self) -> &mut Self::Target {
        &mut self.0
    }
}

/// Deepest nesting of messages in a warning's parameters.
const MAX_DEPTH: usize = 16;

impl Reader<'_> {
    fn message(&mut self, depth: usize) -> Result<Message, GeometryError> {
        if depth > MAX_DEPTH {
            return Err(GeometryError::Invalid("messages nested too deep".into()));
        }
        let mut m = Message::new(&self.str()?);
        let n = self.count(6)?;
        for _ in 0..n {
            let k = self.str()?;
            let at = self.at;
            let v = match self.u8()? {
                0 => Param::Num(self.f64()?),
                1 => Param::Text(self.str()?),
                2 => Param::Msg(Box::new(self.message(depth + 1)?)),
                3 => {
                    let n = self.count(8)?;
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
        let mut w = Writer(ByteWriter::default());
        w.message(&m);
        let mut r = Reader(ByteReader::new(&w.buf));
        assert_eq!(r.message(0), Ok(m));
        assert_eq!(r.at, w.buf.len());
        bad[5] = 9;
        assert!(matches!(
            decode(&bad),
            Err(GeometryError::Tag { tag: 9, .. })
        ));
    }
}
