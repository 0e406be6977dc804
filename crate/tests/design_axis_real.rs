//! Real LandXML exports (`tests/data/real/landxml/`, see `tests/data/real/SOURCES.md`): each is
//! read in its own unit and located to 0.1 mm against an independent computation written here
//! from the elements' own points (plain trigonometry on the file's `Start`, `End`, `Center`
//! and `staStart`, read with roxmltree, not through our reader): points beside lines, on and
//! beside circular arcs, at the element joints, and vertical deviations on the profile's
//! constant grades; outside a partial profile vdev is empty.

use shieldpose::design_axis::*;

const DIR: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/real/landxml/");

/// 0.1 mm.
const TOL: f64 = 1e-4;

/// An element as the test reads it: (kind, station at its start, Start, End, Center, radius
/// from Start to Center, right turn), metres.
type TruthElement = (String, f64, [f64; 2], [f64; 2], Option<[f64; 2]>, f64, bool);

struct Truth {
    /// Metres per file unit.
    f: f64,
    elements: Vec<TruthElement>,
    /// Profile (station, elevation, curve half-length) in metres.
    pvis: Vec<(f64, f64, f64)>,
}

fn pt(n: roxmltree::Node, tag: &str, f: f64) -> Option<[f64; 2]> {
    let c = n.children().find(|c| c.has_tag_name(tag))?;
    let v: Vec<f64> = c
        .text()?
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    Some([v[0] * f, v[1] * f])
}

/// The file as the test reads it: the first alignment.
fn truth(text: &str) -> Truth {
    let doc = roxmltree::Document::parse(text).unwrap();
    let unit = doc
        .descendants()
        .find(|n| n.has_tag_name("Metric") || n.has_tag_name("Imperial"))
        .and_then(|n| n.attribute("linearUnit"))
        .unwrap_or("meter");
    let f = match unit {
        "meter" => 1.0,
        "foot" => 0.3048,
        "USSurveyFoot" => 1200.0 / 3937.0,
        u => panic!("{u}"),
    };
    let al = doc
        .descendants()
        .find(|n| n.has_tag_name("Alignment"))
        .unwrap();
    let mut station: f64 = al.attribute("staStart").unwrap().parse::<f64>().unwrap() * f;
    let geom = al.children().find(|n| n.has_tag_name("CoordGeom")).unwrap();
    let mut elements = Vec::new();
    for e in geom.children().filter(|n| n.is_element()) {
        let kind = e.tag_name().name().to_string();
        let len: f64 = e.attribute("length").unwrap().parse::<f64>().unwrap() * f;
        let s = pt(e, "Start", f).unwrap();
        let en = pt(e, "End", f).unwrap();
        let c = pt(e, "Center", f);
        let r = c.map_or(0.0, |c| (s[0] - c[0]).hypot(s[1] - c[1]));
        elements.push((kind, station, s, en, c, r, e.attribute("rot") == Some("cw")));
        station += len;
    }
    let pvis = al
        .descendants()
        .find(|n| n.has_tag_name("ProfAlign"))
        .map(|pa| {
            pa.children()
                .filter(|n| n.is_element() && !n.has_tag_name("Feature"))
                .map(|n| {
                    let v: Vec<f64> = n
                        .text()
                        .unwrap()
                        .split_whitespace()
                        .map(|t| t.parse().unwrap())
                        .collect();
                    let half = n
                        .attribute("length")
                        .map_or(0.0, |l| l.parse::<f64>().unwrap() * f / 2.0);
                    (v[0] * f, v[1] * f, half)
                })
                .collect()
        })
        .unwrap_or_default();
    Truth { f, elements, pvis }
}

/// Elevation on the constant grade at `s`, when no vertical curve (half-length + 1 m) covers it.
fn grade_elevation(pvis: &[(f64, f64, f64)], s: f64) -> Option<f64> {
    if pvis
        .iter()
        .any(|p| p.2 > 0.0 && (s - p.0).abs() < p.2 + 1.0)
    {
        return None;
    }
    let w = pvis.windows(2).find(|w| w[0].0 <= s && s <= w[1].0)?;
    Some(w[0].1 + (w[1].1 - w[0].1) * (s - w[0].0) / (w[1].0 - w[0].0))
}

struct Checked {
    points: usize,
    vertical: usize,
    outside_profile: usize,
}

/// Points beside every line and circular arc (and at every joint), against the truth.
fn check(file: &str, unit: LinearUnit, name: &str) -> (DesignAxis, Checked) {
    let text = std::fs::read_to_string(format!("{DIR}{file}")).unwrap();
    let t = truth(&text);
    let axis = DesignAxis::parse(text.as_bytes(), file, None).unwrap_or_else(|e| panic!("{e}"));
    let DesignAxis::Elements(x) = &axis else {
        panic!()
    };
    assert_eq!(x.unit, unit, "{file}");
    assert_eq!(x.unit.metres(), t.f);
    assert_eq!(x.name, name);
    assert_eq!(x.alignment.elements().len(), t.elements.len(), "{file}");
    let mut c = Checked {
        points: 0,
        vertical: 0,
        outside_profile: 0,
    };
    let (p0, p1) = match (t.pvis.first(), t.pvis.last()) {
        (Some(a), Some(b)) => (a.0, b.0),
        _ => (f64::INFINITY, f64::NEG_INFINITY),
    };
    let mut probe = |station: f64, p: [f64; 2], h: f64, what: &str| {
        let z = 100.0;
        let Some(r) = axis.project([p[0], p[1], z]) else {
            panic!("{file} {what} at {station}: outside the axis")
        };
        assert!(
            (r.chainage - station).abs() < TOL,
            "{file} {what}: chainage {} vs {station}",
            r.chainage
        );
        assert!(
            (r.hdev_m - h).abs() < TOL,
            "{file} {what} at {station}: hdev {} vs {h}",
            r.hdev_m
        );
        if station < p0 || station > p1 {
            assert_eq!(
                r.vdev_m, None,
                "{file} {what} at {station}: outside the profile"
            );
            c.outside_profile += 1;
        } else if let Some(zg) = grade_elevation(&t.pvis, station) {
            let v = r
                .vdev_m
                .unwrap_or_else(|| panic!("{file} {station}: no vdev"));
            assert!(
                (v - (z - zg)).abs() < TOL,
                "{file} {what} at {station}: vdev {v} vs {}",
                z - zg
            );
            c.vertical += 1;
        }
        c.points += 1;
    };
    for (i, (kind, st, s, e, centre, r, right)) in t.elements.iter().enumerate() {
        // The joint at the element's start (not the axis's own ends).
        if i > 0 {
            probe(*st, *s, 0.0, "joint");
        }
        match (kind.as_str(), centre) {
            ("Line", _) => {
                let l = (e[0] - s[0]).hypot(e[1] - s[1]);
                if l < 1.0 {
                    continue;
                }
                let (tx, ty) = ((e[0] - s[0]) / l, (e[1] - s[1]) / l);
                for (frac, h) in [(0.25, 0.8), (0.5, -1.7), (0.8, 0.05)] {
                    let a = frac * l;
                    // Right normal of (tx, ty) in (north, east): (−ty, tx).
                    let p = [s[0] + a * tx - h * ty, s[1] + a * ty + h * tx];
                    probe(st + a, p, h, "line");
                }
            }
            ("Curve", Some(cc)) => {
                let a0 = (s[1] - cc[1]).atan2(s[0] - cc[0]);
                let a1 = (e[1] - cc[1]).atan2(e[0] - cc[0]);
                // The polar angle grows along a right turn, falls along a left one.
                let sg = if *right { 1.0 } else { -1.0 };
                let sweep = (sg * (a1 - a0)).rem_euclid(std::f64::consts::TAU);
                for (frac, h) in [(0.2, 0.6), (0.5, -1.1), (0.9, 0.0)] {
                    let phi = frac * sweep;
                    let ang = a0 + sg * phi;
                    // Right of a right turn is towards the centre.
                    let rr = r - sg * h;
                    let p = [cc[0] + rr * ang.cos(), cc[1] + rr * ang.sin()];
                    probe(st + r * phi, p, h, "curve");
                }
            }
            _ => {}
        }
    }
    (axis, c)
}

#[test]
fn civil3d_spirals_and_sub_millimetre_lines() {
    let (axis, c) = check("civil3d_a_kolu.xml", LinearUnit::Meter, "K1 A Kolu");
    assert!(c.points >= 10, "{}", c.points);
    // Plan-only; the rounded points of the 0.8 mm and 0.15 mm lines set directions that
    // differ from their neighbours' by more than 0.01°: kinks, reported and used as written.
    assert_eq!(axis.profile_range(), None);
    let w: Vec<String> = axis.warnings().iter().map(|w| w.to_string()).collect();
    assert_eq!(w.len(), 2, "{w:?}");
    assert!(w[0].starts_with(
        "civil3d_a_kolu.xml:15: warning: <Spiral> at station 0.001 m: direction changes by 0.02°"
    ));
}

#[test]
fn openroads_us_survey_feet_partial_profile() {
    let (axis, c) = check(
        "openroads_indot_usft.xml",
        LinearUnit::UsSurveyFoot,
        "PR_Twin_Branch_section",
    );
    // The profile starts 0.0019 ft after the alignment and ends beyond it.
    let (p0, _) = axis.profile_range().unwrap();
    let ft = 1200.0 / 3937.0;
    assert!((p0 - 2103.7224673486326 * ft).abs() < 1e-9);
    assert!((axis.start_chainage() - 2103.72056 * ft).abs() < 1e-9);
    assert!(
        c.points >= 9 && c.vertical >= 3,
        "{} {}",
        c.points,
        c.vertical
    );
}

#[test]
fn aplitop_spirals_and_parabolas() {
    let (axis, c) = check("aplitop_mdt_spirals.xml", LinearUnit::Meter, "Horizontal");
    assert!(axis.warnings().is_empty(), "{:?}", axis.warnings());
    assert!(
        c.points >= 20 && c.vertical >= 5,
        "{} {}",
        c.points,
        c.vertical
    );
}

#[test]
fn aplitop_long_plan_only_with_cr_cr_lf() {
    // 5.65 km, CR CR LF line ends, a curve whose radius is written 1.3 mm off its points.
    let (axis, c) = check("aplitop_mdt_2.xml", LinearUnit::Meter, "Alignment2");
    assert_eq!(axis.profile_range(), None);
    assert!((axis.end_chainage() - 5651.083).abs() < 1e-3);
    assert!(c.points >= 15);
    // Line numbers as an editor counts them: a bad number on the line of the second Curve.
    let text = std::fs::read_to_string(format!("{DIR}aplitop_mdt_2.xml")).unwrap();
    let bad = text.replacen("radius=\"1387.185105\"", "radius=\"1387,185105\"", 1);
    let at = bad.find("1387,185105").unwrap();
    let editor_line =
        1 + bad[..at].matches("\r\n").count() + bad[..at].replace("\r\n", "").matches('\r').count();
    let e = DesignAxis::parse(bad.as_bytes(), "a.xml", None).unwrap_err();
    assert_eq!(e.line(), editor_line);
    assert_eq!(
        e.to_string(),
        format!("a.xml:{editor_line}: <Curve>: bad number '1387,185105' for radius")
    );
}

#[test]
fn novapoint_profiles_starting_late_and_ending_early() {
    let (axis, c) = check(
        "novapoint_sammalniementie.xml",
        LinearUnit::Meter,
        "Sammalniementie_u",
    );
    assert_eq!(axis.profile_range(), Some((135.557, 616.442493)));
    assert!(
        c.outside_profile >= 2 && c.vertical >= 3,
        "{} {}",
        c.outside_profile,
        c.vertical
    );
    let (axis, c) = check("novapoint_tie2.xml", LinearUnit::Meter, "Tie2 oikea");
    assert_eq!(axis.profile_range(), Some((-1.544812, 35.95817)));
    assert!(c.points == 3);
    // Beyond the profile's end (35.958) but on the alignment (37.043): vdev empty.
    let r = axis.project([6876880.0, 24525631.1, 126.0]).unwrap();
    assert!(r.chainage > 35.96 && r.chainage < 37.04 && r.vdev_m.is_none());
}

#[test]
fn novatron_3dwin_circular_vertical_curves() {
    let (axis, c) = check("3dwin_y10.xml", LinearUnit::Meter, "Y10_RS - CL");
    assert_eq!(axis.profile_range(), Some((0.0, 37.337764)));
    assert!(c.points >= 8);
}
