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
    pub fn from_json(kind: LogKind, j: &LogImportJson) -> Result<LogMapping, Vec<String>> {
        let mut errs = Vec::new();
        let path = |k: &str| format!("import.{}.{k}", kind.key());
        let mut m = LogMapping::default();
        match j.format.as_deref() {
            None | Some("csv") => {}
            Some("nivel") if kind == LogKind::Inclinometer => m.nivel = true,
            Some(f) => errs.push(format!(
                "{}: unknown format '{f}' (one of {})",
                path("format"),
                if kind == LogKind::Inclinometer {
                    "csv, nivel"
                } else {
                    "csv"
                }
            )),
        }
        let roles = kind.roles();
        for (role, c) in &j.columns {
            let Some(&r) = roles.iter().find(|r| r.eq_ignore_ascii_case(role)) else {
                errs.push(format!(
                    "{}: unknown role (one of {})",
                    path(&format!("columns.{role}")),
                    roles.join(", ")
                ));
                continue;
            };
            let sels = match c {
                ColumnJson::One(s) => vec![s.clone()],
                // Two columns (date, time of day) as formats.md says; three (e.g. hour,
                // minute, second columns of a datalogger) are an extension.
                ColumnJson::Joined(v) if r == "time" && (1..=3).contains(&v.len()) => v.clone(),
                ColumnJson::Joined(_) => {
                    errs.push(format!(
                        "{}: a column name or number{}",
                        path(&format!("columns.{role}")),
                        if r == "time" {
                            ", or [date, time] columns"
                        } else {
                            ""
                        }
                    ));
                    continue;
                }
            };
            for s in &sels {
                if *s == ColumnSel::Number(0) {
                    errs.push(format!(
                        "{}: column numbers start at 1",
                        path(&format!("columns.{role}"))
                    ));
                }
            }
            m.columns.insert(r, sels);
        }
        m.read.header = j.header.unwrap_or(!m.nivel);
        m.read.skip_lines = j.skip_lines.unwrap_or(0);
        if m.nivel {
            if j.header == Some(true) {
                errs.push(format!("{}: a nivel log has no header", path("header")));
            }
            m.read.header = false;
            m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Line);
            m.angle = AngleUnit::Mrad;
            if !j.columns.is_empty() || j.delimiter.is_some() {
                errs.push(format!(
                    "{}: a nivel log has no columns or delimiter to map",
                    path("columns")
                ));
            }
        }
        match j.delimiter.as_deref() {
            None | Some("auto") => {}
            Some(",") => m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Byte(b',')),
            Some(";") => m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Byte(b';')),
            Some("\t") => m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Byte(b'\t')),
            Some("whitespace") => m.read.delimiter = DelimiterChoice::Fixed(Delimiter::Whitespace),
            Some(d) => errs.push(format!(
                "{}: unknown delimiter '{d}' (one of auto, \",\", \";\", \"\\t\", whitespace)",
                path("delimiter")
            )),
        }
        match j.decimal.as_deref() {
            None | Some("auto") => {}
            Some(".") => m.read.decimal = DecimalChoice::Dot,
            Some(",") => m.read.decimal = DecimalChoice::Comma,
            Some(d) => errs.push(format!(
                "{}: unknown decimal '{d}' (one of auto, \".\", \",\")",
                path("decimal")
            )),
        }
        if let Some(u) = &j.length_unit {
            match LengthUnit::parse(u) {
                Some(l) => m.length = l,
                None => errs.push(format!(
                    "{}: unknown unit '{u}' (one of {})",
                    path("length_unit"),
                    LengthUnit::NAMES
                )),
            }
        }
        if let Some(u) = &j.angle_unit {
            match AngleUnit::parse(u) {
                Some(a) => m.angle = a,
                None => errs.push(format!(
                    "{}: unknown unit '{u}' (one of {})",
                    path("angle_unit"),
                    AngleUnit::NAMES
                )),
            }
        }
        let t = j.time.clone().unwrap_or_default();
        match TimeFormat::parse(t.format.as_deref().unwrap_or("auto")) {
            Ok(f) => m.time.format = f,
            Err(e) => errs.push(format!("{}: {e}", path("time.format"))),
        }
        if let Some(z) = &t.zone {
            match parse_zone(z) {
                Some(s) => m.time.zone_s = s,
                None => errs.push(format!(
                    "{}: unknown zone '{z}' (Z, +HH:MM or -HH:MM)",
                    path("time.zone")
                )),
            }
        }
        if let Some(d) = &t.date {
            match parse_date(d) {
                Some(days) if m.time.format.time_of_day() => m.time.date_days = Some(days),
                Some(_) => errs.push(format!(
                    "{}: only for a time-of-day pattern (%H %M %S %.f without %Y %m %d)",
                    path("time.date")
                )),
                None => errs.push(format!(
                    "{}: a date YYYY-MM-DD (got '{d}')",
                    path("time.date")
                )),
            }
        }
        m.time.joined = m.columns.get("time").is_some_and(|c| c.len() > 1);
        for (key, v, field) in [
            ("pitch_sign", j.pitch_sign, &mut m.pitch_sign),
            ("roll_sign", j.roll_sign, &mut m.roll_sign),
        ] {
            if let Some(v) = v {
                if kind == LogKind::TotalStation {
                    errs.push(format!("{}: an inclinometer option", path(key)));
                } else if v == 1.0 || v == -1.0 {
                    *field = v;
                } else {
                    errs.push(format!("{}: must be 1 or -1 (got {v})", path(key)));
                }
            }
        }
        if let Some(s) = j.swap_axes {
            if kind == LogKind::TotalStation {
                errs.push(format!("{}: an inclinometer option", path("swap_axes")));
            }
            m.swap_axes = s;
        }
        if let Some(n) = &j.node {
            if !m.nivel {
                errs.push(format!("{}: only with format nivel", path("node")));
            } else if !is_node(n) {
                errs.push(format!("{}: a node such as C1N1 (got '{n}')", path("node")));
            }
            m.node = Some(n.clone());
        }
        if kind == LogKind::Inclinometer && j.length_unit.is_some() {
            errs.push(format!("{}: a total-station option", path("length_unit")));
        }
        if !m.nivel {
            check_roles(kind, &m, &path, &mut errs);
        }
        if errs.is_empty() {
            Ok(m)
        } else {
            Err(errs)
        }
    }
}

/// Mixed or partial role sets, and names without a header.
fn check_roles(
    kind: LogKind,
    m: &LogMapping,
    path: &dyn Fn(&str) -> String,
    errs: &mut Vec<String>,
) {
    let groups: &[[&str; 3]] = match kind {
        LogKind::TotalStation => &[["hz", "v", "sd"]],
        LogKind::Inclinometer => &[["ax", "ay", "az"]],
    };
    for g in groups {
        let n = g.iter().filter(|r| m.columns.contains_key(*r)).count();
        if n > 0 && n < 3 {
            errs.push(format!(
                "{}: map all of {} (or none)",
                path("columns"),
                g.join(", ")
            ));
        }
    }
    if kind == LogKind::TotalStation
        && m.polar()
        && ["x", "y", "z"].iter().any(|r| m.columns.contains_key(r))
    {
        errs.push(format!(
            "{}: map either x, y, z or hz, v, sd",
            path("columns")
        ));
    }
    if kind == LogKind::Inclinometer
        && m.accelerations()
        && ["pitch", "roll"].iter().any(|r| m.columns.contains_key(r))
    {
        errs.push(format!(
            "{}: map either pitch, roll or ax, ay, az",
            path("columns")
        ));
    }
    if !m.read.header {
        for r in m.required(kind) {
            match m.columns.get(r) {
                None => errs.push(format!(
                    "{}: without a header every required role is mapped by number",
                    path(&format!("columns.{r}"))
                )),
                Some(s) if s.iter().any(|s| matches!(s, ColumnSel::Name(_))) => errs.push(format!(
                    "{}: without a header, a column number",
                    path(&format!("columns.{r}"))
                )),
                _ => {}
            }
        }
        for (r, s) in &m.columns {
            if !m.required(kind).contains(r) && s.iter().any(|s| matches!(s, ColumnSel::Name(_))) {
                errs.push(format!(
                    "{}: without a header, a column number",
                    path(&format!("columns.{r}"))
                ));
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
