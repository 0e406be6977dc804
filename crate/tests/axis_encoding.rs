//! The design axis as bytes (`design_axis::encoding`, what the app's cold wasm module hands to
//! the hot one): every axis file we have round-trips to an equal axis (`PartialEq`, floats bit
//! for bit) and to the same bytes, projects points to bit-identical deviations, and the
//! design_axis drive solved with the decoded axis gives byte-identical results, whose
//! deviations match the drive's expected output (computed by the drive's author, not by this code).

use shieldpose::design_axis::{encoding, AxisOptions, DesignAxis, LinearUnit};
use shieldpose::pipeline::Pipeline;
use std::path::PathBuf;

fn shared(p: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../shared")
        .join(p)
}

fn read(p: &PathBuf) -> Vec<u8> {
    std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

/// (file, bytes, options) of every axis file of the tests.
fn axis_files() -> Vec<(String, Vec<u8>, AxisOptions)> {
    let mut out = Vec::new();
    for name in ["axis.xml", "axis.csv"] {
        let p = shared("drives/design_axis").join(name);
        out.push((name.to_string(), read(&p), AxisOptions::default()));
    }
    let real = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/real/landxml");
    let mut names: Vec<_> = std::fs::read_dir(&real)
        .expect("real landxml dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "xml"))
        .collect();
    names.sort();
    assert!(names.len() >= 5, "real LandXML fixtures: {names:?}");
    for p in names {
        out.push((p.display().to_string(), read(&p), AxisOptions::default()));
    }
    // a point table in feet (the project's linear unit scales it on reading)
    let p = shared("drives/design_axis/axis.csv");
    let feet = AxisOptions {
        alignment: None,
        linear_unit: Some(LinearUnit::Foot),
    };
    out.push(("axis.csv (ft)".into(), read(&p), feet));
    out
}

fn bits(p: &Option<shieldpose::design_axis::AxisPoint>) -> Vec<u64> {
    match p {
        None => vec![u64::MAX],
        Some(p) => {
            let mut v = vec![p.chainage.to_bits(), p.hdev_m.to_bits()];
            v.push(p.vdev_m.map_or(u64::MAX - 1, f64::to_bits));
            v.extend(p.grad_hdev.iter().map(|x| x.to_bits()));
            v.extend(p.grad_vdev.iter().flatten().map(|x| x.to_bits()));
            v
        }
    }
}

#[test]
fn every_axis_file_round_trips_bit_for_bit() {
    let mut landxml_with_profile = 0;
    for (name, bytes, opts) in axis_files() {
        let axis = DesignAxis::parse_with(&bytes, &name, &opts).unwrap_or_else(|e| panic!("{e}"));
        let enc = encoding::encode(&axis);
        let back = encoding::decode(&enc).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(back, axis, "{name}");
        assert_eq!(encoding::encode(&back), enc, "{name}: bytes again");
        if let DesignAxis::Elements(a) = &axis {
            landxml_with_profile += a.profile.is_some() as usize;
            // the defining data is a small fraction of the file
            assert!(
                enc.len() < bytes.len(),
                "{name}: {} vs {}",
                enc.len(),
                bytes.len()
            );
        }
        // points along the axis, left and right of it and above/below, also beyond its ends
        let (c0, c1) = (axis.start_chainage(), axis.end_chainage());
        for i in 0..=40 {
            let c = c0 - 5.0 + (c1 - c0 + 10.0) * i as f64 / 40.0;
            let (x, y, z, az, _) = axis.evaluate(c);
            let z = if z.is_nan() { 0.0 } else { z };
            for (off, dz) in [(0.0, 0.0), (3.2, -0.4), (-7.5, 1.1)] {
                let p = [x - off * az.sin(), y + off * az.cos(), z + dz];
                assert_eq!(
                    bits(&back.project(p)),
                    bits(&axis.project(p)),
                    "{name} at {c}"
                );
            }
            let (e1, e2) = (axis.evaluate(c), back.evaluate(c));
            let b = |t: (f64, f64, f64, f64, f64)| [t.0, t.1, t.2, t.3, t.4].map(f64::to_bits);
            assert_eq!(b(e1), b(e2), "{name}: evaluate({c})");
        }
    }
    assert!(landxml_with_profile >= 4);
}

fn run(axis: DesignAxis) -> (String, String, String) {
    let d = shared("drives/design_axis");
    let project = String::from_utf8(read(&d.join("project.json"))).expect("utf8");
    let mut p = Pipeline::from_project_json(&project, "ts.csv", "incl.csv").expect("project");
    p.set_design_axis(axis).expect("axis");
    for c in read(&d.join("ts.csv")).chunks(1 << 16) {
        p.push_total_station(c).expect("ts");
    }
    p.end_total_station().expect("end ts");
    for c in read(&d.join("incl.csv")).chunks(1 << 16) {
        p.push_inclinometer(c).expect("incl");
    }
    let out = p.finish().expect("finish");
    (out.results_csv(), out.residuals_csv(), out.stderr_text())
}

#[test]
fn the_design_axis_drive_gives_the_same_deviations_through_the_bytes() {
    let d = shared("drives/design_axis");
    for file in ["axis.xml", "axis.csv"] {
        let axis = DesignAxis::parse(&read(&d.join(file)), file, None).expect("axis");
        let decoded = encoding::decode(&encoding::encode(&axis)).expect("decode");
        let direct = run(axis);
        let through = run(decoded);
        assert_eq!(through, direct, "{file}: byte-identical outputs");
        if file == "axis.csv" {
            continue; // the expected output is the LandXML axis's
        }
        // the deviations against the drive's expected results (its author's computation)
        let expected = String::from_utf8(read(&d.join("expected.csv"))).expect("utf8");
        let table = |t: &str| -> Vec<Vec<String>> {
            t.lines()
                .map(|l| l.split(',').map(str::to_string).collect())
                .collect()
        };
        let (got, want) = (table(&through.0), table(&expected));
        assert_eq!(got.len(), want.len());
        assert_eq!(got[0], want[0], "header");
        let mut compared = 0;
        for name in [
            "chainage_tail_m",
            "hdev_tail_mm",
            "vdev_tail_mm",
            "hdev_head_mm",
            "vdev_head_mm",
        ] {
            let k = got[0].iter().position(|h| h == name).expect(name);
            for (g, w) in got[1..].iter().zip(&want[1..]) {
                if w[k].is_empty() {
                    assert!(g[k].is_empty(), "{name}");
                    continue;
                }
                let (g, w): (f64, f64) = (g[k].parse().expect("num"), w[k].parse().expect("num"));
                assert!(
                    (g - w).abs() <= 1e-6 * w.abs().max(1.0),
                    "{name}: {g} vs {w}"
                );
                compared += 1;
            }
        }
        assert!(compared > 100, "{compared}");
    }
}

/// static/example/axis.spax (the first-start example's axis as the web app's hot module takes
/// it, so that the example needs no cold module) is what the reader makes of static/example/axis.xml
/// with the example project's options (as the cold module's `designAxisGeometry` reads it).
/// `SHIELDPOSE_WRITE_EXAMPLE_AXIS=1` rewrites it.
#[test]
fn the_example_axis_bytes_are_the_readers() {
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../static/example");
    let project = String::from_utf8(read(&root.join("project.json"))).expect("utf8");
    let opts = AxisOptions {
        alignment: None,
        linear_unit: shieldpose::pipeline::linear_unit_of(&project),
    };
    let name = "paper-example-axis.xml";
    let axis = DesignAxis::parse_with(&read(&root.join("axis.xml")), name, &opts).expect("axis");
    let want = encoding::encode(&axis);
    let path = root.join("axis.spax");
    if std::env::var_os("SHIELDPOSE_WRITE_EXAMPLE_AXIS").is_some() {
        std::fs::write(&path, &want).expect("write axis.spax");
    }
    assert!(
        read(&path) == want,
        "{} is stale: run SHIELDPOSE_WRITE_EXAMPLE_AXIS=1 cargo test --test axis_encoding",
        path.display()
    );
    assert_eq!(encoding::decode(&want).expect("decode"), axis);
}
