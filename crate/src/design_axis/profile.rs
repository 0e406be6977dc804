//! Vertical profile: PVIs joined by constant grades, with parabolic or circular vertical curves.
//!
//! Grades are dimensionless (dz/dstation). A parabolic curve is centred on its PVI. A circular
//! curve is the circle of the given radius tangent to both grades; its length is the station
//! the radius sign is ignored, the grades decide crest/sag; its length may be the arc length or
//! the station difference of the tangent points (formats.md 1.1: design programs write either),
//! within 10 mm. A profile may cover only part of an alignment ([`Profile::covers`]).

#[allow(unused_imports)]
use crate::fm::Libm;
use thiserror::Error;

/// Tolerance between a given circular-curve length and the one its radius implies, metres.
pub const CIRC_LENGTH_TOLERANCE_M: f64 = 0.01;

/// What is wrong with a vertical curve's parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Error)]
pub enum CurveProblem {
    #[error("ParaCurve length must be a non-negative number")]
    ParaLength,
    #[error("CircCurve radius must be a non-zero number")]
    CircRadius,
    #[error("CircCurve length must be positive")]
    CircLength,
    #[error("CircCurve needs a radius or a length")]
    CircNeither,
}

/// Invalid profile.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ProfileError {
    /// Fewer than two PVIs.
    #[error("the profile needs at least two PVIs, found {0}")]
    TooFewPvis(usize),
    /// A station or elevation is not finite.
    #[error("non-finite station or elevation")]
    NonFinite { index: usize },
    /// Stations must increase.
    #[error("the station does not increase (point {} of the profile)", .index + 1)]
    NotIncreasing { index: usize, station: f64 },
    /// The first and last PVIs cannot carry a vertical curve.
    #[error("a vertical curve at the first or last point of the profile")]
    CurveAtEnd { index: usize },
    /// A curve parameter is invalid.
    #[error("{reason}")]
    BadCurve { index: usize, reason: CurveProblem },
    /// A vertical curve reaches past a neighbouring PVI or into the next curve.
    #[error("the vertical curve reaches past the next point of the profile or into its curve")]
    Overlap { index: usize },
    /// A circular curve's length is neither its arc length nor its tangent-point distance.
    #[error("CircCurve length {given:.4} m is neither its arc length {arc:.4} m nor the station difference of its tangent points {tangent:.4} m (within 10 mm)")]
    LengthMismatch {
        index: usize,
        given: f64,
        arc: f64,
        tangent: f64,
    },
}

/// Vertical curve at a PVI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum VerticalCurve {
    /// Grade break without a curve.
    None,
    /// Parabola of the given length, centred on the PVI.
    Parabola { length: f64 },
    /// Circle tangent to both grades; radius (sign ignored) and/or length (arc length or
    /// tangent-point station difference). With both, the radius is used and the length checked
    /// against both conventions; a length alone is read as the tangent-point difference.
    Circle {
        radius: Option<f64>,
        length: Option<f64>,
    },
}

/// Point of vertical intersection.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pvi {
    /// Station, metres.
    pub station: f64,
    /// Elevation, metres.
    pub elevation: f64,
    /// Curve at this PVI.
    pub curve: VerticalCurve,
}

impl Pvi {
    /// A PVI without a curve.
    pub fn new(station: f64, elevation: f64) -> Self {
        Pvi {
            station,
            elevation,
            curve: VerticalCurve::None,
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum Shape {
    /// z = z0 + g1 (s − bvc) + (g2 − g1)/(2L) (s − bvc)²
    Para {
        z0: f64,
        g1: f64,
        g2: f64,
        length: f64,
    },
    /// Circle with centre (sc, zc), radius r; sag = centre above.
    Circ { sc: f64, zc: f64, r: f64, sag: bool },
}

#[derive(Debug, Clone, Copy, PartialEq)]
struct Curve {
    bvc: f64,
    evc: f64,
    shape: Shape,
}

/// A vertical profile.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    pvis: Vec<Pvi>,
    grades: Vec<f64>,
    curves: Vec<Curve>,
}

impl Profile {
    /// Builds a profile, checking stations, curves and overlaps.
    pub fn new(pvis: Vec<Pvi>) -> Result<Self, ProfileError> {
        let n = pvis.len();
        if n < 2 {
            return Err(ProfileError::TooFewPvis(n));
        }
        for (index, p) in pvis.iter().enumerate() {
            if !(p.station.is_finite() && p.elevation.is_finite()) {
                return Err(ProfileError::NonFinite { index });
            }
            if index > 0 && p.station <= pvis[index - 1].station {
                return Err(ProfileError::NotIncreasing {
                    index,
                    station: p.station,
                });
            }
        }
        let grades: Vec<f64> = pvis
            .windows(2)
            .map(|w| (w[1].elevation - w[0].elevation) / (w[1].station - w[0].station))
            .collect();
        let mut curves = Vec::new();
        let mut spans = vec![(0.0, 0.0); n];
        for (index, p) in pvis.iter().enumerate() {
            let bad = |reason| ProfileError::BadCurve { index, reason };
            if matches!(p.curve, VerticalCurve::None) {
                continue;
            }
            if index == 0 || index == n - 1 {
                return Err(ProfileError::CurveAtEnd { index });
            }
            let (g1, g2) = (grades[index - 1], grades[index]);
            let curve = match p.curve {
                VerticalCurve::None => continue,
                VerticalCurve::Parabola { length } => {
                    if !(length.is_finite() && length >= 0.0) {
                        return Err(bad(CurveProblem::ParaLength));
                    }
                    if length == 0.0 {
                        continue;
                    }
                    let bvc = p.station - 0.5 * length;
                    Curve {
                        bvc,
                        evc: p.station + 0.5 * length,
                        shape: Shape::Para {
                            z0: p.elevation - g1 * 0.5 * length,
                            g1,
                            g2,
                            length,
                        },
                    }
                }
                VerticalCurve::Circle { radius, length } => {
                    let (t1, t2) = (g1.l_atan(), g2.l_atan());
                    let delta = t2 - t1;
                    let r = match (radius, length) {
                        (Some(r), _) => {
                            if !(r.is_finite() && r != 0.0) {
                                return Err(bad(CurveProblem::CircRadius));
                            }
                            r.abs()
                        }
                        (None, Some(l)) => {
                            if !(l.is_finite() && l > 0.0) {
                                return Err(bad(CurveProblem::CircLength));
                            }
                            if delta == 0.0 {
                                continue;
                            }
                            l / (t2.l_sin() - t1.l_sin()).abs()
                        }
                        (None, None) => return Err(bad(CurveProblem::CircNeither)),
                    };
                    if delta == 0.0 {
                        continue;
                    }
                    let tan_len = r * (0.5 * delta.abs()).l_tan();
                    let tangent = tan_len * (t1.l_cos() + t2.l_cos());
                    let arc = r * delta.abs();
                    if let Some(l) = length {
                        let near = |v: f64| (l - v).abs() <= CIRC_LENGTH_TOLERANCE_M;
                        if !(l.is_finite() && (near(tangent) || near(arc))) {
                            return Err(ProfileError::LengthMismatch {
                                index,
                                given: l,
                                arc,
                                tangent,
                            });
                        }
                    }
                    let bvc = p.station - tan_len * t1.l_cos();
                    let z1 = p.elevation - tan_len * t1.l_sin();
                    let sag = delta > 0.0;
                    let (sc, zc) = if sag {
                        (bvc - r * t1.l_sin(), z1 + r * t1.l_cos())
                    } else {
                        (bvc + r * t1.l_sin(), z1 - r * t1.l_cos())
                    };
                    Curve {
                        bvc,
                        evc: p.station + tan_len * t2.l_cos(),
                        shape: Shape::Circ { sc, zc, r, sag },
                    }
                }
            };
            spans[index] = (curve.bvc, curve.evc);
            curves.push((index, curve));
        }
        // No curve may reach past a neighbouring PVI or into the next curve.
        let eps = 1e-9;
        for (k, (index, c)) in curves.iter().enumerate() {
            let prev = pvis[index - 1].station;
            let next = pvis[index + 1].station;
            let prev_end = if k > 0 && curves[k - 1].0 == index - 1 {
                curves[k - 1].1.evc
            } else {
                prev
            };
            if c.bvc < prev_end.max(prev) - eps || c.evc > next + eps {
                return Err(ProfileError::Overlap { index: *index });
            }
        }
        Ok(Profile {
            pvis,
            grades,
            curves: curves.into_iter().map(|c| c.1).collect(),
        })
    }

    /// The PVIs.
    pub fn pvis(&self) -> &[Pvi] {
        &self.pvis
    }

    /// Station of the first PVI.
    pub fn start_station(&self) -> f64 {
        self.pvis[0].station
    }

    /// Station of the last PVI.
    pub fn end_station(&self) -> f64 {
        self.pvis[self.pvis.len() - 1].station
    }

    /// Whether a station lies within the profile (first to last PVI).
    pub fn covers(&self, s: f64) -> bool {
        s >= self.start_station() && s <= self.end_station()
    }

    /// Elevation (m) and grade at a station; beyond the ends the end grades are extended.
    pub fn at(&self, s: f64) -> (f64, f64) {
        let k = self.curves.partition_point(|c| c.bvc <= s);
        if k > 0 {
            let c = &self.curves[k - 1];
            if s <= c.evc {
                return match c.shape {
                    Shape::Para { z0, g1, g2, length } => {
                        let u = s - c.bvc;
                        let a = (g2 - g1) / length;
                        (z0 + g1 * u + 0.5 * a * u * u, g1 + a * u)
                    }
                    Shape::Circ { sc, zc, r, sag } => {
                        let d = s - sc;
                        let root = (r * r - d * d).max(0.0).sqrt();
                        if sag {
                            (zc - root, d / root)
                        } else {
                            (zc + root, -d / root)
                        }
                    }
                };
            }
        }
        let n = self.pvis.len();
        let i = self
            .pvis
            .partition_point(|p| p.station <= s)
            .clamp(1, n - 1)
            - 1;
        let p = &self.pvis[i];
        (
            p.elevation + self.grades[i] * (s - p.station),
            self.grades[i],
        )
    }

    /// Elevation at a station, metres.
    pub fn elevation(&self, s: f64) -> f64 {
        self.at(s).0
    }

    /// Grade (dz/dstation) at a station.
    pub fn grade(&self, s: f64) -> f64 {
        self.at(s).1
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabola_matches_closed_form() {
        let mut p = Pvi::new(2140.0, -13.41);
        p.curve = VerticalCurve::Parabola { length: 100.0 };
        let prof =
            Profile::new(vec![Pvi::new(2000.0, -14.25), p, Pvi::new(2270.0, -14.84)]).unwrap();
        let (g1, g2) = (0.006, -0.011);
        for s in [
            2000.0, 2050.0, 2090.0, 2120.0, 2140.0, 2177.0, 2190.0, 2230.0, 2270.0,
        ] {
            let z = if s < 2090.0 {
                -14.25 + g1 * (s - 2000.0)
            } else if s > 2190.0 {
                -13.41 + g2 * (s - 2140.0)
            } else {
                let u: f64 = s - 2090.0;
                -13.71 + g1 * u + (g2 - g1) / 200.0 * u * u
            };
            assert!((prof.elevation(s) - z).abs() < 1e-12, "{s}");
        }
        assert!((prof.grade(2140.0) - (g1 + g2) / 2.0).abs() < 1e-14);
    }

    /// Circle through offset-line intersection (independent of the tangent-length formulas).
    fn circle_truth(sp: f64, zp: f64, g1: f64, g2: f64, r: f64) -> (f64, f64) {
        let sgn = if g2 > g1 { 1.0 } else { -1.0 };
        let (q1, q2) = ((1.0 + g1 * g1).sqrt(), (1.0 + g2 * g2).sqrt());
        let sc = sp + sgn * r * (q2 - q1) / (g1 - g2);
        (sc, zp + g1 * (sc - sp) + sgn * r * q1)
    }

    #[test]
    fn circular_crest_and_sag_are_tangent_circles() {
        for (z1, radius) in [(53.0, -2500.0), (47.0, 2500.0), (51.0, 800.0)] {
            let (g1, g2) = ((50.0 - 48.0) / 100.0, (z1 - 50.0) / 100.0);
            let mut c = Pvi::new(100.0, 50.0);
            c.curve = VerticalCurve::Circle {
                radius: Some(radius),
                length: None,
            };
            let prof = Profile::new(vec![Pvi::new(0.0, 48.0), c, Pvi::new(200.0, z1)]).unwrap();
            let r: f64 = radius.abs();
            let (sc, zc) = circle_truth(100.0, 50.0, g1, g2, r);
            let t1 = ((sc - 100.0) + g1 * (zc - 50.0)) / (1.0 + g1 * g1) + 100.0;
            let t2 = ((sc - 100.0) + g2 * (zc - 50.0)) / (1.0 + g2 * g2) + 100.0;
            assert!(t1 > 0.0 && t2 < 200.0 && t1 < 100.0 && t2 > 100.0);
            let n = 40;
            for i in 0..=n {
                let s = t1 + (t2 - t1) * i as f64 / n as f64;
                let (z, g) = prof.at(s);
                assert!(
                    ((s - sc).l_hypot(z - zc) - r).abs() < 1e-9,
                    "on the circle at {s}"
                );
                // Tangent to the circle: grade ⟂ radius.
                assert!(((s - sc) + g * (z - zc)).abs() < 1e-9);
                // Crest (g2 < g1) lies below both grade lines, sag above.
                let line = (50.0 + g1 * (s - 100.0)).min(50.0 + g2 * (s - 100.0));
                let line_max = (50.0 + g1 * (s - 100.0)).max(50.0 + g2 * (s - 100.0));
                if g2 < g1 {
                    assert!(z <= line + 1e-12)
                } else {
                    assert!(z >= line_max - 1e-12)
                }
            }
            // Outside the curve: the grade lines.
            assert!((prof.elevation(t1 - 1.0) - (50.0 + g1 * (t1 - 101.0))).abs() < 1e-12);
            assert!((prof.elevation(t2 + 1.0) - (50.0 + g2 * (t2 - 99.0))).abs() < 1e-12);
            // The length given consistently is accepted; a wrong one is refused.
            let mut c2 = c;
            c2.curve = VerticalCurve::Circle {
                radius: Some(radius),
                length: Some(t2 - t1),
            };
            assert!(Profile::new(vec![Pvi::new(0.0, 48.0), c2, Pvi::new(200.0, z1)]).is_ok());
            c2.curve = VerticalCurve::Circle {
                radius: Some(radius),
                length: Some(t2 - t1 + 0.05),
            };
            assert!(matches!(
                Profile::new(vec![Pvi::new(0.0, 48.0), c2, Pvi::new(200.0, z1)]),
                Err(ProfileError::LengthMismatch { index: 1, .. })
            ));
            // Radius from the length alone.
            c2.curve = VerticalCurve::Circle {
                radius: None,
                length: Some(t2 - t1),
            };
            let p2 = Profile::new(vec![Pvi::new(0.0, 48.0), c2, Pvi::new(200.0, z1)]).unwrap();
            assert!((p2.elevation(100.0) - prof.elevation(100.0)).abs() < 1e-9);
        }
    }

    #[test]
    fn invalid_profiles_are_refused() {
        let mut big = Pvi::new(100.0, 50.0);
        big.curve = VerticalCurve::Parabola { length: 250.0 };
        assert_eq!(
            Profile::new(vec![Pvi::new(0.0, 48.0), big, Pvi::new(200.0, 49.0)]),
            Err(ProfileError::Overlap { index: 1 })
        );
        assert_eq!(
            Profile::new(vec![Pvi::new(0.0, 48.0), Pvi::new(0.0, 49.0)]),
            Err(ProfileError::NotIncreasing {
                index: 1,
                station: 0.0
            })
        );
        assert_eq!(
            Profile::new(vec![Pvi::new(0.0, 48.0)]),
            Err(ProfileError::TooFewPvis(1))
        );
        let mut end = Pvi::new(200.0, 49.0);
        end.curve = VerticalCurve::Parabola { length: 10.0 };
        assert_eq!(
            Profile::new(vec![Pvi::new(0.0, 48.0), end]),
            Err(ProfileError::CurveAtEnd { index: 1 })
        );
    }
}
