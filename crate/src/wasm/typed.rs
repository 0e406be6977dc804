//! The typed results of `Pipeline` for JS (issue 12 "One typed contract"): the core's
//! [`ResultTable`] as typed arrays (one copy out of wasm memory per column, no text) and the
//! run's messages as plain objects. Transport only: what the fields mean is in the core
//! (`crate/src/pipeline/results/table.rs`, `reason.rs`); the TypeScript types below go into the
//! generated `shieldpose.d.ts`.

use crate::pipeline::{ResultTable, RunSummary, CYCLE_F64, RESIDUAL_F64};
use js_sys::{Array, Float64Array, Object, Reflect, Uint32Array, Uint8Array};
use serde::Serialize;
use std::collections::BTreeMap;
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS_TYPES: &'static str = r#"
/** Per-cycle number columns by name (CYCLE_F64 of crate/src/pipeline/results/table.rs; NaN: empty). */
export type NumberColumns = Record<string, Float64Array>;
/** The typed results of a run (Pipeline.table()). */
export interface ResultTable {
  /** cycles */
  n: number;
  /** per cycle: the results CSV's cycle, time, status and excluded text */
  cycle: string[];
  time: string[];
  status: string[];
  excluded: string[];
  /** per cycle: 0 ok, 1 prisms-only, 2 prism-excluded, 3 error */
  statusCode: Uint8Array;
  /** per cycle: why it failed, typed (the status is `error: ` and its English), null when solved */
  statusMessage: (CoreMessage | null)[];
  numbers: NumberColumns;
  /** cycle i's residual rows are residualStart[i] .. residualStart[i + 1] */
  residualStart: Uint32Array;
  /** per residual row: index into names of its observation and unit; flagged 0/1 */
  residualObservation: Uint32Array;
  residualUnit: Uint32Array;
  residualFlagged: Uint8Array;
  /** per residual row: residual, w, redundancy, mdb, ext_tail_mm, ext_head_mm (NaN: empty) */
  residualNumbers: NumberColumns;
  names: string[];
  /** cycle i's kept samples are sampleStart[i] .. sampleStart[i + 1]: pitch, roll interleaved in samplesDeg */
  sampleStart: Uint32Array;
  samplesDeg: Float64Array;
  sampleWeights: Float64Array;
  /** the design axis the run used (the JSON export's design_axis), or null */
  axis: { source: string; start_chainage_m: number; end_chainage_m: number; tolerance_mm: number } | null;
}
/** Cycles from .. from + n of a run's typed results so far (Pipeline.tablePart(), also while it
 * runs): the per-cycle fields of ResultTable only; sampleStart has n + 1 entries (cycle from + i
 * kept samples when sampleStart[i + 1] > sampleStart[i]); hasAxis: the run has a design axis. */
export type TablePart = Pick<ResultTable, 'n' | 'cycle' | 'time' | 'status' | 'excluded' | 'statusCode' | 'statusMessage' | 'numbers' | 'sampleStart'> & {
  from: number;
  hasAxis: boolean;
};
/** ResultTable without the per-cycle fields of TablePart (Pipeline.tableRest(), after finish()):
 * the app joins it with the parts it has sent (web/src/parts.ts joinTable). */
export type TableRest = Omit<ResultTable, 'cycle' | 'time' | 'status' | 'excluded' | 'statusCode' | 'statusMessage' | 'numbers'>;
/** A typed core message (crate/src/messages): rendered in a language by messageText(code, params, lang). */
export interface CoreMessage { code: string; params: Record<string, string | number | object> }
/** A rejected row: code is the core's stable reason code, params its values by name. */
export interface RejectedRow { code: string; params: Record<string, string>; file: string; line: number; column: string; text: string }
export interface LogSummary { path: string; rowsRead: number; accepted: number; rejected: number; outsideAnyCycle: number | null; timeKind: string | null }
/** The run's messages (Pipeline.messages()), as data. */
export interface RunMessages { files: LogSummary[]; rejected: RejectedRow[]; cycleErrors: { cycle: string; message: string; code: string; params: Record<string, string | number | object> }[]; warnings: CoreMessage[] }
"#;

#[wasm_bindgen]
extern "C" {
    #[wasm_bindgen(typescript_type = "ResultTable")]
    pub type JsResultTable;
    #[wasm_bindgen(typescript_type = "RunMessages")]
    pub type JsRunMessages;
    #[wasm_bindgen(typescript_type = "TablePart")]
    pub type JsTablePart;
    #[wasm_bindgen(typescript_type = "TableRest")]
    pub type JsTableRest;
}

fn set(o: &Object, k: &str, v: &JsValue) -> Result<(), JsValue> {
    Reflect::set(o, &JsValue::from_str(k), v).map(|_| ())
}

fn texts(v: &[String]) -> JsValue {
    v.iter()
        .map(|s| JsValue::from_str(s))
        .collect::<Array>()
        .into()
}

fn numbers(names: &[&str], cols: &[Vec<f64>]) -> Result<JsValue, JsValue> {
    let o = Object::new();
    for (n, c) in names.iter().zip(cols) {
        set(&o, n, &Float64Array::from(c.as_slice()).into())?;
    }
    Ok(o.into())
}

fn serializer() -> serde_wasm_bindgen::Serializer {
    serde_wasm_bindgen::Serializer::new()
        .serialize_maps_as_objects(true)
        .serialize_missing_as_null(true)
}

pub(super) fn table(t: &ResultTable, run: &RunSummary) -> Result<JsResultTable, JsValue> {
    let o = rest(t, run)?;
    set(&o, "cycle", &texts(&t.cycle))?;
    set(&o, "time", &texts(&t.time))?;
    set(&o, "status", &texts(&t.status))?;
    set(&o, "excluded", &texts(&t.excluded))?;
    set(
        &o,
        "statusCode",
        &Uint8Array::from(t.status_code.as_slice()).into(),
    )?;
    set(
        &o,
        "statusMessage",
        &t.status_message.serialize(&serializer())?,
    )?;
    set(&o, "numbers", &numbers(&CYCLE_F64, &t.numbers)?)?;
    Ok(JsValue::from(o).unchecked_into())
}

/// What [`table`] has beyond the per-cycle fields of [`part`]: the cycle count, the residual
/// rows, the kept samples, the names and the design axis (`TableRest` in the .d.ts).
fn rest(t: &ResultTable, run: &RunSummary) -> Result<Object, JsValue> {
    let o = Object::new();
    set(&o, "n", &JsValue::from(t.len() as u32))?;
    set(
        &o,
        "residualStart",
        &Uint32Array::from(t.residual_start.as_slice()).into(),
    )?;
    set(
        &o,
        "residualObservation",
        &Uint32Array::from(t.residual_observation.as_slice()).into(),
    )?;
    set(
        &o,
        "residualUnit",
        &Uint32Array::from(t.residual_unit.as_slice()).into(),
    )?;
    set(
        &o,
        "residualFlagged",
        &Uint8Array::from(t.residual_flagged.as_slice()).into(),
    )?;
    set(
        &o,
        "residualNumbers",
        &numbers(&RESIDUAL_F64, &t.residual_numbers)?,
    )?;
    set(&o, "names", &texts(&t.names))?;
    set(
        &o,
        "sampleStart",
        &Uint32Array::from(t.sample_start.as_slice()).into(),
    )?;
    set(
        &o,
        "samplesDeg",
        &Float64Array::from(t.samples_deg.as_slice()).into(),
    )?;
    set(
        &o,
        "sampleWeights",
        &Float64Array::from(t.sample_weights.as_slice()).into(),
    )?;
    let axis = run.design_axis.as_ref().map(|a| AxisOut {
        source: a.source,
        start_chainage_m: a.start_chainage_m,
        end_chainage_m: a.end_chainage_m,
        tolerance_mm: a.tolerance_mm,
    });
    set(&o, "axis", &axis.serialize(&serializer())?)?;
    Ok(o)
}

pub(super) fn table_rest(t: &ResultTable, run: &RunSummary) -> Result<JsTableRest, JsValue> {
    Ok(JsValue::from(rest(t, run)?).unchecked_into())
}

/// Cycles `from..from + max` of `t` (fewer at its end): the per-cycle fields of [`table`].
pub(super) fn part(
    t: &ResultTable,
    from: usize,
    max: usize,
    has_axis: bool,
) -> Result<JsTablePart, JsValue> {
    let from = from.min(t.len());
    let to = from.saturating_add(max).min(t.len());
    let cols: Vec<&[f64]> = t.numbers.iter().map(|c| &c[from..to]).collect();
    let o = Object::new();
    set(&o, "from", &JsValue::from(from as u32))?;
    set(&o, "n", &JsValue::from((to - from) as u32))?;
    set(&o, "cycle", &texts(&t.cycle[from..to]))?;
    set(&o, "time", &texts(&t.time[from..to]))?;
    set(&o, "status", &texts(&t.status[from..to]))?;
    set(&o, "excluded", &texts(&t.excluded[from..to]))?;
    set(
        &o,
        "statusCode",
        &Uint8Array::from(&t.status_code[from..to]).into(),
    )?;
    set(
        &o,
        "statusMessage",
        &t.status_message[from..to].serialize(&serializer())?,
    )?;
    let numbers = Object::new();
    for (n, c) in CYCLE_F64.iter().zip(cols) {
        set(&numbers, n, &Float64Array::from(c).into())?;
    }
    set(&o, "numbers", &numbers.into())?;
    set(
        &o,
        "sampleStart",
        &Uint32Array::from(&t.sample_start[from..=to]).into(),
    )?;
    set(&o, "hasAxis", &JsValue::from(has_axis))?;
    Ok(JsValue::from(o).unchecked_into())
}

#[derive(Serialize)]
struct AxisOut {
    source: &'static str,
    start_chainage_m: f64,
    end_chainage_m: f64,
    tolerance_mm: f64,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Rejected<'a> {
    code: &'static str,
    params: Params,
    file: &'a str,
    line: u64,
    column: &'a str,
    text: String,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Log<'a> {
    path: &'a str,
    rows_read: usize,
    accepted: usize,
    rejected: usize,
    outside_any_cycle: Option<usize>,
    time_kind: Option<&'static str>,
}

/// A failed cycle: the English text and the typed message (`code`, `params`: `messageText`).
#[derive(Serialize)]
struct CycleError<'a> {
    cycle: &'a str,
    message: &'a str,
    code: &'a str,
    params: &'a BTreeMap<String, crate::messages::Param>,
}

#[derive(Serialize)]
#[serde(rename_all = "camelCase")]
struct Messages<'a> {
    files: Vec<Log<'a>>,
    rejected: Vec<Rejected<'a>>,
    cycle_errors: Vec<CycleError<'a>>,
    warnings: Vec<&'a crate::messages::Message>,
}

/// A rejection's params, serialised as an object (`{name: text}`; a repeated name keeps its last
/// text, as a map's insert would). Not a `BTreeMap`: the wasm would hold a B-tree instance of its
/// own for it (about 1 KB gzip of the app's first load).
struct Params(Vec<(&'static str, String)>);

impl Serialize for Params {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::SerializeMap;
        let last = |i: usize, k: &str| self.0[i + 1..].iter().all(|(k2, _)| *k2 != k);
        let n = (0..self.0.len()).filter(|&i| last(i, self.0[i].0)).count();
        let mut m = s.serialize_map(Some(n))?;
        for (i, (k, v)) in self.0.iter().enumerate() {
            if last(i, k) {
                m.serialize_entry(k, v)?;
            }
        }
        m.end()
    }
}

pub(super) fn messages(run: &RunSummary) -> Result<JsRunMessages, serde_wasm_bindgen::Error> {
    let logs = [&run.total_station, &run.inclinometer];
    let m = Messages {
        files: logs
            .iter()
            .map(|f| Log {
                path: &f.path,
                rows_read: f.rows_read,
                accepted: f.accepted,
                rejected: f.rejected,
                outside_any_cycle: f.outside_any_cycle,
                time_kind: f.time_kind,
            })
            .collect(),
        rejected: logs
            .iter()
            .flat_map(|f| {
                f.rejections.iter().map(|r| Rejected {
                    code: r.reason.code(),
                    params: Params(r.reason.params()),
                    file: &f.path,
                    line: r.line,
                    column: &r.column,
                    text: r.reason.to_string(),
                })
            })
            .collect(),
        cycle_errors: run
            .errors
            .iter()
            .map(|(c, e)| CycleError {
                cycle: c,
                message: e.as_str(),
                code: &e.message.code,
                params: &e.message.params,
            })
            .collect(),
        warnings: run
            .design_axis
            .iter()
            .flat_map(|a| a.messages.iter())
            .collect(),
    };
    Ok(m.serialize(&serializer())?.unchecked_into())
}
