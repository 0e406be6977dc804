//! What a project editor (the app's Project tab) needs from the core, so that it keeps no rule
//! of its own: the formats.md defaults and starting values ([`defaults`]), every problem of a
//! project with its key path ([`problems`], the same checks as a run), and the derived shield
//! frame with the calibration's geometry warnings ([`frame`], model.md §1).

use super::project::{
    CyclesJson, DesignAxisJson, Project, ProjectJson, TotalStationJson, DEFAULT_TOLERANCE_MM,
    FORMAT,
};
use super::project_check::{check, Problem, ProjectProblem};
use super::{PipelineError, ProjectInvalid, SyntaxError};
use crate::calibration::{baseline_m, geometry_warnings, ShieldFrame};
use crate::messages::Message;
use crate::settings::{CovarianceName, InclinometerSettings, OutlierSettings, StartName};
use crate::single_cycle::{CalibrationJson, PrismJson};
use serde::Serialize;

/// The defaults of the optional sections and the editor's starting values.
#[derive(Debug, Clone, Serialize)]
pub struct Defaults {
    /// A new project: three prisms P1–P3 without coordinates (NaN), the mounting angles 0, every
    /// optional section at its default, isotropic 1 mm.
    pub empty: ProjectJson,
    pub inclinometer: InclinometerSettings,
    pub outliers: OutlierSettings,
    pub cycles: CyclesJson,
    pub tolerance_mm: f64,
    /// `total_station.sigma_mm` when absent.
    pub sigma_mm: f64,
    /// A polar instrument's starting values (1″, 1″, 1 mm + 1.5 ppm, the instrument class of
    /// `shieldpose simulate --polar`), station at the origin.
    pub polar: TotalStationJson,
    /// The paper's settings (Pan & Fan 2018): mean start, eq. 11 covariance, k0 1.5, k1 3.0.
    pub paper_inclinometer: InclinometerSettings,
    pub paper_outliers: OutlierSettings,
}

pub fn defaults() -> Defaults {
    let nan = [f64::NAN; 3];
    let inclinometer = InclinometerSettings::default();
    let empty = ProjectJson {
        format: FORMAT.to_string(),
        name: None,
        calibration: CalibrationJson {
            tail_m: nan,
            head_m: nan,
            prisms: (1..=3)
                .map(|i| PrismJson {
                    name: format!("P{i}"),
                    xyz_m: nan,
                })
                .collect(),
            omega_p_deg: 0.0,
            omega_s_deg: 0.0,
            theta_deg: 0.0,
        },
        steering: None,
        total_station: TotalStationJson {
            sigma_mm: Some(1.0),
            ..TotalStationJson::default()
        },
        inclinometer: inclinometer.clone(),
        cycles: CyclesJson::default(),
        outliers: OutlierSettings::default(),
        design_axis: None,
        model: 2,
        import: None,
    };
    Defaults {
        empty,
        paper_inclinometer: InclinometerSettings {
            start: StartName::Mean,
            covariance: CovarianceName::Paper,
            ..inclinometer.clone()
        },
        inclinometer,
        outliers: OutlierSettings::default(),
        paper_outliers: OutlierSettings::default(),
        cycles: CyclesJson::default(),
        tolerance_mm: DEFAULT_TOLERANCE_MM,
        sigma_mm: 1.0,
        polar: TotalStationJson {
            station_m: Some([0.0; 3]),
            sigma_hz_arcsec: Some(1.0),
            sigma_v_arcsec: Some(1.0),
            sigma_d_mm: Some(1.0),
            sigma_d_ppm: Some(1.5),
            ..TotalStationJson::default()
        },
    }
}

impl Defaults {
    /// `design_axis` with the default tolerance.
    pub fn design_axis(&self) -> DesignAxisJson {
        DesignAxisJson {
            tolerance_mm: Some(self.tolerance_mm),
            linear_unit: None,
        }
    }
}

/// Every problem of a project, as a run would refuse it: the checks with key paths, then what
/// only building the run's project finds (the import mapping, `cycles.order`, the polar
/// precision), as one problem without a key.
pub fn problems(json: &ProjectJson) -> Vec<ProjectProblem> {
    let found = check(json);
    if !found.is_empty() {
        return found;
    }
    match Project::from_json(json.clone()) {
        Ok(_) => Vec::new(),
        Err(PipelineError::InvalidProject(p)) => p,
        Err(PipelineError::Project(reason)) => vec![ProjectProblem {
            key: String::new(),
            problem: Problem::Invalid(reason),
        }],
        // `from_json` gives no other error; kept typed should that change.
        Err(e) => vec![ProjectProblem {
            key: String::new(),
            problem: Problem::Invalid(ProjectInvalid::Pipeline(Box::new(e))),
        }],
    }
}

/// A project file's text: the project with every default filled in, or the syntax problem at
/// its key path (the one at serde's position, `super::key_path_at`).
pub fn parse(text: &str) -> Result<ProjectJson, ProjectProblem> {
    serde_json::from_str(text).map_err(|e| {
        let m = SyntaxError::from_serde(&e, "");
        let key = super::key_path_at(text, m.line, m.column, &m.detail);
        ProjectProblem {
            problem: Problem::Syntax(SyntaxError::from_serde(&e, &key)),
            key,
        }
    })
}

/// A prism in the shield frame.
#[derive(Debug, Clone, Serialize)]
pub struct ShieldPrism {
    pub name: String,
    pub shield_m: [f64; 3],
}

/// A geometry warning with its key path.
#[derive(Debug, Clone, Serialize)]
pub struct FrameWarning {
    pub key: &'static str,
    #[serde(flatten)]
    pub message: Message,
    /// The English text.
    pub text: String,
}

/// The shield frame of the calibration survey (model.md §1).
#[derive(Debug, Clone, Serialize)]
pub struct FrameView {
    pub length_m: f64,
    /// Calibration pitch β = asin(ex_z), degrees.
    pub pitch_deg: f64,
    /// γ0, the axis's azimuth from X (north) towards Y (east), degrees in [0, 360).
    pub azimuth_deg: f64,
    pub prisms: Vec<ShieldPrism>,
    /// The largest prism spacing, m.
    pub baseline_m: f64,
    pub warnings: Vec<FrameWarning>,
}

/// The frame, or `None` where the calibration survey does not define one (non-finite or
/// coincident points, a vertical axis: [`problems`] names them).
pub fn frame(json: &ProjectJson) -> Option<FrameView> {
    let survey = json.calibration.to_calibration().survey;
    let f = ShieldFrame::from_survey(&survey).ok()?;
    let warnings = geometry_warnings(&survey)
        .into_iter()
        .map(|w| {
            let message = w.message();
            FrameWarning {
                key: w.key(),
                text: message.to_string(),
                message,
            }
        })
        .collect();
    Some(FrameView {
        length_m: f.length,
        pitch_deg: f.beta.to_degrees(),
        azimuth_deg: f.gamma0.to_degrees().rem_euclid(360.0),
        prisms: f
            .prisms
            .iter()
            .map(|p| ShieldPrism {
                name: p.name.clone(),
                shield_m: [p.xyz.x, p.xyz.y, p.xyz.z],
            })
            .collect(),
        baseline_m: baseline_m(&survey),
        warnings,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The paper example's calibration (drives/paper_example/project.json).
    fn paper() -> ProjectJson {
        parse(
            r#"{"calibration": {"tail_m": [28176.833, 23355.424, -8.670], "head_m": [28176.806, 23362.304, -8.663],
            "prisms": [{"name": "P1", "xyz_m": [28175.998, 23358.760, -6.178]}, {"name": "P2", "xyz_m": [28176.991, 23354.863, -6.095]},
                       {"name": "P3", "xyz_m": [28177.642, 23358.762, -6.187]}],
            "omega_p_deg": 0.1, "omega_s_deg": 0.1, "theta_deg": 0.1}}"#,
        )
        .unwrap()
    }

    #[test]
    fn empty_project_names_every_missing_coordinate() {
        let keys: Vec<String> = problems(&defaults().empty)
            .into_iter()
            .map(|p| p.key)
            .collect();
        assert_eq!(keys.len(), 15, "{keys:?}");
        assert!(keys.contains(&"calibration.tail_m[0]".to_string()));
        assert!(keys.contains(&"calibration.prisms[2].xyz_m[2]".to_string()));
    }

    #[test]
    fn frame_against_first_principles() {
        let p = paper();
        assert!(problems(&p).is_empty());
        let f = frame(&p).unwrap();
        let (t, h) = (p.calibration.tail_m, p.calibration.head_m);
        let d = [h[0] - t[0], h[1] - t[1], h[2] - t[2]];
        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        assert!((f.length_m - l).abs() < 1e-12);
        assert!((f.pitch_deg - (d[2] / l).asin().to_degrees()).abs() < 1e-9);
        let az = d[1].atan2(d[0]).to_degrees();
        assert!((f.azimuth_deg - if az < 0.0 { az + 360.0 } else { az }).abs() < 1e-9);
        // A prism's shield x is its distance along the axis from the tail.
        for (q, s) in p.calibration.prisms.iter().zip(&f.prisms) {
            let r = [q.xyz_m[0] - t[0], q.xyz_m[1] - t[1], q.xyz_m[2] - t[2]];
            let x = (r[0] * d[0] + r[1] * d[1] + r[2] * d[2]) / l;
            assert!((s.shield_m[0] - x).abs() < 1e-9);
            let n = (r[0] * r[0] + r[1] * r[1] + r[2] * r[2]).sqrt();
            let sn = s.shield_m.iter().map(|v| v * v).sum::<f64>().sqrt();
            assert!((n - sn).abs() < 1e-9);
        }
    }

    #[test]
    fn one_rule_for_the_vertical_axis_and_the_angles() {
        let mut p = paper();
        // a shield axis 1e-10 off the vertical: refused (the app once allowed it)
        p.calibration.head_m = [
            p.calibration.tail_m[0] + 1e-10,
            p.calibration.tail_m[1],
            p.calibration.tail_m[2] + 7.0,
        ];
        let got = problems(&p);
        assert_eq!(got.len(), 1, "{got:?}");
        assert_eq!(got[0].key, "calibration.head_m");
        assert_eq!(got[0].problem, Problem::VerticalShield);
        assert!(frame(&p).is_none());
        let mut p = paper();
        p.calibration.theta_deg = 120.0;
        let got = problems(&p);
        assert_eq!(got[0].key, "calibration.theta_deg");
        assert_eq!(got[0].problem.message().code, "project.out-of-range");
    }

    #[test]
    fn geometry_warnings_from_the_coordinates() {
        let mut p = paper();
        // three prisms on one line 0.5 m long, a shield of 1.5 m
        let t = p.calibration.tail_m;
        p.calibration.head_m = [t[0] + 1.5, t[1], t[2]];
        for (i, q) in p.calibration.prisms.iter_mut().enumerate() {
            q.xyz_m = [t[0] + 0.25 * i as f64, t[1] + 1.0, t[2] + 1.0];
        }
        let codes: Vec<String> = frame(&p)
            .unwrap()
            .warnings
            .into_iter()
            .map(|w| format!("{} {}", w.key, w.text))
            .collect();
        assert_eq!(
            codes,
            [
                "calibration.prisms Prisms nearly collinear (offset/spacing 0): roll is weakly determined.",
                "calibration.prisms Short prism baseline (0.5 m).",
                "calibration.head_m Short tail–head distance (1.5 m).",
            ]
        );
    }
}
