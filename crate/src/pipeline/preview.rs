//! The app's import preview (formats.md "Import mapping"): a candidate mapping of one log, read
//! by the pipeline's own row readers over the log's first [`PREVIEW_ROWS`] data rows. It says how
//! many rows read cleanly, the first problems (typed: [`Reason::code`] and its parameters), the
//! first rows as the file has them and as they were read, the roles of the columns (the
//! mapping's and the name guesses), and a total-station log's learned measuring order. No rule
//! here is new: the rows go through [`TsRows`] / [`InclRows`] exactly as in a run, so what the
//! preview counts clean is what `shieldpose solve` accepts with the same project file.

use super::import::{LogImportJson, LogKind, LogMapping, MappingError, MappingProblem};
use super::inspect::{guess_roles, AxisNames, Inspection, Inspector};
use super::reader::{ChunkedCsv, Fields, Header};
use super::reason::Rejection;
use super::rows::{FileState, InclRows, PolarReading, TsRows};
use super::serde_text::{key_path_at, SerdeText};
use super::time::{format_ns, TimeKind};
use super::timefmt::{format_iso, TimeFormat};
use super::{PipelineError, Project};
use crate::polar::PolarSetup;
use nalgebra::Vector3;
use serde::Serialize;

/// Data rows the preview reads.
pub const PREVIEW_ROWS: usize = 1000;
/// Problems listed.
pub const PREVIEW_PROBLEMS: usize = 20;
/// Rows shown.
pub const SHOWN_ROWS: usize = 20;

/// A rejected row, typed for translation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PreviewProblem {
    pub line: u64,
    /// As the file spells it (`-` for the whole row).
    pub column: String,
    /// [`super::reason::Reason::code`].
    pub code: &'static str,
    /// The English text (formats.md's REASON).
    pub reason: String,
    /// The values in the text, by name: the catalogue's parameters of the code
    /// ([`super::reason::Reason::message`]; the app renders `{code, params}` with `messageText`).
    pub params: std::collections::BTreeMap<String, crate::messages::Param>,
}

impl From<&Rejection> for PreviewProblem {
    fn from(r: &Rejection) -> Self {
        PreviewProblem {
            line: r.line,
            column: r.column.clone(),
            code: r.reason.code(),
            reason: r.reason.to_string(),
            params: r.reason.message().params,
        }
    }
}

/// A row as read: the values the run takes from it (metres and degrees).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReadValues {
    /// As written in the outputs.
    pub time: String,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub point: Option<String>,
    /// Total station: x (northing), y (easting), z, m.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub xyz_m: Option<[f64; 3]>,
    /// Inclinometer: pitch and roll readings (after swap and signs), degrees.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reading_deg: Option<[f64; 2]>,
}

/// One of the first rows: as read, or why not.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PreviewRow {
    pub line: u64,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub read: Option<ReadValues>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub problem: Option<PreviewProblem>,
}

/// A problem that stops the reading (a mapped column the header lacks, a polar log without a
/// station, a time pattern that matches nothing, an unreadable header).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PreviewFailure {
    /// `missing-column`, `no-station`, `time-format-matches-nothing`, `no-header`,
    /// `bad-header` or `other`.
    pub code: &'static str,
    pub message: String,
    /// The error typed (`run.*` of `crate::messages`: the app shows it in its language).
    pub detail: crate::messages::Message,
}

impl From<&PipelineError> for PreviewFailure {
    fn from(e: &PipelineError) -> Self {
        let code = match e {
            PipelineError::MissingColumn { .. } => "missing-column",
            PipelineError::NoStation { .. } => "no-station",
            PipelineError::TimeFormatMatchesNothing { .. } => "time-format-matches-nothing",
            PipelineError::NoHeader { .. } => "no-header",
            PipelineError::BadHeader { .. } => "bad-header",
            _ => "other",
        };
        let detail = e.message();
        PreviewFailure {
            code,
            // the catalogue's English is the `Display` text (tested in `messages::errors`)
            message: detail.to_string(),
            detail,
        }
    }
}

/// What the preview found.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Preview {
    /// The log as the candidate mapping reads it: dialect, columns with the mapping's roles,
    /// times, the first rows' fields, the learned measuring order.
    pub inspection: Inspection,
    /// The role guessed from each header name (no header: none).
    pub guess: Vec<Option<&'static str>>,
    /// Data rows read (at most [`PREVIEW_ROWS`]) and of those read cleanly.
    pub rows_read: usize,
    pub rows_clean: usize,
    /// The first [`PREVIEW_PROBLEMS`] rejected rows.
    pub problems: Vec<PreviewProblem>,
    /// The first [`SHOWN_ROWS`] rows as read.
    pub rows: Vec<PreviewRow>,
    /// Problems of the mapping itself (each at its key path): nothing is read then.
    pub mapping_errors: Vec<MappingError>,
    /// Why reading stopped.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub failure: Option<PreviewFailure>,
    /// Whether the whole project was valid and used (point names checked against the
    /// calibration's prisms, the polar setup, `inclinometer.range_deg`, `cycles.max_gap_s`).
    /// Without it every point name is accepted and a polar log is reduced from a station at
    /// 0, 0, 0 with orientation 0.
    pub project_used: bool,
    /// The project's problem when it was not used.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub project_error: Option<String>,
}

/// The settings the readers take from the project.
struct Context {
    map: LogMapping,
    prisms: Option<Vec<String>>,
    use_station: bool,
    polar: Option<PolarReading>,
    range_deg: f64,
    max_gap_ns: i64,
}

/// Previews `import.<kind>` of `project_json` (the project file as the app would store it)
/// on the head of a log. `file` is the log's name, as the messages name it (`FILE:LINE: …`,
/// as a run names it); `axes` is how the name guesses read X and Y.
pub fn preview(
    bytes: &[u8],
    file: &str,
    kind: LogKind,
    project_json: &str,
    axes: AxisNames,
) -> Preview {
    let (ctx, mapping_errors, project_error) = context(kind, project_json);
    let project_used = project_error.is_none() && mapping_errors.is_empty();
    let mut inspector = Inspector::new(Some(kind), Some(ctx.map.clone()));
    inspector.set_max_gap_ns(ctx.max_gap_ns);
    let mut csv = ChunkedCsv::with_options(ctx.map.read);
    let mut reader = Reader::None;
    let mut st = FileState::default();
    let mut rows = Vec::new();
    let mut failure: Option<PipelineError> = None;
    let ok = mapping_errors.is_empty();
    let prism_index = |name: &str| match &ctx.prisms {
        Some(p) => p.iter().position(|n| n == name),
        None => Some(0),
    };
    let mut on = |h: &Header, line: u64, f: Fields<'_>| {
        if st.read >= PREVIEW_ROWS || failure.is_some() {
            return;
        }
        let before = st.read;
        if ok {
            if let Reader::None = reader {
                match Reader::new(kind, file, h, &ctx) {
                    Ok(r) => reader = r,
                    Err(e) => {
                        failure = Some(e);
                        return;
                    }
                }
            }
            let read = match &reader {
                Reader::Ts(r) => {
                    r.read_fields(&mut st, line, f, &prism_index)
                        .map(|r| ReadValues {
                            time: r.time.text,
                            point: Some(r.point),
                            xyz_m: Some([r.xyz.x, r.xyz.y, r.xyz.z]),
                            reading_deg: None,
                        })
                }
                Reader::Incl(r) => r.read_fields(&mut st, line, f).map(|r| ReadValues {
                    time: match r.kind {
                        TimeKind::Numeric => format_ns(r.ns),
                        _ => format_iso(r.ns, ctx.map.time.zone_s, 3),
                    },
                    point: None,
                    xyz_m: None,
                    reading_deg: Some(r.reading),
                }),
                Reader::None => None,
            };
            if st.read == before {
                // a Nivel line of another node, or without a response
                return;
            }
            if rows.len() < SHOWN_ROWS {
                let problem = match read {
                    Some(_) => None,
                    None => st.rejections.last().map(PreviewProblem::from),
                };
                rows.push(PreviewRow {
                    line,
                    read,
                    problem,
                });
            }
        } else {
            st.read += 1;
        }
        inspector.record(h, line, f);
    };
    let r = csv
        .push_records(bytes, &mut on)
        .and_then(|_| csv.finish_records(&mut on));
    let header = csv.header().cloned();
    let mut failure = match (r, failure) {
        (_, Some(e)) => Some(e),
        (Err(e), None) => Some(PipelineError::BadHeader {
            file: file.into(),
            line: e.line,
            reason: e.reason,
        }),
        _ => None,
    };
    let Some(h) = header else {
        let e = PipelineError::NoHeader { file: file.into() };
        return Preview {
            inspection: Inspector::new(Some(kind), None).findings(&Header {
                names: Vec::new(),
                line: 0,
                dialect: super::reader::Dialect {
                    delimiter: super::reader::Delimiter::Byte(b','),
                    decimal_comma: false,
                },
                present: false,
            }),
            guess: Vec::new(),
            rows_read: 0,
            rows_clean: 0,
            problems: Vec::new(),
            rows: Vec::new(),
            mapping_errors,
            failure: Some(PreviewFailure::from(failure.as_ref().unwrap_or(&e))),
            project_used,
            project_error,
        };
    };
    if failure.is_none() && ok {
        // a header without data rows still has its columns checked; a pattern that matches
        // no row stops a run
        if let Reader::None = reader {
            if let Err(e) = Reader::new(kind, file, &h, &ctx) {
                failure = Some(e);
            }
        }
        if !matches!(ctx.map.time.format, TimeFormat::Auto)
            && !st.time_read
            && !st.time_failures.is_empty()
        {
            failure = Some(PipelineError::TimeFormatMatchesNothing {
                file: file.into(),
                format: format!("{}", ctx.map.time.format),
                samples: st.time_failures.clone(),
            });
        }
    }
    let guess = if h.present {
        guess_roles(&h.names, kind, axes)
    } else {
        Vec::new()
    };
    let rows_clean = if ok && failure.is_none() {
        st.accepted
    } else {
        0
    };
    Preview {
        inspection: inspector.findings(&h),
        guess,
        rows_read: st.read,
        rows_clean,
        problems: st
            .rejections
            .iter()
            .take(PREVIEW_PROBLEMS)
            .map(PreviewProblem::from)
            .collect(),
        rows,
        mapping_errors,
        failure: failure.as_ref().map(PreviewFailure::from),
        project_used,
        project_error,
    }
}

enum Reader {
    None,
    Ts(TsRows),
    Incl(InclRows),
}

impl Reader {
    fn new(kind: LogKind, file: &str, h: &Header, ctx: &Context) -> Result<Reader, PipelineError> {
        Ok(match kind {
            LogKind::TotalStation => {
                Reader::Ts(TsRows::new(file, h, &ctx.map, ctx.use_station, ctx.polar)?)
            }
            LogKind::Inclinometer => Reader::Incl(InclRows::new(file, h, &ctx.map, ctx.range_deg)?),
        })
    }
}

/// The mapping of `kind` and the readers' settings: from the project when it is valid, else
/// the mapping alone (with its problems) and lenient defaults.
fn context(kind: LogKind, project_json: &str) -> (Context, Vec<MappingError>, Option<String>) {
    let mut ctx = Context {
        map: LogMapping::default(),
        prisms: None,
        use_station: false,
        polar: None,
        range_deg: crate::settings::DEFAULT_RANGE_DEG,
        max_gap_ns: 120_000_000_000,
    };
    let value: serde_json::Value = match serde_json::from_str(project_json) {
        Ok(v) => v,
        Err(e) => return (ctx, Vec::new(), Some(format!("invalid project file: {e}"))),
    };
    let mut mapping_errors = Vec::new();
    if let Some(j) = value.get("import").and_then(|i| i.get(kind.key())) {
        // parsed from its text (not `from_value`): the project reader's instantiation of the
        // mapping's deserialisation, not a second one in the wasm (issue 12); serde's message
        // typed, without the position in that text (as `from_value` gives it), at the key path
        // of that position
        let text = j.to_string();
        match serde_json::from_str::<LogImportJson>(&text) {
            Ok(j) => {
                // an invalid mapping still says how to split the rows for the table
                let (m, e) = LogMapping::read_json(kind, &j);
                ctx.map = m;
                mapping_errors = e;
            }
            Err(e) => {
                let m = e.to_string();
                let at = format!(" at line {} column {}", e.line(), e.column());
                let m = m.strip_suffix(&at).map(str::to_string).unwrap_or(m);
                let detail = SerdeText::parse(&m);
                let mut key = format!("import.{}", kind.key());
                let inner = key_path_at(&text, e.line(), e.column(), &detail);
                if !inner.is_empty() {
                    key = format!("{key}.{inner}");
                }
                mapping_errors.push(MappingError {
                    key,
                    problem: MappingProblem::Json(detail),
                });
            }
        }
    }
    match Project::parse(project_json) {
        Ok(p) => {
            let prisms = p.setup.frame.prisms.iter().map(|q| q.name.clone());
            ctx.prisms = Some(prisms.collect());
            ctx.use_station = p.is_polar();
            ctx.polar = p.polar;
            ctx.range_deg = p.json.inclinometer.range_deg;
            ctx.max_gap_ns = p.max_gap_ns;
            (ctx, mapping_errors, None)
        }
        Err(e) => {
            if ctx.map.polar() {
                ctx.polar = Some(PolarReading {
                    setup: PolarSetup {
                        orientation_deg: 0.0,
                        instrument_height_m: 0.0,
                        target_height_m: 0.0,
                        refraction_k: Some(super::project::DEFAULT_REFRACTION_K),
                        scale_factor: 1.0,
                    },
                    station: Some(Vector3::zeros()),
                });
            }
            (ctx, mapping_errors, Some(e.to_string()))
        }
    }
}

/// `AxisNames` from its name (`north_east`, the default, or `east_north`).
pub fn axes_of(name: Option<&str>) -> AxisNames {
    name.and_then(AxisNames::parse).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The mapping read from its text gives the message `from_value` gives (no position).
    #[test]
    fn mapping_json_error_is_the_from_value_message() {
        for bad in [
            r#"{"header": "yes"}"#,
            r#"{"skip_lines": -1}"#,
            r#"{"colums": {}}"#,
            r#"{"delimiter": 5}"#,
        ] {
            let project = format!(r#"{{"import": {{"total_station": {bad}}}}}"#);
            let (_, errors, _) = context(LogKind::TotalStation, &project);
            let v: serde_json::Value = serde_json::from_str(bad).unwrap();
            let want = serde_json::from_value::<LogImportJson>(v).unwrap_err();
            assert_eq!(want.line(), 0, "{bad}");
            let got: Vec<_> = errors
                .iter()
                .filter_map(|e| match &e.problem {
                    MappingProblem::Json(m) => Some(m.to_string()),
                    _ => None,
                })
                .collect();
            assert_eq!(got, vec![want.to_string()], "{bad}");
            assert!(!got[0].contains(" at line "), "{bad}: {}", got[0]);
        }
    }

    /// A malformed block is typed (serde's English read back as data) at its key path.
    #[test]
    fn mapping_json_error_is_typed_at_its_key_path() {
        let one = |block: &str| {
            let project = format!(r#"{{"import": {{"inclinometer": {block}}}}}"#);
            let (_, mut errors, _) = context(LogKind::Inclinometer, &project);
            assert_eq!(errors.len(), 1, "{block}");
            let e = errors.remove(0);
            match e.problem {
                MappingProblem::Json(t) => (e.key, t),
                p => panic!("{block}: {p:?}"),
            }
        };
        let (key, t) = one(r#"{"header": "yes"}"#);
        assert_eq!(key, "import.inclinometer.header");
        assert_eq!(
            t,
            SerdeText::InvalidType {
                found: crate::pipeline::Found {
                    kind: "string".into(),
                    value: Some("\"yes\"".into())
                },
                expected: "a boolean".into()
            }
        );
        let (key, t) = one(r#"{"time": {"zone": "+01:00", "fromat": "%H"}}"#);
        assert_eq!(key, "import.inclinometer.time.fromat");
        assert_eq!(
            t,
            SerdeText::UnknownField {
                field: "fromat".into(),
                known: vec!["format".into(), "zone".into(), "date".into()]
            }
        );
        let (key, t) = one(r#"{"skip_lines": -1}"#);
        assert_eq!(key, "import.inclinometer.skip_lines");
        assert!(matches!(t, SerdeText::InvalidValue { ref expected, .. } if expected == "u64"));
    }
}
