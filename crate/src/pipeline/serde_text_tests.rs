//! serde's own errors on the project file's types, read back: the typed form gives serde's text
//! exactly (English), words it in Chinese without serde's English, and the key path at
//! serde's position is the one `serde_path_to_error` tracks while deserialising.

use super::*;
use crate::messages::Lang;
use crate::pipeline::ProjectJson;

/// A complete calibration (the paper example's).
const CAL: &str = r#""calibration": {"tail_m": [28176.833, 23355.424, -8.670], "head_m": [28176.806, 23362.304, -8.663],
    "prisms": [{"name": "P1", "xyz_m": [28175.998, 23358.760, -6.178]}, {"name": "P2", "xyz_m": [28176.991, 23354.863, -6.095]}],
    "omega_p_deg": 0.1, "omega_s_deg": 0.1, "theta_deg": 0.1}"#;

/// serde's text of `json` as a `ProjectJson`, without its position.
fn serde_text(json: &str) -> (String, serde_json::Error) {
    let e = serde_json::from_str::<ProjectJson>(json).unwrap_err();
    let t = e.to_string();
    let at = format!(" at line {} column {}", e.line(), e.column());
    (t.strip_suffix(&at).unwrap_or(&t).to_string(), e)
}

/// Latin letters left in a Chinese text once quoted data ('…', "…") is taken out.
fn latin(zh: &str) -> String {
    let mut out = String::new();
    let mut quote = None;
    for c in zh.chars() {
        match quote {
            Some(q) if c == q => quote = None,
            Some(_) => {}
            None if c == '\'' || c == '"' => quote = Some(c),
            None if c.is_ascii_alphabetic() => out.push(c),
            None => {}
        }
    }
    out
}

#[test]
fn serde_data_errors_are_typed_and_give_their_text_back() {
    let base = CAL;
    type Is = fn(&SerdeText) -> bool;
    let cases: &[(String, Is)] = &[
        (format!("{{{base}, \"modell\": 2}}"), |t| {
            matches!(t, SerdeText::UnknownField { field, known } if field == "modell" && known.contains(&"model".to_string()) && known.len() > 2)
        }),
        (format!("{{{base}, \"model\": \"two\"}}"), |t| {
            matches!(t, SerdeText::InvalidType { found, expected } if found.kind == "string" && found.value.as_deref() == Some("\"two\"") && expected == "u8")
        }),
        (format!("{{{base}, \"model\": -1}}"), |t| {
            matches!(t, SerdeText::InvalidValue { found, expected } if found.kind == "integer" && found.value.as_deref() == Some("`-1`") && expected == "u8")
        }),
        (format!("{{{base}, \"model\": true}}"), |t| {
            matches!(t, SerdeText::InvalidType { found, .. } if found.kind == "boolean" && found.value.as_deref() == Some("`true`"))
        }),
        (format!("{{{base}, \"name\": {{}}}}"), |t| {
            matches!(t, SerdeText::InvalidType { found, expected } if found.kind == "map" && found.value.is_none() && expected == "a string")
        }),
        (format!("{{{base}, \"cycles\": 5}}"), |t| {
            matches!(t, SerdeText::InvalidType { expected, .. } if expected == "struct CyclesJson")
        }),
        (format!("{{{base}, \"name\": 5}}"), |t| {
            matches!(t, SerdeText::InvalidType { found, expected } if found.kind == "integer" && expected == "a string")
        }),
        ("{\"model\": 2}".to_string(), |t| {
            matches!(t, SerdeText::MissingField(f) if f == "calibration")
        }),
        (
            r#"{"calibration": {"prisms": [{"name": "P1", "xyz_m": [1, 2, 3]}]}}"#.to_string(),
            |t| matches!(t, SerdeText::MissingField(f) if f == "tail_m"),
        ),
        (
            r#"{"calibration": {"prisms": [{"name": "P1", "xyz_m": [1, 2]}]}}"#.to_string(),
            |t| matches!(t, SerdeText::InvalidLength { length, .. } if length == "2"),
        ),
        (
            format!("{{{base}, \"import\": {{\"total_station\": {{\"columns\": {{\"x\": true}}}}}}}}"),
            |t| matches!(t, SerdeText::NoVariant(n) if n == "ColumnJson"),
        ),
        (
            format!("{{{base}, \"import\": {{\"total_station\": {{\"time\": {{\"zone\": \"Z\", \"fromat\": 1}}}}}}}}"),
            |t| {
                matches!(t, SerdeText::UnknownField { field, known } if field == "fromat" && known == &["format", "zone", "date"])
            },
        ),
        // the measuring order and the split rule (formats.md 1.1 "Observation cycles")
        (format!("{{{base}, \"cycles\": {{\"split\": \"repeats\"}}}}"), |t| {
            matches!(t, SerdeText::UnknownVariant { variant, known } if variant == "repeats" && known == &["order", "repeat"])
        }),
        (format!("{{{base}, \"cycles\": {{\"split\": 1}}}}"), |t| {
            matches!(t, SerdeText::InvalidType { found, expected } if found.kind == "integer" && expected == "\"order\" or \"repeat\"")
        }),
        (format!("{{{base}, \"cycles\": {{\"order\": [\"P1\", 2]}}}}"), |t| {
            matches!(t, SerdeText::InvalidType { found, expected } if found.kind == "integer" && expected == "a string")
        }),
        (format!("{{{base}, \"cycles\": {{\"order\": \"P1\"}}}}"), |t| {
            matches!(t, SerdeText::InvalidType { found, expected } if found.kind == "string" && expected == "a sequence")
        }),
    ];
    for (json, is) in cases {
        let (text, _) = serde_text(json);
        let t = SerdeText::parse(&text);
        assert!(is(&t), "{json}: {t:?} from {text}");
        assert_eq!(t.to_string(), text);
        let m = t.message();
        assert!(crate::messages::Message::is_known(&m.code), "{}", m.code);
        assert_eq!(m.render(Lang::En), text);
        let zh = m.render(Lang::Zh);
        assert_ne!(zh, text);
        assert!(!zh.contains('`'), "{zh}");
        // the type names and JSON's words are translated; only data (quoted) stays Latin
        assert_eq!(latin(&zh), "", "{json}: {zh}");
    }
}

#[test]
fn known_keys_render_in_the_language() {
    let t = SerdeText::parse("unknown field `fromat`, expected one of `format`, `zone`, `date`");
    assert_eq!(
        t.message().render(Lang::Zh),
        "未知的键 'fromat'（应为以下之一：'format'、\u{200B}'zone'、\u{200B}'date'）"
    );
    let t = SerdeText::parse("unknown field `x`, expected `a` or `b`");
    assert_eq!(
        t,
        SerdeText::UnknownField {
            field: "x".into(),
            known: vec!["a".into(), "b".into()]
        }
    );
    assert_eq!(
        t.message().render(Lang::Zh),
        "未知的键 'x'（应为 'a' 或 'b'）"
    );
    let t = SerdeText::parse("duplicate field `model`");
    assert_eq!(t, SerdeText::DuplicateField("model".into()));
    assert_eq!(t.message().render(Lang::Zh), "键 'model' 出现了两次");
    let t = SerdeText::parse("unknown field `x`, there are no fields");
    assert_eq!(
        t.message().render(Lang::Zh),
        "未知的键 'x'（此处不允许任何键）"
    );
}

#[test]
fn syntax_errors_are_typed() {
    for (json, code) in [
        ("{\"model\": 2", "eof-object"),
        ("[1, 2", "eof-list"),
        ("{\"model\": 2,,}", "key-not-string"),
        ("{\"model\": 2,}", "trailing-comma"),
        ("{\"model\" 2}", "expected-colon"),
        ("{\"model\": 2 \"x\": 1}", "expected-comma-or-brace"),
        ("{\"model\": tru}", "expected-ident"),
        ("{\"model\": }", "expected-value"),
        ("{\"model\": 2} x", "trailing-characters"),
        ("{\"name\": \"a\\q\"}", "invalid-escape"),
    ] {
        let e = serde_json::from_str::<serde_json::Value>(json).unwrap_err();
        let t = e.to_string();
        let text = t
            .strip_suffix(&format!(" at line {} column {}", e.line(), e.column()))
            .unwrap();
        let typed = SerdeText::parse(text);
        assert_eq!(
            typed,
            SerdeText::Syntax(format!("serde.syntax.{code}").leak()),
            "{json}"
        );
        assert_eq!(typed.message().render(Lang::En), text);
        assert_eq!(latin(&typed.message().render(Lang::Zh)), "", "{json}");
        // the text's problem, at its line and column: no key path
        assert_eq!(
            key_path_at(json, e.line(), e.column(), &typed),
            "",
            "{json}"
        );
    }
    // a text the grammar does not know stays as it is
    let t = SerdeText::parse("cycles.split: must be \"order\" or \"repeat\" (got 5)");
    assert!(matches!(t, SerdeText::Other(_)));
    assert_eq!(
        t.to_string(),
        "cycles.split: must be \"order\" or \"repeat\" (got 5)"
    );
}

/// The key path at serde's position is the path `serde_path_to_error` records.
#[cfg(not(target_arch = "wasm32"))]
#[test]
fn key_path_at_serde_position_is_serde_path_to_error_path() {
    let base = CAL;
    for json in [
        format!("{{{base}, \"modell\": 2}}"),
        format!("{{{base},\n  \"model\": \"two\"}}"),
        format!("{{\n{base},\r\n \"cycles\": {{\"max_gap_s\": \"x\"}}}}"),
        r#"{"calibration": {"prisms": [{"name": "P1", "xyz_m": [1, 2, 3]}, {"name": 7}]}}"#
            .to_string(),
        r#"{"calibration": {"prisms": [{"name": "P1", "xyz_m": [1, 2]}]}}"#.to_string(),
        format!("{{{base}, \"import\": {{\"total_station\": {{\"columns\": {{\"x\": true}}}}}}}}"),
        format!("{{{base}, \"import\": {{\"inclinometer\": {{\"time\": {{\"zone\": \"Z\", \"fromat\": 1}}}}}}}}"),
        format!("{{{base}, \"import\": {{\"inclinometer\": {{\"header\": \"yes\"}}}}}}"),
        format!("{{{base}, \"steering\": {{\"ahead_rings\": \"5\"}}}}"),
        format!("{{{base}, \"na\\u006de\": 5}}"),
        r#"{"calibration": {"prisms": [{"name": "P1", "xyz_m": [1, 2, 3]}]}}"#.to_string(),
        r#"{"calibration": {"prisms": [{"name": "P1"}], "tail_m": [1, 2, 3]}}"#.to_string(),
        "{\"model\": 2}".to_string(),
    ] {
        let mut de = serde_json::Deserializer::from_str(&json);
        let e = serde_path_to_error::deserialize::<_, ProjectJson>(&mut de).unwrap_err();
        let want = e.path().to_string();
        let want = if want == "." { String::new() } else { want };
        let (text, _) = serde_text(&json);
        let got = key_path_at(
            &json,
            e.inner().line(),
            e.inner().column(),
            &SerdeText::parse(&text),
        );
        assert_eq!(got, want, "{json}: {}", e.inner());
    }
}
