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
