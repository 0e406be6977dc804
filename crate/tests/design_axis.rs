//! Design-axis model against closed forms, independent integrations, the shared drive and
//! files written by tests/data/axis/make_spirals.py (an independent Python implementation).

use shieldpose::design_axis::alignment::frame;
use shieldpose::design_axis::*;
use std::f64::consts::PI;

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

fn shared_xml() -> LandXmlAxis {
    let path = format!("{SHARED}axis.xml");
    parse_landxml(&read(&path), &path, None).expect("shared axis.xml parses")
}

fn shared_csv() -> PointTable {
    let path = format!("{SHARED}axis.csv");
    PointTable::parse(read(&path).as_bytes(), &path).expect("shared axis.csv parses")
}

fn spirals() -> LandXmlAxis {
    let path = format!("{DATA}spirals.xml");
    parse_landxml(&read(&path), "spirals.xml", Some("SPIRALS")).expect("spirals.xml parses")
}

/// A simple comma CSV as rows of named fields.
fn csv_rows(text: &str) -> (Vec<String>, Vec<Vec<String>>) {
    let mut lines = text.lines();
    let head: Vec<String> = lines
        .next()
        .unwrap()
        .split(',')
        .map(|s| s.to_string())
        .collect();
    let rows = lines
        .filter(|l| !l.is_empty())
        .map(|l| l.split(',').map(|s| s.to_string()).collect())
        .collect();
    (head, rows)
}

fn col(head: &[String], name: &str) -> usize {
    head.iter()
        .position(|h| h == name)
        .unwrap_or_else(|| panic!("no column {name}"))
}

/// Point at `chainage` offset by `h` to the right and `v` up.
fn offset_point(al: &Alignment, prof: &Profile, c: f64, h: f64, v: f64) -> [f64; 3] {
    let p = al.point_at(c);
    let (_, n) = frame(p.azimuth);
    [p.x + h * n[0], p.y + h * n[1], prof.elevation(c) + v]
}

/// Adaptive Simpson of f on [a, b].
fn adaptive_simpson(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    #[allow(clippy::too_many_arguments)]
    fn rec(
        f: &dyn Fn(f64) -> f64,
        a: f64,
        b: f64,
        fa: f64,
        fm: f64,
        fb: f64,
        whole: f64,
        tol: f64,
        depth: u32,
    ) -> f64 {
        let m = 0.5 * (a + b);
        let (lm, rm) = (0.5 * (a + m), 0.5 * (m + b));
        let (flm, frm) = (f(lm), f(rm));
        let left = (m - a) / 6.0 * (fa + 4.0 * flm + fm);
        let right = (b - m) / 6.0 * (fm + 4.0 * frm + fb);
        if depth == 0 || (left + right - whole).abs() <= 15.0 * tol {
            left + right + (left + right - whole) / 15.0
        } else {
            rec(f, a, m, fa, flm, fm, left, 0.5 * tol, depth - 1)
                + rec(f, m, b, fm, frm, fb, right, 0.5 * tol, depth - 1)
        }
    }
    let m = 0.5 * (a + b);
    let (fa, fm, fb) = (f(a), f(m), f(b));
    rec(
        f,
        a,
        b,
        fa,
        fm,
        fb,
        (b - a) / 6.0 * (fa + 4.0 * fm + fb),
        tol,
        40,
    )
}

/// Element end by adaptive integration of the heading.
fn integrate_element(e: &Element, s: f64) -> [f64; 2] {
    let cx = |u: f64| e.azimuth_at(u).cos();
    let cy = |u: f64| e.azimuth_at(u).sin();
    [
        e.start[0] + adaptive_simpson(&cx, 0.0, s, 1e-14),
        e.start[1] + adaptive_simpson(&cy, 0.0, s, 1e-14),
    ]
}

/// Standard clothoid from INF with A² = R·L, heading θ = u²/2A², by its power series
/// (x along the start tangent, y to the turning side): with θ^m/m! integrated term by term,
/// ∫₀ˢ θ^m/m! du = s^(2m+1) / ((2m+1) (2A²)^m m!); even m feed cos, odd m feed sin.
fn clothoid_series(s: f64, a2: f64) -> (f64, f64) {
    let (mut x, mut y) = (0.0, 0.0);
    let mut fact = 1.0f64; // m!
    for m in 0..40u32 {
        if m > 0 {
            fact *= m as f64;
        }
        let sign = if (m / 2) % 2 == 0 { 1.0 } else { -1.0 };
        let int =
            s.powi(2 * m as i32 + 1) / ((2 * m + 1) as f64 * (2.0 * a2).powi(m as i32) * fact);
        if m % 2 == 0 {
            x += sign * int;
        } else {
            y += sign * int;
        }
    }
    (x, y)
}

#[test]
fn clothoid_matches_series_and_adaptive_integration() {
    // Entry clothoids INF -> R, right and left, and a long strongly turning one (2 rad).
    for &(r, l, right) in &[
        (600.0, 45.0, true),
        (600.0, 45.0, false),
        (250.0, 80.0, true),
        (25.0, 100.0, false),
    ] {
        let k = if right { 1.0 / r } else { -1.0 / r };
        let az0 = 1.1;
        let e = Element::spiral([1000.0, 2000.0], az0, l, 0.0, k);
        let (t, n) = frame(az0);
        for s in [0.0, 0.3 * l, 0.77 * l, l] {
            let (u, v) = clothoid_series(s, r * l);
            let v = if right { v } else { -v };
            let truth = [1000.0 + u * t[0] + v * n[0], 2000.0 + u * t[1] + v * n[1]];
            let q = e.position(s);
            assert!(
                (q[0] - truth[0]).abs() < 1e-9 && (q[1] - truth[1]).abs() < 1e-9,
                "series r {r} s {s}: {q:?} vs {truth:?}"
            );
            let adapt = integrate_element(&e, s);
            assert!(
                (q[0] - adapt[0]).abs() < 1e-9 && (q[1] - adapt[1]).abs() < 1e-9,
                "adaptive r {r} s {s}"
            );
        }
        assert!((e.azimuth_at(l) - (az0 + k * l / 2.0)).abs() < 1e-15);
    }
    // Exit spiral R -> INF and general R1 -> R2 against adaptive integration.
    for e in [
        Element::spiral([0.0, 0.0], 4.0, 45.0, -1.0 / 600.0, 0.0),
        Element::spiral([-5.0, 7.0], 0.2, 60.0, 1.0 / 250.0, 0.0),
        Element::spiral([3.0, 1.0], 2.5, 70.0, 1.0 / 900.0, 1.0 / 300.0),
        Element::spiral([3.0, 1.0], 5.5, 70.0, -1.0 / 100.0, 1.0 / 80.0),
    ] {
        for s in [10.0, 33.3, e.length] {
            let q = e.position(s);
            let adapt = integrate_element(&e, s);
            assert!(
                (q[0] - adapt[0]).abs() < 1e-9 && (q[1] - adapt[1]).abs() < 1e-9,
                "{e:?} at {s}"
            );
        }
    }
}

#[test]
fn shared_axis_matches_its_description_and_written_points() {
    let ax = shared_xml();
    let al = &ax.alignment;
    assert_eq!(ax.name, "DEMO-TBM-AXIS");
    assert_eq!((al.start_station(), al.end_station()), (2000.0, 2270.0));
    let kinds: Vec<ElementKind> = al.elements().iter().map(|e| e.kind).collect();
    use ElementKind::*;
    assert_eq!(kinds, [Line, Spiral, Arc, Spiral, Line]);
    assert!(
        (al.elements()[0].azimuth - 208f64.to_radians()).abs() < 1e-9,
        "{}",
        al.elements()[0].azimuth
    );
    assert!(
        (al.elements()[2].k_start + 1.0 / 600.0).abs() < 1e-15,
        "left arc R 600"
    );
    // The End points written by the design software agree with the elements to 1e-8 m.
    let text = read(&format!("{SHARED}axis.xml"));
    let ends: Vec<[f64; 2]> = text
        .split("<End>")
        .skip(1)
        .map(|s| {
            let v: Vec<f64> = s
                .split("</End>")
                .next()
                .unwrap()
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            [v[0], v[1]]
        })
        .collect();
    assert_eq!(ends.len(), 5);
    for (e, w) in al.elements().iter().zip(&ends) {
        let q = e.position(e.length);
        assert!(
            (q[0] - w[0]).hypot(q[1] - w[1]) < 1e-8,
            "{:?}: {q:?} vs {w:?}",
            e.kind
        );
    }
    // Arc centre as written.
    let arc = &al.elements()[2];
    let (_, n) = frame(arc.azimuth);
    let c = [arc.start[0] - 600.0 * n[0], arc.start[1] - 600.0 * n[1]];
    assert!((c[0] - 51397.0650148850).abs() < 1e-8 && (c[1] - 60713.1788786232).abs() < 1e-8);
}

#[test]
fn element_joints_are_continuous() {
    for ax in [shared_xml(), spirals()] {
        let els = ax.alignment.elements();
        for w in els.windows(2) {
            let q = w[0].position(w[0].length);
            assert!((q[0] - w[1].start[0]).hypot(q[1] - w[1].start[1]) < 1e-9);
            // Placed by their own points: the file's 10-decimal coordinates set each direction.
            assert!((w[0].azimuth_at(w[0].length) - w[1].azimuth).abs() < 1e-9);
            assert!((w[0].curvature_at(w[0].length) - w[1].k_start).abs() < 1e-12);
            // Station evaluation on both sides of the joint agrees.
            let st = ax
                .alignment
                .element_station(els.iter().position(|e| e == &w[1]).unwrap());
            let (a, b) = (
                ax.alignment.point_at(st - 1e-9),
                ax.alignment.point_at(st + 1e-9),
            );
            assert!((a.x - b.x).hypot(a.y - b.y) < 3e-9 && (a.azimuth - b.azimuth).abs() < 1e-11);
        }
        // Profile elevation and grade continuous at the vertical curve ends.
        let prof = ax.profile.as_ref().unwrap();
        let mut s = prof.start_station() + 0.5;
        while s < prof.end_station() {
            let (z0, g0) = prof.at(s - 1e-7);
            let (z1, g1) = prof.at(s + 1e-7);
            assert!(
                (z0 - z1).abs() < 1e-8 && (g0 - g1).abs() < 1e-8,
                "profile jump at {s}"
            );
            s += 0.5;
        }
    }
}

#[test]
fn spirals_file_matches_independent_python_truth() {
    let ax = spirals();
    assert_eq!(ax.name, "SPIRALS");
    let kinds: Vec<ElementKind> = ax.alignment.elements().iter().map(|e| e.kind).collect();
    use ElementKind::*;
    assert_eq!(
        kinds,
        [Line, Spiral, Arc, Spiral, Line, Spiral, Arc, Spiral, Line]
    );
    assert!(ax.alignment.elements()[2].k_start > 0.0 && ax.alignment.elements()[6].k_start < 0.0);
    let axis = DesignAxis::Elements(ax);
    let (head, rows) = csv_rows(&read(&format!("{DATA}spirals_truth.csv")));
    assert!(rows.len() > 100);
    for r in rows {
        let v: Vec<f64> = r.iter().map(|s| s.parse().unwrap()).collect();
        let (x, y, z, az, _) = axis.evaluate(v[col(&head, "station")]);
        assert!(
            (x - v[1]).abs() < 1e-8 && (y - v[2]).abs() < 1e-8,
            "plan at {}",
            v[0]
        );
        assert!((z - v[3]).abs() < 1e-9, "z at {}: {z} vs {}", v[0], v[3]);
        let daz = (az - v[4] + PI).rem_euclid(2.0 * PI) - PI;
        assert!(daz.abs() < 1e-11, "azimuth at {}", v[0]);
    }
    // Closed forms of the profile: parabola 1060–1140 and the grade at its PVI.
    let (g1, g2) = (1.2 / 100.0, -2.2 / 120.0);
    let (z, g) = match &axis {
        DesignAxis::Elements(a) => a.profile.as_ref().unwrap().at(1100.0),
        _ => unreachable!(),
    };
    assert!((z - (51.2 + (g2 - g1) * 80.0 / 8.0)).abs() < 1e-12);
    assert!((g - 0.5 * (g1 + g2)).abs() < 1e-14);
}

fn round_trip(al: &Alignment, prof: &Profile, step: f64) -> usize {
    let mut n = 0;
    let mut c = al.start_station() + 1e-6;
    while c < al.end_station() {
        for h in [-2.0, -1.3, -0.25, 0.0, 0.6, 1.7, 2.0] {
            for v in [-0.3, 0.0, 0.45] {
                let p = offset_point(al, prof, c, h, v);
                let r = project(al, Some(prof), p).unwrap_or_else(|| panic!("{c} {h}: outside"));
                assert!(
                    (r.chainage - c).abs() < 1e-9,
                    "chainage {c} h {h}: {}",
                    r.chainage
                );
                assert!((r.hdev_m - h).abs() < 1e-9, "hdev {c} h {h}: {}", r.hdev_m);
                assert!(
                    (r.vdev_m.unwrap() - v).abs() < 1e-9,
                    "vdev {c} h {h}: {:?}",
                    r.vdev_m
                );
                n += 1;
            }
        }
        c += step;
    }
    n
}

#[test]
fn round_trip_over_whole_alignments() {
    let ax = shared_xml();
    assert!(round_trip(&ax.alignment, ax.profile.as_ref().unwrap(), 0.37) > 10000);
    let sp = spirals();
    round_trip(&sp.alignment, sp.profile.as_ref().unwrap(), 0.53);
    let (al, prof) = tight_axis();
    round_trip(&al, &prof, 0.29);
    // Exactly at the joints.
    for i in 1..al.elements().len() {
        let c = al.element_station(i);
        for h in [-2.0, 2.0] {
            let r = project(&al, Some(&prof), offset_point(&al, &prof, c, h, 0.1)).unwrap();
            assert!((r.chainage - c).abs() < 1e-9 && (r.hdev_m - h).abs() < 1e-9);
        }
    }
}

#[test]
fn points_beyond_the_ends_are_outside() {
    let ax = shared_xml();
    let table = DesignAxis::Table(shared_csv());
    let elements = DesignAxis::Elements(ax.clone());
    for axis in [&elements, &table] {
        let (x0, y0, z0, a0, _) = axis.evaluate(2000.0);
        let (x1, y1, z1, a1, _) = axis.evaluate(2270.0);
        for (h, d) in [(0.0, 0.01), (1.5, 0.5), (-1.5, 3.0), (-0.2, 40.0)] {
            let (t, n) = frame(a0);
            let p = [x0 - d * t[0] + h * n[0], y0 - d * t[1] + h * n[1], z0];
            assert!(axis.project(p).is_none(), "before start {h} {d}");
            let (t, n) = frame(a1);
            let p = [x1 + d * t[0] + h * n[0], y1 + d * t[1] + h * n[1], z1];
            assert!(axis.project(p).is_none(), "after end {h} {d}");
            // Just inside is inside.
            let p = [x1 - 0.01 * t[0] + h * n[0], y1 - 0.01 * t[1] + h * n[1], z1];
            let r = axis.project(p).unwrap();
            assert!((r.chainage - 2269.99).abs() < 1e-6);
        }
    }
}

#[test]
fn elements_and_point_table_agree_to_the_chord_error() {
    let ax = shared_xml();
    let table = shared_csv();
    assert_eq!(table.rows().len(), 271);
    // Points near the axis (the drive's deviations are within ±50 mm): the chord error bounds.
    // Farther out, the chord normals differ from the radial direction by up to half the chord
    // angle (1 m / 600 m / 2), which moves the chainage by |h|/1200 (and vdev by grade × that).
    let (mut mh, mut mv, mut mc) = (0.0f64, 0.0f64, 0.0f64);
    let mut c = 2000.05;
    while c < 2270.0 {
        for h in [-2.0, -0.4, -0.05, 0.0, 0.03, 0.05, 1.1, 2.0] {
            let p = offset_point(&ax.alignment, ax.profile.as_ref().unwrap(), c, h, 0.2);
            let a = project(&ax.alignment, ax.profile.as_ref(), p).unwrap();
            let b = table.project(p).unwrap();
            let spread = h.abs() / 1200.0 * 1.001;
            let (dh, dv, dc) = (
                (a.hdev_m - b.hdev_m).abs(),
                (a.vdev_m.unwrap() - b.vdev_m.unwrap()).abs(),
                (a.chainage - b.chainage).abs(),
            );
            assert!(
                dh <= 0.21e-3 && dc <= 0.05e-3 + spread && dv <= 0.03e-3 + 0.011 * spread,
                "{c} {h}: {dh} {dv} {dc}"
            );
            if h.abs() <= 0.05 {
                mh = mh.max(dh);
                mv = mv.max(dv);
                mc = mc.max(dc);
            }
        }
        c += 0.1;
    }
    assert!(
        mh <= 0.21e-3 && mv <= 0.03e-3 && mc <= 0.05e-3,
        "hdev {mh} vdev {mv} chainage {mc}"
    );
    // The drive's own tail and head points.
    let (head, rows) = csv_rows(&read(&format!("{SHARED}expected.csv")));
    for r in &rows {
        for end in ["tail", "head"] {
            let p = ["x", "y", "z"]
                .map(|k| r[col(&head, &format!("{end}_{k}"))].parse::<f64>().unwrap());
            let (a, b) = (
                project(&ax.alignment, ax.profile.as_ref(), p).unwrap(),
                table.project(p).unwrap(),
            );
            assert!(
                (a.hdev_m - b.hdev_m).abs() <= 0.21e-3
                    && (a.vdev_m.unwrap() - b.vdev_m.unwrap()).abs() <= 0.03e-3
            );
            assert!((a.chainage - b.chainage).abs() <= 0.05e-3);
        }
    }
    // The chord error is really there (the table is not the elements).
    assert!(mh > 0.15e-3, "{mh}");
}

#[test]
fn shared_drive_expected_deviations_reproduced() {
    let axis =
        DesignAxis::from_landxml(&read(&format!("{SHARED}axis.xml")), "axis.xml", None).unwrap();
    let (head, rows) = csv_rows(&read(&format!("{SHARED}expected.csv")));
    let status = col(&head, "status");
    let mut checked = 0;
    for r in &rows {
        if r[status].starts_with("error") {
            continue;
        }
        for end in ["tail", "head"] {
            let g = |n: &str| r[col(&head, n)].clone();
            let p = [
                g(&format!("{end}_x")),
                g(&format!("{end}_y")),
                g(&format!("{end}_z")),
            ]
            .map(|s| s.parse::<f64>().unwrap());
            let want = g(&format!("chainage_{end}_m"));
            let got = axis.project(p);
            if want.is_empty() {
                assert!(got.is_none(), "cycle {}: expected outside", r[0]);
                continue;
            }
            let got = got.unwrap_or_else(|| panic!("cycle {} {end}: outside", r[0]));
            let num = |n: String| n.parse::<f64>().unwrap();
            assert!(
                (got.chainage - num(want)).abs() < 1e-6,
                "cycle {} chainage",
                r[0]
            );
            let hd = num(g(&format!("hdev_{end}_mm")));
            let vd = num(g(&format!("vdev_{end}_mm")));
            assert!(
                (got.hdev_m * 1e3 - hd).abs() < 1e-3,
                "cycle {} {end} hdev {} vs {hd}",
                r[0],
                got.hdev_m * 1e3
            );
            assert!(
                (got.vdev_m.unwrap() * 1e3 - vd).abs() < 1e-3,
                "cycle {} {end} vdev {} vs {vd}",
                r[0],
                got.vdev_m.unwrap() * 1e3
            );
            checked += 1;
        }
    }
    assert!(checked >= 100, "{checked}");
}

/// Central finite difference of the deviations.
fn numeric_gradients(axis: &DesignAxis, p: [f64; 3]) -> ([f64; 3], [f64; 3]) {
    let (mut gh, mut gv) = ([0.0; 3], [0.0; 3]);
    let d = 1e-4;
    for i in 0..3 {
        let (mut a, mut b) = (p, p);
        a[i] += d;
        b[i] -= d;
        let (ra, rb) = (axis.project(a).unwrap(), axis.project(b).unwrap());
        gh[i] = (ra.hdev_m - rb.hdev_m) / (2.0 * d);
        gv[i] = (ra.vdev_m.unwrap() - rb.vdev_m.unwrap()) / (2.0 * d);
    }
    (gh, gv)
}

#[test]
fn sigma_gradients_match_finite_differences() {
    let (al, prof) = tight_axis();
    let tight = DesignAxis::Elements(LandXmlAxis::new("", al.clone(), Some(prof.clone())));
    let shared = DesignAxis::Elements(shared_xml());
    let table = DesignAxis::Table(shared_csv());
    let cases: Vec<(&DesignAxis, [f64; 3])> = vec![
        (&tight, offset_point(&al, &prof, 600.0, 1.9, 0.2)), // arc R 250 right, outside
        (&tight, offset_point(&al, &prof, 610.0, -2.0, 0.2)), // inside of the curve
        (&tight, offset_point(&al, &prof, 770.0, 1.5, -0.1)), // circular vertical curve, left arc
        (&tight, offset_point(&al, &prof, 688.0, -1.2, 0.0)), // spiral to spiral
        (&shared, [51640.0, 60150.0, -13.0]),
        (&table, [51640.0, 60150.0, -13.0]),
    ];
    for (axis, p) in cases {
        let r = axis.project(p).unwrap();
        let (gh, gv) = numeric_gradients(axis, p);
        for i in 0..3 {
            assert!(
                (r.grad_hdev[i] - gh[i]).abs() < 1e-7,
                "hdev grad {i}: {:?} vs {gh:?}",
                r.grad_hdev
            );
            assert!(
                (r.grad_vdev.unwrap()[i] - gv[i]).abs() < 1e-7,
                "vdev grad {i}: {:?} vs {gv:?}",
                r.grad_vdev
            );
        }
        // Isotropic covariance: σ(hdev) = σ; general covariance against gᵀCg by hand.
        let s2 = 1.0e-6;
        let iso = [[s2, 0.0, 0.0], [0.0, s2, 0.0], [0.0, 0.0, s2]];
        assert!((deviation_sigma(&r.grad_hdev, &iso) - 1e-3).abs() < 1e-15);
        let c = [[4e-6, 1e-6, 0.0], [1e-6, 9e-6, -2e-6], [0.0, -2e-6, 1e-6]];
        let g = r.grad_vdev.unwrap();
        let by_hand = (g[0] * g[0] * 4e-6
            + g[1] * g[1] * 9e-6
            + g[2] * g[2] * 1e-6
            + 2.0 * g[0] * g[1] * 1e-6
            - 2.0 * g[1] * g[2] * 2e-6)
            .sqrt();
        assert!((deviation_sigma(&g, &c) - by_hand).abs() < 1e-15);
    }
}

/// Line number (1-based) of the first occurrence of `needle`.
fn line_of(text: &str, needle: &str) -> usize {
    let at = text
        .find(needle)
        .unwrap_or_else(|| panic!("{needle} not in file"));
    1 + text[..at].matches('\n').count()
}

fn xml_error(file: &str) -> (String, String) {
    let text = read(&format!("{DATA}{file}"));
    let e = DesignAxis::parse(text.as_bytes(), file, Some("SPIRALS")).expect_err(file);
    (e.to_string(), text)
}

#[test]
fn malformed_landxml_errors_are_located() {
    let (msg, text) = xml_error("bad_number.xml");
    assert_eq!(
        msg,
        format!(
            "bad_number.xml:{}: <Curve>: bad number '6O.0' for length",
            line_of(&text, "6O.0")
        )
    );
    // A Profile without ProfAlign: a plan-only axis, with a warning at the Profile.
    let text = read(&format!("{DATA}missing_profile.xml"));
    let ax = DesignAxis::parse(text.as_bytes(), "missing_profile.xml", Some("SPIRALS")).unwrap();
    assert_eq!(ax.profile_range(), None);
    assert_eq!(
        ax.warnings()[0].to_string(),
        format!(
            "missing_profile.xml:{}: warning: <Profile> has no <ProfAlign>: a plan-only axis (no vertical deviations)",
            line_of(&text, "<!-- no ProfAlign")
        )
    );
    let (msg, text) = xml_error("gap.xml");
    let line = text
        .lines()
        .position(|l| l.contains("<Line staStart=\"1170"))
        .unwrap()
        + 1;
    // The End moved 3 mm north: the line is placed from its Start towards its End, and its
    // Start-to-End distance is compared with the written length.
    let (s0, e0): ([f64; 2], [f64; 2]) = (
        [4623.9190612147, 2415.5049232374],
        [4635.6499061379, 2431.7054680881],
    );
    let chord = (e0[0] - s0[0]).hypot(e0[1] - s0[1]);
    assert_eq!(
        msg,
        format!(
            "gap.xml:{line}: <Line> at station 1170.000 m: its End point is {:.3} mm from where its Start and length put it",
            (chord - 20.0).abs() * 1e3
        )
    );
    let bad = "<LandXML>\n<Alignments>\n<Alignment staStart=\"0\">\n<CoordGeom>\n<Line><Start>0 0</Start><End>1 x</End></Line>\n</CoordGeom></Alignment></Alignments></LandXML>";
    let e = DesignAxis::parse(bad.as_bytes(), "a.xml", None).unwrap_err();
    assert_eq!(e.to_string(), "a.xml:5: <End>: bad number 'x' for easting");
    let e = DesignAxis::parse(b"<LandXML>\n<Alignments>\n</Alignment>", "b.xml", None).unwrap_err();
    assert!(e.to_string().starts_with("b.xml:3: invalid XML"), "{e}");
    let spir = read(&format!("{DATA}spirals.xml"));
    let e = DesignAxis::parse(spir.as_bytes(), "s.xml", Some("NOPE")).unwrap_err();
    assert_eq!(
        e.to_string(),
        "s.xml:2: no alignment named 'NOPE' (the file has 'OTHER', 'SPIRALS')"
    );
    // The first alignment is the default.
    let DesignAxis::Elements(first) = DesignAxis::parse(spir.as_bytes(), "s.xml", None).unwrap()
    else {
        panic!()
    };
    assert_eq!(first.name, "OTHER");
    // A spiral type other than clothoid and a missing rot.
    let t = spir.replacen("spiType=\"clothoid\"", "spiType=\"bloss\"", 1);
    let e = DesignAxis::parse(t.as_bytes(), "s.xml", Some("SPIRALS")).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "s.xml:{}: spiral type 'bloss' is not supported (only clothoid)",
            line_of(&t, "bloss")
        )
    );
    let t = spir.replacen("<Curve rot=\"cw\"", "<Curve", 1);
    let e = DesignAxis::parse(t.as_bytes(), "s.xml", Some("SPIRALS")).unwrap_err();
    assert!(
        e.to_string().ends_with("<Curve> has no attribute 'rot'"),
        "{e}"
    );
    // A CircCurve whose length contradicts its radius.
    let t = spir.replacen("CircCurve length=\"106.04", "CircCurve length=\"107.04", 1);
    let e = DesignAxis::parse(t.as_bytes(), "s.xml", Some("SPIRALS")).unwrap_err();
    assert!(
        e.to_string().starts_with(&format!(
            "s.xml:{}: <CircCurve> at station ",
            line_of(&t, "<CircCurve")
        )) && e.to_string().contains(": length 107.047 m is neither its arc length 106.052 m nor the station difference of its tangent points 106.047 m"),
        "{e}"
    );
}

#[test]
fn point_table_reading_rules() {
    let text = "\u{feff}# design axis export\r\n\r\n Chainage ; X;Y ;z;note\r\n# comment\r\n100;10,5;20;1,0;a\r\n\r\n101;11,5;20;1,5;b\r\n102;12.5;20;2;c\r\n";
    let DesignAxis::Table(t) = DesignAxis::parse(text.as_bytes(), "t.csv", None).unwrap() else {
        panic!("not a table")
    };
    assert_eq!(
        t.rows(),
        &[
            [100.0, 10.5, 20.0, 1.0],
            [101.0, 11.5, 20.0, 1.5],
            [102.0, 12.5, 20.0, 2.0]
        ]
    );
    let r = t.project([11.0, 20.3, 2.0]).unwrap();
    assert!(
        (r.chainage - 100.5).abs() < 1e-12
            && (r.hdev_m - 0.3).abs() < 1e-12
            && (r.vdev_m.unwrap() - 0.75).abs() < 1e-12
    );
    let (x, y, z, az, g) = t.evaluate(101.25);
    assert!(
        (x - 11.75).abs() < 1e-12
            && y == 20.0
            && (z - 1.625).abs() < 1e-12
            && az == 0.0
            && (g - 0.5).abs() < 1e-12
    );
    // Tab delimiter.
    let tab = "chainage\tx\ty\tz\n0\t0\t0\t0\n1\t0\t1\t0\n";
    let t = PointTable::parse(tab.as_bytes(), "t.tsv").unwrap();
    let r = t.project([0.2, 0.5, 0.0]).unwrap();
    assert!(
        (r.hdev_m + 0.2).abs() < 1e-12,
        "east heading, +X is left: {}",
        r.hdev_m
    );
    let err = |s: &str| {
        PointTable::parse(s.as_bytes(), "p.csv")
            .unwrap_err()
            .to_string()
    };
    assert_eq!(
        err("chainage,x,y,z\n0,0,0,0\n# c\n1,0,1x,0\n"),
        "p.csv:4: field 'y': bad number '1x'"
    );
    assert_eq!(
        err("chainage,x,y,z\n0,0,0,0\n1,0,\"0,5\",0\n"),
        "p.csv:3: field 'y': bad number '0,5'"
    );
    assert_eq!(
        err("\n\nchainage,x,z\n0,0,0\n"),
        "p.csv:3: missing column 'y' in the header"
    );
    assert_eq!(
        err("chainage,x,y,z\n0,0,0,0\n\n0,1,0,0\n"),
        "p.csv:4: chainage 0 does not increase"
    );
    assert_eq!(
        err("chainage,x,y,z\r\n0,0,0,0\r\n1,1,0\r\n"),
        "p.csv:3: missing field 'z'"
    );
    assert_eq!(
        err("chainage,x,y,z\n0,0,0,0\n1,1,0,0,9\n"),
        "p.csv:3: more fields than the header"
    );
    assert_eq!(
        err("chainage,x,y,z\n0,0,0,0\n1,1,0,inf\n"),
        "p.csv:3: field 'z': bad number 'inf'"
    );
    assert_eq!(
        err("chainage,x,y,z\n0,0,0,0\n"),
        "p.csv:2: the table needs at least two rows, found 1"
    );
}

#[test]
fn polyline_vertex_outside_of_a_bend() {
    // Right-angle bend at (10, 0): heading north then east (a right turn).
    let t = PointTable::from_rows(vec![
        [0.0, 0.0, 0.0, 0.0],
        [10.0, 10.0, 0.0, 1.0],
        [20.0, 10.0, 10.0, 1.0],
    ])
    .unwrap();
    let r = t.project([11.0, -1.0, 1.0]).unwrap();
    assert!((r.chainage - 10.0).abs() < 1e-12);
    assert!(
        (r.hdev_m + 2f64.sqrt()).abs() < 1e-12,
        "outside of a right bend is left: {}",
        r.hdev_m
    );
    assert!(r.vdev_m.unwrap().abs() < 1e-12);
}

#[test]
fn projection_on_lines_and_arcs_matches_closed_forms() {
    let prof = Profile::new(vec![Pvi::new(0.0, 10.0), Pvi::new(1000.0, 20.0)]).unwrap();
    // Line heading 30° from (100, 200).
    let line = AlignmentBuilder::new(0.0, [100.0, 200.0], 30f64.to_radians())
        .line(500.0)
        .build()
        .unwrap();
    for p in [
        [150.0, 260.0, 11.0],
        [400.0, 300.0, 9.0],
        [120.0, 180.0, 10.0],
    ] {
        let (t, n) = frame(30f64.to_radians());
        let (dx, dy) = (p[0] - 100.0, p[1] - 200.0);
        let (s, h) = (dx * t[0] + dy * t[1], dx * n[0] + dy * n[1]);
        let r = project(&line, Some(&prof), p).unwrap();
        assert!((r.chainage - s).abs() < 1e-9 && (r.hdev_m - h).abs() < 1e-9);
        assert!((r.vdev_m.unwrap() - (p[2] - 10.0 - 0.01 * s)).abs() < 1e-9);
    }
    // Right arc R 250 heading north from the origin: centre (0, 250).
    let right = AlignmentBuilder::new(0.0, [0.0, 0.0], 0.0)
        .arc(300.0, 1.0 / 250.0)
        .build()
        .unwrap();
    // Left arc R 250 heading east: centre at (250, 0) left of +Y... n(90°) = (-1, 0), so the
    // centre is start − R·n = (250, 0).
    let left = AlignmentBuilder::new(0.0, [0.0, 0.0], PI / 2.0)
        .arc(300.0, -1.0 / 250.0)
        .build()
        .unwrap();
    for p in [
        [100.0f64, 40.0, 0.0],
        [200.0, 200.0, 0.0],
        [10.0, 249.0, 0.0],
        [248.0, 500.0, 0.0],
        [30.0, 5.0, 0.0],
    ] {
        let (cx, cy) = (0.0f64, 250.0f64);
        let th = (p[0] - cx).atan2(-(p[1] - cy));
        let d = (p[0] - cx).hypot(p[1] - cy);
        if let Some(r) = project(&right, Some(&prof), p) {
            assert!(
                (r.chainage - 250.0 * th).abs() < 1e-9,
                "right {p:?}: {} vs {}",
                r.chainage,
                250.0 * th
            );
            assert!((r.hdev_m - (250.0 - d)).abs() < 1e-9);
        } else {
            assert!(!(0.0..=1.2).contains(&th), "right {p:?} {th}");
        }
        let (cx, cy) = (250.0f64, 0.0f64);
        let az = (-(p[0] - cx)).atan2(p[1] - cy);
        let d = (p[0] - cx).hypot(p[1] - cy);
        let s = (PI / 2.0 - az) * 250.0;
        if let Some(r) = project(&left, Some(&prof), p) {
            assert!(
                (r.chainage - s).abs() < 1e-9,
                "left {p:?}: {} vs {s}",
                r.chainage
            );
            assert!((r.hdev_m - (d - 250.0)).abs() < 1e-9);
        } else {
            assert!(!(0.0..=300.0).contains(&s), "left {p:?} {s}");
        }
    }
}

#[test]
fn long_winding_alignment_round_trip() {
    // 400 elements over ~40 km: spiral–arc–spiral–line groups with radii 250..2000 m,
    // alternating turns.
    let mut b = AlignmentBuilder::new(10_000.0, [5_000_000.0, 600_000.0], 1.0);
    for i in 0..100 {
        let r = 250.0 + (i * 173 % 1750) as f64;
        let k = if i % 2 == 0 { 1.0 / r } else { -1.0 / r };
        b = b
            .spiral(40.0, 0.0, k)
            .arc(20.0 + (i * 37 % 150) as f64, k)
            .spiral(40.0, k, 0.0)
            .line(10.0 + (i * 53 % 300) as f64);
    }
    let al = b.build().unwrap();
    assert_eq!(al.elements().len(), 400);
    let prof = Profile::new(vec![
        Pvi::new(10_000.0, -30.0),
        Pvi::new(al.end_station() + 1.0, -10.0),
    ])
    .unwrap();
    let mut n = 0;
    let mut c = al.start_station() + 0.01;
    while c < al.end_station() {
        for h in [-2.0, 0.8, 2.0] {
            let p = offset_point(&al, &prof, c, h, 0.05);
            let r = project(&al, Some(&prof), p).unwrap();
            assert!(
                (r.chainage - c).abs() < 1e-9
                    && (r.hdev_m - h).abs() < 1e-9
                    && (r.vdev_m.unwrap() - 0.05).abs() < 1e-9,
                "{c} {h}: {r:?}"
            );
            n += 1;
        }
        c += 17.3;
    }
    assert!(n > 5000);
}

#[test]
fn auto_detection_and_bom() {
    let xml = format!("\u{feff}{}", read(&format!("{SHARED}axis.xml")));
    let axis = DesignAxis::parse(xml.as_bytes(), "axis.xml", None).unwrap();
    assert!(matches!(axis, DesignAxis::Elements(_)));
    assert_eq!(
        (axis.start_chainage(), axis.end_chainage()),
        (2000.0, 2270.0)
    );
    let table = DesignAxis::parse(
        read(&format!("{SHARED}axis.csv")).as_bytes(),
        "axis.csv",
        None,
    )
    .unwrap();
    assert!(matches!(table, DesignAxis::Table(_)));
    assert_eq!(
        (table.start_chainage(), table.end_chainage()),
        (2000.0, 2270.0)
    );
    // Table rows lie on the elements (to the 9 printed decimals).
    let DesignAxis::Table(t) = &table else {
        unreachable!()
    };
    for r in t.rows() {
        let (x, y, z, _, _) = axis.evaluate(r[0]);
        assert!(
            (x - r[1]).abs() < 2e-9 && (y - r[2]).abs() < 2e-9 && (z - r[3]).abs() < 2e-9,
            "{}",
            r[0]
        );
    }
}
