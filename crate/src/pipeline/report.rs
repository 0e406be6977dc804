//! The HTML report: one self-contained, printable (A4) page a surveyor can hand to a client.
//! Project and calibration summary, settings, input accounting, time plots (inline SVG), the
//! per-cycle table with status chips, flagged observations with w-values and redundancy
//! numbers, inclinometer rejection statistics and the rejected input rows. No external
//! resources: the CSS is inline, there is no script, the plots are SVG polylines. All text goes
//! through maud's escaping. Pure (no I/O), so the browser build produces the same page.

use super::project::Project;
use super::results::{FileSummary, Output, ReportCycle, ReportOutcome, ReportSolved, RunSummary};
use super::rows::Rejection;
use super::time::parse_time;
use maud::{html, Markup, PreEscaped, DOCTYPE};

/// Most points a plotted series keeps (longer series are reduced to per-bucket min/max).
const MAX_PLOT_POINTS: usize = 1500;

const CSS: &str = r#"
:root{--ok:#1b7f3b;--po:#1d5fa8;--ex:#b86e00;--er:#b3261e;--grid:#ddd}
*{box-sizing:border-box}
body{font:13px/1.4 system-ui,-apple-system,"Segoe UI",Roboto,Helvetica,Arial,sans-serif;color:#111;margin:0 auto;max-width:1100px;padding:16px}
h1{font-size:22px;margin:0 0 2px}h2{font-size:16px;border-bottom:2px solid #333;padding-bottom:2px;margin:22px 0 8px}
h3{font-size:13px;margin:12px 0 4px}.sub{color:#555;margin:0 0 10px}
table{border-collapse:collapse;font-size:11px;margin:4px 0}
th,td{border:1px solid #ccc;padding:2px 5px;text-align:right;white-space:nowrap}
th{background:#f2f2f2;font-weight:600}td.l,th.l{text-align:left}
table.kv td:first-child{text-align:left;color:#444}
.cols{display:flex;flex-wrap:wrap;gap:24px}
.chip{display:inline-block;border-radius:8px;padding:0 7px;font-size:10px;font-weight:600;color:#fff;background:#777}
.chip.ok{background:var(--ok)}.chip.prisms-only{background:var(--po)}.chip.prism-excluded{background:var(--ex)}.chip.error{background:var(--er)}
tr.error td{background:#fdecea}tr.prism-excluded td{background:#fff6e5}
.plots{display:grid;grid-template-columns:1fr 1fr;gap:8px}
svg{width:100%;height:auto;border:1px solid #ddd;background:#fff}
svg text{font:11px system-ui,sans-serif;fill:#333}
ul.rej{font:11px ui-monospace,Menlo,Consolas,monospace;padding-left:18px}
.muted{color:#666}
.wide{overflow-x:auto}
@page wide{size:A4 landscape;margin:10mm}
@page{size:A4;margin:12mm 10mm}
@media print{
 body{max-width:none;padding:0;font-size:9pt}
 h2{break-after:avoid}
 table{font-size:7pt}th,td{padding:1px 3px}
 thead{display:table-header-group}tr,svg,.kv{break-inside:avoid}
 .plots{grid-template-columns:1fr 1fr}
 .chip,tr.error td,tr.prism-excluded td,th{-webkit-print-color-adjust:exact;print-color-adjust:exact}
 section.cycles{break-before:page;page:wide}
 .wide{overflow:visible}
}
"#;

impl Output {
    /// The printable HTML report (see the module docs).
    pub fn report_html(&self) -> String {
        let cycles: Vec<ReportCycle> = self.cycles.iter().map(ReportCycle::new).collect();
        report(&ReportData {
            project: &self.project,
            total_station: &self.total_station,
            inclinometer: &self.inclinometer,
            cycles: &cycles,
        })
    }
}

impl RunSummary {
    /// As [`Output::report_html`] (`None` unless the run kept the report summary).
    pub fn report_html(&self) -> Option<String> {
        let cycles = self.report_cycles.as_deref()?;
        Some(report(&ReportData {
            project: &self.project,
            total_station: &self.total_station,
            inclinometer: &self.inclinometer,
            cycles,
        }))
    }
}

/// What the report is made of.
pub struct ReportData<'a> {
    pub project: &'a Project,
    pub total_station: &'a FileSummary,
    pub inclinometer: &'a FileSummary,
    pub cycles: &'a [ReportCycle],
}

fn status_class(c: &ReportCycle) -> &'static str {
    match &c.outcome {
        ReportOutcome::Error(_) => "error",
        ReportOutcome::Solved(s) => s.status,
    }
}

fn chip(c: &ReportCycle) -> Markup {
    let class = status_class(c);
    let label = if class == "error" { "error" } else { class };
    html! { span class={ "chip " (class) } title=(c.status()) { (label) } }
}

fn f(v: f64, dec: usize) -> String {
    format!("{v:.dec$}")
}

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

/// `path: N rows read, ...` with the time kind.
fn file_row(fs: &FileSummary) -> Markup {
    html! {
        tr {
            td.l { (fs.path) }
            td { (fs.rows_read) } td { (fs.accepted) } td { (fs.rejected) }
            td { (opt(fs.outside_any_cycle)) }
            td.l { (fs.time_kind.unwrap_or("")) }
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

/// The x axis of the time plots: hours since the first cycle when every time parses, else the
/// cycle sequence number.
fn x_axis(cycles: &[ReportCycle]) -> (Vec<f64>, &'static str) {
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
            let span_h = (ns[ns.len() - 1] - t0) as f64 / 3.6e12;
            if span_h > 72.0 {
                (
                    ns.iter().map(|&t| (t - t0) as f64 / 8.64e13).collect(),
                    "days since the first cycle",
                )
            } else {
                (
                    ns.iter().map(|&t| (t - t0) as f64 / 3.6e12).collect(),
                    "hours since the first cycle",
                )
            }
        }
        _ => ((1..=cycles.len()).map(|i| i as f64).collect(), "cycle"),
    }
}

/// A "nice" tick step for a span.
fn nice_step(span: f64, ticks: f64) -> f64 {
    let raw = (span / ticks).max(1e-12);
    let p = 10f64.powf(raw.log10().floor());
    let m = raw / p;
    p * if m < 1.5 {
        1.0
    } else if m < 3.5 {
        2.0
    } else if m < 7.5 {
        5.0
    } else {
        10.0
    }
}

fn tick_label(v: f64, step: f64) -> String {
    let dec = (-step.log10().floor()).max(0.0) as usize;
    format!("{v:.dec$}")
}

/// Reduces a series (gaps are `None`) to at most `MAX_PLOT_POINTS` per-bucket min/max points,
/// keeping gaps as breaks.
fn reduce(x: &[f64], y: &[Option<f64>]) -> Vec<Vec<(f64, f64)>> {
    let n = x.len();
    let bucket = n.div_ceil(MAX_PLOT_POINTS / 2).max(1);
    let mut segments: Vec<Vec<(f64, f64)>> = vec![Vec::new()];
    let mut i = 0;
    while i < n {
        let end = (i + bucket).min(n);
        if bucket == 1 {
            match y[i] {
                Some(v) => segments.last_mut().expect("segment").push((x[i], v)),
                None => segments.push(Vec::new()),
            }
        } else {
            let pts: Vec<(f64, f64)> = (i..end).filter_map(|k| y[k].map(|v| (x[k], v))).collect();
            if pts.is_empty() {
                segments.push(Vec::new());
            } else {
                let lo = pts
                    .iter()
                    .copied()
                    .fold(pts[0], |a, b| if b.1 < a.1 { b } else { a });
                let hi = pts
                    .iter()
                    .copied()
                    .fold(pts[0], |a, b| if b.1 > a.1 { b } else { a });
                let seg = segments.last_mut().expect("segment");
                if lo.0 <= hi.0 {
                    seg.extend([lo, hi]);
                } else {
                    seg.extend([hi, lo]);
                }
            }
        }
        i = end;
    }
    segments.retain(|s| !s.is_empty());
    segments
}

/// One line chart as inline SVG.
fn plot(
    title: &str,
    unit: &str,
    x: &[f64],
    x_label: &str,
    series: &[(&str, &str, Vec<Option<f64>>)],
) -> Markup {
    let (w, h) = (520.0, 220.0);
    let (ml, mr, mt, mb) = (58.0, 10.0, 22.0, 34.0);
    let values: Vec<f64> = series
        .iter()
        .flat_map(|s| s.2.iter().flatten().copied())
        .filter(|v| v.is_finite())
        .collect();
    let (x0, x1) = (
        x.first().copied().unwrap_or(0.0),
        x.last().copied().unwrap_or(1.0),
    );
    let (x0, x1) = if x1 > x0 {
        (x0, x1)
    } else {
        (x0 - 0.5, x0 + 0.5)
    };
    let (mut y0, mut y1) = values
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    if !(y0.is_finite() && y1.is_finite()) {
        (y0, y1) = (0.0, 1.0);
    }
    if y1 - y0 < 1e-12 {
        (y0, y1) = (y0 - 0.5 * y0.abs().max(1e-3), y1 + 0.5 * y1.abs().max(1e-3));
    }
    let pad = (y1 - y0) * 0.05;
    let (y0, y1) = (y0 - pad, y1 + pad);
    let sx = |v: f64| ml + (v - x0) / (x1 - x0) * (w - ml - mr);
    let sy = |v: f64| h - mb - (v - y0) / (y1 - y0) * (h - mt - mb);
    let ystep = nice_step(y1 - y0, 5.0);
    let xstep = nice_step(x1 - x0, 6.0);
    let yticks: Vec<f64> = (((y0 / ystep).ceil() as i64)..=((y1 / ystep).floor() as i64))
        .map(|k| k as f64 * ystep)
        .collect();
    let xticks: Vec<f64> = (((x0 / xstep).ceil() as i64)..=((x1 / xstep).floor() as i64))
        .map(|k| k as f64 * xstep)
        .collect();
    let polylines: Vec<(&str, String)> = series
        .iter()
        .flat_map(|(_, color, ys)| {
            reduce(x, ys).into_iter().map(move |seg| {
                let pts: Vec<String> = seg
                    .iter()
                    .map(|&(a, b)| format!("{:.1},{:.1}", sx(a), sy(b)))
                    .collect();
                (*color, pts.join(" "))
            })
        })
        .collect();
    html! {
        svg xmlns="http://www.w3.org/2000/svg" viewBox=(format!("0 0 {w} {h}")) role="img" aria-label=(title) {
            title { (title) }
            text x=(ml) y="14" font-weight="600" { (title) " (" (unit) ")" }
            @for t in &yticks {
                line x1=(ml) x2=(w - mr) y1=(f(sy(*t), 1)) y2=(f(sy(*t), 1)) stroke="#ddd" {}
                text x=(ml - 4.0) y=(f(sy(*t) + 4.0, 1)) text-anchor="end" { (tick_label(*t, ystep)) }
            }
            @for t in &xticks {
                line x1=(f(sx(*t), 1)) x2=(f(sx(*t), 1)) y1=(mt) y2=(h - mb) stroke="#eee" {}
                text x=(f(sx(*t), 1)) y=(h - mb + 13.0) text-anchor="middle" { (tick_label(*t, xstep)) }
            }
            rect x=(ml) y=(mt) width=(w - ml - mr) height=(h - mt - mb) fill="none" stroke="#999" {}
            text x=(f((ml + w - mr) / 2.0, 1)) y=(h - 4.0) text-anchor="middle" { (x_label) }
            @for (color, pts) in &polylines {
                polyline points=(pts) fill="none" stroke=(color) stroke-width="1.3" stroke-linejoin="round" {}
            }
            @for (k, (name, color, _)) in series.iter().enumerate() {
                rect x=(f(w - mr - 70.0 * (series.len() - k) as f64, 1)) y="6" width="10" height="10" fill=(color) {}
                text x=(f(w - mr - 70.0 * (series.len() - k) as f64 + 14.0, 1)) y="15" { (name) }
            }
        }
    }
}

fn solved(c: &ReportCycle) -> Option<&ReportSolved> {
    match &c.outcome {
        ReportOutcome::Solved(s) => Some(s),
        ReportOutcome::Error(_) => None,
    }
}

fn plots(out: &ReportData) -> Markup {
    let cycles = out.cycles;
    let (x, x_label) = x_axis(cycles);
    let col = |g: &dyn Fn(&ReportSolved) -> f64| -> Vec<Option<f64>> {
        cycles.iter().map(|c| solved(c).map(g)).collect()
    };
    let first = cycles.iter().find_map(solved);
    let delta = |pick: fn(&ReportSolved) -> [f64; 3], k: usize| -> Vec<Option<f64>> {
        let base = first.map_or(0.0, |s| pick(s)[k]);
        cycles
            .iter()
            .map(|c| solved(c).map(|s| pick(s)[k] - base))
            .collect()
    };
    let (cx, cy, cz) = ("#1f77b4", "#d62728", "#2ca02c");
    html! {
        div.plots {
            (plot("Pitch", "°", &x, x_label, &[("pitch", cx, col(&|s| s.pitch_deg))]))
            (plot("Roll", "°", &x, x_label, &[("roll", cy, col(&|s| s.roll_deg))]))
            (plot("Yaw", "°", &x, x_label, &[("yaw", cz, col(&|s| s.yaw_deg))]))
            (plot("σ0 per cycle", "-", &x, x_label, &[("σ0", "#555", col(&|s| s.sigma0))]))
            (plot("Tail: change since cycle 1", "m", &x, x_label,
                  &[("Δx", cx, delta(|s| s.tail_m, 0)), ("Δy", cy, delta(|s| s.tail_m, 1)), ("Δz", cz, delta(|s| s.tail_m, 2))]))
            (plot("Head: change since cycle 1", "m", &x, x_label,
                  &[("Δx", cx, delta(|s| s.head_m, 0)), ("Δy", cy, delta(|s| s.head_m, 1)), ("Δz", cz, delta(|s| s.head_m, 2))]))
        }
    }
}

fn calibration(out: &ReportData) -> Markup {
    let p = out.project;
    let cal = &p.json.calibration;
    let fr = &p.setup.frame;
    html! {
        div.cols {
            table.kv {
                tr { td { "Shield length L" } td { (f(fr.length, 5)) " m" } }
                tr { td { "Calibration pitch β" } td { (f(fr.beta.to_degrees(), 6)) "°" } }
                tr { td { "Calibration azimuth γ0" } td { (f(fr.gamma0.to_degrees().rem_euclid(360.0), 4)) "°" } }
                tr { td { "Inclinometer ωp / ωs" } td { (cal.omega_p_deg) "° / " (cal.omega_s_deg) "°" } }
                tr { td { "Inclinometer θ" } td { (cal.theta_deg) "°" } }
                tr { td { "Model" } td { (p.json.model) (if p.json.model == 2 { " (rigorous)" } else { " (axes parallel, comparison only)" }) } }
                tr { td { "Tail (calibration)" } td { (f(cal.tail_m[0], 4)) ", " (f(cal.tail_m[1], 4)) ", " (f(cal.tail_m[2], 4)) " m" } }
                tr { td { "Head (calibration)" } td { (f(cal.head_m[0], 4)) ", " (f(cal.head_m[1], 4)) ", " (f(cal.head_m[2], 4)) " m" } }
            }
            table {
                thead {
                    tr { th.l rowspan="2" { "prism" } th colspan="3" { "project (m)" } th colspan="3" { "shield (m)" } }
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

fn settings(out: &ReportData) -> Markup {
    let mut rows = Vec::new();
    if let Ok(serde_json::Value::Object(mut m)) = serde_json::to_value(&out.project.json) {
        for k in ["calibration", "name", "format"] {
            m.remove(k);
        }
        flatten("", &serde_json::Value::Object(m), &mut rows);
    }
    html! {
        table.kv {
            @for (k, v) in &rows { tr { td { (k) } td.l { (v) } } }
            tr { td { "critical value c (w-test)" } td.l { (f(out.project.options.outliers.critical_value(), 4)) } }
        }
    }
}

fn cycles_table(out: &ReportData) -> Markup {
    html! {
        table {
            thead {
                tr {
                    th { "cycle" } th.l { "time" } th.l { "status" } th { "prisms" } th.l { "excluded" }
                    th { "incl. samples" } th { "rejected" }
                    th { "tail x" } th { "tail y" } th { "tail z" } th { "head x" } th { "head y" } th { "head z" }
                    th { "pitch °" } th { "roll °" } th { "yaw °" } th { "σ tail/head max mm" } th { "σ0" } th { "flagged" }
                }
            }
            tbody {
                @for c in out.cycles {
                    tr class=(status_class(c)) {
                        td { (c.cycle) } td.l { (c.time) } td.l { (chip(c)) } td { (c.prisms) }
                        @match &c.outcome {
                            ReportOutcome::Solved(s) => {
                                td.l { (s.excluded.as_deref().unwrap_or("")) }
                                td { (c.incl_samples) } td { (opt(s.incl_rejected)) }
                                @for v in s.tail_m.iter().chain(&s.head_m) { td { (f(*v, 4)) } }
                                td { (f(s.pitch_deg, 4)) } td { (f(s.roll_deg, 4)) } td { (f(s.yaw_deg, 4)) }
                                td { (f(s.sd_max_mm[0], 2)) " / " (f(s.sd_max_mm[1], 2)) }
                                td { (f(s.sigma0, 3)) } td { (s.flagged) }
                            }
                            ReportOutcome::Error(e) => {
                                td {} td { (c.incl_samples) } td.l colspan="13" { (e) }
                            }
                        }
                    }
                }
            }
        }
    }
}

fn flagged(out: &ReportData) -> Markup {
    let rows: Vec<_> = out
        .cycles
        .iter()
        .filter_map(|c| solved(c).map(|s| (c, s)))
        .flat_map(|(c, s)| s.flagged_residuals.iter().map(move |r| (c, s, r)))
        .collect();
    html! {
        @if rows.is_empty() {
            p.muted { "No observation exceeds the critical value." }
        } @else {
            table {
                thead { tr { th { "cycle" } th.l { "status" } th.l { "observation" } th { "residual" } th.l { "unit" } th { "w" } th { "redundancy" } th.l { "note" } } }
                tbody {
                    @for (c, s, r) in &rows {
                        tr {
                            td { (c.cycle) } td.l { (chip(c)) } td.l { (r.observation) }
                            td { (if r.unit == "deg" { f(r.residual, 6) } else { f(r.residual, 2) }) } td.l { (r.unit) }
                            td { (r.w.map_or(String::new(), |w| f(w, 2))) }
                            td { (r.redundancy.map_or(String::new(), |v| f(v, 3))) }
                            td.l { (if r.w.is_none() { "excluded prism" } else if s.excluded.is_none() { "" } else { "after exclusion" }) }
                        }
                    }
                }
            }
        }
    }
}

fn inclinometer(out: &ReportData) -> Markup {
    let solved: Vec<(&ReportCycle, &ReportSolved)> = out
        .cycles
        .iter()
        .filter_map(|c| solved(c).map(|s| (c, s)))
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
            tr { td { "Cycles with a robust estimate" } td { (with_estimate.len()) " of " (out.cycles.len()) } }
            tr { td { "Samples in cycle windows" } td { (samples) } }
            tr { td { "Samples rejected (weight 0)" } td { (rejected) " (" (pct(rejected, samples)) ")" } }
            tr { td { "Samples down-weighted (k0 ≤ v < k1)" } td { (down) " (" (pct(down, samples)) ")" } }
            tr { td { "Rejected per cycle: min / median / max" } td { (f(q(0.0), 1)) " / " (f(q(0.5), 1)) " / " (f(q(1.0), 1)) " %" } }
            tr { td { "Estimates not converged" } td { (not_converged) } }
            tr { td { "Accepted samples outside any cycle" } td { (opt(out.inclinometer.outside_any_cycle)) } }
            tr { td { "Cycles solved without the inclinometer" } td { (unusable.len()) } }
        }
        @if !unusable.is_empty() {
            h3 { "Cycles solved from the prisms alone" }
            table {
                thead { tr { th { "cycle" } th { "samples" } th.l { "reason" } } }
                tbody { @for (c, s) in unusable.iter().take(200) { tr { td { (c.cycle) } td { (c.incl_samples) } td.l { (s.inclinometer_unusable.as_deref().unwrap_or("")) } } } }
            }
            @if unusable.len() > 200 { p.muted { "… and " (unusable.len() - 200) " more." } }
        }
    }
}

fn rejected_rows(out: &ReportData) -> Markup {
    let all: Vec<(&str, &Rejection)> = [out.total_station, out.inclinometer]
        .into_iter()
        .flat_map(|f| f.rejections.iter().map(move |r| (f.path.as_str(), r)))
        .collect();
    html! {
        @if all.is_empty() {
            p.muted { "No input row was rejected." }
        } @else {
            ul.rej { @for (path, r) in &all { li { (path) ":" (r.line) ":" (r.column) ": " (r.reason) } } }
        }
        @let errors: Vec<_> = out.cycles.iter().filter_map(|c| match &c.outcome { ReportOutcome::Error(e) => Some((c, e)), _ => None }).collect();
        @if !errors.is_empty() {
            h3 { "Cycles that could not be solved" }
            ul.rej { @for (c, e) in &errors { li { "cycle " (c.cycle) ": " (e) } } }
        }
    }
}

/// The whole page.
pub fn report(out: &ReportData) -> String {
    let name = out
        .project
        .json
        .name
        .clone()
        .unwrap_or_else(|| "ShieldPose results".to_string());
    let mut counts: Vec<(&'static str, usize)> = Vec::new();
    for c in out.cycles {
        let k = status_class(c);
        match counts.iter_mut().find(|(s, _)| *s == k) {
            Some(e) => e.1 += 1,
            None => counts.push((k, 1)),
        }
    }
    let span = match (out.cycles.first(), out.cycles.last()) {
        (Some(a), Some(b)) => format!("{} – {}", a.time, b.time),
        _ => String::new(),
    };
    let page = html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                meta name="viewport" content="width=device-width, initial-scale=1";
                title { (name) " – ShieldPose report" }
                style { (PreEscaped(CSS)) }
            }
            body {
                header {
                    h1 { (name) }
                    p.sub {
                        "Shield attitude report (ShieldPose " (env!("CARGO_PKG_VERSION")) ", Pan & Fan 2018 fusion). "
                        (out.cycles.len()) " cycles, " (span) ". "
                        @for (s, n) in &counts { span class={ "chip " (s) } { (s) " " (n) } " " }
                    }
                }
                section {
                    h2 { "Calibration" }
                    (calibration(out))
                }
                section {
                    h2 { "Settings" }
                    (settings(out))
                }
                section {
                    h2 { "Input files" }
                    table {
                        thead { tr { th.l { "file" } th { "rows read" } th { "accepted" } th { "rejected" } th { "outside any cycle" } th.l { "times" } } }
                        tbody { (file_row(out.total_station)) (file_row(out.inclinometer)) }
                    }
                }
                section {
                    h2 { "Time plots" }
                    (plots(out))
                }
                section {
                    h2 { "Inclinometer" }
                    (inclinometer(out))
                }
                section {
                    h2 { "Flagged observations" }
                    p.muted { "|w| above the critical value c; excluded prisms keep their residuals without w and redundancy." }
                    (flagged(out))
                }
                section {
                    h2 { "Rejected input rows" }
                    (rejected_rows(out))
                }
                section.cycles {
                    h2 { "Cycles" }
                    p.muted { "Coordinates in m (project frame: x north, y east, z up); σ is the largest a-priori standard deviation of the tail and head coordinates." }
                    div.wide { (cycles_table(out)) }
                }
            }
        }
    };
    page.into_string()
}
