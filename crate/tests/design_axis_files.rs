//! Design axes as design software writes them (formats.md 1.1 "Design axis"): units, elements
//! placed by their own points, kinks, station equations, partial and missing profiles, both
//! CircCurve length conventions, editor line numbers, the cost bound's refusals. Every expected
//! number is computed here from the elements' own points (plain trigonometry), not by the reader.

use shieldpose::design_axis::*;

/// A LandXML document: `units` (e.g. `<Units><Imperial linearUnit="foot"/></Units>`), the
/// alignment's children `body`.
fn doc(units: &str, sta_start: &str, body: &str) -> String {
    format!(
        "<?xml version=\"1.0\"?>\n<LandXML xmlns=\"http://www.landxml.org/schema/LandXML-1.2\" version=\"1.2\">\n{units}\n<Alignments>\n<Alignment name=\"A1\" staStart=\"{sta_start}\">\n{body}\n</Alignment>\n</Alignments>\n</LandXML>\n"
    )
}

fn elements(axis: &DesignAxis) -> &LandXmlAxis {
    match axis {
        DesignAxis::Elements(a) => a,
        DesignAxis::Table(_) => panic!("not LandXML"),
    }
}

/// A line from (n0, e0) at azimuth `az_deg` (from north towards east) of length `l`, then a
/// right curve of radius `r` and length `lc`, all in file units; the points are written with
/// 10 decimals like Civil 3D.
fn line_curve_xml(n0: f64, e0: f64, az_deg: f64, l: f64, r: f64, lc: f64) -> String {
    let az = az_deg.to_radians();
    let (n1, e1) = (n0 + l * az.cos(), e0 + l * az.sin());
    // Centre on the right: azimuth + 90°.
    let (nc, ec) = (
        n1 + r * (az + std::f64::consts::FRAC_PI_2).cos(),
        e1 + r * (az + std::f64::consts::FRAC_PI_2).sin(),
    );
    let phi = lc / r;
    // End: rotate (start − centre) clockwise seen from above by phi (azimuth grows).
    let a0 = (e1 - ec).atan2(n1 - nc);
    let (n2, e2) = (nc + r * (a0 + phi).cos(), ec + r * (a0 + phi).sin());
    format!(
        "<CoordGeom>\n<Line length=\"{l}\"><Start>{n0:.10} {e0:.10}</Start><End>{n1:.10} {e1:.10}</End></Line>\n<Curve rot=\"cw\" radius=\"{r}\" length=\"{lc}\"><Start>{n1:.10} {e1:.10}</Start><Center>{nc:.10} {ec:.10}</Center><End>{n2:.10} {e2:.10}</End></Curve>\n</CoordGeom>"
    )
}

/// (centre, polar angle of the curve start around it) of [`line_curve_xml`]'s curve.
fn curve_centre(n0: f64, e0: f64, az_deg: f64, l: f64, r: f64) -> ([f64; 2], f64) {
    let az = az_deg.to_radians();
    let (n1, e1) = (n0 + l * az.cos(), e0 + l * az.sin());
    let c = [n1 - r * az.sin(), e1 + r * az.cos()];
    (c, (e1 - c[1]).atan2(n1 - c[0]))
}

#[test]
fn feet_files_are_read_in_their_unit() {
    let body = line_curve_xml(1000.0, 2000.0, 30.0, 500.0, 800.0, 300.0);
    let az = 30f64.to_radians();
    let (c, a0) = curve_centre(1000.0, 2000.0, 30.0, 500.0, 800.0);
    for (unit, ft) in [
        ("foot", 0.3048),
        ("USSurveyFoot", 1200.0 / 3937.0),
        ("usSurveyFoot", 1200.0 / 3937.0),
    ] {
        let text = doc(
            &format!("<Units><Imperial linearUnit=\"{unit}\"/></Units>"),
            "100",
            &body,
        );
        let axis = DesignAxis::parse(text.as_bytes(), "f.xml", None).unwrap();
        assert_eq!(elements(&axis).unit.metres(), ft);
        // 0.8 ft right of the line (right normal (−sin az, cos az)), 200 ft along it.
        let (n, e) = (
            1000.0 + 200.0 * az.cos() - 0.8 * az.sin(),
            2000.0 + 200.0 * az.sin() + 0.8 * az.cos(),
        );
        let r = axis.project([n * ft, e * ft, 0.0]).unwrap();
        assert!(
            (r.hdev_m - 0.8 * ft).abs() < 1e-7,
            "{unit}: hdev {}",
            r.hdev_m
        );
        assert!((r.hdev_m * 1e3 - 243.84).abs() < 0.01 || unit != "foot");
        assert!(
            (r.chainage - 300.0 * ft).abs() < 1e-7,
            "{unit}: {}",
            r.chainage
        );
        assert_eq!(r.vdev_m, None, "plan-only");
        // On the curve, 100 ft along it and 2 ft inside (towards the centre, to the right).
        let ang = a0 + 100.0 / 800.0;
        let p = [
            (c[0] + 798.0 * ang.cos()) * ft,
            (c[1] + 798.0 * ang.sin()) * ft,
            0.0,
        ];
        let r = axis.project(p).unwrap();
        assert!(
            (r.chainage - 700.0 * ft).abs() < 1e-7,
            "{unit}: {}",
            r.chainage
        );
        assert!((r.hdev_m - 2.0 * ft).abs() < 1e-7, "{unit}: {}", r.hdev_m);
    }
    // The project's unit overrides the file's; an unknown unit is named.
    let text = doc(
        "<Units><Imperial linearUnit=\"foot\"/></Units>",
        "100",
        &body,
    );
    let opts = AxisOptions {
        alignment: None,
        linear_unit: Some(LinearUnit::Meter),
    };
    let axis = DesignAxis::parse_with(text.as_bytes(), "f.xml", &opts).unwrap();
    assert!((axis.end_chainage() - 900.0).abs() < 1e-9);
    let text = doc(
        "<Units><Imperial linearUnit=\"furlong\"/></Units>",
        "100",
        &body,
    );
    let e = DesignAxis::parse(text.as_bytes(), "f.xml", None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "f.xml:3: unknown linear unit 'furlong' (expected meter, millimeter, centimeter, kilometer, foot or USSurveyFoot)"
    );
    // A point table in feet through the same option.
    let csv = "chainage,x,y,z\n0,0,0,0\n100,100,0,10\n";
    let opts = AxisOptions {
        alignment: None,
        linear_unit: Some(LinearUnit::Foot),
    };
    let t = DesignAxis::parse_with(csv.as_bytes(), "t.csv", &opts).unwrap();
    let r = t.project([15.24, 0.3048, 1.524]).unwrap();
    assert!((r.chainage - 15.24).abs() < 1e-12 && (r.hdev_m - 0.3048).abs() < 1e-12);
    assert!(r.vdev_m.unwrap().abs() < 1e-12);
}

#[test]
fn short_first_line_with_rounded_points_is_placed_by_its_own_points() {
    // Civil 3D: a 0.8 mm first line whose rounded points set a direction 0.019° off the
    // tangent of the 600 m curve after it; the curve's own points are exact.
    let (r, az_deg) = (600.0, 10.0);
    let az = f64::to_radians(az_deg);
    let (n1, e1) = (5000.0, 3000.0);
    let off = 0.019f64.to_radians();
    let (n0, e0) = (
        n1 - 0.0008 * (az - off).cos(),
        e1 - 0.0008 * (az - off).sin(),
    );
    let c = [n1 - r * az.sin(), e1 + r * az.cos()];
    let a0 = (e1 - c[1]).atan2(n1 - c[0]);
    let phi = 400.0 / r;
    let (n2, e2) = (c[0] + r * (a0 + phi).cos(), c[1] + r * (a0 + phi).sin());
    let body = format!(
        "<CoordGeom>\n<Line length=\"0.0008\"><Start>{n0:.10} {e0:.10}</Start><End>{n1:.10} {e1:.10}</End></Line>\n<Curve rot=\"cw\" radius=\"{r}\" length=\"400\"><Start>{n1:.10} {e1:.10}</Start><Center>{:.10} {:.10}</Center><End>{n2:.10} {e2:.10}</End></Curve>\n</CoordGeom>",
        c[0], c[1]
    );
    let text = doc("", "0", &body);
    let axis = DesignAxis::parse(text.as_bytes(), "c3d.xml", None).unwrap();
    // 0.019° > 0.01°: reported as a kink, used as written.
    assert_eq!(axis.warnings().len(), 1);
    assert_eq!(
        axis.warnings()[0].to_string(),
        "c3d.xml:8: warning: <Curve> at station 0.001 m: direction changes by 0.02° (not tangent)"
    );
    // A point 1.5 m outside the curve at 333 m along it.
    for (along, h) in [(333.0, -1.5), (5.0, 0.7), (399.0, 0.0)] {
        let ang = a0 + along / r;
        let p = [c[0] + (r - h) * ang.cos(), c[1] + (r - h) * ang.sin(), 0.0];
        let got = axis.project(p).unwrap();
        assert!((got.chainage - (0.0008 + along)).abs() < 1e-4, "{along}");
        assert!((got.hdev_m - h).abs() < 1e-4, "{along}: {}", got.hdev_m);
    }
}

#[test]
fn kinks_gaps_and_shape_errors_name_the_element() {
    // Two lines meeting at a 6.37° kink at station 554.895.
    let (l1, kink) = (554.895, 6.37f64);
    let b = kink.to_radians();
    let body = format!(
        "<CoordGeom>\n<Line><Start>0 0</Start><End>{l1} 0</End></Line>\n<Line><Start>{l1} 0</Start><End>{:.10} {:.10}</End></Line>\n</CoordGeom>",
        l1 + 100.0 * b.cos(),
        100.0 * b.sin()
    );
    let text = doc("", "0", &body);
    let axis = DesignAxis::parse(text.as_bytes(), "k.xml", None).unwrap();
    assert_eq!(
        axis.warnings()[0].to_string(),
        "k.xml:8: warning: <Line> at station 554.895 m: direction changes by 6.37° (not tangent)"
    );
    // Outside the kink (left of both lines, the turn is to the right): the distance to the
    // vertex; inside it: the distance to the nearer line.
    let q = [l1 + 0.1, -3.0, 0.0];
    let r = axis.project(q).unwrap();
    assert!((r.chainage - l1).abs() < 1e-9);
    assert!(
        (r.hdev_m + (0.01f64 + 9.0).sqrt()).abs() < 1e-9,
        "{}",
        r.hdev_m
    );
    let q = [
        l1 + 20.0 * b.cos() - 0.5 * b.sin(),
        20.0 * b.sin() + 0.5 * b.cos(),
        0.0,
    ];
    let r = axis.project(q).unwrap();
    assert!((r.chainage - (l1 + 20.0)).abs() < 1e-9 && (r.hdev_m - 0.5).abs() < 1e-9);
    // A start 2 mm from the end before it.
    let body2 = body.replacen(
        &format!("<Start>{l1} 0</Start>"),
        &format!("<Start>{l1} 0.002</Start>"),
        1,
    );
    let e = DesignAxis::parse(doc("", "0", &body2).as_bytes(), "k.xml", None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "k.xml:8: <Line> at station 554.895 m: starts 2.000 mm from the end of the <Line> before it"
    );
    // In feet, the station is given in both units (0.004 ft = 1.219 mm).
    let body3 = body.replacen(
        &format!("<Start>{l1} 0</Start>"),
        &format!("<Start>{l1} 0.004</Start>"),
        1,
    );
    let e = DesignAxis::parse(
        doc(
            "<Units><Imperial linearUnit=\"foot\"/></Units>",
            "0",
            &body3,
        )
        .as_bytes(),
        "k.xml",
        None,
    )
    .unwrap_err();
    assert_eq!(
        e.to_string(),
        "k.xml:8: <Line> at station 554.895 ft (169.132 m): starts 1.219 mm from the end of the <Line> before it"
    );
    // A curve whose End is off its own circle by 5 mm; a non-numeric Center; a bad redundant
    // number; a radius below 1 m.
    let good = line_curve_xml(0.0, 0.0, 0.0, 10.0, 50.0, 20.0);
    assert!(DesignAxis::parse(doc("", "0", &good).as_bytes(), "c.xml", None).is_ok());
    let (c, a0) = curve_centre(0.0, 0.0, 0.0, 10.0, 50.0);
    let end = format!(
        "<End>{:.10} {:.10}</End></Curve>",
        c[0] + 50.005 * (a0 + 0.4).cos(),
        c[1] + 50.005 * (a0 + 0.4).sin()
    );
    let i = good.find("</Center>").unwrap() + "</Center>".len();
    let t = format!("{}{end}\n</CoordGeom>", &good[..i]);
    let e = DesignAxis::parse(doc("", "0", &t).as_bytes(), "c.xml", None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "c.xml:8: <Curve> at station 10.000 m: its End point is 5.000 mm from where its Start, Center, radius and length put it"
    );
    let t = good.replacen("<Center>", "<Center>x", 1);
    let e = DesignAxis::parse(doc("", "0", &t).as_bytes(), "c.xml", None).unwrap_err();
    assert!(
        e.to_string()
            .starts_with("c.xml:8: <Center>: bad number 'x"),
        "{e}"
    );
    let t = good.replacen("<Line ", "<Line chord=\"1O\" ", 1);
    let e = DesignAxis::parse(doc("", "0", &t).as_bytes(), "c.xml", None).unwrap_err();
    assert_eq!(e.to_string(), "c.xml:7: <Line>: bad number '1O' for chord");
    let t = good.replacen("radius=\"50\"", "radius=\"0.5\"", 1);
    let e = DesignAxis::parse(doc("", "0", &t).as_bytes(), "c.xml", None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "c.xml:8: <Curve> at station 10.000 m: radius 0.500 m is below 1 m"
    );
}

#[test]
fn issue8_clothoid_to_a_tiny_radius_is_refused() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../fuzz/regressions/design_axis/issue8-clothoid-radius-0.001.xml"
    );
    let bytes = std::fs::read(path).unwrap();
    let e = DesignAxis::parse(&bytes, "i8.xml", None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "i8.xml:7: <Spiral> at station 1.000 m: radiusEnd 0.001 m is below 1 m"
    );
}

#[test]
fn station_equations_give_design_stations() {
    // A 300 m line north; at internal 1100 the stations jump ahead to 1250.
    let body = "<StaEquation staInternal=\"1100\" staBack=\"1100\" staAhead=\"1250\"/>\n<CoordGeom>\n<Line><Start>0 0</Start><End>300 0</End></Line>\n</CoordGeom>\n<Profile><ProfAlign><PVI>1000 10</PVI><PVI>1100 11</PVI><PVI>1450 14.5</PVI></ProfAlign></Profile>";
    let text = doc("", "1000", body);
    let axis = DesignAxis::parse(text.as_bytes(), "e.xml", None).unwrap();
    assert_eq!(
        (axis.start_chainage(), axis.end_chainage()),
        (1000.0, 1450.0)
    );
    for (x, design) in [
        (50.0, 1050.0),
        (99.0, 1099.0),
        (150.0, 1300.0),
        (280.0, 1430.0),
    ] {
        let z = if design <= 1100.0 {
            10.0 + 0.01 * (design - 1000.0)
        } else {
            11.0 + 0.01 * (design - 1100.0)
        };
        let r = axis.project([x, 0.4, z + 0.2]).unwrap();
        assert!((r.chainage - design).abs() < 1e-9, "{x}: {}", r.chainage);
        assert!((r.vdev_m.unwrap() - 0.2).abs() < 1e-9, "{x}");
        assert!((r.hdev_m - 0.4).abs() < 1e-12);
    }
    // Without staInternal, the equation sits where the stations reach staBack.
    let body2 = body.replace("staInternal=\"1100\" ", "");
    let a2 = DesignAxis::parse(doc("", "1000", &body2).as_bytes(), "e.xml", None).unwrap();
    assert_eq!(a2.project([150.0, 0.0, 0.0]).unwrap().chainage, 1300.0);
}

#[test]
fn partial_profiles_and_circcurve_conventions() {
    // Profile from 135.557 m on an alignment from 0: vdev only inside it.
    let body = "<CoordGeom>\n<Line><Start>0 0</Start><End>0 500</End></Line>\n</CoordGeom>\n<Profile><ProfAlign><PVI>135.557 5</PVI><PVI>499 5</PVI></ProfAlign></Profile>";
    let axis = DesignAxis::parse(doc("", "0", body).as_bytes(), "p.xml", None).unwrap();
    assert_eq!(axis.project([0.0, 100.0, 5.0]).unwrap().vdev_m, None);
    assert_eq!(axis.project([0.0, 100.0, 5.0]).unwrap().grad_vdev, None);
    assert!((axis.project([0.0, 200.0, 5.3]).unwrap().vdev_m.unwrap() - 0.3).abs() < 1e-12);
    assert_eq!(axis.project([0.0, 499.5, 5.0]).unwrap().vdev_m, None);
    // A tunnel sag R 5000 m from −3 % to +3 %: the arc length and the tangent-point station
    // difference differ by 45 mm; both are accepted, anything else is refused with both.
    let (g1, g2, r) = (-0.03f64, 0.03f64, 5000.0);
    let arc = r * (g2.atan() - g1.atan());
    let tangent = r * (g2.atan().sin() - g1.atan().sin());
    assert!((arc - tangent) > 0.044 && (arc - tangent) < 0.046);
    let prof = |len: f64| {
        format!("<CoordGeom>\n<Line><Start>0 0</Start><End>0 1000</End></Line>\n</CoordGeom>\n<Profile><ProfAlign><PVI>0 30</PVI><CircCurve radius=\"{r}\" length=\"{len}\">500 15</CircCurve><PVI>1000 30</PVI></ProfAlign></Profile>")
    };
    let lowest = |a: &DesignAxis| a.project([0.0, 500.0, 0.0]).unwrap().vdev_m.unwrap();
    let a = DesignAxis::parse(doc("", "0", &prof(arc)).as_bytes(), "p.xml", None).unwrap();
    let b = DesignAxis::parse(doc("", "0", &prof(tangent)).as_bytes(), "p.xml", None).unwrap();
    // The sag's lowest point: the circle through the centre above (500, 15 + ...).
    let t = r * ((g2.atan() - g1.atan()) / 2.0).tan();
    let depth = (t * t + r * r).sqrt() - r; // PVI to circle along the bisector (vertical here)
    for ax in [&a, &b] {
        assert!((lowest(ax) + 15.0 + depth).abs() < 1e-9, "{}", lowest(ax));
    }
    let e =
        DesignAxis::parse(doc("", "0", &prof(arc + 0.03)).as_bytes(), "p.xml", None).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "p.xml:9: <CircCurve> at station 500.000 m: length {:.3} m is neither its arc length {arc:.3} m nor the station difference of its tangent points {tangent:.3} m (within 10 mm)",
            arc + 0.03
        )
    );
}

#[test]
fn line_numbers_count_cr_cr_lf_as_two_lines() {
    let text = doc(
        "",
        "0",
        "<CoordGeom>\n<Line><Start>0 0</Start><End>x 1</End></Line>\n</CoordGeom>",
    );
    assert!(text.lines().nth(6).unwrap().contains("<End>x"));
    let crcrlf = text.replace('\n', "\r\r\n");
    let e = DesignAxis::parse(crcrlf.as_bytes(), "cr.xml", None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "cr.xml:13: <End>: bad number 'x' for northing"
    );
    let cr = text.replace('\n', "\r");
    let e = DesignAxis::parse(cr.as_bytes(), "cr.xml", None).unwrap_err();
    assert_eq!(
        e.to_string(),
        "cr.xml:7: <End>: bad number 'x' for northing"
    );
    // The point table: a lone CR ends a line; a bad row stops the run.
    let t = "chainage,x,y,z\r0,0,0,0\r\r\n1,1,0,0\r2,2,0,q\r";
    let e = DesignAxis::parse(t.as_bytes(), "t.csv", None).unwrap_err();
    assert_eq!(e.to_string(), "t.csv:5: field 'z': bad number 'q'");
    // A line over 1 MiB stops the run; a long bad field is quoted to 60 characters.
    let long = format!("chainage,x,y,z\n0,0,0,0\n1,1,0,{}\n", "9".repeat(1 << 20));
    let e = DesignAxis::parse(long.as_bytes(), "t.csv", None).unwrap_err();
    assert_eq!(e.to_string(), "t.csv:3: line longer than 1 MiB");
    let bad = format!("chainage,x,y,z\n0,0,0,0\n1,1,0,{}x\n", "7".repeat(100));
    let e = DesignAxis::parse(bad.as_bytes(), "t.csv", None).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!("t.csv:3: field 'z': bad number '{}…'", "7".repeat(60))
    );
    // A bad redundant direction attribute of a LandXML line is an error too.
    let t = doc(
        "",
        "0",
        "<CoordGeom>\n<Line dir=\"12.5g\"><Start>0 0</Start><End>1 1</End></Line>\n</CoordGeom>",
    );
    let e = DesignAxis::parse(t.as_bytes(), "d.xml", None).unwrap_err();
    assert_eq!(e.to_string(), "d.xml:7: <Line>: bad number '12.5g' for dir");
}

#[test]
fn axis_info_for_the_app() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/axis/spirals.xml");
    let bytes = std::fs::read(path).unwrap();
    let opts = AxisOptions {
        alignment: Some("SPIRALS".into()),
        linear_unit: None,
    };
    let info = AxisInfo::read(&bytes, "s.xml", &opts).unwrap();
    assert_eq!(info.alignments, ["OTHER", "SPIRALS"]);
    assert_eq!(
        (info.source, info.name.as_str(), info.unit),
        ("landxml", "SPIRALS", "m")
    );
    assert_eq!(
        (info.start_chainage_m, info.end_chainage_m),
        (1000.0, 1330.0)
    );
    assert_eq!(info.profile_m, Some((1000.0, 1330.0)));
    assert!(info.warnings.is_empty());
    // The OpenRoads file in US survey feet, with its partial profile.
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/real/landxml/openroads_indot_usft.xml"
    );
    let info = AxisInfo::read(
        &std::fs::read(path).unwrap(),
        "o.xml",
        &AxisOptions::default(),
    )
    .unwrap();
    assert_eq!(info.unit, "US ft");
    assert_eq!(info.alignments, ["PR_Twin_Branch_section"]);
    let ft = 1200.0 / 3937.0;
    assert!((info.end_chainage_m - (2103.72056 + 2796.67902532657) * ft).abs() < 1e-6);
    // A wrong name lists the names in the file.
    let opts = AxisOptions {
        alignment: Some("NOPE".into()),
        linear_unit: None,
    };
    let e = AxisInfo::read(&std::fs::read(path).unwrap(), "o.xml", &opts).unwrap_err();
    assert_eq!(
        e.to_string(),
        "o.xml:2: no alignment named 'NOPE' (the file has 'PR_Twin_Branch_section')"
    );
}
