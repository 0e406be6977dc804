//! Test alignments shared by the design-axis tests.

use shieldpose::design_axis::*;

/// Reverse curves on R = 250 m, a spiral through zero curvature and one between finite radii,
/// with a parabolic and a circular vertical curve.
pub fn tight_axis() -> (Alignment, Profile) {
    let al = AlignmentBuilder::new(500.0, [1000.0, 1000.0], 0.7)
        .line(20.0)
        .spiral(30.0, 0.0, 1.0 / 250.0)
        .arc(120.0, 1.0 / 250.0)
        .spiral(30.0, 1.0 / 250.0, 0.0)
        .spiral(25.0, 0.0, -1.0 / 250.0)
        .arc(90.0, -1.0 / 250.0)
        .spiral(40.0, -1.0 / 250.0, 1.0 / 600.0)
        .line(15.0)
        .build()
        .unwrap();
    let mut para = Pvi::new(600.0, 3.0);
    para.curve = VerticalCurve::Parabola { length: 60.0 };
    let mut circ = Pvi::new(760.0, -1.0);
    circ.curve = VerticalCurve::Circle {
        radius: Some(3000.0),
        length: None,
    };
    let prof = Profile::new(vec![Pvi::new(500.0, 0.0), para, circ, Pvi::new(870.0, 2.0)]).unwrap();
    (al, prof)
}
