//! The report's sections but quality and the cycles table: project, settings, inputs and
//! rejected rows, the design axis with its plots, the time plots, the inclinometer statistics.

use super::i18n::Texts;
use super::svg::{chart, Chart, Series};
use super::{f, id_list, is_alarm, ReportData, ReportOptions};
use crate::pipeline::project::ProjectJson;
use crate::pipeline::results::{
    AxisDeviation, DesignAxisSummary, FileSummary, ReportCycle, ReportSolved,
};
use crate::pipeline::rows::Rejection;
use crate::pipeline::time::parse_time;
use maud::{html, Markup};

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

pub(super) fn calibration(t: &Texts, out: &ReportData) -> Markup {
    let p = out.project;
    let cal = &p.json.calibration;
    let fr = &p.setup.frame;
    html! {
        div.cols {
            table.kv {
                tr { td { (t.shield_length) } td { (f(fr.length, 5)) " m" } }
                tr { td { (t.cal_pitch) } td { (f(fr.beta.to_degrees(), 6)) "°" } }
                tr { td { (t.cal_azimuth) } td { (f(fr.gamma0.to_degrees().rem_euclid(360.0), 4)) "°" } }
                tr { td { (t.incl_omega) } td { (cal.omega_p_deg) "° / " (cal.omega_s_deg) "°" } }
                tr { td { (t.incl_theta) } td { (cal.theta_deg) "°" } }
                tr { td { (t.model) } td { (p.json.model) " (" (if p.json.model == 2 { t.model2 } else { t.model1 }) ")" } }
                tr { td { (t.cal_tail) } td { (f(cal.tail_m[0], 4)) ", " (f(cal.tail_m[1], 4)) ", " (f(cal.tail_m[2], 4)) " m" } }
                tr { td { (t.cal_head) } td { (f(cal.head_m[0], 4)) ", " (f(cal.head_m[1], 4)) ", " (f(cal.head_m[2], 4)) " m" } }
            }
            table {
                thead {
                    tr { th.l rowspan="2" { (t.prism) } th colspan="3" { (t.project_frame) " (m)" } th colspan="3" { (t.shield_frame) " (m)" } }
                    tr { th { "x" } th { "y" } th { "z" } th { "x" } th { "y" } th { "z" } }
                }
                tbody {
                    @for (pj, sp) in cal.prisms.iter().zip(&fr.prisms) {
                        tr {
                            td.l { (pj.name) }
                            @for v in pj.xyz_m { td { (f(v, 4)) } }
                            @for v in sp.xyz.iter() { td { (f(*v, 4)) } }
                        }
                    }
                }
            }
        }
    }
}

/// Flattens a JSON value to `key.sub = value` rows.
fn flatten(prefix: &str, v: &serde_json::Value, out: &mut Vec<(String, String)>) {
    match v {
        serde_json::Value::Object(m) => {
            for (k, x) in m {
                let key = if prefix.is_empty() {
                    k.clone()
                } else {
                    format!("{prefix}.{k}")
                };
                flatten(&key, x, out);
            }
        }
        serde_json::Value::String(s) => out.push((prefix.to_string(), s.clone())),
        x => out.push((prefix.to_string(), x.to_string())),
    }
}

/// `serde_json::to_value(v)`, through the JSON text: the same value (floats round-trip exactly,
/// non-finite numbers are `null` either way) with the serialiser and parser that the export and
/// the project reader already instantiate. `to_value`/`from_value` would compile a second copy of
/// every project type's (de)serialisation into the wasm (issue 12, docs/performance.md).
fn value_via_text<T: serde::Serialize>(v: &T) -> serde_json::Value {
    serde_json::to_string_pretty(v)
        .ok()
        .and_then(|s| serde_json::from_str(&s).ok())
        .unwrap_or_default()
}

/// The settings as `key = value`, each with whether it equals the default (the value a project
/// with the same calibration and nothing else gets).
fn settings_rows(json: &ProjectJson) -> Vec<(String, String, bool)> {
    let flat = |v: serde_json::Value| {
        let mut rows = Vec::new();
        if let serde_json::Value::Object(mut m) = v {
            for k in ["calibration", "name", "format"] {
                m.remove(k);
            }
            flatten("", &serde_json::Value::Object(m), &mut rows);
        }
        rows
    };
    let given = flat(value_via_text(json));
    let defaults = serde_json::to_string_pretty(&json.calibration)
        .ok()
        .and_then(|c| {
            serde_json::from_str::<ProjectJson>(&format!("{{\"calibration\": {c}}}")).ok()
        })
        .map(|d| flat(value_via_text(&d)))
        .unwrap_or_default();
    given
        .into_iter()
        .map(|(k, v)| {
            let is_default = defaults.iter().any(|(dk, dv)| *dk == k && *dv == v)
                || (k == "design_axis.tolerance_mm"
                    && v.parse::<f64>().ok() == Some(crate::pipeline::DEFAULT_TOLERANCE_MM));
            (k, v, is_default)
        })
        .collect()
}

pub(super) fn settings(t: &Texts, out: &ReportData) -> Markup {
    let rows = settings_rows(&out.project.json);
    let tol_default = out
        .project
        .json
        .design_axis
        .as_ref()
        .and_then(|d| d.tolerance_mm)
        .is_none();
    html! {
        table.kv {
            thead { tr { th.l { (t.key) } th.l { (t.value) } th.l { } } }
            tbody {
                @for (k, v, d) in &rows { tr { td { (k) } td.l { (v) } td.l.muted { @if *d { (t.default_mark) } } } }
                @if tol_default && out.design_axis.is_some() {
                    tr { td { "design_axis.tolerance_mm" } td.l { (out.project.tolerance_mm()) } td.l.muted { (t.default_mark) } }
                }
            }
        }
        p.muted { (t.default_note) }
    }
}

fn file_row(t: &Texts, fs: &FileSummary, what: &str) -> Markup {
    html! {
        tr {
            td.l { (what) } td.l { (fs.path) }
            td { (fs.rows_read) } td { (fs.accepted) } td { (fs.rejected) }
            td { (opt(fs.outside_any_cycle)) }
            td.l { (fs.time_kind.map_or("", |k| t.time_kind(k))) }
        }
    }
}

pub(super) fn inputs(t: &Texts, out: &ReportData, opts: &ReportOptions) -> Markup {
    html! {
        table {
            thead { tr { th.l { } th.l { (t.file) } th { (t.rows_read) } th { (t.accepted) } th { (t.rejected) } th { (t.outside) } th.l { (t.times) } } }
            tbody {
                (file_row(t, out.total_station, t.total_station))
                (file_row(t, out.inclinometer, t.inclinometer))
                @if let Some(a) = out.design_axis {
                    tr {
                        td.l { (t.design_axis) }
                        td.l { (opts.axis_file.as_deref().unwrap_or("–")) }
                        td.l colspan="5" { (axis_source(t, a)) ", " (t.unit) " " (opts.axis_unit.as_deref().unwrap_or(a.unit)) }
                    }
                }
            }
        }
    }
}

fn axis_source(t: &Texts, a: &DesignAxisSummary) -> &'static str {
    if a.source == "landxml" {
        "LandXML"
    } else {
        t.point_table
    }
}

/// The parameters a group of rejected rows keeps (the others are the rows' values).
const GROUP_KEEP: &[&str] = &["field", "kind", "log"];

/// Rejected rows listed per reason (the stderr text has every one).
const MAX_REJECTED_PER_REASON: usize = 2000;

pub(super) fn rejected_rows(t: &Texts, out: &ReportData) -> Markup {
    let all: Vec<(&str, &Rejection)> = [out.total_station, out.inclinometer]
        .into_iter()
        .flat_map(|f| f.rejections.iter().map(move |r| (f.path.as_str(), r)))
        .collect();
    let mut groups: Vec<(String, Vec<(&str, &Rejection)>)> = Vec::new();
    for (path, r) in &all {
        let key = r.reason.message().blanked(GROUP_KEEP).render(t.lang());
        match groups.iter_mut().find(|g| g.0 == key) {
            Some(g) => g.1.push((path, r)),
            None => groups.push((key, vec![(path, r)])),
        }
    }
    let errors: Vec<_> = out
        .summary
        .cycles
        .iter()
        .filter_map(|c| match &c.outcome {
            crate::pipeline::results::ReportOutcome::Error(e) => Some((c, e)),
            _ => None,
        })
        .collect();
    html! {
        @if all.is_empty() {
            p.muted { (t.no_rejected) }
        } @else {
            p.muted { (all.len()) " " (t.rows_in) " " (groups.len()) " " (t.groups) }
            @for (reason, rows) in &groups {
                div.group {
                    b { (reason) } " (" (rows.len()) ")"
                    ul.rej { @for (path, r) in rows.iter().take(MAX_REJECTED_PER_REASON) { li { (path) ":" (r.line) ":" (r.column) ": " (r.reason.message().render(t.lang())) } } }
                    @if rows.len() > MAX_REJECTED_PER_REASON { p.muted { (t.and_more) " " (rows.len() - MAX_REJECTED_PER_REASON) " " (t.see_stderr) } }
                }
            }
        }
        @if !errors.is_empty() {
            h3 { (t.h_errors) }
            ul.rej { @for (c, e) in &errors { li { (t.cycle) " " (c.cycle) ": " (e.message.render(t.lang())) } } }
        }
    }
}

/// The x axis of the time plots: hours (or days) since the first cycle when every time parses,
/// else the cycle sequence number.
fn x_axis<'t>(t: &'t Texts, cycles: &[ReportCycle]) -> (Vec<f64>, &'t str) {
    let ns: Option<Vec<i64>> = cycles
        .iter()
        .map(|c| {
            parse_time(&c.time, false)
                .or_else(|| parse_time(&c.time, true))
                .map(|t| t.ns)
        })
        .collect();
    match ns {
        Some(ns)
            if !ns.is_empty()
                && ns.windows(2).all(|w| w[0] <= w[1])
                && ns[ns.len() - 1] > ns[0] =>
        {
            let t0 = ns[0];
            if (ns[ns.len() - 1] - t0) as f64 / 3.6e12 > 72.0 {
                let x = ns.iter().map(|&v| (v - t0) as f64 / 8.64e13).collect();
                (x, t.days_since)
            } else {
                let x = ns.iter().map(|&v| (v - t0) as f64 / 3.6e12).collect();
                (x, t.hours_since)
            }
        }
        _ => ((1..=cycles.len()).map(|i| i as f64).collect(), t.cycle),
    }
}

const CX: &str = "#1f77b4";
const CY: &str = "#d62728";
const CZ: &str = "#2ca02c";

pub(super) fn time_plots(t: &Texts, out: &ReportData) -> Markup {
    let cycles = &out.summary.cycles;
    let (x, x_label) = x_axis(t, cycles);
    let col = |g: &dyn Fn(&ReportSolved) -> f64| -> Vec<Option<f64>> {
        cycles.iter().map(|c| c.solved().map(g)).collect()
    };
    let first = cycles.iter().find_map(ReportCycle::solved);
    let delta = |pick: fn(&ReportSolved) -> [f64; 3], k: usize| -> Vec<Option<f64>> {
        let base = first.map_or(0.0, |s| pick(s)[k]);
        cycles
            .iter()
            .map(|c| c.solved().map(|s| pick(s)[k] - base))
            .collect()
    };
    let one = |title: &'static str, unit: &'static str, name: &'static str, color, y| {
        chart(&Chart {
            title,
            unit,
            x_label,
            x: &x,
            series: vec![Series { name, color, y }],
            band: None,
        })
    };
    let xyz = |title: &'static str, pick: fn(&ReportSolved) -> [f64; 3]| {
        chart(&Chart {
            title,
            unit: "m",
            x_label,
            x: &x,
            series: vec![
                Series {
                    name: "Δx",
                    color: CX,
                    y: delta(pick, 0),
                },
                Series {
                    name: "Δy",
                    color: CY,
                    y: delta(pick, 1),
                },
                Series {
                    name: "Δz",
                    color: CZ,
                    y: delta(pick, 2),
                },
            ],
            band: None,
        })
    };
    html! {
        div.plots {
            (one(t.pitch, "°", t.pitch, CX, col(&|s| s.pitch_deg)))
            (one(t.roll, "°", t.roll, CY, col(&|s| s.roll_deg)))
            (one(t.yaw, "°", t.yaw, CZ, col(&|s| s.yaw_deg)))
            (one(t.sigma0_plot, "-", "σ0", "#555", col(&|s| s.sigma0)))
            (xyz(t.tail_change, |s| s.tail_m))
            (xyz(t.head_change, |s| s.head_m))
        }
    }
}

type Pick = fn(&AxisDeviation) -> Option<f64>;

pub(super) fn axis(
    t: &Texts,
    out: &ReportData,
    a: &DesignAxisSummary,
    opts: &ReportOptions,
    alarms: usize,
) -> Markup {
    let cycles = &out.summary.cycles;
    let tol = a.tolerance_mm;
    let point = |c: &ReportCycle, head: bool| {
        c.solved()
            .and_then(|s| s.axis)
            .and_then(|x| if head { x.head } else { x.tail })
    };
    let plot = |title: &'static str, head: bool| {
        let x: Vec<f64> = cycles
            .iter()
            .map(|c| point(c, head).map_or(f64::NAN, |p| p.chainage_m))
            .collect();
        let y = |g: Pick| {
            cycles
                .iter()
                .map(|c| point(c, head).and_then(|p| g(&p)))
                .collect()
        };
        chart(&Chart {
            title,
            unit: "mm",
            x_label: t.chainage_m,
            x: &x,
            series: vec![
                Series {
                    name: t.hdev,
                    color: CX,
                    y: y(|p| Some(p.hdev_mm)),
                },
                Series {
                    name: t.vdev,
                    color: CY,
                    y: y(|p| p.vdev_mm),
                },
            ],
            band: Some((tol, t.tolerance)),
        })
    };
    let alarm_ids: Vec<&str> = cycles
        .iter()
        .filter(|c| c.solved().is_some_and(is_alarm))
        .map(|c| &*c.cycle)
        .collect();
    html! {
        table.kv {
            tr { td { (t.file) } td.l { (opts.axis_file.as_deref().unwrap_or("–")) } }
            tr { td { (t.source) } td.l { (axis_source(t, a)) } }
            @if !a.name.is_empty() { tr { td { (t.alignment) } td.l { (a.name) } } }
            tr { td { (t.unit) } td.l { (opts.axis_unit.as_deref().unwrap_or(a.unit)) " " (t.unit_note) } }
            tr { td { (t.chainage_range) } td.l { (f(a.start_chainage_m, 3)) " – " (f(a.end_chainage_m, 3)) " m" } }
            tr { td { (t.profile) } td.l {
                @match a.profile_m {
                    Some((p0, p1)) => { (f(p0, 3)) " – " (f(p1, 3)) " m" }
                    None => { (t.plan_only) }
                }
                @if a.cycles_outside_profile > 0 { " (" (a.cycles_outside_profile) " " (t.outside_profile) ")" }
            } }
            tr { td { (t.tolerance) } td.l { "± " (tol) " mm" } }
            tr { td { (t.alarm_cycles) } td.l.mark { (alarms) " / " (cycles.len()) } }
        }
        p.muted { (t.axis_note) }
        @if !alarm_ids.is_empty() {
            p { b { (t.alarm_list) ": " } (id_list(&alarm_ids, 300)) }
        }
        div.plots {
            (plot(t.dev_tail, false))
            (plot(t.dev_head, true))
        }
    }
}

pub(super) fn inclinometer(t: &Texts, out: &ReportData) -> Markup {
    let cycles = &out.summary.cycles;
    let solved: Vec<(&ReportCycle, &ReportSolved)> = cycles
        .iter()
        .filter_map(|c| c.solved().map(|s| (c, s)))
        .collect();
    let with_estimate: Vec<_> = solved
        .iter()
        .filter_map(|(c, s)| s.robust.map(|r| (c.incl_samples as usize, r)))
        .collect();
    let samples: usize = with_estimate.iter().map(|(n, _)| n).sum();
    let rejected: usize = with_estimate.iter().map(|(_, r)| r.0 as usize).sum();
    let down: usize = with_estimate.iter().map(|(_, r)| r.1 as usize).sum();
    let mut frac: Vec<f64> = with_estimate
        .iter()
        .filter(|(n, _)| *n > 0)
        .map(|(n, r)| r.0 as f64 / *n as f64 * 100.0)
        .collect();
    frac.sort_by(f64::total_cmp);
    let q = |p: f64| {
        frac.get(((frac.len().saturating_sub(1)) as f64 * p).round() as usize)
            .copied()
            .unwrap_or(f64::NAN)
    };
    let unusable: Vec<_> = solved
        .iter()
        .filter(|(_, s)| s.inclinometer_unusable.is_some())
        .collect();
    let not_converged = with_estimate.iter().filter(|(_, r)| !r.2).count();
    let pct = |a: usize, b: usize| {
        if b == 0 {
            "–".to_string()
        } else {
            format!("{:.2} %", a as f64 / b as f64 * 100.0)
        }
    };
    html! {
        table.kv {
            tr { td { (t.with_estimate) } td { (with_estimate.len()) " / " (cycles.len()) } }
            tr { td { (t.samples_in_windows) } td { (samples) } }
            tr { td { (t.samples_rejected) } td { (rejected) " (" (pct(rejected, samples)) ")" } }
            tr { td { (t.samples_down) } td { (down) " (" (pct(down, samples)) ")" } }
            tr { td { (t.rejected_per_cycle) } td { (f(q(0.0), 1)) " / " (f(q(0.5), 1)) " / " (f(q(1.0), 1)) " %" } }
            tr { td { (t.not_converged) } td { (not_converged) } }
            tr { td { (t.outside_cycles) } td { (opt(out.inclinometer.outside_any_cycle)) } }
            tr { td { (t.without_incl) } td { (unusable.len()) } }
        }
        @if !unusable.is_empty() {
            h3 { (t.h_prisms_alone) }
            table {
                thead { tr { th { (t.cycle) } th { (t.samples) } th.l { (t.reason) } } }
                tbody { @for (c, s) in unusable.iter().take(200) { tr { td { (c.cycle) } td { (c.incl_samples) } td.l { (s.inclinometer_unusable.as_ref().map_or(String::new(), |m| m.render(t.lang()))) } } } }
            }
            @if unusable.len() > 200 { p.muted { (t.and_more) " " (unusable.len() - 200) } }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::GROUP_KEEP;
    use crate::messages::Lang;
    use crate::pipeline::Reason;

    fn key(r: Reason) -> String {
        r.message().blanked(GROUP_KEEP).render(Lang::En)
    }

    #[test]
    fn reasons_group_without_their_values() {
        assert_eq!(key(Reason::UnknownPrism("P9".into())), "unknown prism '…'");
        assert_eq!(
            key(Reason::Earlier("2025-09-16T08:05:08.1Z".into())),
            key(Reason::Earlier("53120,95".into()))
        );
        assert_ne!(key(Reason::Missing("roll")), key(Reason::Empty("roll")));
        assert_ne!(key(Reason::Missing("roll")), key(Reason::Missing("pitch")));
    }

    /// The rows through the JSON text equal those through `serde_json::to_value`/`from_value`
    /// (the implementation before issue 12's size cut), on the shared drives' projects.
    #[test]
    fn settings_rows_equal_the_value_path() {
        use super::{flatten, settings_rows};
        use crate::pipeline::project::ProjectJson;
        let by_value = |json: &ProjectJson| {
            let flat = |v: serde_json::Value| {
                let mut rows = Vec::new();
                if let serde_json::Value::Object(mut m) = v {
                    for k in ["calibration", "name", "format"] {
                        m.remove(k);
                    }
                    flatten("", &serde_json::Value::Object(m), &mut rows);
                }
                rows
            };
            let c = serde_json::to_value(&json.calibration).unwrap();
            let d: ProjectJson =
                serde_json::from_value(serde_json::json!({ "calibration": c })).unwrap();
            (
                flat(serde_json::to_value(json).unwrap()),
                flat(serde_json::to_value(d).unwrap()),
            )
        };
        let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../../shared/drives");
        for drive in ["paper_example", "mixed_formats", "design_axis"] {
            let text = std::fs::read_to_string(format!("{root}/{drive}/project.json")).unwrap();
            let json: ProjectJson = serde_json::from_str(&text).unwrap();
            let rows = settings_rows(&json);
            let (given, defaults) = by_value(&json);
            assert!(!given.is_empty(), "{drive}");
            assert_eq!(rows.len(), given.len(), "{drive}");
            for ((k, v, is_default), (gk, gv)) in rows.iter().zip(&given) {
                assert_eq!((k, v), (gk, gv), "{drive}");
                let want = defaults.iter().any(|(dk, dv)| dk == k && dv == v)
                    || (k == "design_axis.tolerance_mm"
                        && v.parse::<f64>().ok() == Some(crate::pipeline::DEFAULT_TOLERANCE_MM));
                assert_eq!(*is_default, want, "{drive}: {k}");
            }
            assert!(rows.iter().any(|r| r.2), "{drive}: some default");
        }
    }
}
