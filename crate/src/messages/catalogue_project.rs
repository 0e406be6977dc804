//! The texts of the project file's build problems and syntax errors (`project.invalid.*`,
//! `project.serde.*`), a vertical curve's and a file's encoding problems, the rings file's
//! (`rings.*`, docs/steering.md "Ring table"), English and Chinese: `(code, English, Chinese)` as in
//! [`super::catalogue`], whose rules they follow. The English is the `Display` text of the typed
//! error (checked by the tests of `errors.rs`).

pub(super) const TEMPLATES: &[(&str, &str, &str)] = texts![
    // the rings file (crate::pipeline::RingsError)
    ("rings.no-header", "{file}:1: no header line", "{file}:1：没有表头行"),
    (
        "rings.missing-column",
        "{file}:{line}: header has no '{column}' column",
        "{file}:{line}：表头缺少 '{column}' 列",
    ),
    (
        "rings.row",
        "{file}:{line}:{column}: {reason}",
        "{file}:{line}:{column}：{reason}",
    ),
    ("rings.empty", "{file}: no rings", "{file}：文件中没有管片环"),
    ("rings.header", "header: {reason}", "表头：{reason}"),
    ("rings.missing", "missing field", "缺少字段"),
    (
        "rings.same-chainage",
        "ring {name} has the chainage of ring {other} (line {other_line}): {chainage_m}",
        "管片环 {name} 与第 {other_line} 行的管片环 {other} 里程相同：{chainage_m}",
    ),
    (
        "project.invalid.steering",
        "{key}: must be {expected} (got {value})",
        "{key}：必须{expected:w}（实际为 {value}）",
    ),
    (
        "project.invalid.must-be",
        "{key} must be {expected} (got {value})",
        "{key} 必须{expected:w}（实际为 {value}）",
    ),
    (
        "project.invalid.both-precisions",
        "total_station: give either sigma_mm (isotropic) or the polar sigmas, not both",
        "total_station：sigma_mm（各向同性）与极坐标中误差只能给出其一，不能同时给出",
    ),
    (
        "project.invalid.polar-needs",
        "total_station: polar precision needs {key}",
        "total_station：极坐标精度需要 {key}",
    ),
    (
        "project.invalid.not-a-prism",
        "cycles.order[{index}]: \"{name}\" is not a prism of the calibration (prisms: {prisms})",
        "cycles.order[{index}]：\"{name}\" 不是标定中的棱镜（棱镜：{prisms}）",
    ),
    (
        "project.invalid.listed-twice",
        "cycles.order[{index}]: \"{name}\" is listed twice",
        "cycles.order[{index}]：\"{name}\" 被列出两次",
    ),
    (
        "project.invalid.model",
        "model must be 1 or 2 (got {value})",
        "model 必须为 1 或 2（实际为 {value}）",
    ),
    (
        "project.invalid.calibration",
        "calibration: {reason}",
        "标定：{reason}",
    ),
    // A vertical curve's parameters (design_axis::CurveProblem).
    (
        "profile.bad-curve.para-length",
        "ParaCurve length must be a non-negative number",
        "竖曲线无效：ParaCurve 的长度必须为非负数",
    ),
    (
        "profile.bad-curve.circ-radius",
        "CircCurve radius must be a non-zero number",
        "竖曲线无效：CircCurve 的半径必须为非零数",
    ),
    (
        "profile.bad-curve.circ-length",
        "CircCurve length must be positive",
        "竖曲线无效：CircCurve 的长度必须为正数",
    ),
    (
        "profile.bad-curve.circ-neither",
        "CircCurve needs a radius or a length",
        "竖曲线无效：CircCurve 需要半径或长度",
    ),
    (
        "landxml.not-utf8",
        "invalid XML: the file is not valid UTF-8",
        "无效的 XML：文件不是有效的 UTF-8",
    ),
    // A `time.format` pattern (pipeline::timefmt::TimeFormatError).
    (
        "mapping.time-format.unknown",
        "unknown time format '{format}': '%{directive}' is not one of %Y %m %d %H %M %S %.f %z %% (or auto, unix_s, unix_ms)",
        "未知的时间格式 '{format}'：'%{directive}' 不是 %Y %m %d %H %M %S %.f %z %% 之一（或 auto、unix_s、unix_ms）",
    ),
    (
        "mapping.time-format.partial-date",
        "time format '{format}': a date needs all of %Y, %m and %d",
        "时间格式 '{format}'：日期需要 %Y、%m 和 %d 全部给出",
    ),
    (
        "mapping.time-format.no-date-or-hour",
        "time format '{format}': needs a date (%Y %m %d) or a time of day (%H)",
        "时间格式 '{format}'：需要日期（%Y %m %d）或一天中的时间（%H）",
    ),
    // serde_json's error of a project file (pipeline::SyntaxError); `detail` is serde's text,
    // typed (`serde.*`, catalogue_syntax.rs).
    (
        "project.serde.syntax",
        "{detail} at line {line} column {column}",
        "JSON 语法错误，位于第 {line} 行第 {column} 列（{detail}）",
    ),
    (
        "project.serde.eof",
        "{detail} at line {line} column {column}",
        "文件在第 {line} 行第 {column} 列意外结束（{detail}）",
    ),
    (
        "project.serde.unknown-field",
        "{detail} at line {line} column {column}",
        "第 {line} 行第 {column} 列：{detail}",
    ),
    (
        "project.serde.data",
        "{detail} at line {line} column {column}",
        "第 {line} 行第 {column} 列：{detail}",
    ),
    (
        "project.serde.io",
        "{detail} at line {line} column {column}",
        "读取失败，位于第 {line} 行第 {column} 列（{detail}）",
    ),
    ("project.serde.text", "{detail}", "项目文件无法读取（{detail}）"),
];

/// Enumerated words of these messages.
#[cfg_attr(all(feature = "hot", not(feature = "cold")), allow(dead_code))]
pub(super) const WORDS: &[(&str, &str)] = &[(">= 0", "≥ 0")];
