//! The typed messages of the errors that stop a run, a design-axis read or a calibration check
//! (`run.*`, `axis.*`, `landxml.*`, `profile.*`, `alignment.*`, `axis-table.*`, `calibrate.*`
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
use crate::pipeline::{LineError, PipelineError, ProjectProblem};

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
            E::Xml(d) => m("landxml.xml").with("detail", d.as_str()),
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
mod tests {
    use super::*;
    use crate::design_axis::{LinearUnit, Station};
    use crate::messages::Lang;
    use crate::pipeline::{ProjectInvalid, ProjectProblemKind, SyntaxError, SyntaxKind};

    /// Every code in the message (nested ones too) has a template.
    fn assert_known(m: &Message) {
        assert!(Message::is_known(&m.code), "no template for {}", m.code);
        for p in m.params.values() {
            match p {
                Param::Msg(n) => assert_known(n),
                Param::List(ns) => ns.iter().for_each(assert_known),
                _ => {}
            }
        }
    }

    /// English is the `Display` text, Chinese differs and every code is in the catalogue.
    fn check(m: Message, display: String) {
        assert_known(&m);
        assert_eq!(m.render(Lang::En), display, "{}", m.code);
        assert_ne!(m.render(Lang::Zh), display, "{}", m.code);
    }

    fn st(m: f64) -> Station {
        Station {
            m,
            unit: LinearUnit::Meter,
        }
    }

    #[test]
    fn pipeline_errors_render_their_display_text() {
        let s = |v: &str| v.to_string();
        let problem = |key: &str, problem| ProjectProblem {
            key: key.into(),
            problem,
        };
        let all = [
            PipelineError::Project(ProjectInvalid::Model(3)),
            PipelineError::Project(ProjectInvalid::Steering {
                key: s("steering.ahead_rings"),
                value: 2.5,
                expected: "an integer from 1 to 1000",
            }),
            PipelineError::Project(ProjectInvalid::MustBe {
                key: s("cycles.margin_s"),
                value: -1.0,
                expected: ">= 0",
            }),
            PipelineError::Project(ProjectInvalid::BothPrecisions),
            PipelineError::Project(ProjectInvalid::PolarNeeds { key: "sigma_d_mm" }),
            PipelineError::Project(ProjectInvalid::NotAPrism {
                index: 1,
                name: s("P9"),
                prisms: vec![s("P1"), s("P2")],
            }),
            PipelineError::Project(ProjectInvalid::ListedTwice {
                index: 2,
                name: s("P1"),
            }),
            PipelineError::Project(ProjectInvalid::Calibration(
                crate::error::CoreError::ZeroLengthShield,
            )),
            PipelineError::Project(ProjectInvalid::Options(
                crate::error::CoreError::InvalidInput(s(
                    "outliers.alpha must be in (0, 1) (got 2)",
                )),
            )),
            PipelineError::InvalidProject(vec![
                problem(
                    "robust.k0",
                    ProjectProblemKind::K0NotBelowK1 { k0: 3.0, k1: 2.5 },
                ),
                problem(
                    "calibration.prisms",
                    ProjectProblemKind::TooFewPrisms { count: 1, min: 2 },
                ),
            ]),
            PipelineError::ProjectSyntax {
                key: String::new(),
                message: SyntaxError {
                    kind: SyntaxKind::Eof,
                    detail: s("EOF while parsing an object"),
                    line: 1,
                    column: 1,
                },
            },
            PipelineError::ProjectSyntax {
                key: s("robust.k0"),
                message: SyntaxError {
                    kind: SyntaxKind::Data,
                    detail: s("invalid type: string \"a\", expected f64"),
                    line: 0,
                    column: 0,
                },
            },
            PipelineError::NoHeader { file: s("ts.csv") },
            PipelineError::MissingColumn {
                file: s("ts.csv"),
                line: 3,
                column: s("Zeit"),
                role: Some("time"),
                header: vec![s("a"), s("b")],
            },
            PipelineError::MissingColumn {
                file: s("ts.csv"),
                line: 1,
                column: s("x"),
                role: None,
                header: vec![],
            },
            PipelineError::BadHeader {
                file: s("incl.csv"),
                line: 2,
                reason: LineError::InvalidUtf8,
            },
            PipelineError::NoStation {
                file: s("ts.csv"),
                line: 1,
                header: vec![s("time"), s("hz")],
            },
            PipelineError::TimeFormatMatchesNothing {
                file: s("ts.csv"),
                format: s("%d.%m.%Y"),
                samples: vec![s("12:00"), s("12:01")],
            },
            PipelineError::MixedTimeKinds {
                ts_file: s("ts.csv"),
                ts_kind: "ISO 8601",
                incl_file: s("incl.csv"),
                incl_kind: "numeric",
            },
            PipelineError::Order("inclinometer before the total station"),
            PipelineError::Write(s("disk full")),
            PipelineError::Jobs(crate::pipeline::JobCodecError::Truncated { at: 17 }),
            PipelineError::Jobs(crate::pipeline::JobCodecError::Tag {
                what: "record",
                tag: 9,
                at: 0,
            }),
            PipelineError::Jobs(crate::pipeline::JobCodecError::Utf8 { at: 40 }),
        ];
        for e in all {
            check(e.message(), e.to_string());
        }
        // serde's own errors, one of each kind: the typed frame gives serde's text in English
        for (text, kind, line, column) in [
            ("{\"model\": 2,,}", SyntaxKind::Syntax, 1, 13),
            ("{\"model\": 2", SyntaxKind::Eof, 1, 11),
            ("{\"modell\": 2}", SyntaxKind::UnknownField, 1, 9),
            ("{\n\"model\": \"two\"}", SyntaxKind::Data, 2, 14),
        ] {
            let serde = serde_json::from_str::<crate::pipeline::ProjectJson>(text).unwrap_err();
            let e = SyntaxError::from_serde(&serde, "");
            assert_eq!((e.kind, e.line, e.column), (kind, line, column), "{text}");
            assert_eq!(e.to_string(), serde.to_string());
            let run = PipelineError::ProjectSyntax {
                key: String::new(),
                message: e,
            };
            check(run.message(), run.to_string());
        }
        let serde =
            serde_json::from_str::<crate::pipeline::ProjectJson>("{\"model\": 2").unwrap_err();
        assert_eq!(
            SyntaxError::from_serde(&serde, "")
                .message()
                .render(Lang::Zh),
            "文件在第 1 行第 11 列意外结束（EOF while parsing an object）"
        );
        let e = PipelineError::Project(ProjectInvalid::NotAPrism {
            index: 1,
            name: s("P9"),
            prisms: vec![s("P1"), s("P2")],
        });
        assert_eq!(
            e.message().render(Lang::Zh),
            "无效的项目文件：cycles.order[1]：\"P9\" 不是标定中的棱镜（棱镜：P1, P2）"
        );
        // the typed parameters are the data, as they are
        let e = PipelineError::MissingColumn {
            file: s("ts.csv"),
            line: 3,
            column: s("Zeit"),
            role: Some("time"),
            header: vec![s("a"), s("b")],
        };
        let m = e.message();
        assert_eq!(m.params["file"], Param::Text(s("ts.csv")));
        assert_eq!(m.params["line"], Param::Num(3.0));
        assert_eq!(
            m.render(Lang::Zh),
            "ts.csv:3：表头中没有映射为 time 的 'Zeit' 列（现有列：a, b）"
        );
    }

    #[test]
    fn design_axis_errors_render_their_display_text() {
        let s = |v: &str| v.to_string();
        let pe = ProfileError::LengthMismatch {
            index: 1,
            given: 10.0,
            arc: 9.87654,
            tangent: 9.5,
        };
        let landxml = [
            LandXmlError::Xml(s("unexpected end of stream")),
            LandXmlError::NotUtf8,
            LandXmlError::TooDeep(256),
            LandXmlError::NoAlignment,
            LandXmlError::AlignmentNotFound {
                name: s("B"),
                names: vec![s("A"), s("C")],
            },
            LandXmlError::AlignmentNotFound {
                name: s("B"),
                names: vec![],
            },
            LandXmlError::UnknownUnit(s("inch")),
            LandXmlError::MissingElement {
                parent: s("Line"),
                child: s("End"),
            },
            LandXmlError::MissingAttribute {
                element: s("Curve"),
                attribute: s("radius"),
            },
            LandXmlError::BadNumber {
                element: s("Line"),
                what: s("length"),
                text: s("x"),
            },
            LandXmlError::NotPositive {
                element: s("Line"),
                station: st(12.5),
                what: s("length"),
                value: st(-1.0),
            },
            LandXmlError::RadiusTooSmall {
                element: s("Curve"),
                station: st(0.0),
                what: s("radius"),
                value: st(0.5),
            },
            LandXmlError::TooMuchTurning {
                element: s("Curve"),
                station: st(3.0),
                turn_deg: 400.04,
            },
            LandXmlError::BadRot {
                element: s("Curve"),
                value: s("left"),
            },
            LandXmlError::UnsupportedSpiral(s("bloss")),
            LandXmlError::UnsupportedElement(s("Chain")),
            LandXmlError::Shape {
                element: s("Curve"),
                station: st(100.0),
                which: "End",
                basis: "its Start, radius and length",
                gap_mm: 12.34567,
            },
            LandXmlError::Gap {
                element: s("Line"),
                station: st(100.0),
                previous: s("Curve"),
                gap_mm: 1.5,
            },
            LandXmlError::StationMismatch {
                element: s("Line"),
                given: st(10.0),
                computed: st(12.0),
            },
            LandXmlError::StaEquationOrder(st(5.0)),
            LandXmlError::CircLength {
                station: st(1.0),
                given: st(2.0),
                arc: st(3.0),
                tangent: st(4.0),
            },
            LandXmlError::Profile {
                element: s("CircCurve"),
                station: st(7.0),
                reason: pe.clone(),
            },
            LandXmlError::ProfileWhole(ProfileError::TooFewPvis(1)),
            LandXmlError::Alignment(AlignmentError::NonFinite {
                index: 2,
                what: "azimuth",
            }),
        ];
        for e in landxml {
            let d = e.to_string();
            check(e.message(), d.clone());
            let located = DesignAxisError::LandXml {
                path: s("axis.xml"),
                line: 9,
                reason: e,
            };
            check(located.message(), located.to_string());
        }
        let profile = [
            ProfileError::TooFewPvis(1),
            ProfileError::NonFinite { index: 0 },
            ProfileError::NotIncreasing {
                index: 2,
                station: 5.0,
            },
            ProfileError::CurveAtEnd { index: 0 },
            ProfileError::BadCurve {
                index: 1,
                reason: CurveProblem::ParaLength,
            },
            ProfileError::BadCurve {
                index: 1,
                reason: CurveProblem::CircRadius,
            },
            ProfileError::BadCurve {
                index: 1,
                reason: CurveProblem::CircLength,
            },
            ProfileError::BadCurve {
                index: 1,
                reason: CurveProblem::CircNeither,
            },
            ProfileError::Overlap { index: 1 },
            pe,
        ];
        for e in profile {
            check(e.message(), e.to_string());
        }
        let alignment = [
            AlignmentError::Empty,
            AlignmentError::BadLength {
                index: 1,
                length: -2.5,
            },
            AlignmentError::NonFinite {
                index: 0,
                what: "curvature",
            },
            AlignmentError::RadiusTooSmall {
                index: 3,
                radius_m: 0.25,
            },
            AlignmentError::TooMuchTurning {
                index: 1,
                turn_deg: 361.26,
            },
        ];
        for e in alignment {
            check(e.message(), e.to_string());
        }
        let table = [
            PointTableError::NotUtf8,
            PointTableError::NoHeader,
            PointTableError::MissingColumn("chainage"),
            PointTableError::DuplicateColumn(s("x")),
            PointTableError::MissingField(s("z")),
            PointTableError::BadNumber {
                column: s("x"),
                text: s("1,2,3"),
            },
            PointTableError::TooManyFields,
            PointTableError::NotIncreasing(12.5),
            PointTableError::ZeroSegment,
            PointTableError::TooFewRows(1),
            PointTableError::LineTooLong,
            PointTableError::Csv(s("CSV error")),
        ];
        for e in table {
            check(e.message(), e.to_string());
            let located = DesignAxisError::PointTable {
                path: s("axis.csv"),
                line: 4,
                reason: e,
            };
            check(located.message(), located.to_string());
        }
    }

    #[test]
    fn mapping_problems_render_their_display_text() {
        let s = |v: &str| v.to_string();
        let all = [
            MappingProblem::Unknown {
                what: "length_unit",
                value: s("yd"),
                expected: "m, mm, ft",
            },
            MappingProblem::Zone(s("CET")),
            MappingProblem::Role("time, point"),
            MappingProblem::NotAColumn { time: false },
            MappingProblem::NotAColumn { time: true },
            MappingProblem::ColumnZero,
            MappingProblem::NivelHeader,
            MappingProblem::NivelColumns,
            MappingProblem::TimeFormat(TimeFormatError::UnknownDirective {
                format: s("%d.%m.%Y %Q"),
                directive: s("Q"),
            }),
            MappingProblem::TimeFormat(TimeFormatError::PartialDate { format: s("%Y-%m") }),
            MappingProblem::TimeFormat(TimeFormatError::NoDateOrHour { format: s("%M:%S") }),
            MappingProblem::DateWithoutTimeOfDay,
            MappingProblem::Date(s("16.09.2025")),
            MappingProblem::OtherLog {
                of: "total_station",
            },
            MappingProblem::OtherLog { of: "inclinometer" },
            MappingProblem::Sign(2.0),
            MappingProblem::NodeWithoutNivel,
            MappingProblem::Node(s("X9")),
            MappingProblem::Partial("x, y, z"),
            MappingProblem::Mixed("x, y, z", "hz, v, sd"),
            MappingProblem::Unmapped,
            MappingProblem::NameWithoutHeader,
            MappingProblem::Json(s("invalid type: integer `1`, expected a string")),
        ];
        for e in all {
            check(e.message(), e.to_string());
        }
        assert_eq!(
            MappingProblem::TimeFormat(TimeFormatError::PartialDate { format: s("%Y-%m") })
                .message()
                .render(Lang::Zh),
            "时间格式 '%Y-%m'：日期需要 %Y、%m 和 %d 全部给出"
        );
        let problem = ProjectProblem {
            key: s("import.inclinometer.pitch_sign"),
            problem: ProjectProblemKind::Mapping(MappingProblem::Sign(2.0)),
        };
        check(problem.message(), problem.to_string());
        assert_eq!(
            problem.message().render(Lang::Zh),
            "import.inclinometer.pitch_sign：必须为 1 或 -1（实际为 2）"
        );
        let e = MappingProblem::Unknown {
            what: "unit",
            value: s("yd"),
            expected: "m, mm, ft, usft",
        };
        assert_eq!(
            e.message().render(Lang::Zh),
            "未知的单位取值 'yd'（可选：m, mm, ft, usft）"
        );
    }

    #[test]
    fn calibration_errors_render_their_display_text() {
        let all = [
            CalibrateError::TooFewCycles {
                found: 2,
                needed: 5,
            },
            CalibrateError::Model1,
            CalibrateError::Singular,
            CalibrateError::NotPositiveDefinite,
            CalibrateError::ImpossibleReadings,
            CalibrateError::NotConverged(30),
            CalibrateError::Core(crate::error::CoreError::Singular),
        ];
        for e in all {
            check(e.message(), e.to_string());
            let e = LogCheckError::Calibrate(e);
            check(e.message(), e.to_string());
        }
        let e = LogCheckError::Pipeline(PipelineError::NoHeader {
            file: "incl.csv".into(),
        });
        check(e.message(), e.to_string());
    }

    #[test]
    fn zh_keeps_the_data_and_translates_the_words() {
        // Chinese renders keep the data (file names, numbers, quoted fields) and translate the
        // enumerated words (time kinds, an element's basis).
        let e = PipelineError::MixedTimeKinds {
            ts_file: "ts.csv".into(),
            ts_kind: "ISO 8601",
            incl_file: "incl.csv".into(),
            incl_kind: "numeric",
        };
        assert_eq!(
            e.message().render(Lang::Zh),
            "ts.csv 使用ISO 8601 时间，而 incl.csv 使用数值时间：两个日志必须使用同一种时间"
        );
        let e = LandXmlError::Shape {
            element: "Curve".into(),
            station: st(100.0),
            which: "End",
            basis: "its Start, radius and length",
            gap_mm: 12.34567,
        };
        assert_eq!(
            e.message().render(Lang::Zh),
            "<Curve> 在里程 100.000 m：其 End 点与由其起点、半径和长度确定的位置相距 12.346 mm"
        );
        let e = PipelineError::NoHeader {
            file: "a.csv".into(),
        };
        assert_eq!(e.message().render(Lang::Zh), "a.csv：没有表头行");
    }
}
