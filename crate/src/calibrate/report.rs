//! The calibration check's HTML report: one self-contained printable page (inline CSS, inline
//! SVG, no script) with the parameter table, the warnings and the drift plot (each window's
//! estimate ± 2σ minus the written value, one panel per parameter that is not held).

use super::check::{CalibrationCheck, NAMES};
use maud::{html, Markup, PreEscaped, DOCTYPE};

const CSS: &str = "body{font:14px system-ui,sans-serif;margin:1.5em;color:#111;max-width:60em}
table{border-collapse:collapse;margin:.5em 0}td,th{border:1px solid #ccc;padding:.25em .6em;text-align:right}
th{background:#f3f3f3}td.l,th.l{text-align:left}.bad{color:#b00020;font-weight:600}.ok{color:#1b5e20}
svg{width:100%;height:auto;border:1px solid #ddd;background:#fff}svg text{font:11px system-ui,sans-serif;fill:#333}
@media print{body{margin:0}svg,table{break-inside:avoid}}";

fn f(v: f64, d: usize) -> String {
    if v.is_finite() {
        format!("{v:.d$}")
    } else {
        "–".into()
    }
}

/// One panel of the drift plot: the window estimates of parameter `j` relative to the written
/// value, with ±2σ bars, and the step when significant (a held parameter: one line of text).
fn panel(c: &CalibrationCheck, j: usize) -> Markup {
    let (w, h, ml, mr, mt, mb) = (640.0, 150.0, 60.0, 10.0, 18.0, 22.0);
    // The windows are adjusted like the written calibration (weak parameters held).
    let overall = [
        c.written.omega_p_deg,
        c.written.omega_s_deg,
        c.written.theta_deg,
    ][j];
    if c.drift.fixed.contains(&NAMES[j]) {
        return html! {
            p { (NAMES[j]) ": weakly determined, held at " (f(overall, 4)) "° in the windows." }
        };
    }
    let pts: Vec<(usize, f64, f64)> = c
        .drift
        .windows
        .iter()
        .enumerate()
        .filter_map(|(k, win)| {
            let p = win.parameters?;
            let e = p.all()[j];
            (e.estimate.is_finite() && e.sd.is_finite()).then_some((k, e.estimate - overall, e.sd))
        })
        .collect();
    let n = c.drift.windows.len().max(1) as f64;
    let lim = pts
        .iter()
        .map(|p| p.1.abs() + 2.0 * p.2)
        .fold(1e-4f64, f64::max);
    let x = |k: f64| ml + (k + 0.5) / n * (w - ml - mr);
    let y = |v: f64| mt + (lim - v) / (2.0 * lim) * (h - mt - mb);
    let line: String = pts
        .iter()
        .map(|p| format!("{:.1},{:.1}", x(p.0 as f64), y(p.1)))
        .collect::<Vec<_>>()
        .join(" ");
    let step_x = c
        .drift
        .step
        .as_ref()
        .filter(|s| s.significant)
        .and_then(|s| {
            c.drift
                .windows
                .iter()
                .position(|win| win.last_cycle == s.after_cycle)
                .map(|k| x(k as f64 + 0.5))
        });
    html! {
        svg xmlns="http://www.w3.org/2000/svg" viewBox=(format!("0 0 {w} {h}")) role="img"
            aria-label=(format!("{} per window minus the drive's estimate", NAMES[j])) {
            text x="4" y="12" { (NAMES[j]) " per window − " (f(overall, 4)) "° (the written value), ± 2σ" }
            line x1=(ml) x2=(w - mr) y1=(y(0.0)) y2=(y(0.0)) stroke="#999" stroke-dasharray="3 3" {}
            text x="4" y=(y(lim) + 8.0) { "+" (f(lim, 4)) }
            text x="4" y=(y(-lim)) { "−" (f(lim, 4)) }
            @for p in &pts {
                line x1=(x(p.0 as f64)) x2=(x(p.0 as f64)) y1=(y(p.1 - 2.0 * p.2)) y2=(y(p.1 + 2.0 * p.2)) stroke="#5c6bc0" {}
            }
            polyline points=(line) fill="none" stroke="#1a237e" stroke-width="1.3" {}
            @if let Some(sx) = step_x {
                line x1=(sx) x2=(sx) y1=(mt) y2=(h - mb) stroke="#b00020" stroke-width="1.5" {}
                text x=(sx + 3.0) y=(mt + 10.0) fill="#b00020" { "step" }
            }
            text x=(ml) y=(h - 6.0) { "window 1" }
            text x=(w - mr - 60.0) y=(h - 6.0) { "window " (c.drift.windows.len()) }
        }
    }
}

/// The report page.
pub fn report_html(c: &CalibrationCheck, title: &str) -> String {
    let page = html! {
        (DOCTYPE)
        html lang="en" {
            head {
                meta charset="utf-8";
                title { "Calibration check – " (title) }
                style { (PreEscaped(CSS)) }
            }
            body {
                h1 { "Calibration check" }
                p { (title) }
                p {
                    "Cycles used " (c.cycles_used) " of " (c.cycles_eligible) " eligible, "
                    (c.cycles_rejected) " rejected by the w-test; σ0 " (f(c.sigma0, 3))
                    ", alpha " (c.alpha) ". Verdict: "
                    @if c.consistent { span.ok { "the project's calibration is consistent with the drive" } }
                    @else { span.bad { "the project's calibration is NOT consistent with the drive" } }
                }
                table {
                    tr { th.l { "parameter" } th { "project (°)" } th { "estimate (°)" } th { "sd (°)" } th { "w" } th { "consistent" } th { "weak" } th { "written (°)" } }
                    @for (j, p) in c.parameters.all().iter().enumerate() {
                        tr {
                            td.l { (NAMES[j]) }
                            td { (f(p.project, 4)) }
                            td { (f(p.estimate, 4)) }
                            td { (f(p.sd, 4)) }
                            td class=(if p.consistent { "" } else { "bad" }) { (f(p.w, 2)) }
                            td { (if p.consistent { "yes" } else { "no" }) }
                            td { (if p.weak { "yes" } else { "no" }) }
                            td { (f([c.written.omega_p_deg, c.written.omega_s_deg, c.written.theta_deg][j], 4)) }
                        }
                    }
                }
                p { "Effect of the difference: tail up to " (f(c.effect_mm.tail, 1)) " mm, head up to " (f(c.effect_mm.head, 1)) " mm. "
                    "Attitude range over the drive: pitch " (f(c.attitude_range_deg.pitch, 2)) "°, roll " (f(c.attitude_range_deg.roll, 2)) "°." }
                @if !c.warnings.is_empty() {
                    h2 { "Warnings" }
                    ul { @for w in &c.warnings { li { (w) } } }
                }
                h2 { "Drift (" (c.drift.windows.len()) " windows of " (c.drift.window_cycles) " cycles)" }
                @if let Some(s) = &c.drift.step {
                    p {
                        "Largest step after cycle " (s.after_cycle) ": T = " (f(s.t, 1))
                        ", critical " (f(s.critical, 1)) " — "
                        @if s.significant { span.bad { "significant" } } @else { "not significant" }
                    }
                }
                @for j in 0..3 { (panel(c, j)) }
            }
        }
    };
    page.into_string()
}
