//! The project's `import` object (formats.md "Import mapping"): how a log's columns, units,
//! times and axes are read. Without it (or for what it leaves out) the default column names
//! and units apply: the defaults are just the default mapping, read by the same code.

use super::reader::{DecimalChoice, Delimiter, DelimiterChoice, ReadOptions};
use super::timefmt::{parse_zone, TimeFormat, TimeRules};
use super::units::{AngleUnit, LengthUnit};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;

/// A column: its header name or its 1-based number.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ColumnSel {
    Number(u64),
    Name(String),
}

/// A role's column, or (for `time`) two columns joined with one space.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum ColumnJson {
    One(ColumnSel),
    Joined(Vec<ColumnSel>),
}

/// `import.*.time`.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub zone: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub date: Option<String>,
}

/// `import.total_station` or `import.inclinometer` as written.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogImportJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub format: Option<String>,
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub columns: BTreeMap<String, ColumnJson>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub header: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub skip_lines: Option<u64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub delimiter: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decimal: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub length_unit: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub angle_unit: Option<String>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub time: Option<TimeJson>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pitch_sign: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub roll_sign: Option<f64>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub swap_axes: Option<bool>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub node: Option<String>,
}

/// `import`.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImportJson {
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub total_station: Option<LogImportJson>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inclinometer: Option<LogImportJson>,
}

/// What is wrong with one key of `import.<log>` (formats.md "Import mapping"); reported at its
/// key path in the project's problem list (`import.total_station.length_unit: REASON`).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MappingProblem {
    /// A word that is not one of the accepted ones.
    #[error("unknown {what} '{value}' (one of {expected})")]
    Unknown {
        what: &'static str,
        value: String,
        expected: &'static str,
    },
    #[error("unknown zone '{0}' (Z, +HH:MM or -HH:MM)")]
    Zone(String),
    #[error("unknown role (one of {0})")]
    Role(&'static str),
    /// A role's value is not a column (for `time`: nor a list of 2 or 3 columns).
    #[error("a column name or number{}", if *.time { ", or [date, time] columns" } else { "" })]
    NotAColumn { time: bool },
    #[error("column numbers start at 1")]
    ColumnZero,
    #[error("a nivel log has no header")]
    NivelHeader,
    #[error("a nivel log has no columns or delimiter to map")]
    NivelColumns,
    /// An invalid `time.format` pattern.
    #[error("{0}")]
    TimeFormat(super::timefmt::TimeFormatError),
    #[error("only for a time-of-day pattern (%H %M %S %.f without %Y %m %d)")]
    DateWithoutTimeOfDay,
    #[error("a date YYYY-MM-DD (got '{0}')")]
    Date(String),
    /// An option of the other log.
    #[error("{} option", if *.of == "total_station" { "a total-station" } else { "an inclinometer" })]
    OtherLog { of: &'static str },
    #[error("must be 1 or -1 (got {0})")]
    Sign(f64),
    #[error("only with format nivel")]
    NodeWithoutNivel,
    #[error("a node such as C1N1 (got '{0}')")]
    Node(String),
    #[error("map all of {0} (or none)")]
    Partial(&'static str),
    #[error("map either {0} or {1}")]
    Mixed(&'static str, &'static str),
    #[error("without a header every required role is mapped by number")]
    Unmapped,
    #[error("without a header, a column number")]
    NameWithoutHeader,
    /// The JSON of `import.<log>` does not have the shape of a mapping (serde's text, typed).
    #[error("{0}")]
    Json(super::serde_text::SerdeText),
}

impl MappingProblem {
    /// A stable identifier (for translations).
    pub fn code(&self) -> &'static str {
        match self {
            MappingProblem::Unknown { .. } => "unknown-value",
            MappingProblem::Zone(_) => "unknown-zone",
            MappingProblem::Role(_) => "unknown-role",
            MappingProblem::NotAColumn { .. } => "not-a-column",
            MappingProblem::ColumnZero => "column-zero",
            MappingProblem::NivelHeader => "nivel-header",
            MappingProblem::NivelColumns => "nivel-columns",
            MappingProblem::TimeFormat(_) => "time-format",
            MappingProblem::DateWithoutTimeOfDay => "date-without-time-of-day",
            MappingProblem::Date(_) => "not-a-date",
            MappingProblem::OtherLog { .. } => "other-log-option",
            MappingProblem::Sign(_) => "not-a-sign",
            MappingProblem::NodeWithoutNivel => "node-without-nivel",
            MappingProblem::Node(_) => "not-a-node",
            MappingProblem::Partial(_) => "partial-roles",
            MappingProblem::Mixed(..) => "mixed-roles",
            MappingProblem::Unmapped => "unmapped-without-header",
            MappingProblem::NameWithoutHeader => "name-without-header",
            MappingProblem::Json(_) => "json",
        }
    }

    /// The values a translation of [`MappingProblem::code`] puts into its text, by name.
    pub fn params(&self) -> Vec<(&'static str, String)> {
        match self {
            MappingProblem::Unknown {
                what,
                value,
                expected,
            } => vec![
                ("what", what.to_string()),
                ("value", value.clone()),
                ("expected", expected.to_string()),
            ],
            MappingProblem::Zone(v) | MappingProblem::Date(v) | MappingProblem::Node(v) => {
                vec![("value", v.clone())]
            }
            MappingProblem::Json(t) => vec![("value", t.to_string())],
            MappingProblem::TimeFormat(e) => vec![("value", e.to_string())],
            MappingProblem::Role(l) | MappingProblem::Partial(l) => {
                vec![("expected", l.to_string())]
            }
            MappingProblem::NotAColumn { time } => vec![("time", time.to_string())],
            MappingProblem::OtherLog { of } => vec![("of", of.to_string())],
            MappingProblem::Sign(v) => vec![("value", v.to_string())],
            MappingProblem::Mixed(a, b) => vec![("a", a.to_string()), ("b", b.to_string())],
            MappingProblem::ColumnZero
            | MappingProblem::NivelHeader
            | MappingProblem::NivelColumns
            | MappingProblem::DateWithoutTimeOfDay
            | MappingProblem::NodeWithoutNivel
            | MappingProblem::Unmapped
            | MappingProblem::NameWithoutHeader => Vec::new(),
        }
    }
}

/// A problem at a key path of `import` (e.g. `import.total_station.length_unit`).
#[derive(Debug, Clone, PartialEq)]
pub struct MappingError {
    pub key: String,
    pub problem: MappingProblem,
}

/// As JSON (the app's import preview): `{"key", "code", "reason": the English text, "params",
/// "message": the typed message (`mapping.*` of `crate::messages`)}`.
impl Serialize for MappingError {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeStruct;
        let mut st = s.serialize_struct("MappingError", 5)?;
        st.serialize_field("key", &self.key)?;
        st.serialize_field("code", self.problem.code())?;
        st.serialize_field("reason", &self.problem.to_string())?;
        let params: std::collections::BTreeMap<_, _> = self.problem.params().into_iter().collect();
        st.serialize_field("params", &params)?;
        st.serialize_field("message", &self.problem.message())?;
        st.end()
    }
}

impl std::fmt::Display for MappingError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}: {}", self.key, self.problem)
    }
}

/// The role lists as text (for [`MappingProblem::Role`]; a unit test keeps them equal to
/// [`TS_ROLES`] and [`INCL_ROLES`]).
const TS_ROLE_LIST: &str =
    "time, point, x, y, z, cycle, ring, station_x, station_y, station_z, hz, v, sd";
const INCL_ROLE_LIST: &str = "time, pitch, roll, ax, ay, az";

/// Which log a mapping is for.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LogKind {
    TotalStation,
    Inclinometer,
}

impl LogKind {
    pub fn key(self) -> &'static str {
        match self {
            LogKind::TotalStation => "total_station",
            LogKind::Inclinometer => "inclinometer",
        }
    }

    /// Every role of the log's columns.
    pub fn roles(self) -> &'static [&'static str] {
        match self {
            LogKind::TotalStation => &TS_ROLES,
            LogKind::Inclinometer => &INCL_ROLES,
        }
    }
}

pub const TS_ROLES: [&str; 13] = [
    "time",
    "point",
    "x",
    "y",
    "z",
    "cycle",
    "ring",
    "station_x",
    "station_y",
    "station_z",
    "hz",
    "v",
    "sd",
];
pub const INCL_ROLES: [&str; 6] = ["time", "pitch", "roll", "ax", "ay", "az"];

/// A checked mapping of one log.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMapping {
    /// Roles mapped explicitly (role name → columns).
    pub columns: BTreeMap<&'static str, Vec<ColumnSel>>,
    pub read: ReadOptions,
    pub length: LengthUnit,
    pub angle: AngleUnit,
    pub time: TimeRules,
    pub pitch_sign: f64,
    pub roll_sign: f64,
    pub swap_axes: bool,
    /// The `nivel` inclinometer format, and its node (default: the first in the file).
    pub nivel: bool,
    pub node: Option<String>,
}

impl Default for LogMapping {
    fn default() -> Self {
        LogMapping {
            columns: BTreeMap::new(),
            read: ReadOptions::default(),
            length: LengthUnit::M,
            angle: AngleUnit::Deg,
            time: TimeRules::default(),
            pitch_sign: 1.0,
            roll_sign: 1.0,
            swap_axes: false,
            nivel: false,
            node: None,
        }
    }
}

impl LogMapping {
    /// Whether the total-station mapping reads polar observations (`hz`, `v`, `sd` mapped).
    pub fn polar(&self) -> bool {
        ["hz", "v", "sd"]
            .iter()
            .any(|r| self.columns.contains_key(r))
    }

    /// Whether the inclinometer mapping reads accelerations (`ax`, `ay`, `az` mapped).
    pub fn accelerations(&self) -> bool {
        ["ax", "ay", "az"]
            .iter()
            .any(|r| self.columns.contains_key(r))
    }

    /// The required roles of this mapping.
    pub fn required(&self, kind: LogKind) -> &'static [&'static str] {
        match kind {
            LogKind::TotalStation if self.polar() => &["time", "point", "hz", "v", "sd"],
            LogKind::TotalStation => &["time", "point", "x", "y", "z"],
            LogKind::Inclinometer if self.accelerations() => &["time", "ax", "ay", "az"],
            LogKind::Inclinometer => &["time", "pitch", "roll"],
        }
    }

    /// Checks `import.<kind>`; each problem is `import.<kind>.<key>: REASON`.
    pub fn from_json(kind: LogKind, j: &LogImportJson) -> Result<LogMapping, Vec<MappingError>> {
        let (m, errs) = LogMapping::read_json(kind, j);
        if errs.is_empty() {
            Ok(m)
        } else {
            Err(errs)
        }
    }

    /// [`LogMapping::from_json`] that also gives what could be read of an invalid mapping (the
    /// import preview still shows the rows with its header, skip, delimiter and decimal).
    pub fn read_json(kind: LogKind, j: &LogImportJson) -> (LogMapping, Vec<MappingError>) {
        let mut errs = Vec::new();
        let mut push = |k: &str, problem: MappingProblem| {
            errs.push(MappingError {
                key: format!("import.{}.{k}", kind.key()),
                problem,
            })
        };
        let mut m = LogMapping::default();
        match j.format.as_deref() {
            None | Some("csv") => {}
            Some("nivel") if kind == LogKind::Inclinometer => m.nivel = true,
            Some(f) => push(
                "format",
                MappingProblem::Unknown {
                    what: "format",
                    value: f.to_string(),
                    expected: if kind == LogKind::Inclinometer {
                        "csv, nivel"
                    } else {
                        "csv"
                    },
                },
            ),
        }
        let roles = kind.roles();
        for (role, c) in &j.columns {
            let key = format!("columns.{role}");
            let Some(&r) = roles.iter().find(|r| r.eq_ignore_ascii_case(role)) else {
                push(
                    &key,
                    MappingProblem::Role(match kind {
                        LogKind::TotalStation => TS_ROLE_LIST,
                        LogKind::Inclinometer => INCL_ROLE_LIST,
                    }),
                );
                continue;
            };
            let sels = match c {
                ColumnJson::One(s) => vec![s.clone()],
                // Two columns (date, time of day) as formats.md says; three (e.g. hour,
                // minute, second columns of a datalogger) are an extension.
                ColumnJson::Joined(v) if r == "time" && (1..=3).contains(&v.len()) => v.clone(),
                ColumnJson::Joined(_) => {
                    push(&key, MappingProblem::NotAColumn { time: r == "time" });
                    continue;
                }
            };
            if sels.contains(&ColumnSel::Number(0)) {
                push(&key, MappingProblem::ColumnZero);
            }
            m.columns.insert(r, sels);
        }
        m.read.header = j.header.unwrap_or(!m.nivel);
        m.read.skip_lines = j.skip_lines.unwrap_or(0);
        if m.nivel {
            if j.header == Some(true) {
                push("header", MappingProblem::NivelHeader);
            }
            m.read.header = false;
            m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Line);
            m.angle = AngleUnit::Mrad;
            if !j.columns.is_empty() || j.delimiter.is_some() {
                push("columns", MappingProblem::NivelColumns);
            }
        }
        let unknown =
            |what: &'static str, value: &str, expected: &'static str| MappingProblem::Unknown {
                what,
                value: value.to_string(),
                expected,
            };
        match j.delimiter.as_deref() {
            None | Some("auto") => {}
            Some(",") => m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Byte(b',')),
            Some(";") => m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Byte(b';')),
            Some("\t") => m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Byte(b'\t')),
            Some("whitespace") => m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Whitespace),
            Some(d) => push(
                "delimiter",
                unknown("delimiter", d, "auto, \",\", \";\", \"\\t\", whitespace"),
            ),
        }
        match j.decimal.as_deref() {
            None | Some("auto") => {}
            Some(".") => m.read.decimal = DecimalChoice::Dot,
            Some(",") => m.read.decimal = DecimalChoice::Comma,
            Some(d) => push("decimal", unknown("decimal", d, "auto, \".\", \",\"")),
        }
        if let Some(u) = &j.length_unit {
            match LengthUnit::parse(u) {
                Some(l) => m.length = l,
                None => push("length_unit", unknown("unit", u, LengthUnit::NAMES)),
            }
        }
        if let Some(u) = &j.angle_unit {
            match AngleUnit::parse(u) {
                Some(a) => m.angle = a,
                None => push("angle_unit", unknown("unit", u, AngleUnit::NAMES)),
            }
        }
        let t = j.time.clone().unwrap_or_default();
        match TimeFormat::parse(t.format.as_deref().unwrap_or("auto")) {
            Ok(f) => m.time.format = f,
            Err(e) => push("time.format", MappingProblem::TimeFormat(e)),
        }
        if let Some(z) = &t.zone {
            match parse_zone(z) {
                Some(s) => m.time.zone_s = s,
                None => push("time.zone", MappingProblem::Zone(z.clone())),
            }
        }
        if let Some(d) = &t.date {
            match parse_date(d) {
                Some(days) if m.time.format.time_of_day() => m.time.date_days = Some(days),
                Some(_) => push("time.date", MappingProblem::DateWithoutTimeOfDay),
                None => push("time.date", MappingProblem::Date(d.clone())),
            }
        }
        m.time.joined = m.columns.get("time").is_some_and(|c| c.len() > 1);
        for (key, v, field) in [
            ("pitch_sign", j.pitch_sign, &mut m.pitch_sign),
            ("roll_sign", j.roll_sign, &mut m.roll_sign),
        ] {
            if let Some(v) = v {
                if kind == LogKind::TotalStation {
                    push(key, MappingProblem::OtherLog { of: "inclinometer" });
                } else if v == 1.0 || v == -1.0 {
                    *field = v;
                } else {
                    push(key, MappingProblem::Sign(v));
                }
            }
        }
        if let Some(s) = j.swap_axes {
            if kind == LogKind::TotalStation {
                push("swap_axes", MappingProblem::OtherLog { of: "inclinometer" });
            }
            m.swap_axes = s;
        }
        if let Some(n) = &j.node {
            if !m.nivel {
                push("node", MappingProblem::NodeWithoutNivel);
            } else if !is_node(n) {
                push("node", MappingProblem::Node(n.clone()));
            }
            m.node = Some(n.clone());
        }
        if kind == LogKind::Inclinometer && j.length_unit.is_some() {
            push(
                "length_unit",
                MappingProblem::OtherLog {
                    of: "total_station",
                },
            );
        }
        if !m.nivel {
            check_roles(kind, &m, &mut push);
        }
        (m, errs)
    }
}

/// Mixed or partial role sets, and names without a header.
fn check_roles(kind: LogKind, m: &LogMapping, push: &mut dyn FnMut(&str, MappingProblem)) {
    let (group, list): (&[&str], &'static str) = match kind {
        LogKind::TotalStation => (&["hz", "v", "sd"], "hz, v, sd"),
        LogKind::Inclinometer => (&["ax", "ay", "az"], "ax, ay, az"),
    };
    let n = group.iter().filter(|r| m.columns.contains_key(*r)).count();
    if n > 0 && n < 3 {
        push("columns", MappingProblem::Partial(list));
    }
    if kind == LogKind::TotalStation
        && m.polar()
        && ["x", "y", "z"].iter().any(|r| m.columns.contains_key(r))
    {
        push("columns", MappingProblem::Mixed("x, y, z", "hz, v, sd"));
    }
    if kind == LogKind::Inclinometer
        && m.accelerations()
        && ["pitch", "roll"].iter().any(|r| m.columns.contains_key(r))
    {
        push(
            "columns",
            MappingProblem::Mixed("pitch, roll", "ax, ay, az"),
        );
    }
    if !m.read.header {
        let named = |s: &[ColumnSel]| s.iter().any(|s| matches!(s, ColumnSel::Name(_)));
        for r in m.required(kind) {
            match m.columns.get(r) {
                None => push(&format!("columns.{r}"), MappingProblem::Unmapped),
                Some(s) if named(s) => {
                    push(&format!("columns.{r}"), MappingProblem::NameWithoutHeader)
                }
                _ => {}
            }
        }
        for (r, s) in &m.columns {
            if !m.required(kind).contains(r) && named(s) {
                push(&format!("columns.{r}"), MappingProblem::NameWithoutHeader);
            }
        }
    }
}

/// `C<digit>N<digit>`.
pub fn is_node(s: &str) -> bool {
    let b = s.as_bytes();
    b.len() == 4 && b[0] == b'C' && b[1].is_ascii_digit() && b[2] == b'N' && b[3].is_ascii_digit()
}

/// `YYYY-MM-DD` as days since 1970-01-01.
fn parse_date(s: &str) -> Option<i64> {
    let b = s.as_bytes();
    if b.len() != 10 || b[4] != b'-' || b[7] != b'-' {
        return None;
    }
    let n = |r: std::ops::Range<usize>| -> Option<i64> { s.get(r)?.parse().ok() };
    let (y, m, d) = (n(0..4)?, n(5..7)?, n(8..10)?);
    if !(1..=12).contains(&m) || d < 1 || d > super::time::days_in_month(y, m) {
        return None;
    }
    Some(super::time::days_from_civil(y, m, d))
}

#[cfg(test)]
mod tests {
    #[test]
    fn the_role_lists_name_every_role() {
        assert_eq!(super::TS_ROLE_LIST, super::TS_ROLES.join(", "));
        assert_eq!(super::INCL_ROLE_LIST, super::INCL_ROLES.join(", "));
    }
}
