//! LandXML 1.2 reader for `Alignment` (`CoordGeom` of `Line`, `Curve`, clothoid `Spiral`) and
//! its first `Profile/ProfAlign` (`PVI`, `ParaCurve`, `CircCurve`).
//!
//! Point text is "northing easting [elevation]", i.e. our X then Y. The geometry is built from
//! element lengths and radii, chained from the first element's `Start`; the `Start`/`End`
//! points written in the file are checked against it (a gap over 1 mm is an error).

use super::alignment::{
    curvature, normalize_azimuth, Alignment, AlignmentBuilder, AlignmentError, Element, ElementKind,
};
use super::profile::{Profile, ProfileError, Pvi, VerticalCurve};
use super::DesignAxisError;
#[allow(unused_imports)]
use crate::fm::Libm;
use roxmltree::{Document, Node};
use thiserror::Error;

/// Largest accepted gap between the computed geometry and the points of the file, metres.
pub const CONTINUITY_TOLERANCE_M: f64 = 1e-3;

/// What is wrong with a LandXML axis (the location is added by [`DesignAxisError`]).
#[derive(Debug, Clone, PartialEq, Error)]
pub enum LandXmlError {
    /// The XML is not well formed.
    #[error("invalid XML: {0}")]
    Xml(String),
    /// No `Alignments/Alignment`.
    #[error("no <Alignment> in <Alignments>")]
    NoAlignment,
    /// The requested alignment name is absent.
    #[error("no alignment named '{0}'")]
    AlignmentNotFound(String),
    /// `StaEquation` elements are present.
    #[error("station equations are not supported")]
    StationEquation,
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
    #[error("<{element}>: {what} must be positive, found {value}")]
    NotPositive {
        element: String,
        what: String,
        value: f64,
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
    /// The file's point differs from the geometry built from lengths and radii.
    #[error("<{element}> at station {station:.4}: {which} point is {gap_mm:.3} mm from the geometry built from the elements before it")]
    Gap {
        element: String,
        station: f64,
        which: &'static str,
        gap_mm: f64,
    },
    /// The element's staStart differs from the chained stations.
    #[error(
        "<{element}>: staStart {given} differs from {computed:.4} (sum of the lengths before it)"
    )]
    StationMismatch {
        element: String,
        given: f64,
        computed: f64,
    },
    /// The profile does not cover the alignment.
    #[error("the profile covers stations {p0}-{p1} but the alignment runs {a0:.4}-{a1:.4}")]
    ProfileRange { p0: f64, p1: f64, a0: f64, a1: f64 },
    /// Invalid profile.
    #[error("{0}")]
    Profile(ProfileError),
    /// Invalid alignment.
    #[error("{0}")]
    Alignment(AlignmentError),
}

/// An axis read from LandXML.
#[derive(Debug, Clone, PartialEq)]
pub struct LandXmlAxis {
    /// The alignment's `name` attribute (empty if none).
    pub name: String,
    /// Horizontal alignment.
    pub alignment: Alignment,
    /// Vertical profile (first `ProfAlign`).
    pub profile: Profile,
}

struct Ctx<'a> {
    doc: &'a Document<'a>,
    path: &'a str,
}

impl Ctx<'_> {
    fn line(&self, node: Node) -> usize {
        self.doc.text_pos_at(node.range().start).row as usize
    }

    fn err(&self, node: Node, reason: LandXmlError) -> DesignAxisError {
        DesignAxisError::LandXml {
            path: self.path.to_string(),
            line: self.line(node),
            reason,
        }
    }

    fn number(&self, node: Node, what: &str, text: &str) -> Result<f64, DesignAxisError> {
        match text.trim().parse::<f64>() {
            Ok(v) if v.is_finite() => Ok(v),
            _ => Err(self.err(
                node,
                LandXmlError::BadNumber {
                    element: name(node).to_string(),
                    what: what.to_string(),
                    text: text.trim().to_string(),
                },
            )),
        }
    }

    fn attr(&self, node: Node, a: &str) -> Result<f64, DesignAxisError> {
        let text = node.attribute(a).ok_or_else(|| {
            self.err(
                node,
                LandXmlError::MissingAttribute {
                    element: name(node).into(),
                    attribute: a.into(),
                },
            )
        })?;
        self.number(node, a, text)
    }

    fn opt_attr(&self, node: Node, a: &str) -> Result<Option<f64>, DesignAxisError> {
        node.attribute(a)
            .map(|t| self.number(node, a, t))
            .transpose()
    }

    fn positive(&self, node: Node, what: &str, v: f64) -> Result<f64, DesignAxisError> {
        if v > 0.0 {
            Ok(v)
        } else {
            Err(self.err(
                node,
                LandXmlError::NotPositive {
                    element: name(node).into(),
                    what: what.into(),
                    value: v,
                },
            ))
        }
    }

    /// Radius attribute: a positive number or `INF`.
    fn radius(&self, node: Node, a: &str) -> Result<f64, DesignAxisError> {
        match node.attribute(a) {
            Some(t) if t.trim().eq_ignore_ascii_case("inf") => Ok(f64::INFINITY),
            _ => {
                let r = self.attr(node, a)?;
                self.positive(node, a, r)
            }
        }
    }

    fn rot_right(&self, node: Node) -> Result<bool, DesignAxisError> {
        match node.attribute("rot").map(str::trim) {
            Some("cw") => Ok(true),
            Some("ccw") => Ok(false),
            Some(v) => Err(self.err(
                node,
                LandXmlError::BadRot {
                    element: name(node).into(),
                    value: v.into(),
                },
            )),
            None => Err(self.err(
                node,
                LandXmlError::MissingAttribute {
                    element: name(node).into(),
                    attribute: "rot".into(),
                },
            )),
        }
    }

    fn missing(&self, node: Node, child: &str) -> DesignAxisError {
        self.err(
            node,
            LandXmlError::MissingElement {
                parent: name(node).into(),
                child: child.into(),
            },
        )
    }

    /// "northing easting [elevation]" of child `tag`, as (X, Y).
    fn point(&self, node: Node, tag: &str) -> Result<Option<[f64; 2]>, DesignAxisError> {
        let Some(c) = child(node, tag) else {
            return Ok(None);
        };
        let text = c.text().unwrap_or("");
        let mut it = text.split_whitespace();
        let mut get = |what: &str| match it.next() {
            Some(t) => self.number(c, what, t),
            None => Err(self.err(
                c,
                LandXmlError::BadNumber {
                    element: tag.into(),
                    what: what.into(),
                    text: text.trim().into(),
                },
            )),
        };
        let x = get("northing")?;
        let y = get("easting")?;
        Ok(Some([x, y]))
    }

    /// "station elevation" text of a profile node.
    fn sta_elev(&self, node: Node) -> Result<(f64, f64), DesignAxisError> {
        let text = node.text().unwrap_or("");
        let v: Vec<&str> = text.split_whitespace().collect();
        if v.len() != 2 {
            return Err(self.err(
                node,
                LandXmlError::BadNumber {
                    element: name(node).into(),
                    what: "\"station elevation\"".into(),
                    text: text.trim().into(),
                },
            ));
        }
        Ok((
            self.number(node, "station", v[0])?,
            self.number(node, "elevation", v[1])?,
        ))
    }
}

fn name<'a>(n: Node<'a, '_>) -> &'a str {
    n.tag_name().name()
}

fn child<'a, 'i>(n: Node<'a, 'i>, tag: &str) -> Option<Node<'a, 'i>> {
    n.children().find(|c| c.is_element() && name(*c) == tag)
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).l_hypot(a[1] - b[1])
}

/// Reads the alignment `alignment` (or the first one) of a LandXML 1.2 document. `path` is only
/// used in error messages (`PATH:LINE: REASON`).
pub fn parse_landxml(
    text: &str,
    path: &str,
    alignment: Option<&str>,
) -> Result<LandXmlAxis, DesignAxisError> {
    let doc = Document::parse(text).map_err(|e| DesignAxisError::LandXml {
        path: path.to_string(),
        line: e.pos().row as usize,
        reason: LandXmlError::Xml(e.to_string()),
    })?;
    let cx = Ctx { doc: &doc, path };
    let root = doc.root_element();
    let mut all = root
        .descendants()
        .filter(|n| n.is_element() && name(*n) == "Alignments")
        .flat_map(|n| {
            n.children()
                .filter(|c| c.is_element() && name(*c) == "Alignment")
        });
    let al = match alignment {
        None => all
            .next()
            .ok_or_else(|| cx.err(root, LandXmlError::NoAlignment))?,
        Some(want) => all
            .find(|n| n.attribute("name") == Some(want))
            .ok_or_else(|| cx.err(root, LandXmlError::AlignmentNotFound(want.to_string())))?,
    };
    if let Some(eq) = al
        .descendants()
        .find(|n| n.is_element() && name(*n) == "StaEquation")
    {
        return Err(cx.err(eq, LandXmlError::StationEquation));
    }
    let sta_start = cx.attr(al, "staStart")?;
    let geom = child(al, "CoordGeom").ok_or_else(|| cx.missing(al, "CoordGeom"))?;
    let alignment = read_geometry(&cx, geom, sta_start)?;
    let prof = child(al, "Profile").ok_or_else(|| cx.missing(al, "Profile"))?;
    let pa = child(prof, "ProfAlign").ok_or_else(|| cx.missing(prof, "ProfAlign"))?;
    let profile = read_profile(&cx, pa)?;
    let tol = CONTINUITY_TOLERANCE_M;
    if profile.start_station() > alignment.start_station() + tol
        || profile.end_station() < alignment.end_station() - tol
    {
        return Err(cx.err(
            pa,
            LandXmlError::ProfileRange {
                p0: profile.start_station(),
                p1: profile.end_station(),
                a0: alignment.start_station(),
                a1: alignment.end_station(),
            },
        ));
    }
    Ok(LandXmlAxis {
        name: al.attribute("name").unwrap_or("").to_string(),
        alignment,
        profile,
    })
}

fn read_geometry(cx: &Ctx, geom: Node, sta_start: f64) -> Result<Alignment, DesignAxisError> {
    let mut builder: Option<AlignmentBuilder> = None;
    let mut station = sta_start;
    for e in geom
        .children()
        .filter(|n| n.is_element() && name(*n) != "Feature")
    {
        let tag = name(e);
        let start = cx.point(e, "Start")?;
        let end = cx.point(e, "End")?;
        let (kind, length, k0, k1) = match tag {
            "Line" => {
                let length = match cx.opt_attr(e, "length")? {
                    Some(l) => l,
                    None => match (start, end) {
                        (Some(a), Some(b)) => dist(a, b),
                        _ => {
                            return Err(cx.err(
                                e,
                                LandXmlError::MissingAttribute {
                                    element: tag.into(),
                                    attribute: "length".into(),
                                },
                            ))
                        }
                    },
                };
                (ElementKind::Line, length, 0.0, 0.0)
            }
            "Curve" => {
                let right = cx.rot_right(e)?;
                let length = cx.attr(e, "length")?;
                let r = match cx.opt_attr(e, "radius")? {
                    Some(r) => r,
                    None => match (start, cx.point(e, "Center")?) {
                        (Some(a), Some(c)) => dist(a, c),
                        _ => {
                            return Err(cx.err(
                                e,
                                LandXmlError::MissingAttribute {
                                    element: tag.into(),
                                    attribute: "radius".into(),
                                },
                            ))
                        }
                    },
                };
                let r = cx.positive(e, "radius", r)?;
                let k = curvature(r, right);
                (ElementKind::Arc, length, k, k)
            }
            "Spiral" => {
                if let Some(t) = e.attribute("spiType") {
                    if !t.trim().eq_ignore_ascii_case("clothoid") {
                        return Err(cx.err(e, LandXmlError::UnsupportedSpiral(t.to_string())));
                    }
                }
                let right = cx.rot_right(e)?;
                let length = cx.attr(e, "length")?;
                let r0 = cx.radius(e, "radiusStart")?;
                let r1 = cx.radius(e, "radiusEnd")?;
                (
                    ElementKind::Spiral,
                    length,
                    curvature(r0, right),
                    curvature(r1, right),
                )
            }
            other => return Err(cx.err(e, LandXmlError::UnsupportedElement(other.to_string()))),
        };
        let length = cx.positive(e, "length", length)?;
        if let Some(given) = cx.opt_attr(e, "staStart")? {
            if (given - station).abs() > CONTINUITY_TOLERANCE_M {
                return Err(cx.err(
                    e,
                    LandXmlError::StationMismatch {
                        element: tag.into(),
                        given,
                        computed: station,
                    },
                ));
            }
        }
        let gap = |which: &'static str, d: f64| {
            cx.err(
                e,
                LandXmlError::Gap {
                    element: tag.into(),
                    station,
                    which,
                    gap_mm: d * 1e3,
                },
            )
        };
        let b = match builder.as_mut() {
            Some(b) => {
                if let Some(s) = start {
                    let d = dist(s, b.current().0);
                    if d > CONTINUITY_TOLERANCE_M {
                        return Err(gap("Start", d));
                    }
                }
                b
            }
            None => {
                // First element: its azimuth is the Start→End direction less the element's
                // chord angle.
                let s = start.ok_or_else(|| cx.missing(e, "Start"))?;
                let en = end.ok_or_else(|| cx.missing(e, "End"))?;
                let local = match kind {
                    ElementKind::Line => Element::line([0.0, 0.0], 0.0, length),
                    ElementKind::Arc => Element::arc([0.0, 0.0], 0.0, length, k0),
                    ElementKind::Spiral => Element::spiral([0.0, 0.0], 0.0, length, k0, k1),
                };
                let q = local.position(length);
                let az =
                    normalize_azimuth((en[1] - s[1]).l_atan2(en[0] - s[0]) - q[1].l_atan2(q[0]));
                builder.insert(AlignmentBuilder::new(sta_start, s, az))
            }
        };
        let placed = b.push(kind, length, k0, k1);
        if let Some(en) = end {
            let d = dist(en, placed.position(length));
            if d > CONTINUITY_TOLERANCE_M {
                return Err(gap("End", d));
            }
        }
        station += length;
    }
    let b = builder.ok_or_else(|| cx.missing(geom, "Line"))?;
    b.build()
        .map_err(|r| cx.err(geom, LandXmlError::Alignment(r)))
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
            "ParaCurve" => {
                let length = cx.attr(n, "length")?;
                VerticalCurve::Parabola { length }
            }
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
    Profile::new(pvis).map_err(|r| {
        let at = match &r {
            ProfileError::TooFewPvis(_) => pa,
            ProfileError::NonFinite { index }
            | ProfileError::NotIncreasing { index, .. }
            | ProfileError::CurveAtEnd { index }
            | ProfileError::BadCurve { index, .. }
            | ProfileError::Overlap { index }
            | ProfileError::LengthMismatch { index, .. } => {
                nodes.get(*index).copied().unwrap_or(pa)
            }
        };
        cx.err(at, LandXmlError::Profile(r))
    })
}
