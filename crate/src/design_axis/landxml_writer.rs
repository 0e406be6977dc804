//! LandXML 1.2 writer for an alignment and its profile, in the style design software exports
//! (and [`super::landxml`] reads): "northing easting" points (X then Y) with 10 decimals,
//! `rot="ccw"`/`"cw"`, `radiusStart="INF"`, `Spiral`s with `Start`/`PI`/`End`, `Curve`s with
//! `Start`/`Center`/`End`/`PI`, no direction attributes; the profile as one `ProfAlign` of
//! `PVI`, `ParaCurve` and `CircCurve`.
//!
//! Pure: the date and time of the header are given in [`LandXmlMeta`], nothing is read from the
//! clock. Elements that LandXML cannot hold as they are get split, exactly (the geometry is
//! unchanged): a spiral whose curvature changes sign is written as two spirals meeting at
//! `INF`, and arcs and spirals turning more than 90° are cut into equal pieces so that every
//! `PI` is well defined. A spiral or arc of zero curvature is written as a `Line`, a spiral of
//! constant curvature as a `Curve`.
//!
//! Numbers have 10 decimals, so a write → [`super::parse_landxml`] round trip reproduces
//! positions to about 1e-10 m times the axis length over the first element's length (the
//! reader takes the first azimuth from the first element's `Start` and `End`).
//!
//! ```
//! use shieldpose::design_axis::{write_landxml, AlignmentBuilder, DesignAxis, LandXmlMeta, Profile, Pvi};
//! let al = AlignmentBuilder::new(1000.0, [5000.0, 2000.0], 0.5).line(20.0).arc(30.0, -1.0 / 800.0).build().unwrap();
//! let pr = Profile::new(vec![Pvi::new(1000.0, -10.0), Pvi::new(1050.0, -9.5)]).unwrap();
//! let xml = write_landxml("AXIS-1", &al, &pr, &LandXmlMeta::default());
//! let axis = DesignAxis::parse(xml.as_bytes(), "axis.xml", None).unwrap();
//! assert!((axis.end_chainage() - 1050.0).abs() < 1e-9);
//! ```

use super::alignment::{frame, normalize_azimuth, Alignment, Element, ElementKind};
use super::landxml::LandXmlAxis;
use super::profile::{Profile, VerticalCurve};
use std::f64::consts::FRAC_PI_2;
use std::fmt::Write;

/// The parts of the document that are not geometry.
#[derive(Debug, Clone, PartialEq)]
pub struct LandXmlMeta {
    /// `LandXML/@date`, `YYYY-MM-DD`.
    pub date: String,
    /// `LandXML/@time`, `hh:mm:ss`.
    pub time: String,
    /// `Project/@name` and `Alignments/@name`.
    pub project: String,
    /// `Alignment/@desc` (omitted when empty).
    pub desc: String,
    /// `Application/@name`.
    pub application: String,
}

impl Default for LandXmlMeta {
    fn default() -> Self {
        LandXmlMeta {
            date: "2026-01-01".into(),
            time: "00:00:00".into(),
            project: "ShieldPose".into(),
            desc: String::new(),
            application: "ShieldPose".into(),
        }
    }
}

/// Largest heading change of one written arc or spiral, radians.
const MAX_TURN: f64 = FRAC_PI_2;

/// A LandXML 1.2 document holding one alignment `name` (with `CoordGeom` from `alignment` and
/// `Profile/ProfAlign` from `profile`). The elements are expected to be continuous, as
/// [`super::AlignmentBuilder`] makes them: each one is written with its own `Start` and `End`.
pub fn write_landxml(
    name: &str,
    alignment: &Alignment,
    profile: &Profile,
    meta: &LandXmlMeta,
) -> String {
    write_axis(name, alignment, Some(profile), meta)
}

/// [`write_landxml`]; without a profile, a plan-only alignment (no `Profile`).
fn write_axis(
    name: &str,
    alignment: &Alignment,
    profile: Option<&Profile>,
    meta: &LandXmlMeta,
) -> String {
    let mut o = String::with_capacity(4096);
    let name = escape(name);
    let _ = writeln!(o, r#"<?xml version="1.0" encoding="UTF-8"?>"#);
    let _ = writeln!(
        o,
        r#"<LandXML xmlns="http://www.landxml.org/schema/LandXML-1.2" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:schemaLocation="http://www.landxml.org/schema/LandXML-1.2 http://www.landxml.org/schema/LandXML-1.2/LandXML-1.2.xsd" date="{}" time="{}" version="1.2" language="English" readOnly="false">"#,
        escape(&meta.date),
        escape(&meta.time)
    );
    o.push_str("  <Units>\n");
    o.push_str(r#"    <Metric areaUnit="squareMeter" linearUnit="meter" volumeUnit="cubicMeter" temperatureUnit="celsius" pressureUnit="milliBars" diameterUnit="millimeter" angularUnit="decimal degrees" directionUnit="decimal degrees"/>"#);
    o.push_str("\n  </Units>\n");
    let project = escape(&meta.project);
    let _ = writeln!(o, r#"  <Project name="{project}"/>"#);
    let _ = writeln!(
        o,
        r#"  <Application name="{}" desc="design tunnel axis export" manufacturer="ShieldPose" version="1"/>"#,
        escape(&meta.application)
    );
    let _ = writeln!(o, r#"  <Alignments name="{project}">"#);
    let desc = if meta.desc.is_empty() {
        String::new()
    } else {
        format!(r#" desc="{}""#, escape(&meta.desc))
    };
    let _ = writeln!(
        o,
        r#"    <Alignment name="{name}" length="{}" staStart="{}"{desc}>"#,
        num(alignment.length()),
        num(alignment.start_station())
    );
    let _ = writeln!(o, r#"      <CoordGeom name="{name}">"#);
    let mut station = alignment.start_station();
    for e in alignment.elements() {
        for piece in pieces(e) {
            write_element(&mut o, &piece, station);
            station += piece.length;
        }
    }
    o.push_str("      </CoordGeom>\n");
    if let Some(profile) = profile {
        write_profile(&mut o, &name, profile);
    }
    o.push_str("    </Alignment>\n  </Alignments>\n</LandXML>\n");
    o
}

fn write_profile(o: &mut String, name: &str, profile: &Profile) {
    let _ = writeln!(o, r#"      <Profile name="{name}">"#);
    let _ = writeln!(o, r#"        <ProfAlign name="{name} design grade">"#);
    for p in profile.pvis() {
        let se = format!("{} {}", num(p.station), num(p.elevation));
        let _ = match p.curve {
            VerticalCurve::None => writeln!(o, "          <PVI>{se}</PVI>"),
            VerticalCurve::Parabola { length } => writeln!(
                o,
                r#"          <ParaCurve length="{}">{se}</ParaCurve>"#,
                num(length)
            ),
            VerticalCurve::Circle { radius, length } => {
                let mut attrs = String::new();
                if let Some(r) = radius {
                    let _ = write!(attrs, r#" radius="{}""#, num(r));
                }
                if let Some(l) = length {
                    let _ = write!(attrs, r#" length="{}""#, num(l));
                }
                writeln!(o, "          <CircCurve{attrs}>{se}</CircCurve>")
            }
        };
    }
    o.push_str("        </ProfAlign>\n      </Profile>\n");
}

impl LandXmlAxis {
    /// This axis as a LandXML 1.2 document ([`write_landxml`]).
    pub fn to_landxml(&self, meta: &LandXmlMeta) -> String {
        write_axis(&self.name, &self.alignment, self.profile.as_ref(), meta)
    }
}

/// The element as LandXML can hold it: lines for zero curvature, arcs for constant curvature,
/// spirals split where the curvature changes sign, every piece turning at most [`MAX_TURN`].
fn pieces(e: &Element) -> Vec<Element> {
    let (k0, k1) = (e.k_start, e.k_end);
    match e.kind {
        ElementKind::Line => vec![*e],
        _ if k0 == 0.0 && k1 == 0.0 => vec![Element::line(e.start, e.azimuth, e.length)],
        ElementKind::Arc => split(e),
        ElementKind::Spiral if k0 == k1 => split(&Element::arc(e.start, e.azimuth, e.length, k0)),
        ElementKind::Spiral if k0 * k1 < 0.0 => {
            // Through zero curvature: two spirals meeting at INF.
            let s0 = e.length * k0 / (k0 - k1);
            let mut v = split(&Element::spiral(e.start, e.azimuth, s0, k0, 0.0));
            v.extend(split(&Element::spiral(
                e.position(s0),
                e.azimuth_at(s0),
                e.length - s0,
                0.0,
                k1,
            )));
            v
        }
        ElementKind::Spiral => split(e),
    }
}

/// `e` (an arc or a spiral of one sign of curvature) in equal pieces of at most [`MAX_TURN`]
/// each; the end curvatures of the whole are kept exactly.
fn split(e: &Element) -> Vec<Element> {
    let turn = (e.azimuth_at(e.length) - e.azimuth).abs();
    let n = ((turn / MAX_TURN).ceil() as usize).max(1);
    if n == 1 {
        return vec![*e];
    }
    let at = |i: usize| e.length * i as f64 / n as f64;
    let k = |i: usize| match i {
        0 => e.k_start,
        i if i == n => e.k_end,
        i => e.curvature_at(at(i)),
    };
    (0..n)
        .map(|i| {
            let (s0, len) = (at(i), at(i + 1) - at(i));
            let mut p = Element::spiral(e.position(s0), e.azimuth_at(s0), len, k(i), k(i + 1));
            p.kind = e.kind;
            p
        })
        .collect()
}

fn write_element(o: &mut String, e: &Element, station: f64) {
    let start = e.start;
    let end = e.position(e.length);
    let az1 = e.azimuth_at(e.length);
    let sta = num(station);
    let len = num(e.length);
    match e.kind {
        ElementKind::Line => {
            let _ = writeln!(o, r#"        <Line staStart="{sta}" length="{len}">"#);
            point(o, "Start", start);
            point(o, "End", end);
            o.push_str("        </Line>\n");
        }
        ElementKind::Arc => {
            let k = e.k_start;
            let r = 1.0 / k.abs();
            let delta = (k * e.length).abs();
            let (_, n) = frame(e.azimuth);
            // The centre is on the right normal for a right turn, on the left for a left turn.
            let centre = [
                start[0] + n[0] * k.signum() * r,
                start[1] + n[1] * k.signum() * r,
            ];
            let pi = tangent_intersection(start, e.azimuth, end, az1);
            let _ = writeln!(
                o,
                r#"        <Curve rot="{}" crvType="arc" staStart="{sta}" length="{len}" radius="{}" chord="{}">"#,
                rot(k),
                num(r),
                num(2.0 * r * (0.5 * delta).sin())
            );
            point(o, "Start", start);
            point(o, "Center", centre);
            point(o, "End", end);
            point(o, "PI", pi);
            o.push_str("        </Curve>\n");
        }
        ElementKind::Spiral => {
            let (k0, k1) = (e.k_start, e.k_end);
            let k = if k0 != 0.0 { k0 } else { k1 };
            let pi = tangent_intersection(start, e.azimuth, end, az1);
            let (t_start, t_end) = (dist(start, pi), dist(pi, end));
            // The long tangent is on the side of the larger radius.
            let (tan_long, tan_short) = if k0.abs() <= k1.abs() {
                (t_start, t_end)
            } else {
                (t_end, t_start)
            };
            let constant = (e.length / (k1 - k0).abs()).sqrt();
            let _ = writeln!(
                o,
                r#"        <Spiral staStart="{sta}" length="{len}" radiusStart="{}" radiusEnd="{}" rot="{}" spiType="clothoid" constant="{}" tanLong="{}" tanShort="{}">"#,
                radius(k0),
                radius(k1),
                rot(k),
                num(constant),
                num(tan_long),
                num(tan_short)
            );
            point(o, "Start", start);
            point(o, "PI", pi);
            point(o, "End", end);
            o.push_str("        </Spiral>\n");
        }
    }
}

/// Where the tangent at `a` (azimuth `az_a`) meets the tangent at `b` (azimuth `az_b`); the
/// middle of a–b when they are parallel.
fn tangent_intersection(a: [f64; 2], az_a: f64, b: [f64; 2], az_b: f64) -> [f64; 2] {
    let (ta, _) = frame(normalize_azimuth(az_a));
    let (tb, _) = frame(normalize_azimuth(az_b));
    let cross = ta[0] * tb[1] - ta[1] * tb[0];
    let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
    if cross.abs() < 1e-15 {
        return [a[0] + 0.5 * dx, a[1] + 0.5 * dy];
    }
    let t = (dx * tb[1] - dy * tb[0]) / cross;
    [a[0] + t * ta[0], a[1] + t * ta[1]]
}

fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

fn rot(k: f64) -> &'static str {
    if k > 0.0 {
        "cw"
    } else {
        "ccw"
    }
}

fn radius(k: f64) -> String {
    if k == 0.0 {
        "INF".into()
    } else {
        num(1.0 / k.abs())
    }
}

fn point(o: &mut String, tag: &str, p: [f64; 2]) {
    let _ = writeln!(o, "          <{tag}>{} {}</{tag}>", num(p[0]), num(p[1]));
}

/// Fixed 10 decimals, never `-0.0000000000`.
fn num(v: f64) -> String {
    let s = format!("{v:.10}");
    if s.starts_with('-') && s[1..].bytes().all(|b| b == b'0' || b == b'.') {
        s[1..].to_string()
    } else {
        s
    }
}

/// XML attribute escaping.
fn escape(s: &str) -> String {
    let mut o = String::with_capacity(s.len());
    for c in s.chars() {
        match c {
            '&' => o.push_str("&amp;"),
            '<' => o.push_str("&lt;"),
            '>' => o.push_str("&gt;"),
            '"' => o.push_str("&quot;"),
            '\'' => o.push_str("&apos;"),
            c => o.push(c),
        }
    }
    o
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::design_axis::{AlignmentBuilder, DesignAxis, Pvi};

    fn roundtrip_error(al: &Alignment, pr: &Profile) -> (f64, f64, f64, String) {
        let xml = write_landxml("T", al, pr, &LandXmlMeta::default());
        let axis = DesignAxis::parse(xml.as_bytes(), "t.xml", None)
            .unwrap_or_else(|e| panic!("{e}\n{xml}"));
        let (mut dp, mut da, mut dz) = (0.0f64, 0.0f64, 0.0f64);
        let n = 2000;
        for i in 0..=n {
            let s = al.start_station() + al.length() * i as f64 / n as f64;
            let p = al.point_at(s);
            let (z, g) = pr.at(s);
            let (x, y, zz, az, gg) = axis.evaluate(s);
            dp = dp.max((x - p.x).hypot(y - p.y));
            let d = (az - p.azimuth).rem_euclid(std::f64::consts::TAU);
            da = da.max(d.min(std::f64::consts::TAU - d));
            dz = dz.max((zz - z).abs()).max((gg - g).abs());
        }
        (dp, da, dz, xml)
    }

    #[test]
    fn inflecting_and_long_elements_are_split_exactly() {
        // A reverse spiral (right 300 → left 500), an arc turning 200°, a spiral turning > 90°.
        let al = AlignmentBuilder::new(0.0, [100.0, 200.0], 1.0)
            .line(10.0)
            .spiral(80.0, 1.0 / 300.0, -1.0 / 500.0)
            .arc(200.0f64.to_radians() * 60.0, -1.0 / 60.0)
            .spiral(200.0, -1.0 / 60.0, 0.0)
            .spiral(20.0, 0.0, 0.0)
            .arc(15.0, 0.0)
            .spiral(30.0, 1.0 / 400.0, 1.0 / 400.0)
            .build()
            .unwrap();
        let end = al.end_station();
        let pr = Profile::new(vec![Pvi::new(-1.0, 5.0), Pvi::new(end + 1.0, 6.0)]).unwrap();
        let (dp, da, dz, xml) = roundtrip_error(&al, &pr);
        assert!(dp < 1e-9 && da < 1e-11 && dz < 1e-12, "{dp} {da} {dz}");
        assert_eq!(
            xml.matches("<Spiral ").count(),
            2 + 2,
            "reverse spiral in 2, 200 m spiral in 2"
        );
        assert_eq!(
            xml.matches("<Curve ").count(),
            3 + 1,
            "200° arc in 3, constant spiral as arc"
        );
        assert_eq!(xml.matches("<Line ").count(), 3);
        assert!(xml.contains(r#"radiusStart="300.0000000000" radiusEnd="INF" rot="cw""#));
        assert!(xml.contains(r#"radiusStart="INF" radiusEnd="500.0000000000" rot="ccw""#));
    }

    #[test]
    fn names_are_escaped_and_circular_curves_written() {
        let al = AlignmentBuilder::new(10.0, [0.0, 0.0], 0.0)
            .line(100.0)
            .build()
            .unwrap();
        let mut c = Pvi::new(60.0, 1.0);
        c.curve = VerticalCurve::Circle {
            radius: Some(-2000.0),
            length: None,
        };
        let pr = Profile::new(vec![Pvi::new(10.0, 0.0), c, Pvi::new(110.0, 0.5)]).unwrap();
        let meta = LandXmlMeta {
            desc: "a \"<&>\" b".into(),
            ..LandXmlMeta::default()
        };
        let xml = write_landxml("A&B", &al, &pr, &meta);
        assert!(xml.contains(r#"<Alignment name="A&amp;B" length="100.0000000000" staStart="10.0000000000" desc="a &quot;&lt;&amp;&gt;&quot; b">"#));
        assert!(xml.contains(
            r#"<CircCurve radius="-2000.0000000000">60.0000000000 1.0000000000</CircCurve>"#
        ));
        let DesignAxis::Elements(a) = DesignAxis::parse(xml.as_bytes(), "t.xml", None).unwrap()
        else {
            panic!()
        };
        assert_eq!(a.name, "A&B");
        assert!((a.profile.unwrap().elevation(61.0) - pr.elevation(61.0)).abs() < 1e-12);
    }
}
