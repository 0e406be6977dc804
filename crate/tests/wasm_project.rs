//! The project editor's bindings and the message catalogue under wasm (wasm-bindgen-test-runner
//! under Node): typed JS objects with the core's key paths and codes, and `messageText` giving
//! the catalogue's English and Chinese.
// The hot module's exports (`--features hot`, or neither feature).
#![cfg(all(target_arch = "wasm32", any(feature = "hot", not(feature = "cold"))))]

use serde_json::Value;
use shieldpose::wasm::{message_text, project_check, project_defaults, project_parse};
use wasm_bindgen::JsValue;
use wasm_bindgen_test::*;

const PROJECT: &str = include_str!("../../../shared/drives/paper_example/project.json");

fn ok<T>(r: Result<T, wasm_bindgen::JsError>) -> T {
    match r {
        Ok(v) => v,
        Err(_) => panic!("the binding threw"),
    }
}

fn from_js(v: &JsValue) -> Value {
    serde_json::from_str(&String::from(js_sys::JSON::stringify(v).unwrap())).unwrap()
}

#[wasm_bindgen_test]
fn check_gives_key_paths_codes_and_the_frame() {
    let v = from_js(&ok(project_check(PROJECT)));
    assert_eq!(v["problems"], serde_json::json!([]));
    // L = |H − T| of the paper's survey
    let l = v["frame"]["length_m"].as_f64().unwrap();
    assert!((l - 6.880_06).abs() < 5e-6, "{l}");
    let mut p: Value = serde_json::from_str(PROJECT).unwrap();
    p["calibration"]["prisms"][1]["name"] = "P1".into();
    p["outliers"]["alpha"] = 2.into();
    let v = from_js(&ok(project_check(&p.to_string())));
    let keys: Vec<(&str, &str)> = v["problems"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| (x["key"].as_str().unwrap(), x["code"].as_str().unwrap()))
        .collect();
    assert_eq!(
        keys,
        [
            ("calibration.prisms[1].name", "project.duplicate-name"),
            ("outliers.alpha", "project.out-of-range")
        ]
    );
    assert_eq!(v["problems"][1]["params"]["value"], 2.0);
    let parsed = from_js(&ok(project_parse("{\"calibration\": 3}")));
    assert_eq!(parsed["problems"][0]["code"], "project.syntax");
    assert!(parsed.get("project").is_none() || parsed["project"].is_null());
    let d = from_js(&ok(project_defaults()));
    assert_eq!(d["tolerance_mm"], 50.0);
    assert_eq!(d["empty"]["calibration"]["prisms"][2]["name"], "P3");
}

#[wasm_bindgen_test]
fn message_text_renders_the_catalogue() {
    let params = js_sys::Object::new();
    js_sys::Reflect::set(&params, &"text".into(), &"abc".into()).unwrap();
    let en = ok(message_text(
        "unparsable-number",
        params.clone().into(),
        "en",
    ));
    // the hot module alone is built without the Chinese: English until the app gives it the
    // texts of web/src/catalogue-zh.json (its Chinese chunk), as key\ttext lines
    #[cfg(all(feature = "hot", not(feature = "cold")))]
    {
        assert_eq!(
            ok(message_text(
                "unparsable-number",
                params.clone().into(),
                "zh"
            )),
            "unparsable number 'abc'"
        );
        let file: Value = serde_json::from_str(include_str!("../../web/src/catalogue-zh.json"))
            .expect("catalogue-zh.json");
        let lines = |k: &str| -> String {
            let map = file[k].as_object().expect(k);
            map.iter()
                .map(|(k, v)| format!("{k}\t{}\n", v.as_str().unwrap_or_default()))
                .collect()
        };
        shieldpose::wasm::set_chinese_texts(&lines("templates"), &lines("words"));
    }
    let zh = ok(message_text("unparsable-number", params.into(), "zh-CN"));
    assert_eq!(en, "unparsable number 'abc'");
    assert_eq!(zh, "无法解析的数字 'abc'");
    let n = js_sys::Object::new();
    js_sys::Reflect::set(&n, &"prisms".into(), &JsValue::from_f64(2.0)).unwrap();
    assert_eq!(
        ok(message_text("cycle.no-usable-inclinometer", n.into(), "zh")),
        "2 个棱镜且没有可用的倾斜仪样本"
    );
    // a word marked for translation (`{kind:w}`) and a nested message
    let m = js_sys::Object::new();
    js_sys::Reflect::set(&m, &"kind".into(), &"ISO 8601".into()).unwrap();
    js_sys::Reflect::set(&m, &"log".into(), &"numeric".into()).unwrap();
    js_sys::Reflect::set(&m, &"text".into(), &"2025-09-16T08:05:08Z".into()).unwrap();
    assert_eq!(
        ok(message_text("time-kind", m.into(), "zh")),
        "数值时间的日志中出现ISO 8601 时间 2025-09-16T08:05:08Z"
    );
}
