//! The texts of every typed core message, English and Chinese, in one table. A template names its
//! parameters `{name}`; `{name:w}` translates an enumerated word of the core (a time kind, an
//! expected range) through [`word`]; `{name:l}` puts a list's items on one line (`, ` in
//! English, `、` in Chinese) instead of one per line. The English templates give exactly the `Display` text of
//! the typed errors (checked by the tests of `reason.rs`, `project_check.rs`, `error.rs`).

use super::{Lang, Message, Param};

/// `(code, English, Chinese)`.
const TEMPLATES: &[(&str, &str, &str)] = texts![
    // Rejected rows (pipeline::reason::Reason::code; formats.md "What the CLI prints on stderr").
    (
        "line-too-long",
        "line longer than 1 MiB",
        "行长度超过 1 MiB",
    ),
    (
        "invalid-utf8",
        "row is not valid UTF-8",
        "该行不是有效的 UTF-8",
    ),
    (
        "open-quote",
        "line ends inside a quoted field",
        "行在带引号的字段内结束",
    ),
    ("missing-field", "missing field {field}", "缺少字段 {field}"),
    (
        "empty-field",
        "missing field {field} (empty)",
        "缺少字段 {field}（为空）",
    ),
    (
        "too-many-fields",
        "row has {got} fields, the header {header}",
        "该行有 {got} 个字段，表头有 {header} 个",
    ),
    (
        "unparsable-number",
        "unparsable number '{text}'",
        "无法解析的数字 '{text}'",
    ),
    (
        "non-finite",
        "non-finite value '{text}'",
        "非有限数值 '{text}'",
    ),
    (
        "unparsable-time",
        "unparsable time '{text}'",
        "无法解析的时间 '{text}'",
    ),
    (
        "time-kind",
        "{kind} time {text} in a log of {log} times",
        "{log:w}时间的日志中出现{kind:w}时间 {text}",
    ),
    (
        "time-earlier",
        "time {text} is earlier than the previous accepted row",
        "时间 {text} 早于上一条已接受的行",
    ),
    (
        "unknown-prism",
        "unknown prism '{text}'",
        "未知棱镜 '{text}'",
    ),
    ("outside-range", "outside ±{limit}°", "超出 ±{limit}°"),
    (
        "invalid-dms",
        "invalid dms angle '{text}' (minutes and seconds must be below 60)",
        "无效的度分秒角度 '{text}'（分和秒必须小于 60）",
    ),
    (
        "sensor-range",
        "the sensor flags the reading '{text}' out of range",
        "传感器标记读数 '{text}' 超出量程",
    ),
    (
        "unreadable-nivel",
        "unreadable Nivel response '{text}'",
        "无法读取的 Nivel 响应 '{text}'",
    ),
    (
        "no-station",
        "no station: polar observations need total_station.station_m or the row's station_x/y/z",
        "没有测站：极坐标观测需要 total_station.station_m 或该行的 station_x/y/z",
    ),
    (
        "zero-acceleration",
        "zero acceleration vector",
        "加速度向量为零",
    ),
    // Project problems (pipeline::project_check::Problem::message), without their key path.
    (
        "project.not-finite",
        "must be a finite number",
        "必须是有限数值",
    ),
    (
        "project.out-of-range",
        "must be {expected} (got {value})",
        "必须{expected:w}（实际为 {value}）",
    ),
    (
        "project.too-few-prisms",
        "needs at least {min} prisms (got {count})",
        "至少需要 {min} 个棱镜（实际 {count} 个）",
    ),
    (
        "project.duplicate-name",
        "prism name \"{name}\" is already used by calibration.prisms[{first}]",
        "棱镜名称 \"{name}\" 已被 calibration.prisms[{first}] 使用",
    ),
    ("project.empty-name", "must not be empty", "不能为空"),
    (
        "project.coincident",
        "must differ from {other}",
        "必须与 {other} 不同",
    ),
    (
        "project.k0-not-below-k1",
        "k0 must be below k1 (got k0 {k0}, k1 {k1})",
        "k0 必须小于 k1（实际 k0 {k0}，k1 {k1}）",
    ),
    (
        "project.not-one-of",
        "must be {expected} (got \"{value}\")",
        "必须为 {expected:w}（实际为 \"{value}\"）",
    ),
    (
        "project.vertical-shield",
        "the shield axis is vertical: no heading can be defined",
        "盾构轴线竖直：无法确定方位",
    ),
    (
        "project.coincident-prisms",
        "prisms {a} and {b} coincide",
        "棱镜 {a} 与 {b} 重合",
    ),
    ("project.syntax", "{error}", "项目文件无法读取：{error}"),
    (
        "project.required",
        "required with {with}",
        "与 {with} 一起时必须给出",
    ),
    // Cycle failures (error::CoreError::message; status `error: <message>`).
    (
        "cycle.non-finite",
        "non-finite value in {what}",
        "{what} 中有非有限数值",
    ),
    (
        "cycle.zero-length-shield",
        "zero-length shield: tail and head of the calibration survey coincide",
        "盾构长度为零：标定测量的盾尾与切口重合",
    ),
    (
        "cycle.vertical-shield",
        "the shield axis is vertical: no heading can be defined",
        "盾构轴线竖直：无法确定方位",
    ),
    (
        "cycle.too-few-prisms",
        "{found} prism(s) observed, {needed} needed",
        "观测到 {found} 个棱镜，需要 {needed} 个",
    ),
    (
        "cycle.coincident-prisms",
        "prisms {a} and {b} coincide",
        "棱镜 {a} 与 {b} 重合",
    ),
    (
        "cycle.collinear-prisms",
        "prisms are collinear: {detail}",
        "棱镜共线：{detail}",
    ),
    (
        "cycle.unknown-prism",
        "unknown prism '{name}'",
        "未知棱镜 '{name}'",
    ),
    (
        "cycle.duplicate-prism",
        "prism '{name}' observed twice in one cycle",
        "棱镜 '{name}' 在一个周期内被观测两次",
    ),
    (
        "cycle.degenerate-samples",
        "degenerate inclinometer samples: {detail}",
        "倾斜仪样本退化：{detail}",
    ),
    (
        "cycle.no-usable-inclinometer",
        "{prisms} prism(s) and no usable inclinometer samples",
        "{prisms} 个棱镜且没有可用的倾斜仪样本",
    ),
    (
        "cycle.not-positive-definite",
        "covariance matrix {what} is not positive definite",
        "协方差矩阵 {what} 不是正定的",
    ),
    (
        "cycle.singular",
        "singular normal equations: the geometry does not determine the attitude",
        "法方程奇异：几何条件无法确定姿态",
    ),
    (
        "cycle.not-converged",
        "Gauss-Newton did not converge in {iterations} iterations",
        "高斯-牛顿迭代 {iterations} 次未收敛",
    ),
    (
        "cycle.invalid-input",
        "invalid input: {detail}",
        "无效输入：{detail}",
    ),
    ("cycle.input", "{detail}", "{detail}"),
    ("cycle.prism", "{point}: {error}", "{point}：{error}"),
    // The calibration's geometry (calibration::GeometryWarning).
    (
        "calibration.two-prisms",
        "Only 2 prisms: a cycle without inclinometer cannot be solved.",
        "只有 2 个棱镜：没有倾斜仪数据的周期无法解算。",
    ),
    (
        "calibration.collinear",
        "Prisms nearly collinear (offset/spacing {ratio}): roll is weakly determined.",
        "棱镜近似共线（偏距/间距 {ratio}）：横滚角确定性差。",
    ),
    (
        "calibration.short-baseline",
        "Short prism baseline ({baseline} m).",
        "棱镜基线较短（{baseline} m）。",
    ),
    (
        "calibration.short-shield",
        "Short tail–head distance ({length} m).",
        "盾尾到切口距离较短（{length} m）。",
    ),
    // The design axis's warnings (design_axis::AxisWarning).
    (
        "axis.plan-only",
        "<Profile> has no <ProfAlign>: a plan-only axis (no vertical deviations)",
        "<Profile> 中没有 <ProfAlign>：仅平面轴线（没有竖向偏差）",
    ),
    (
        "axis.not-tangent",
        "<{tag}> at station {station}: direction changes by {turn}° (not tangent)",
        "<{tag}> 在里程 {station}：方向变化 {turn}°（不相切）",
    ),
];

/// Enumerated words of the core that appear as parameters: time kinds, expected ranges.
#[cfg_attr(all(feature = "hot", not(feature = "cold")), allow(dead_code))]
const WORDS: &[(&str, &str)] = &[
    ("ISO 8601", "ISO 8601 "),
    ("numeric", "数值"),
    (
        "between -90 and 90 degrees (exclusive)",
        "介于 -90° 与 90° 之间（不含端点）",
    ),
    ("between 1e-6 and 1000 mm", "介于 1e-6 与 1000 mm 之间"),
    (
        "between 1e-6 and 3600 arc seconds",
        "介于 1e-6 与 3600 角秒之间",
    ),
    (">= 0 and <= 10000 ppm", "≥ 0 且 ≤ 10000 ppm"),
    ("> 0", "> 0"),
    (">= 1", "≥ 1"),
    ("> 0 mm", "> 0 mm"),
    (
        "between 0 and 1 (exclusive)",
        "介于 0 与 1 之间（不含端点）",
    ),
    ("> 0 and <= 3.2e7 s", "> 0 且 ≤ 3.2e7 s"),
    (">= 0 and <= 3.2e7 s", "≥ 0 且 ≤ 3.2e7 s"),
    ("> 0 and <= 180", "> 0 且 ≤ 180"),
    ("> 0 and <= 10", "> 0 且 ≤ 10"),
    ("> 0 and <= 1000", "> 0 且 ≤ 1000"),
    ("an integer from 1 to 1000", "为 1 到 1000 的整数"),
    ("an integer from 2 to 1000", "为 2 到 1000 的整数"),
    ("\"m\", \"ft\" or \"usft\"", "\"m\"、\"ft\" 或 \"usft\""),
    ("\"shieldpose-project/1\"", "\"shieldpose-project/1\""),
    ("1 or 2", "1 或 2"),
];

/// The template of `code` in `lang`.
pub(super) fn template(code: &str, lang: Lang) -> Option<&'static str> {
    TEMPLATES
        .iter()
        .chain(super::catalogue_errors::TEMPLATES)
        .chain(super::catalogue_project::TEMPLATES)
        .chain(super::catalogue_syntax::TEMPLATES)
        .find(|t| t.0 == code)
        .map(|t| if lang == Lang::Zh { chinese(t) } else { t.1 })
}

/// A template's Chinese: its table's.
#[cfg(any(feature = "cold", not(feature = "hot")))]
fn chinese(t: &(&'static str, &'static str, &'static str)) -> &'static str {
    t.2
}

/// A template's Chinese in the hot module: the one the app gave ([`super::chinese`]), else
/// the English.
#[cfg(all(feature = "hot", not(feature = "cold")))]
fn chinese(t: &(&'static str, &'static str, &'static str)) -> &'static str {
    super::chinese::template(t.0).unwrap_or(t.1)
}

/// The code under `prefix` whose English template (without parameters) is `english`.
pub(super) fn code_of(prefix: &str, english: &str) -> Option<&'static str> {
    TEMPLATES
        .iter()
        .chain(super::catalogue_errors::TEMPLATES)
        .chain(super::catalogue_project::TEMPLATES)
        .chain(super::catalogue_syntax::TEMPLATES)
        .find(|t| t.1 == english && t.0.starts_with(prefix))
        .map(|t| t.0)
}

/// An enumerated word in `lang` (unknown words as they are).
fn word(w: &str, lang: Lang) -> String {
    match lang {
        Lang::En => w.to_string(),
        Lang::Zh => chinese_word(w).map_or_else(|| w.to_string(), str::to_string),
    }
}

/// Every enumerated word with its Chinese.
#[cfg(any(feature = "cold", not(feature = "hot")))]
fn words() -> impl Iterator<Item = &'static (&'static str, &'static str)> {
    WORDS
        .iter()
        .chain(super::catalogue_errors::WORDS)
        .chain(super::catalogue_project::WORDS)
        .chain(super::catalogue_syntax::WORDS)
}

#[cfg(any(feature = "cold", not(feature = "hot")))]
fn chinese_word(w: &str) -> Option<&'static str> {
    words().find(|x| x.0 == w).map(|x| x.1)
}

/// In the hot module: the Chinese the app gave ([`super::chinese`]).
#[cfg(all(feature = "hot", not(feature = "cold")))]
fn chinese_word(w: &str) -> Option<&'static str> {
    super::chinese::word(w)
}

fn param_text(p: &Param, lang: Lang, translate: bool) -> String {
    param_list_text(p, lang, translate, "\n")
}

fn param_list_text(p: &Param, lang: Lang, translate: bool, sep: &str) -> String {
    match p {
        // f64's shortest round-trip text, as the typed errors' `Display` prints numbers.
        Param::Num(v) => v.to_string(),
        Param::Text(s) if translate => word(s, lang),
        Param::Text(s) => s.clone(),
        Param::Msg(m) => render(m, lang),
        Param::List(ms) => ms
            .iter()
            .map(|m| render(m, lang))
            .collect::<Vec<_>>()
            .join(sep),
    }
}

/// Fills the template of the message's code; an unknown code gives `code (name=value, ...)`.
pub(super) fn render(m: &Message, lang: Lang) -> String {
    let Some(t) = template(&m.code, lang) else {
        let params: Vec<String> = m
            .params
            .iter()
            .map(|(k, v)| format!("{k}={}", param_text(v, lang, false)))
            .collect();
        return if params.is_empty() {
            m.code.clone()
        } else {
            format!("{} ({})", m.code, params.join(", "))
        };
    };
    let mut out = String::with_capacity(t.len() + 16);
    let mut rest = t;
    while let Some(open) = rest.find('{') {
        out.push_str(&rest[..open]);
        let after = &rest[open + 1..];
        let Some(close) = after.find('}') else {
            out.push_str(&rest[open..]);
            rest = "";
            break;
        };
        let spec = &after[..close];
        let (name, translate) = match spec.strip_suffix(":w") {
            Some(n) => (n, true),
            None => (spec, false),
        };
        let (name, sep) = match name.strip_suffix(":l") {
            // a zero-width space after the Chinese comma: a line may break there (no break
            // opportunity between `、` and a quote otherwise, UAX #14)
            Some(n) => (
                n,
                if lang == Lang::Zh {
                    "、\u{200B}"
                } else {
                    ", "
                },
            ),
            None => (name, "\n"),
        };
        match m.params.get(name) {
            Some(p) => out.push_str(&param_list_text(p, lang, translate, sep)),
            None => out.push_str(&format!("{{{name}}}")),
        }
        rest = &after[close + 1..];
    }
    out.push_str(rest);
    out
}

// The tables' own tests: with their Chinese (not the hot module's build, `texts!`).
#[cfg(all(test, any(feature = "cold", not(feature = "hot"))))]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_both_languages_use_the_same_parameters() {
        let names = |t: &str| {
            let mut v: Vec<String> = t
                .split('{')
                .skip(1)
                .filter_map(|s| s.split_once('}'))
                .map(|(n, _)| n.trim_end_matches(":w").trim_end_matches(":l").to_string())
                .collect();
            v.sort();
            v
        };
        let all: Vec<_> = TEMPLATES
            .iter()
            .chain(super::super::catalogue_errors::TEMPLATES)
            .chain(super::super::catalogue_project::TEMPLATES)
            .chain(super::super::catalogue_syntax::TEMPLATES)
            .collect();
        for (i, (code, en, zh)) in all.iter().enumerate() {
            assert!(all[..i].iter().all(|t| t.0 != *code), "{code} twice");
            assert_eq!(names(en), names(zh), "{code}");
        }
    }

    #[test]
    fn fills_parameters_and_translates_marked_words() {
        let m = Message::new("time-kind")
            .with("kind", "ISO 8601")
            .with("log", "numeric")
            .with("text", "2025-09-16T08:05:08Z");
        assert_eq!(
            m.render(Lang::En),
            "ISO 8601 time 2025-09-16T08:05:08Z in a log of numeric times"
        );
        assert_eq!(
            m.render(Lang::Zh),
            "数值时间的日志中出现ISO 8601 时间 2025-09-16T08:05:08Z"
        );
        let m = Message::new("cycle.prism")
            .with("point", "P2")
            .with("error", Message::new("cycle.singular"));
        assert_eq!(m.render(Lang::Zh), "P2：法方程奇异：几何条件无法确定姿态");
        assert_eq!(
            Message::new("outside-range")
                .with("limit", 90.0)
                .render(Lang::En),
            "outside ±90°"
        );
        assert_eq!(
            Message::new("no-such-code").with("x", 1.5).render(Lang::Zh),
            "no-such-code (x=1.5)"
        );
    }

    /// `web/src/catalogue-zh.json`, the Chinese texts the app gives the hot module (built
    /// without them: `super::super::chinese`), is these tables' Chinese. To rewrite it after
    /// changing a text: `SHIELDPOSE_WRITE_CATALOGUE_ZH=1 cargo test -p shieldpose --lib
    /// chinese_texts_file`.
    #[test]
    fn chinese_texts_file_is_current() {
        let mut templates = std::collections::BTreeMap::new();
        for t in TEMPLATES
            .iter()
            .chain(super::super::catalogue_errors::TEMPLATES)
            .chain(super::super::catalogue_project::TEMPLATES)
            .chain(super::super::catalogue_syntax::TEMPLATES)
        {
            templates.insert(t.0, t.2);
        }
        // the first of a word listed twice, as `chinese_word` finds it
        let mut zh_words = std::collections::BTreeMap::new();
        for w in words() {
            zh_words.entry(w.0).or_insert(w.1);
        }
        // the hot module takes them as `key\ttext` lines (chinese.rs)
        for (k, v) in templates.iter().chain(&zh_words) {
            assert!(!format!("{k}{v}").contains(['\t', '\n']), "{k}");
        }
        let want = serde_json::to_string_pretty(
            &serde_json::json!({ "templates": templates, "words": zh_words }),
        )
        .unwrap_or_default()
            + "\n";
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../web/src/catalogue-zh.json");
        if std::env::var_os("SHIELDPOSE_WRITE_CATALOGUE_ZH").is_some() {
            std::fs::write(path, &want).expect("write web/src/catalogue-zh.json");
        }
        assert!(
            std::fs::read_to_string(path).unwrap_or_default() == want,
            "web/src/catalogue-zh.json is not the catalogue's Chinese: rewrite it with \
             SHIELDPOSE_WRITE_CATALOGUE_ZH=1 cargo test -p shieldpose --lib chinese_texts_file"
        );
    }
}
