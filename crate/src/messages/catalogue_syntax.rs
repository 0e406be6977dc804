//! The texts of the parsers' own errors, typed: serde's text of a JSON error (`serde.*`,
//! `pipeline::SerdeText`) and the XML parser's (`xml.*`, `design_axis::XmlError`), English and
//! Chinese: `(code, English, Chinese)` as in [`super::catalogue`], whose rules they follow. The
//! English is serde's and roxmltree's own text (checked by the tests of `errors.rs` and
//! `serde_text.rs`); names from the file (keys, tags, attributes) are data, quoted.

pub(super) const TEMPLATES: &[(&str, &str, &str)] = texts![
    // serde_json's syntax problems (its ErrorCode texts)
    (
        "serde.syntax.eof-list",
        "EOF while parsing a list",
        "数组未结束",
    ),
    (
        "serde.syntax.eof-object",
        "EOF while parsing an object",
        "对象未结束",
    ),
    (
        "serde.syntax.eof-string",
        "EOF while parsing a string",
        "字符串未结束",
    ),
    (
        "serde.syntax.eof-value",
        "EOF while parsing a value",
        "缺少值",
    ),
    ("serde.syntax.expected-colon", "expected `:`", "应为 ':'"),
    (
        "serde.syntax.expected-comma-or-bracket",
        "expected `,` or `]`",
        "应为 ',' 或 ']'",
    ),
    (
        "serde.syntax.expected-comma-or-brace",
        "expected `,` or `}`",
        "应为 ',' 或 '}'",
    ),
    (
        "serde.syntax.expected-ident",
        "expected ident",
        "应为字面量（真、假或空值）",
    ),
    (
        "serde.syntax.expected-value",
        "expected value",
        "应为一个值",
    ),
    ("serde.syntax.expected-quote", "expected `\"`", "应为 '\"'"),
    (
        "serde.syntax.invalid-escape",
        "invalid escape",
        "无效的转义序列",
    ),
    (
        "serde.syntax.invalid-number",
        "invalid number",
        "无效的数字",
    ),
    (
        "serde.syntax.number-out-of-range",
        "number out of range",
        "数字超出范围",
    ),
    (
        "serde.syntax.invalid-unicode",
        "invalid unicode code point",
        "无效的 Unicode 码位",
    ),
    (
        "serde.syntax.control-character",
        "control character (\\u0000-\\u001F) found while parsing a string",
        "字符串中有控制字符（U+0000 至 U+001F）",
    ),
    (
        "serde.syntax.key-not-string",
        "key must be a string",
        "键必须是字符串",
    ),
    (
        "serde.syntax.lone-surrogate",
        "lone leading surrogate in hex escape",
        "转义序列中有孤立的代理项",
    ),
    (
        "serde.syntax.trailing-comma",
        "trailing comma",
        "多余的逗号",
    ),
    (
        "serde.syntax.trailing-characters",
        "trailing characters",
        "末尾有多余的字符",
    ),
    (
        "serde.syntax.hex-escape-end",
        "unexpected end of hex escape",
        "十六进制转义序列不完整",
    ),
    (
        "serde.syntax.recursion-limit",
        "recursion limit exceeded",
        "嵌套层数过多",
    ),
    // serde's data errors: keys and values of the file are data, quoted
    (
        "serde.unknown-field",
        "unknown field `{key}`, {expected}",
        "未知的键 '{key}'（{expected}）",
    ),
    (
        "serde.unknown-variant",
        "unknown variant `{value}`, {expected}",
        "未知的取值 '{value}'（{expected}）",
    ),
    ("serde.no-fields", "there are no fields", "此处不允许任何键"),
    (
        "serde.no-variants",
        "there are no variants",
        "没有可选的取值",
    ),
    ("serde.expected-one", "expected `{key}`", "应为 '{key}'"),
    (
        "serde.expected-either",
        "expected `{a}` or `{b}`",
        "应为 '{a}' 或 '{b}'",
    ),
    (
        "serde.expected-one-of",
        "expected one of {keys:l}",
        "应为以下之一：{keys:l}",
    ),
    ("serde.key", "`{key}`", "'{key}'"),
    (
        "serde.missing-field",
        "missing field `{key}`",
        "缺少键 '{key}'",
    ),
    (
        "serde.duplicate-field",
        "duplicate field `{key}`",
        "键 '{key}' 出现了两次",
    ),
    (
        "serde.invalid-type",
        "invalid type: {found}, expected {expected}",
        "类型不对：{found}，应为{expected:w}",
    ),
    (
        "serde.invalid-value",
        "invalid value: {found}, expected {expected}",
        "取值无效：{found}，应为{expected:w}",
    ),
    (
        "serde.invalid-length",
        "invalid length {length}, expected {expected}",
        "长度 {length} 不对，应为{expected:w}",
    ),
    ("serde.found", "{kind} `{value}`", "{kind:w} {value:w}"),
    ("serde.found-quoted", "{kind} {value}", "{kind:w} {value}"),
    ("serde.found-kind", "{kind}", "{kind:w}"),
    (
        "serde.no-variant",
        "data did not match any variant of untagged enum {name}",
        "值的形式不对：应为{name:w}",
    ),
    ("serde.other", "{text}", "无法读取：{text}"),
    // roxmltree's errors (design_axis::XmlError); the position is the editor's line and column
    (
        "xml.at",
        "{problem} at {line}:{column}",
        "第 {line} 行第 {column} 列：{problem}",
    ),
    (
        "xml.xml-prefix-uri",
        "'xml' namespace prefix mapped to wrong URI",
        "前缀 'xml' 映射到了错误的命名空间",
    ),
    (
        "xml.xml-uri",
        "the 'xml' namespace URI is used for not 'xml' prefix",
        "'xml' 的命名空间用在了其他前缀上",
    ),
    (
        "xml.xmlns-uri",
        "the 'xmlns' URI is used, but it must not be declared",
        "声明了 'xmlns' 的命名空间，但不允许声明它",
    ),
    (
        "xml.xmlns-prefix",
        "the 'xmlns' prefix is used, but it must not be",
        "使用了不允许使用的前缀 'xmlns'",
    ),
    (
        "xml.duplicated-namespace",
        "namespace '{name}' is already defined",
        "命名空间 '{name}' 已定义过",
    ),
    (
        "xml.unknown-namespace",
        "an unknown namespace prefix '{name}'",
        "未知的命名空间前缀 '{name}'",
    ),
    (
        "xml.close-tag",
        "expected '{expected}' tag, not '{found}'",
        "应为 '{expected}' 的结束标签，而不是 '{found}'",
    ),
    (
        "xml.entity-close-tag",
        "unexpected close tag",
        "意外的结束标签",
    ),
    (
        "xml.unknown-entity",
        "unknown entity reference '{name}'",
        "未知的实体引用 '{name}'",
    ),
    (
        "xml.malformed-entity",
        "malformed entity reference",
        "实体引用格式错误",
    ),
    (
        "xml.entity-loop",
        "a possible entity reference loop is detected",
        "实体引用可能形成了循环",
    ),
    (
        "xml.unescaped-lt",
        "unescaped '<' found",
        "属性值中有未转义的 '<'",
    ),
    (
        "xml.duplicated-attribute",
        "attribute '{name}' is already defined",
        "属性 '{name}' 出现了两次",
    ),
    (
        "xml.no-root",
        "the document does not have a root node",
        "文档没有根元素",
    ),
    (
        "xml.unclosed-root",
        "the root node was opened but never closed",
        "根元素没有结束",
    ),
    (
        "xml.declaration",
        "unexpected XML declaration",
        "意外的 XML 声明",
    ),
    (
        "xml.dtd",
        "XML with DTD detected",
        "XML 含有文档类型定义，不支持",
    ),
    ("xml.nodes-limit", "nodes limit reached", "节点数量超过上限"),
    (
        "xml.attributes-limit",
        "more than 2^32 attributes were parsed",
        "属性超过 2^32 个",
    ),
    (
        "xml.namespaces-limit",
        "more than 2^16 unique namespaces were parsed",
        "命名空间超过 2^16 个",
    ),
    ("xml.invalid-name", "invalid name token", "无效的名称"),
    (
        "xml.non-xml-char",
        "a non-XML character {char} found",
        "XML 不允许的字符 {char}",
    ),
    (
        "xml.char",
        "expected {expected} not '{found}'",
        "应为{expected:w}，而不是 '{found}'",
    ),
    ("xml.text", "expected '{expected}'", "应为 '{expected}'"),
    ("xml.external-id", "invalid ExternalID", "无效的外部标识"),
    ("xml.comment", "comment contains '--'", "注释中含有 '--'"),
    (
        "xml.character-data",
        "']]>' is not allowed inside a character data",
        "字符数据中不允许出现 ']]>'",
    ),
    ("xml.unknown-token", "unknown token", "无法识别的内容"),
    (
        "xml.end-of-stream",
        "unexpected end of stream",
        "文件意外结束",
    ),
];

/// Enumerated words: the kinds of value serde finds, the types it expects (serde's words and
/// the project file's types), roxmltree's words for the characters it expects.
#[cfg_attr(all(feature = "hot", not(feature = "cold")), allow(dead_code))]
pub(super) const WORDS: &[(&str, &str)] = &[
    ("boolean", "布尔值"),
    ("true", "真"),
    ("false", "假"),
    ("integer", "整数"),
    ("floating point", "小数"),
    ("character", "字符"),
    ("string", "字符串"),
    ("byte array", "字节数组"),
    ("unit value", "空值"),
    ("null", "空值"),
    ("Option value", "可选值"),
    ("sequence", "数组"),
    ("map", "对象"),
    ("enum", "枚举"),
    ("a boolean", "布尔值"),
    ("a string", "字符串"),
    ("a sequence", "数组"),
    ("a map", "对象"),
    ("u8", "非负整数"),
    ("u16", "非负整数"),
    ("u32", "非负整数"),
    ("u64", "非负整数"),
    ("usize", "非负整数"),
    ("i32", "整数"),
    ("i64", "整数"),
    ("f64", "数字"),
    ("f32", "数字"),
    ("an array of length 3", "含 3 个数的数组"),
    ("\"order\" or \"repeat\"", "\"order\" 或 \"repeat\""),
    ("struct ProjectJson", "项目对象"),
    ("struct CalibrationJson", "对象"),
    ("struct PrismJson", "对象"),
    ("struct ConstructionJson", "对象"),
    ("struct SteeringJson", "对象"),
    ("struct TotalStationJson", "对象"),
    ("struct InclinometerSettings", "对象"),
    ("struct CyclesJson", "对象"),
    ("struct OutlierSettings", "对象"),
    ("struct DesignAxisJson", "对象"),
    ("struct ImportJson", "对象"),
    ("struct LogImportJson", "对象"),
    ("struct TimeJson", "对象"),
    ("ColumnJson", "列名、列号或两列的列表"),
    ("ColumnSel", "列名或列号"),
    ("InclinometerJson", "倾斜仪设置"),
    ("a whitespace", "空白"),
    ("a quote", "引号"),
    ("a quote, SYSTEM or PUBLIC", "引号、SYSTEM 或 PUBLIC"),
    ("'>'", " '>'"),
    ("'[' or '>'", " '[' 或 '>'"),
];
