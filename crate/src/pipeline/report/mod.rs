//! The HTML report (formats.md 1.1 "HTML report"): one self-contained, printable (A4) file a
//! surveyor can hand to a client, in English or Chinese. The project (calibration, settings
//! with the defaults marked), the inputs with their summaries and every rejected row grouped by
//! reason, the design axis with its tolerance and the alarm cycles, time plots and
//! deviation-along-chainage plots with the tolerance band (inline SVG, `svg.rs`), the quality
//! section (global test, w-tests, MDB, external reliability, ellipses, unchecked observations:
//! `quality.rs`) and the per-cycle table. No script and no external resource: inline CSS, all
//! text through maud's escaping. Pure (no I/O), so the browser build produces the same page.
//!
//! Long runs: above [`FULL_TABLE_CYCLES`] cycles the per-cycle tables are summarised per block
//! of [`BLOCK`] cycles, with the cycles that matter (alarms, errors, failed global tests,
//! flagged or unchecked observations) listed in full, and the report says so.

mod cycles;
mod i18n;
mod quality;
mod rings;
mod sections;
mod svg;

pub use i18n::Lang;

use super::project::Project;
use super::results::{
    DesignAxisSummary, FileSummary, Output, ReportCycle, ReportOutcome, ReportSolved,
    ReportSummary, RunSummary,
};
use i18n::Texts;
use maud::{html, Markup, PreEscaped, DOCTYPE};

/// Up to this many cycles the per-cycle tables list every cycle.
pub const FULL_TABLE_CYCLES: usize = crate::pipeline::results::DETAIL_CYCLES;
/// The block size of the summarised per-cycle tables.
pub const BLOCK: usize = 100;
/// Most cycles listed in full in a summarised table (the worst first).
pub const MAX_LISTED: usize = 500;

/// How the report is written: its language and what the run does not know of the axis file.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ReportOptions {
    pub lang: Lang,
    /// The design-axis file as the user named it.
    pub axis_file: Option<String>,
    /// Its linear unit as read (`None`: the unit the reader found, `DesignAxisSummary::unit`).
    pub axis_unit: Option<String>,
}

/// What the report is made of.
pub struct ReportData<'a> {
    pub project: &'a Project,
    pub total_station: &'a FileSummary,
    pub inclinometer: &'a FileSummary,
    pub design_axis: Option<&'a DesignAxisSummary>,
    pub summary: &'a ReportSummary,
    /// The per-ring table (`docs/steering.md` "Ring table"), when the run knew rings.
    pub rings: Option<&'a [crate::pipeline::steering::RingRecord]>,
}

impl Output {
    /// The printable HTML report in English (see the module docs).
    pub fn report_html(&self) -> String {
        self.report_html_with(&ReportOptions::default())
    }

    /// The printable HTML report.
    pub fn report_html_with(&self, opts: &ReportOptions) -> String {
        let mut summary = ReportSummary::default();
        for c in &self.cycles {
            summary.push(c);
        }
        report(
            &ReportData {
                project: &self.project,
                total_station: &self.total_station,
                inclinometer: &self.inclinometer,
                design_axis: self.design_axis.as_ref(),
                summary: &summary,
                rings: self.rings.as_deref(),
            },
            opts,
        )
    }
}

impl RunSummary {
    /// As [`Output::report_html`] (`None` unless the run kept the report summary).
    pub fn report_html(&self) -> Option<String> {
        self.report_html_with(&ReportOptions::default())
    }

    /// As [`Output::report_html_with`].
    pub fn report_html_with(&self, opts: &ReportOptions) -> Option<String> {
        let summary = self.report.as_ref()?;
        Some(report(
            &ReportData {
                project: &self.project,
                total_station: &self.total_station,
                inclinometer: &self.inclinometer,
                design_axis: self.design_axis.as_ref(),
                summary,
                rings: self.rings.as_deref(),
            },
            opts,
        ))
    }
}

const CSS: &str = r#"
:root{--ok:#1b7f3b;--po:#1d5fa8;--ex:#b86e00;--er:#b3261e;--al:#c2410c}
*{box-sizing:border-box}
body{font:13px/1.4 system-ui,-apple-system,"Segoe UI",Roboto,Helvetica,Arial,"Noto Sans CJK SC","PingFang SC","Microsoft YaHei","Droid Sans Fallback",sans-serif;color:#111;margin:0 auto;max-width:1100px;padding:16px}
h1{font-size:22px;margin:0 0 2px}h2{font-size:16px;border-bottom:2px solid #333;padding-bottom:2px;margin:22px 0 8px}
h3{font-size:13px;margin:12px 0 4px}.sub{color:#555;margin:0 0 10px}
table{border-collapse:collapse;font-size:11px;margin:4px 0}
th,td{border:1px solid #ccc;padding:2px 5px;text-align:right;white-space:nowrap}
th{background:#f2f2f2;font-weight:600}td.l,th.l{text-align:left}td.wrap{white-space:normal}
table.kv td:first-child{text-align:left;color:#444}
.cols{display:flex;flex-wrap:wrap;gap:24px;align-items:flex-start}
.chip{display:inline-block;border-radius:8px;padding:0 7px;font-size:10px;font-weight:600;color:#fff;background:#777}
.chip.ok{background:var(--ok)}.chip.prisms-only{background:var(--po)}.chip.prism-excluded{background:var(--ex)}.chip.error{background:var(--er)}.chip.alarm{background:var(--al)}
.chip.pass{background:var(--ok)}.chip.fail{background:var(--er)}
tr.error td{background:#fdecea}tr.prism-excluded td{background:#fff6e5}tr.alarm td{background:#ffe4d6}
td.over{color:var(--al);font-weight:700}td.warn{color:var(--er)}
.mark{font-weight:700;color:var(--al)}
.plots{display:grid;grid-template-columns:1fr 1fr;gap:8px}
svg{width:100%;height:auto;border:1px solid #ddd;background:#fff}
svg text{font:11px system-ui,"Noto Sans CJK SC","Droid Sans Fallback",sans-serif;fill:#333}
ul.rej{font:11px ui-monospace,Menlo,Consolas,"Droid Sans Fallback",monospace;padding-left:18px;margin:2px 0 8px}
.muted{color:#666}.note{background:#f6f6f6;border-left:3px solid #999;padding:4px 8px}
.warnbox{background:#fdecea;border-left:3px solid var(--er);padding:4px 8px}
.wide{overflow-x:auto}
.detail{columns:2;column-gap:14px}.detail table{width:100%}
@page{size:A4;margin:16mm 10mm 12mm}
@page wide{size:A4 landscape;margin:16mm 10mm 12mm}
@media print{
 body{max-width:none;padding:0;font-size:9pt}
 h2{break-after:avoid}h3{break-after:avoid}
 table{font-size:7pt}th,td{padding:1px 3px}
 thead{display:table-header-group}tr,svg,.kv{break-inside:avoid}
 .plots{grid-template-columns:1fr 1fr}
 .chip,tr.error td,tr.prism-excluded td,tr.alarm td,th,.band,.note,.warnbox{-webkit-print-color-adjust:exact;print-color-adjust:exact}
 section.landscape{break-before:page;page:wide}
 section.page{break-before:page}
 .wide{overflow:visible}
}
"#;

/// A CSS string literal (for the page headers): quotes, backslashes, line breaks and `<` escaped.
fn css_string(s: &str) -> String {
    let mut o = String::from("\"");
    for ch in s.chars() {
        match ch {
            '"' | '\\' | '<' | '>' | '&' => o.push_str(&format!("\\{:x} ", ch as u32)),
            c if c.is_control() => o.push(' '),
            c => o.push(c),
        }
    }
    o.push('"');
    o
}

/// The page headers of the printout (CSS page-margin boxes).
fn page_css(t: &Texts, name: &str) -> String {
    format!(
        "@page{{@top-left{{content:{};font:8pt sans-serif;color:#555}}@top-right{{content:{} counter(page) {} counter(pages) {};font:8pt sans-serif;color:#555}}}}\n@page wide{{@top-left{{content:{};font:8pt sans-serif;color:#555}}@top-right{{content:{} counter(page) {} counter(pages) {};font:8pt sans-serif;color:#555}}}}",
        css_string(&format!("{name} · {}", t.report)),
        css_string(t.page_before),
        css_string(t.page_of),
        css_string(t.page_after),
        css_string(&format!("{name} · {}", t.report)),
        css_string(t.page_before),
        css_string(t.page_of),
        css_string(t.page_after),
    )
}

pub(crate) fn f(v: f64, dec: usize) -> String {
    if v.is_finite() {
        format!("{v:.dec$}")
    } else {
        "–".to_string()
    }
}

/// Cycle ids as a short list: runs of consecutive integers as `a–b`, at most `max` items, then
/// `…` and how many ids were left out.
pub(crate) fn id_list(ids: &[&str], max: usize) -> String {
    let mut items: Vec<String> = Vec::new();
    let mut shown = 0;
    let mut k = 0;
    while k < ids.len() && items.len() < max {
        let mut j = k;
        if let Ok(a) = ids[k].parse::<u64>() {
            while j + 1 < ids.len()
                && ids[j + 1].parse::<u64>().ok() == Some(a + (j + 1 - k) as u64)
            {
                j += 1;
            }
        }
        items.push(if j > k + 1 {
            format!("{}–{}", ids[k], ids[j])
        } else if j == k + 1 {
            format!("{}, {}", ids[k], ids[j])
        } else {
            ids[k].to_string()
        });
        shown += j + 1 - k;
        k = j + 1;
    }
    let mut s = items.join(", ");
    if shown < ids.len() {
        s.push_str(&format!(", … (+{})", ids.len() - shown));
    }
    s
}

pub(crate) fn status_class(c: &ReportCycle) -> &'static str {
    match &c.outcome {
        ReportOutcome::Error(_) => "error",
        ReportOutcome::Solved(s) => s.status,
    }
}

pub(crate) fn chip(t: &Texts, c: &ReportCycle) -> Markup {
    let class = status_class(c);
    // the results CSV's status; a failure's reason in the report's language
    let title = match &c.outcome {
        ReportOutcome::Error(e) if t.lang() == Lang::Zh => {
            format!("{}：{}", t.status_er, e.message.render(Lang::Zh))
        }
        _ => c.status(),
    };
    html! { span class={ "chip " (class) } title=(title) { (t.status(class)) } }
}

pub(crate) fn is_alarm(s: &ReportSolved) -> bool {
    s.axis.and_then(|a| a.alarm) == Some(true)
}

/// The whole page.
pub fn report(out: &ReportData, opts: &ReportOptions) -> String {
    let t = Texts::of(opts.lang);
    let name = out
        .project
        .json
        .name
        .clone()
        .unwrap_or_else(|| t.untitled.to_string());
    let cycles = &out.summary.cycles;
    let mut counts: Vec<(&'static str, usize)> = Vec::new();
    for c in cycles {
        let k = status_class(c);
        match counts.iter_mut().find(|(s, _)| *s == k) {
            Some(e) => e.1 += 1,
            None => counts.push((k, 1)),
        }
    }
    let alarms = cycles
        .iter()
        .filter(|c| c.solved().is_some_and(is_alarm))
        .count();
    let span = match (cycles.first(), cycles.last()) {
        (Some(a), Some(b)) => format!("{} – {}", a.time, b.time),
        _ => String::new(),
    };
    let page = html! {
        (DOCTYPE)
        html lang=(t.html_lang) {
            head {
                meta charset="utf-8";
                meta name="viewport" content="width=device-width, initial-scale=1";
                title { (name) " – " (t.report) }
                style { (PreEscaped(CSS)) (PreEscaped(page_css(t, &name))) }
            }
            body {
                header {
                    h1 { (name) }
                    p.sub {
                        (t.subtitle) " (ShieldPose " (env!("CARGO_PKG_VERSION")) "). "
                        (cycles.len()) " " (t.cycles_word) (t.sep) (span) ". "
                        @for (s, n) in &counts { span class={ "chip " (s) } { (t.status(s)) " " (n) } " " }
                        @if out.design_axis.is_some() {
                            span class="chip alarm" { (t.alarm_cycles) " " (alarms) }
                        }
                    }
                }
                section {
                    h2 { (t.h_project) }
                    (sections::calibration(t, out))
                    h3 { (t.h_settings) }
                    (sections::settings(t, out))
                }
                section {
                    h2 { (t.h_inputs) }
                    (sections::inputs(t, out, opts))
                    h3 { (t.h_rejected) }
                    (sections::rejected_rows(t, out))
                }
                @if let Some(axis) = out.design_axis {
                    section {
                        h2 { (t.h_axis) }
                        (sections::axis(t, out, axis, opts, alarms))
                    }
                }
                @if let Some(r) = out.rings {
                    section.rings {
                        (rings::rings(opts.lang, r, out.design_axis.map(|a| a.tolerance_mm)))
                    }
                }
                section {
                    h2 { (t.h_time_plots) }
                    (sections::time_plots(t, out))
                }
                section {
                    h2 { (t.h_inclinometer) }
                    (sections::inclinometer(t, out))
                }
                section.page {
                    h2 { (t.h_quality) }
                    (quality::quality(t, out))
                }
                section.landscape {
                    h2 { (t.h_cycles) }
                    (cycles::cycles_table(t, out))
                }
            }
        }
    };
    page.into_string()
}

#[cfg(test)]
mod tests {
    use super::id_list;

    #[test]
    fn id_lists_are_short() {
        let ids: Vec<String> = (1..=10)
            .chain([12, 13, 20])
            .map(|i| i.to_string())
            .collect();
        let ids: Vec<&str> = ids.iter().map(String::as_str).chain(["A7"]).collect();
        assert_eq!(id_list(&ids, 100), "1–10, 12, 13, 20, A7");
        assert_eq!(id_list(&ids, 2), "1–10, 12, 13, … (+2)");
    }
}
