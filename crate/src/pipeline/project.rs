//! The project file `shieldpose-project/1` (formats.md "Project file"): everything but
//! `calibration` optional with the formats.md defaults, unknown keys an error.

use super::error::PipelineError;
use super::import::{ImportJson, LogImportJson, LogKind, LogMapping};
use super::project_invalid::ProjectInvalid;
use super::project_syntax::SyntaxError;
use super::rows::PolarReading;
use super::segment::SplitRule;
use crate::cycle::{CycleOptions, Setup};
use crate::design_axis::LinearUnit;
use crate::inclinometer::Model;
use crate::polar::PolarSetup;
use crate::prism_covariance::PrismPrecision;
use crate::settings::{cycle_options, InclinometerSettings, OutlierSettings};
use crate::single_cycle::CalibrationJson;
use crate::steering::SteeringParams;
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

pub const FORMAT: &str = "shieldpose-project/1";

/// The alarm tolerance when the project has no `design_axis.tolerance_mm` (formats.md gives no
/// default; 50 mm is the value of its example).
pub const DEFAULT_TOLERANCE_MM: f64 = 50.0;

/// The project file as written.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProjectJson {
    #[serde(default = "default_format")]
    pub format: String,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
    pub calibration: CalibrationJson,
    /// `steering` (formats.md 1.1): prognosis and correction curve settings.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub steering: Option<SteeringJson>,
    #[serde(default)]
    pub total_station: TotalStationJson,
    #[serde(default)]
    pub inclinometer: InclinometerSettings,
    #[serde(default)]
    pub cycles: CyclesJson,
    #[serde(default)]
    pub outliers: OutlierSettings,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub design_axis: Option<DesignAxisJson>,
    #[serde(default = "default_model")]
    pub model: u8,
    /// How the logs are read (formats.md "Import mapping").
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub import: Option<ImportJson>,
}

fn default_format() -> String {
    FORMAT.to_string()
}

fn default_model() -> u8 {
    2
}

/// `total_station`: isotropic `{"sigma_mm"}` (default 1 mm) or polar
/// `{"station_m", "sigma_hz_arcsec", "sigma_v_arcsec", "sigma_d_mm", "sigma_d_ppm"}`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TotalStationJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_mm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub station_m: Option<[f64; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_hz_arcsec: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_v_arcsec: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_d_mm: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sigma_d_ppm: Option<f64>,
    /// Polar observations: grid azimuth of the Hz zero, degrees (required with `hz`, `v`, `sd`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub orientation_deg: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instrument_height_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub target_height_m: Option<f64>,
    /// `null`: no curvature and refraction term; absent: 0.13.
    #[serde(
        default,
        deserialize_with = "some_option",
        skip_serializing_if = "Option::is_none"
    )]
    pub refraction_k: Option<Option<f64>>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub scale_factor: Option<f64>,
}

/// A present key (`null` included) is `Some`.
fn some_option<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Option<f64>>, D::Error> {
    Option::<f64>::deserialize(d).map(Some)
}

/// `total_station.refraction_k` when not given.
pub const DEFAULT_REFRACTION_K: f64 = 0.13;

/// `cycles`: segmentation gap and window margin, seconds; **(1.1)** the measuring order
/// (`order`, prism names) and the split rule (`split`) of logs without a `cycle` column
/// (formats.md "Observation cycles").
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct CyclesJson {
    pub max_gap_s: f64,
    pub margin_s: f64,
    /// Prism names (`null`: none); serde's own errors, at the element (`cycles.order[1]`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub order: Option<Vec<String>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub split: Option<CycleSplit>,
}

impl Default for CyclesJson {
    fn default() -> Self {
        CyclesJson {
            max_gap_s: 120.0,
            margin_s: 0.0,
            order: None,
            split: None,
        }
    }
}

/// `cycles.split`: `"order"` (default: the measuring order) or `"repeat"` (version 1's rule: a
/// new cycle where a point repeats or at a gap). serde's own errors (an unknown variant, a value
/// of another type), typed like every project key's (`serde_text.rs`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CycleSplit {
    #[default]
    Order,
    Repeat,
}

/// A string only (serde's derive would call a number "expected value", a syntax error's words).
impl<'de> Deserialize<'de> for CycleSplit {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Split;
        impl serde::de::Visitor<'_> for Split {
            type Value = CycleSplit;
            fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str("\"order\" or \"repeat\"")
            }
            fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<CycleSplit, E> {
                match v {
                    "order" => Ok(CycleSplit::Order),
                    "repeat" => Ok(CycleSplit::Repeat),
                    _ => Err(E::unknown_variant(v, &["order", "repeat"])),
                }
            }
        }
        d.deserialize_str(Split)
    }
}

/// `design_axis`: the alarm tolerance and (1.1) the axis file's linear unit.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DesignAxisJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub tolerance_mm: Option<f64>,
    /// `"m"`, `"ft"` or `"usft"`: overrides the LandXML file's unit, gives the point table's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear_unit: Option<String>,
}

/// `design_axis.linear_unit` of a project file's text, without checking the rest (the CLI reads
/// the axis before the project is checked; an invalid project is reported by the pipeline).
pub fn linear_unit_of(project_json: &str) -> Option<LinearUnit> {
    let v: serde_json::Value = serde_json::from_str(project_json).ok()?;
    LinearUnit::from_project(v.get("design_axis")?.get("linear_unit")?.as_str()?)
}

/// `steering`: ring length, rings ahead, the steering limits (`docs/steering.md`). Counts are
/// read as numbers so that a non-integer is reported with its key path.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SteeringJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ring_length_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub ahead_rings: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub min_radius_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_mm_per_m: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rejoin_rings: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub trend_cycles: Option<f64>,
}

/// A `steering` key's rule: (key, value, admissible, what is expected).
type SteeringRule = (&'static str, Option<f64>, fn(f64) -> bool, &'static str);

impl SteeringJson {
    /// The rules of the keys: (key, value, admissible, what is expected). Ring length in
    /// (0, 10] m, ring counts integers in 1..=1000 (the trend window 2..=1000), the limits > 0
    /// (a min radius ≥ 1 m, like a design radius).
    fn rules(&self) -> [SteeringRule; 6] {
        let count: fn(f64) -> bool = |v| v.fract() == 0.0 && (1.0..=1000.0).contains(&v);
        [
            (
                "ring_length_m",
                self.ring_length_m,
                |v| v > 0.0 && v <= 10.0,
                "> 0 and <= 10",
            ),
            (
                "ahead_rings",
                self.ahead_rings,
                count,
                "an integer from 1 to 1000",
            ),
            (
                "min_radius_m",
                self.min_radius_m,
                |v| v >= 1.0 && v.is_finite(),
                ">= 1",
            ),
            (
                "max_mm_per_m",
                self.max_mm_per_m,
                |v| v > 0.0 && v <= 1000.0,
                "> 0 and <= 1000",
            ),
            (
                "rejoin_rings",
                self.rejoin_rings,
                count,
                "an integer from 1 to 1000",
            ),
            (
                "trend_cycles",
                self.trend_cycles,
                |v| v.fract() == 0.0 && (2.0..=1000.0).contains(&v),
                "an integer from 2 to 1000",
            ),
        ]
    }

    /// The values out of range: (key path, value, what is expected), for the project check.
    pub fn problems(&self) -> Vec<(String, f64, &'static str)> {
        self.rules()
            .into_iter()
            .filter_map(|(key, v, ok, want)| {
                v.filter(|&v| !ok(v))
                    .map(|v| (format!("steering.{key}"), v, want))
            })
            .collect()
    }

    /// The checked settings, defaults for the keys not given (the first problem, if any, is
    /// an error naming its key).
    pub fn params(&self) -> Result<SteeringParams, PipelineError> {
        if let Some((key, v, want)) = self.problems().into_iter().next() {
            return Err(invalid(ProjectInvalid::Steering {
                key,
                value: v,
                expected: want,
            }));
        }
        let d = SteeringParams::default();
        let ahead_rings = self.ahead_rings.map_or(d.ahead_rings, |v| v as u32);
        Ok(SteeringParams {
            ring_length_m: self.ring_length_m.unwrap_or(d.ring_length_m),
            ahead_rings,
            min_radius_m: self.min_radius_m,
            max_mm_per_m: self.max_mm_per_m,
            rejoin_rings: self.rejoin_rings.map_or(ahead_rings, |v| v as u32),
            trend_cycles: self.trend_cycles.map(|v| v as u32),
        })
    }
}

/// A checked project, ready for the pipeline.
#[derive(Debug, Clone)]
pub struct Project {
    pub json: ProjectJson,
    /// The checked `steering` settings (defaults when absent).
    pub steering: SteeringParams,
    pub setup: Setup,
    pub options: CycleOptions,
    pub precision: PrismPrecision,
    /// The project's instrument position (polar), used for rows without `station_*`.
    pub station: Option<Vector3<f64>>,
    pub max_gap_ns: i64,
    pub margin_ns: i64,
    /// The logs' mappings (defaults without `import`).
    pub ts_map: LogMapping,
    pub incl_map: LogMapping,
    /// The reduction of a polar total-station log (`hz`, `v`, `sd` mapped).
    pub polar: Option<PolarReading>,
    /// How rows without a `cycle` column are split (`cycles.order`, `cycles.split`).
    pub split_rule: SplitRule,
}

fn invalid(reason: ProjectInvalid) -> PipelineError {
    PipelineError::Project(reason)
}

fn seconds_ns(what: &str, s: f64, min_exclusive: bool) -> Result<i64, PipelineError> {
    let ok = s.is_finite() && if min_exclusive { s > 0.0 } else { s >= 0.0 } && s < 9.0e9;
    if !ok {
        return Err(invalid(ProjectInvalid::MustBe {
            key: what.to_string(),
            value: s,
            expected: if min_exclusive { "> 0" } else { ">= 0" },
        }));
    }
    Ok((s * 1e9).round() as i64)
}

impl TotalStationJson {
    fn precision(&self) -> Result<PrismPrecision, PipelineError> {
        let polar = [
            self.sigma_hz_arcsec,
            self.sigma_v_arcsec,
            self.sigma_d_mm,
            self.sigma_d_ppm,
        ];
        let any_polar = polar.iter().any(Option::is_some) || self.station_m.is_some();
        let positive = |what: &str, v: f64| {
            if v.is_finite() && v > 0.0 {
                Ok(v)
            } else {
                Err(invalid(ProjectInvalid::MustBe {
                    key: format!("total_station.{what}"),
                    value: v,
                    expected: "> 0",
                }))
            }
        };
        match (self.sigma_mm, any_polar) {
            (Some(_), true) => Err(invalid(ProjectInvalid::BothPrecisions)),
            (s, false) => Ok(PrismPrecision::Isotropic {
                sigma_m: positive("sigma_mm", s.unwrap_or(1.0))? * 1e-3,
            }),
            (None, true) => {
                let need = |key: &'static str, v: Option<f64>| {
                    v.ok_or_else(|| invalid(ProjectInvalid::PolarNeeds { key }))
                };
                let ppm = self.sigma_d_ppm.unwrap_or(0.0);
                if !(ppm.is_finite() && ppm >= 0.0) {
                    return Err(invalid(ProjectInvalid::MustBe {
                        key: "total_station.sigma_d_ppm".into(),
                        value: ppm,
                        expected: ">= 0",
                    }));
                }
                Ok(PrismPrecision::Polar {
                    sigma_hz_arcsec: positive(
                        "sigma_hz_arcsec",
                        need("sigma_hz_arcsec", self.sigma_hz_arcsec)?,
                    )?,
                    sigma_v_arcsec: positive(
                        "sigma_v_arcsec",
                        need("sigma_v_arcsec", self.sigma_v_arcsec)?,
                    )?,
                    sigma_d_mm: positive("sigma_d_mm", need("sigma_d_mm", self.sigma_d_mm)?)?,
                    sigma_d_ppm: ppm,
                })
            }
        }
    }
}

/// `cycles.order` and `cycles.split` as a [`SplitRule`]: the names must be distinct prisms of
/// the calibration.
fn split_rule(c: &CyclesJson, setup: &Setup) -> Result<SplitRule, PipelineError> {
    let Some(names) = &c.order else {
        return Ok(match c.split.unwrap_or_default() {
            CycleSplit::Order => SplitRule::Learned,
            CycleSplit::Repeat => SplitRule::Repeat,
        });
    };
    let mut order = Vec::with_capacity(names.len());
    for (i, name) in names.iter().enumerate() {
        let Some(k) = setup.frame.prism_index(name) else {
            let prisms = setup.frame.prisms.iter().map(|p| p.name.clone()).collect();
            return Err(invalid(ProjectInvalid::NotAPrism {
                index: i,
                name: name.clone(),
                prisms,
            }));
        };
        if order.contains(&k) {
            return Err(invalid(ProjectInvalid::ListedTwice {
                index: i,
                name: name.clone(),
            }));
        }
        order.push(k);
    }
    Ok(match c.split.unwrap_or_default() {
        CycleSplit::Order => SplitRule::Given(order),
        CycleSplit::Repeat => SplitRule::Repeat,
    })
}

/// The project file's JSON, a syntax error or unknown key with its key path (natively, through
/// `serde_path_to_error`). The wasm build leaves the key path out: its per-field monomorphisation
/// is 59 KB of the app's wasm (docs/performance.md "Wasm size"), and serde_json's message still
/// names the field and its line and column.
#[cfg(not(target_arch = "wasm32"))]
fn parse_json(text: &str) -> Result<ProjectJson, PipelineError> {
    let mut de = serde_json::Deserializer::from_str(text);
    serde_path_to_error::deserialize(&mut de).map_err(|e| {
        let key = e.path().to_string();
        let key = if key == "." { String::new() } else { key };
        // A value's own check may already name its key.
        let message = SyntaxError::from_serde(e.inner(), &key);
        PipelineError::ProjectSyntax { key, message }
    })
}

/// The key path here is the one at serde's position in the text (`pipeline::key_path_at`).
#[cfg(target_arch = "wasm32")]
fn parse_json(text: &str) -> Result<ProjectJson, PipelineError> {
    serde_json::from_str(text).map_err(|e| {
        let m = SyntaxError::from_serde(&e, "");
        let key = super::key_path_at(text, m.line, m.column, &m.detail);
        let message = SyntaxError::from_serde(&e, &key);
        PipelineError::ProjectSyntax { key, message }
    })
}

impl Project {
    /// Parses and checks a project file.
    pub fn parse(text: &str) -> Result<Project, PipelineError> {
        Project::from_json(parse_json(text)?)
    }

    pub fn from_json(json: ProjectJson) -> Result<Project, PipelineError> {
        let problems = super::project_check::check(&json);
        if !problems.is_empty() {
            return Err(PipelineError::InvalidProject(problems));
        }
        let steering = json
            .steering
            .as_ref()
            .map_or(Ok(SteeringParams::default()), SteeringJson::params)?;
        let model = Model::from_number(json.model)
            .ok_or_else(|| invalid(ProjectInvalid::Model(json.model)))?;
        let setup = Setup::new(&json.calibration.to_calibration(), model)
            .map_err(|e| invalid(ProjectInvalid::Calibration(e)))?;
        let options = cycle_options(&json.inclinometer, &json.outliers)
            .map_err(|e| invalid(ProjectInvalid::Options(e)))?;
        let precision = json.total_station.precision()?;
        // Finite station and a positive tolerance: checked by `project_check::check` above.
        let station = json.total_station.station_m.map(Vector3::from);
        let max_gap_ns = seconds_ns("cycles.max_gap_s", json.cycles.max_gap_s, true)?;
        let margin_ns = seconds_ns("cycles.margin_s", json.cycles.margin_s, false)?;
        // `format`, `model`, the frame, `inclinometer.range_deg`, the mappings and the polar
        // keys: `project_check::check`.
        let (ts_map, incl_map, polar) = mappings(&json, station)?;
        let split_rule = split_rule(&json.cycles, &setup)?;
        Ok(Project {
            steering,
            json,
            setup,
            options,
            precision,
            station,
            max_gap_ns,
            margin_ns,
            ts_map,
            incl_map,
            polar,
            split_rule,
        })
    }

    /// The design-axis alarm tolerance, mm (`design_axis.tolerance_mm`, else
    /// [`DEFAULT_TOLERANCE_MM`]).
    pub fn tolerance_mm(&self) -> f64 {
        self.json
            .design_axis
            .as_ref()
            .and_then(|d| d.tolerance_mm)
            .unwrap_or(DEFAULT_TOLERANCE_MM)
    }

    /// The design axis file's unit from `design_axis.linear_unit` (`None`: the file's own).
    pub fn linear_unit(&self) -> Option<LinearUnit> {
        self.json
            .design_axis
            .as_ref()
            .and_then(|d| d.linear_unit.as_deref())
            .and_then(LinearUnit::from_project)
    }

    /// Whether rows' `station_*` columns are used.
    pub fn is_polar(&self) -> bool {
        matches!(self.precision, PrismPrecision::Polar { .. })
    }
}

/// The two logs' mappings and the polar reduction. Their keys were checked with the others
/// (`project_check::check`, every problem at its key path); a value that slipped through still
/// stops the run here, in the same typed list.
fn mappings(
    json: &ProjectJson,
    station: Option<Vector3<f64>>,
) -> Result<(LogMapping, LogMapping, Option<PolarReading>), PipelineError> {
    let mut problems = Vec::new();
    let imp = json.import.clone().unwrap_or_default();
    let mut get = |kind, j: &Option<LogImportJson>| match j {
        None => LogMapping::default(),
        Some(j) => LogMapping::from_json(kind, j).unwrap_or_else(|e| {
            problems.extend(e.into_iter().map(|e| super::project_check::ProjectProblem {
                key: e.key,
                problem: super::project_check::Problem::Mapping(e.problem),
            }));
            LogMapping::default()
        }),
    };
    let ts = get(LogKind::TotalStation, &imp.total_station);
    let incl = get(LogKind::Inclinometer, &imp.inclinometer);
    if !problems.is_empty() {
        return Err(PipelineError::InvalidProject(problems));
    }
    let t = &json.total_station;
    let setup = PolarSetup {
        orientation_deg: t.orientation_deg.unwrap_or(0.0),
        instrument_height_m: t.instrument_height_m.unwrap_or(0.0),
        target_height_m: t.target_height_m.unwrap_or(0.0),
        refraction_k: match t.refraction_k {
            None => Some(DEFAULT_REFRACTION_K),
            Some(k) => k,
        },
        scale_factor: t.scale_factor.unwrap_or(1.0),
    };
    let polar = ts.polar().then_some(PolarReading { setup, station });
    Ok((ts, incl, polar))
}

#[cfg(test)]
mod tests {
    use super::*;

    const CAL: &str = r#""calibration": {"tail_m": [28176.833, 23355.424, -8.670], "head_m": [28176.806, 23362.304, -8.663],
        "prisms": [{"name": "P1", "xyz_m": [28175.998, 23358.760, -6.178]}, {"name": "P2", "xyz_m": [28176.991, 23354.863, -6.095]},
                   {"name": "P3", "xyz_m": [28177.642, 23358.762, -6.187]}],
        "omega_p_deg": 0.1, "omega_s_deg": 0.1, "theta_deg": 0.1}"#;

    #[test]
    fn defaults() {
        let p = Project::parse(&format!("{{{CAL}}}")).unwrap();
        assert_eq!(p.max_gap_ns, 120_000_000_000);
        assert_eq!(p.margin_ns, 0);
        assert_eq!(p.precision, PrismPrecision::Isotropic { sigma_m: 1e-3 });
        assert_eq!(p.options.min_samples, 5);
        assert_eq!(p.json.model, 2);
        assert_eq!(p.tolerance_mm(), DEFAULT_TOLERANCE_MM);
        assert_eq!(
            Project::parse(&format!(r#"{{{CAL}, "design_axis": {{}}}}"#))
                .unwrap()
                .tolerance_mm(),
            DEFAULT_TOLERANCE_MM
        );
        let p = Project::parse(&format!(
            r#"{{{CAL}, "cycles": {{"margin_s": 0.5}}, "design_axis": {{"tolerance_mm": 40}}}}"#
        ))
        .unwrap();
        assert_eq!((p.max_gap_ns, p.margin_ns), (120_000_000_000, 500_000_000));
        assert_eq!(p.tolerance_mm(), 40.0);
        assert_eq!(p.json.design_axis.unwrap().tolerance_mm, Some(40.0));
    }

    #[test]
    fn unknown_keys_are_errors() {
        for bad in [
            format!(r#"{{{CAL}, "cylces": {{}}}}"#),
            format!(r#"{{{CAL}, "cycles": {{"max_gap": 3}}}}"#),
            format!(r#"{{{CAL}, "inclinometer": {{"k2": 3}}}}"#),
            format!(r#"{{{CAL}, "total_station": {{"sigma": 1}}}}"#),
        ] {
            let e = Project::parse(&bad).unwrap_err();
            assert!(
                matches!(e, PipelineError::ProjectSyntax { ref message, .. } if message.kind == crate::pipeline::SyntaxKind::UnknownField && message.detail.to_string().starts_with("unknown field")),
                "{e}"
            );
        }
    }

    #[test]
    fn steering_keys() {
        let p = Project::parse(&format!("{{{CAL}}}")).unwrap();
        assert_eq!(p.steering, SteeringParams::default());
        assert_eq!((p.steering.ring_length_m, p.steering.ahead_rings), (1.5, 5));
        let p = Project::parse(&format!(
            r#"{{{CAL}, "steering": {{"ring_length_m": 1.2, "ahead_rings": 8, "min_radius_m": 250, "max_mm_per_m": 3}}}}"#
        ))
        .unwrap();
        assert_eq!(p.steering.ring_length_m, 1.2);
        assert_eq!((p.steering.ahead_rings, p.steering.rejoin_rings), (8, 8));
        assert_eq!(p.steering.max_curvature(), Some(0.003));
        for (bad, key) in [
            (r#"{"ring_length_m": 0}"#, "steering.ring_length_m"),
            (r#"{"ahead_rings": 2.5}"#, "steering.ahead_rings"),
            (r#"{"ahead_rings": 0}"#, "steering.ahead_rings"),
            (r#"{"min_radius_m": 0.5}"#, "steering.min_radius_m"),
            (r#"{"max_mm_per_m": -1}"#, "steering.max_mm_per_m"),
            (r#"{"rejoin_rings": 1e9}"#, "steering.rejoin_rings"),
            (r#"{"trend_cycles": 1}"#, "steering.trend_cycles"),
        ] {
            let e = Project::parse(&format!(r#"{{{CAL}, "steering": {bad}}}"#)).unwrap_err();
            assert!(e.to_string().contains(key), "{bad}: {e}");
        }
        assert!(Project::parse(&format!(r#"{{{CAL}, "steering": {{"rings": 3}}}}"#)).is_err());
    }

    #[test]
    fn invalid_values() {
        assert!(Project::parse(&format!(r#"{{{CAL}, "model": 3}}"#)).is_err());
        assert!(Project::parse(&format!(r#"{{{CAL}, "format": "other/1"}}"#)).is_err());
        assert!(Project::parse(&format!(r#"{{{CAL}, "cycles": {{"max_gap_s": 0}}}}"#)).is_err());
        assert!(Project::parse(&format!(
            r#"{{{CAL}, "total_station": {{"sigma_mm": 1, "sigma_d_mm": 1}}}}"#
        ))
        .is_err());
        assert!(Project::parse(r#"{"format": "shieldpose-project/1"}"#).is_err());
        let p = Project::parse(&format!(
            r#"{{{CAL}, "total_station": {{"station_m": [1,2,3], "sigma_hz_arcsec": 1, "sigma_v_arcsec": 1, "sigma_d_mm": 1, "sigma_d_ppm": 1.5}}}}"#
        ))
        .unwrap();
        assert!(p.is_polar());
    }
}
