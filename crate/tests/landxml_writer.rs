//! The LandXML writer: the shared demo axis rebuilt from its description is written like the
//! shared `axis.xml` (same elements, attributes and numbers), and write → `DesignAxis::parse`
//! reproduces positions, azimuths, elevations and grades along whole axes.

use roxmltree::{Document, Node};
use shieldpose::design_axis::*;
use std::f64::consts::TAU;

mod axes;
use axes::tight_axis;

const SHARED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/drives/design_axis/"
);
const DATA: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/axis/");

fn read(path: &str) -> String {
    std::fs::read_to_string(path)
        .unwrap_or_else(|e| panic!("cannot read {path}: {e} (is shared/ present?)"))
}

/// The demo axis of drives/README.md, from its description.
fn demo() -> (Alignment, Profile) {
    let k = -1.0 / 600.0;
    let al = AlignmentBuilder::new(2000.0, [51738.412, 60214.975], 208f64.to_radians())
        .line(45.0)
        .spiral(45.0, 0.0, k)
        .arc(90.0, k)
        .spiral(45.0, k, 0.0)
        .line(45.0)
        .build()
        .unwrap();
    let mut para = Pvi::new(2140.0, -13.41);
    para.curve = VerticalCurve::Parabola { length: 100.0 };
    let pr = Profile::new(vec![
        Pvi::new(2000.0, -14.25),
        para,
        Pvi::new(2270.0, -14.84),
    ])
    .unwrap();
    (al, pr)
}

/// Max differences (plan position m, azimuth rad, elevation m, grade) between the source and
/// the written-and-read axis, every `step` m along the whole axis (ends included).
fn round_trip(al: &Alignment, pr: &Profile, step: f64) -> [f64; 4] {
    let xml = write_landxml("RT", al, pr, &LandXmlMeta::default());
    let axis = DesignAxis::parse(xml.as_bytes(), "rt.xml", None).unwrap_or_else(|e| panic!("{e}"));
    assert!((axis.start_chainage() - al.start_station()).abs() < 1e-9);
    assert!((axis.end_chainage() - al.end_station()).abs() < 1e-9);
    let mut worst = [0.0f64; 4];
    let n = (al.length() / step).ceil() as usize;
    for i in 0..=n {
        let c = al.start_station() + al.length() * i as f64 / n as f64;
        let p = al.point_at(c);
        let (z, g) = pr.at(c);
        let (x, y, zz, az, gg) = axis.evaluate(c);
        let da = (az - p.azimuth).rem_euclid(TAU);
        for (w, d) in worst.iter_mut().zip([
            (x - p.x).hypot(y - p.y),
            da.min(TAU - da),
            (zz - z).abs(),
            (gg - g).abs(),
        ]) {
            *w = w.max(d);
        }
    }
    worst
}

fn assert_round_trip(what: &str, al: &Alignment, pr: &Profile, step: f64) {
    let [dp, da, dz, dg] = round_trip(al, pr, step);
    eprintln!(
        "{what}: position {dp:.2e} m, azimuth {da:.2e} rad, elevation {dz:.2e} m, grade {dg:.2e}"
    );
    assert!(
        dp < 1e-9 && dz < 1e-9,
        "{what}: position {dp}, elevation {dz}"
    );
    assert!(da < 1e-11 && dg < 1e-12, "{what}: azimuth {da}, grade {dg}");
}

/// The element children of a node.
fn kids<'a, 'i>(n: Node<'a, 'i>) -> Vec<Node<'a, 'i>> {
    n.children().filter(|c| c.is_element()).collect()
}

/// Compares two element trees: same tags, same attribute names, numbers within `tol`, other
/// text equal.
fn same_tree(a: Node, b: Node, tol: f64, path: &str) {
    let here = format!("{path}/{}", a.tag_name().name());
    assert_eq!(a.tag_name().name(), b.tag_name().name(), "{here}");
    let names = |n: Node| {
        let mut v: Vec<String> = n.attributes().map(|a| a.name().to_string()).collect();
        v.sort();
        v
    };
    assert_eq!(names(a), names(b), "{here}: attributes");
    let close = |x: &str, y: &str, what: &str| {
        let (xs, ys): (Vec<&str>, Vec<&str>) = (
            x.split_whitespace().collect(),
            y.split_whitespace().collect(),
        );
        assert_eq!(xs.len(), ys.len(), "{here} {what}: '{x}' vs '{y}'");
        for (u, v) in xs.iter().zip(&ys) {
            match (u.parse::<f64>(), v.parse::<f64>()) {
                (Ok(u), Ok(v)) if u.is_finite() => {
                    assert!((u - v).abs() <= tol, "{here} {what}: {u} vs {v}")
                }
                _ => assert_eq!(u, v, "{here} {what}"),
            }
        }
    };
    for at in a.attributes() {
        close(at.value(), b.attribute(at.name()).unwrap(), at.name());
    }
    let (ka, kb) = (kids(a), kids(b));
    assert_eq!(ka.len(), kb.len(), "{here}: children");
    if ka.is_empty() {
        close(a.text().unwrap_or(""), b.text().unwrap_or(""), "text");
    }
    for (x, y) in ka.iter().zip(&kb) {
        same_tree(*x, *y, tol, &here);
    }
}

#[test]
fn demo_axis_is_written_like_the_shared_axis_xml() {
    let (al, pr) = demo();
    let meta = LandXmlMeta {
        date: "2026-12-14".into(),
        time: "10:15:00".into(),
        project: "ShieldPose demo".into(),
        desc: "Demo design tunnel axis: L-S-C(R600 left)-S-L, one ParaCurve".into(),
        application: "ShieldPose example data".into(),
    };
    let ours = write_landxml("DEMO-TBM-AXIS", &al, &pr, &meta);
    let theirs = read(&format!("{SHARED}axis.xml"));
    let (a, b) = (
        Document::parse(&ours).unwrap(),
        Document::parse(&theirs).unwrap(),
    );
    let al_of = |d: &'_ Document<'_>| {
        d.descendants()
            .find(|n| n.has_tag_name("Alignment"))
            .unwrap()
            .id()
    };
    let (na, nb) = (
        a.get_node(al_of(&a)).unwrap(),
        b.get_node(al_of(&b)).unwrap(),
    );
    // Every number of the alignment, its elements and its profile within 2e-9 (the shared file
    // comes from an independent implementation and is rounded to 10 decimals).
    same_tree(na, nb, 2e-9, "");
    // The header and line layout too.
    for (i, (x, y)) in ours.lines().zip(theirs.lines()).enumerate() {
        let strip = |s: &str| {
            s.split('>')
                .next()
                .unwrap()
                .split(' ')
                .next()
                .unwrap()
                .to_string()
        };
        assert_eq!(strip(x), strip(y), "line {}", i + 1);
    }
    assert_eq!(ours.lines().count(), theirs.lines().count());
    assert_eq!(ours.lines().next(), theirs.lines().next());
    assert_eq!(ours.lines().nth(1), theirs.lines().nth(1), "LandXML root");
}

#[test]
fn demo_axis_round_trip() {
    let (al, pr) = demo();
    assert_round_trip("demo", &al, &pr, 0.05);
    // Deviations of offset points agree too.
    let xml = write_landxml("DEMO", &al, &pr, &LandXmlMeta::default());
    let axis = DesignAxis::parse(xml.as_bytes(), "demo.xml", None).unwrap();
    let mut c = 2000.5;
    while c < 2270.0 {
        let p = al.point_at(c);
        let (_, n) = alignment::frame(p.azimuth);
        let (h, v) = (0.043, -0.021);
        let q = [p.x + h * n[0], p.y + h * n[1], pr.elevation(c) + v];
        let r = axis.project(q).unwrap();
        assert!(
            (r.chainage - c).abs() < 1e-9
                && (r.hdev_m - h).abs() < 1e-9
                && (r.vdev_m.unwrap() - v).abs() < 1e-9,
            "{c}: {r:?}"
        );
        c += 0.7;
    }
}

#[test]
fn rewritten_files_and_built_axes_round_trip() {
    // The independent spirals file (spirals between finite radii, right and left, CircCurves).
    let path = format!("{DATA}spirals.xml");
    let sp = parse_landxml(&read(&path), &path, Some("SPIRALS")).unwrap();
    assert_round_trip(
        "spirals.xml",
        &sp.alignment,
        sp.profile.as_ref().unwrap(),
        0.1,
    );
    // Reverse curves, a spiral through zero curvature, a circular vertical curve.
    let (al, pr) = tight_axis();
    assert_round_trip("tight", &al, &pr, 0.05);
    // Far from the origin, 41 elements over ~5 km. The reader takes the first azimuth from the
    // first element's Start and End, rounded to 10 decimals and to the f64 spacing there: the
    // position error grows with the axis length over the first element's length.
    let mut b = AlignmentBuilder::new(10_000.0, [5_000_000.0, 600_000.0], 1.0);
    for i in 0..10 {
        let r = 300.0 + (i * 173 % 1700) as f64;
        let k = if i % 2 == 0 { 1.0 / r } else { -1.0 / r };
        b = b
            .line(30.0 + (i * 53 % 300) as f64)
            .spiral(60.0, 0.0, k)
            .arc(40.0 + (i * 37 % 150) as f64, k)
            .spiral(60.0, k, 0.0);
    }
    let al = b.line(50.0).build().unwrap();
    let pr = Profile::new(vec![
        Pvi::new(10_000.0, -30.0),
        Pvi::new(al.end_station(), -10.0),
    ])
    .unwrap();
    let [dp, da, dz, _] = round_trip(&al, &pr, 0.5);
    let eps = 0.5e-10 + 2.0 * f64::EPSILON * 5_000_000.0;
    let bound = eps * (1.0 + 2.0 * al.length() / al.elements()[0].length) + 1e-9;
    eprintln!("long: position {dp:.2e} m (bound {bound:.2e}), azimuth {da:.2e} rad");
    assert!(
        dp < bound && da < 2.0 * 2.0 * eps / al.elements()[0].length + 1e-12 && dz < 1e-9,
        "{dp} {da} {dz}"
    );
}
