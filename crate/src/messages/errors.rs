//! The typed messages of the errors that stop a run, a design-axis read or a calibration check
//! (`run.*`, `axis.*`, `landxml.*`, `profile.*`, `alignment.*`, `axis-table.*`, `calibrate.*`,
//! `rings.*`
//! codes of [`super::catalogue`]). Each `message()` renders in English to exactly the error's
//! `Display` text (the CLI's stderr, formats.md "What the CLI prints on stderr"); the app
//! renders the same `{code, params}` in its language. A location (`file`, `line`) is a
//! parameter of the outer message; numbers a `Display` prints with fixed decimals are given as
//! that text (data).

use super::{Message, Param};
use crate::calibrate::{CalibrateError, LogCheckError};
use crate::design_axis::{
    AlignmentError, AxisWarning, CurveProblem, DesignAxisError, LandXmlError, PointTableError,
    ProfileError,
};
use crate::pipeline::import::MappingProblem;
use crate::pipeline::timefmt::TimeFormatError;
use crate::pipeline::{LineError, PipelineError, ProjectProblem, RingReason, RingsError};

/// One copy of the construction for the few hundred messages below (keeps the wasm small).
#[inline(never)]
fn m(code: &str) -> Message {
    Message::new(code)
}

/// A header's column names as the messages list them; none: a nested `run.no-columns`.
fn columns(names: &[String]) -> Param {
    if names.is_empty() {
        m("run.no-columns").into()
    } else {
        names.join(", ").into()
    }
}

impl LineError {
    /// The rejected-row codes of a whole line (`line-too-long`, `invalid-utf8`, `open-quote`).
    pub fn message(&self) -> Message {
        m(match self {
            LineError::TooLong => "line-too-long",
            LineError::InvalidUtf8 => "invalid-utf8",
            LineError::OpenQuote => "open-quote",
        })
    }
}

impl ProjectProblem {
    /// `{key}: {problem}` (`project.problem-at`), the problem being the `project.*` message.
    pub fn message(&self) -> Message {
        m("project.problem-at")
            .with("key", self.key.as_str())
            .with("problem", self.problem.message())
    }
}

impl PipelineError {
    /// The typed message (`run.*`).
    pub fn message(&self) -> Message {
        match self {
            PipelineError::Project(d) => m("run.project").with("detail", d.message()),
            PipelineError::InvalidProject(ps) => m("run.invalid-project").with(
                "problems",
                Param::List(ps.iter().map(ProjectProblem::message).collect()),
            ),
            PipelineError::ProjectSyntax { key, message } if key.is_empty() => {
                m("run.project").with("detail", message.message())
            }
            PipelineError::ProjectSyntax { key, message } => m("run.project-key")
                .with("key", key.as_str())
                .with("detail", message.message()),
            PipelineError::NoHeader { file } => m("run.no-header").with("file", file.as_str()),
            PipelineError::MissingColumn {
                file,
                line,
                column,
                role,
                header,
            } => match role {
                Some(r) => m("run.missing-mapped-column").with("role", *r),
                None => m("run.missing-column"),
            }
            .with("file", file.as_str())
            .with("line", *line)
            .with("column", column.as_str())
            .with("header", columns(header)),
            PipelineError::BadHeader { file, line, reason } => m("run.bad-header")
                .with("file", file.as_str())
                .with("line", *line)
                .with("reason", reason.message()),
            PipelineError::NoStation { file, line, header } => m("run.no-station")
                .with("file", file.as_str())
                .with("line", *line)
                .with("header", columns(header)),
            PipelineError::TimeFormatMatchesNothing {
                file,
                format,
                samples,
            } => m("run.time-format-matches-nothing")
                .with("file", file.as_str())
                .with("format", format.as_str())
                .with(
                    "samples",
                    samples
                        .iter()
                        .map(|s| format!("'{s}'"))
                        .collect::<Vec<_>>()
                        .join(", "),
                ),
            PipelineError::MixedTimeKinds {
                ts_file,
                ts_kind,
                incl_file,
                incl_kind,
            } => m("run.mixed-time-kinds")
                .with("ts_file", ts_file.as_str())
                .with("ts_kind", *ts_kind)
                .with("incl_file", incl_file.as_str())
                .with("incl_kind", *incl_kind),
            PipelineError::Order(d) => m("run.order").with("detail", *d),
            PipelineError::Write(d) => m("run.write").with("detail", d.as_str()),
            PipelineError::Jobs(e) => e.message(),
        }
    }
}

impl crate::pipeline::JobCodecError {
    /// The typed message (`run.jobs-*`).
    pub fn message(&self) -> Message {
        use crate::pipeline::JobCodecError as E;
        match self {
            E::Truncated { at } => m("run.jobs-truncated").with("at", *at),
            E::Tag { what, tag, at } => m("run.jobs-tag")
                .with("what", *what)
                .with("tag", u64::from(*tag))
                .with("at", *at),
            E::Utf8 { at } => m("run.jobs-utf8").with("at", *at),
        }
    }
}

impl RingsError {
    /// The typed message (`rings.*`; a row's number problem is the log rows' reason code).
    pub fn message(&self) -> Message {
        match self {
            RingsError::NoHeader { path } => m("rings.no-header").with("file", path.as_str()),
            RingsError::MissingColumn { path, line, column } => m("rings.missing-column")
                .with("file", path.as_str())
                .with("line", *line)
                .with("column", column.as_str()),
            RingsError::Row {
                path,
                line,
                column,
                reason,
            } => m("rings.row")
                .with("file", path.as_str())
                .with("line", *line)
                .with("column", column.as_str())
                .with("reason", reason.message()),
            RingsError::Empty { path } => m("rings.empty").with("file", path.as_str()),
        }
    }
}

impl RingReason {
    /// The typed message of a rings-file row's problem.
    pub fn message(&self) -> Message {
        match self {
            RingReason::Field(r) => r.message(),
            RingReason::Header(e) => m("rings.header").with("reason", e.message()),
            RingReason::Missing => m("rings.missing"),
            RingReason::SameChainage {
                name,
                other,
                other_line,
                chainage_m,
            } => m("rings.same-chainage")
                .with("name", name.as_str())
                .with("other", other.as_str())
                .with("other_line", *other_line)
                .with("chainage_m", *chainage_m),
        }
    }
}

impl DesignAxisError {
    /// `{file}:{line}: {reason}` (`axis.error-at`).
    pub fn message(&self) -> Message {
        let reason = match self {
            DesignAxisError::LandXml { reason, .. } => reason.message(),
            DesignAxisError::PointTable { reason, .. } => reason.message(),
        };
        m("axis.error-at")
            .with("file", self.path())
            .with("line", self.line())
            .with("reason", reason)
    }
}

impl AxisWarning {
    /// `{file}:{line}: warning: {reason}` (`axis.warning-at`).
    pub fn located_message(&self) -> Message {
        m("axis.warning-at")
            .with("file", self.path.as_str())
            .with("line", self.line)
            .with("reason", self.message.clone())
    }
}

impl LandXmlError {
    /// The typed message (`landxml.*`).
    pub fn message(&self) -> Message {
        use LandXmlError as E;
        let at = |code: &str, element: &str, station: &dyn std::fmt::Display| {
            m(code)
                .with("element", element)
                .with("station", station.to_string())
        };
        match self {
            E::Xml(d) => m("landxml.xml").with("detail", d.message()),
            E::NotUtf8 => m("landxml.not-utf8"),
            E::TooDeep(n) => m("landxml.too-deep").with("levels", *n),
            E::NoAlignment => m("landxml.no-alignment"),
            E::AlignmentNotFound { name, names } => {
                let names: Param = if names.is_empty() {
                    m("landxml.no-named-alignment").into()
                } else {
                    names
                        .iter()
                        .map(|n| format!("'{n}'"))
                        .collect::<Vec<_>>()
                        .join(", ")
                        .into()
                };
                m("landxml.alignment-not-found")
                    .with("name", name.as_str())
                    .with("names", names)
            }
            E::UnknownUnit(u) => m("landxml.unknown-unit").with("unit", u.as_str()),
            E::MissingElement { parent, child } => m("landxml.missing-element")
                .with("parent", parent.as_str())
                .with("child", child.as_str()),
            E::MissingAttribute { element, attribute } => m("landxml.missing-attribute")
                .with("element", element.as_str())
                .with("attribute", attribute.as_str()),
            E::BadNumber {
                element,
                what,
                text,
            } => m("landxml.bad-number")
                .with("element", element.as_str())
                .with("what", what.as_str())
                .with("text", text.as_str()),
            E::NotPositive {
                element,
                station,
                what,
                value,
            } => at("landxml.not-positive", element, station)
                .with("what", what.as_str())
                .with("value", value.to_string()),
            E::RadiusTooSmall {
                element,
                station,
                what,
                value,
            } => at("landxml.radius-too-small", element, station)
                .with("what", what.as_str())
                .with("value", value.to_string()),
            E::TooMuchTurning {
                element,
                station,
                turn_deg,
            } => at("landxml.too-much-turning", element, station)
                .with("turn", format!("{turn_deg:.1}")),
            E::BadRot { element, value } => m("landxml.bad-rot")
                .with("element", element.as_str())
                .with("value", value.as_str()),
            E::UnsupportedSpiral(k) => m("landxml.unsupported-spiral").with("kind", k.as_str()),
            E::UnsupportedElement(e) => {
                m("landxml.unsupported-element").with("element", e.as_str())
            }
            E::Shape {
                element,
                station,
                which,
                basis,
                gap_mm,
            } => at("landxml.shape", element, station)
                .with("which", *which)
                .with("basis", *basis)
                .with("gap", format!("{gap_mm:.3}")),
            E::Gap {
                element,
                station,
                previous,
                gap_mm,
            } => at("landxml.gap", element, station)
                .with("previous", previous.as_str())
                .with("gap", format!("{gap_mm:.3}")),
            E::StationMismatch {
                element,
                given,
                computed,
            } => m("landxml.station-mismatch")
                .with("element", element.as_str())
                .with("given", given.to_string())
                .with("computed", computed.to_string()),
            E::StaEquationOrder(s) => {
                m("landxml.sta-equation-order").with("station", s.to_string())
            }
            E::CircLength {
                station,
                given,
                arc,
                tangent,
            } => m("landxml.circ-length")
                .with("station", station.to_string())
                .with("given", given.to_string())
                .with("arc", arc.to_string())
                .with("tangent", tangent.to_string()),
            E::Profile {
                element,
                station,
                reason,
            } => at("landxml.profile", element, station).with("reason", reason.message()),
            E::ProfileWhole(r) => m("landxml.profile-whole").with("reason", r.message()),
            E::Alignment(a) => a.message(),
        }
    }
}

impl ProfileError {
    /// The typed message (`profile.*`).
    pub fn message(&self) -> Message {
        match self {
            ProfileError::TooFewPvis(n) => m("profile.too-few-pvis").with("found", *n),
            ProfileError::NonFinite { .. } => m("profile.non-finite"),
            ProfileError::NotIncreasing { index, .. } => {
                m("profile.not-increasing").with("point", index + 1)
            }
            ProfileError::CurveAtEnd { .. } => m("profile.curve-at-end"),
            ProfileError::BadCurve { reason, .. } => m(match reason {
                CurveProblem::ParaLength => "profile.bad-curve.para-length",
                CurveProblem::CircRadius => "profile.bad-curve.circ-radius",
                CurveProblem::CircLength => "profile.bad-curve.circ-length",
                CurveProblem::CircNeither => "profile.bad-curve.circ-neither",
            }),
            ProfileError::Overlap { .. } => m("profile.overlap"),
            ProfileError::LengthMismatch {
                given,
                arc,
                tangent,
                ..
            } => m("profile.length-mismatch")
                .with("given", format!("{given:.4}"))
                .with("arc", format!("{arc:.4}"))
                .with("tangent", format!("{tangent:.4}")),
        }
    }
}

impl AlignmentError {
    /// The typed message (`alignment.*`).
    pub fn message(&self) -> Message {
        match self {
            AlignmentError::Empty => m("alignment.empty"),
            AlignmentError::BadLength { index, length } => m("alignment.bad-length")
                .with("index", *index)
                .with("length", *length),
            AlignmentError::NonFinite { index, what } => m("alignment.non-finite")
                .with("index", *index)
                .with("what", *what),
            AlignmentError::RadiusTooSmall { index, radius_m } => m("alignment.radius-too-small")
                .with("index", *index)
                .with("radius", *radius_m),
            AlignmentError::TooMuchTurning { index, turn_deg } => m("alignment.too-much-turning")
                .with("index", *index)
                .with("turn", format!("{turn_deg:.1}")),
        }
    }
}

impl PointTableError {
    /// The typed message (`axis-table.*`).
    pub fn message(&self) -> Message {
        use PointTableError as E;
        match self {
            E::NotUtf8 => m("axis-table.not-utf8"),
            E::NoHeader => m("axis-table.no-header"),
            E::MissingColumn(c) => m("axis-table.missing-column").with("column", *c),
            E::DuplicateColumn(c) => m("axis-table.duplicate-column").with("column", c.as_str()),
            E::MissingField(f) => m("axis-table.missing-field").with("field", f.as_str()),
            E::BadNumber { column, text } => m("axis-table.bad-number")
                .with("column", column.as_str())
                .with("text", text.as_str()),
            E::TooManyFields => m("axis-table.too-many-fields"),
            E::NotIncreasing(c) => m("axis-table.not-increasing").with("chainage", *c),
            E::ZeroSegment => m("axis-table.zero-segment"),
            E::TooFewRows(n) => m("axis-table.too-few-rows").with("found", *n),
            E::LineTooLong => m("line-too-long"),
            E::Csv(d) => m("axis-table.csv").with("detail", d.as_str()),
        }
    }
}

impl TimeFormatError {
    /// The typed message (`mapping.time-format.*`).
    pub fn message(&self) -> Message {
        match self {
            TimeFormatError::UnknownDirective { format, directive } => {
                m("mapping.time-format.unknown")
                    .with("format", format.as_str())
                    .with("directive", directive.as_str())
            }
            TimeFormatError::PartialDate { format } => {
                m("mapping.time-format.partial-date").with("format", format.as_str())
            }
            TimeFormatError::NoDateOrHour { format } => {
                m("mapping.time-format.no-date-or-hour").with("format", format.as_str())
            }
        }
    }
}

impl MappingProblem {
    /// The typed message (`mapping.*`: `mapping.` and [`MappingProblem::code`], the two
    /// wordings of `not-a-column` and of `other-log-option` apart).
    pub fn message(&self) -> Message {
        let mut msg = match self {
            MappingProblem::NotAColumn { time: true } => m("mapping.not-a-time-column"),
            MappingProblem::OtherLog { of } if *of == "total_station" => {
                m("mapping.total-station-option")
            }
            MappingProblem::OtherLog { .. } => m("mapping.inclinometer-option"),
            MappingProblem::Sign(v) => return m("mapping.not-a-sign").with("value", *v),
            MappingProblem::TimeFormat(e) => return e.message(),
            MappingProblem::Json(t) => return m("mapping.json").with("value", t.message()),
            other => m(&format!("mapping.{}", other.code())),
        };
        if !matches!(
            self,
            MappingProblem::NotAColumn { .. } | MappingProblem::OtherLog { .. }
        ) {
            for (k, v) in self.params() {
                msg = msg.with(k, v);
            }
        }
        msg
    }
}

impl CalibrateError {
    /// The typed message (`calibrate.*`, or the cycle's `cycle.*`).
    pub fn message(&self) -> Message {
        match self {
            CalibrateError::TooFewCycles { found, needed } => m("calibrate.too-few-cycles")
                .with("found", *found)
                .with("needed", *needed),
            CalibrateError::Model1 => m("calibrate.model-1"),
            CalibrateError::Singular => m("calibrate.singular"),
            CalibrateError::NotPositiveDefinite => m("calibrate.not-positive-definite"),
            CalibrateError::ImpossibleReadings => m("calibrate.impossible-readings"),
            CalibrateError::NotConverged(n) => m("calibrate.not-converged").with("iterations", *n),
            CalibrateError::Core(e) => e.message(),
        }
    }
}

impl LogCheckError {
    /// The typed message of the pipeline's or the check's error.
    pub fn message(&self) -> Message {
        match self {
            LogCheckError::Pipeline(e) => e.message(),
            LogCheckError::Calibrate(e) => e.message(),
        }
    }
}

#[cfg(test)]
#[path = "errors_tests.rs"]
mod tests;
