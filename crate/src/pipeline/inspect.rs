//! What a log looks like to the readers (`shieldpose inspect`, the app's import preview): the
//! detected delimiter, decimal separator and header, the columns and the roles the mapping (or,
//! without one, name guessing) would give them, the kind and range of the times, the row count
//! and the first rows as read. Streamed like the pipeline: push chunks, then `finish`.

use super::import::{ColumnSel, LogKind, LogMapping};
use super::nivel;
use super::reader::{ChunkedCsv, Delimiter, Fields, Header, LineError};
use super::time::format_ns;
use super::timefmt::{format_iso, TimeState};
use super::PipelineError;
use serde::Serialize;

/// Rows kept as read.
pub const FIRST_ROWS: usize = 20;

/// One column of the log.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ColumnInfo {
    /// 1-based.
    pub number: usize,
    /// As spelled in the header (`None` without a header).
    pub name: Option<String>,
    /// The role the mapping or the name guess assigns.
    pub role: Option<&'static str>,
}

/// A data row as read: its physical line and fields (or why the line has none).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InspectRow {
    pub line: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub fields: Option<Vec<String>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub problem: Option<String>,
}

/// What `inspect` found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Inspection {
    /// `total_station` or `inclinometer`: the log the roles are for.
    pub log: &'static str,
    /// `","`, `";"`, `"\t"`, `"whitespace"` or `"nivel"`.
    pub delimiter: String,
    /// `"."` or `","` (`","` when a number field of the first rows has a decimal comma).
    pub decimal: &'static str,
    pub header: bool,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub header_line: Option<u64>,
    pub columns: Vec<ColumnInfo>,
    /// Whether the roles come from the project's `import` mapping (else from name guessing).
    pub mapped: bool,
    /// `ISO 8601` or `numeric`, as the time role's first readable time.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub time_kind: Option<&'static str>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub first_time: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub last_time: Option<String>,
    /// Data rows (lines that are not blank, comments, skipped or the header).
    pub rows: usize,
    /// Rows whose time could not be read.
    pub unreadable_times: usize,
    /// The Nivel nodes seen (the `nivel` format).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub nodes: Vec<String>,
    /// A total-station log's measuring order learned from its rows (formats.md "Observation
    /// cycles", [`super::cycles::learn_order`] over the rows with a readable time and a point),
    /// absent when the successors form no round.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub measuring_order: Option<Vec<String>>,
    pub first_rows: Vec<InspectRow>,
}

/// How the names `X` and `Y` of a total-station log are read: X northing and Y easting (the
/// project frame, and the Central-European geodetic convention, e.g. Gauss–Krüger and the
/// Ulyxes exports), or X easting and Y northing (the mathematical convention).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum AxisNames {
    #[default]
    NorthEast,
    EastNorth,
}

impl AxisNames {
    /// `"north_east"` or `"east_north"`.
    pub fn parse(s: &str) -> Option<AxisNames> {
        match s {
            "north_east" => Some(AxisNames::NorthEast),
            "east_north" => Some(AxisNames::EastNorth),
            _ => None,
        }
    }
}

/// A header name as compared: lower case, without spaces and `_-.()[]`; and the same without
/// a trailing unit (`deg`, `mrad`, `gon`, `mm`, `m`) or `坐标`.
fn normalized(name: &str) -> (String, String) {
    let n: String = name
        .trim()
        .to_lowercase()
        .chars()
        .filter(|c| !matches!(c, ' ' | '_' | '-' | '.' | '(' | ')' | '[' | ']'))
        .collect();
    let t = n
        .trim_end_matches("deg")
        .trim_end_matches("mrad")
        .trim_end_matches("gon")
        .trim_end_matches("mm")
        .trim_end_matches('m');
    let t = t.trim_end_matches("坐标").to_string();
    (n, t)
}

/// Names of a date column (joined with a time-of-day column into the time).
fn is_date_name(n: &str) -> bool {
    matches!(n, "date" | "datum" | "日期" | "day")
}

/// A role guessed from a header name (formats.md roles; the names instruments and monitoring
/// software use, Chinese included). Y is easting and X northing, as in the project frame (see
/// [`guess_role_as`] for the other convention).
pub fn guess_role(name: &str, kind: LogKind) -> Option<&'static str> {
    guess_role_as(name, kind, AxisNames::NorthEast)
}

/// [`guess_role`] with the given reading of `X` and `Y`.
pub fn guess_role_as(name: &str, kind: LogKind, axes: AxisNames) -> Option<&'static str> {
    let (full, trimmed) = normalized(name);
    lookup(&full, kind, axes).or_else(|| lookup(&trimmed, kind, axes))
}

fn lookup(n: &str, kind: LogKind, axes: AxisNames) -> Option<&'static str> {
    let (x, y) = match axes {
        AxisNames::NorthEast => ("x", "y"),
        AxisNames::EastNorth => ("y", "x"),
    };
    let ts = match n {
        _ if is_date_name(n) => Some("time"),
        "time" | "timestamp" | "datetime" | "dateandtime" | "zeit" | "uhrzeit" | "时间"
        | "日期时间" | "观测时间" => Some("time"),
        "point" | "pt" | "ptid" | "pointid" | "pointname" | "ptname" | "pointno" | "ptno"
        | "pno" | "name" | "id" | "prism" | "target" | "点号" | "点名" | "测点" | "棱镜" => {
            Some("point")
        }
        "x" => Some(x),
        "y" => Some(y),
        "n" | "north" | "northing" | "北坐标" | "北" => Some("x"),
        "e" | "east" | "easting" | "东坐标" | "东" => Some("y"),
        "z" | "h" | "elevation" | "height" | "elev" | "高程" | "高" => Some("z"),
        "cycle" | "round" | "周期" | "测回" => Some("cycle"),
        "ring" | "ringno" | "环号" => Some("ring"),
        "stationx" => Some("station_x"),
        "stationy" => Some("station_y"),
        "stationz" => Some("station_z"),
        "hz" | "ha" | "hzangle" | "direction" | "水平角" | "方向" => Some("hz"),
        "v" | "va" | "zenith" | "vangle" | "zenithangle" | "天顶距" | "竖直角" => Some("v"),
        "sd" | "slopedistance" | "slope" | "dist" | "distance" | "斜距" => Some("sd"),
        _ => None,
    };
    match kind {
        LogKind::TotalStation => ts,
        LogKind::Inclinometer => match n {
            "pitch" | "xtilt" | "tiltx" | "inclx" | "incx" | "x" | "俯仰" | "纵倾" => {
                Some("pitch")
            }
            "roll" | "ytilt" | "tilty" | "incly" | "incy" | "y" | "横滚" | "横倾" => {
                Some("roll")
            }
            "ax" | "accx" => Some("ax"),
            "ay" | "accy" => Some("ay"),
            "az" | "accz" => Some("az"),
            _ => ts.filter(|r| *r == "time"),
        },
    }
}

/// The guessed role of each column of a header: the first column of a role gets it, except
/// that a date column and a time-of-day column both get `time` (joined, in header order).
pub fn guess_roles(names: &[String], kind: LogKind, axes: AxisNames) -> Vec<Option<&'static str>> {
    let mut out: Vec<Option<&'static str>> = Vec::with_capacity(names.len());
    let mut date = false;
    let mut time = false;
    for n in names {
        let g = guess_role_as(n, kind, axes);
        let g = match g {
            Some("time") => {
                let is_date = is_date_name(&normalized(n).0);
                if (is_date && !date) || (!is_date && !time) {
                    if is_date {
                        date = true;
                    } else {
                        time = true;
                    }
                    Some("time")
                } else {
                    None
                }
            }
            Some(r) if out.contains(&Some(r)) => None,
            other => other,
        };
        out.push(g);
    }
    out
}

/// A streamed inspection of one log.
#[derive(Debug)]
pub struct Inspector {
    csv: ChunkedCsv,
    kind: Option<LogKind>,
    map: LogMapping,
    mapped: bool,
    time: TimeState,
    /// Columns of the time role (resolved at the header / first row).
    time_cols: Option<Vec<usize>>,
    rows: usize,
    first: Vec<InspectRow>,
    first_time: Option<String>,
    last_time: Option<String>,
    time_kind: Option<&'static str>,
    unreadable: usize,
    comma: bool,
    nodes: Vec<String>,
    width: usize,
    /// Total-station logs: the point column and the (point, time) of the rows, for the
    /// learned measuring order.
    point_col: Option<Option<usize>>,
    order_rows: Vec<(String, i64)>,
    max_gap_ns: i64,
    /// How the names X and Y are guessed.
    axes: AxisNames,
}

impl Inspector {
    /// `kind`: the log (guessed from the header when `None`); `map`: the project's mapping of
    /// that log (`None`: the defaults with name guessing).
    pub fn new(kind: Option<LogKind>, map: Option<LogMapping>) -> Inspector {
        let mapped = map.is_some();
        let map = map.unwrap_or_default();
        Inspector {
            csv: ChunkedCsv::with_options(map.read),
            kind,
            map,
            mapped,
            time: TimeState::default(),
            time_cols: None,
            rows: 0,
            first: Vec::new(),
            first_time: None,
            last_time: None,
            time_kind: None,
            unreadable: 0,
            comma: false,
            nodes: Vec::new(),
            width: 0,
            point_col: None,
            order_rows: Vec::new(),
            max_gap_ns: 120_000_000_000,
            axes: AxisNames::NorthEast,
        }
    }

    /// How the names X and Y are guessed (without a mapping).
    pub fn set_axes(&mut self, axes: AxisNames) {
        self.axes = axes;
    }

    /// The pause that ends a round, for the learned measuring order.
    pub fn set_max_gap_ns(&mut self, ns: i64) {
        self.max_gap_ns = ns;
    }

    pub fn push(&mut self, chunk: &[u8]) -> Result<(), PipelineError> {
        let mut csv = std::mem::take(&mut self.csv);
        let r = csv.push_records(chunk, &mut |h, line, f| self.record(h, line, f));
        self.csv = csv;
        r.map_err(|e| header_error(e.line, e.reason))
    }

    fn roles(&self, h: &Header) -> Vec<Option<&'static str>> {
        let kind = self.kind.unwrap_or(LogKind::TotalStation);
        let width = h.names.len().max(self.width);
        let mut roles = vec![None; width];
        for (role, sels) in &self.map.columns {
            for s in sels {
                let i = match s {
                    ColumnSel::Number(n) => (*n as usize).checked_sub(1),
                    ColumnSel::Name(n) => h.find(n),
                };
                if let Some(r) = i.and_then(|i| roles.get_mut(i)) {
                    *r = Some(*role);
                }
            }
        }
        if h.present && !self.mapped {
            let guess = guess_roles(&h.names, kind, self.axes);
            for (i, g) in guess.into_iter().enumerate() {
                if roles[i].is_none() && g.is_some_and(|g| !self.map.columns.contains_key(g)) {
                    roles[i] = g;
                }
            }
        } else if h.present {
            for (i, n) in h.names.iter().enumerate() {
                let mapped_elsewhere = |r: &str| self.map.columns.contains_key(r);
                if roles[i].is_none() {
                    let g = kind
                        .roles()
                        .iter()
                        .find(|r| r.eq_ignore_ascii_case(n.trim()))
                        .copied();
                    if let Some(g) = g.filter(|g| !mapped_elsewhere(g)) {
                        if !roles.contains(&Some(g)) {
                            roles[i] = Some(g);
                        }
                    }
                }
            }
        }
        roles
    }

    /// One record of the log (the preview feeds the records of its own reader here).
    pub(super) fn record(&mut self, h: &Header, line: u64, f: Fields<'_>) {
        self.rows += 1;
        if self.kind.is_none() {
            let incl = self.map.nivel
                || (h.present
                    && h.names.iter().any(|n| {
                        guess_role(n, LogKind::Inclinometer).is_some_and(|r| r != "time")
                    })
                    && !h
                        .names
                        .iter()
                        .any(|n| guess_role(n, LogKind::TotalStation) == Some("point")));
            self.kind = Some(if incl {
                LogKind::Inclinometer
            } else {
                LogKind::TotalStation
            });
        }
        let fields: Result<Vec<String>, LineError> =
            f.map(|f| f.iter().map(|s| s.to_string()).collect());
        let mut point: Option<String> = None;
        let (time_text, fields) = match (&fields, self.map.nivel) {
            (Ok(v), true) => {
                let text = v.first().cloned().unwrap_or_default();
                match nivel::split(&text) {
                    Some((t, r)) => {
                        if !self.nodes.iter().any(|n| n == r.node) {
                            self.nodes.push(r.node.to_string());
                        }
                        let parts = vec![
                            t.to_string(),
                            r.node.to_string(),
                            r.x.unwrap_or("").to_string(),
                            r.y.unwrap_or("").to_string(),
                        ];
                        (Some(t.to_string()), Ok(parts))
                    }
                    None => {
                        self.rows -= 1;
                        return;
                    }
                }
            }
            (Ok(v), false) => {
                self.width = self.width.max(v.len());
                if self.first.len() < FIRST_ROWS
                    && h.dialect.decimal_comma
                    && v.iter()
                        .any(|s| s.contains(',') && s.replacen(',', ".", 1).parse::<f64>().is_ok())
                {
                    self.comma = true;
                }
                let cols = self.time_cols.get_or_insert_with(|| {
                    let roles = Inspector::roles_for(
                        &self.map,
                        self.mapped,
                        self.kind,
                        self.axes,
                        h,
                        v.len(),
                    );
                    let mut c: Vec<usize> = Vec::new();
                    if let Some(sels) = self.map.columns.get("time") {
                        for s in sels {
                            let i = match s {
                                ColumnSel::Number(n) => (*n as usize).checked_sub(1),
                                ColumnSel::Name(n) => h.find(n),
                            };
                            c.extend(i);
                        }
                    } else {
                        // a guessed date and time of day are joined, as a mapping would
                        c.extend((0..roles.len()).filter(|&i| roles[i] == Some("time")));
                    }
                    c
                });
                if self.kind == Some(LogKind::TotalStation) {
                    let (map, mapped, kind, axes) = (&self.map, self.mapped, self.kind, self.axes);
                    let pc = *self.point_col.get_or_insert_with(|| {
                        let roles = Inspector::roles_for(map, mapped, kind, axes, h, v.len());
                        roles.iter().position(|r| *r == Some("point"))
                    });
                    point = pc.and_then(|i| v.get(i)).filter(|p| !p.is_empty()).cloned();
                }
                let t: Vec<&str> = cols
                    .iter()
                    .filter_map(|&i| v.get(i).map(|s| s.as_str()))
                    .collect();
                let t = (!t.is_empty() && t.len() == cols.len()).then(|| t.join(" "));
                (t, Ok(v.clone()))
            }
            (Err(e), _) => (None, Err(*e)),
        };
        if let Some(t) = time_text {
            let dc = h.dialect.decimal_comma;
            match self.map.time.read(&t, dc, &mut self.time) {
                Some(p) => {
                    let text = match p.kind {
                        super::time::TimeKind::Numeric => format_ns(p.ns),
                        _ if self.map.time.rewrites() => {
                            format_iso(p.ns, self.map.time.zone_s, p.frac_digits)
                        }
                        _ => t.clone(),
                    };
                    self.time_kind.get_or_insert(p.kind.as_str());
                    if let Some(pt) = point.take() {
                        self.order_rows.push((pt, p.ns));
                    }
                    if self.first_time.is_none() {
                        self.first_time = Some(text.clone());
                    }
                    self.last_time = Some(text);
                }
                None => self.unreadable += 1,
            }
        }
        if self.first.len() < FIRST_ROWS {
            self.first.push(match fields {
                Ok(f) => InspectRow {
                    line,
                    fields: Some(
                        f.into_iter()
                            .map(|s| super::reader::quote_field(&s))
                            .collect(),
                    ),
                    problem: None,
                },
                Err(e) => InspectRow {
                    line,
                    fields: None,
                    problem: Some(e.to_string()),
                },
            });
        }
    }

    fn roles_for(
        map: &LogMapping,
        mapped: bool,
        kind: Option<LogKind>,
        axes: AxisNames,
        h: &Header,
        width: usize,
    ) -> Vec<Option<&'static str>> {
        let tmp = Inspector {
            map: map.clone(),
            mapped,
            kind,
            axes,
            width,
            ..Inspector::new(kind, None)
        };
        tmp.roles(h)
    }

    /// Ends the log and gives the findings.
    pub fn finish(mut self) -> Result<Inspection, PipelineError> {
        let mut csv = std::mem::take(&mut self.csv);
        let r = csv.finish_records(&mut |h, line, f| self.record(h, line, f));
        r.map_err(|e| header_error(e.line, e.reason))?;
        let Some(h) = csv.header().cloned() else {
            return Err(PipelineError::NoHeader {
                file: "the log".into(),
            });
        };
        Ok(self.findings(&h))
    }

    /// What was found in the records so far, under header `h`.
    pub(super) fn findings(mut self, h: &Header) -> Inspection {
        let kind = self.kind.unwrap_or(LogKind::TotalStation);
        self.kind = Some(kind);
        let roles = if self.map.nivel {
            vec![Some("time"), None, Some("pitch"), Some("roll")]
        } else {
            self.roles(h)
        };
        let columns = roles
            .iter()
            .enumerate()
            .map(|(i, r)| ColumnInfo {
                number: i + 1,
                name: if self.map.nivel {
                    Some(["time", "node", "X", "Y"][i].to_string())
                } else {
                    h.present.then(|| h.names.get(i).cloned()).flatten()
                },
                role: *r,
            })
            .collect();
        Inspection {
            log: kind.key(),
            delimiter: match h.dialect.delimiter {
                Delimiter::Byte(b) => (b as char).to_string(),
                Delimiter::Whitespace => "whitespace".into(),
                Delimiter::Line => "nivel".into(),
            },
            decimal: if self.comma { "," } else { "." },
            header: h.present,
            header_line: h.present.then_some(h.line),
            columns,
            mapped: self.mapped,
            time_kind: self.time_kind,
            first_time: self.first_time,
            last_time: self.last_time,
            rows: self.rows,
            unreadable_times: self.unreadable,
            nodes: self.nodes,
            measuring_order: (kind == LogKind::TotalStation && !self.order_rows.is_empty())
                .then(|| super::cycles::learn_order(&self.order_rows, self.max_gap_ns))
                .flatten(),
            first_rows: self.first,
        }
    }
}

fn header_error(line: u64, reason: LineError) -> PipelineError {
    PipelineError::BadHeader {
        file: "the log".into(),
        line,
        reason,
    }
}

/// Inspects a whole log in memory (the wasm binding; the CLI streams with [`Inspector`]).
/// `project_json`: a project whose `import` mapping of the log is used.
pub fn inspect(
    bytes: &[u8],
    project_json: Option<&str>,
    kind: Option<LogKind>,
) -> Result<Inspection, PipelineError> {
    let mut i = inspector(project_json, kind)?;
    i.push(bytes)?;
    i.finish()
}

/// An [`Inspector`] with the project's mapping of `kind` (guessed when `None`: the
/// inclinometer's when the project maps only that log or its format is `nivel`).
pub fn inspector(
    project_json: Option<&str>,
    kind: Option<LogKind>,
) -> Result<Inspector, PipelineError> {
    let Some(text) = project_json else {
        return Ok(Inspector::new(kind, None));
    };
    let p = super::Project::parse(text)?;
    let imp = p.json.import.clone().unwrap_or_default();
    let kind = kind.or_else(
        || match (imp.total_station.is_some(), imp.inclinometer.is_some()) {
            (false, true) => Some(LogKind::Inclinometer),
            (true, false) => Some(LogKind::TotalStation),
            _ if p.incl_map.nivel => Some(LogKind::Inclinometer),
            _ => None,
        },
    );
    let map = match kind {
        Some(LogKind::Inclinometer) => p.incl_map,
        _ => p.ts_map,
    };
    let mut i = Inspector::new(kind, Some(map));
    i.max_gap_ns = p.max_gap_ns;
    Ok(i)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn role_guesses() {
        let ts = |n| guess_role(n, LogKind::TotalStation);
        assert_eq!(
            [
                "Pt ID",
                "Northing",
                "Easting",
                "Elevation",
                "E",
                "N",
                "Y",
                "X",
                "Hz",
                "V",
                "SD"
            ]
            .map(ts),
            ["point", "x", "y", "z", "y", "x", "y", "x", "hz", "v", "sd"].map(Some)
        );
        assert_eq!(
            ["点号", "东坐标", "北坐标", "高程", "时间", "Date"].map(ts),
            ["point", "y", "x", "z", "time", "time"].map(Some)
        );
        let incl = |n| guess_role(n, LogKind::Inclinometer);
        assert_eq!(
            [
                "X-Tilt",
                "Y-Tilt",
                "Pitch (deg)",
                "roll_mrad",
                "Time",
                "Temp_C"
            ]
            .map(incl),
            [
                Some("pitch"),
                Some("roll"),
                Some("pitch"),
                Some("roll"),
                Some("time"),
                None
            ]
        );
    }

    #[test]
    fn header_less_log_through_a_mapping() {
        let p = r#"{"calibration": {"tail_m": [0, 0, 0], "head_m": [0, 7, 0],
            "prisms": [{"name": "P1", "xyz_m": [0, 3, 2]}, {"name": "P2", "xyz_m": [1, 3, 2]}],
            "omega_p_deg": 0, "omega_s_deg": 0, "theta_deg": 0},
            "import": {"inclinometer": {"header": false, "delimiter": "whitespace",
              "columns": {"time": 1, "pitch": 3, "roll": 2}, "time": {"format": "unix_ms"}}}}"#;
        let r = inspect(
            b"1758008718850 0.1 0.2\n1758008719850 0.1 x\n",
            Some(p),
            None,
        )
        .unwrap();
        assert_eq!((r.log, r.header, r.mapped), ("inclinometer", false, true));
        assert_eq!(r.delimiter, "whitespace");
        let roles: Vec<_> = r.columns.iter().map(|c| c.role).collect();
        assert_eq!(roles, [Some("time"), Some("roll"), Some("pitch")]);
        assert_eq!(r.first_time.as_deref(), Some("2025-09-16T07:45:18.850Z"));
        assert_eq!(r.last_time.as_deref(), Some("2025-09-16T07:45:19.850Z"));
        assert_eq!(r.rows, 2);
    }
}
