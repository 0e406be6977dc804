//! Every error path of the single-cycle interface gives a typed error with a clear message.

mod common;
use common::load;
use serde_json::{json, Value};
use shieldpose::error::CoreError;
use shieldpose::single_cycle::{self, CycleInputJson};

fn base() -> Value {
    load("vectors/fusion_paper_model2_group1_P1P2P3.json")
}

fn solve(v: Value) -> Result<single_cycle::CycleResultJson, CoreError> {
    let input: CycleInputJson =
        serde_json::from_value(v).map_err(|e| CoreError::InvalidInput(e.to_string()))?;
    single_cycle::solve(&input)
}

fn err(mut edit: impl FnMut(&mut Value)) -> String {
    let mut v = base();
    edit(&mut v);
    solve(v).expect_err("must fail").to_string()
}

#[test]
fn base_case_solves() {
    assert_eq!(solve(base()).unwrap().status, "ok");
}

#[test]
fn each_error_names_its_problem() {
    assert_eq!(
        err(|v| v["model"] = json!(3)),
        "invalid input: model must be 1 or 2, not 3"
    );
    assert_eq!(
        err(|v| v["calibration"]["head_m"] = v["calibration"]["tail_m"].clone()),
        "zero-length shield: tail and head of the calibration survey coincide"
    );
    assert_eq!(
        err(|v| v["calibration"]["head_m"] = json!([28176.833, 23355.424, -2.0])),
        "the shield axis is vertical: no heading can be defined"
    );
    assert_eq!(
        err(|v| v["construction"]["prisms"][1]["name"] = json!("P7")),
        "unknown prism 'P7'"
    );
    assert_eq!(
        err(|v| v["construction"]["prisms"][1]["name"] = json!("P1")),
        "prism 'P1' observed twice in one cycle"
    );
    assert_eq!(
        err(|v| v["construction"]["prisms"][1]["xyz_m"] =
            v["construction"]["prisms"][0]["xyz_m"].clone()),
        "prisms P1 and P2 coincide"
    );
    assert_eq!(
        err(|v| v["calibration"]["prisms"][1]["xyz_m"] =
            v["calibration"]["prisms"][0]["xyz_m"].clone()),
        "prisms P1 and P2 coincide"
    );
    assert_eq!(
        err(|v| v["construction"]["D2"]["matrix_m2"] = json!([[1e-6]])),
        "invalid input: D2.matrix_m2 must be 9×9 for 3 prisms"
    );
    assert_eq!(
        err(|v| v["construction"]["D2"]["matrix_m2"][0][4] = json!(1e-7)),
        "invalid input: D2 must be block diagonal (prisms independent)"
    );
    assert_eq!(
        err(|v| v["construction"]["D2"]["matrix_m2"][0][0] = json!(-1e-6)),
        "covariance matrix D2 of prism P1 is not positive definite"
    );
    assert_eq!(
        err(|v| v["construction"]["inclinometer"]["D0_rad2"] = json!([[0.0, 0.0], [0.0, 0.0]])),
        "covariance matrix D1 is not positive definite"
    );
    assert_eq!(
        err(|v| v["construction"]["inclinometer"]["omega_ss_deg"] = json!(89.9)),
        "invalid input: inclinometer readings (0.6028°, 89.9000°) are not a possible tilt"
    );
    assert!(err(|v| v["construction"]["prisms"]
        .as_array_mut()
        .unwrap()
        .truncate(1))
    .contains("D2.matrix_m2 must be 3×3"));
    assert!(err(|v| v["surprise"] = json!(1)).contains("unknown field `surprise`"));
    assert!(err(|v| v["options"] = json!({"outliers": {"alpah": 0.01}}))
        .contains("unknown field `alpah`"));
    assert_eq!(
        err(|v| v["options"] = json!({"outliers": {"alpha": 2.0}})),
        "invalid input: outliers.alpha must be in (0, 1) (got 2)"
    );
    assert_eq!(
        err(|v| v["options"] = json!({"inclinometer": {"k0": 3.0, "k1": 1.5}})),
        "invalid input: inclinometer.k0 and k1 must satisfy 0 < k0 < k1 (got 3 and 1.5)"
    );
}

#[test]
fn too_few_prisms_and_degenerate_samples() {
    // One prism with the inclinometer: too few.
    let mut v = base();
    v["construction"]["prisms"]
        .as_array_mut()
        .unwrap()
        .truncate(1);
    v["construction"]["D2"]["matrix_m2"] = json!([[1e-6, 0, 0], [0, 1e-6, 0], [0, 0, 1e-6]]);
    assert_eq!(
        solve(v.clone()).err().unwrap(),
        CoreError::TooFewPrisms {
            found: 1,
            needed: 2
        }
    );
    // Two prisms and all samples equal: no usable inclinometer, so not enough prisms.
    let mut v = base();
    v["construction"]["prisms"]
        .as_array_mut()
        .unwrap()
        .truncate(2);
    let m: Vec<Vec<f64>> = (0..6)
        .map(|i| (0..6).map(|j| if i == j { 1e-6 } else { 0.0 }).collect())
        .collect();
    v["construction"]["D2"]["matrix_m2"] = json!(m);
    v["construction"]["inclinometer"] = json!({"samples_deg": vec![[0.6, 0.6]; 10]});
    let e = solve(v).err().unwrap();
    assert_eq!(
        e.to_string(),
        "2 prism(s) and no usable inclinometer samples"
    );
    assert_eq!(
        e,
        CoreError::NoUsableInclinometer {
            prisms: 2,
            why: "all samples are equal".into()
        }
    );
    // Three prisms on one line through the shield and no inclinometer.
    let mut v = base();
    v["construction"]["inclinometer"] = Value::Null;
    for (i, y) in [23357.0, 23358.0, 23359.0].iter().enumerate() {
        v["calibration"]["prisms"][i]["xyz_m"] = json!([28176.0, y, -6.1]);
    }
    assert!(solve(v)
        .err()
        .unwrap()
        .to_string()
        .starts_with("prisms are collinear: P1, P2, P3"));
}
