//! The written files (formats.md "Written files", "What the CLI prints on stderr"): results CSV,
//! residuals CSV, the stderr text and a JSON export of everything (the HTML report: `report/`).
//! Floats are printed with Rust's shortest round-trip `Display` (full precision).

use super::float_text::push_f64;
use super::results::{
    AxisColumns, AxisDeviation, CycleResult, DesignAxisSummary, FileSummary, Outcome, Output,
    RunSummary,
};
use serde::Serialize;
use std::fmt::Write;

/// The results CSV columns, in order.
pub const RESULTS_COLUMNS: [&str; 24] = [
    "cycle",
    "time",
    "status",
    "prisms",
    "excluded",
    "incl_samples",
    "incl_rejected",
    "tail_x",
    "tail_y",
    "tail_z",
    "head_x",
    "head_y",
    "head_z",
    "pitch_deg",
    "roll_deg",
    "yaw_deg",
    "sd_tail_x_mm",
    "sd_tail_y_mm",
    "sd_tail_z_mm",
    "sd_head_x_mm",
    "sd_head_y_mm",
    "sd_head_z_mm",
    "sigma0",
    "flagged",
];

/// The columns that follow [`RESULTS_COLUMNS`] when the run has a design axis, in order.
pub const DESIGN_AXIS_COLUMNS: [&str; 11] = [
    "chainage_tail_m",
    "hdev_tail_mm",
    "vdev_tail_mm",
    "chainage_head_m",
    "hdev_head_mm",
    "vdev_head_mm",
    "alarm",
    "sd_hdev_tail_mm",
    "sd_vdev_tail_mm",
    "sd_hdev_head_mm",
    "sd_vdev_head_mm",
];

/// The residuals CSV columns, in order (the last three: formats.md 1.1, [`crate::reliability`]).
pub const RESIDUALS_COLUMNS: [&str; 10] = [
    "cycle",
    "observation",
    "unit",
    "residual",
    "w",
    "redundancy",
    "flagged",
    "mdb",
    "ext_tail_mm",
    "ext_head_mm",
];

fn is_number(s: &str) -> bool {
    s.bytes()
        .all(|b| b.is_ascii_digit() || matches!(b, b'+' | b'-' | b'.' | b'e' | b'E'))
        && super::float_parse::parse_f64(s).is_some_and(f64::is_finite)
}

/// A text field for a written CSV: a leading `'` against formula injection (text starting with
/// `=`, `+`, `-`, `@` that is not a number), then CSV quoting when needed.
pub fn text_field(s: &str) -> String {
    let guarded = if s.starts_with(['=', '+', '-', '@']) && !is_number(s) {
        format!("'{s}")
    } else {
        s.to_string()
    };
    if guarded.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", guarded.replace('"', "\"\""))
    } else {
        guarded
    }
}

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

/// [`opt`] of a number, written by [`push_f64`] (the same text).
fn opt_f64(v: Option<f64>) -> String {
    let mut s = String::new();
    push_opt_f64(&mut s, v);
    s
}

/// The [`DESIGN_AXIS_COLUMNS`] fields; a point outside the axis leaves its five empty.
fn axis_fields(a: &AxisColumns) -> [String; 11] {
    let (t, h) = (a.tail.as_ref(), a.head.as_ref());
    let f = |p: Option<&AxisDeviation>, v: fn(&AxisDeviation) -> f64| opt_f64(p.map(v));
    // vdev and its σ are empty also where the chainage lies outside the profile.
    let g =
        |p: Option<&AxisDeviation>, v: fn(&AxisDeviation) -> Option<f64>| opt_f64(p.and_then(v));
    [
        f(t, |p| p.chainage_m),
        f(t, |p| p.hdev_mm),
        g(t, |p| p.vdev_mm),
        f(h, |p| p.chainage_m),
        f(h, |p| p.hdev_mm),
        g(h, |p| p.vdev_mm),
        opt(a.alarm.map(u8::from)),
        f(t, |p| p.sd_hdev_mm),
        g(t, |p| p.sd_vdev_mm),
        f(h, |p| p.sd_hdev_mm),
        g(h, |p| p.sd_vdev_mm),
    ]
}

impl Output {
    /// The results CSV columns of this run: [`RESULTS_COLUMNS`], then [`DESIGN_AXIS_COLUMNS`]
    /// when the run has a design axis.
    pub fn results_columns(&self) -> Vec<&'static str> {
        let axis: &[&str] = if self.design_axis.is_some() {
            &DESIGN_AXIS_COLUMNS
        } else {
            &[]
        };
        RESULTS_COLUMNS.iter().chain(axis).copied().collect()
    }

    /// One row per cycle.
    pub fn results_csv(&self) -> String {
        let mut out = String::new();
        let columns = self.results_columns();
        out.push_str(&columns.join(","));
        out.push('\n');
        for c in &self.cycles {
            write_results_row(c, columns.len(), &mut out);
        }
        out
    }

    /// One row per observation per solved cycle.
    pub fn residuals_csv(&self) -> String {
        let mut out = String::new();
        out.push_str(&RESIDUALS_COLUMNS.join(","));
        out.push('\n');
        for c in &self.cycles {
            write_residual_rows(c, &mut out);
        }
        out
    }

    /// The stderr lines: rejected rows (total station, then inclinometer), failed cycles, then
    /// one summary line per log.
    pub fn stderr_text(&self) -> String {
        let errors = self.cycles.iter().filter_map(|c| match &c.outcome {
            Outcome::Error(e) => Some((c.cycle.as_str(), e.as_str())),
            Outcome::Solved(_) => None,
        });
        stderr_text(
            self.design_axis.as_ref(),
            &self.total_station,
            &self.inclinometer,
            errors,
        )
    }

    /// Everything as one JSON document.
    pub fn json(&self) -> String {
        let mut by_status = std::collections::BTreeMap::new();
        for c in &self.cycles {
            *by_status.entry(status_key(c).to_string()).or_insert(0) += 1;
        }
        let h = JsonHead {
            project: &self.project,
            total_station: &self.total_station,
            inclinometer: &self.inclinometer,
            design_axis: self.design_axis.as_ref(),
            cycles: self.cycles.len(),
            by_status: &by_status,
            rings: self.rings.as_deref(),
        };
        json_doc(&h, &self.cycles)
    }
}

impl RunSummary {
    /// As [`Output::stderr_text`].
    pub fn stderr_text(&self) -> String {
        stderr_text(
            self.design_axis.as_ref(),
            &self.total_station,
            &self.inclinometer,
            self.errors.iter().map(|(a, b)| (a.as_str(), b.as_str())),
        )
    }

    /// As [`Output::json`], with the cycle objects the run wrote to `json_cycles`.
    pub fn write_json(
        &self,
        json_cycles: &mut dyn std::io::Read,
        w: &mut dyn std::io::Write,
    ) -> std::io::Result<()> {
        write_json(&self.json_head(), json_cycles, w)
    }

    /// The JSON export's text before and after its cycle objects: `head`, the bytes the run
    /// wrote to `json_cycles`, `tail` is [`RunSummary::write_json`]'s document (so the cycle
    /// objects can be passed on while the run goes).
    pub fn json_envelope(&self) -> (String, &'static str) {
        json_envelope(&self.json_head())
    }

    fn json_head(&self) -> JsonHead<'_> {
        JsonHead {
            project: &self.project,
            total_station: &self.total_station,
            inclinometer: &self.inclinometer,
            design_axis: self.design_axis.as_ref(),
            cycles: self.cycles,
            by_status: &self.by_status,
            rings: self.rings.as_deref(),
        }
    }
}

/// The `summary.by_status` key of a cycle.
pub(crate) fn status_key(c: &CycleResult) -> &str {
    match &c.outcome {
        Outcome::Solved(s) => s.status,
        Outcome::Error(_) => "error",
    }
}

/// Everything of the JSON export but the cycles.
pub(crate) struct JsonHead<'a> {
    pub project: &'a super::project::Project,
    pub total_station: &'a FileSummary,
    pub inclinometer: &'a FileSummary,
    pub design_axis: Option<&'a DesignAxisSummary>,
    pub cycles: usize,
    pub by_status: &'a std::collections::BTreeMap<String, usize>,
    /// The ring table (`docs/steering.md` "Ring table").
    pub rings: Option<&'a [super::steering::RingRecord]>,
}

/// The JSON export (pretty-printed) with the given cycles.
pub(crate) fn json_doc(h: &JsonHead<'_>, cycles: &[CycleResult]) -> String {
    #[derive(Serialize)]
    struct Doc<'a> {
        format: &'static str,
        summary: Summary<'a>,
        settings: &'a super::project::ProjectJson,
        #[serde(skip_serializing_if = "Option::is_none")]
        design_axis: Option<&'a DesignAxisSummary>,
        #[serde(skip_serializing_if = "Option::is_none")]
        rings: Option<&'a [super::steering::RingRecord]>,
        cycles: &'a [CycleResult],
    }
    #[derive(Serialize)]
    struct Summary<'a> {
        cycles: usize,
        by_status: &'a std::collections::BTreeMap<String, usize>,
        total_station: &'a FileSummary,
        inclinometer: &'a FileSummary,
    }
    let doc = Doc {
        format: "shieldpose-results/1",
        summary: Summary {
            cycles: h.cycles,
            by_status: h.by_status,
            total_station: h.total_station,
            inclinometer: h.inclinometer,
        },
        settings: &h.project.json,
        design_axis: h.design_axis,
        rings: h.rings,
        cycles,
    };
    serde_json::to_string_pretty(&doc).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
}

/// One cycle object as it appears in the JSON export's `cycles` array (indented for it), with
/// the separator before it (`first`: the first cycle).
#[cfg_attr(all(feature = "hot", not(feature = "cold")), allow(dead_code))]
pub(crate) fn json_cycle(c: &CycleResult, first: bool, out: &mut String) {
    out.push_str(if first { "\n    " } else { ",\n    " });
    let text =
        serde_json::to_string_pretty(c).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"));
    out.push_str(&text.replace('\n', "\n    "));
}

/// The JSON export around its cycle objects: `head`, the cycle objects (as written by
/// [`json_cycle`]), `tail` is the document.
pub(crate) fn json_envelope(h: &JsonHead<'_>) -> (String, &'static str) {
    let doc = json_doc(h, &[]);
    let head = doc.strip_suffix("[]\n}").unwrap_or(&doc);
    if h.cycles == 0 {
        (format!("{head}[]\n}}"), "")
    } else {
        (format!("{head}["), "\n  ]\n}")
    }
}

/// Writes the JSON export: the document of `h` with the cycle objects `cycles` (as written by
/// [`json_cycle`]) copied in.
pub(crate) fn write_json(
    h: &JsonHead<'_>,
    cycles: &mut dyn std::io::Read,
    w: &mut dyn std::io::Write,
) -> std::io::Result<()> {
    let (head, tail) = json_envelope(h);
    w.write_all(head.as_bytes())?;
    if h.cycles > 0 {
        std::io::copy(cycles, w)?;
    }
    w.write_all(tail.as_bytes())
}

/// A text field appended to `out` (see [`text_field`]), without allocating in the usual case.
fn push_text(out: &mut String, s: &str) {
    let plain = !s.starts_with(['=', '+', '-', '@']) && !s.contains([',', '"', '\n', '\r']);
    if plain {
        out.push_str(s);
    } else {
        out.push_str(&text_field(s));
    }
}

fn push_opt<T: std::fmt::Display>(out: &mut String, v: Option<T>) {
    if let Some(v) = v {
        let _ = write!(out, "{v}");
    }
}

/// [`push_opt`] of a number: the text of `{}`, by [`push_f64`].
fn push_opt_f64(out: &mut String, v: Option<f64>) {
    if let Some(v) = v {
        push_f64(out, v);
    }
}

/// Appends the results CSV row of a cycle (`ncols` columns, see [`Output::results_columns`]).
pub(crate) fn write_results_row(c: &CycleResult, ncols: usize, out: &mut String) {
    push_text(out, &c.cycle);
    out.push(',');
    push_text(out, &c.time);
    out.push(',');
    push_text(out, &c.status);
    let _ = write!(out, ",{}", c.prisms);
    let n = match &c.outcome {
        Outcome::Solved(s) => {
            out.push(',');
            push_text(out, &s.excluded.join(";"));
            let _ = write!(out, ",{},", c.incl_samples);
            push_opt(out, s.incl_rejected);
            for v in s
                .tail_m
                .iter()
                .chain(&s.head_m)
                .chain(&[s.pitch_deg, s.roll_deg, s.yaw_deg])
                .chain(&s.sd_mm)
                .chain(&[s.sigma0])
            {
                out.push(',');
                push_f64(out, *v);
            }
            let _ = write!(out, ",{}", s.flagged);
            let mut m = 24;
            if let Some(a) = &s.design_axis {
                for f in axis_fields(a) {
                    out.push(',');
                    out.push_str(&f);
                }
                m += 11;
            }
            m
        }
        Outcome::Error(_) => {
            let _ = write!(out, ",,{}", c.incl_samples);
            6
        }
    };
    for _ in n..ncols {
        out.push(',');
    }
    out.push('\n');
}

/// Appends the residuals CSV rows of a cycle (none for an error cycle).
pub(crate) fn write_residual_rows(c: &CycleResult, out: &mut String) {
    let Outcome::Solved(s) = &c.outcome else {
        return;
    };
    for r in &s.residuals {
        push_text(out, &c.cycle);
        out.push(',');
        push_text(out, &r.observation);
        out.push(',');
        out.push_str(r.unit);
        out.push(',');
        push_f64(out, r.residual);
        out.push(',');
        push_opt_f64(out, r.w);
        out.push(',');
        push_opt_f64(out, r.redundancy);
        out.push_str(if r.flagged { ",1," } else { ",0," });
        push_opt_f64(out, r.mdb);
        out.push(',');
        push_opt_f64(out, r.ext_tail_mm);
        out.push(',');
        push_opt_f64(out, r.ext_head_mm);
        out.push('\n');
    }
}

/// The stderr text: rejected rows (total station, then inclinometer), the failed cycles
/// `(id, message)`, then one summary line per log.
pub(crate) fn stderr_text<'a>(
    axis: Option<&DesignAxisSummary>,
    ts: &FileSummary,
    incl: &FileSummary,
    errors: impl Iterator<Item = (&'a str, &'a str)>,
) -> String {
    let mut out = String::new();
    for f in [ts, incl] {
        for r in &f.rejections {
            let _ = writeln!(out, "{}:{}:{}: {}", f.path, r.line, r.column, r.reason);
        }
    }
    for (id, e) in errors {
        let _ = writeln!(out, "cycle {id}: {e}");
    }
    // Warning lines come before the summary lines (formats.md 1.1).
    for w in axis.iter().flat_map(|a| &a.warnings) {
        let _ = writeln!(out, "{w}");
    }
    for f in [ts, incl] {
        out.push_str(&summary_line(f));
        out.push('\n');
    }
    out
}

/// `PATH: N rows read, A accepted, R rejected[, O outside any cycle]`.
pub fn summary_line(f: &FileSummary) -> String {
    let mut s = format!(
        "{}: {} rows read, {} accepted, {} rejected",
        f.path, f.rows_read, f.accepted, f.rejected
    );
    if let Some(o) = f.outside_any_cycle {
        let _ = write!(s, ", {o} outside any cycle");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formula_injection_and_quoting() {
        assert_eq!(text_field("=SUM(A1)"), "'=SUM(A1)");
        assert_eq!(text_field("@x"), "'@x");
        assert_eq!(text_field("-P1"), "'-P1");
        assert_eq!(text_field("-12.5"), "-12.5");
        assert_eq!(text_field("+3"), "+3");
        assert_eq!(text_field("P1;P2"), "P1;P2");
        assert_eq!(text_field("a,b"), "\"a,b\"");
        assert_eq!(text_field("=a,\"b\""), "\"'=a,\"\"b\"\"\"");
    }
}
