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

use super::alignment::Alignment;
use super::landxml_checks::{check_numbers, too_deep, MAX_DEPTH};
pub use super::landxml_error::{AxisWarning, LandXmlError};
use super::landxml_geometry::read_geometry;
use super::lines::LineIndex;
use super::profile::{Profile, ProfileError, Pvi, VerticalCurve};
use super::stations::StationEquations;
use super::units::{LinearUnit, Station};
use super::DesignAxisError;
use roxmltree::{Document, Node};

/// Largest accepted gap between an element's points and its own shape, or between an element
/// and the one before it, metres.
pub const CONTINUITY_TOLERANCE_M: f64 = 1e-3;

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

pub(super) fn is_inf(t: &str) -> bool {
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
        reason: LandXmlError::Xml(super::xml_error::XmlError::new(&e, text, &lines)),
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
            warnings.push(AxisWarning::new(
                path,
                cx.line(p),
                crate::messages::Message::new("axis.plan-only"),
            ));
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
