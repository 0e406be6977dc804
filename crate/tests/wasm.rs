//! The fusion vectors through the wasm export `solveCycle` with plain JS values (run under
//! Node by wasm-bindgen-test-runner): the JS path agrees with the in-crate Rust path to 1e-12
//! relative and with the vectors' expected values; a bad input throws an `Error`.
// The cold module's exports (`--features cold`, or neither feature).
#![cfg(all(target_arch = "wasm32", any(feature = "cold", not(feature = "hot"))))]

use serde_json::{json, Value};
use shieldpose::single_cycle;
use wasm_bindgen::{JsCast, JsValue};
use wasm_bindgen_test::*;

macro_rules! vectors {
    ($($name:literal),* $(,)?) => {
        [$(($name, include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/vectors/", $name)))),*]
    };
}

const FUSION: [(&str, &str); 14] = vectors![
    "fusion_paper_model1_group1_P1P2.json",
    "fusion_paper_model1_group1_P1P2P3.json",
    "fusion_paper_model1_group2_P1P2.json",
    "fusion_paper_model1_group2_P1P2P3.json",
    "fusion_paper_model2_group1_P1P2.json",
    "fusion_paper_model2_group1_P1P2P3.json",
    "fusion_paper_model2_group2_P1P2.json",
    "fusion_paper_model2_group2_P1P2P3.json",
    "fusion_v1_NE_3prisms.json",
    "fusion_v2_SE_2prisms_bigoffset_polar.json",
    "fusion_v3_SW_4prisms_tilt5.json",
    "fusion_v4_NW_4prisms_gross50mm.json",
    "fusion_v5_N_3prisms_model1.json",
    "fusion_v6_E_3prisms_samples.json",
];

fn to_js(v: &Value) -> JsValue {
    js_sys::JSON::parse(&v.to_string()).unwrap()
}

fn from_js(v: &JsValue) -> Value {
    serde_json::from_str(&String::from(js_sys::JSON::stringify(v).unwrap())).unwrap()
}

/// Element-wise comparison of two JSON trees: numbers to `rel` relative (absolute below 1e-300),
/// everything else exactly.
fn agree(path: &str, a: &Value, b: &Value, rel: f64) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!(
                (x - y).abs() <= rel * x.abs().max(y.abs()).max(1e-300),
                "{path}: {x} vs {y}"
            );
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}");
            for (i, (p, q)) in x.iter().zip(y).enumerate() {
                agree(&format!("{path}[{i}]"), p, q, rel);
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: keys");
            for (k, p) in x {
                agree(&format!("{path}.{k}"), p, &y[k], rel);
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

#[wasm_bindgen_test]
fn fusion_vectors_through_solve_cycle() {
    for (name, text) in FUSION {
        let mut v: Value = serde_json::from_str(text).unwrap();
        v["options"] = json!({"outliers": {"exclude": false}, "inclinometer": {"start": "mean", "covariance": "paper"}});
        let js = shieldpose::wasm::solve_cycle(to_js(&v))
            .unwrap_or_else(|_| panic!("{name}: solveCycle threw"));
        assert!(
            js.is_object() && !js.is_instance_of::<js_sys::Map>(),
            "{name}: a plain object"
        );
        let out = from_js(&js);
        let input: single_cycle::CycleInputJson = serde_json::from_value(v.clone()).unwrap();
        let direct = serde_json::to_value(single_cycle::solve(&input).unwrap()).unwrap();
        agree(name, &out, &direct, 1e-12);
        let e = &v["expected"];
        let tol = if e["tail_m"][1].as_f64().unwrap().abs() > 1e6 {
            1e-8
        } else {
            1e-9
        };
        for k in ["tail_m", "head_m"] {
            for i in 0..3 {
                let (g, w) = (out[k][i].as_f64().unwrap(), e[k][i].as_f64().unwrap());
                assert!((g - w).abs() < tol, "{name} {k}[{i}]: {g} vs {w}");
            }
        }
        for k in ["pitch_rad", "roll_rad", "yaw_rad", "sigma0_sq"] {
            let (g, w) = (out[k].as_f64().unwrap(), e[k].as_f64().unwrap());
            assert!(
                (g - w).abs() < 1e-6 * w.abs().max(1e-6),
                "{name} {k}: {g} vs {w}"
            );
        }
        assert_eq!(out["status"], "ok");
    }
}

#[wasm_bindgen_test]
fn bad_input_throws_an_error_with_the_message() {
    let mut v: Value = serde_json::from_str(FUSION[0].1).unwrap();
    v["construction"]["prisms"][0]["name"] = json!("P9");
    let err = shieldpose::wasm::solve_cycle(to_js(&v))
        .err()
        .expect("must throw");
    let err: JsValue = err.into();
    let e = err.dyn_ref::<js_sys::Error>().expect("an Error");
    assert_eq!(String::from(e.message()), "unknown prism 'P9'");
    let err: JsValue = shieldpose::wasm::solve_cycle(JsValue::from_str("nonsense"))
        .err()
        .unwrap()
        .into();
    assert!(
        String::from(err.dyn_ref::<js_sys::Error>().unwrap().message())
            .starts_with("invalid input")
    );
}
