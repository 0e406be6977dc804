//! One instance of every typed error: its English is its `Display`, its Chinese differs, and
//! every nested code has a template.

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
            crate::error::CoreError::InvalidInput(s("outliers.alpha must be in (0, 1) (got 2)")),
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
                detail: Box::new(crate::pipeline::SerdeText::parse(
                    "EOF while parsing an object",
                )),
                line: 1,
                column: 1,
            },
        },
        PipelineError::ProjectSyntax {
            key: s("robust.k0"),
            message: SyntaxError {
                kind: SyntaxKind::Data,
                detail: Box::new(crate::pipeline::SerdeText::parse(
                    "invalid type: string \"a\", expected f64",
                )),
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
    let serde = serde_json::from_str::<crate::pipeline::ProjectJson>("{\"model\": 2").unwrap_err();
    assert_eq!(
        SyntaxError::from_serde(&serde, "")
            .message()
            .render(Lang::Zh),
        "文件在第 1 行第 11 列意外结束（对象未结束）"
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
        LandXmlError::Xml(crate::design_axis::XmlError {
            problem: crate::design_axis::XmlProblem::CloseTag {
                expected: s("Line"),
                found: s("Curve"),
            },
            line: 7,
            column: 3,
        }),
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
        MappingProblem::Json(crate::pipeline::SerdeText::parse(
            "invalid type: integer `1`, expected a string",
        )),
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

#[test]
fn rings_file_errors_render_their_display_text() {
    use crate::pipeline::parse_rings;
    // each from a real read of a broken rings file
    for bytes in [
        &b""[..],
        b"ring,chainage\n1,10\n",
        b"ring,chainage_m\n1,10\n2,x\n",
        b"ring,chainage_m\n1,10\n2,inf\n",
        b"ring,chainage_m\n1,10\n,11\n",
        b"ring,chainage_m\n1,10\n2,10\n",
        b"ring,chainage_m\n1,\"10\n",
        b"ring,chainage_m\n",
        b"\"ring,chainage_m\n",
    ] {
        let e = parse_rings(bytes, "rings.csv").expect_err("broken");
        let m = e.message();
        assert!(m.code.starts_with("rings."), "{}", m.code);
        check(m, e.to_string());
    }
}
