//! The per-cycle table (formats.md "HTML report": id, time, status, prisms, excluded, σ0,
//! flagged and, with a design axis, chainage and the four deviations with the alarm marked), and
//! for long runs its per-block summary and the cycles that need attention.

use super::i18n::Texts;
use super::{chip, f, is_alarm, status_class, ReportData};
use super::{BLOCK, FULL_TABLE_CYCLES, MAX_LISTED};
use crate::pipeline::results::{AxisColumns, ReportCycle, ReportOutcome, ReportSolved};
use maud::{html, Markup};

fn opt<T: ToString>(v: Option<T>) -> String {
    v.map_or_else(String::new, |v| v.to_string())
}

/// Whether a cycle is listed in full in a summarised table.
pub(super) fn notable(c: &ReportCycle) -> bool {
    match c.solved() {
        None => true,
        Some(s) => {
            is_alarm(s)
                || s.flagged > 0
                || s.excluded.is_some()
                || !s.unchecked.is_empty()
                || s.global_test.is_some_and(|g| !g.passed)
        }
    }
}

/// The cycles a per-cycle table lists: all of them, or for a long run the notable ones (at
/// most [`MAX_LISTED`]) and how many notable ones were left out.
pub(super) fn listed(cycles: &[ReportCycle]) -> (Vec<&ReportCycle>, Option<usize>) {
    if cycles.len() <= FULL_TABLE_CYCLES {
        return (cycles.iter().collect(), None);
    }
    let all: Vec<&ReportCycle> = cycles.iter().filter(|c| notable(c)).collect();
    let left = all.len().saturating_sub(MAX_LISTED);
    (all.into_iter().take(MAX_LISTED).collect(), Some(left))
}

fn max_abs(it: impl Iterator<Item = f64>) -> Option<f64> {
    it.map(f64::abs).reduce(f64::max)
}

/// The per-block summary of a long run.
fn blocks_table(t: &Texts, out: &ReportData) -> Markup {
    let axis = out.design_axis.is_some();
    html! {
        table {
            thead { tr {
                th.l { (t.cycles_word) } th.l { (t.time) } th { (t.count) } th { (t.status_ok) } th { (t.status_po) } th { (t.status_pe) } th { (t.status_er) }
                th { (t.sigma0_max) } th { (t.gt_failed) } th { (t.max_abs_w) }
                @if axis { th { (t.alarm) } th { (t.max_hdev) } th { (t.max_vdev) } }
            } }
            tbody {
                @for b in out.summary.cycles.chunks(BLOCK) {
                    @let solved: Vec<&ReportSolved> = b.iter().filter_map(ReportCycle::solved).collect();
                    @let n = |k: &str| b.iter().filter(|c| status_class(c) == k).count();
                    @let devs = |h: bool| max_abs(solved.iter().filter_map(|s| s.axis).flat_map(|a| [a.tail, a.head]).flatten().filter_map(|p| if h { Some(p.hdev_mm) } else { p.vdev_mm }));
                    tr {
                        td.l { (b[0].cycle) " – " (b[b.len() - 1].cycle) } td.l { (b[0].time) }
                        td { (b.len()) } td { (n("ok")) } td { (n("prisms-only")) } td { (n("prism-excluded")) } td { (n("error")) }
                        td { (f(solved.iter().map(|s| s.sigma0).filter(|v| v.is_finite()).fold(f64::NAN, f64::max), 3)) }
                        td { (solved.iter().filter(|s| s.global_test.is_some_and(|g| !g.passed)).count()) }
                        td { (f(max_abs(solved.iter().filter_map(|s| s.max_w.map(|m| m.1))).unwrap_or(f64::NAN), 2)) }
                        @if axis {
                            td { (solved.iter().filter(|s| is_alarm(s)).count()) }
                            td { (f(devs(true).unwrap_or(f64::NAN), 1)) }
                            td { (f(devs(false).unwrap_or(f64::NAN), 1)) }
                        }
                    }
                }
            }
        }
    }
}

pub(super) fn summarised_note(t: &Texts, out: &ReportData, left: Option<usize>) -> Markup {
    html! {
        @if let Some(left) = left {
            p.note { (t.summarised_1) " " (out.summary.cycles.len()) " " (t.summarised_2) " " (BLOCK) " " (t.summarised_3) " " (MAX_LISTED) (t.summarised_4)
                @if left > 0 { " " (t.and_more) " " (left) "." } }
        }
    }
}

fn dev_cell(col: &'static str, v: Option<f64>, tol: f64) -> Markup {
    let over = v.is_some_and(|v| v.abs() > tol);
    html! { td class=[over.then_some("over")] data-col=(col) { (v.map_or(String::new(), |v| f(v, 3))) } }
}

pub(super) fn cycles_table(t: &Texts, out: &ReportData) -> Markup {
    let axis = out.design_axis;
    let tol = axis.map_or(f64::INFINITY, |a| a.tolerance_mm);
    let (rows, left) = listed(&out.summary.cycles);
    html! {
        p.muted { (if axis.is_some() { t.cycles_note_axis } else { t.cycles_note }) }
        @if left.is_some() { (blocks_table(t, out)) h3 { (t.listed_cycles) } }
        (summarised_note(t, out, left))
        div.wide { table.cycles {
            thead { tr {
                th { (t.cycle) } th.l { (t.time) } th.l { (t.status) } th { (t.prisms) } th.l { (t.excluded) }
                th { (t.pitch) " °" } th { (t.roll) " °" } th { (t.yaw) " °" }
                @if axis.is_none() {
                    th { (t.tail) " x" } th { (t.tail) " y" } th { (t.tail) " z" } th { (t.head) " x" } th { (t.head) " y" } th { (t.head) " z" }
                }
                th { "σ0" } th { (t.flagged) }
                @if axis.is_some() {
                    th { (t.chainage_tail) } th { (t.hdev_tail) } th { (t.vdev_tail) }
                    th { (t.chainage_head) } th { (t.hdev_head) } th { (t.vdev_head) } th { (t.alarm) }
                }
            } }
            tbody {
                @for c in &rows {
                    @let class = match c.solved() { Some(s) if is_alarm(s) => "alarm", _ => status_class(c) };
                    tr class=(class) data-cycle=(c.cycle) {
                        td data-col="cycle" { (c.cycle) } td.l data-col="time" { (c.time) } td.l data-col="status" { (chip(t, c)) } td data-col="prisms" { (c.prisms) }
                        @match c.solved() {
                            Some(s) => {
                                td.l data-col="excluded" { (s.excluded.as_deref().unwrap_or("")) }
                                td data-col="pitch_deg" { (f(s.pitch_deg, 4)) } td data-col="roll_deg" { (f(s.roll_deg, 4)) } td data-col="yaw_deg" { (f(s.yaw_deg, 4)) }
                                @if axis.is_none() {
                                    @for v in s.tail_m.iter().chain(&s.head_m) { td { (f(*v, 4)) } }
                                }
                                td data-col="sigma0" { (f(s.sigma0, 3)) } td data-col="flagged" { (s.flagged) }
                                @if axis.is_some() {
                                    @let a = s.axis.unwrap_or(AxisColumns { tail: None, head: None, alarm: None });
                                    td data-col="chainage_tail_m" { (a.tail.map_or(String::new(), |p| f(p.chainage_m, 6))) }
                                    (dev_cell("hdev_tail_mm", a.tail.map(|p| p.hdev_mm), tol))
                                    (dev_cell("vdev_tail_mm", a.tail.and_then(|p| p.vdev_mm), tol))
                                    td data-col="chainage_head_m" { (a.head.map_or(String::new(), |p| f(p.chainage_m, 6))) }
                                    (dev_cell("hdev_head_mm", a.head.map(|p| p.hdev_mm), tol))
                                    (dev_cell("vdev_head_mm", a.head.and_then(|p| p.vdev_mm), tol))
                                    td.l data-col="alarm" data-alarm=(opt(a.alarm.map(u8::from))) {
                                        @if a.alarm == Some(true) { span.mark { "⚠ " (t.alarm) } }
                                    }
                                }
                            }
                            None => {
                                @let e = match &c.outcome { ReportOutcome::Error(e) => e.message.render(t.lang()), _ => String::new() };
                                td {} td.l colspan="11" { (e) }
                            }
                        }
                    }
                }
            }
        } }
    }
}
