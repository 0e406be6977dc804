//! The report's quality section (formats.md 1.1 "HTML report", [`crate::reliability`]): the test
//! parameters and critical values, the global test per cycle with a summary, the largest |w|,
//! the flagged observations, the (almost) unchecked observations, the per-observation
//! redundancy / MDB / external reliability, and the standard ellipses per cycle.

use super::cycles::{listed, summarised_note};
use super::i18n::Texts;
use super::{chip, f, id_list, ReportData, FULL_TABLE_CYCLES};
use crate::pipeline::results::{ReportCycle, ReportSolved};
use crate::reliability::{delta0, POWER, WARN_REDUNDANCY};
use crate::stats::chi2_quantile;
use maud::{html, Markup};

fn gt_chip(t: &Texts, s: &ReportSolved) -> Markup {
    match s.global_test {
        Some(g) if g.passed => html! { span class="chip pass" { (t.passed) } },
        Some(_) => html! { span class="chip fail" { (t.failed) } },
        None => html! { span.muted { "–" } },
    }
}

/// The test parameters and, per redundancy that occurs, the global test's bounds and results.
fn parameters(t: &Texts, out: &ReportData) -> Markup {
    let alpha = out.project.options.outliers.alpha;
    let c = out.project.options.outliers.critical_value();
    let mut by_r: Vec<(u32, usize, usize)> = Vec::new();
    for s in out.summary.cycles.iter().filter_map(ReportCycle::solved) {
        let Some(g) = s.global_test else { continue };
        match by_r.iter_mut().find(|e| e.0 == s.redundancy) {
            Some(e) => {
                e.1 += 1;
                e.2 += usize::from(g.passed);
            }
            None => by_r.push((s.redundancy, 1, usize::from(g.passed))),
        }
    }
    by_r.sort_unstable();
    html! {
        div.cols {
            table.kv {
                tr { td { (t.alpha) } td { (alpha) } }
                tr { td { (t.critical_w) } td { (f(c, 4)) } }
                tr { td { (t.power) } td { (f(POWER, 2)) } }
                tr { td { (t.delta0) } td { (f(delta0(alpha), 4)) } }
            }
            table {
                thead { tr { th { (t.redundancy_r) } th { "χ²(α/2, r)/r" } th { "χ²(1−α/2, r)/r" } th { (t.cycles_word) } th { (t.passed) } th { (t.failed) } } }
                tbody {
                    @for (r, n, ok) in &by_r {
                        @let k = f64::from(*r);
                        tr {
                            td { (r) }
                            td { (f(chi2_quantile(alpha / 2.0, k) / k, 4)) }
                            td { (f(chi2_quantile(1.0 - alpha / 2.0, k) / k, 4)) }
                            td { (n) } td { (ok) } td.warn[*n > *ok] { (n - ok) }
                        }
                    }
                }
            }
        }
        p.muted { (t.quality_note) }
    }
}

fn summary(t: &Texts, out: &ReportData) -> Markup {
    let solved: Vec<(&ReportCycle, &ReportSolved)> = out
        .summary
        .cycles
        .iter()
        .filter_map(|c| c.solved().map(|s| (c, s)))
        .collect();
    let tested = solved
        .iter()
        .filter(|(_, s)| s.global_test.is_some())
        .count();
    let failed: Vec<&str> = solved
        .iter()
        .filter(|(_, s)| s.global_test.is_some_and(|g| !g.passed))
        .map(|(c, _)| &*c.cycle)
        .collect();
    let worst = solved
        .iter()
        .filter_map(|(c, s)| s.max_w.map(|(k, w)| (c, (out.summary.observation(k), w))))
        .max_by(|a, b| a.1 .1.abs().total_cmp(&b.1 .1.abs()));
    html! {
        table.kv {
            tr { td { (t.gt_summary) } td.l { (tested - failed.len()) " / " (tested) " " (t.passed) ", " (failed.len()) " " (t.failed) } }
            @if let Some((c, (obs, w))) = worst {
                tr { td { (t.largest_w) } td.l { (f(w.abs(), 2)) " (w = " (f(w, 2)) ", " (t.obs_name(obs)) ", " (t.cycle) " " (c.cycle) ")" } }
            }
        }
        @if !failed.is_empty() {
            p { b { (t.gt_failed_list) ": " } (id_list(&failed, 300)) }
        }
    }
}

fn flagged(t: &Texts, out: &ReportData) -> Markup {
    let rows: Vec<_> = out
        .summary
        .cycles
        .iter()
        .filter_map(|c| c.solved().map(|s| (c, s)))
        .flat_map(|(c, s)| s.flagged_residuals.iter().map(move |r| (c, s, r)))
        .collect();
    html! {
        @if rows.is_empty() {
            p.muted { (t.no_flagged) }
        } @else {
            table {
                thead { tr { th { (t.cycle) } th.l { (t.status) } th.l { (t.observation) } th { (t.residual) } th.l { (t.unit) } th { "w" } th { (t.redundancy) } th { "MDB" } th.l { (t.note) } } }
                tbody {
                    @for (c, s, r) in rows.iter().take(1000) {
                        tr {
                            td { (c.cycle) } td.l { (chip(t, c)) } td.l { (t.obs_name(&r.observation)) }
                            td { (if r.unit == "deg" { f(r.residual, 6) } else { f(r.residual, 2) }) } td.l { (r.unit) }
                            td { (r.w.map_or(String::new(), |w| f(w, 2))) }
                            td { (r.redundancy.map_or(String::new(), |v| f(v, 3))) }
                            td { (r.mdb.map_or(String::new(), |v| if r.unit == "deg" { f(v, 5) } else { f(v, 2) })) }
                            td.l { (if r.w.is_none() { t.excluded_prism } else if s.excluded.is_none() { "" } else { t.after_exclusion }) }
                        }
                    }
                }
            }
            @if rows.len() > 1000 { p.muted { (t.and_more) " " (rows.len() - 1000) } }
        }
    }
}

fn unchecked(t: &Texts, out: &ReportData) -> Markup {
    let cycles: Vec<(&ReportCycle, &ReportSolved)> = out
        .summary
        .cycles
        .iter()
        .filter_map(|c| c.solved().map(|s| (c, s)))
        .filter(|(_, s)| !s.unchecked.is_empty())
        .collect();
    // Grouped by the set of unchecked observations: (names, largest r of each, cycles).
    let mut groups: Vec<(Vec<&str>, Vec<f64>, Vec<&str>)> = Vec::new();
    for (c, s) in &cycles {
        let names: Vec<&str> = s
            .unchecked
            .iter()
            .map(|(o, _)| out.summary.observation(*o))
            .collect();
        let k = match groups.iter().position(|g| g.0 == names) {
            Some(k) => k,
            None => {
                groups.push((names, vec![0.0; s.unchecked.len()], Vec::new()));
                groups.len() - 1
            }
        };
        let g = &mut groups[k];
        for (m, (_, r)) in g.1.iter_mut().zip(s.unchecked.iter()) {
            *m = m.max(f64::from(*r));
        }
        g.2.push(&c.cycle);
    }
    html! {
        @if cycles.is_empty() {
            p.muted { (t.no_unchecked) }
        } @else {
            p.warnbox { (cycles.len()) " " (t.unchecked_intro) " " (f(WARN_REDUNDANCY, 2)) (t.unchecked_intro2) }
            @for (names, rmax, ids) in &groups {
                p.warn {
                    "⚠ "
                    @for (k, (o, r)) in names.iter().zip(rmax).enumerate() {
                        @if k > 0 { "; " }
                        b { (t.obs_name(o)) } " (r ≤ " (f(*r, 4)) ")"
                    }
                    " — " (t.unchecked_what) ". " (t.cycles_in) " (" (ids.len()) "): " (id_list(ids, 300))
                }
            }
        }
    }
}

fn worst(w: &Option<crate::pipeline::results::Worst>, dec: usize) -> Markup {
    html! {
        @match w {
            Some(w) => { (f(w.value, dec)) " " span.muted { "(" (w.cycle) ")" } }
            None => { "–" }
        }
    }
}

fn observations(t: &Texts, out: &ReportData) -> Markup {
    html! {
        table {
            thead {
                tr {
                    th.l { (t.observation) } th.l { (t.unit) } th { (t.cycles_word) } th { (t.unchecked_n) }
                    th { (t.r_min) } th { (t.r_mean) } th { (t.mdb_mean) } th { (t.mdb_max) }
                    th { (t.ext_tail_max) } th { (t.ext_head_max) } th { (t.w_max) }
                }
            }
            tbody {
                @for o in &out.summary.observations {
                    @let dec = if o.unit == "deg" { 5 } else { 2 };
                    tr {
                        td.l { (t.obs_name(&o.observation)) } td.l { (o.unit) } td { (o.cycles) }
                        td.warn[o.unchecked > 0] { (o.unchecked) }
                        td { (worst(&o.r_min, 4)) }
                        td { (f(o.r_sum / o.cycles.max(1) as f64, 4)) }
                        td { (if o.mdb_count > 0 { f(o.mdb_sum / o.mdb_count as f64, dec) } else { "–".into() }) }
                        td { (worst(&o.mdb_max, dec)) }
                        td { (worst(&o.ext_tail_max, 2)) }
                        td { (worst(&o.ext_head_max, 2)) }
                        td { (worst(&o.w_max, 2)) }
                    }
                }
            }
        }
        p.muted { (t.observations_note) }
    }
}

/// Every observation of every cycle: the residuals CSV's w, redundancy, MDB and external
/// reliability (runs of at most [`FULL_TABLE_CYCLES`] cycles).
fn detail(t: &Texts, out: &ReportData) -> Markup {
    if out.summary.cycles.len() > FULL_TABLE_CYCLES {
        return html! { p.muted { (t.detail_long) } };
    }
    let rows = out
        .summary
        .cycles
        .iter()
        .filter_map(|c| c.solved().map(|s| (c, s)))
        .flat_map(|(c, s)| s.detail.iter().map(move |d| (c, d)));
    let opt = |v: Option<f64>, dec: usize| v.map_or("–".to_string(), |v| f(v, dec));
    html! {
        p.muted { (t.detail_note) }
        div.detail { table.detail {
            thead { tr {
                th { (t.cycle) } th.l { (t.observation) } th { "r" } th { "w" } th { "MDB" }
                th { (t.ext_tail_mm) } th { (t.ext_head_mm) }
            } }
            tbody {
                @for (c, d) in rows {
                    @let name = out.summary.observation(d.obs);
                    @let deg = out.summary.observations.get(usize::from(d.obs)).is_some_and(|o| o.unit == "deg");
                    tr data-cycle=(c.cycle) data-obs=(name) class=[(d.redundancy < WARN_REDUNDANCY).then_some("low")] {
                        td { (c.cycle) } td.l { (t.obs_name(name)) }
                        td.warn[d.redundancy < WARN_REDUNDANCY] { (f(d.redundancy, 4)) }
                        td { (f(d.w, 2)) }
                        td data-col="mdb" { (opt(d.mdb, if deg { 6 } else { 4 })) (if deg { "°" } else { "" }) }
                        td data-col="ext_tail_mm" { (opt(d.ext_tail_mm, 4)) }
                        td data-col="ext_head_mm" { (opt(d.ext_head_mm, 4)) }
                    }
                }
            }
        } }
    }
}

fn per_cycle(t: &Texts, out: &ReportData) -> Markup {
    let (rows, left) = listed(&out.summary.cycles);
    html! {
        (summarised_note(t, out, left))
        div.wide { table.quality {
            thead {
                tr {
                    th rowspan="2" { (t.cycle) } th rowspan="2" { "r" } th rowspan="2" { "σ0²" } th.l rowspan="2" { (t.global_test) }
                    th colspan="2" { (t.largest_w) }
                    th colspan="3" { (t.ellipse_tail) } th colspan="3" { (t.ellipse_head) } th.l rowspan="2" { (t.warning) }
                }
                tr { th { "|w|" } th.l { (t.observation) } th { "a mm" } th { "b mm" } th { (t.azimuth) " °" } th { "a mm" } th { "b mm" } th { (t.azimuth) " °" } }
            }
            tbody {
                @for c in &rows {
                    @match c.solved() {
                        Some(s) => {
                            tr data-cycle=(c.cycle) {
                                td { (c.cycle) } td { (s.redundancy) } td { (f(s.sigma0 * s.sigma0, 3)) } td.l { (gt_chip(t, s)) }
                                td { (s.max_w.map_or(String::new(), |m| f(m.1.abs(), 2))) }
                                td.l { (s.max_w.map_or(String::new(), |m| t.obs_name(out.summary.observation(m.0)).to_string())) }
                                @for e in [s.ellipses.tail, s.ellipses.head] {
                                    td { (f(e.a_mm, 2)) } td { (f(e.b_mm, 2)) } td { (f(e.azimuth_deg, 1)) }
                                }
                                td.l.warn {
                                    @if !s.unchecked.is_empty() {
                                        "⚠ " (s.unchecked.iter().map(|(o, _)| t.obs_name(out.summary.observation(*o)).to_string()).collect::<Vec<_>>().join(", ")) " " (t.unchecked_short)
                                    }
                                }
                            }
                        }
                        None => {
                            tr.error data-cycle=(c.cycle) { td { (c.cycle) } td.l colspan="12" { (chip(t, c)) } }
                        }
                    }
                }
            }
        } }
    }
}

pub(super) fn quality(t: &Texts, out: &ReportData) -> Markup {
    html! {
        h3 { (t.h_test_parameters) }
        (parameters(t, out))
        h3 { (t.h_global_test) }
        (summary(t, out))
        h3 { (t.h_unchecked) }
        (unchecked(t, out))
        h3 { (t.h_flagged) }
        p.muted { (t.flagged_note) }
        (flagged(t, out))
        h3 { (t.h_reliability) }
        (observations(t, out))
        h3 { (t.h_detail) }
        (detail(t, out))
        h3 { (t.h_quality_cycles) }
        p.muted { (t.ellipse_note) }
        (per_cycle(t, out))
    }
}
