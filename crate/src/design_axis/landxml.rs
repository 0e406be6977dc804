//! LandXML 1.2 reader for `Alignment` (`CoordGeom` of `Line`, `Curve`, clothoid `Spiral`), its
//! `StaEquation`s and the first `Profile/ProfAlign` (`PVI`, `ParaCurve`, `CircCurve`), as
//! formats.md 1.1 "Design axis" says.
//!
//! Point text is "northing easting [elevation]", i.e. our X then Y. The file's linear unit (or
//! the project's) converts every coordinate, station, length, radius and elevation to metres.
//! Every number of the selected alignment and its profile must parse (checked first, in
//! document order, so that a bad number is reported even where it is redundant). The elements
//! are placed by their own points ([`super::landxml_geometry`]). Line numbers are counted as an
//! editor counts them ([`LineIndex`]).

use super::alignment::{Alignment, AlignmentError};
use super::landxml_geometry::read_geometry;
use super::lines::LineIndex;
use super::profile::{Profile, ProfileError, Pvi, VerticalCurve};
use super::stations::StationEquations;
use super::units::{LinearUnit, Station};
use super::DesignAxisError;
use roxmltree::{Document, Node};
use std::fmt;
use thiserror::Error;

/// Largest accepted gap between an element's points and its own shape, or between an element
/// and the one before it, metres.
pub const CONTINUITY_TOLERANCE_M: f64 = 1e-3;

/// Deepest element nesting accepted.
pub const MAX_DEPTH: usize = 256;

/// Byte offset of the first start tag nested deeper than `limit`, by a linear scan of the
/// markup (comments, CDATA, processing instructions and declarations skipped; quotes inside
/// tags respected). Exact for well-formed XML; for malformed XML the parser reports the error.
fn too_deep(text: &str, limit: usize) -> Option<usize> {
    let b = text.as_bytes();
    let find = |from: usize, pat: &[u8]| {
        b[from.min(b.len())..]
            .windows(pat.len())
            .position(|w| w == pat)
            .map(|k| from + k + pat.len())
    };
    let (mut i, mut depth) = (0usize, 0usize);
    while i < b.len() {
        if b[i] != b'<' {
            i += 1;
            continue;
        }
        let at = i;
        match b.get(i + 1) {
            Some(b'/') => {
                depth = depth.saturating_sub(1);
                i = find(i, b">")?;
            }
            Some(b'?') => i = find(i, b"?>")?,
            Some(b'!') if b[i..].starts_with(b"<!--") => i = find(i + 4, b"-->")?,
            Some(b'!') if b[i..].starts_with(b"<![CDATA[") => i = find(i, b"]]>")?,
            Some(b'!') => i = find(i, b">")?,
            _ => {
                // A start tag: to its '>' outside quotes.
                let mut q = 0u8;
                let mut j = i + 1;
                while j < b.len() {
                    match b[j] {
                        c @ (b'"' | b'\'') if q == 0 => q = c,
                        c if c == q => q = 0,
                        b'>' if q == 0 => break,
                        _ => {}
                    }
                    j += 1;
                }
                if j >= b.len() {
                    return None;
                }
                if b[j - 1] != b'/' {
                    depth += 1;
                    if depth > limit {
                        return Some(at);
                    }
                }
                i = j + 1;
            }
        }
    }
    None
}

/// What is wrong with a LandXML axis (the location is added by [`DesignAxisError`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LandXmlError {
    /// The XML is not well formed.
    #[error("invalid XML: {0}")]
    Xml(String),
    /// Elements nested deeper than [`MAX_DEPTH`] (LandXML needs about ten levels; the XML
    /// parser's recursion must stay bounded).
    #[error("elements nested deeper than {0} levels")]
    TooDeep(usize),
    /// No `Alignments/Alignment`.
    #[error("no <Alignment> in <Alignments>")]
    NoAlignment,
    /// The requested alignment name is absent.
    #[error("no alignment named '{name}' (the file has {})", quoted_list(.names))]
    AlignmentNotFound { name: String, names: Vec<String> },
    /// A `linearUnit` that formats.md does not list.
    #[error("unknown linear unit '{0}' (expected meter, millimeter, centimeter, kilometer, foot or USSurveyFoot)")]
    UnknownUnit(String),
    /// A required child element is absent.
    #[error("<{parent}> has no <{child}>")]
    MissingElement { parent: String, child: String },
    /// A required attribute is absent.
    #[error("<{element}> has no attribute '{attribute}'")]
    MissingAttribute { element: String, attribute: String },
    /// A number could not be read.
    #[error("<{element}>: bad number '{text}' for {what}")]
    BadNumber {
        element: String,
        what: String,
        text: String,
    },
    /// A value is out of its range.
    #[error("<{element}> at station {station}: {what} must be positive, found {value}")]
    NotPositive {
        element: String,
        station: Station,
        what: String,
        value: Station,
    },
    /// A radius below 1 m.
    #[error("<{element}> at station {station}: {what} {value} is below 1 m")]
    RadiusTooSmall {
        element: String,
        station: Station,
        what: String,
        value: Station,
    },
    /// An element turning by more than a full circle.
    #[error("<{element}> at station {station}: turns by {turn_deg:.1}°, more than a full circle")]
    TooMuchTurning {
        element: String,
        station: Station,
        turn_deg: f64,
    },
    /// `rot` is neither `cw` nor `ccw`.
    #[error("<{element}>: rot '{value}' is neither 'cw' nor 'ccw'")]
    BadRot { element: String, value: String },
    /// A spiral type other than clothoid.
    #[error("spiral type '{0}' is not supported (only clothoid)")]
    UnsupportedSpiral(String),
    /// An element this reader does not handle.
    #[error("<{0}> is not supported")]
    UnsupportedElement(String),
    /// An element's point disagrees with the element's own shape.
    #[error("<{element}> at station {station}: its {which} point is {gap_mm:.3} mm from where {basis} put it")]
    Shape {
        element: String,
        station: Station,
        which: &'static str,
        basis: &'static str,
        gap_mm: f64,
    },
    /// An element does not start where the one before it ends.
    #[error("<{element}> at station {station}: starts {gap_mm:.3} mm from the end of the <{previous}> before it")]
    Gap {
        element: String,
        station: Station,
        previous: String,
        gap_mm: f64,
    },
    /// The element's staStart differs from the chained stations.
    #[error("<{element}>: staStart {given} differs from {computed} (the alignment's staStart plus the lengths before it)")]
    StationMismatch {
        element: String,
        given: Station,
        computed: Station,
    },
    /// Station equations out of order.
    #[error("<StaEquation>: staInternal {0} is not after the previous equation's")]
    StaEquationOrder(Station),
    /// A CircCurve length that is neither its arc length nor its tangent-point distance.
    #[error("<CircCurve> at station {station}: length {given} is neither its arc length {arc} nor the station difference of its tangent points {tangent} (within 10 mm)")]
    CircLength {
        station: Station,
        given: Station,
        arc: Station,
        tangent: Station,
    },
    /// Invalid profile.
    #[error("<{element}> at station {station}: {reason}")]
    Profile {
        element: String,
        station: Station,
        reason: ProfileError,
    },
    /// Invalid profile as a whole.
    #[error("<ProfAlign>: {0}")]
    ProfileWhole(ProfileError),
    /// Invalid alignment.
    #[error("{0}")]
    Alignment(AlignmentError),
}

fn quoted_list(names: &[String]) -> String {
    if names.is_empty() {
        return "no named alignment".into();
    }
    names
        .iter()
        .map(|n| format!("'{n}'"))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A warning about an axis file that is nevertheless used (formats.md "What the CLI prints on
/// stderr"): `PATH:LINE: warning: REASON`.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisWarning {
    pub path: String,
    pub line: usize,
    pub reason: String,
}

impl fmt::Display for AxisWarning {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}: warning: {}", self.path, self.line, self.reason)
    }
}

/// How to read an axis file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct AxisOptions {
    /// The LandXML alignment to use (default: the first).
    pub alignment: Option<String>,
    /// The project's `design_axis.linear_unit`: overrides the file's unit.
    pub linear_unit: Option<LinearUnit>,
}

/// An axis read from LandXML.
#[derive(Debug, Clone, PartialEq)]
pub struct LandXmlAxis {
    /// The file's path as given to the reader (for messages).
    pub path: String,
    /// The alignment's `name` attribute (empty if none).
    pub name: String,
    /// The unit the file was read in.
    pub unit: LinearUnit,
    /// Horizontal alignment (internal stations).
    pub alignment: Alignment,
    /// Vertical profile (first `ProfAlign`, design stations); `None`: a plan-only axis.
    pub profile: Option<Profile>,
    /// Station equations (internal → design station).
    pub stations: StationEquations,
    /// Kinks and other things worth saying.
    pub warnings: Vec<AxisWarning>,
}

impl LandXmlAxis {
    /// An axis without station equations or warnings.
    pub fn new(name: &str, alignment: Alignment, profile: Option<Profile>) -> LandXmlAxis {
        LandXmlAxis {
            path: String::new(),
            name: name.to_string(),
            unit: LinearUnit::Meter,
            alignment,
            profile,
            stations: StationEquations::default(),
            warnings: Vec::new(),
        }
    }
}

pub(super) struct Ctx<'a> {
    pub path: &'a str,
    pub lines: LineIndex,
    /// Metres per file unit.
    pub f: f64,
    pub unit: LinearUnit,
}

impl Ctx<'_> {
    pub fn line(&self, node: Node) -> usize {
        self.lines.line(node.range().start)
    }

    pub fn err(&self, node: Node, reason: LandXmlError) -> DesignAxisError {
        DesignAxisError::LandXml {
            path: self.path.to_string(),
            line: self.line(node),
            reason,
        }
    }

    pub fn station(&self, m: f64) -> Station {
        Station { m, unit: self.unit }
    }

    /// A number as written (no unit conversion).
    pub fn number(&self, node: Node, what: &str, text: &str) -> Result<f64, DesignAxisError> {
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.err(
                node,
                LandXmlError::BadNumber {
                    element: name(node).to_string(),
                    what: what.to_string(),
                    text: cut(text.trim()),
                },
            )),
        }
    }

    /// A length attribute, converted to metres.
    pub fn attr(&self, node: Node, a: &str) -> Result<f64, DesignAxisError> {
        let text = node
            .attribute(a)
            .ok_or_else(|| self.missing_attr(node, a))?;
        Ok(self.number(node, a, text)? * self.f)
    }

    pub fn missing_attr(&self, node: Node, a: &str) -> DesignAxisError {
        self.err(
            node,
            LandXmlError::MissingAttribute {
                element: name(node).into(),
                attribute: a.into(),
            },
        )
    }

    /// An optional length attribute, in metres.
    pub fn opt_attr(&self, node: Node, a: &str) -> Result<Option<f64>, DesignAxisError> {
        node.attribute(a)
            .map(|t| Ok(self.number(node, a, t)? * self.f))
            .transpose()
    }

    /// Radius attribute: a number (metres) or `INF`; `None` when absent.
    pub fn radius(&self, node: Node, a: &str) -> Result<Option<f64>, DesignAxisError> {
        match node.attribute(a) {
            Some(t) if is_inf(t) => Ok(Some(f64::INFINITY)),
            Some(_) => self.opt_attr(node, a),
            None => Ok(None),
        }
    }

    pub fn rot_right(&self, node: Node) -> Result<bool, DesignAxisError> {
        match node.attribute("rot").map(str::trim) {
            Some("cw") => Ok(true),
            Some("ccw") => Ok(false),
            Some(v) => Err(self.err(
                node,
                LandXmlError::BadRot {
                    element: name(node).into(),
                    value: cut(v),
                },
            )),
            None => Err(self.missing_attr(node, "rot")),
        }
    }

    pub fn missing(&self, node: Node, child: &str) -> DesignAxisError {
        self.err(
            node,
            LandXmlError::MissingElement {
                parent: name(node).into(),
                child: child.into(),
            },
        )
    }

    /// "northing easting [elevation]" of child `tag`, as (X, Y) in metres.
    pub fn point(&self, node: Node, tag: &str) -> Result<Option<[f64; 2]>, DesignAxisError> {
        let Some(c) = child(node, tag) else {
            return Ok(None);
        };
        let text = c.text().unwrap_or("");
        let mut it = text.split_whitespace();
        let mut get = |what: &str| match it.next() {
            Some(t) => Ok(self.number(c, what, t)? * self.f),
            None => Err(self.err(
                c,
                LandXmlError::BadNumber {
                    element: tag.into(),
                    what: what.into(),
                    text: cut(text.trim()),
                },
            )),
        };
        let x = get("northing")?;
        let y = get("easting")?;
        Ok(Some([x, y]))
    }

    /// "station elevation" text of a profile node, metres.
    fn sta_elev(&self, node: Node) -> Result<(f64, f64), DesignAxisError> {
        let text = node.text().unwrap_or("");
        let v: Vec<&str> = text.split_whitespace().collect();
        if v.len() != 2 {
            return Err(self.err(
                node,
                LandXmlError::BadNumber {
                    element: name(node).into(),
                    what: "\"station elevation\"".into(),
                    text: cut(text.trim()),
                },
            ));
        }
        Ok((
            self.number(node, "station", v[0])? * self.f,
            self.number(node, "elevation", v[1])? * self.f,
        ))
    }
}

/// At most 60 characters of a quoted value, then `…` (formats.md "Reading rules").
fn cut(s: &str) -> String {
    match s.char_indices().nth(60) {
        Some((k, _)) => format!("{}…", &s[..k]),
        None => s.to_string(),
    }
}

fn is_inf(t: &str) -> bool {
    matches!(
        t.trim().to_ascii_lowercase().as_str(),
        "inf" | "+inf" | "infinity" | "+infinity"
    )
}

pub(super) fn name<'a>(n: Node<'a, '_>) -> &'a str {
    n.tag_name().name()
}

pub(super) fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.is_element() && name(*c) == tag)
}

/// Attributes that hold numbers (lengths, stations, radii, angles) wherever they appear.
const NUMERIC_ATTRS: [&str; 23] = [
    "length",
    "dir",
    "staEnd",
    "staStart",
    "radius",
    "radiusStart",
    "radiusEnd",
    "staAhead",
    "staBack",
    "staInternal",
    "chord",
    "delta",
    "tangent",
    "midOrd",
    "external",
    "constant",
    "dirStart",
    "dirEnd",
    "theta",
    "totalX",
    "totalY",
    "tanLong",
    "tanShort",
];

/// Elements whose text is a list of numbers.
const NUMERIC_TEXT: [&str; 7] = [
    "Start",
    "End",
    "Center",
    "PI",
    "PVI",
    "ParaCurve",
    "CircCurve",
];

/// Every number of the alignment `al` and its profile `pa` must parse: the first bad one (in
/// document order) is an error at its line. `Feature` blocks and the other children of
/// `Profile` (ground surfaces, other profiles) are not ours to check. Iterative (an explicit
/// stack): any nesting depth costs no call stack.
fn check_numbers(cx: &Ctx, al: Node, pa: Option<Node>) -> Result<(), DesignAxisError> {
    let mut stack = vec![al];
    while let Some(n) = stack.pop() {
        for a in n.attributes() {
            let an = a.name();
            let inf_ok = an.starts_with("radius") || an == "constant";
            if NUMERIC_ATTRS.contains(&an) && !(inf_ok && is_inf(a.value())) {
                cx.number(n, an, a.value())?;
            }
        }
        if NUMERIC_TEXT.contains(&name(n)) {
            let text = n.text().unwrap_or("");
            let names: &[&str] = if matches!(name(n), "PVI" | "ParaCurve" | "CircCurve") {
                &["station", "elevation"]
            } else {
                &["northing", "easting", "elevation"]
            };
            for (k, t) in text.split_whitespace().enumerate() {
                cx.number(n, names.get(k).copied().unwrap_or("coordinate"), t)?;
            }
        }
        let in_profile = name(n) == "Profile" && n.parent() == Some(al);
        // Children pushed in reverse: popped in document order.
        let kids: Vec<Node> = n
            .children()
            .filter(|c| c.is_element() && name(*c) != "Feature")
            .filter(|c| !in_profile || Some(*c) == pa)
            .collect();
        stack.extend(kids.into_iter().rev());
    }
    Ok(())
}

/// The file's linear unit (`Units/Metric` or `Units/Imperial` `linearUnit`), metres by default.
fn file_unit(cx: &Ctx, root: Node) -> Result<LinearUnit, DesignAxisError> {
    let Some(units) = child(root, "Units") else {
        return Ok(LinearUnit::Meter);
    };
    for sys in units.children().filter(|c| c.is_element()) {
        if matches!(name(sys), "Metric" | "Imperial") {
            return match sys.attribute("linearUnit") {
                None => Ok(if name(sys) == "Metric" {
                    LinearUnit::Meter
                } else {
                    LinearUnit::Foot
                }),
                Some(u) => LinearUnit::from_landxml(u)
                    .ok_or_else(|| cx.err(sys, LandXmlError::UnknownUnit(cut(u)))),
            };
        }
    }
    Ok(LinearUnit::Meter)
}

/// The `name`s of the document's alignments, in file order (empty when the XML is unreadable:
/// reading the axis then reports why).
pub fn alignment_names(text: &str) -> Vec<String> {
    if too_deep(text, MAX_DEPTH).is_some() {
        return Vec::new();
    }
    let Ok(doc) = Document::parse(text) else {
        return Vec::new();
    };
    let root = doc.root_element();
    root.children()
        .filter(|n| n.is_element() && name(*n) == "Alignments")
        .flat_map(|n| {
            n.children()
                .filter(|c| c.is_element() && name(*c) == "Alignment")
        })
        .filter_map(|n| n.attribute("name"))
        .map(str::to_string)
        .collect()
}

/// Reads the alignment `alignment` (or the first one) of a LandXML 1.2 document in the file's
/// unit. `path` is only used in messages (`PATH:LINE: REASON`).
pub fn parse_landxml(
    text: &str,
    path: &str,
    alignment: Option<&str>,
) -> Result<LandXmlAxis, DesignAxisError> {
    let opts = AxisOptions {
        alignment: alignment.map(str::to_string),
        linear_unit: None,
    };
    parse_landxml_with(text, path, &opts)
}

/// [`parse_landxml`] with the project's options (unit override).
pub fn parse_landxml_with(
    text: &str,
    path: &str,
    opts: &AxisOptions,
) -> Result<LandXmlAxis, DesignAxisError> {
    let lines = LineIndex::new(text.as_bytes());
    if let Some(at) = too_deep(text, MAX_DEPTH) {
        return Err(DesignAxisError::LandXml {
            path: path.to_string(),
            line: lines.line(at),
            reason: LandXmlError::TooDeep(MAX_DEPTH),
        });
    }
    let doc = Document::parse(text).map_err(|e| DesignAxisError::LandXml {
        path: path.to_string(),
        line: lines.line_of_text_pos(text, e.pos().row, e.pos().col),
        reason: LandXmlError::Xml(e.to_string()),
    })?;
    let mut cx = Ctx {
        path,
        lines,
        f: 1.0,
        unit: LinearUnit::Meter,
    };
    let root = doc.root_element();
    let unit = match opts.linear_unit {
        Some(u) => u,
        None => file_unit(&cx, root)?,
    };
    cx.unit = unit;
    cx.f = unit.metres();
    let all: Vec<Node> = root
        .children()
        .filter(|n| n.is_element() && name(*n) == "Alignments")
        .flat_map(|n| {
            n.children()
                .filter(|c| c.is_element() && name(*c) == "Alignment")
        })
        .collect();
    let al = match opts.alignment.as_deref() {
        None => *all
            .first()
            .ok_or_else(|| cx.err(root, LandXmlError::NoAlignment))?,
        Some(want) => *all
            .iter()
            .find(|n| n.attribute("name") == Some(want))
            .ok_or_else(|| {
                cx.err(
                    root,
                    LandXmlError::AlignmentNotFound {
                        name: cut(want),
                        names: all
                            .iter()
                            .filter_map(|n| n.attribute("name"))
                            .map(cut)
                            .collect(),
                    },
                )
            })?,
    };
    let prof = child(al, "Profile");
    let pa = prof.and_then(|p| child(p, "ProfAlign"));
    check_numbers(&cx, al, pa)?;
    let sta_start = cx.attr(al, "staStart")?;
    let stations = read_equations(&cx, al)?;
    let geom = child(al, "CoordGeom").ok_or_else(|| cx.missing(al, "CoordGeom"))?;
    let (alignment, mut warnings) = read_geometry(&cx, geom, sta_start, &stations)?;
    let profile = match (prof, pa) {
        (_, Some(pa)) => Some(read_profile(&cx, pa)?),
        (Some(p), None) => {
            warnings.push(AxisWarning {
                path: path.to_string(),
                line: cx.line(p),
                reason: "<Profile> has no <ProfAlign>: a plan-only axis (no vertical deviations)"
                    .into(),
            });
            None
        }
        (None, None) => None,
    };
    Ok(LandXmlAxis {
        path: path.to_string(),
        name: al.attribute("name").unwrap_or("").to_string(),
        unit,
        alignment,
        profile,
        stations,
        warnings,
    })
}

/// `StaEquation`s: (staInternal, staAhead) in metres. Without `staInternal`, the equation sits
/// where the design stations before it reach `staBack`.
fn read_equations(cx: &Ctx, al: Node) -> Result<StationEquations, DesignAxisError> {
    let mut eqs: Vec<(f64, f64)> = Vec::new();
    let mut nodes = Vec::new();
    for n in al
        .children()
        .filter(|n| n.is_element() && name(*n) == "StaEquation")
    {
        let ahead = cx.attr(n, "staAhead")?;
        let internal = match cx.opt_attr(n, "staInternal")? {
            Some(s) => s,
            // staBack is a design station of the stretch before this equation.
            None => {
                let back = cx.attr(n, "staBack")?;
                eqs.last().map_or(back, |&(i, a)| i + (back - a))
            }
        };
        eqs.push((internal, ahead));
        nodes.push(n);
    }
    StationEquations::new(eqs.clone()).map_err(|i| {
        cx.err(
            nodes[i],
            LandXmlError::StaEquationOrder(cx.station(eqs[i].0)),
        )
    })
}

fn read_profile(cx: &Ctx, pa: Node) -> Result<Profile, DesignAxisError> {
    let mut pvis = Vec::new();
    let mut nodes = Vec::new();
    for n in pa.children().filter(|n| n.is_element()) {
        let (station, elevation) = match name(n) {
            "PVI" | "ParaCurve" | "CircCurve" => cx.sta_elev(n)?,
            "Feature" => continue,
            other => return Err(cx.err(n, LandXmlError::UnsupportedElement(other.to_string()))),
        };
        let curve = match name(n) {
            "ParaCurve" => VerticalCurve::Parabola {
                length: cx.attr(n, "length")?,
            },
            "CircCurve" => VerticalCurve::Circle {
                radius: cx.opt_attr(n, "radius")?,
                length: cx.opt_attr(n, "length")?,
            },
            _ => VerticalCurve::None,
        };
        pvis.push(Pvi {
            station,
            elevation,
            curve,
        });
        nodes.push(n);
    }
    Profile::new(pvis.clone()).map_err(|r| {
        let index = match &r {
            ProfileError::TooFewPvis(_) => return cx.err(pa, LandXmlError::ProfileWhole(r)),
            ProfileError::NonFinite { index }
            | ProfileError::NotIncreasing { index, .. }
            | ProfileError::CurveAtEnd { index }
            | ProfileError::BadCurve { index, .. }
            | ProfileError::Overlap { index }
            | ProfileError::LengthMismatch { index, .. } => *index,
        };
        let node = nodes.get(index).copied().unwrap_or(pa);
        let station = cx.station(pvis.get(index).map_or(0.0, |p| p.station));
        let reason = match r {
            ProfileError::LengthMismatch {
                given,
                arc,
                tangent,
                ..
            } => LandXmlError::CircLength {
                station,
                given: cx.station(given),
                arc: cx.station(arc),
                tangent: cx.station(tangent),
            },
            r => LandXmlError::Profile {
                element: name(node).to_string(),
                station,
                reason: r,
            },
        };
        cx.err(node, reason)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn nesting_depth_scan() {
        let ok = "<?xml version=\"1.0\"?><!-- <a><a> --><a x=\"&gt;/\" y='<'><b/><![CDATA[<c><c>]]><c></c></a>";
        assert_eq!(too_deep(ok, 2), None);
        assert_eq!(too_deep(ok, 1), Some(ok.rfind("<c>").unwrap()));
        let deep = format!("<r>\n{}{}</r>", "<a>".repeat(300), "</a>".repeat(300));
        assert_eq!(too_deep(&deep, MAX_DEPTH), Some(4 + 3 * 255));
        let e = parse_landxml(&deep, "d.xml", None).unwrap_err();
        assert_eq!(
            e.to_string(),
            "d.xml:2: elements nested deeper than 256 levels"
        );
    }
}
