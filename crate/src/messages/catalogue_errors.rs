//! The texts of the errors that stop a run, a design-axis read or a calibration check
//! (`crate::messages::errors`), English and Chinese: `(code, English, Chinese)` as in
//! [`super::catalogue`], whose rules they follow. The English is the `Display` text of the
//! typed error (checked by the tests of `errors.rs`).

pub(super) const TEMPLATES: &[(&str, &str, &str)] = texts![
    (
        "project.problem-at",
        "{key}: {problem}",
        "{key}：{problem}",
    ),
    (
        "run.project",
        "invalid project file: {detail}",
        "无效的项目文件：{detail}",
    ),
    (
        "run.project-key",
        "invalid project file: {key}: {detail}",
        "无效的项目文件：{key}：{detail}",
    ),
    (
        "run.invalid-project",
        "{problems}",
        "{problems}",
    ),
    (
        "run.no-header",
        "{file}: no header line",
        "{file}：没有表头行",
    ),
    (
        "run.no-columns",
        "none, no header line",
        "无，没有表头行",
    ),
    (
        "run.missing-column",
        "{file}:{line}: header has no '{column}' column (its columns: {header})",
        "{file}:{line}：表头中没有 '{column}' 列（现有列：{header}）",
    ),
    (
        "run.missing-mapped-column",
        "{file}:{line}: header has no '{column}' column, mapped to {role} (its columns: {header})",
        "{file}:{line}：表头中没有映射为 {role} 的 '{column}' 列（现有列：{header}）",
    ),
    (
        "run.bad-header",
        "{file}:{line}: header: {reason}",
        "{file}:{line}：表头：{reason}",
    ),
    (
        "run.no-station",
        "{file}:{line}: polar observations need the station: total_station.station_m, or station_x, station_y, station_z columns (its columns: {header})",
        "{file}:{line}：极坐标观测需要测站：total_station.station_m，或 station_x、station_y、station_z 列（现有列：{header}）",
    ),
    (
        "run.time-format-matches-nothing",
        "{file}: the time format '{format}' matches no row (first times: {samples})",
        "{file}：时间格式 '{format}' 与任何行都不匹配（前几个时间：{samples}）",
    ),
    (
        "run.mixed-time-kinds",
        "{ts_file} uses {ts_kind} times but {incl_file} uses {incl_kind} times: both logs must use the same kind",
        "{ts_file} 使用{ts_kind:w}时间，而 {incl_file} 使用{incl_kind:w}时间：两个日志必须使用同一种时间",
    ),
    (
        "run.order",
        "pipeline used out of order: {detail}",
        "流水线调用顺序错误：{detail}",
    ),
    (
        "run.write",
        "cannot write an output: {detail}",
        "无法写入输出：{detail}",
    ),
    (
        "run.jobs-truncated",
        "cycle job message cut short at byte {at}",
        "周期任务消息在第 {at} 字节处被截断",
    ),
    (
        "run.jobs-tag",
        "cycle job message: unknown {what} tag {tag} at byte {at}",
        "周期任务消息：第 {at} 字节处的 {what} 标记 {tag} 未知",
    ),
    (
        "run.jobs-utf8",
        "cycle job message: a text at byte {at} is not UTF-8",
        "周期任务消息：第 {at} 字节处的文本不是 UTF-8",
    ),
    (
        "axis.error-at",
        "{file}:{line}: {reason}",
        "{file}:{line}：{reason}",
    ),
    (
        "axis.warning-at",
        "{file}:{line}: warning: {reason}",
        "{file}:{line}：警告：{reason}",
    ),
    (
        "axis.outside-profile-1",
        "{file}: warning: 1 cycle with a point outside the profile (stations {first} to {last}): vdev empty there",
        "{file}：警告：1 个周期有点位于纵断面范围之外（里程 {first} 至 {last}）：该处竖向偏差为空",
    ),
    (
        "axis.outside-profile",
        "{file}: warning: {count} cycles with a point outside the profile (stations {first} to {last}): vdev empty there",
        "{file}：警告：{count} 个周期有点位于纵断面范围之外（里程 {first} 至 {last}）：该处竖向偏差为空",
    ),
    (
        "landxml.xml",
        "invalid XML: {detail}",
        "无效的 XML：{detail}",
    ),
    (
        "landxml.too-deep",
        "elements nested deeper than {levels} levels",
        "元素嵌套超过 {levels} 层",
    ),
    (
        "landxml.no-alignment",
        "no <Alignment> in <Alignments>",
        "<Alignments> 中没有 <Alignment>",
    ),
    (
        "landxml.no-named-alignment",
        "no named alignment",
        "没有命名的线形",
    ),
    (
        "landxml.alignment-not-found",
        "no alignment named '{name}' (the file has {names})",
        "没有名为 '{name}' 的线形（文件中有 {names}）",
    ),
    (
        "landxml.unknown-unit",
        "unknown linear unit '{unit}' (expected meter, millimeter, centimeter, kilometer, foot or USSurveyFoot)",
        "未知的长度单位 '{unit}'（应为 meter、millimeter、centimeter、kilometer、foot 或 USSurveyFoot）",
    ),
    (
        "landxml.missing-element",
        "<{parent}> has no <{child}>",
        "<{parent}> 中没有 <{child}>",
    ),
    (
        "landxml.missing-attribute",
        "<{element}> has no attribute '{attribute}'",
        "<{element}> 缺少属性 '{attribute}'",
    ),
    (
        "landxml.bad-number",
        "<{element}>: bad number '{text}' for {what}",
        "<{element}>：{what} 的数值 '{text}' 无效",
    ),
    (
        "landxml.not-positive",
        "<{element}> at station {station}: {what} must be positive, found {value}",
        "<{element}> 在里程 {station}：{what} 必须为正，实际为 {value}",
    ),
    (
        "landxml.radius-too-small",
        "<{element}> at station {station}: {what} {value} is below 1 m",
        "<{element}> 在里程 {station}：{what} {value} 小于 1 m",
    ),
    (
        "landxml.too-much-turning",
        "<{element}> at station {station}: turns by {turn}°, more than a full circle",
        "<{element}> 在里程 {station}：转角 {turn}°，超过一整圈",
    ),
    (
        "landxml.bad-rot",
        "<{element}>: rot '{value}' is neither 'cw' nor 'ccw'",
        "<{element}>：rot '{value}' 既不是 'cw' 也不是 'ccw'",
    ),
    (
        "landxml.unsupported-spiral",
        "spiral type '{kind}' is not supported (only clothoid)",
        "不支持缓和曲线类型 '{kind}'（仅支持 clothoid）",
    ),
    (
        "landxml.unsupported-element",
        "<{element}> is not supported",
        "不支持 <{element}>",
    ),
    (
        "landxml.shape",
        "<{element}> at station {station}: its {which} point is {gap} mm from where {basis} put it",
        "<{element}> 在里程 {station}：其 {which} 点与由{basis:w}确定的位置相距 {gap} mm",
    ),
    (
        "landxml.gap",
        "<{element}> at station {station}: starts {gap} mm from the end of the <{previous}> before it",
        "<{element}> 在里程 {station}：起点与前一个 <{previous}> 的终点相距 {gap} mm",
    ),
    (
        "landxml.station-mismatch",
        "<{element}>: staStart {given} differs from {computed} (the alignment's staStart plus the lengths before it)",
        "<{element}>：staStart {given} 与 {computed}（线形的 staStart 加上之前各元素的长度）不一致",
    ),
    (
        "landxml.sta-equation-order",
        "<StaEquation>: staInternal {station} is not after the previous equation's",
        "<StaEquation>：staInternal {station} 不在前一个里程方程之后",
    ),
    (
        "landxml.circ-length",
        "<CircCurve> at station {station}: length {given} is neither its arc length {arc} nor the station difference of its tangent points {tangent} (within 10 mm)",
        "<CircCurve> 在里程 {station}：长度 {given} 既不是其弧长 {arc}，也不是其切点的里程差 {tangent}（容差 10 mm）",
    ),
    (
        "landxml.profile",
        "<{element}> at station {station}: {reason}",
        "<{element}> 在里程 {station}：{reason}",
    ),
    (
        "landxml.profile-whole",
        "<ProfAlign>: {reason}",
        "<ProfAlign>：{reason}",
    ),
    (
        "profile.too-few-pvis",
        "the profile needs at least two PVIs, found {found}",
        "纵断面至少需要两个 PVI，实际 {found} 个",
    ),
    (
        "profile.non-finite",
        "non-finite station or elevation",
        "里程或高程不是有限数值",
    ),
    (
        "profile.not-increasing",
        "the station does not increase (point {point} of the profile)",
        "里程未递增（纵断面第 {point} 点）",
    ),
    (
        "profile.curve-at-end",
        "a vertical curve at the first or last point of the profile",
        "纵断面的第一个或最后一个点上有竖曲线",
    ),
    (
        "profile.overlap",
        "the vertical curve reaches past the next point of the profile or into its curve",
        "竖曲线超出纵断面的下一个点或与其竖曲线重叠",
    ),
    (
        "profile.length-mismatch",
        "CircCurve length {given} m is neither its arc length {arc} m nor the station difference of its tangent points {tangent} m (within 10 mm)",
        "CircCurve 长度 {given} m 既不是其弧长 {arc} m，也不是其切点的里程差 {tangent} m（容差 10 mm）",
    ),
    (
        "alignment.empty",
        "the alignment has no element",
        "线形没有任何元素",
    ),
    (
        "alignment.bad-length",
        "element {index}: length {length} must be positive and finite",
        "元素 {index}：长度 {length} 必须为正的有限数值",
    ),
    (
        "alignment.non-finite",
        "element {index}: non-finite {what}",
        "元素 {index}：{what:w}不是有限数值",
    ),
    (
        "alignment.radius-too-small",
        "element {index}: radius {radius} m is below 1 m",
        "元素 {index}：半径 {radius} m 小于 1 m",
    ),
    (
        "alignment.too-much-turning",
        "element {index}: turns by {turn}°, more than a full circle",
        "元素 {index}：转角 {turn}°，超过一整圈",
    ),
    (
        "axis-table.not-utf8",
        "the file is not valid UTF-8",
        "文件不是有效的 UTF-8",
    ),
    (
        "axis-table.no-header",
        "no header line",
        "没有表头行",
    ),
    (
        "axis-table.missing-column",
        "missing column '{column}' in the header",
        "表头中缺少列 '{column}'",
    ),
    (
        "axis-table.duplicate-column",
        "column '{column}' appears twice in the header",
        "列 '{column}' 在表头中出现两次",
    ),
    (
        "axis-table.missing-field",
        "missing field '{field}'",
        "缺少字段 '{field}'",
    ),
    (
        "axis-table.bad-number",
        "field '{column}': bad number '{text}'",
        "字段 '{column}'：无效的数值 '{text}'",
    ),
    (
        "axis-table.too-many-fields",
        "more fields than the header",
        "字段数多于表头",
    ),
    (
        "axis-table.not-increasing",
        "chainage {chainage} does not increase",
        "里程 {chainage} 未递增",
    ),
    (
        "axis-table.zero-segment",
        "zero-length segment in plan",
        "平面上有长度为零的线段",
    ),
    (
        "axis-table.too-few-rows",
        "the table needs at least two rows, found {found}",
        "点表至少需要两行，实际 {found} 行",
    ),
    (
        "axis-table.csv",
        "{detail}",
        "点表无法读取：{detail}",
    ),
    (
        "calibrate.too-few-cycles",
        "{found} eligible cycle(s) (≥ 3 accepted prisms and a usable inclinometer), at least {needed} needed",
        "可用周期 {found} 个（至少 3 个接受的棱镜且倾斜仪可用），至少需要 {needed} 个",
    ),
    (
        "calibrate.model-1",
        "the calibration check needs the rigorous model (\"model\": 2)",
        "标定检查需要严密模型（\"model\": 2）",
    ),
    (
        "calibrate.singular",
        "singular normal equations: the drive's attitudes do not determine the installation",
        "法方程奇异：掘进中的姿态无法确定安装参数",
    ),
    (
        "calibrate.not-positive-definite",
        "a cycle's covariance of predicted readings is not positive definite",
        "某周期预测读数的协方差不是正定的",
    ),
    (
        "calibrate.impossible-readings",
        "the installation parameters give readings that are no possible tilt",
        "安装参数给出的读数不对应任何可能的倾斜",
    ),
    (
        "calibrate.not-converged",
        "the adjustment did not converge in {iterations} iterations",
        "平差迭代 {iterations} 次未收敛",
    ),
    // The import mapping's problems (pipeline::import::MappingProblem).
    (
        "mapping.unknown-value",
        "unknown {what} '{value}' (one of {expected})",
        "未知的{what:w}取值 '{value}'（可选：{expected}）",
    ),
    (
        "mapping.unknown-zone",
        "unknown zone '{value}' (Z, +HH:MM or -HH:MM)",
        "未知的时区 '{value}'（Z、+HH:MM 或 -HH:MM）",
    ),
    (
        "mapping.unknown-role",
        "unknown role (one of {expected})",
        "未知的作用（可选：{expected}）",
    ),
    (
        "mapping.not-a-column",
        "a column name or number",
        "应为列名或列号",
    ),
    (
        "mapping.not-a-time-column",
        "a column name or number, or [date, time] columns",
        "应为列名或列号，或 [日期, 时刻] 两列",
    ),
    (
        "mapping.column-zero",
        "column numbers start at 1",
        "列号从 1 开始",
    ),
    (
        "mapping.nivel-header",
        "a nivel log has no header",
        "应答格式的日志没有表头",
    ),
    (
        "mapping.nivel-columns",
        "a nivel log has no columns or delimiter to map",
        "应答格式的日志没有可映射的列或分隔符",
    ),
    (
        "mapping.date-without-time-of-day",
        "only for a time-of-day pattern (%H %M %S %.f without %Y %m %d)",
        "日期仅用于只含时刻的模式（%H %M %S %.f，不含 %Y %m %d）",
    ),
    (
        "mapping.not-a-date",
        "a date YYYY-MM-DD (got '{value}')",
        "应为 年-月-日 格式的日期（实际为 '{value}'）",
    ),
    (
        "mapping.total-station-option",
        "a total-station option",
        "这是全站仪日志的选项",
    ),
    (
        "mapping.inclinometer-option",
        "an inclinometer option",
        "这是倾斜仪日志的选项",
    ),
    (
        "mapping.not-a-sign",
        "must be 1 or -1 (got {value})",
        "必须为 1 或 -1（实际为 {value}）",
    ),
    (
        "mapping.node-without-nivel",
        "only with format nivel",
        "仅用于应答格式（nivel）",
    ),
    (
        "mapping.not-a-node",
        "a node such as C1N1 (got '{value}')",
        "应为类似 C1N1 的节点（实际为 '{value}'）",
    ),
    (
        "mapping.partial-roles",
        "map all of {expected} (or none)",
        "须全部映射 {expected}（或都不映射）",
    ),
    (
        "mapping.mixed-roles",
        "map either {a} or {b}",
        "只能映射 {a} 或 {b} 其中一组",
    ),
    (
        "mapping.unmapped-without-header",
        "without a header every required role is mapped by number",
        "没有表头时，每个必需的作用都要按列号映射",
    ),
    (
        "mapping.name-without-header",
        "without a header, a column number",
        "没有表头时，应为列号",
    ),
    (
        "mapping.json",
        "{value}",
        "不是映射：{value}",
    ),
];

/// Enumerated words of the errors (the points a LandXML element's shape is checked from, the
/// values of an alignment element).
#[cfg_attr(all(feature = "hot", not(feature = "cold")), allow(dead_code))]
pub(super) const WORDS: &[(&str, &str)] = &[
    ("its Start and length", "其起点和长度"),
    ("its Start and radius", "其起点和半径"),
    (
        "its Start, Center, radius and length",
        "其起点、圆心、半径和长度",
    ),
    ("its Start, radius and length", "其起点、半径和长度"),
    (
        "its Start, radii and length (its end tangent)",
        "其起点、半径和长度（其终点切线）",
    ),
    (
        "its Start, PI, radii and length",
        "其起点、交点、半径和长度",
    ),
    ("station", "里程"),
    ("start point", "起点"),
    ("azimuth", "方位角"),
    ("curvature", "曲率"),
    ("format", "格式"),
    ("delimiter", "分隔符"),
    ("decimal", "小数点"),
    ("unit", "单位"),
];
