//! The project checks of formats.md 1.1 "Project file": run before any log is read, reporting
//! every problem with its key path (`calibration.prisms[1].name: ...`), so that a project that
//! cannot solve a single cycle is refused at once instead of failing every cycle.

use super::import::{LogKind, LogMapping, MappingProblem};
use super::project::{ProjectJson, FORMAT};
use crate::messages::Message;
use std::fmt;

/// What is wrong with one value.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// Not a finite number.
    NotFinite,
    /// Outside its physical range: `expected` says the range.
    OutOfRange { value: f64, expected: &'static str },
    /// Fewer calibration prisms than the minimum.
    TooFewPrisms { count: usize, min: usize },
    /// A prism name used twice (`first` is the index of its first use).
    DuplicateName { name: String, first: usize },
    /// An empty name.
    EmptyName,
    /// Two values that must differ (e.g. tail and head) coincide.
    Coincident { other: &'static str },
    /// `k0` must be below `k1`.
    K0NotBelowK1 { k0: f64, k1: f64 },
    /// A word that is not one of the accepted ones (`expected` lists them).
    NotOneOf {
        value: String,
        expected: &'static str,
    },
    /// The tail–head direction is vertical: no heading (model.md §1).
    VerticalShield,
    /// Two calibration prisms at the same place.
    CoincidentPrisms { a: String, b: String },
    /// The file is no project JSON (serde's error, typed, with its line and column).
    Syntax(super::project_syntax::SyntaxError),
    /// What only building the run's project finds (`Project::from_json`'s reason).
    Invalid(super::project_invalid::ProjectInvalid),
    /// A key of the `import` mapping (formats.md "Import mapping").
    Mapping(MappingProblem),
    /// A key that another setting needs (`with` says which).
    Required { with: &'static str },
}

impl Problem {
    /// The typed message (without the key path), rendered by the catalogue (`crate::messages`).
    pub fn message(&self) -> Message {
        match self {
            Problem::NotFinite => Message::new("project.not-finite"),
            Problem::OutOfRange { value, expected } => Message::new("project.out-of-range")
                .with("value", *value)
                .with("expected", *expected),
            Problem::TooFewPrisms { count, min } => Message::new("project.too-few-prisms")
                .with("count", *count)
                .with("min", *min),
            Problem::DuplicateName { name, first } => Message::new("project.duplicate-name")
                .with("name", name.as_str())
                .with("first", *first),
            Problem::EmptyName => Message::new("project.empty-name"),
            Problem::Coincident { other } => {
                Message::new("project.coincident").with("other", *other)
            }
            Problem::K0NotBelowK1 { k0, k1 } => Message::new("project.k0-not-below-k1")
                .with("k0", *k0)
                .with("k1", *k1),
            Problem::NotOneOf { value, expected } => Message::new("project.not-one-of")
                .with("value", value.as_str())
                .with("expected", *expected),
            Problem::VerticalShield => Message::new("project.vertical-shield"),
            Problem::CoincidentPrisms { a, b } => Message::new("project.coincident-prisms")
                .with("a", a.as_str())
                .with("b", b.as_str()),
            Problem::Syntax(d) => Message::new("project.syntax").with("error", d.message()),
            Problem::Invalid(d) => d.message(),
            // the import mapping's problems: `mapping.*` (crate::messages::errors)
            Problem::Mapping(m) => m.message(),
            Problem::Required { with } => Message::new("project.required").with("with", *with),
        }
    }
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::NotFinite => write!(f, "must be a finite number"),
            Problem::OutOfRange { value, expected } => {
                write!(f, "must be {expected} (got {value})")
            }
            Problem::TooFewPrisms { count, min } => {
                write!(f, "needs at least {min} prisms (got {count})")
            }
            Problem::DuplicateName { name, first } => write!(
                f,
                "prism name \"{name}\" is already used by calibration.prisms[{first}]"
            ),
            Problem::EmptyName => write!(f, "must not be empty"),
            Problem::Coincident { other } => write!(f, "must differ from {other}"),
            Problem::K0NotBelowK1 { k0, k1 } => {
                write!(f, "k0 must be below k1 (got k0 {k0}, k1 {k1})")
            }
            Problem::NotOneOf { value, expected } => {
                write!(f, "must be {expected} (got \"{value}\")")
            }
            Problem::VerticalShield => {
                write!(f, "the shield axis is vertical: no heading can be defined")
            }
            Problem::CoincidentPrisms { a, b } => write!(f, "prisms {a} and {b} coincide"),
            Problem::Syntax(d) => write!(f, "{d}"),
            Problem::Invalid(d) => write!(f, "{d}"),
            Problem::Mapping(m) => write!(f, "{m}"),
            Problem::Required { with } => write!(f, "required with {with}"),
        }
    }
}

/// A problem at a key path of the project file.
#[derive(Debug, Clone, PartialEq)]
pub struct ProjectProblem {
    pub key: String,
    pub problem: Problem,
}

/// As JSON and in the wasm API: `{"key", "code", "params", "message": the English text}`.
impl serde::Serialize for ProjectProblem {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let m = self.problem.message();
        let mut st = s.serialize_struct("ProjectProblem", 4)?;
        st.serialize_field("key", &self.key)?;
        st.serialize_field("code", &m.code)?;
        st.serialize_field("params", &m.params)?;
        st.serialize_field("message", &self.problem.to_string())?;
        st.end()
    }
}

impl fmt::Display for ProjectProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.key, self.problem)
    }
}

/// The largest inclinometer reading (degrees, absolute) the model takes: |ω| < 90°.
const MAX_OMEGA_DEG: f64 = 90.0;
/// The largest prism standard deviation, m (formats.md: σ ≤ 1 m).
const MAX_SIGMA_M: f64 = 1.0;
/// The largest angular standard deviation of a polar instrument, arc seconds (1 m at 100 m is
/// ~2000″; anything beyond is no total station).
const MAX_SIGMA_ARCSEC: f64 = 3600.0;
/// The smallest standard deviation, mm or arc seconds: below a nanometre the squares of the
/// weights leave the range of floating point (a σ of 1e-300 mm makes every cycle singular).
const MIN_SIGMA: f64 = 1e-6;
/// The largest time parameter, s (a year).
const MAX_SECONDS: f64 = 3.2e7;

struct Checker {
    problems: Vec<ProjectProblem>,
}

impl Checker {
    fn push(&mut self, key: impl Into<String>, problem: Problem) {
        self.problems.push(ProjectProblem {
            key: key.into(),
            problem,
        });
    }

    /// A finite value in `[lo, hi]` (open ends where the flags say so).
    fn range(
        &mut self,
        key: impl Into<String>,
        v: f64,
        lo: Bound,
        hi: Bound,
        expected: &'static str,
    ) {
        let key = key.into();
        if !v.is_finite() {
            return self.push(key, Problem::NotFinite);
        }
        if !(lo.admits_above(v) && hi.admits_below(v)) {
            self.push(key, Problem::OutOfRange { value: v, expected });
        }
    }

    fn finite3(&mut self, key: &str, v: &[f64; 3]) -> bool {
        let mut ok = true;
        for (i, x) in v.iter().enumerate() {
            if !x.is_finite() {
                self.push(format!("{key}[{i}]"), Problem::NotFinite);
                ok = false;
            }
        }
        ok
    }
}

/// The shield frame's own conditions (calibration.rs `ShieldFrame::from_survey`): not vertical,
/// no two prisms at one place. Runs on finite, distinct tail and head; the prisms' finiteness
/// and names are checked with their keys already.
fn frame_problems(c: &mut Checker, json: &ProjectJson) {
    use crate::calibration::ShieldFrame;
    use crate::error::CoreError;
    let cal = &json.calibration;
    let finite = cal
        .prisms
        .iter()
        .all(|p| p.xyz_m.iter().all(|x| x.is_finite()));
    let mut survey = cal.to_calibration().survey;
    if !finite {
        survey.prisms.clear();
    }
    // Names are checked above: here only the geometry (distinct names for from_survey).
    for (i, p) in survey.prisms.iter_mut().enumerate() {
        p.name = format!("{i}");
    }
    match ShieldFrame::from_survey(&survey) {
        Err(CoreError::VerticalShield) => c.push("calibration.head_m", Problem::VerticalShield),
        Err(CoreError::CoincidentPrisms(a, b)) => {
            let (i, j) = (a.parse().unwrap_or(0), b.parse().unwrap_or(0));
            let name = |k: usize| cal.prisms.get(k).map_or(String::new(), |p| p.name.clone());
            c.push(
                format!("calibration.prisms[{j}].xyz_m"),
                Problem::CoincidentPrisms {
                    a: name(i),
                    b: name(j),
                },
            );
        }
        _ => {}
    }
}

#[derive(Clone, Copy)]
enum Bound {
    Open(f64),
    Closed(f64),
}

impl Bound {
    fn admits_above(self, v: f64) -> bool {
        match self {
            Bound::Open(b) => v > b,
            Bound::Closed(b) => v >= b,
        }
    }
    fn admits_below(self, v: f64) -> bool {
        match self {
            Bound::Open(b) => v < b,
            Bound::Closed(b) => v <= b,
        }
    }
}

/// Every problem of `json` (empty when it is fine), in key order of the file format.
pub fn check(json: &ProjectJson) -> Vec<ProjectProblem> {
    use Bound::{Closed, Open};
    let mut c = Checker {
        problems: Vec::new(),
    };
    let cal = &json.calibration;
    let tail_ok = c.finite3("calibration.tail_m", &cal.tail_m);
    let head_ok = c.finite3("calibration.head_m", &cal.head_m);
    if tail_ok && head_ok && cal.tail_m == cal.head_m {
        c.push(
            "calibration.head_m",
            Problem::Coincident {
                other: "calibration.tail_m",
            },
        );
    }
    if cal.prisms.len() < 2 {
        c.push(
            "calibration.prisms",
            Problem::TooFewPrisms {
                count: cal.prisms.len(),
                min: 2,
            },
        );
    }
    for (i, p) in cal.prisms.iter().enumerate() {
        let name = p.name.trim();
        if name.is_empty() {
            c.push(format!("calibration.prisms[{i}].name"), Problem::EmptyName);
        } else if let Some(first) = cal.prisms[..i].iter().position(|q| q.name.trim() == name) {
            c.push(
                format!("calibration.prisms[{i}].name"),
                Problem::DuplicateName {
                    name: name.to_string(),
                    first,
                },
            );
        }
        c.finite3(&format!("calibration.prisms[{i}].xyz_m"), &p.xyz_m);
    }
    if tail_ok && head_ok && cal.tail_m != cal.head_m {
        frame_problems(&mut c, json);
    }
    for (key, v) in [
        ("calibration.omega_p_deg", cal.omega_p_deg),
        ("calibration.omega_s_deg", cal.omega_s_deg),
        ("calibration.theta_deg", cal.theta_deg),
    ] {
        c.range(
            key,
            v,
            Open(-MAX_OMEGA_DEG),
            Open(MAX_OMEGA_DEG),
            "between -90 and 90 degrees (exclusive)",
        );
    }
    let ts = &json.total_station;
    if let Some(s) = ts.sigma_mm {
        c.range(
            "total_station.sigma_mm",
            s,
            Closed(MIN_SIGMA),
            Closed(MAX_SIGMA_M * 1e3),
            "between 1e-6 and 1000 mm",
        );
    }
    for (key, v) in [
        ("total_station.sigma_hz_arcsec", ts.sigma_hz_arcsec),
        ("total_station.sigma_v_arcsec", ts.sigma_v_arcsec),
    ] {
        if let Some(v) = v {
            c.range(
                key,
                v,
                Closed(MIN_SIGMA),
                Closed(MAX_SIGMA_ARCSEC),
                "between 1e-6 and 3600 arc seconds",
            );
        }
    }
    if let Some(v) = ts.sigma_d_mm {
        c.range(
            "total_station.sigma_d_mm",
            v,
            Closed(MIN_SIGMA),
            Closed(MAX_SIGMA_M * 1e3),
            "between 1e-6 and 1000 mm",
        );
    }
    if let Some(v) = ts.sigma_d_ppm {
        c.range(
            "total_station.sigma_d_ppm",
            v,
            Closed(0.0),
            Closed(1e4),
            ">= 0 and <= 10000 ppm",
        );
    }
    if let Some(s) = &ts.station_m {
        c.finite3("total_station.station_m", s);
    }
    let inc = &json.inclinometer;
    c.range("inclinometer.k0", inc.k0, Open(0.0), Closed(1e3), "> 0");
    c.range("inclinometer.k1", inc.k1, Open(0.0), Closed(1e3), "> 0");
    if inc.k0.is_finite() && inc.k1.is_finite() && inc.k0 > 0.0 && inc.k0 >= inc.k1 {
        c.push(
            "inclinometer.k1",
            Problem::K0NotBelowK1 {
                k0: inc.k0,
                k1: inc.k1,
            },
        );
    }
    c.range(
        "inclinometer.min_samples",
        inc.min_samples as f64,
        Closed(1.0),
        Closed(1e9),
        ">= 1",
    );
    c.range(
        "outliers.alpha",
        json.outliers.alpha,
        Open(0.0),
        Open(1.0),
        "between 0 and 1 (exclusive)",
    );
    c.range(
        "cycles.max_gap_s",
        json.cycles.max_gap_s,
        Open(0.0),
        Closed(MAX_SECONDS),
        "> 0 and <= 3.2e7 s",
    );
    c.range(
        "cycles.margin_s",
        json.cycles.margin_s,
        Closed(0.0),
        Closed(MAX_SECONDS),
        ">= 0 and <= 3.2e7 s",
    );
    if let Some(t) = json.design_axis.as_ref().and_then(|d| d.tolerance_mm) {
        c.range(
            "design_axis.tolerance_mm",
            t,
            Open(0.0),
            Closed(1e6),
            "> 0 mm",
        );
    }
    if let Some(u) = json
        .design_axis
        .as_ref()
        .and_then(|d| d.linear_unit.as_deref())
    {
        if crate::design_axis::LinearUnit::from_project(u).is_none() {
            c.push(
                "design_axis.linear_unit",
                Problem::NotOneOf {
                    value: u.chars().take(60).collect(),
                    expected: "\"m\", \"ft\" or \"usft\"",
                },
            );
        }
    }
    if json.format != FORMAT {
        c.push(
            "format",
            Problem::NotOneOf {
                value: json.format.chars().take(60).collect(),
                expected: "\"shieldpose-project/1\"",
            },
        );
    }
    if crate::inclinometer::Model::from_number(json.model).is_none() {
        c.push(
            "model",
            Problem::NotOneOf {
                value: json.model.to_string(),
                expected: "1 or 2",
            },
        );
    }
    if let Some(s) = &json.steering {
        for (key, value, expected) in s.problems() {
            c.push(key, Problem::OutOfRange { value, expected });
        }
    }
    c.range(
        "inclinometer.range_deg",
        json.inclinometer.range_deg,
        Open(0.0),
        Closed(180.0),
        "> 0 and <= 180",
    );
    import_problems(json, &mut c);
    c.problems
}

/// The `import` mappings (formats.md "Import mapping") and the polar reduction's keys.
fn import_problems(json: &ProjectJson, c: &mut Checker) {
    use Bound::{Closed, Open};
    let imp = json.import.clone().unwrap_or_default();
    let mut polar = false;
    for (kind, j) in [
        (LogKind::TotalStation, &imp.total_station),
        (LogKind::Inclinometer, &imp.inclinometer),
    ] {
        if let Some(j) = j {
            let (m, errs) = LogMapping::read_json(kind, j);
            polar |= kind == LogKind::TotalStation && m.polar();
            for e in errs {
                c.push(e.key, Problem::Mapping(e.problem));
            }
        }
    }
    let t = &json.total_station;
    for (key, v) in [
        ("total_station.orientation_deg", t.orientation_deg),
        ("total_station.instrument_height_m", t.instrument_height_m),
        ("total_station.target_height_m", t.target_height_m),
    ] {
        if v.is_some_and(|v| !v.is_finite()) {
            c.push(key, Problem::NotFinite);
        }
    }
    if let Some(Some(k)) = t.refraction_k {
        c.range(
            "total_station.refraction_k",
            k,
            Closed(-1.0),
            Closed(1.0),
            "in [-1, 1] or null",
        );
    }
    if let Some(s) = t.scale_factor {
        c.range(
            "total_station.scale_factor",
            s,
            Open(0.5),
            Open(2.0),
            "between 0.5 and 2",
        );
    }
    if polar && t.orientation_deg.is_none() {
        c.push(
            "total_station.orientation_deg",
            Problem::Required {
                with: "polar observations (hz, v, sd mapped)",
            },
        );
    }
}
