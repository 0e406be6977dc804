//! Writes the design axis of the app's embedded example (the paper example drive,
//! `static/example/`): `static/example/axis.xml`, LandXML 1.2 by the library's writer. Run with
//! `cargo run --example paper_example_axis [-- OUT.xml]` (default: the repository's
//! `static/example/axis.xml`); `tests/paper_example_axis.rs` checks that the committed file is
//! what this writes and that the example's shield follows the axis.
//!
//! The design: station 1000 at (X, Y) = (28176.989, 23336.999), azimuth 90.4799°, a 15 m line
//! and a 50 m arc of R 1600 m to the left; a constant grade of +0.94 % (pitch 0.54°) from
//! −8.823 m at station 1000 to −8.212 m at station 1065. The drive's tail runs from station
//! ≈ 1020.4 to ≈ 1024.9 and its head to ≈ 1031.7, on the arc, within ≈ ±20 mm in plan and
//! ≈ ±30 mm in height of the axis.

use shieldpose::design_axis::{AlignmentBuilder, LandXmlAxis, LandXmlMeta, Profile, Pvi};

pub const NAME: &str = "PAPER-EXAMPLE-AXIS";
pub const STA_START: f64 = 1000.0;
pub const START_XY: [f64; 2] = [28176.989, 23336.999];
pub const AZIMUTH_DEG: f64 = 90.4799;
pub const LINE_M: f64 = 15.0;
pub const ARC_M: f64 = 50.0;
pub const RADIUS_M: f64 = 1600.0;
pub const Z_START: f64 = -8.823;
pub const Z_END: f64 = -8.212;

/// The axis: line, then an arc to the left; one constant grade.
pub fn paper_example_axis() -> LandXmlAxis {
    let alignment = AlignmentBuilder::new(STA_START, START_XY, AZIMUTH_DEG.to_radians())
        .line(LINE_M)
        .arc(ARC_M, -1.0 / RADIUS_M)
        .build()
        .expect("alignment");
    let end = STA_START + LINE_M + ARC_M;
    let profile =
        Profile::new(vec![Pvi::new(STA_START, Z_START), Pvi::new(end, Z_END)]).expect("profile");
    LandXmlAxis::new(NAME, alignment, Some(profile))
}

/// The file's text.
pub fn paper_example_axis_xml() -> String {
    paper_example_axis().to_landxml(&LandXmlMeta {
        date: "2025-09-16".into(),
        time: "07:45:00".into(),
        project: "ShieldPose paper example".into(),
        desc: "Design tunnel axis of the paper example drive: line, arc R1600 left, grade +0.94 %"
            .into(),
        application: "ShieldPose example data".into(),
    })
}

#[allow(dead_code)]
fn main() {
    let out = std::env::args().nth(1).unwrap_or_else(|| {
        concat!(env!("CARGO_MANIFEST_DIR"), "/../static/example/axis.xml").to_string()
    });
    let xml = paper_example_axis_xml();
    if let Err(e) = std::fs::write(&out, &xml) {
        eprintln!("{out}: {e}");
        std::process::exit(2);
    }
    let a = paper_example_axis();
    eprintln!(
        "{out}: {} stations {}-{}",
        NAME,
        a.alignment.start_station(),
        a.alignment.end_station()
    );
}
