//! The calibration survey: the shield frame from tail, head and prisms (paper §1.1, model.md §1).
//!
//! `ex = unit(H - T)`, `h = unit(ex_x, ex_y, 0)`, `ey = (-h_y, h_x, 0)`, `ez = ex × ey`;
//! `E = [ex ey ez] = Rz(gamma0) Ry(-beta)` with `beta = asin(ex_z)`. A prism's shield coordinates
//! are `p = Eᵀ (P - T)`; the head is `(L, 0, 0)`.

use crate::error::CoreError;
#[allow(unused_imports)]
use crate::fm::Libm;
use nalgebra::{Matrix3, Vector3};

/// A named point in some frame, metres.
#[derive(Debug, Clone, PartialEq)]
pub struct NamedPoint {
    pub name: String,
    pub xyz: Vector3<f64>,
}

/// The calibration survey, in project coordinates.
#[derive(Debug, Clone, PartialEq)]
pub struct Survey {
    pub tail: Vector3<f64>,
    pub head: Vector3<f64>,
    pub prisms: Vec<NamedPoint>,
}

/// The shield frame derived from the survey.
#[derive(Debug, Clone, PartialEq)]
pub struct ShieldFrame {
    /// `E = [ex ey ez]`, shield -> project at calibration.
    pub e: Matrix3<f64>,
    /// Calibration pitch `beta`, radians.
    pub beta: f64,
    /// Calibration azimuth `gamma0`, radians in `(-π, π]`.
    pub gamma0: f64,
    /// Shield length `L = |H - T|`, metres.
    pub length: f64,
    /// Prisms in shield coordinates `p = Eᵀ (P - T)`.
    pub prisms: Vec<NamedPoint>,
}

/// Below this distance (m) two prisms count as coincident; below this (m) a shield is zero-length.
const MIN_SEPARATION_M: f64 = 1e-6;

impl ShieldFrame {
    /// Derives the shield frame. Errors on non-finite input, a zero-length or vertical shield,
    /// duplicate prism names and coincident prisms.
    pub fn from_survey(survey: &Survey) -> Result<Self, CoreError> {
        check_finite(&survey.tail, "calibration tail")?;
        check_finite(&survey.head, "calibration head")?;
        for p in &survey.prisms {
            check_finite(&p.xyz, &format!("calibration prism {}", p.name))?;
        }
        let d = survey.head - survey.tail;
        let length = d.norm();
        if length < MIN_SEPARATION_M {
            return Err(CoreError::ZeroLengthShield);
        }
        let ex = d / length;
        let hn = ex.x.l_hypot(ex.y);
        if hn < 1e-9 {
            return Err(CoreError::VerticalShield);
        }
        let h = Vector3::new(ex.x / hn, ex.y / hn, 0.0);
        let ey = Vector3::new(-h.y, h.x, 0.0);
        let ez = ex.cross(&ey);
        let e = Matrix3::from_columns(&[ex, ey, ez]);
        let beta = ex.z.clamp(-1.0, 1.0).l_asin();
        let gamma0 = h.y.l_atan2(h.x);
        for (i, a) in survey.prisms.iter().enumerate() {
            for b in &survey.prisms[..i] {
                if a.name == b.name {
                    return Err(CoreError::DuplicatePrism(a.name.clone()));
                }
                if (a.xyz - b.xyz).norm() < MIN_SEPARATION_M {
                    return Err(CoreError::CoincidentPrisms(b.name.clone(), a.name.clone()));
                }
            }
        }
        let prisms = survey
            .prisms
            .iter()
            .map(|p| NamedPoint {
                name: p.name.clone(),
                xyz: e.transpose() * (p.xyz - survey.tail),
            })
            .collect();
        Ok(ShieldFrame {
            e,
            beta,
            gamma0,
            length,
            prisms,
        })
    }

    /// Index of a prism by name.
    pub fn prism_index(&self, name: &str) -> Option<usize> {
        self.prisms.iter().position(|p| p.name == name)
    }
}

/// What makes a calibration survey weak though usable (shown with the derived frame).
#[derive(Debug, Clone, PartialEq)]
pub enum GeometryWarning {
    /// Two prisms only: a cycle without inclinometer cannot be solved (model.md §2).
    TwoPrisms,
    /// The prisms lie nearly on a line: the largest distance of a prism from the line through
    /// the farthest pair over that pair's distance is below [`COLLINEAR_RATIO`].
    Collinear { ratio: f64 },
    /// The largest prism spacing is below [`SHORT_BASELINE_M`].
    ShortBaseline { baseline_m: f64 },
    /// Tail and head closer than [`SHORT_SHIELD_M`].
    ShortShield { length_m: f64 },
}

/// Below this offset/spacing ratio the prisms count as nearly collinear.
pub const COLLINEAR_RATIO: f64 = 0.1;
/// A prism baseline shorter than this (m) is weak.
pub const SHORT_BASELINE_M: f64 = 1.0;
/// A tail–head distance shorter than this (m) is weak.
pub const SHORT_SHIELD_M: f64 = 2.0;

impl GeometryWarning {
    /// The key path of the project file it is about.
    pub fn key(&self) -> &'static str {
        match self {
            GeometryWarning::ShortShield { .. } => "calibration.head_m",
            _ => "calibration.prisms",
        }
    }

    /// The typed message; the figures are rounded to the millimetre (or 0.001) shown.
    pub fn message(&self) -> crate::messages::Message {
        use crate::messages::Message;
        let r3 = |v: f64| (v * 1e3).round() / 1e3;
        match self {
            GeometryWarning::TwoPrisms => Message::new("calibration.two-prisms"),
            GeometryWarning::Collinear { ratio } => {
                Message::new("calibration.collinear").with("ratio", r3(*ratio))
            }
            GeometryWarning::ShortBaseline { baseline_m } => {
                Message::new("calibration.short-baseline").with("baseline", r3(*baseline_m))
            }
            GeometryWarning::ShortShield { length_m } => {
                Message::new("calibration.short-shield").with("length", r3(*length_m))
            }
        }
    }
}

/// The largest prism spacing of a survey, m.
pub fn baseline_m(survey: &Survey) -> f64 {
    let p = &survey.prisms;
    let mut b: f64 = 0.0;
    for (i, a) in p.iter().enumerate() {
        for c in &p[i + 1..] {
            b = b.max((a.xyz - c.xyz).norm());
        }
    }
    b
}

/// The weaknesses of a survey whose frame could be derived.
pub fn geometry_warnings(survey: &Survey) -> Vec<GeometryWarning> {
    let p = &survey.prisms;
    let mut out = Vec::new();
    if p.len() == 2 {
        out.push(GeometryWarning::TwoPrisms);
    }
    if p.len() >= 3 {
        // the farthest pair (the last of equal distances, as the app showed it) ...
        let (mut ia, mut ib, mut best) = (0, 1, -1.0);
        for i in 0..p.len() {
            for j in i + 1..p.len() {
                let d = (p[i].xyz - p[j].xyz).norm();
                if d >= best {
                    (ia, ib, best) = (i, j, d);
                }
            }
        }
        // ... and every prism's distance from the line through it
        let (a, u) = (p[ia].xyz, p[ib].xyz - p[ia].xyz);
        let un = u.norm();
        let off = p
            .iter()
            .map(|q| {
                if un > 0.0 {
                    u.cross(&(q.xyz - a)).norm() / un
                } else {
                    0.0
                }
            })
            .fold(0.0, f64::max);
        let ratio = if un > 0.0 { off / un } else { 0.0 };
        if ratio < COLLINEAR_RATIO {
            out.push(GeometryWarning::Collinear { ratio });
        }
    }
    let b = baseline_m(survey);
    if b < SHORT_BASELINE_M {
        out.push(GeometryWarning::ShortBaseline { baseline_m: b });
    }
    let length = (survey.head - survey.tail).norm();
    if length < SHORT_SHIELD_M {
        out.push(GeometryWarning::ShortShield { length_m: length });
    }
    out
}

pub(crate) fn check_finite(v: &Vector3<f64>, what: &str) -> Result<(), CoreError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(CoreError::NonFinite(what.to_string()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rotation::{ry, rz};

    fn survey(tail: [f64; 3], head: [f64; 3]) -> Survey {
        Survey {
            tail: Vector3::from(tail),
            head: Vector3::from(head),
            prisms: vec![NamedPoint {
                name: "P1".into(),
                xyz: Vector3::new(1.0, 2.0, 3.0),
            }],
        }
    }

    #[test]
    fn frame_is_rz_ry() {
        let f = ShieldFrame::from_survey(&survey([0.0, 0.0, 0.0], [-3.0, -4.0, 0.2])).unwrap();
        let e = rz(f.gamma0) * ry(-f.beta);
        assert!((e - f.e).amax() < 1e-15);
        assert!((f.e.determinant() - 1.0).abs() < 1e-14);
    }

    #[test]
    fn zero_length_and_vertical_are_errors() {
        assert_eq!(
            ShieldFrame::from_survey(&survey([1.0, 1.0, 1.0], [1.0, 1.0, 1.0])),
            Err(CoreError::ZeroLengthShield)
        );
        assert_eq!(
            ShieldFrame::from_survey(&survey([1.0, 1.0, 1.0], [1.0, 1.0, 5.0])),
            Err(CoreError::VerticalShield)
        );
        assert!(matches!(
            ShieldFrame::from_survey(&survey([f64::NAN, 1.0, 1.0], [1.0, 1.0, 5.0])),
            Err(CoreError::NonFinite(_))
        ));
    }

    #[test]
    fn coincident_and_duplicate_prisms_are_errors() {
        let mut s = survey([0.0, 0.0, 0.0], [5.0, 0.0, 0.0]);
        s.prisms.push(NamedPoint {
            name: "P2".into(),
            xyz: Vector3::new(1.0, 2.0, 3.0),
        });
        assert!(matches!(
            ShieldFrame::from_survey(&s),
            Err(CoreError::CoincidentPrisms(..))
        ));
        s.prisms[1] = NamedPoint {
            name: "P1".into(),
            xyz: Vector3::new(1.0, 2.5, 3.0),
        };
        assert!(matches!(
            ShieldFrame::from_survey(&s),
            Err(CoreError::DuplicatePrism(..))
        ));
    }
}
