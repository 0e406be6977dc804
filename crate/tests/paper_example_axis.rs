//! The app's embedded example (`static/example/`, the shared paper example) has a design axis,
//! `static/example/axis.xml`, written by `examples/paper_example_axis.rs`: the committed file is
//! what the example writes, and the example's solved shield follows it.

#[path = "../examples/paper_example_axis.rs"]
mod paper_example_axis;

use shieldpose::design_axis::DesignAxis;

const STATIC: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../static/example/");
const SHARED: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../shared/drives/paper_example/"
);

fn read(path: &str) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"))
}

#[test]
fn committed_axis_is_what_the_example_writes() {
    assert_eq!(
        read(&format!("{STATIC}axis.xml")),
        paper_example_axis::paper_example_axis_xml(),
        "rerun `cargo run --example paper_example_axis`"
    );
    // The example's other files stay the shared paper example's.
    for f in ["project.json", "ts.csv", "incl.csv"] {
        assert_eq!(
            read(&format!("{STATIC}{f}")),
            read(&format!("{SHARED}{f}")),
            "{f}"
        );
    }
}

/// (tail, head) xyz of every solved cycle of a results-like CSV.
fn points(text: &str) -> Vec<(String, [f64; 3], [f64; 3])> {
    let mut r = csv::Reader::from_reader(text.as_bytes());
    let head: Vec<String> = r.headers().unwrap().iter().map(String::from).collect();
    let col = |n: &str| {
        head.iter()
            .position(|h| h == n)
            .unwrap_or_else(|| panic!("no column {n}"))
    };
    let (tx, hx) = (col("tail_x"), col("head_x"));
    r.records()
        .map(|x| x.unwrap())
        .filter(|x| !x[tx].is_empty())
        .map(|x| {
            let p = |o: usize| -> [f64; 3] { std::array::from_fn(|i| x[o + i].parse().unwrap()) };
            (x[1].to_string(), p(tx), p(hx))
        })
        .collect()
}

#[test]
fn paper_example_shield_follows_the_axis() {
    let path = format!("{STATIC}axis.xml");
    let axis = DesignAxis::parse(read(&path).as_bytes(), &path, None).expect("axis.xml parses");
    assert!((axis.start_chainage() - 1000.0).abs() < 1e-9);
    for (file, n) in [("expected.csv", 60), ("truth.csv", 60)] {
        let pts = points(&read(&format!("{SHARED}{file}")));
        assert_eq!(pts.len(), n, "{file}");
        let (mut hmax, mut vmax, mut c0, mut c1) =
            (0.0f64, 0.0f64, f64::INFINITY, f64::NEG_INFINITY);
        for (cycle, tail, head) in &pts {
            for (w, p) in [("tail", tail), ("head", head)] {
                let a = axis
                    .project(*p)
                    .unwrap_or_else(|| panic!("{file} cycle {cycle}: {w} outside the axis"));
                assert!(
                    a.hdev_m.abs() < 0.060 && a.vdev_m.is_some_and(|v| v.abs() < 0.060),
                    "{file} cycle {cycle} {w}: {a:?}"
                );
                hmax = hmax.max(a.hdev_m.abs());
                vmax = vmax.max(a.vdev_m.map_or(f64::INFINITY, f64::abs));
                c0 = c0.min(a.chainage);
                c1 = c1.max(a.chainage);
            }
        }
        eprintln!(
            "{file}: chainage {c0:.3}-{c1:.3}, max |hdev| {:.1} mm, max |vdev| {:.1} mm",
            hmax * 1e3,
            vmax * 1e3
        );
        // Well inside the axis, and the design is a fit: both deviations within about ±30 mm.
        assert!(c0 > axis.start_chainage() + 15.0 && c1 < axis.end_chainage() - 15.0);
        assert!(hmax < 0.030 && vmax < 0.035, "{hmax} {vmax}");
    }
}
